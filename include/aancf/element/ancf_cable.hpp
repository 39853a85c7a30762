#pragma once
/// @file ancf_cable.hpp
/// The planar gradient-deficient ANCF cable element (Gerstmayr & Shabana 2006; THEORY.md section 1).
///
/// Element vector e = [r_a; r_x,a; r_b; r_x,b] (8), reference length L, r(x) = S(x) e. Strain energy
/// U = 1/2 Int (EA eps^2 + EI kappa^2) dx, Kelvin-Voigt force
/// Q_d = -Int (EA C_a eps_dot deps/de + EI C_b kappa_dot dkappa/de) dx with the axial and bending times
/// C_a = damping_axial, C_b = damping_bending, exact tangents K = -dQ/de and D = -dQ/de_dot. The axial and
/// bending measures are policies (strain_measures.hpp). With EI = 0 (a pure cable) the bending term is
/// dropped, not evaluated (its curvature is undefined where r_x = 0).
///
///     aancf::ancf_cable_element<double> element(0.5, aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1));
///     element.internal_forces_and_tangents(e, e_dot, Q, K, D);     // Q = Q_e + Q_d
///
/// The tangents are analytic: each strain measure returns its gradient and Hessian in (r_x, r_xx), and
/// with B = dr_x/de (or [dr_x/de; dr_xx/de]) the chain rule gives deps/de = B^T grad and
/// d2eps/de2 = B^T H B exactly. Automatic differentiation of the same code would cost several times more
/// per element (bench/element_bench prints the cost of this path).
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include "aancf/element/quadrature.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/element/strain_measures.hpp"
#include "aancf/model/cable_properties.hpp"

namespace aancf {

/// Gauss points for the axial and the bending integral. Defaults 5 and 3: exact for the Green-Lagrange
/// axial energy density of a cubic (degree 8 integrand needs 5 points), and the usual reduced choice for
/// bending that established codes make.
struct quadrature_orders {
    int axial = 5;
    int bending = 3;
};

namespace detail {
/// A Gauss point on the unit element: weight w (summing to 1), and the shape derivatives with respect to
/// xi of S1, S2/L, S3, S4/L (first) and their second derivatives. An element of length L scales them by
/// (1/L, 1, 1/L, 1) and (1/L^2, 1/L, 1/L^2, 1/L) to get S_x and S_xx, and w by L.
template <class Scalar>
struct unit_gauss_point {
    Scalar weight;
    Eigen::Matrix<Scalar, 4, 1> d_xi, d_xi2;
};

/// The n-point table on the unit element, built once per order and shared by every element (so an
/// element holds two pointers, not its own points: the same data for elements of every length).
template <class Scalar>
const std::vector<unit_gauss_point<Scalar>>& unit_gauss_points(int order) {
    static std::mutex mutex;
    static std::array<std::unique_ptr<const std::vector<unit_gauss_point<Scalar>>>, 65> tables;
    const std::lock_guard<std::mutex> lock(mutex);
    auto& table = tables.at(static_cast<std::size_t>(order));
    if (!table) {
        const quadrature_rule<Scalar> rule = gauss_legendre_unit<Scalar>(order);
        auto points = std::make_unique<std::vector<unit_gauss_point<Scalar>>>();
        for (std::size_t i = 0; i < rule.size(); ++i) {
            const auto s = hermite_shape<Scalar>(rule.points[i], Scalar(1));  // on L = 1: d/dx = d/dxi
            points->push_back({rule.weights[i], s.dx, s.dxx});
        }
        table = std::move(points);
    }
    return *table;
}
}  // namespace detail

template <class Scalar = double, class AxialStrain = green_lagrange_strain, class Curvature = geometric_curvature>
class ancf_cable_element {
public:
    using scalar_type = Scalar;
    using axial_strain = AxialStrain;
    using curvature_measure = Curvature;
    using vector2 = Eigen::Matrix<Scalar, 2, 1>;
    using vector8 = Eigen::Matrix<Scalar, 8, 1>;
    using matrix8 = Eigen::Matrix<Scalar, 8, 8>;
    static constexpr int dofs = 8;

