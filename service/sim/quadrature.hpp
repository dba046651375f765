// Gauss-Legendre quadrature: nodes and weights on [-1, 1], exact for polynomials up to
// degree 2n-1 (Abramowitz & Stegun 1964 eq. 25.4.29; Press et al., Numerical Recipes §4.6).
#pragma once

#include <cstddef>
#include <type_traits>
#include <vector>

namespace geotraj::sim {

struct GaussLegendre {
    std::vector<double> nodes;   // abscissae x_i in (-1, 1), ascending
    std::vector<double> weights; // w_i, summing to 2
};

// The n-point rule, 1 <= n <= 64, to machine precision; throws std::invalid_argument otherwise.
GaussLegendre gauss_legendre(int n);

// Integral of f over [a, b] with the rule: (b-a)/2 sum_i w_i f((a+b)/2 + (b-a)/2 x_i).
// F returns a double or a fixed-size Eigen vector (anything with + and scalar *).
template <class F> auto integrate(const GaussLegendre &rule, double a, double b, F &&f) {
    using Value = std::decay_t<decltype(f(a))>;
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    Value sum = rule.weights[0] * f(mid + half * rule.nodes[0]);
    for (std::size_t i = 1; i < rule.nodes.size(); ++i) {
        sum += rule.weights[i] * f(mid + half * rule.nodes[i]);
    }
    return Value(half * sum);
}

} // namespace geotraj::sim
