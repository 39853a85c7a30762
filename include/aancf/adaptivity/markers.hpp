#pragma once
/// @file markers.hpp
/// The marker concept and the library's markers (THEORY.md sections 4.4 and 6.5; deal.II's GridRefinement,
/// MFEM's ThresholdRefiner). A marker turns the indicators of an estimator into a proposal: which elements
/// it wants divided and which neighbour pairs merged. It only proposes: the rules every marker needs
/// (minimum length, maximum count, l_max, attachments, no overlap, hysteresis, dwell time, the merge rule)
/// are applied afterwards, once, by adaptation_rules (adaptation_rules.hpp).
///
/// Requirements on a marker type M, for a problem type P and `ctx` an adaptation_context<P>:
///   m.propose(ctx, indicators) -> mark_proposal     REQUIRED; `indicators` is an indicator_set.
///   m.merge_ceiling(element_count) -> double        optional. A bound c(N) such that the marker proposes the
///                                                   merge of a pair only if its merged indicator is below c(N)
///                                                   on a mesh of N elements. With it, and an estimator whose
///                                                   merged indicators are at least their pair's (estimator.hpp),
///                                                   the driver predicts only the pairs that could merge.
/// `propose` may be non-const (a marker may keep state; document it).
///
///     aancf::threshold_marker paper(0.6, 0.25);          // the paper: divide above 0.6 rad, merge below 0.25
///     aancf::tolerance_marker equidistribute(1e-3);      // (sum eta^2)^(1/2) <= TOL, eta_e <= TOL / sqrt(N)
///     aancf::fraction_marker doerfler(0.5);              // divide the elements holding half of sum eta^2
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// What a marker reads: the indicators of the elements and, where the estimator predicts them, of the merged
/// pairs (merged[i] for the pair (i, i + 1); empty when the estimator cannot predict: then no merges), and the
/// estimator's global estimate.
struct indicator_set {
    const std::vector<double>& element;
    const std::vector<double>& merged;
    double global;
    bool can_merge() const { return !merged.empty(); }
};

/// A marker's proposal (flags only). `divide` in increasing element order; `merge` holds the first element of
/// each proposed pair in the order they should be taken (earlier ones win where pairs overlap).
/// `divide_threshold` is the indicator above which this marker divides an element (for the hysteresis rule:
/// a merge is refused when the merged indicator, times the hysteresis factor, would exceed it); +infinity
/// when the marker has no such threshold.
struct mark_proposal {
    std::vector<std::size_t> divide;
    std::vector<std::size_t> merge;
    double divide_threshold = std::numeric_limits<double>::infinity();
};

namespace detail {
template <class M, class P, class = void>
struct has_propose : std::false_type {};
template <class M, class P>
struct has_propose<
    M, P,
    std::enable_if_t<std::is_same_v<decltype(std::declval<M&>().propose(std::declval<const adaptation_context<P>&>(),
                                                                        std::declval<const indicator_set&>())),
                                    mark_proposal>>> : std::true_type {};
}  // namespace detail

template <class M, class P>
inline constexpr bool is_marker_v = detail::has_propose<M, P>::value;

namespace detail {
template <class M, class = void>
struct has_merge_ceiling : std::false_type {};
template <class M>
struct has_merge_ceiling<
    M, std::enable_if_t<std::is_convertible_v<decltype(std::declval<const M&>().merge_ceiling(std::size_t{})), double>>>
    : std::true_type {};
}  // namespace detail

/// M's merge_ceiling(element_count) if it has one, else +infinity (see the file comment).
template <class M>
double merge_ceiling_of(const M& marker, std::size_t element_count) {
    if constexpr (detail::has_merge_ceiling<M>::value)
        return marker.merge_ceiling(element_count);
    else
        return std::numeric_limits<double>::infinity();
}

template <class M, class P>
constexpr void check_marker() {
    static_assert(is_marker_v<M, P>,
                  "aancf: this Marker type does not meet the marker requirements: it needs a member "
                  "`aancf::mark_proposal propose(const aancf::adaptation_context<Problem>&, const "
                  "aancf::indicator_set&)` (see aancf/adaptivity/markers.hpp)");
}

/// The paper's marking (sect. 7.2): divide element i when eta_i > divide_above; merge the pair (i, i + 1) when
/// its merged indicator is below merge_below, pairs taken greedily from left to right. With the bending-angle
/// estimator, divide_above = phi_max and merge_below = phi_min. No state.
class threshold_marker {
public:
    /// Throws std::invalid_argument unless 0 <= merge_below < divide_above, both finite.
    threshold_marker(double divide_above, double merge_below) : divide_above_(divide_above), merge_below_(merge_below) {
        require_positive(divide_above, "threshold_marker", "divide_above");
        require_non_negative(merge_below, "threshold_marker", "merge_below");
        require_parameter(merge_below < divide_above, "threshold_marker", "merge_below", "less than divide_above",
                          merge_below);
    }
    double divide_above() const { return divide_above_; }
    double merge_below() const { return merge_below_; }
    double merge_ceiling(std::size_t) const { return merge_below_; }

    template <class Problem>
    mark_proposal propose(const adaptation_context<Problem>&, const indicator_set& eta) const {
        mark_proposal out;
        out.divide_threshold = divide_above_;
        for (std::size_t i = 0; i < eta.element.size(); ++i)
            if (eta.element[i] > divide_above_) out.divide.push_back(i);
        for (std::size_t i = 0; i < eta.merged.size(); ++i)
            if (eta.merged[i] < merge_below_) out.merge.push_back(i);
        return out;
    }

private:
    double divide_above_, merge_below_;
};