    /// An element of reference length `length` [m]. Throws std::invalid_argument on a non-positive or
    /// non-finite length, invalid properties or quadrature orders outside [1, 64].
    ancf_cable_element(Scalar length, const cable_properties<Scalar>& properties, quadrature_orders orders = {})
        : length_(length), properties_(properties), orders_(orders) {
        require_positive(length, "ancf_cable_element", "length", "m");
        properties.validate();
        require_parameter(orders.axial >= 1 && orders.axial <= 64, "ancf_cable_element", "quadrature_orders.axial",
                          "in [1, 64]", orders.axial);
        require_parameter(orders.bending >= 1 && orders.bending <= 64, "ancf_cable_element",
                          "quadrature_orders.bending", "in [1, 64]", orders.bending);
        axial_points_ = &detail::unit_gauss_points<Scalar>(orders.axial);
        bending_points_ = &detail::unit_gauss_points<Scalar>(orders.bending);
        const Scalar inverse = 1 / length;
        dx_scale_ << inverse, Scalar(1), inverse, Scalar(1);
        dxx_scale_ << inverse * inverse, inverse, inverse * inverse, inverse;
    }

    Scalar length() const { return length_; }
    const cable_properties<Scalar>& properties() const { return properties_; }
    quadrature_orders orders() const { return orders_; }

    /// Consistent mass matrix rho A L/420 [156 22L 54 -13L; ...] (x) I2 (THEORY.md section 1), exact.
    matrix8 mass_matrix() const {
        const Scalar L = length_;
        Eigen::Matrix<Scalar, 4, 4> m;
        m << 156, 22 * L, 54, -13 * L,          //
            22 * L, 4 * L * L, 13 * L, -3 * L * L,  //
            54, 13 * L, 156, -22 * L,            //
            -13 * L, -3 * L * L, -22 * L, 4 * L * L;
        m *= properties_.mass_per_length() * L / 420;
        matrix8 M = matrix8::Zero();
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) M(2 * i, 2 * j) = M(2 * i + 1, 2 * j + 1) = m(i, j);
        return M;
    }

    /// Gravity force Q_g = rho A L [1/2, L/12, 1/2, -L/12] (x) g, g in m/s^2.
    vector8 gravity_force(const vector2& g) const {
        const Scalar mass = properties_.mass_per_length() * length_;
        const Scalar weights[4] = {Scalar(0.5), length_ / 12, Scalar(0.5), -length_ / 12};
        vector8 Q;
        for (int k = 0; k < 4; ++k) Q.template segment<2>(2 * k) = mass * weights[k] * g;
        return Q;
    }

    /// r(x), x in [0, L] the material coordinate of the element.
    template <class E>
    vector2 position(const E& e, Scalar x) const { return interpolate(hermite_shape(x, length_).value, e); }
    /// r_x(x), the slope.
    template <class E>
    vector2 slope(const E& e, Scalar x) const { return interpolate(hermite_shape(x, length_).dx, e); }
    /// r_xx(x).
    template <class E>
    vector2 second_derivative(const E& e, Scalar x) const { return interpolate(hermite_shape(x, length_).dxx, e); }
    /// The element's bending measure (Curvature policy) at x [1/m].
    template <class E>
    Scalar curvature(const E& e, Scalar x) const {
        const auto s = hermite_shape(x, length_);
        return Curvature::template evaluate<Scalar>(interpolate(s.dx, e), interpolate(s.dxx, e)).value;
    }
    /// The element's axial strain (AxialStrain policy) at x [-].
    template <class E>
    Scalar axial_strain_at(const E& e, Scalar x) const {
        const vector2 a = slope(e, x);
        return AxialStrain::template evaluate<Scalar>(a, a).value;
    }

    /// Signed angle between the end tangents, phi = atan2(r_x(0) x r_x(L), r_x(0) . r_x(L)) [rad]
    /// (the paper's error criterion; the sign is the bending direction).
    template <class E>
    Scalar bending_angle(const E& e) const {
        using std::atan2;
        const vector2 a0 = e.template segment<2>(2), a1 = e.template segment<2>(6);
        return atan2(cross2(a0, a1), a0.dot(a1));
    }

    /// Strain energy U = 1/2 Int (EA eps^2 + EI kappa^2) dx [J].
    template <class E>
    Scalar strain_energy(const E& e) const {
        Scalar energy = energy_of<AxialStrain>(*axial_points_, properties_.axial_stiffness(), e);
        if (has_bending()) energy += energy_of<Curvature>(*bending_points_, properties_.bending_stiffness(), e);
        return energy;
    }

