#pragma once
/// @file ancf_cable.hpp
/// The gradient-deficient ANCF cable element (Gerstmayr & Shabana 2006; THEORY.md section 1), planar
/// (Dim = 2, the default) or spatial (Dim = 3, docs/SPATIAL.md), one code for both.
///
/// Element vector e = [r_a; r_x,a; r_b; r_x,b] (4 Dim: 8 or 12), reference length L, r(x) = S(x) e. Strain energy
/// U = 1/2 Int (EA eps^2 + EI kappa^2) dx, Kelvin-Voigt force
/// Q_d = -Int (EA C_a eps_dot deps/de + EI C_b kappa_dot dkappa/de) dx with the axial and bending times
/// C_a = damping_axial, C_b = damping_bending, exact tangents K = -dQ/de and D = -dQ/de_dot. The axial and
/// bending measures are policies (strain_measures.hpp). With EI = 0 (a pure cable) the bending term is
/// dropped, not evaluated (its curvature is undefined where r_x = 0).
///
///     aancf::ancf_cable_element<double> element(0.5, aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1));
///     element.internal_forces_and_tangents(e, e_dot, Q, K, D);     // Q = Q_e + Q_d
///     aancf::spatial_cable_element<> cable3d(0.5, props);           // 12 coordinates, kappa a 3-vector
///
/// In space the curvature is the vector kappa = (r_x x r_xx)/|r_x|^p, the energy 1/2 EI |kappa|^2 (isotropic
/// bending, no torsion), and the bending damping acts on the rate properties.bending_damping_form names
/// (docs/SPATIAL.md sections 2 and 5): objective, P_delta kappa_dot (the rate of |kappa| where the cable is bent
/// beyond the curvature scale delta = properties.objective_damping_scale, zero under a rigid motion there, and
/// the global rate where it is straight), or global-rate, kappa_dot (established codes' form). In the plane the
/// element is, to the bit, what it always was.
///
/// The tangents are analytic: each strain measure returns its gradient and Hessian in (r_x, r_xx), and
/// with B = dr_x/de (or [dr_x/de; dr_xx/de]) the chain rule gives deps/de = B^T grad and
/// d2eps/de2 = B^T H B exactly. Automatic differentiation of the same code would cost several times more
/// per element (bench/element_bench prints the cost of this path).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products (the spatial curvature and its damping)
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/element/gauss_points.hpp"
#include "aancf/element/quadrature.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/element/strain_measures.hpp"
#include "aancf/model/cable_properties.hpp"

namespace aancf {

/// True if a measure's evaluation is vector-valued (the spatial curvature), i.e. has a `jacobian`.
template <class Evaluation, class = void>
struct is_vector_evaluation : std::false_type {};
template <class Evaluation>
struct is_vector_evaluation<Evaluation, std::void_t<decltype(std::declval<Evaluation>().jacobian)>> : std::true_type {};

template <class Scalar = double, class AxialStrain = green_lagrange_strain, class Curvature = geometric_curvature,
          int Dim = 2>
class ancf_cable_element {
    static_assert(Dim == 2 || Dim == 3, "ancf_cable_element: Dim must be 2 (planar) or 3 (spatial)");

public:
    using scalar_type = Scalar;
    using axial_strain = AxialStrain;
    using curvature_measure = Curvature;
    static constexpr int dimension = Dim;                ///< 2 or 3
    static constexpr int node_dofs = 2 * Dim;            ///< [r_j; r_x,j]
    static constexpr int dofs = 4 * Dim;                 ///< 8 or 12
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;  ///< a position, slope, force or gravity
    using element_vector = Eigen::Matrix<Scalar, dofs, 1>;
    using element_matrix = Eigen::Matrix<Scalar, dofs, dofs>;
    /// The curvature: a scalar in the plane, a vector in space.
    using curvature_type = std::conditional_t<Dim == 2, Scalar, space_vector>;
    /// The curvature the objective damping treats as straight, as an angle over the element: where both
    /// |kappa| L and delta L are below this [rad] (only with delta ~ 0: the unregularised form), the direction
    /// kappa/|kappa| is round-off (a straight element's r_xx is ~1e-16 of |r|/L^2), and the damped rate is
    /// kappa_dot itself. See docs/SPATIAL.md section 2.
    static constexpr double straight_angle = 1e-10;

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
        axial_points_ = detail::gauss_points<Scalar>(orders.axial, length);
        bending_points_ = detail::gauss_points<Scalar>(orders.bending, length);
    }

