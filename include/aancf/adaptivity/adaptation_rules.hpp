#pragma once
/// @file adaptation_rules.hpp
/// The rules every marker needs, written once (THEORY.md section 4.6): they turn a marker's proposal
/// into marks that can be executed. A division is refused when it would make an element shorter than
/// min_length, when the element count would pass max_elements (then the largest indicators win), or when the
/// element was made by a merge less than min_dwell ago; a merge is refused when the pair overlaps a division or
/// an earlier merge, when the merged element would be longer than l_max, when its middle node carries an
/// attachment, when either element was made less than min_dwell ago, when the merged indicator times
/// `hysteresis` exceeds the marker's divide threshold (it would be divided again), or when the merge rule
/// says no. The schedule of the checks (every N steps, or every DT of simulated time) is here too.
///
///     aancf::adaptation_rules rules;
///     rules.l_max = 0.9;             // the paper's longest merged element [m]
///     rules.min_dwell = 0.02;        // [s]
///     rules.check_interval = 0.005;  // check every 5 ms of simulated time
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/adaptivity/marks.hpp"
#include "aancf/adaptivity/markers.hpp"
#include "aancf/adaptivity/merge_rules.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// Where a marked element is divided.
enum class divide_point {
    midpoint,        ///< at its centre (the paper's bisection; the mesh stays dyadic)
    equidistribute,  ///< where the estimator's split_fraction() splits its estimated error evenly
};

inline const char* to_string(divide_point p) { return p == divide_point::midpoint ? "midpoint" : "equidistribute"; }

/// How an element came to be, for the dwell rule.
struct element_origin {
    double born = -std::numeric_limits<double>::infinity();  ///< time it was made [s] (-inf: the initial mesh)
    bool by_merge = false;                                   ///< made by a merge (else by a divide or initially)
};

/// The shared rules and the check schedule. Defaults: no limit on length or dwell, a check after every step.
struct adaptation_rules {
    double min_length = 1e-3;                                ///< no division makes an element shorter than this [m]
    std::size_t max_elements = 10000;                        ///< no division makes the count exceed this
    double l_max = std::numeric_limits<double>::infinity();  ///< no merge makes an element longer than this [m]
    double min_dwell = 0;   ///< an element is not merged within this time of its making, nor divided within it
                            ///< of the merge that made it [s]
    double hysteresis = 1;  ///< a merge needs merged indicator * hysteresis <= the marker's divide threshold
    std::size_t check_every_steps = 1;  ///< check after every N-th converged step (when check_interval is 0)
    double check_interval = 0;          ///< > 0: check whenever this much simulated time has passed [s]
    divide_point divide_at = divide_point::midpoint;
    double min_split_fraction = 0.25;  ///< equidistribute: the new node stays in [this, 1 - this] of the element

    /// Relative slack on l_max: element lengths are differences of node coordinates, so a pair meant to be
    /// exactly l_max long (0.7 .. 1.6 m gives 0.9000000000000001) must not be refused for round-off.
    static constexpr double length_slack = 1e-12;

    /// Throws std::invalid_argument naming the first rule out of range.
    void validate() const {
        const char* who = "adaptation_rules";
        require_positive(min_length, who, "min_length", "m");
        require_parameter(max_elements >= 1, who, "max_elements", ">= 1", max_elements);
        require_parameter(!std::isnan(l_max) && l_max > 0, who, "l_max", "positive", l_max, "m");
        require_non_negative(min_dwell, who, "min_dwell", "s");
        require_parameter(is_finite(hysteresis) && hysteresis >= 1, who, "hysteresis", ">= 1 and finite", hysteresis);
        require_parameter(check_every_steps >= 1, who, "check_every_steps", ">= 1", check_every_steps);
        require_non_negative(check_interval, who, "check_interval", "s");
        require_parameter(is_finite(min_split_fraction) && min_split_fraction > 0 && min_split_fraction <= 0.5, who,
                          "min_split_fraction", "in (0, 0.5]", min_split_fraction);
    }

    /// True when a check is due after `steps` converged steps at time t, the last check having been at
    /// last_check_time.
    bool check_due(std::size_t steps, double t, double last_check_time) const {
        if (check_interval > 0) return t - last_check_time >= check_interval * (1 - 1e-9);
        return steps % check_every_steps == 0;
    }
};