    /// Kinetic energy T = 1/2 e_dot^T M e_dot [J].
    template <class E>
    Scalar kinetic_energy(const E& e_dot) const {
        const vector8 v = e_dot;
        return v.dot(mass_matrix() * v) / 2;
    }

    /// Damping power -e_dot^T Q_d = Int (C_a EA eps_dot^2 + C_b EI kappa_dot^2) dx >= 0 [W].
    template <class E, class V>
    Scalar damping_power(const E& e, const V& e_dot) const {
        Scalar power =
            power_of<AxialStrain>(*axial_points_, properties_.axial_stiffness(), properties_.damping_axial, e, e_dot);
        if (has_bending())
            power += power_of<Curvature>(*bending_points_, properties_.bending_stiffness(), properties_.damping_bending,
                                         e, e_dot);
        return power;
    }

    /// Q = Q_e + Q_d, the elastic and Kelvin-Voigt forces (gravity is separate: gravity_force). With
    /// damping_power, also -e_dot^T Q_d (as damping_power(), at the same points, in the same pass) [W].
    template <class E, class V>
    void internal_forces(const E& e, const V& e_dot, vector8& Q, Scalar* damping_power = nullptr) const {
        Q.setZero();
        if (damping_power) *damping_power = 0;
        accumulate<AxialStrain, false>(*axial_points_, properties_.axial_stiffness(), properties_.damping_axial, e, e_dot,
                                       Q, nullptr, nullptr, 0, 1, damping_power);
        if (has_bending())
            accumulate<Curvature, false>(*bending_points_, properties_.bending_stiffness(), properties_.damping_bending, e,
                                         e_dot, Q, nullptr, nullptr, 0, 1, damping_power);
    }

    /// Q = Q_e + Q_d and the exact tangents K = -dQ/de, D = -dQ/de_dot.
    template <class E, class V>
    void internal_forces_and_tangents(const E& e, const V& e_dot, vector8& Q, matrix8& K, matrix8& D) const {
        Q.setZero();
        K.setZero();
        D.setZero();
        accumulate<AxialStrain, true>(*axial_points_, properties_.axial_stiffness(), properties_.damping_axial, e, e_dot,
                                      Q, &K, &D);
        if (has_bending())
            accumulate<Curvature, true>(*bending_points_, properties_.bending_stiffness(), properties_.damping_bending, e,
                                        e_dot, Q, &K, &D);
    }

    /// Q = Q_e + Q_d and the combination A = c_D D + c_K K in one pass (what an implicit integrator's
    /// iteration matrix needs; cheaper than forming K and D apart); damping_power as in internal_forces().
    template <class E, class V>
    void internal_forces_and_combined_tangent(const E& e, const V& e_dot, Scalar c_D, Scalar c_K, vector8& Q,
                                              matrix8& A, Scalar* damping_power = nullptr) const {
        forces_and_combined<false>(e, e_dot, c_D, c_K, Q, A, damping_power);
    }

    /// Q = Q_e + Q_d and the upper triangle of the symmetric part of c_D D + c_K K (what a symmetric solver
    /// reads; the strictly lower triangle of A is left unset): half the tangent's work. damping_power as
    /// in internal_forces().
    template <class E, class V>
    void internal_forces_and_symmetric_tangent(const E& e, const V& e_dot, Scalar c_D, Scalar c_K, vector8& Q,
                                               matrix8& A, Scalar* damping_power = nullptr) const {
        forces_and_combined<true>(e, e_dot, c_D, c_K, Q, A, damping_power);
    }

private:
    template <bool Symmetric, class E, class V>
    void forces_and_combined(const E& e, const V& e_dot, Scalar c_D, Scalar c_K, vector8& Q, matrix8& A,
                             Scalar* damping_power) const {
        Q.setZero();
        A.setZero();
        if (damping_power) *damping_power = 0;
        accumulate<AxialStrain, true, Symmetric>(*axial_points_, properties_.axial_stiffness(),
                                                 properties_.damping_axial, e, e_dot, Q, &A, nullptr, c_D, c_K,
                                                 damping_power);
        if (has_bending())
            accumulate<Curvature, true, Symmetric>(*bending_points_, properties_.bending_stiffness(),
                                                   properties_.damping_bending, e, e_dot, Q, &A, nullptr, c_D, c_K,
                                                   damping_power);
    }

