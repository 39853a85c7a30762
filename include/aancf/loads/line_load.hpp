#pragma once
/// @file line_load.hpp
/// The line-load concept: a load integrated along the cable from the local state at each point, as gravity,
/// the distributed loads (distributed_load.hpp), and the fluid and ground loads of a cable in water or on the
/// sea bed (drag, buoyancy, added mass, contact) are. A new load is a new type that meets the requirements
/// below, added with cable_problem::add_line_load; the problem is not edited for it.
///
/// At a point of material coordinate s and time t the load reads a cable_point (r, r_x, r_dot, r_x_dot) and
/// gives a line_force: the generalised force per unit reference length on the position and on the slope, whose
/// virtual work is dW = Int (f.position . dr + f.slope . dr_x) ds. The problem integrates it element by
/// element with the shapes S_k of THEORY.md section 1 (r = sum_k S_k e_k):
///     Q_e,k = Int_e (S_k f.position + S_k,x f.slope) ds,
/// at Gauss points (integrate_line_load below), and multiplies the result by its load factor as every load.
///
/// Requirements on a line-load type L, for the problem's Scalar and Dim (2 planar, 3 spatial), `p` a
/// const cable_point<Scalar, Dim>&:
///   l.force(p, f)              REQUIRED unless the load has a mass (below). Fills the line_force<Scalar, Dim>& f
///                              (both parts) [N/m, N].
///   l.stiffness(p, K)          optional. K = -d(f.position, f.slope)/d(r, r_x), a line_tangent<Scalar, Dim>&
///                              (2 Dim x 2 Dim, rows and columns [position; slope]); exact where the force is
///                              smooth, so that Newton keeps its quadratic convergence. Without it the load
///                              adds nothing to the iteration matrix (right for a dead load).
///   l.damping(p, D)            optional. D = -d(f.position, f.slope)/d(r_dot, r_x_dot), as K.
///   l.symmetric_tangent()      optional. True if K and D are symmetric (a potential's Hessian, an isotropic
///                              damping): a load with a tangent and without it is taken as non-symmetric, so
///                              that cable_problem::has_follower_loads() says the iteration matrix is not
///                              symmetric (a symmetric solver then works with its symmetric part).
///   l.potential(p)             optional. The potential energy per unit length V [J/m], with f = -dV/d(r, r_x)
///                              (a conservative load: gravity, a spring foundation); the energy balance adds
///                              Int V ds (cable_problem::line_load_potential).
///   l.dissipated_power(p)      optional. The power the load takes out per unit length [W/m], >= 0 (drag);
///                              -f . (r_dot, r_x_dot), which a current driving a drag makes negative.
///   l.mass(p, Ma)              optional. The mass per unit reference length the load adds on the acceleration of
///                              the position, a line_mass<Scalar, Dim>& (Dim x Dim) [kg/m], symmetric and positive
///                              semi-definite: a fluid's added mass (added_mass.hpp). It may depend on s, r and
///                              r_x but not on the time or the rates (p.t and the rates are zero when it is
///                              called): the problem's mass matrix becomes M(q) = M_cable + Int S^T Ma S ds
///                              (integrate_line_load_mass; THEORY.md section 10.6), which enters the inertia of
///                              the stepper, its iteration matrix (c_M M(q); the derivative of M(q) q_dd with
///                              respect to q is left out), the consistent start and the kinetic energy. It is
///                              not scaled by the load factor (a mass is not a load). A load with a mass need
///                              not have a force.
///   l.mass_power(p)            optional, with mass(). -1/2 r_dot^T (dMa/dt) r_dot [W/m]: what the change of Ma
///                              with the configuration takes out of the energy balance T + V at a rate r_dot
///                              (the equation M(q) q_dd = Q has dT/dt = q_dot^T Q + 1/2 q_dot^T M_dot q_dot);
///                              the balance adds its time integral as it does the dissipated power.
///   l.quadrature_points()      optional. Gauss points per element; 4 if absent (exact for a force linear in
///                              r and r_x: S_k times a cubic, degree 6).
///   l.range()                  optional. The interval [start, end] of s that the load acts on, a
///                              std::pair<Scalar, Scalar> [m]; the whole cable if absent.
///   l.vanishes_on(hull)        optional. True only if every part of the load above (force, tangents, potential,
///                              powers, mass) is exactly zero at every point whose position lies in the convex
///                              hull of the element's control points, an element_hull<Scalar, Dim> (below),
///                              whatever its slope and rates: a seabed above which the whole element lies. The
///                              problem then skips the element's integration, which gives those zeros; the
///                              load keeps the margin for the round-off of the positions at the Gauss points
///                              (element_hull::scale). Without it every element is integrated.
///   l.smooth_on(hull)          optional, with l.smooth_quadrature_points() (an int). True only if the load has
///                              no edge on the element of that hull (a contact that touches every point of it),
///                              so that its integrand is smooth there and the element is integrated with
///                              smooth_quadrature_points() Gauss points instead of quadrature_points(): fewer,
///                              where the extra points serve the edge at which a contact starts or ends inside an
///                              element (THEORY.md section 10.4). Without it every element takes
///                              quadrature_points().
///   l.save_state(out), l.load_state(in)  optional, both or neither: state for checkpoints, as the adaptivity
///                              policies' (adaptivity/policy_state.hpp).
/// A dead load (one that does not depend on the state) may give its exact consistent element force instead of
/// point values, which the problem then computes once per mesh and uses in place of the Gauss integration:
///   l.add_reference_force(element, start, length, Qe)  adds the consistent force of the element (on
///                              [start, start + length] of s) at time factor 1
///                              into Qe (a template parameter `Out&& Qe`: a segment of 4 Dim entries of the
///                              cable's vector, into which it adds in place so that nodes shared by two
///                              elements sum as a global assembly does);
///   l.time_factor(t)           optional. The factor f(t) on that cached force (a constant load without it).
/// force() must still be given: the generic test (tests/loads/line_loads.test.cpp) checks the exact force
/// against the integral of the point values, and the tangents against finite differences of force().
///
///     struct linear_drag {   // f = -c r_dot [N/m per m/s], a user's load in the user's header
///         double c;
///         void force(const aancf::cable_point<double, 2>& p, aancf::line_force<double, 2>& f) const {
///             f.position = -c * p.r_dot;
///             f.slope.setZero();
///         }
///         void damping(const aancf::cable_point<double, 2>&, aancf::line_tangent<double, 2>& D) const {
///             D.setZero();
///             D.topLeftCorner<2, 2>().diagonal().setConstant(c);
///         }
///         double dissipated_power(const aancf::cable_point<double, 2>& p) const { return c * p.r_dot.squaredNorm(); }
///     };
///     cable.add_line_load(linear_drag{0.5});
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/adaptivity/policy_state.hpp"
#include "aancf/element/quadrature.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// The local state of the cable at one point, what a line load reads.
template <class Scalar, int Dim>
struct cable_point {
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    Scalar s = 0;          ///< material coordinate [m]
    Scalar t = 0;          ///< time [s]
    space_vector r;        ///< position [m]
    space_vector r_x;      ///< slope [-] (its length is the stretch)
    space_vector r_dot;    ///< velocity [m/s]
    space_vector r_x_dot;  ///< rate of the slope [1/s]
};