/// Applies the rules to a proposal (THEORY.md section 4.6): returns the marks to execute. `eta` are the element
/// indicators, `merged` the merged-pair indicators (empty: no merges), `fractions` where each element would
/// be divided (empty: at the centre), `origins` one per element. The merge rule is asked last, for the pairs
/// that passed every other rule. The proposal is not changed.
template <class Problem, class MergeRule>
adaptation_marks apply_rules(const adaptation_rules& rules, const adaptation_context<Problem>& ctx,
                             const mark_proposal& proposal, const std::vector<double>& eta,
                             const std::vector<double>& merged, const std::vector<double>& fractions,
                             const std::vector<element_origin>& origins, const MergeRule& merge_rule) {
    const auto& mesh = ctx.mesh();
    const std::size_t n = mesh.element_count();
    adaptation_marks marks;
    const auto fraction = [&](std::size_t i) { return fractions.empty() ? 0.5 : fractions[i]; };
    const auto recently_made = [&](std::size_t i) { return ctx.t - origins[i].born < rules.min_dwell; };

    for (std::size_t i : proposal.divide) {
        const double xi = fraction(i);
        if (!(mesh.element_length(i) * std::min(xi, 1 - xi) >= rules.min_length)) continue;
        if (origins[i].by_merge && recently_made(i)) continue;
        marks.divide.push_back(i);
    }
    const std::size_t room = rules.max_elements > n ? rules.max_elements - n : 0;
    if (marks.divide.size() > room) {
        std::stable_sort(marks.divide.begin(), marks.divide.end(),
                         [&](std::size_t a, std::size_t b) { return eta[a] > eta[b]; });
        marks.divide.resize(room);
        std::sort(marks.divide.begin(), marks.divide.end());
    }
    if (!fractions.empty())
        for (std::size_t i : marks.divide) marks.divide_at.push_back(fraction(i));

    if (merged.empty()) return marks;
    std::vector<bool> taken(n, false);
    for (std::size_t i : marks.divide) taken[i] = true;
    for (std::size_t i : proposal.merge) {
        if (i + 1 >= n || taken[i] || taken[i + 1]) continue;
        const double merged_length = mesh.node_at(i + 2).s - mesh.node_at(i).s;
        if (!(merged_length <= rules.l_max * (1 + adaptation_rules::length_slack))) continue;
        if (ctx.problem.node_carries_attachment(mesh.node_at(i + 1).id)) continue;
        if (recently_made(i) || recently_made(i + 1)) continue;
        if (std::isfinite(proposal.divide_threshold) && !(merged[i] * rules.hysteresis <= proposal.divide_threshold))
            continue;
        constexpr int node = Problem::node_dofs;
        const Eigen::Matrix<double, 3 * node, 1> three =
            ctx.q.template segment<3 * node>(static_cast<Eigen::Index>(node * i));
        const merge_candidate<double> candidate{
            ctx.t,
            i,
            mesh.node_at(i).id,
            mesh.node_at(i + 1).id,
            mesh.node_at(i + 2).id,
            mesh.node_at(i).s,
            mesh.node_at(i + 1).s,
            mesh.node_at(i + 2).s,
            predict_merge_jumps(mesh.element_length(i), mesh.element_length(i + 1), three),
            merged[i]};
        if (!merge_rule.allows(candidate)) continue;
        marks.merge.push_back(i);
        taken[i] = taken[i + 1] = true;
    }
    std::sort(marks.merge.begin(), marks.merge.end());
    return marks;
}

/// Keeps element_origin per element through the changes apply_marks() executes (call it from its observer:
/// the events come highest index first, so each index is valid on the mesh it names).
inline void record_origin(std::vector<element_origin>& origins, mesh_action action, std::size_t element, double t) {
    const auto at = origins.begin() + static_cast<std::ptrdiff_t>(element);
    if (action == mesh_action::divide) {
        *at = element_origin{t, false};
        origins.insert(at + 1, element_origin{t, false});
    } else {
        *at = element_origin{t, true};
        origins.erase(at + 1);
    }
}

}  // namespace aancf