    /// A quadrature point: its weight times L and the shape derivatives S_k,x and S_k,xx there.
    struct point {
        Scalar weight;
        Eigen::Matrix<Scalar, 4, 1> dx, dxx;
    };

    using unit_points = std::vector<detail::unit_gauss_point<Scalar>>;
    /// The point of this element's length from the shared unit table.
    point scaled(const detail::unit_gauss_point<Scalar>& u) const {
        return {u.weight * length_, u.d_xi.cwiseProduct(dx_scale_), u.d_xi2.cwiseProduct(dxx_scale_)};
    }

    /// The measure's variables at a point: (r_x) or (r_x, r_xx), and their rates from e_dot.
    /// The element vector as the 2 x 4 matrix of its nodal vectors [r_a, r_x,a, r_b, r_x,b], so that
    /// r_x = E S_x and r_xx = E S_xx.
    using nodal_matrix = Eigen::Matrix<Scalar, 2, 4>;
    template <class E>
    static nodal_matrix as_nodal_matrix(const E& e) {
        const vector8 v = e;
        return Eigen::Map<const nodal_matrix>(v.data());
    }

    template <int N>
    static Eigen::Matrix<Scalar, N, 1> variables_at(const point& p, const nodal_matrix& E) {
        Eigen::Matrix<Scalar, N, 1> out;
        out.template head<2>().noalias() = E * p.dx;
        if constexpr (N == 4) out.template tail<2>().noalias() = E * p.dxx;
        return out;
    }

    /// The measure evaluated at a point (b = r_xx is passed only to measures that use it).
    template <class Measure, bool WithHessian>
    static strain_evaluation<Scalar, Measure::arity> evaluate_measure(const point& p, const nodal_matrix& e) {
        const auto x = variables_at<Measure::arity>(p, e);
        if constexpr (Measure::arity == 4)
            return Measure::template evaluate<Scalar, WithHessian>(x.template head<2>(), x.template tail<2>());
        else
            return Measure::template evaluate<Scalar, WithHessian>(x, x);
    }

    template <class Measure, class E>
    Scalar energy_of(const unit_points& points, Scalar stiffness, const E& e_vector) const {
        const nodal_matrix e = as_nodal_matrix(e_vector);
        Scalar energy = 0;
        for (const auto& unit : points) {
            const point p = scaled(unit);
            const Scalar strain = evaluate_measure<Measure, false>(p, e).value;
            energy += p.weight * stiffness * strain * strain / 2;
        }
        return energy;
    }

    template <class Measure, class E, class V>
    Scalar power_of(const unit_points& points, Scalar stiffness, Scalar damping, const E& e_vector,
                    const V& e_dot_vector) const {
        constexpr int n = Measure::arity;
        const nodal_matrix e = as_nodal_matrix(e_vector), e_dot = as_nodal_matrix(e_dot_vector);
        Scalar power = 0;
        for (const auto& unit : points) {
            const point p = scaled(unit);
            const Scalar rate = evaluate_measure<Measure, false>(p, e).gradient.dot(variables_at<n>(p, e_dot));
            power += p.weight * stiffness * damping * rate * rate;
        }
        return power;
    }

    /// out += B^T M B with B = [S_x; S_xx] (x) I2 restricted to the measure's N variables, using the
    /// Kronecker structure: block (k, l) = sum_{alpha,beta} P_alpha,k P_beta,l M_alpha,beta (2 x 2 blocks).
    /// With UpperOnly (M symmetric), only the 2 x 2 blocks (k, l), k <= l, which hold the upper triangle.
    template <int N, bool UpperOnly = false>
    static void add_expanded(const point& p, const Eigen::Matrix<Scalar, N, N>& M, matrix8& out) {
        for (int l = 0; l < 4; ++l) {
            Eigen::Matrix<Scalar, 2, 2> column_a = p.dx(l) * M.template topLeftCorner<2, 2>();
            Eigen::Matrix<Scalar, 2, 2> column_b;
            if constexpr (N == 4) {
                column_a.noalias() += p.dxx(l) * M.template topRightCorner<2, 2>();
                column_b = p.dx(l) * M.template bottomLeftCorner<2, 2>() + p.dxx(l) * M.template bottomRightCorner<2, 2>();
            }
            for (int k = 0; k < (UpperOnly ? l + 1 : 4); ++k) {
                if constexpr (N == 4)
                    out.template block<2, 2>(2 * k, 2 * l) += p.dx(k) * column_a + p.dxx(k) * column_b;
                else
                    out.template block<2, 2>(2 * k, 2 * l) += p.dx(k) * column_a;
            }
        }
    }

