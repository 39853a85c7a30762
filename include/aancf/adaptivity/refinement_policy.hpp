#pragma once
/// @file refinement_policy.hpp
/// The paper's bending-angle refinement policy (sect. 7.2; THEORY.md section 4): marking sets flags only
/// (deal.II's GridRefinement), apply_marks() executes them on a problem and its state.
///
///     aancf::bending_angle_refinement<double> refinement;          // phi_max 0.6, phi_min 0.25, l_max 0.9
///     if (refinement.is_check_step(step)) {
///         auto marks = refinement.mark(cable, q, aancf::plain_merge{});
///         auto events = aancf::apply_marks(cable, q, q_dot, q_dd, marks);   // log them; then tell the stepper
///     }
///
/// The problem type needs what cable_problem offers: mesh() (element_count, element_length, node_at(j).id
/// and .s), element(i).bending_angle(e), node_carries_attachment(id), dofs(), divide(i), merge(i).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "aancf/adaptivity/state_transfer.hpp"
#include "aancf/mesh/mesh_change.hpp"
#include "aancf/model/cable_properties.hpp"

namespace aancf {

/// What a refinement policy marked (flags only; nothing has changed yet). Indices are elements of the
/// current mesh, increasing. `merge` holds the first element i of each pair (i, i + 1); the pairs do not
/// overlap each other or any element marked for division.
struct adaptation_marks {
    std::vector<std::size_t> divide;
    std::vector<std::size_t> merge;
    bool empty() const { return divide.empty() && merge.empty(); }
};

/// The bending angle phi_i of every element at state q (the paper's error estimator, sect. 7.1;
/// THEORY.md section 1). Throws std::invalid_argument if q does not have problem.dofs() entries.
template <class Problem>
std::vector<typename Problem::scalar> bending_angles(const Problem& problem, const typename Problem::vector& q) {
    if (q.size() != problem.dofs())
        throw std::invalid_argument("bending_angles: q has size " + std::to_string(q.size()) + ", expected " +
                                    std::to_string(problem.dofs()));
    const std::size_t n = problem.mesh().element_count();
    std::vector<typename Problem::scalar> phi(n);
    for (std::size_t i = 0; i < n; ++i)
        phi[i] = problem.element(i).bending_angle(q.template segment<8>(static_cast<Eigen::Index>(4 * i)));
    return phi;
}

/// Parameters of bending_angle_refinement; the defaults are the paper's benchmark (sect. 8).
template <class Scalar = double>
struct bending_angle_parameters {
    Scalar phi_max = Scalar(0.6);      ///< divide when |phi_i| > phi_max [rad]
    Scalar phi_min = Scalar(0.25);     ///< merge only when |phi_i + phi_{i+1}| < phi_min [rad]
    Scalar l_max = Scalar(0.9);        ///< merge only when L_i + L_{i+1} <= l_max [m]
    Scalar min_length = Scalar(1e-3);  ///< divide only when L_i / 2 >= min_length [m] (never binds in the benchmark)
    std::size_t max_elements = 10000;  ///< divide only while the element count (before merges) stays <= this
    std::size_t check_every = 1;       ///< mark after every check_every-th converged step
    /// |phi| <= straight_angle counts as straight, with no bending direction (it may merge with a neighbour
    /// bending either way). The default 0 treats only exact zeros (+0 and -0) so; a tiny positive value
    /// keeps round-off noise of a straight cable from blocking merges by its random sign. [rad]
    Scalar straight_angle = Scalar(0);
};

/// The paper's bending-angle policy (sect. 7.2; THEORY.md section 4) as marking rules:
/// - divide element i when |phi_i| > phi_max, L_i / 2 >= min_length and the element count allows; when
///   max_elements allows fewer divisions than are asked for, the largest |phi_i| win;
/// - merge the pair (i, i + 1), chosen greedily left to right without overlap, when neither is marked for
///   division, they bend the same way (phi_i phi_{i+1} >= 0 after angles with |phi| <= straight_angle are
///   set to zero: a straight element has no direction, and then |phi_i + phi_{i+1}| < phi_min still bounds
///   each angle, the paper's reason for the sign rule), |phi_i + phi_{i+1}| < phi_min, the merged length
///   s_{i+2} - s_i <= l_max (1 + length_slack), their common node carries no attachment, and
///   merge_policy.allows(predict_merge_jumps(...)).
/// The merged element keeps the outer slopes, so its bending angle is phi_i + phi_{i+1} (< phi_min < phi_max:
/// it is not divided again at the next check). The policy has no state: is_check_step() reads a step count
/// the driver keeps.
template <class Scalar = double>
class bending_angle_refinement {
public:
    using parameters = bending_angle_parameters<Scalar>;
    using vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