    /// Gives the element the reference length `length` [m] in place: the element made anew with that length, to
    /// the bit, except that its Gauss tables are its own (not the ones elements of equal length share), which the
    /// next set_length rescales without allocating: for an element whose length changes at every step, as the
    /// one at a winch (THEORY.md section 11.3). Throws std::invalid_argument as the constructor.
    void set_length(Scalar length) {
        require_positive(length, "ancf_cable_element", "length", "m");
        length_ = length;
        axial_points_ = own_table(own_axial_points_, orders_.axial, length);
        bending_points_ = own_table(own_bending_points_, orders_.bending, length);
    }

    Scalar length() const { return length_; }
    const cable_properties<Scalar>& properties() const { return properties_; }
    quadrature_orders orders() const { return orders_; }

    /// Consistent mass matrix rho A L/420 [156 22L 54 -13L; ...] (x) I_Dim (THEORY.md section 1.2), exact.
    element_matrix mass_matrix() const {
        const Scalar L = length_;
        Eigen::Matrix<Scalar, 4, 4> m;
        m << 156, 22 * L, 54, -13 * L,              //
            22 * L, 4 * L * L, 13 * L, -3 * L * L,  //
            54, 13 * L, 156, -22 * L,               //
            -13 * L, -3 * L * L, -22 * L, 4 * L * L;
        m *= properties_.mass_per_length() * L / 420;
        element_matrix M = element_matrix::Zero();
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j)
                for (int d = 0; d < Dim; ++d) M(Dim * i + d, Dim * j + d) = m(i, j);
        return M;
    }

    /// Gravity force Q_g = rho A L [1/2, L/12, 1/2, -L/12] (x) g, g in m/s^2.
    element_vector gravity_force(const space_vector& g) const {
        const Scalar mass = properties_.mass_per_length() * length_;
        const Scalar weights[4] = {Scalar(0.5), length_ / 12, Scalar(0.5), -length_ / 12};
        element_vector Q;
        for (int k = 0; k < 4; ++k) Q.template segment<Dim>(Dim * k) = mass * weights[k] * g;
        return Q;
    }

    /// r(x), x in [0, L] the material coordinate of the element.
    template <class E>
    space_vector position(const E& e, Scalar x) const {
        return interpolate(hermite_shape(x, length_).value, e);
    }
    /// r_x(x), the slope.
    template <class E>
    space_vector slope(const E& e, Scalar x) const {
        return interpolate(hermite_shape(x, length_).dx, e);
    }
    /// r_xx(x).
    template <class E>
    space_vector second_derivative(const E& e, Scalar x) const {
        return interpolate(hermite_shape(x, length_).dxx, e);
    }
    /// The element's bending measure (Curvature policy) at x [1/m]: a scalar in the plane, a vector in space.
    template <class E>
    curvature_type curvature(const E& e, Scalar x) const {
        const auto s = hermite_shape(x, length_);
        const space_vector a = interpolate(s.dx, e), b = interpolate(s.dxx, e);
        return Curvature::template evaluate<Scalar, false>(a, b).value;
    }
    /// The element's axial strain (AxialStrain policy) at x [-].
    template <class E>
    Scalar axial_strain_at(const E& e, Scalar x) const {
        const space_vector a = slope(e, x);
        return AxialStrain::template evaluate<Scalar>(a, a).value;
    }

    /// The angle between the end tangents [rad] (the paper's error criterion). In the plane it is signed,
    /// phi = atan2(r_x(0) x r_x(L), r_x(0) . r_x(L)), the sign the bending direction; in space it is
    /// atan2(|r_x(0) x r_x(L)|, r_x(0) . r_x(L)) >= 0, its direction given by bending_vector().
    template <class E>
    Scalar bending_angle(const E& e) const {
        using std::atan2;
        const space_vector a0 = e.template segment<Dim>(Dim), a1 = e.template segment<Dim>(3 * Dim);
        if constexpr (Dim == 2)
            return atan2(cross2(a0, a1), a0.dot(a1));
        else
            return atan2(a0.cross(a1).norm(), a0.dot(a1));
    }

    /// The turn of the tangent over the element [rad]: in the plane the signed angle (bending_angle()); in space
    /// the rotation vector phi n, n = r_x(0) x r_x(L) / |r_x(0) x r_x(L)| the normal of the element's bending
    /// plane (zero for a straight element). A planar motion in space gives (0, 0, phi) exactly.
    template <class E>
    curvature_type bending_vector(const E& e) const {
        if constexpr (Dim == 2) {
            return bending_angle(e);
        } else {
            using std::atan2;
            const space_vector a0 = e.template segment<3>(3), a1 = e.template segment<3>(9);
            const space_vector axis = a0.cross(a1);
            const Scalar sine = axis.norm();
            if (!(sine > 0)) return space_vector::Zero();
            return atan2(sine, a0.dot(a1)) * (axis / sine);  // (axis / sine)_z = +-1 exactly in a plane
        }
    }

    /// Strain energy U = 1/2 Int (EA eps^2 + EI kappa^2) dx [J].
    template <class E>
    Scalar strain_energy(const E& e) const {
        Scalar energy = energy_of<AxialStrain>(*axial_points_, properties_.axial_stiffness(), e);
        if (has_bending()) energy += energy_of<Curvature>(*bending_points_, properties_.bending_stiffness(), e);
        return energy;
    }

    /// dU/dL [J/m]: the change of the strain energy with the element's reference length at fixed nodal coordinates e
    /// (what the material that enters at a winch carries, THEORY.md section 11.3). The shapes scale with L: r_x and
    /// r_xx take the nodes' positions with factors 1/L and 1/L^2, their slopes with 1 and 1/L, so that differentiating
    /// the Gauss sums U = L sum_g w_g W gives dU/dL = (U + Q_r . e_r - Int W_,r_xx . r_xx dx) / L, Q_r the elastic
    /// force (-dU/de) on the positions; for a curvature linear in r_xx (strain_measures.hpp: linear_in_b) the last
    /// integral is 2 U_b, twice the bending energy, and the result is exact to round-off. Another curvature takes
    /// Richardson-extrapolated central differences over 1e-4 L and its half (a relative error of about 1e-12).
    template <class E>
    Scalar strain_energy_length_derivative(const E& e_vector) const {
        element_vector elastic_force;
        internal_forces(e_vector, element_vector::Zero().eval(), elastic_force);  // no rates: the elastic force
        return strain_energy_length_derivative(e_vector, elastic_force);
    }
    /// strain_energy_length_derivative with the elastic force Q = internal_forces(e, 0) already computed.
    template <class E>
    Scalar strain_energy_length_derivative(const E& e_vector, const element_vector& Q) const {
        if constexpr (curvature_is_linear_in_b) {
            const element_vector e = e_vector;
            Scalar positions_work = 0;
            for (int node = 0; node < 2; ++node)
                positions_work += Q.template segment<Dim>(2 * Dim * node).dot(e.template segment<Dim>(2 * Dim * node));
            const Scalar bending =
                has_bending() ? energy_of<Curvature>(*bending_points_, properties_.bending_stiffness(), e) : Scalar(0);
            return (strain_energy(e) + positions_work - 2 * bending) / length_;
        } else {
            ancf_cable_element probe = *this;
            const auto central = [&](Scalar h) {
                probe.set_length(length_ + h);
                const Scalar longer = probe.strain_energy(e_vector);
                probe.set_length(length_ - h);
                return (longer - probe.strain_energy(e_vector)) / (2 * h);
            };
            const Scalar h = Scalar(1e-4) * length_;
            return (4 * central(h / 2) - central(h)) / 3;
        }
    }

    /// Kinetic energy T = 1/2 e_dot^T M e_dot [J].
    template <class E>
    Scalar kinetic_energy(const E& e_dot) const {
        const element_vector v = e_dot;
        return v.dot(mass_matrix() * v) / 2;
    }

    /// Damping power -e_dot^T Q_d = Int (C_a EA eps_dot^2 + C_b EI kappa_dot^2) dx >= 0 [W] (in space kappa_dot^2
    /// is kappa_dot^T P_delta kappa_dot or |kappa_dot|^2, as the damping form says).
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
    void internal_forces(const E& e, const V& e_dot, element_vector& Q, Scalar* damping_power = nullptr) const {
        Q.setZero();
        if (damping_power) *damping_power = 0;
        accumulate<AxialStrain, false>(*axial_points_, properties_.axial_stiffness(), properties_.damping_axial, e,
                                       e_dot, Q, nullptr, nullptr, 0, 1, damping_power);
        if (has_bending())
            accumulate<Curvature, false>(*bending_points_, properties_.bending_stiffness(), properties_.damping_bending,
                                         e, e_dot, Q, nullptr, nullptr, 0, 1, damping_power);
    }

    /// Q = Q_e + Q_d and the exact tangents K = -dQ/de, D = -dQ/de_dot.
    template <class E, class V>
    void internal_forces_and_tangents(const E& e, const V& e_dot, element_vector& Q, element_matrix& K,
                                      element_matrix& D) const {
        Q.setZero();
        K.setZero();
        D.setZero();
        accumulate<AxialStrain, true>(*axial_points_, properties_.axial_stiffness(), properties_.damping_axial, e,
                                      e_dot, Q, &K, &D);
        if (has_bending())
            accumulate<Curvature, true>(*bending_points_, properties_.bending_stiffness(), properties_.damping_bending,
                                        e, e_dot, Q, &K, &D);
    }

    /// Q = Q_e + Q_d and the combination A = c_D D + c_K K in one pass (what an implicit integrator's
    /// iteration matrix needs; cheaper than forming K and D apart); damping_power as in internal_forces().
    template <class E, class V>
    void internal_forces_and_combined_tangent(const E& e, const V& e_dot, Scalar c_D, Scalar c_K, element_vector& Q,
                                              element_matrix& A, Scalar* damping_power = nullptr) const {
        forces_and_combined<false>(e, e_dot, c_D, c_K, Q, A, damping_power);
    }

    /// Q = Q_e + Q_d and the upper triangle of the symmetric part of c_D D + c_K K (what a symmetric solver
    /// reads; the strictly lower triangle of A is left unset): half the tangent's work. damping_power as
    /// in internal_forces(). In space, with the objective damping form, it includes the symmetric part of the
    /// turning of P_delta (docs/SPATIAL.md sections 2 and 5), bounded by 2 |kappa_dot|/delta; without it Newton
    /// converged slowly on a cable moving through a straight state (measured on S2).
    template <class E, class V>
    void internal_forces_and_symmetric_tangent(const E& e, const V& e_dot, Scalar c_D, Scalar c_K, element_vector& Q,
                                               element_matrix& A, Scalar* damping_power = nullptr) const {
        forces_and_combined<true>(e, e_dot, c_D, c_K, Q, A, damping_power);
    }

