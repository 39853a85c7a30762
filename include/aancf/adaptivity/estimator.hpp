#pragma once
/// @file estimator.hpp
/// The estimator concept (THEORY.md section 6; MFEM's ErrorEstimator, deal.II's KellyErrorEstimator): an
/// estimator turns an adaptation_context into one indicator eta_i >= 0 per element, where a larger eta_i
/// means that element i needs division more. Markers (markers.hpp) turn indicators into marks.
///
/// Requirements on an estimator type E, for a problem type P and `ctx` an adaptation_context<P>:
///   e.indicators(ctx, eta)             REQUIRED. Fills the std::vector<double>& eta with one finite
///                                      indicator >= 0 per element (eta.size() == ctx.element_count()).
///   e.merged_indicator(ctx, i, eta)    optional. The indicator that the element made by merging elements i
///                                      and i + 1 would have (eta: what indicators() just gave); +infinity
///                                      means the pair must not be merged. Without it no merges are proposed.
///   e.merged_at_least_pair() -> bool   optional. True if merged_indicator(ctx, i, eta) >= max(eta[i], eta[i + 1])
///                                      always (the merged element's error bounded below by its halves'). Then a
///                                      pair that cannot be merged anyway (a marker's merge_ceiling, markers.hpp)
///                                      is not predicted: its entry is that bound. Absent: false.
///   e.split_fraction(ctx, i)           optional. Where to divide element i so that its estimated error is
///                                      split evenly, xi in (0, 1) (used with divide_point::equidistribute).
///                                      Without it elements are divided at their centre.
///   e.global_estimate(eta)             optional. The estimate for the whole cable; default (sum eta_i^2)^(1/2).
/// `indicators` and the others may be non-const: an estimator may keep state between checks (document it).
///
///     struct my_estimator {   // a user's estimator: nothing of the library's needs copying
///         template <class P> void indicators(const aancf::adaptation_context<P>& ctx, std::vector<double>& eta) {
///             eta.assign(ctx.element_count(), 0.0);
///             for (std::size_t i = 0; i < eta.size(); ++i) eta[i] = ...;
///         }
///     };
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/element/strain_measures.hpp"

