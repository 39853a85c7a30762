#pragma once
/// @file strain_measures.hpp
/// Strain measures of the ANCF cable as policies (THEORY.md section 1.3; in space section 7.1, docs/SPATIAL.md).
///
/// A strain measure is a function of the slope a = r_x and, for bending, of b = r_xx. Each policy gives
/// its value, gradient and Hessian with respect to the variables it depends on: `arity` = 2 means
/// (a) only, `arity` = 4 means (a, b) stacked, counted in the plane; in space (a, b are 3-vectors) the
/// variables are 3 or 6. The element chains these to the nodal coordinates, so a new measure is a new type
/// with this interface, never a branch in the element.
///
/// An axial measure is a scalar in both dimensions (evaluate for 2- and for 3-vectors). The curvature is a
/// scalar in the plane (the 2D cross product) and a vector in space, kappa = (a x b)/|a|^p: its 3D evaluate
/// returns a vector_strain_evaluation (value, Jacobian and one Hessian per component).
///
/// A curvature may declare `static constexpr bool linear_in_b = true` when its value is linear in b (both below
/// are): the element then has the exact derivative of its strain energy with its length in closed form
/// (ancf_cable_element::strain_energy_length_derivative); without it the element takes differences.
///
///     auto eval = aancf::green_lagrange_strain::evaluate<double>(r_x, r_xx);   // eval.value, .gradient, .hessian
///     auto k3 = aancf::geometric_curvature::evaluate<double>(a3, b3);         // k3.value (3), .jacobian (3 x 6)
#include <Eigen/Core>
#include <array>
#include <cmath>