/// A line load's value at a point: the generalised force per unit reference length on the position [N/m]
/// and on the slope [N] (dW = f.position . dr + f.slope . dr_x per unit length).
template <class Scalar, int Dim>
struct line_force {
    Eigen::Matrix<Scalar, Dim, 1> position;
    Eigen::Matrix<Scalar, Dim, 1> slope;
};

/// A line load's mass per unit reference length at a point, on the acceleration of the position [kg/m].
template <class Scalar, int Dim>
using line_mass = Eigen::Matrix<Scalar, Dim, Dim>;

/// A line load's derivative at a point, rows (force on position, on slope), columns (r, r_x) for the
/// stiffness or (r_dot, r_x_dot) for the damping.
template <class Scalar, int Dim>
using line_tangent = Eigen::Matrix<Scalar, 2 * Dim, 2 * Dim>;

/// The control points of an element's cubic (THEORY.md section 1.1) in Bezier form: B_0 = r_a, B_1 = r_a + (L/3)
/// r_x,a, B_2 = r_b - (L/3) r_x,b, B_3 = r_b, so that r(x) = sum_i b_i(x/L) B_i with the cubic Bernstein
/// polynomials b_i >= 0, sum_i b_i = 1: the element lies in the convex hull of the B_i (a line load's
/// vanishes_on() and smooth_on() read it). The velocity r_dot(x), a cubic of the rates, has its own control points
/// (the same formulas with e_dot); a quantity linear in (r, r_dot) lies between the least and the largest of its
/// values at the four pairs (B_i, Bdot_i).
template <class Scalar, int Dim>
struct element_hull {
    Eigen::Matrix<Scalar, Dim, 4> points;  ///< B_0 .. B_3 [m], one per column
    Eigen::Matrix<Scalar, Dim, 4> rates;   ///< the velocity's control points Bdot_0 .. Bdot_3 [m/s]
    /// |r_a|_1 + |r_b|_1 + L (|r_x,a|_1 + |r_x,b|_1) [m], at least the sum of the terms' sizes in a position
    /// computed at a point of the element (|S_1|, |S_3| <= 1, |S_2|, |S_4| <= 4 L/27): the scale of its round-off.
    Scalar scale = 0;
    bool finite = false;  ///< the element's coordinates and rates are finite (a load skips no element else)
};

