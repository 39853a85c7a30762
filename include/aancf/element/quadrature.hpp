#pragma once
/// @file quadrature.hpp
/// Gauss-Legendre rules on the unit interval [0, 1] (THEORY.md section 1.5: one rule per term of the element).
///
///     const auto rule = aancf::gauss_legendre_unit<double>(5);   // exact for polynomials of degree 9
///     double integral = 0; for (std::size_t i = 0; i < rule.size(); ++i) integral += rule.weights[i] *
///         f(rule.points[i]);
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace aancf {

/// Points in [0, 1] and weights summing to 1; an n-point rule integrates degree 2n-1 exactly.
template <class Scalar>
struct quadrature_rule {
    std::vector<Scalar> points;
    std::vector<Scalar> weights;
    std::size_t size() const { return points.size(); }
};

/// The n-point Gauss-Legendre rule mapped to [0, 1]. The roots of P_n are found by Newton's method in
/// long double (Golub-Welsch is not needed at these orders) and then converted to Scalar.
template <class Scalar>
quadrature_rule<Scalar> gauss_legendre_unit(int n) {
    if (n < 1 || n > 64)
        throw std::invalid_argument("gauss_legendre_unit: number of points must be in [1, 64], got " +
                                    std::to_string(n));
    using real = long double;
    const real pi = 3.141592653589793238462643383279502884L;
    quadrature_rule<Scalar> rule;
    rule.points.resize(n);
    rule.weights.resize(n);
    for (int i = 0; i < (n + 1) / 2; ++i) {
        real z = std::cos(pi * (i + 0.75L) / (n + 0.5L));  // Tricomi's initial guess
        real derivative = 0;
        for (int iteration = 0; iteration < 100; ++iteration) {
            real p_previous = 0, p = 1;  // P_{k-1}, P_k by the three-term recurrence
            for (int k = 1; k <= n; ++k) {
                const real p_next = ((2 * k - 1) * z * p - (k - 1) * p_previous) / k;
                p_previous = p;
                p = p_next;
            }
            derivative = n * (z * p - p_previous) / (z * z - 1);
            const real step = p / derivative;
            z -= step;
            if (std::fabs(step) < 1e-19L) break;
        }
        {  // one more evaluation for the derivative at the converged root
            real p_previous = 0, p = 1;
            for (int k = 1; k <= n; ++k) {
                const real p_next = ((2 * k - 1) * z * p - (k - 1) * p_previous) / k;
                p_previous = p;
                p = p_next;
            }
            derivative = n * (z * p - p_previous) / (z * z - 1);
        }
        const real weight = 2 / ((1 - z * z) * derivative * derivative);
        // map [-1, 1] -> [0, 1]: x = (1 + z)/2, w -> w/2
        rule.points[i] = static_cast<Scalar>((1 - z) / 2);
        rule.points[n - 1 - i] = static_cast<Scalar>((1 + z) / 2);
        rule.weights[i] = rule.weights[n - 1 - i] = static_cast<Scalar>(weight / 2);
    }
    return rule;
}

}  // namespace aancf