    /// Relative slack on l_max: element lengths are differences of node coordinates, so a pair meant to be
    /// exactly l_max long (0.7 .. 1.6 m gives 0.9000000000000001) must not be refused for round-off.
    static constexpr double length_slack = 1e-12;

    /// Throws std::invalid_argument naming the parameter and its value unless 0 < phi_min < phi_max (finite),
    /// 0 <= straight_angle < phi_min, l_max > 0, min_length > 0, max_elements >= 1 and check_every >= 1.
    explicit bending_angle_refinement(const parameters& p = parameters()) : p_(p) {
        const char* who = "bending_angle_refinement";
        require_positive(p.phi_min, who, "phi_min", "rad");
        require_positive(p.phi_max, who, "phi_max", "rad");
        require_parameter(p.phi_min < p.phi_max, who, "phi_min", "less than phi_max", p.phi_min, "rad");
        require_non_negative(p.straight_angle, who, "straight_angle", "rad");
        require_parameter(p.straight_angle < p.phi_min, who, "straight_angle", "less than phi_min", p.straight_angle,
                          "rad");
        require_positive(p.l_max, who, "l_max", "m");
        require_positive(p.min_length, who, "min_length", "m");
        require_parameter(p.max_elements >= 1, who, "max_elements", ">= 1", p.max_elements);
        require_parameter(p.check_every >= 1, who, "check_every", ">= 1", p.check_every);
    }

    const parameters& params() const { return p_; }

    /// True when marking is due after `completed_steps` converged steps (every check_every-th step).
    bool is_check_step(std::size_t completed_steps) const { return completed_steps % p_.check_every == 0; }

    /// Marks divisions and merges for state q (flags only). Throws std::invalid_argument on a wrong size of q.
    /// Non-finite angles mark nothing.
    template <class Problem, class MergePolicy>
    adaptation_marks mark(const Problem& problem, const vector& q, const MergePolicy& merge_policy) const {
        using std::abs;
        const std::vector<Scalar> phi = bending_angles(problem, q);
        const auto& mesh = problem.mesh();
        const std::size_t n = mesh.element_count();
        adaptation_marks marks;

        for (std::size_t i = 0; i < n; ++i)
            if (abs(phi[i]) > p_.phi_max && mesh.element_length(i) / 2 >= p_.min_length) marks.divide.push_back(i);
        const std::size_t room = p_.max_elements > n ? p_.max_elements - n : 0;
        if (marks.divide.size() > room) {
            std::stable_sort(marks.divide.begin(), marks.divide.end(),
                             [&](std::size_t a, std::size_t b) { return abs(phi[a]) > abs(phi[b]); });
            marks.divide.resize(room);
            std::sort(marks.divide.begin(), marks.divide.end());
        }

        std::vector<bool> dividing(n, false);
        for (std::size_t i : marks.divide) dividing[i] = true;
        for (std::size_t i = 0; i + 1 < n; ++i) {
            if (dividing[i] || dividing[i + 1]) continue;
            if (direction(phi[i]) * direction(phi[i + 1]) < 0) continue;
            if (!(abs(phi[i] + phi[i + 1]) < p_.phi_min)) continue;
            const Scalar merged_length = mesh.node_at(i + 2).s - mesh.node_at(i).s;
            if (!(merged_length <= p_.l_max * (1 + Scalar(length_slack)))) continue;
            if (problem.node_carries_attachment(mesh.node_at(i + 1).id)) continue;
            const Eigen::Matrix<Scalar, 12, 1> three = q.template segment<12>(static_cast<Eigen::Index>(4 * i));
            if (!merge_policy.allows(predict_merge_jumps(mesh.element_length(i), mesh.element_length(i + 1), three)))
                continue;
            marks.merge.push_back(i);
            ++i;  // the pair (i + 1, i + 2) would overlap this one
        }
        return marks;
    }

private:
    /// +1, -1, or 0 for a straight element (|phi| <= straight_angle, including -0).
    int direction(Scalar phi) const {
        using std::abs;
        if (!(abs(phi) > p_.straight_angle)) return 0;
        return phi > 0 ? 1 : -1;
    }