namespace aancf {

/// The norm a curvature estimator measures the error in (THEORY.md section 6, Eq. 6.0). For the cubic
/// Hermite interpolant the leading-order error on an element of length h is e = f^(4)/24 x^2 (h - x)^2, so
///     |e'|_L2 = h / sqrt(42) |e''|_L2,    |e|_L2 = h^2 / sqrt(504) |e''|_L2            (6.0)
/// (42 = 144 210 / 720 and 504 = 576 630 / 720 from the integrals of the squared shapes), and an estimate of
/// the curvature error |kappa_h - kappa|_L2(e) gives the slope and displacement errors of the element too.
enum class estimate_norm {
    energy,        ///< the bending energy norm (EI Int_e (kappa_h - kappa)^2)^(1/2): eta in J^(1/2)
    slope,         ///< the root-mean-square slope error over the cable: eta in rad
    displacement,  ///< the root-mean-square displacement error over the cable: eta in m
};

inline const char* to_string(estimate_norm n) {
    return n == estimate_norm::energy ? "energy" : n == estimate_norm::slope ? "slope" : "displacement";
}

/// An element's indicator in `norm` from I = Int_e (kappa_h - kappa)^2 ds [1/m] (6.0): (EI I)^(1/2),
/// h (I / (42 L))^(1/2) or h^2 (I / (504 L))^(1/2), L the cable's length (so that (sum eta_e^2)^(1/2) is a
/// root-mean-square value over the cable).
inline double indicator_in_norm(estimate_norm norm, double EI, double h, double cable_length, double I) {
    switch (norm) {
        case estimate_norm::energy:
            return std::sqrt(EI * I);
        case estimate_norm::slope:
            return h * std::sqrt(I / (42 * cable_length));
        default:
            return h * h * std::sqrt(I / (504 * cable_length));
    }
}

namespace detail {
template <class E, class P, class = void>
struct has_indicators : std::false_type {};
template <class E, class P>
struct has_indicators<E, P,
                      std::void_t<decltype(std::declval<E&>().indicators(std::declval<const adaptation_context<P>&>(),
                                                                         std::declval<std::vector<double>&>()))>>
    : std::true_type {};

template <class E, class P, class = void>
struct has_merged_indicator : std::false_type {};
template <class E, class P>
struct has_merged_indicator<
    E, P,
    std::enable_if_t<std::is_convertible_v<decltype(std::declval<E&>().merged_indicator(
                                               std::declval<const adaptation_context<P>&>(), std::size_t{},
                                               std::declval<const std::vector<double>&>())),
                                           double>>> : std::true_type {};

template <class E, class P, class = void>
struct has_split_fraction : std::false_type {};
template <class E, class P>
struct has_split_fraction<
    E, P,
    std::enable_if_t<std::is_convertible_v<decltype(std::declval<E&>().split_fraction(
                                               std::declval<const adaptation_context<P>&>(), std::size_t{})),
                                           double>>> : std::true_type {};

template <class E, class = void>
struct has_merged_at_least_pair : std::false_type {};
template <class E>
struct has_merged_at_least_pair<
    E, std::enable_if_t<std::is_same_v<decltype(std::declval<const E&>().merged_at_least_pair()), bool>>>
    : std::true_type {};

template <class E, class = void>
struct has_global_estimate : std::false_type {};
template <class E>
struct has_global_estimate<
    E, std::enable_if_t<std::is_convertible_v<
           decltype(std::declval<const E&>().global_estimate(std::declval<const std::vector<double>&>())), double>>>
    : std::true_type {};
}  // namespace detail

/// True if E meets the estimator requirements for problem type P (see the file comment).
template <class E, class P>
inline constexpr bool is_estimator_v = detail::has_indicators<E, P>::value;
/// True if E can predict the indicator of a merged pair (then markers may propose merges).
template <class E, class P>
inline constexpr bool estimator_predicts_merges_v = detail::has_merged_indicator<E, P>::value;
/// True if E can say where to divide an element so that its error is split evenly.
template <class E, class P>
inline constexpr bool estimator_splits_v = detail::has_split_fraction<E, P>::value;

/// Compile-time check with a readable message; call it where E and P are both known.
template <class E, class P>
constexpr void check_estimator() {
    static_assert(is_estimator_v<E, P>,
                  "aancf: this Estimator type does not meet the estimator requirements: it needs a member "
                  "`void indicators(const aancf::adaptation_context<Problem>&, std::vector<double>& eta)` "
                  "(see aancf/adaptivity/estimator.hpp)");
}

/// E's merged_at_least_pair() if it has one, else false (see the file comment).
template <class E>
bool merged_at_least_pair_of(const E& estimator) {
    if constexpr (detail::has_merged_at_least_pair<E>::value)
        return estimator.merged_at_least_pair();
    else
        return false;
}

/// The whole cable's estimate: E's global_estimate(eta) if it has one, else (sum eta_i^2)^(1/2).
template <class E>
double global_estimate_of(const E& estimator, const std::vector<double>& eta) {
    if constexpr (detail::has_global_estimate<E>::value) {
        return estimator.global_estimate(eta);
    } else {
        double sum = 0;
        for (double e : eta) sum += e * e;
        return std::sqrt(sum);
    }
}

/// The fraction xi in (0, 1) at which the integral of a density rho(xi) >= 0 over [0, 1] reaches half its
/// value (the point that divides an element's estimated error evenly), from `samples` midpoint-rule cells;
/// 0.5 where the density vanishes or is not finite. Linear inside the cell where half is reached.
template <class Density>
double equidistributing_fraction(Density&& density, int samples = 32) {
    std::vector<double> cumulative(static_cast<std::size_t>(samples) + 1, 0.0);
    for (int k = 0; k < samples; ++k) {
        const double value = density((k + 0.5) / samples);
        cumulative[static_cast<std::size_t>(k) + 1] =
            cumulative[static_cast<std::size_t>(k)] + (std::isfinite(value) && value > 0 ? value : 0.0);
    }
    const double total = cumulative.back();
    if (!(total > 0) || !std::isfinite(total)) return 0.5;
    const double half = total / 2;
    for (int k = 0; k < samples; ++k) {
        const double a = cumulative[static_cast<std::size_t>(k)], b = cumulative[static_cast<std::size_t>(k) + 1];
        if (b >= half && b > a) return (k + (half - a) / (b - a)) / samples;
    }
    return 0.5;
}

/// The bending measure's value type on a cable of dimension Dim: the scalar curvature in the plane, the
/// curvature vector kappa = r_x x r_xx / |r_x|^p in space (THEORY.md section 7.1, docs/SPATIAL.md).
template <int Dim>
using curvature_value_t = std::conditional_t<Dim == 2, double, Eigen::Vector3d>;

/// What an estimator keeps of its last indicators() call, for planar and for spatial cables (an estimator is
/// not a template of the problem): Record<2> and Record<3>, selected by the problem's dimension.
///
///     template <int Dim> struct my_record { std::vector<aancf::curvature_value_t<Dim>> samples; };
///     aancf::per_dimension<my_record> records;
///     records.of<Problem::dim>().samples.resize(n);
template <template <int> class Record>
class per_dimension {
public:
    template <int Dim>
    Record<Dim>& of() {
        static_assert(Dim == 2 || Dim == 3, "aancf: a cable is planar (Dim 2) or spatial (Dim 3)");
        if constexpr (Dim == 2)
            return planar_;
        else
            return spatial_;
    }
    template <int Dim>
    const Record<Dim>& of() const {
        return const_cast<per_dimension*>(this)->template of<Dim>();
    }

private:
    Record<2> planar_;
    Record<3> spatial_;
};

/// kappa^2 for a planar curvature, |kappa|^2 for a spatial one: the estimators' squares of curvatures, their
/// jumps and their errors (6.1, 6.2) are these in both dimensions.
inline double squared(double x) { return x * x; }
inline double squared(const Eigen::Vector3d& v) { return v.squaredNorm(); }

/// The value of a curvature policy at (r_x, r_xx) = (a, b) [1/m], without its derivatives where the policy is
/// one of the library's: a x b / |a|^3 (geometric) or a x b / |a|^2 (material). In the plane the scalar
/// (2D) cross product; in space (the overload on 3-vectors) the curvature vector.
template <class Curvature>
double curvature_value(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double c = a(0) * b(1) - a(1) * b(0), g = a.squaredNorm();
    if constexpr (std::is_same_v<Curvature, geometric_curvature>)
        return c / (g * std::sqrt(g));
    else if constexpr (std::is_same_v<Curvature, material_curvature>)
        return c / g;
    else
        return Curvature::template evaluate<double, false>(a, b).value;
}

/// The curvature vector of a policy at (r_x, r_xx) = (a, b) in space [1/m]: a x b / |a|^3 (geometric) or
/// a x b / |a|^2 (material), else the policy's own 3D evaluate.
template <class Curvature>
Eigen::Vector3d curvature_value(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double g = a.squaredNorm();
    if constexpr (std::is_same_v<Curvature, geometric_curvature>)
        return a.cross(b) / (g * std::sqrt(g));
    else if constexpr (std::is_same_v<Curvature, material_curvature>)
        return a.cross(b) / g;
    else
        return Curvature::template evaluate<double, false>(a, b).value;
}

/// The bending measure of Element (its curvature_measure policy) at x in [0, L] of the cubic e of length L
/// [1/m]: what Element::curvature gives, without building an element (for merged pairs and samples). A
/// double for an element vector of 8 coordinates (planar), the curvature vector for one of 12 (spatial).
template <class Element, class E>
auto curvature_of_cubic(const E& e, double x, double L) {
    const auto s = hermite_shape(x, L);
    return curvature_value<typename Element::curvature_measure>(interpolate(s.dx, e), interpolate(s.dxx, e));
}

/// True if a constraint of the problem holds the slope direction of the node at `node_index` (a clamp), as
/// its Jacobian at (t, q) has a non-zero entry in the node's slope columns; false for a free, pinned or
/// prescribed-position end, where the bending moment, and so the curvature, vanishes.
template <class Problem>
bool slope_is_held(const Problem& problem, double t, const typename Problem::vector& q, std::size_t node_index) {
    using vector = Eigen::Matrix<double, Eigen::Dynamic, 1>;
    using matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
    const std::size_t id = problem.mesh().node_at(node_index).id;
    vector x, phi;
    matrix jacobian;
    for (const auto& constraint : problem.constraint_list()) {
        const auto& ids = constraint.node_ids;
        std::size_t local = ids.size();
        for (std::size_t k = 0; k < ids.size(); ++k)
            if (ids[k] == id) local = k;
        if (local == ids.size()) continue;
        constexpr int node = Problem::node_dofs, dim = node / 2;
        x.resize(static_cast<Eigen::Index>(node * ids.size()));
        for (std::size_t k = 0; k < ids.size(); ++k)
            x.template segment<node>(static_cast<Eigen::Index>(node * k)) =
                q.template segment<node>(static_cast<Eigen::Index>(node * *problem.mesh().index_of(ids[k])));
        constraint.evaluate(t, x, phi, jacobian);
        if (jacobian.cols() != x.size()) continue;
        if (jacobian.middleCols(static_cast<Eigen::Index>(node * local + dim), dim).cwiseAbs().maxCoeff() > 0)
            return true;
    }
    return false;
}

}  // namespace aancf