/// The hull of the element of length L_e with nodal coordinates e and rates e_dot (4 Dim entries each).
template <class Scalar, int Dim, class E, class EDot>
element_hull<Scalar, Dim> make_element_hull(const E& e, const EDot& e_dot, Scalar L_e) {
    element_hull<Scalar, Dim> hull;
    const auto r_a = e.template segment<Dim>(0), r_xa = e.template segment<Dim>(Dim);
    const auto r_b = e.template segment<Dim>(2 * Dim), r_xb = e.template segment<Dim>(3 * Dim);
    hull.points.col(0) = r_a;
    hull.points.col(1) = r_a + (L_e / 3) * r_xa;
    hull.points.col(2) = r_b - (L_e / 3) * r_xb;
    hull.points.col(3) = r_b;
    hull.rates.col(0) = e_dot.template segment<Dim>(0);
    hull.rates.col(1) = e_dot.template segment<Dim>(0) + (L_e / 3) * e_dot.template segment<Dim>(Dim);
    hull.rates.col(2) = e_dot.template segment<Dim>(2 * Dim) - (L_e / 3) * e_dot.template segment<Dim>(3 * Dim);
    hull.rates.col(3) = e_dot.template segment<Dim>(2 * Dim);
    // 1-norms (>= the lengths, and no square roots)
    hull.scale = r_a.cwiseAbs().sum() + r_b.cwiseAbs().sum() + L_e * (r_xa.cwiseAbs().sum() + r_xb.cwiseAbs().sum());
    hull.finite = is_finite(Scalar(e.sum() + e_dot.sum()));
    return hull;
}