namespace aancf {

/// Value, gradient and Hessian of a strain measure with respect to its `Arity` variables (the Hessian is
/// left unset when a policy's evaluate<Scalar, false> is asked for value and gradient only).
template <class Scalar, int Arity>
struct strain_evaluation {
    Scalar value;
    Eigen::Matrix<Scalar, Arity, 1> gradient;
    Eigen::Matrix<Scalar, Arity, Arity> hessian;
};

/// Value, Jacobian and component Hessians of a vector-valued measure (the spatial curvature vector) with
/// respect to its `Arity` variables (the Hessians are left unset when evaluate<Scalar, false> is asked).
template <class Scalar, int Components, int Arity>
struct vector_strain_evaluation {
    Eigen::Matrix<Scalar, Components, 1> value;
    Eigen::Matrix<Scalar, Components, Arity> jacobian;
    std::array<Eigen::Matrix<Scalar, Arity, Arity>, Components> hessians;
};

/// 2D cross product a x b = a1 b2 - a2 b1.
template <class Scalar>
EIGEN_ALWAYS_INLINE Scalar cross2(const Eigen::Matrix<Scalar, 2, 1>& a, const Eigen::Matrix<Scalar, 2, 1>& b) {
    return a(0) * b(1) - a(1) * b(0);
}

/// Axial Green-Lagrange strain eps = (r_x . r_x - 1)/2 (Gerstmayr & Shabana 2006, ref. [7]; Chrono).
/// The default: it is the paper's element.
struct green_lagrange_strain {
    static constexpr int arity = 2;
    static constexpr const char* name = "green";
    template <class Scalar, bool WithHessian = true>
    EIGEN_ALWAYS_INLINE static strain_evaluation<Scalar, 2> evaluate(const Eigen::Matrix<Scalar, 2, 1>& a,
                                                                     const Eigen::Matrix<Scalar, 2, 1>& /*b*/) {
        return {(a.squaredNorm() - 1) / 2, a, Eigen::Matrix<Scalar, 2, 2>::Identity()};
    }
    /// The same in space.
    template <class Scalar, bool WithHessian = true>
    EIGEN_ALWAYS_INLINE static strain_evaluation<Scalar, 3> evaluate(const Eigen::Matrix<Scalar, 3, 1>& a,
                                                                     const Eigen::Matrix<Scalar, 3, 1>& /*b*/) {
        return {(a.squaredNorm() - 1) / 2, a, Eigen::Matrix<Scalar, 3, 3>::Identity()};
    }
};

/// Axial engineering strain eps = |r_x| - 1 (Gerstmayr & Irschik 2008, ref. [8]; Exudyn).
struct engineering_strain {
    static constexpr int arity = 2;
    static constexpr const char* name = "engineering";
    template <class Scalar, bool WithHessian = true>
    EIGEN_ALWAYS_INLINE static strain_evaluation<Scalar, 2> evaluate(const Eigen::Matrix<Scalar, 2, 1>& a,
                                                                     const Eigen::Matrix<Scalar, 2, 1>& /*b*/) {
        return of<Scalar, WithHessian, 2>(a);
    }
    /// The same in space.
    template <class Scalar, bool WithHessian = true>
    EIGEN_ALWAYS_INLINE static strain_evaluation<Scalar, 3> evaluate(const Eigen::Matrix<Scalar, 3, 1>& a,
                                                                     const Eigen::Matrix<Scalar, 3, 1>& /*b*/) {
        return of<Scalar, WithHessian, 3>(a);
    }

private:
    template <class Scalar, bool WithHessian, int Dim>
    EIGEN_ALWAYS_INLINE static strain_evaluation<Scalar, Dim> of(const Eigen::Matrix<Scalar, Dim, 1>& a) {
        using std::sqrt;
        const Scalar norm = sqrt(a.squaredNorm());
        const Eigen::Matrix<Scalar, Dim, 1> unit = a / norm;
        strain_evaluation<Scalar, Dim> out{norm - 1, unit, {}};
        if constexpr (WithHessian)
            out.hessian = (Eigen::Matrix<Scalar, Dim, Dim>::Identity() - unit * unit.transpose()) / norm;
        return out;
    }
};

namespace detail {
/// g^-m, g^(-m-1), g^(-m-2) for m = TwiceM / 2 in {1, 3/2}, with a single division. For m = 3/2,
/// g^-3/2 = sqrt(g) g^-2: the square root and the division do not wait for each other (sqrt(1/g) would wait
/// for the division; measured, the planar element's forces take 4-8 % less time).
template <int TwiceM, class Scalar>
EIGEN_ALWAYS_INLINE std::array<Scalar, 3> inverse_powers(Scalar g) {
    using std::sqrt;
    const Scalar inverse_g = 1 / g;  // the only division
    Scalar g_m;                      // g^-m
    if constexpr (TwiceM == 2)
        g_m = inverse_g;
    else
        g_m = sqrt(g) * (inverse_g * inverse_g);
    const Scalar g_m1 = g_m * inverse_g;
    return {g_m, g_m1, g_m1 * inverse_g};
}

/// kappa = (a x b) / |a|^(2m): m = 3/2 gives the geometric curvature, m = 1 the material one.
/// With c = a x b and g = a.a (both derivatives are exact; kappa is linear in b, so H_bb = 0):
///   dk/da = g^-m c_a - 2m c g^(-m-1) a,            c_a = (b2, -b1)
///   dk/db = g^-m c_b,                               c_b = (-a2, a1)
///   H_aa  = -2m g^(-m-1) (c_a a^T + a c_a^T) + 4m(m+1) c g^(-m-2) a a^T - 2m c g^(-m-1) I
///   H_ab  = g^-m J - 2m g^(-m-1) a c_b^T,           J = [0 1; -1 0]
template <int TwiceM, bool WithHessian, class Scalar>
EIGEN_ALWAYS_INLINE strain_evaluation<Scalar, 4> power_curvature(const Eigen::Matrix<Scalar, 2, 1>& a,
                                                                 const Eigen::Matrix<Scalar, 2, 1>& b) {
    static_assert(TwiceM == 2 || TwiceM == 3, "power_curvature: m must be 1 or 3/2");
    const Scalar m = Scalar(TwiceM) / 2;
    using vec2 = Eigen::Matrix<Scalar, 2, 1>;
    using mat2 = Eigen::Matrix<Scalar, 2, 2>;
    const Scalar c = cross2(a, b);
    const auto [g_m, g_m1, g_m2] = inverse_powers<TwiceM>(a.squaredNorm());
    const vec2 c_a(b(1), -b(0)), c_b(-a(1), a(0));
    mat2 J;
    J << 0, 1, -1, 0;
    strain_evaluation<Scalar, 4> out;
    out.value = c * g_m;
    out.gradient.template head<2>() = g_m * c_a - 2 * m * c * g_m1 * a;
    out.gradient.template tail<2>() = g_m * c_b;
    if constexpr (!WithHessian) return out;
    const mat2 h_aa = -2 * m * g_m1 * (c_a * a.transpose() + a * c_a.transpose()) +
                      4 * m * (m + 1) * c * g_m2 * (a * a.transpose()) - 2 * m * c * g_m1 * mat2::Identity();
    const mat2 h_ab = g_m * J - 2 * m * g_m1 * a * c_b.transpose();
    out.hessian.template topLeftCorner<2, 2>() = h_aa;
    out.hessian.template topRightCorner<2, 2>() = h_ab;
    out.hessian.template bottomLeftCorner<2, 2>() = h_ab.transpose();
    out.hessian.template bottomRightCorner<2, 2>().setZero();
    return out;
}

/// The spatial curvature vector kappa = (a x b) / |a|^(2m) (docs/SPATIAL.md section 1), c = a x b, g = a.a.
/// Component i: c_i = a . (b x e_i) = b . (e_i x a), so with alpha_i = b x e_i and beta_i = e_i x a
/// (the planar formulas of power_curvature are the case i = z):
///   dk_i/da = g^-m alpha_i - 2m c_i g^(-m-1) a,     dk_i/db = g^-m beta_i
///   H_aa,i  = -2m g^(-m-1) (alpha_i a^T + a alpha_i^T) + 4m(m+1) c_i g^(-m-2) a a^T - 2m c_i g^(-m-1) I
///   H_ab,i  = -g^-m [e_i]x - 2m g^(-m-1) a beta_i^T,  H_bb,i = 0     ([v]x w = v x w)
template <int TwiceM, bool WithHessian, class Scalar>
EIGEN_ALWAYS_INLINE vector_strain_evaluation<Scalar, 3, 6> power_curvature_vector(
    const Eigen::Matrix<Scalar, 3, 1>& a, const Eigen::Matrix<Scalar, 3, 1>& b) {
    static_assert(TwiceM == 2 || TwiceM == 3, "power_curvature_vector: m must be 1 or 3/2");
    const Scalar m = Scalar(TwiceM) / 2;
    using vec3 = Eigen::Matrix<Scalar, 3, 1>;
    using mat3 = Eigen::Matrix<Scalar, 3, 3>;
    const vec3 c = a.cross(b);
    const auto [g_m, g_m1, g_m2] = inverse_powers<TwiceM>(a.squaredNorm());
    vector_strain_evaluation<Scalar, 3, 6> out;
    out.value = g_m * c;
    for (int i = 0; i < 3; ++i) {
        const vec3 unit = vec3::Unit(i);
        const vec3 alpha = b.cross(unit), beta = unit.cross(a);
        out.jacobian.row(i).template head<3>() = (g_m * alpha - 2 * m * c(i) * g_m1 * a).transpose();
        out.jacobian.row(i).template tail<3>() = (g_m * beta).transpose();
        if constexpr (WithHessian) {
            mat3 skew;  // [e_i]x
            skew << 0, -unit(2), unit(1), unit(2), 0, -unit(0), -unit(1), unit(0), 0;
            const mat3 h_aa = -2 * m * g_m1 * (alpha * a.transpose() + a * alpha.transpose()) +
                              4 * m * (m + 1) * c(i) * g_m2 * (a * a.transpose()) -
                              2 * m * c(i) * g_m1 * mat3::Identity();
            const mat3 h_ab = -g_m * skew - 2 * m * g_m1 * a * beta.transpose();
            auto& h = out.hessians[static_cast<std::size_t>(i)];
            h.template topLeftCorner<3, 3>() = h_aa;
            h.template topRightCorner<3, 3>() = h_ab;
            h.template bottomLeftCorner<3, 3>() = h_ab.transpose();
            h.template bottomRightCorner<3, 3>().setZero();
        }
    }
    return out;
}
}  // namespace detail

/// Geometric curvature kappa = (r_x x r_xx)/|r_x|^3 (ref. [7]); the default, the paper's element.
struct geometric_curvature {
    static constexpr int arity = 4;
    static constexpr const char* name = "geometric";
    static constexpr bool linear_in_b = true;  ///< kappa = (a x b)/|a|^p
    template <class Scalar, bool WithHessian = true>
    EIGEN_ALWAYS_INLINE static strain_evaluation<Scalar, 4> evaluate(const Eigen::Matrix<Scalar, 2, 1>& a,
                                                                     const Eigen::Matrix<Scalar, 2, 1>& b) {
        return detail::power_curvature<3, WithHessian>(a, b);
    }
    /// The curvature vector (r_x x r_xx)/|r_x|^3 in space.
    template <class Scalar, bool WithHessian = true>
    EIGEN_ALWAYS_INLINE static vector_strain_evaluation<Scalar, 3, 6> evaluate(const Eigen::Matrix<Scalar, 3, 1>& a,
                                                                               const Eigen::Matrix<Scalar, 3, 1>& b) {
        return detail::power_curvature_vector<3, WithHessian>(a, b);
    }
};

/// Material curvature K = (r_x x r_xx)/|r_x|^2 = d(theta)/dx, theta = atan2(r_x) (ref. [8]; Exudyn).
struct material_curvature {
    static constexpr int arity = 4;
    static constexpr const char* name = "material";
    static constexpr bool linear_in_b = true;  ///< kappa = (a x b)/|a|^p
    template <class Scalar, bool WithHessian = true>
    EIGEN_ALWAYS_INLINE static strain_evaluation<Scalar, 4> evaluate(const Eigen::Matrix<Scalar, 2, 1>& a,
                                                                     const Eigen::Matrix<Scalar, 2, 1>& b) {
        return detail::power_curvature<2, WithHessian>(a, b);
    }
    /// The curvature vector (r_x x r_xx)/|r_x|^2 in space.
    template <class Scalar, bool WithHessian = true>
    EIGEN_ALWAYS_INLINE static vector_strain_evaluation<Scalar, 3, 6> evaluate(const Eigen::Matrix<Scalar, 3, 1>& a,
                                                                               const Eigen::Matrix<Scalar, 3, 1>& b) {
        return detail::power_curvature_vector<2, WithHessian>(a, b);
    }
};

}  // namespace aancf
