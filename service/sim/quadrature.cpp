#include "service/sim/quadrature.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace geotraj::sim {

GaussLegendre gauss_legendre(int n) {
    if (n < 1 || n > 64) {
        throw std::invalid_argument("gauss_legendre: number of points must be in [1, 64], got " + std::to_string(n));
    }
    GaussLegendre rule;
    rule.nodes.resize(n);
    rule.weights.resize(n);
    const int half = (n + 1) / 2; // the roots are symmetric about 0
    // Newton's iteration and the weights in long double (64-bit mantissa on x86), so that the
    // rounded double nodes and weights are as exact as possible (the weights then sum to 2
    // within an ulp, where computed in double they miss it by a few ulps).
    using Real = long double;
    for (int i = 0; i < half; ++i) {
        // Initial guess for the i-th largest root of P_n (A&S eq. 22.16.6), then Newton.
        Real x = std::cos(std::numbers::pi_v<Real> * (i + 0.75L) / (n + 0.5L));
        Real dp = 1.0L;
        for (int iter = 0; iter < 100; ++iter) {
            // Bonnet's recursion (k+1) P_{k+1} = (2k+1) x P_k - k P_{k-1}  (A&S eq. 22.7.10)
            Real p0 = 1.0L, p1 = x;
            for (int k = 1; k < n; ++k) {
                const Real p2 = ((2.0L * k + 1.0L) * x * p1 - k * p0) / (k + 1.0L);
                p0 = p1;
                p1 = p2;
            }
            // P_n'(x) = n (x P_n - P_{n-1}) / (x^2 - 1)  (A&S eq. 22.8.5)
            dp = n * (x * p1 - p0) / (x * x - 1.0L);
            const Real dx = p1 / dp;
            x -= dx;
            if (std::abs(dx) <= std::numeric_limits<Real>::epsilon() * 0.5L) {
                break;
            }
        }
        // w_i = 2 / ((1 - x_i^2) P_n'(x_i)^2)  (A&S eq. 25.4.29)
        const auto w = static_cast<double>(2.0L / ((1.0L - x * x) * dp * dp));
        rule.nodes[n - 1 - i] = static_cast<double>(x);
        rule.nodes[i] = -static_cast<double>(x);
        rule.weights[n - 1 - i] = w;
        rule.weights[i] = w;
    }
    if (n % 2 == 1) {
        rule.nodes[n / 2] = 0.0; // exact centre root of odd-order polynomials
    }
    return rule;
}

} // namespace geotraj::sim