namespace detail {
template <class L, class S, int D, class = void>
struct has_line_force : std::false_type {};
template <class L, class S, int D>
struct has_line_force<L, S, D,
                      std::void_t<decltype(std::declval<const L&>().force(std::declval<const cable_point<S, D>&>(),
                                                                          std::declval<line_force<S, D>&>()))>>
    : std::true_type {};

template <class L, class S, int D, class = void>
struct has_line_stiffness : std::false_type {};
template <class L, class S, int D>
struct has_line_stiffness<L, S, D,
                          std::void_t<decltype(std::declval<const L&>().stiffness(
                              std::declval<const cable_point<S, D>&>(), std::declval<line_tangent<S, D>&>()))>>
    : std::true_type {};

template <class L, class S, int D, class = void>
struct has_line_damping : std::false_type {};
template <class L, class S, int D>
struct has_line_damping<L, S, D,
                        std::void_t<decltype(std::declval<const L&>().damping(std::declval<const cable_point<S, D>&>(),
                                                                              std::declval<line_tangent<S, D>&>()))>>
    : std::true_type {};

template <class L, class = void>
struct has_line_symmetry_flag : std::false_type {};
template <class L>
struct has_line_symmetry_flag<
    L, std::enable_if_t<std::is_convertible_v<decltype(std::declval<const L&>().symmetric_tangent()), bool>>>
    : std::true_type {};

template <class L, class S, int D, class = void>
struct has_line_potential : std::false_type {};
template <class L, class S, int D>
struct has_line_potential<
    L, S, D,
    std::enable_if_t<std::is_convertible_v<
        decltype(std::declval<const L&>().potential(std::declval<const cable_point<S, D>&>())), S>>> : std::true_type {
};

template <class L, class S, int D, class = void>
struct has_line_dissipation : std::false_type {};
template <class L, class S, int D>
struct has_line_dissipation<
    L, S, D,
    std::enable_if_t<std::is_convertible_v<
        decltype(std::declval<const L&>().dissipated_power(std::declval<const cable_point<S, D>&>())), S>>>
    : std::true_type {};

template <class L, class S, int D, class = void>
struct has_line_mass : std::false_type {};
template <class L, class S, int D>
struct has_line_mass<L, S, D,
                     std::void_t<decltype(std::declval<const L&>().mass(std::declval<const cable_point<S, D>&>(),
                                                                        std::declval<line_mass<S, D>&>()))>>
    : std::true_type {};

template <class L, class S, int D, class = void>
struct has_line_mass_power : std::false_type {};
template <class L, class S, int D>
struct has_line_mass_power<
    L, S, D,
    std::enable_if_t<std::is_convertible_v<
        decltype(std::declval<const L&>().mass_power(std::declval<const cable_point<S, D>&>())), S>>> : std::true_type {
};

template <class L, class = void>
struct has_quadrature_points : std::false_type {};
template <class L>
struct has_quadrature_points<
    L, std::enable_if_t<std::is_convertible_v<decltype(std::declval<const L&>().quadrature_points()), int>>>
    : std::true_type {};

template <class L, class S, class = void>
struct has_line_range : std::false_type {};
template <class L, class S>
struct has_line_range<
    L, S, std::enable_if_t<std::is_convertible_v<decltype(std::declval<const L&>().range()), std::pair<S, S>>>>
    : std::true_type {};

template <class L, class S, int D, class = void>
struct has_vanishes_on : std::false_type {};
template <class L, class S, int D>
struct has_vanishes_on<
    L, S, D,
    std::enable_if_t<std::is_convertible_v<
        decltype(std::declval<const L&>().vanishes_on(std::declval<const element_hull<S, D>&>())), bool>>>
    : std::true_type {};

template <class L, class S, int D, class = void>
struct has_smooth_on : std::false_type {};
template <class L, class S, int D>
struct has_smooth_on<
    L, S, D,
    std::enable_if_t<
        std::is_convertible_v<decltype(std::declval<const L&>().smooth_on(std::declval<const element_hull<S, D>&>())),
                              bool> &&
        std::is_convertible_v<decltype(std::declval<const L&>().smooth_quadrature_points()), int>>> : std::true_type {};

template <class L, class Element, class = void>
struct has_reference_force : std::false_type {};
template <class L, class Element>
struct has_reference_force<
    L, Element,
    std::void_t<decltype(std::declval<const L&>().add_reference_force(
        std::declval<const Element&>(), std::declval<typename Element::scalar_type>(),
        std::declval<typename Element::scalar_type>(), std::declval<typename Element::element_vector&>()))>>
    : std::true_type {};

template <class L, class S, class = void>
struct has_time_factor : std::false_type {};
template <class L, class S>
struct has_time_factor<L, S,
                       std::enable_if_t<std::is_convertible_v<decltype(std::declval<const L&>().time_factor(S())), S>>>
    : std::true_type {};
}  // namespace detail

/// True if L meets the line-load requirements for Scalar and Dim (see the file comment): a force or a mass.
template <class L, class Scalar, int Dim>
inline constexpr bool is_line_load_v =
    detail::has_line_force<L, Scalar, Dim>::value || detail::has_line_mass<L, Scalar, Dim>::value;
template <class L, class Scalar, int Dim>
inline constexpr bool line_load_has_force_v = detail::has_line_force<L, Scalar, Dim>::value;
template <class L, class Scalar, int Dim>
inline constexpr bool line_load_has_mass_v = detail::has_line_mass<L, Scalar, Dim>::value;
template <class L, class Scalar, int Dim>
inline constexpr bool line_load_has_mass_power_v = detail::has_line_mass_power<L, Scalar, Dim>::value;
/// Which optional parts L has.
template <class L, class Scalar, int Dim>
inline constexpr bool line_load_has_stiffness_v = detail::has_line_stiffness<L, Scalar, Dim>::value;
template <class L, class Scalar, int Dim>
inline constexpr bool line_load_has_damping_v = detail::has_line_damping<L, Scalar, Dim>::value;
template <class L, class Scalar, int Dim>
inline constexpr bool line_load_has_potential_v = detail::has_line_potential<L, Scalar, Dim>::value;
template <class L, class Scalar, int Dim>
inline constexpr bool line_load_has_dissipation_v = detail::has_line_dissipation<L, Scalar, Dim>::value;
template <class L, class Scalar>
inline constexpr bool line_load_has_range_v = detail::has_line_range<L, Scalar>::value;
template <class L, class Scalar, int Dim>
inline constexpr bool line_load_has_vanishes_on_v = detail::has_vanishes_on<L, Scalar, Dim>::value;
template <class L, class Scalar, int Dim>
inline constexpr bool line_load_has_smooth_on_v = detail::has_smooth_on<L, Scalar, Dim>::value;
/// True if L is a dead load with an exact consistent element force for elements of type Element.
template <class L, class Element>
inline constexpr bool line_load_has_reference_force_v = detail::has_reference_force<L, Element>::value;
template <class L, class Scalar>
inline constexpr bool line_load_has_time_factor_v = detail::has_time_factor<L, Scalar>::value;