/// Equidistribution of the estimated error (THEORY.md section 6.5): for a tolerance TOL on the global estimate
/// (sum eta_e^2)^(1/2), divide element e when eta_e > TOL / sqrt(N) (N the element count), and merge a pair
/// whose merged indicator is below TOL / (c sqrt(N)), c > 1 the coarsening margin, so that a merged pair is
/// not divided again at the next check; pairs are taken smallest merged indicator first. TOL has the
/// estimator's unit (J^(1/2) for the curvature-jump and recovery estimators). No state.
class tolerance_marker {
public:
    /// Throws std::invalid_argument unless tolerance > 0 and coarsening_margin >= 1, both finite.
    explicit tolerance_marker(double tolerance, double coarsening_margin = 4)
        : tolerance_(tolerance), margin_(coarsening_margin) {
        require_positive(tolerance, "tolerance_marker", "tolerance");
        require_parameter(is_finite(coarsening_margin) && coarsening_margin >= 1, "tolerance_marker",
                          "coarsening_margin", ">= 1 and finite", coarsening_margin);
    }
    double tolerance() const { return tolerance_; }
    double coarsening_margin() const { return margin_; }
    /// TOL / (c sqrt(N)): no pair with a larger merged indicator is proposed.
    double merge_ceiling(std::size_t element_count) const {
        return tolerance_ / std::sqrt(static_cast<double>(element_count)) / margin_;
    }

    template <class Problem>
    mark_proposal propose(const adaptation_context<Problem>&, const indicator_set& eta) const {
        mark_proposal out;
        const double per_element = tolerance_ / std::sqrt(static_cast<double>(eta.element.size()));
        out.divide_threshold = per_element;
        for (std::size_t i = 0; i < eta.element.size(); ++i)
            if (eta.element[i] > per_element) out.divide.push_back(i);
        const double ceiling = merge_ceiling(eta.element.size());
        for (std::size_t i = 0; i < eta.merged.size(); ++i)
            if (eta.merged[i] < ceiling) out.merge.push_back(i);
        std::stable_sort(out.merge.begin(), out.merge.end(),
                         [&](std::size_t a, std::size_t b) { return eta.merged[a] < eta.merged[b]; });
        return out;
    }

private:
    double tolerance_, margin_;
};

/// Doerfler's bulk marking: divide the fewest elements, largest eta first, that hold the fraction theta of
/// sum eta_e^2; merge pairs, smallest merged indicator first, while their merged indicators squared add up to
/// at most coarsen_fraction of sum eta_e^2. With a tolerance > 0 it divides only while the global estimate
/// exceeds it and merges only while the estimate is below it (without one it refines at every check, up to
/// the rules' maximum count). No state.
class fraction_marker {
public:
    /// Throws std::invalid_argument unless 0 < theta <= 1, 0 <= coarsen_fraction < 1, tolerance >= 0.
    explicit fraction_marker(double theta, double coarsen_fraction = 0.01, double tolerance = 0)
        : theta_(theta), coarsen_(coarsen_fraction), tolerance_(tolerance) {
        require_parameter(is_finite(theta) && theta > 0 && theta <= 1, "fraction_marker", "theta", "in (0, 1]", theta);
        require_parameter(is_finite(coarsen_fraction) && coarsen_fraction >= 0 && coarsen_fraction < 1,
                          "fraction_marker", "coarsen_fraction", "in [0, 1)", coarsen_fraction);
        require_non_negative(tolerance, "fraction_marker", "tolerance");
    }
    double theta() const { return theta_; }
    double coarsen_fraction() const { return coarsen_; }
    double tolerance() const { return tolerance_; }

    template <class Problem>
    mark_proposal propose(const adaptation_context<Problem>&, const indicator_set& eta) {
        mark_proposal out;
        const std::size_t n = eta.element.size();
        double total = 0;
        for (double e : eta.element) total += e * e;
        if (!(total > 0) || !std::isfinite(total)) return out;
        order_.resize(n);
        std::iota(order_.begin(), order_.end(), std::size_t{0});
        std::stable_sort(order_.begin(), order_.end(),
                         [&](std::size_t a, std::size_t b) { return eta.element[a] > eta.element[b]; });
        const bool refine = !(tolerance_ > 0) || eta.global > tolerance_;
        if (refine) {
            double held = 0;
            for (std::size_t k = 0; k < n && held < theta_ * total; ++k) {
                out.divide.push_back(order_[k]);
                held += eta.element[order_[k]] * eta.element[order_[k]];
            }
            out.divide_threshold = eta.element[order_[out.divide.size() - 1]];
            std::sort(out.divide.begin(), out.divide.end());
        }
        const bool coarsen = !(tolerance_ > 0) || eta.global < tolerance_;
        if (coarsen && eta.can_merge()) {
            order_.resize(eta.merged.size());
            std::iota(order_.begin(), order_.end(), std::size_t{0});
            std::stable_sort(order_.begin(), order_.end(),
                             [&](std::size_t a, std::size_t b) { return eta.merged[a] < eta.merged[b]; });
            double spent = 0;
            for (std::size_t i : order_) {
                const double m = eta.merged[i] * eta.merged[i];
                if (!std::isfinite(m) || spent + m > coarsen_ * total) break;
                spent += m;
                out.merge.push_back(i);
            }
        }
        return out;
    }

private:
    double theta_, coarsen_, tolerance_;
    std::vector<std::size_t> order_;
};

}  // namespace aancf
