#pragma once
/// @file merge_rules.hpp
/// Merge rules: the last word on whether a pair that a marker proposes is merged (THEORY.md section 4.4; the
/// paper, sections 7.3.2 and 8.1.2). A rule sees where the pair is and what the merge would do to the field.
///
/// Requirements on a merge rule type R:
///   r.allows(candidate) -> bool     REQUIRED; `candidate` is a merge_candidate<double> (below).
///
///     aancf::plain_merge{}                                  // the paper's AANCF: any jump is accepted
///     aancf::continuity_merge<double>(1e-4, 1e-2)           // sect. 8.1.2: bounded node jumps
///     aancf::protected_zone_merge(0.0, 0.5)                 // never coarsen within 0.5 m of the root
///     aancf::all_of(aancf::continuity_merge<double>(), aancf::protected_zone_merge(0, 0.5))
///
/// A user's rule is any type with that member, e.g.
///     struct keep_root_fine {
///         bool allows(const aancf::merge_candidate<double>& c) const { return c.s_left >= 0.5; }
///     };
#include <cmath>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include "aancf/adaptivity/state_transfer.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// A pair (first, first + 1) proposed for merging: its place in the mesh and the jumps the merge would cause.
template <class Scalar = double>
struct merge_candidate {
    double t;                                  ///< time of the check [s]
    std::size_t first;                         ///< index of the pair's first element
    std::size_t left_id, middle_id, right_id;  ///< stable node ids; the middle node would be deleted
    Scalar s_left, s_middle, s_right;          ///< their material coordinates [m]
    merge_jumps<Scalar> jumps;                 ///< predict_merge_jumps() of the pair (THEORY.md section 4.3)
    double merged_indicator;                   ///< the estimator's prediction for the merged element

    Scalar length_left() const { return s_middle - s_left; }    ///< L_i [m]
    Scalar length_right() const { return s_right - s_middle; }  ///< L_{i+1} [m]
    Scalar merged_length() const { return s_right - s_left; }   ///< L_i + L_{i+1} [m]
};

namespace detail {
template <class R, class = void>
struct has_allows : std::false_type {};
template <class R>
struct has_allows<R,
                  std::enable_if_t<std::is_convertible_v<
                      decltype(std::declval<const R&>().allows(std::declval<const merge_candidate<double>&>())), bool>>>
    : std::true_type {};
}  // namespace detail

template <class R>
inline constexpr bool is_merge_rule_v = detail::has_allows<R>::value;

template <class R>
constexpr void check_merge_rule() {
    static_assert(is_merge_rule_v<R>,
                  "aancf: this MergeRule type does not meet the merge-rule requirements: it needs a const member "
                  "`bool allows(const aancf::merge_candidate<double>&) const` (see aancf/adaptivity/merge_rules.hpp)");
}

/// The paper's AANCF merge (sect. 7.2.2): what the marker proposes is merged; any jump is accepted.
struct plain_merge {
    template <class Scalar>
    bool allows(const merge_candidate<Scalar>&) const {
        return true;
    }
};

/// The continuity-optimised merge (paper sect. 8.1.2; THEORY.md section 4.4): a pair is merged only if the
/// deleted node's jumps are bounded, |dq_d0| <= delta0 [m] and |dq_d1| <= delta1 [-] (Euclidean norms).
/// The paper prints no values for the bounds.
template <class Scalar = double>
class continuity_merge {
public:
    /// Throws std::invalid_argument unless delta0 and delta1 are positive and finite.
    ///
    /// Defaults, chosen by measurement on the paper's benchmark (falling_cable, 3 s, clamped; sweep over
    /// delta0 in {1e-5, 1e-4, 1e-3} m and delta1 in {1e-3, 1e-2, 1e-1}): with delta0 = 1e-4 m and
    /// delta1 = 1e-2 the largest energy change at a merge is 0.016 J (plain merge: 1.27 J), no merge
    /// happens before 2.1 s (the paper: the merges at 0.54 and 1.03 s disappear), and the tip error to a
    /// 72-element run falls from 0.20 m (plain) to 0.11 m. The scale behind delta0: a position jump
    /// stretches the merged element and stores EA dq_d0^2 / (2L), 1e-3 J for the paper's cable at 1e-4 m;
    /// delta0 = 1e-5 m allows almost no merges (13 elements at 3 s), 1e-3 m lets 0.09 J jumps through.
    explicit continuity_merge(Scalar delta0 = Scalar(1e-4), Scalar delta1 = Scalar(1e-2))
        : delta0_(delta0), delta1_(delta1) {
        require_positive(delta0, "continuity_merge", "delta0", "m");
        require_positive(delta1, "continuity_merge", "delta1");
    }

    Scalar delta0() const { return delta0_; }  ///< bound on |dq_d0| [m]
    Scalar delta1() const { return delta1_; }  ///< bound on |dq_d1| [-]

    bool allows(const merge_jumps<Scalar>& jumps) const {
        return jumps.position_norm() <= delta0_ && jumps.slope_norm() <= delta1_;
    }
    bool allows(const merge_candidate<Scalar>& candidate) const { return allows(candidate.jumps); }

private:
    Scalar delta0_;
    Scalar delta1_;
};

/// Never coarsens inside [s_begin, s_end] (material coordinates, m): a pair is refused when it overlaps the
/// zone, e.g. to keep a clamped root or an attachment region fine.
class protected_zone_merge {
public:
    /// Throws std::invalid_argument unless s_begin < s_end, both finite.
    protected_zone_merge(double s_begin, double s_end) : begin_(s_begin), end_(s_end) {
        require_parameter(is_finite(s_begin), "protected_zone_merge", "s_begin", "finite", s_begin, "m");
        require_parameter(is_finite(s_end) && s_end > s_begin, "protected_zone_merge", "s_end",
                          "finite and greater than s_begin", s_end, "m");
    }
    template <class Scalar>
    bool allows(const merge_candidate<Scalar>& c) const {
        return c.s_right <= begin_ || c.s_left >= end_;
    }

private:
    double begin_, end_;
};

/// A rule that allows a merge only when every one of its rules does.
template <class... Rules>
class all_of_merge_rules {
public:
    explicit all_of_merge_rules(Rules... rules) : rules_(std::move(rules)...) {}
    template <class Scalar>
    bool allows(const merge_candidate<Scalar>& c) const {
        return std::apply([&](const auto&... rule) { return (rule.allows(c) && ...); }, rules_);
    }

private:
    std::tuple<Rules...> rules_;
};

/// all_of(a, b, ...): the conjunction of merge rules.
template <class... Rules>
all_of_merge_rules<Rules...> all_of(Rules... rules) {
    static_assert((check_merge_rule<Rules>(), ..., true));
    return all_of_merge_rules<Rules...>(std::move(rules)...);
}

}  // namespace aancf