/// Compile-time check with a readable message; called where a load is added to a problem.
template <class L, class Scalar, int Dim>
constexpr void check_line_load() {
    static_assert(is_line_load_v<L, Scalar, Dim>,
                  "aancf: this type does not meet the line-load requirements: it needs a member "
                  "`void force(const aancf::cable_point<Scalar, Dim>&, aancf::line_force<Scalar, Dim>&) const` "
                  "(or `void mass(const aancf::cable_point<Scalar, Dim>&, aancf::line_mass<Scalar, Dim>&) const`) "
                  "for the problem's Scalar and Dim (see aancf/loads/line_load.hpp)");
    static_assert(!detail::has_line_mass_power<L, Scalar, Dim>::value || detail::has_line_mass<L, Scalar, Dim>::value,
                  "aancf: a line load with mass_power() must have mass() (see aancf/loads/line_load.hpp)");
    check_policy_state<L>();
}

/// True if L's tangent is not symmetric: it has a stiffness or a damping and does not say symmetric_tangent().
template <class L, class Scalar, int Dim>
bool line_load_tangent_is_nonsymmetric(const L& load) {
    if constexpr (!detail::has_line_stiffness<L, Scalar, Dim>::value &&
                  !detail::has_line_damping<L, Scalar, Dim>::value)
        return false;
    else if constexpr (detail::has_line_symmetry_flag<L>::value)
        return !load.symmetric_tangent();
    else
        return true;
}

/// Gauss points per element of L (its quadrature_points(), else 4).
template <class L>
int line_load_quadrature_points(const L& load) {
    if constexpr (detail::has_quadrature_points<L>::value)
        return load.quadrature_points();
    else
        return 4;
}

/// The Gauss rules (on [0, 1]) a load is integrated with: `full` of its quadrature_points(), and `smooth` of its
/// smooth_quadrature_points() for the elements it is smooth on (the full rule again for a load without smooth_on).
template <class Scalar>
struct line_load_rules {
    quadrature_rule<Scalar> full, smooth;
};

/// L's rules for a cable of Dim (line_load_rules).
template <class L, class Scalar, int Dim>
line_load_rules<Scalar> make_line_load_rules(const L& load) {
    line_load_rules<Scalar> rules{gauss_legendre_unit<Scalar>(line_load_quadrature_points(load)), {}};
    if constexpr (detail::has_smooth_on<L, Scalar, Dim>::value)
        rules.smooth = gauss_legendre_unit<Scalar>(load.smooth_quadrature_points());
    else
        rules.smooth = rules.full;
    return rules;
}

/// The part [a, b] of an element (start s0, length L, local coordinates) that L acts on; empty (b <= a) if none.
template <class L, class Scalar>
std::pair<Scalar, Scalar> line_load_overlap(const L& load, Scalar s0, Scalar L_e) {
    if constexpr (detail::has_line_range<L, Scalar>::value) {
        const std::pair<Scalar, Scalar> range = load.range();
        return {std::max(range.first, s0) - s0, std::min(range.second, s0 + L_e) - s0};
    } else {
        return {Scalar(0), L_e};
    }
}

/// What integrate_line_load computes on one element; null pointers are skipped.
template <class Scalar, int Dim>
struct line_load_element_terms {
    Eigen::Matrix<Scalar, 4 * Dim, 1>* force = nullptr;          ///< += Q_e
    Eigen::Matrix<Scalar, 4 * Dim, 4 * Dim>* tangent = nullptr;  ///< += c_K K_e + c_D D_e
    Scalar c_K = 0, c_D = 0;
    Scalar* potential = nullptr;         ///< += Int_e V ds
    Scalar* dissipated_power = nullptr;  ///< += Int_e P ds
    Scalar* mass_power = nullptr;        ///< += Int_e l.mass_power ds
};