    /// False for a pure cable (EI = 0), whose bending term is skipped.
    bool has_bending() const { return !(properties_.bending_stiffness() == Scalar(0)); }

    /// Adds one strain term at all its points. With x the measure's variables, g, H its gradient and
    /// Hessian in x, B = dx/de, g8 = B^T g, X the term's stiffness and C its damping time, the resultant
    /// s = X (eps + C eps_dot), eps_dot = g . x_dot:
    ///   Q -= w s g8,   K += w B^T [X g (g + C H x_dot)^T + s H] B,   D += w B^T [X C g g^T] B.
    /// With D == nullptr, K receives c_K K + c_D D instead. With power, w X C eps_dot^2 is added to it.
    /// With Symmetric (and D == nullptr), K receives the upper triangle (add_expanded's upper blocks) of the
    /// symmetric part of c_K K + c_D D: sym(g (g + C H x_dot)^T) = g g^T + C (g v^T + v g^T)/2, v = H x_dot.
    template <class Measure, bool WithTangents, bool Symmetric = false, class E, class V>
    void accumulate(const unit_points& points, Scalar stiffness, Scalar damping, const E& e_vector,
                    const V& e_dot_vector, vector8& Q, matrix8* K, matrix8* D, Scalar c_D = 0, Scalar c_K = 1,
                    Scalar* power = nullptr) const {
        constexpr int n = Measure::arity;
        const nodal_matrix e = as_nodal_matrix(e_vector), e_dot = as_nodal_matrix(e_dot_vector);
        Eigen::Map<nodal_matrix> force_matrix(Q.data());
        using vector_n = Eigen::Matrix<Scalar, n, 1>;
        using matrix_n = Eigen::Matrix<Scalar, n, n>;
        const Scalar C = damping;
        for (const auto& unit : points) {
            const point p = scaled(unit);
            const vector_n x_dot = variables_at<n>(p, e_dot);
            const auto ev = evaluate_measure<Measure, WithTangents>(p, e);
            const Scalar strain_rate = ev.gradient.dot(x_dot);
            const Scalar resultant = stiffness * (ev.value + C * strain_rate);
            if (power) *power += p.weight * stiffness * C * strain_rate * strain_rate;
            const vector_n force = (p.weight * resultant) * ev.gradient;  // per variable
            force_matrix.noalias() -= force.template head<2>() * p.dx.transpose();
            if constexpr (n == 4) force_matrix.noalias() -= force.template tail<2>() * p.dxx.transpose();
            if constexpr (WithTangents) {
                const matrix_n damp = (p.weight * stiffness * C) * ev.gradient * ev.gradient.transpose();
                matrix_n stiff;
                if constexpr (!Symmetric)
                    stiff = (p.weight * stiffness) * ev.gradient * (ev.gradient + C * (ev.hessian * x_dot)).transpose() +
                            (p.weight * resultant) * ev.hessian;
                if constexpr (Symmetric) {
                    const vector_n rate_term = (p.weight * stiffness * C) * (ev.hessian * x_dot);
                    const matrix_n symmetric_part = (p.weight * stiffness) * ev.gradient * ev.gradient.transpose() +
                                                    (rate_term * ev.gradient.transpose() +
                                                     ev.gradient * rate_term.transpose()) / 2 +
                                                    (p.weight * resultant) * ev.hessian;
                    add_expanded<n, true>(p, matrix_n(c_K * symmetric_part + c_D * damp), *K);
                } else if (D) {
                    add_expanded<n>(p, stiff, *K);
                    add_expanded<n>(p, damp, *D);
                } else {
                    add_expanded<n>(p, matrix_n(c_K * stiff + c_D * damp), *K);
                }
            }
        }
    }

    Scalar length_;
    cable_properties<Scalar> properties_;
    quadrature_orders orders_;
    const unit_points* axial_points_;    ///< shared (detail::unit_gauss_points)
    const unit_points* bending_points_;
    Eigen::Matrix<Scalar, 4, 1> dx_scale_, dxx_scale_;  ///< (1/L, 1, 1/L, 1), (1/L^2, 1/L, 1/L^2, 1/L)
};

}  // namespace aancf