    parameters p_;
};

/// One executed change, for logs: the mesh record, the jumps of q at the deleted node (zero for a divide),
/// and the reference lengths of the two elements that meet at the created or deleted node (divide: the new
/// halves; merge: L1 and L2 of the old pair).
template <class Scalar = double>
struct adaptation_event {
    mesh_change<Scalar> change;
    merge_jumps<Scalar> jumps;
    Scalar left_length;
    Scalar right_length;
};

/// Executes `marks` on the problem and transfers q, q_dot, q_dd (state_transfer.hpp). Changes run from the
/// highest element index down, so every index still names the element it was marked on: a change at
/// element k renumbers only elements after k (or k + 1). Everything is checked before anything changes:
/// sizes, indices in range, no duplicate or overlapping marks, no deleted node with an attachment
/// (std::invalid_argument). Returns the events in the order executed; replaying their changes in that order
/// on the old mesh gives the new one. `observer(event)` runs right after each change, with the problem and
/// the state already on the new mesh (a driver measures energies there). The integrator is not touched (it
/// must be told of the new topology).
/// No-op observer for apply_marks.
struct ignore_adaptation_events {
    template <class Event>
    void operator()(const Event&) const {}
};

template <class Problem, class Observer = ignore_adaptation_events>
std::vector<adaptation_event<typename Problem::scalar>> apply_marks(Problem& problem, typename Problem::vector& q,
                                                                    typename Problem::vector& q_dot,
                                                                    typename Problem::vector& q_dd,
                                                                    const adaptation_marks& marks,
                                                                    Observer&& observer = Observer{}) {
    using Scalar = typename Problem::scalar;
    const char* who = "apply_marks";
    const auto fail = [who](const std::string& what) { throw std::invalid_argument(std::string(who) + ": " + what); };
    for (const auto* v : {&q, &q_dot, &q_dd})
        if (v->size() != problem.dofs())
            fail("a state vector has size " + std::to_string(v->size()) + ", expected " + std::to_string(problem.dofs()));

    const std::size_t n = problem.mesh().element_count();
    // owner[i]: 0 untouched, 1 divided, 2 in a merged pair
    std::vector<int> owner(n, 0);
    for (std::size_t i : marks.divide) {
        if (i >= n) fail("divide mark " + std::to_string(i) + " is out of range (" + std::to_string(n) + " elements)");
        if (owner[i] != 0) fail("element " + std::to_string(i) + " is marked twice");
        owner[i] = 1;
    }
    for (std::size_t i : marks.merge) {
        if (i + 1 >= n)
            fail("merge mark " + std::to_string(i) + " has no right neighbour (" + std::to_string(n) + " elements)");
        if (owner[i] != 0 || owner[i + 1] != 0)
            fail("merge pair (" + std::to_string(i) + ", " + std::to_string(i + 1) + ") overlaps another mark");
        owner[i] = owner[i + 1] = 2;
        const std::size_t id = problem.mesh().node_at(i + 1).id;
        if (problem.node_carries_attachment(id))
            fail("merge pair (" + std::to_string(i) + ", " + std::to_string(i + 1) + ") would delete node id " +
                 std::to_string(id) + ", which carries an attachment");
    }

    struct operation {
        std::size_t element;
        bool divide;
    };
    std::vector<operation> operations;
    for (std::size_t i : marks.divide) operations.push_back({i, true});
    for (std::size_t i : marks.merge) operations.push_back({i, false});
    std::sort(operations.begin(), operations.end(),
              [](const operation& a, const operation& b) { return a.element > b.element; });

    std::vector<adaptation_event<Scalar>> events;
    events.reserve(operations.size());
    for (const operation& op : operations) {
        if (op.divide) {
            auto change = problem.divide(op.element);
            transfer_state(change, q, q_dot, q_dd);
            events.push_back({change, merge_jumps<Scalar>{}, problem.mesh().element_length(op.element),
                              problem.mesh().element_length(op.element + 1)});
            observer(events.back());
        } else {
            const Scalar L1 = problem.mesh().element_length(op.element);
            const Scalar L2 = problem.mesh().element_length(op.element + 1);
            auto change = problem.merge(op.element);
            const merge_jumps<Scalar> jumps = merge_jumps_of(change, q, L1);
            transfer_state(change, q, q_dot, q_dd);
            events.push_back({change, jumps, L1, L2});
            observer(events.back());
        }
    }
    return events;
}

}  // namespace aancf
