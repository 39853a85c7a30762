#pragma once
/// @file marks.hpp
/// Marks (flags only: nothing has changed yet) and their execution on a problem and its state (THEORY.md
/// sections 4.6 and 6.4; deal.II's execute_coarsening_and_refinement). Markers and adaptation_rules make the
/// marks; apply_marks() divides (at any fraction of an element) and merges, and transfers q, q_dot, q_dd.
///
///     aancf::adaptation_marks marks;
///     marks.divide = {0, 3};  marks.divide_at = {0.5, 0.3};   // element 3 divided at 30 % of its length
///     marks.merge = {5};                                       // the pair (5, 6)
///     auto events = aancf::apply_marks(cable, q, q_dot, q_dd, marks);
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "aancf/adaptivity/state_transfer.hpp"
#include "aancf/mesh/mesh_change.hpp"

namespace aancf {

/// What was marked. Indices are elements of the current mesh, increasing. `merge` holds the first element i of
/// each pair (i, i + 1); the pairs do not overlap each other or any element marked for division.
/// `divide_at[k]` is the fraction of element divide[k]'s length where its new node goes, in (0, 1); an empty
/// divide_at means the centre for all (the paper's bisection).
struct adaptation_marks {
    std::vector<std::size_t> divide;
    std::vector<double> divide_at;
    std::vector<std::size_t> merge;
    bool empty() const { return divide.empty() && merge.empty(); }
    /// Where divide[k] is divided.
    double fraction(std::size_t k) const { return divide_at.empty() ? 0.5 : divide_at[k]; }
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

/// No-op observer for apply_marks.
struct ignore_adaptation_events {
    template <class Event>
    void operator()(const Event&) const {}
};

/// Executes `marks` on the problem and transfers q, q_dot, q_dd (state_transfer.hpp). Changes run from the
/// highest element index down, so every index still names the element it was marked on: a change at
/// element k renumbers only elements after k (or k + 1). Everything is checked before anything changes:
/// sizes, indices in range, no duplicate or overlapping marks, no deleted node with an attachment
/// (std::invalid_argument), and divide_at, if given, has one fraction in (0, 1) per division. Returns the
/// events in the order executed; replaying their changes in that order on the old mesh gives the new one.
/// `observer(event)` runs right after each change, with the problem and the state already on the new mesh
/// (a driver measures energies there). The integrator is not touched (it must be told of the new topology).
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
            fail("a state vector has size " + std::to_string(v->size()) + ", expected " +
                 std::to_string(problem.dofs()));

    const std::size_t n = problem.mesh().element_count();
    if (!marks.divide_at.empty() && marks.divide_at.size() != marks.divide.size())
        fail("divide_at has " + std::to_string(marks.divide_at.size()) + " fractions for " +
             std::to_string(marks.divide.size()) + " divisions");
    for (double xi : marks.divide_at)
        if (!(xi > 0 && xi < 1)) fail("a division fraction is " + std::to_string(xi) + ", not in (0, 1)");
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
        double xi;
    };
    std::vector<operation> operations;
    for (std::size_t k = 0; k < marks.divide.size(); ++k)
        operations.push_back({marks.divide[k], true, marks.fraction(k)});
    for (std::size_t i : marks.merge) operations.push_back({i, false, 0.0});
    std::sort(operations.begin(), operations.end(),
              [](const operation& a, const operation& b) { return a.element > b.element; });

    std::vector<adaptation_event<Scalar>> events;
    events.reserve(operations.size());
    for (const operation& op : operations) {
        if (op.divide) {
            auto change = problem.divide(op.element, op.xi);
            transfer_state<Problem::dim>(change, q, q_dot, q_dd);
            events.push_back({change, merge_jumps<Scalar>{}, problem.mesh().element_length(op.element),
                              problem.mesh().element_length(op.element + 1)});
            observer(events.back());
        } else {
            const Scalar L1 = problem.mesh().element_length(op.element);
            const Scalar L2 = problem.mesh().element_length(op.element + 1);
            auto change = problem.merge(op.element);
            const merge_jumps<Scalar> jumps = merge_jumps_of<Problem::dim>(change, q, L1);
            transfer_state<Problem::dim>(change, q, q_dot, q_dd);
            events.push_back({change, jumps, L1, L2});
            observer(events.back());
        }
    }
    return events;
}

}  // namespace aancf