/// The points, weights and shapes of a rule (on [0, 1]) on the part [a, b] of an element of length L_e, kept
/// from one element to the next while (a, b, L_e) stay the same (on a uniform mesh, for the whole cable): the
/// same values as computed afresh, without computing them per element.
template <class Scalar>
class line_load_shapes {
public:
    /// Makes the rule's points on [a, b] of an element of length L_e current (recomputed if they are not): on the
    /// whole element (a = 0, b = L_e) the shapes on the unit element scaled to L_e as the element's Gauss tables
    /// are (gauss_points.hpp; the lengths of a uniform mesh differ in their last bits, s_i+1 - s_i), else the shapes
    /// at the points.
    void prepare(const quadrature_rule<Scalar>& rule, Scalar a, Scalar b, Scalar L_e) {
        if (ready_ && a == a_ && b == b_ && L_e == length_ && rule.size() == points_.size()) return;
        points_.resize(rule.size());
        const bool whole = a == Scalar(0) && b == L_e;
        if (whole && unit_points_ != rule.points) {
            unit_points_ = rule.points;
            unit_shapes_.clear();
            for (const Scalar xi : rule.points) unit_shapes_.push_back(hermite_shape<Scalar>(xi, Scalar(1)));
        }
        const Scalar inverse = 1 / L_e;
        for (std::size_t k = 0; k < rule.size(); ++k) {
            point& q = points_[k];
            q.x = a + rule.points[k] * (b - a);
            q.weight = rule.weights[k] * (b - a);
            if (!whole) {
                q.shape = hermite_shape<Scalar>(q.x, L_e);
                continue;
            }
            // S_k(x) = (S_1, L S_2, S_3, L S_4)(xi), x = xi L: d/dx scales by 1/L, d2/dx2 by 1/L^2
            const hermite_shape_values<Scalar>& u = unit_shapes_[k];
            q.shape.value << u.value(0), L_e * u.value(1), u.value(2), L_e * u.value(3);
            q.shape.dx << inverse * u.dx(0), u.dx(1), inverse * u.dx(2), u.dx(3);
            q.shape.dxx << inverse * inverse * u.dxx(0), inverse * u.dxx(1), inverse * inverse * u.dxx(2),
                inverse * u.dxx(3);
        }
        a_ = a, b_ = b, length_ = L_e, ready_ = true;
    }
    struct point {
        Scalar x, weight;  ///< the local coordinate [m] and the weight [m]
        hermite_shape_values<Scalar> shape;
    };
    const point& operator[](std::size_t k) const { return points_[k]; }
    std::size_t size() const { return points_.size(); }

private:
    std::vector<point> points_;
    Scalar a_ = 0, b_ = 0, length_ = 0;
    bool ready_ = false;
    std::vector<Scalar> unit_points_;                        ///< the rule's points the unit shapes are of
    std::vector<hermite_shape_values<Scalar>> unit_shapes_;  ///< the shapes there on the unit element
};

