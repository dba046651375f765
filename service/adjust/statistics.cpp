#include "service/adjust/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geotraj::adjust {

double normal_quantile(double p) {
    if (!(p > 0.0 && p < 1.0)) {
        throw std::invalid_argument("normal_quantile: p must lie in (0, 1)");
    }
    // Bisection on Phi(x) = erfc(-x / sqrt 2) / 2: 100 halvings of [-40, 40] reach 1e-28.
    double lo = -40.0, hi = 40.0;
    for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

double chi2_quantile(double p, double dof) {
    if (!(dof > 0.0)) {
        throw std::invalid_argument("chi2_quantile: dof must be positive");
    }
    // Wilson-Hilferty: (X/dof)^(1/3) ~ N(1 - 2/(9 dof), 2/(9 dof))
    const double z = normal_quantile(p);
    const double a = 2.0 / (9.0 * dof);
    const double c = 1.0 - a + z * std::sqrt(a);
    return dof * c * c * c;
}

double median_test_scale(std::vector<double> ratios) {
    if (ratios.empty()) {
        return 1.0;
    }
    const auto mid = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
    std::nth_element(ratios.begin(), mid, ratios.end());
    return std::max(1.0, *mid);
}

} // namespace geotraj::adjust
