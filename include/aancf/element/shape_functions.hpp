#pragma once
/// @file shape_functions.hpp
/// Cubic Hermite shape functions of the gradient-deficient ANCF cable (THEORY.md section 1.1), planar or spatial:
///
///     S1 = 1 - 3xi^2 + 2xi^3,  S2 = L (xi - 2xi^2 + xi^3),  S3 = 3xi^2 - 2xi^3,  S4 = L (xi^3 - xi^2)
///
/// with xi = x/L. r(x) = sum_k S_k(x) e_k, where e_k are the 2- (or 3-) vectors r_a, r_x,a, r_b, r_x,b.
/// Derivatives are with respect to the material coordinate x (not xi).
#include <Eigen/Core>

namespace aancf {

/// The four scalar shape functions and their first and second x-derivatives at one point.
template <class Scalar>
struct hermite_shape_values {
    Eigen::Matrix<Scalar, 4, 1> value;  ///< S_k(x)
    Eigen::Matrix<Scalar, 4, 1> dx;     ///< dS_k/dx
    Eigen::Matrix<Scalar, 4, 1> dxx;    ///< d^2 S_k/dx^2
};

/// Shape functions of an element of reference length L at material coordinate x in [0, L].
template <class Scalar>
hermite_shape_values<Scalar> hermite_shape(Scalar x, Scalar L) {
    const Scalar xi = x / L, xi2 = xi * xi, xi3 = xi2 * xi;
    hermite_shape_values<Scalar> s;
    s.value << 1 - 3 * xi2 + 2 * xi3, L * (xi - 2 * xi2 + xi3), 3 * xi2 - 2 * xi3, L * (xi3 - xi2);
    s.dx << (-6 * xi + 6 * xi2) / L, 1 - 4 * xi + 3 * xi2, (6 * xi - 6 * xi2) / L, 3 * xi2 - 2 * xi;
    s.dxx << (-6 + 12 * xi) / (L * L), (-4 + 6 * xi) / L, (6 - 12 * xi) / (L * L), (6 * xi - 2) / L;
    return s;
}

/// hermite_shape(x, L).value alone (the same arithmetic, to the bit), where only the position is needed.
template <class Scalar>
Eigen::Matrix<Scalar, 4, 1> hermite_value(Scalar x, Scalar L) {
    const Scalar xi = x / L, xi2 = xi * xi, xi3 = xi2 * xi;
    return {1 - 3 * xi2 + 2 * xi3, L * (xi - 2 * xi2 + xi3), 3 * xi2 - 2 * xi3, L * (xi3 - xi2)};
}

/// hermite_shape(x, L).dx alone (the same arithmetic, to the bit), where only the slope is needed.
template <class Scalar>
Eigen::Matrix<Scalar, 4, 1> hermite_dx(Scalar x, Scalar L) {
    const Scalar xi = x / L, xi2 = xi * xi;
    return {(-6 * xi + 6 * xi2) / L, 1 - 4 * xi + 3 * xi2, (6 * xi - 6 * xi2) / L, 3 * xi2 - 2 * xi};
}

/// Evaluates sum_k w_k e_k for a weight 4-vector w (S, S_x or S_xx) and an element vector e of 4 Dim entries
/// (8 in the plane, 12 in space; Dim is read from e's compile-time size).
template <class Weights, class ElementVector>
Eigen::Matrix<typename ElementVector::Scalar, ElementVector::SizeAtCompileTime / 4, 1> interpolate(
    const Weights& w, const ElementVector& e) {
    constexpr int Dim = ElementVector::SizeAtCompileTime / 4;
    static_assert(Dim == 2 || Dim == 3, "interpolate: the element vector must have 8 or 12 entries (fixed size)");
    return w(0) * e.template segment<Dim>(0) + w(1) * e.template segment<Dim>(Dim) +
           w(2) * e.template segment<Dim>(2 * Dim) + w(3) * e.template segment<Dim>(3 * Dim);
}

}  // namespace aancf