namespace detail {
/// integrate_line_load's sum over the points of `rule` on the part [a, b] of the element that L acts on.
template <class L, class Scalar, int Dim, class E, class EDot>
void integrate_line_load_points(const L& load, const quadrature_rule<Scalar>& rule, Scalar a, Scalar b, Scalar s0,
                                Scalar L_e, Scalar t, const E& e, const EDot& e_dot,
                                const line_load_element_terms<Scalar, Dim>& out, line_load_shapes<Scalar>& shapes) {
    shapes.prepare(rule, a, b, L_e);
    cable_point<Scalar, Dim> p;
    line_force<Scalar, Dim> f;
    line_tangent<Scalar, Dim> K, D;
    p.t = t;
    for (std::size_t k = 0; k < rule.size(); ++k) {
        const Scalar x = shapes[k].x, w = shapes[k].weight;
        const hermite_shape_values<Scalar>& shape = shapes[k].shape;
        p.s = s0 + x;
        p.r = interpolate(shape.value, e);
        p.r_x = interpolate(shape.dx, e);
        p.r_dot = interpolate(shape.value, e_dot);
        p.r_x_dot = interpolate(shape.dx, e_dot);
        if constexpr (detail::has_line_force<L, Scalar, Dim>::value)
            if (out.force) {
                load.force(p, f);
                for (int n = 0; n < 4; ++n)
                    out.force->template segment<Dim>(Dim * n) +=
                        w * (shape.value(n) * f.position + shape.dx(n) * f.slope);
            }
        if (out.tangent) {
            line_tangent<Scalar, Dim> A = line_tangent<Scalar, Dim>::Zero();
            if constexpr (detail::has_line_stiffness<L, Scalar, Dim>::value) {
                load.stiffness(p, K);
                A += out.c_K * K;
            }
            if constexpr (detail::has_line_damping<L, Scalar, Dim>::value) {
                load.damping(p, D);
                A += out.c_D * D;
            }
            // B = [S (x) I; S_x (x) I] maps the element's coordinates to (r, r_x): A_e += w B^T A B, block by
            // block w (vv A_rr + vd A_rs + dv A_sr + dd A_ss) summed in that order. A quadrant of A that is zero
            // (the fluid's and the bed's loads have no force on the slope) is left out: its terms are +-0, which
            // change neither a non-zero sum nor A_e, which starts at +0 and so never holds -0.
            const bool slope_rows = !(A.template bottomRows<Dim>().array() == 0).all();
            const bool slope_columns = !(A.template rightCols<Dim>().array() == 0).all();
            Eigen::Matrix<Scalar, Dim, Dim> block;
            for (int n = 0; n < 4; ++n)
                for (int m = 0; m < 4; ++m) {
                    block = (shape.value(n) * shape.value(m)) * A.template topLeftCorner<Dim, Dim>();
                    if (slope_columns) block += (shape.value(n) * shape.dx(m)) * A.template topRightCorner<Dim, Dim>();
                    if (slope_rows) {
                        block += (shape.dx(n) * shape.value(m)) * A.template bottomLeftCorner<Dim, Dim>();
                        block += (shape.dx(n) * shape.dx(m)) * A.template bottomRightCorner<Dim, Dim>();
                    }
                    out.tangent->template block<Dim, Dim>(Dim * n, Dim * m) += w * block;
                }
        }
        if constexpr (detail::has_line_potential<L, Scalar, Dim>::value)
            if (out.potential) *out.potential += w * load.potential(p);
        if constexpr (detail::has_line_dissipation<L, Scalar, Dim>::value)
            if (out.dissipated_power) *out.dissipated_power += w * load.dissipated_power(p);
        if constexpr (detail::has_line_mass_power<L, Scalar, Dim>::value)
            if (out.mass_power) *out.mass_power += w * load.mass_power(p);
    }
}

}  // namespace detail

/// Integrates L over the element of start s0 and length L_e, nodal coordinates e and rates e_dot (4 Dim
/// entries each), at time t, with `rule` (on [0, 1]) over the part of the element L acts on; `shapes` keeps the
/// rule's shapes for the next element of the same length. Nothing is added if the load vanishes on the element
/// (its vanishes_on()).
template <class L, class Scalar, int Dim, class E, class EDot>
void integrate_line_load(const L& load, const quadrature_rule<Scalar>& rule, Scalar s0, Scalar L_e, Scalar t,
                         const E& e, const EDot& e_dot, const line_load_element_terms<Scalar, Dim>& out,
                         line_load_shapes<Scalar>& shapes) {
    const auto [a, b] = line_load_overlap(load, s0, L_e);
    if (!(b > a)) return;
    if constexpr (detail::has_vanishes_on<L, Scalar, Dim>::value)
        if (load.vanishes_on(make_element_hull<Scalar, Dim>(e, e_dot, L_e))) return;
    detail::integrate_line_load_points(load, rule, a, b, s0, L_e, t, e, e_dot, out, shapes);
}

/// integrate_line_load with L's rules (make_line_load_rules): the smooth rule where L is smooth on the element
/// (its smooth_on()), else the full one; each keeps its shapes in its own `shapes`.
template <class L, class Scalar, int Dim, class E, class EDot>
void integrate_line_load(const L& load, const line_load_rules<Scalar>& rules, Scalar s0, Scalar L_e, Scalar t,
                         const E& e, const EDot& e_dot, const line_load_element_terms<Scalar, Dim>& out,
                         line_load_shapes<Scalar>& shapes, line_load_shapes<Scalar>& smooth_shapes) {
    const auto [a, b] = line_load_overlap(load, s0, L_e);
    if (!(b > a)) return;
    if constexpr (detail::has_vanishes_on<L, Scalar, Dim>::value || detail::has_smooth_on<L, Scalar, Dim>::value) {
        const element_hull<Scalar, Dim> hull = make_element_hull<Scalar, Dim>(e, e_dot, L_e);
        if constexpr (detail::has_vanishes_on<L, Scalar, Dim>::value)
            if (load.vanishes_on(hull)) return;
        if constexpr (detail::has_smooth_on<L, Scalar, Dim>::value)
            if (load.smooth_on(hull)) {
                detail::integrate_line_load_points(load, rules.smooth, a, b, s0, L_e, t, e, e_dot, out, smooth_shapes);
                return;
            }
    }
    detail::integrate_line_load_points(load, rules.full, a, b, s0, L_e, t, e, e_dot, out, shapes);
}