private:
    template <bool Symmetric, class E, class V>
    void forces_and_combined(const E& e, const V& e_dot, Scalar c_D, Scalar c_K, element_vector& Q, element_matrix& A,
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

    /// True if the curvature says it is linear in r_xx (strain_measures.hpp: linear_in_b).
    template <class C, class = void>
    struct linear_in_b_flag : std::false_type {};
    template <class C>
    struct linear_in_b_flag<C, std::enable_if_t<C::linear_in_b>> : std::true_type {};
    static constexpr bool curvature_is_linear_in_b = linear_in_b_flag<Curvature>::value;

    /// A quadrature point: its weight times L and the shape derivatives S_k,x and S_k,xx there.
    using point = detail::gauss_point<Scalar>;
    using point_table = detail::gauss_table<Scalar>;  ///< this element's points (detail::gauss_points)

    /// The measure's variables at a point: (r_x) or (r_x, r_xx), and their rates from e_dot.
    /// The element vector as the Dim x 4 matrix of its nodal vectors [r_a, r_x,a, r_b, r_x,b], so that
    /// r_x = E S_x and r_xx = E S_xx.
    using nodal_matrix = Eigen::Matrix<Scalar, Dim, 4>;
    /// The number of variables of a measure: its planar arity (2: r_x, 4: r_x and r_xx) in Dim dimensions.
    template <class Measure>
    static constexpr int variables_of = Measure::arity / 2 * Dim;
    template <class E>
    EIGEN_ALWAYS_INLINE static nodal_matrix as_nodal_matrix(const E& e) {
        const element_vector v = e;
        return Eigen::Map<const nodal_matrix>(v.data());
    }

    template <int N>
    EIGEN_ALWAYS_INLINE static Eigen::Matrix<Scalar, N, 1> variables_at(const point& p, const nodal_matrix& E) {
        Eigen::Matrix<Scalar, N, 1> out;
        out.template head<Dim>().noalias() = E * p.dx;
        if constexpr (N == 2 * Dim) out.template tail<Dim>().noalias() = E * p.dxx;
        return out;
    }

    /// The measure evaluated at a point (b = r_xx is passed only to measures that use it).
    template <class Measure, bool WithHessian>
    EIGEN_ALWAYS_INLINE static auto evaluate_measure(const point& p, const nodal_matrix& e) {
        constexpr int n = variables_of<Measure>;
        const auto x = variables_at<n>(p, e);
        const space_vector a = x.template head<Dim>();
        if constexpr (n == 2 * Dim) {
            const space_vector b = x.template tail<Dim>();
            return Measure::template evaluate<Scalar, WithHessian>(a, b);
        } else {
            return Measure::template evaluate<Scalar, WithHessian>(a, a);
        }
    }
    template <class Measure>
    static constexpr bool vector_valued = is_vector_evaluation<decltype(evaluate_measure<Measure, false>(
        std::declval<const point&>(), std::declval<const nodal_matrix&>()))>::value;

    template <class Measure, class E>
    Scalar energy_of(const point_table& points, Scalar stiffness, const E& e_vector) const {
        const nodal_matrix e = as_nodal_matrix(e_vector);
        Scalar energy = 0;
        for (const point& p : points) {
            const auto strain = evaluate_measure<Measure, false>(p, e).value;
            if constexpr (vector_valued<Measure>)
                energy += p.weight * stiffness * strain.squaredNorm() / 2;
            else
                energy += p.weight * stiffness * strain * strain / 2;
        }
        return energy;
    }

    template <class Measure, class E, class V>
    Scalar power_of(const point_table& points, Scalar stiffness, Scalar damping, const E& e_vector,
                    const V& e_dot_vector) const {
        constexpr int n = variables_of<Measure>;
        const nodal_matrix e = as_nodal_matrix(e_vector), e_dot = as_nodal_matrix(e_dot_vector);
        Scalar power = 0;
        for (const point& p : points) {
            const auto ev = evaluate_measure<Measure, false>(p, e);
            if constexpr (vector_valued<Measure>) {
                const damped_rate rate =
                    damped_rate_of<false>(ev.value, (ev.jacobian * variables_at<n>(p, e_dot)).eval());
                power += p.weight * stiffness * damping * rate.power_density;
            } else {
                const Scalar rate = ev.gradient.dot(variables_at<n>(p, e_dot));
                power += p.weight * stiffness * damping * rate * rate;
            }
        }
        return power;
    }

    /// out += B^T M B with B = [S_x; S_xx] (x) I_Dim restricted to the measure's N variables, using the
    /// Kronecker structure: block (k, l) = sum_{alpha,beta} P_alpha,k P_beta,l M_alpha,beta (Dim x Dim blocks).
    /// With UpperOnly (M symmetric), only the Dim x Dim blocks (k, l), k <= l, which hold the upper triangle.
    template <int N, bool UpperOnly = false>
    static void add_expanded(const point& p, const Eigen::Matrix<Scalar, N, N>& M, element_matrix& out) {
        using block = Eigen::Matrix<Scalar, Dim, Dim>;
        for (int l = 0; l < 4; ++l) {
            block column_a = p.dx(l) * M.template topLeftCorner<Dim, Dim>();
            block column_b;
            if constexpr (N == 2 * Dim) {
                column_a.noalias() += p.dxx(l) * M.template topRightCorner<Dim, Dim>();
                column_b = p.dx(l) * M.template bottomLeftCorner<Dim, Dim>() +
                           p.dxx(l) * M.template bottomRightCorner<Dim, Dim>();
            }
            for (int k = 0; k < (UpperOnly ? l + 1 : 4); ++k) {
                if constexpr (N == 2 * Dim)
                    out.template block<Dim, Dim>(Dim * k, Dim * l) += p.dx(k) * column_a + p.dxx(k) * column_b;
                else
                    out.template block<Dim, Dim>(Dim * k, Dim * l) += p.dx(k) * column_a;
            }
        }
    }

    /// The rate of the spatial curvature vector that the bending damping acts on (docs/SPATIAL.md sections 2 and 5),
    /// from kappa and kappa_dot = G x_dot: objective, u = P_delta kappa_dot with
    ///   P_delta = (kappa kappa^T + delta^2 I)/(|kappa|^2 + delta^2) = I - (|kappa|^2 I - kappa kappa^T)/s,
    ///   s = |kappa|^2 + delta^2,  u = kappa_dot - kappa x (kappa_dot x kappa)/s
    /// (delta = properties.objective_damping_scale; written so that in a plane, kappa || kappa_dot, u = kappa_dot
    /// to the bit); global-rate, or where both |kappa| L and delta L are <= straight_angle, u = kappa_dot, P = I.
    struct damped_rate {
        Eigen::Matrix<Scalar, 3, 1> rate;       ///< u
        Eigen::Matrix<Scalar, 3, 3> projector;  ///< P_delta = du/dkappa_dot (symmetric; only WithProjector)
        bool projected;                         ///< P = P_delta (else I)
        Scalar scale;                           ///< s = |kappa|^2 + delta^2 (if projected)
        Scalar power_density;                   ///< kappa_dot . u = kappa_dot^T P kappa_dot >= 0
    };
    /// WithProjector: also P (the tangents need it; the forces and the power do not: 3 % of a spatial Newton
    /// iteration was this 3 x 3 quotient).
    template <bool WithProjector>
    damped_rate damped_rate_of(const Eigen::Matrix<Scalar, 3, 1>& kappa,
                               const Eigen::Matrix<Scalar, 3, 1>& kappa_dot) const {
        using std::sqrt;
        damped_rate out;
        const Scalar squared = kappa.squaredNorm(), delta = properties_.objective_damping_scale;
        const Scalar magnitude = sqrt(squared);
        out.projected = properties_.bending_damping_form == damping_form::objective &&
                        (magnitude > delta ? magnitude : delta) * length_ > Scalar(straight_angle);
        if (out.projected) {
            out.scale = squared + delta * delta;
            out.rate = kappa_dot - kappa.cross(kappa_dot.cross(kappa)) / out.scale;
            if constexpr (WithProjector) {
                out.projector =
                    (kappa * kappa.transpose() - squared * Eigen::Matrix<Scalar, 3, 3>::Identity()) / out.scale;
                out.projector.diagonal().array() += Scalar(1);
            }
            out.power_density = kappa_dot.dot(out.rate);
        } else {
            out.scale = 0;
            if constexpr (WithProjector) out.projector.setIdentity();
            out.rate = kappa_dot;
            out.power_density = kappa_dot.squaredNorm();
        }
        return out;
    }

    /// The bending term in space, kappa a 3-vector with Jacobian G = dkappa/dx (3 x 6) and component Hessians
    /// H_i: with u the damped rate (damped_rate_of) and s = X (kappa + C u),
    ///   Q -= w G^T s (expanded),   D += w X C G^T P G,
    ///   K += w [X G^T (G + C du/dx) + sum_i s_i H_i],   du/dx = P R + (objective) T G,   R = [(H_i x_dot)^T]_i,
    ///   T = du/dkappa = [(kappa . kdot) I + kappa kdot^T - 2 u kappa^T] / s   (|T| <= 2 |kdot|/delta),
    /// T the turning of P_delta with kappa (in the Symmetric kernel its symmetric part, as for every term).
    /// Arguments as accumulate().
    template <class Measure, bool WithTangents, bool Symmetric, class E, class V>
    void accumulate_vector(const point_table& points, Scalar stiffness, Scalar damping, const E& e_vector,
                           const V& e_dot_vector, element_vector& Q, element_matrix* K, element_matrix* D, Scalar c_D,
                           Scalar c_K, Scalar* power) const {
        constexpr int n = variables_of<Measure>;
        static_assert(n == 6, "accumulate_vector: the spatial curvature has the 6 variables (r_x, r_xx)");
        using vector3 = Eigen::Matrix<Scalar, 3, 1>;
        using matrix3 = Eigen::Matrix<Scalar, 3, 3>;
        using vector_n = Eigen::Matrix<Scalar, n, 1>;
        using matrix_n = Eigen::Matrix<Scalar, n, n>;
        using jacobian_type = Eigen::Matrix<Scalar, 3, n>;
        const nodal_matrix e = as_nodal_matrix(e_vector), e_dot = as_nodal_matrix(e_dot_vector);
        Eigen::Map<nodal_matrix> force_matrix(Q.data());
        const Scalar C = damping;
        for (const point& p : points) {
            const vector_n x_dot = variables_at<n>(p, e_dot);
            const auto ev = evaluate_measure<Measure, WithTangents>(p, e);
            const jacobian_type& G = ev.jacobian;
            const vector3 kappa_dot = G * x_dot;
            const damped_rate u = damped_rate_of<WithTangents>(ev.value, kappa_dot);
            const vector3 resultant = stiffness * (ev.value + C * u.rate);
            if (power) *power += p.weight * stiffness * C * u.power_density;
            const vector_n force = p.weight * (G.transpose() * resultant);
            force_matrix.noalias() -= force.template head<Dim>() * p.dx.transpose();
            force_matrix.noalias() -= force.template tail<Dim>() * p.dxx.transpose();
            if constexpr (WithTangents) {
                const jacobian_type PG = u.projector * G;
                const matrix_n damp = (p.weight * stiffness * C) * G.transpose() * PG;
                jacobian_type rate_jacobian;  // du/dx
                for (int i = 0; i < 3; ++i)
                    rate_jacobian.row(i) = (ev.hessians[static_cast<std::size_t>(i)] * x_dot).transpose();
                rate_jacobian = (u.projector * rate_jacobian).eval();
                if (u.projected) {  // the turning of P_delta with kappa
                    const vector3& kappa = ev.value;
                    matrix3 turning = kappa * kappa_dot.transpose() - 2 * u.rate * kappa.transpose();
                    turning.diagonal().array() += kappa.dot(kappa_dot);
                    rate_jacobian.noalias() += (turning * G) / u.scale;
                }
                matrix_n curvature_hessian = resultant(0) * ev.hessians[0];
                curvature_hessian.noalias() += resultant(1) * ev.hessians[1];
                curvature_hessian.noalias() += resultant(2) * ev.hessians[2];
                const matrix_n elastic = (p.weight * stiffness) * G.transpose() * G + p.weight * curvature_hessian;
                const matrix_n rate_part = (p.weight * stiffness * C) * G.transpose() * rate_jacobian;
                if constexpr (Symmetric) {
                    add_expanded<n, true>(
                        p, matrix_n(c_K * (elastic + (rate_part + rate_part.transpose()) / 2) + c_D * damp), *K);
                } else if (D) {
                    add_expanded<n>(p, matrix_n(elastic + rate_part), *K);
                    add_expanded<n>(p, damp, *D);
                } else {
                    add_expanded<n>(p, matrix_n(c_K * (elastic + rate_part) + c_D * damp), *K);
                }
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
    void accumulate(const point_table& points, Scalar stiffness, Scalar damping, const E& e_vector,
                    const V& e_dot_vector, element_vector& Q, element_matrix* K, element_matrix* D, Scalar c_D = 0,
                    Scalar c_K = 1, Scalar* power = nullptr) const {
        if constexpr (vector_valued<Measure>) {
            accumulate_vector<Measure, WithTangents, Symmetric>(points, stiffness, damping, e_vector, e_dot_vector, Q,
                                                                K, D, c_D, c_K, power);
            return;
        } else {
            accumulate_scalar<Measure, WithTangents, Symmetric>(points, stiffness, damping, e_vector, e_dot_vector, Q,
                                                                K, D, c_D, c_K, power);
        }
    }

    /// accumulate() for a scalar measure (the axial strain, the planar curvature).
    template <class Measure, bool WithTangents, bool Symmetric, class E, class V>
    void accumulate_scalar(const point_table& points, Scalar stiffness, Scalar damping, const E& e_vector,
                           const V& e_dot_vector, element_vector& Q, element_matrix* K, element_matrix* D, Scalar c_D,
                           Scalar c_K, Scalar* power) const {
        constexpr int n = variables_of<Measure>;
        const nodal_matrix e = as_nodal_matrix(e_vector), e_dot = as_nodal_matrix(e_dot_vector);
        Eigen::Map<nodal_matrix> force_matrix(Q.data());
        using vector_n = Eigen::Matrix<Scalar, n, 1>;
        using matrix_n = Eigen::Matrix<Scalar, n, n>;
        const Scalar C = damping;
        for (const point& p : points) {
            const vector_n x_dot = variables_at<n>(p, e_dot);
            const auto ev = evaluate_measure<Measure, WithTangents>(p, e);
            const Scalar strain_rate = ev.gradient.dot(x_dot);
            const Scalar resultant = stiffness * (ev.value + C * strain_rate);
            if (power) *power += p.weight * stiffness * C * strain_rate * strain_rate;
            const vector_n force = (p.weight * resultant) * ev.gradient;  // per variable
            force_matrix.noalias() -= force.template head<Dim>().lazyProduct(p.dx.transpose());
            if constexpr (n == 2 * Dim)
                force_matrix.noalias() -= force.template tail<Dim>().lazyProduct(p.dxx.transpose());
            if constexpr (WithTangents) {
                const matrix_n damp = (p.weight * stiffness * C) * ev.gradient * ev.gradient.transpose();
                matrix_n stiff;
                if constexpr (!Symmetric)
                    stiff =
                        (p.weight * stiffness) * ev.gradient * (ev.gradient + C * (ev.hessian * x_dot)).transpose() +
                        (p.weight * resultant) * ev.hessian;
                if constexpr (Symmetric) {
                    const vector_n rate_term = (p.weight * stiffness * C) * (ev.hessian * x_dot);
                    const matrix_n symmetric_part =
                        (p.weight * stiffness) * ev.gradient * ev.gradient.transpose() +
                        (rate_term * ev.gradient.transpose() + ev.gradient * rate_term.transpose()) / 2 +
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
    std::shared_ptr<const point_table> axial_points_;  ///< shared by the elements of this length (detail::gauss_points)
    std::shared_ptr<const point_table> bending_points_;
    /// The tables set_length scales in place (null until it is called): held with the points above while no copy
    /// of the element shares them.
    std::shared_ptr<point_table> own_axial_points_, own_bending_points_;

    /// `own` scaled to `length`: in place if only this element holds it (here and in its points), else anew.
    static std::shared_ptr<const point_table> own_table(std::shared_ptr<point_table>& own, int order, Scalar length) {
        if (!own || own.use_count() > 2) own = std::make_shared<point_table>();
        detail::scale_gauss_table(order, length, *own);
        return own;
    }
};

/// The spatial cable (docs/SPATIAL.md): 6 coordinates per node, the curvature a 3-vector.
template <class Scalar = double, class AxialStrain = green_lagrange_strain, class Curvature = geometric_curvature>
using spatial_cable_element = ancf_cable_element<Scalar, AxialStrain, Curvature, 3>;

}  // namespace aancf