/// integrate_line_load on one element alone.
template <class L, class Scalar, int Dim, class E, class EDot>
void integrate_line_load(const L& load, const quadrature_rule<Scalar>& rule, Scalar s0, Scalar L_e, Scalar t,
                         const E& e, const EDot& e_dot, const line_load_element_terms<Scalar, Dim>& out) {
    line_load_shapes<Scalar> shapes;
    integrate_line_load(load, rule, s0, L_e, t, e, e_dot, out, shapes);
}

/// What integrate_line_load_mass computes on one element; null pointers are skipped.
template <class Scalar, int Dim>
struct line_load_mass_terms {
    Eigen::Matrix<Scalar, 4 * Dim, 4 * Dim>* matrix = nullptr;  ///< += c_M M_e
    Scalar c_M = 1;
    const Eigen::Matrix<Scalar, 4 * Dim, 1>* v = nullptr;  ///< the element's part of the vector M multiplies
    Eigen::Matrix<Scalar, 4 * Dim, 1>* product = nullptr;  ///< += M_e v
};

/// Integrates L's mass over the element of start s0, length L_e and nodal coordinates e with `rule` (on [0, 1])
/// over the part of the element L acts on: M_e = Int S^T Ma S ds, S = [S_1 I, ..., S_4 I] (THEORY.md section
/// 10.6), the element matrix or its product with v, or both; `shapes` as for integrate_line_load.
template <class L, class Scalar, int Dim, class E>
void integrate_line_load_mass(const L& load, const quadrature_rule<Scalar>& rule, Scalar s0, Scalar L_e, const E& e,
                              const line_load_mass_terms<Scalar, Dim>& out, line_load_shapes<Scalar>& shapes) {
    static_assert(detail::has_line_mass<L, Scalar, Dim>::value, "integrate_line_load_mass: L has no mass()");
    const auto [a, b] = line_load_overlap(load, s0, L_e);
    if (!(b > a)) return;
    if constexpr (detail::has_vanishes_on<L, Scalar, Dim>::value)
        if (load.vanishes_on(make_element_hull<Scalar, Dim>(e, Eigen::Matrix<Scalar, 4 * Dim, 1>::Zero(), L_e))) return;
    shapes.prepare(rule, a, b, L_e);
    cable_point<Scalar, Dim> p;
    p.r_dot.setZero();
    p.r_x_dot.setZero();
    line_mass<Scalar, Dim> Ma;
    for (std::size_t k = 0; k < rule.size(); ++k) {
        const Scalar x = shapes[k].x, w = shapes[k].weight;
        const hermite_shape_values<Scalar>& shape = shapes[k].shape;
        p.s = s0 + x;
        p.r = interpolate(shape.value, e);
        p.r_x = interpolate(shape.dx, e);
        load.mass(p, Ma);
        if (out.matrix)
            for (int n = 0; n < 4; ++n)
                for (int m = 0; m < 4; ++m)
                    out.matrix->template block<Dim, Dim>(Dim * n, Dim * m) +=
                        ((out.c_M * w) * (shape.value(n) * shape.value(m))) * Ma;  // symmetric to the bit
        if (out.product) {
            const Eigen::Matrix<Scalar, Dim, 1> inertia = w * (Ma * interpolate(shape.value, *out.v));
            for (int n = 0; n < 4; ++n) out.product->template segment<Dim>(Dim * n) += shape.value(n) * inertia;
        }
    }
}

/// integrate_line_load_mass on one element alone.
template <class L, class Scalar, int Dim, class E>
void integrate_line_load_mass(const L& load, const quadrature_rule<Scalar>& rule, Scalar s0, Scalar L_e, const E& e,
                              const line_load_mass_terms<Scalar, Dim>& out) {
    line_load_shapes<Scalar> shapes;
    integrate_line_load_mass(load, rule, s0, L_e, e, out, shapes);
}

}  // namespace aancf
