#pragma once
/// @file adaptive_driver.hpp
/// The AANCF loop (THEORY.md section 4; the paper's Fig. 2): after every converged step (every
/// check_every-th), the refinement policy marks divisions and merges, the marks are executed on the
/// problem and its state one change at a time, each change is logged with the mechanical energy before
/// and after it, and the stepper is restarted on the new mesh (pattern, symbolic analysis, consistent
/// q_dd and lambda). It is the hook that simulation::run_to calls after each step.
///
///     aancf::adaptive_driver driver(aancf::bending_angle_refinement<double>{}, aancf::plain_merge{});
///     sim.run_to(3.0, 2.5e-4, driver);
///     for (const auto& e : driver.events()) ...   // e.t, e.action, e.x0, e.x1, e.dq_d0, e.energy_before, ...
#include <cstddef>
#include <vector>

#include "aancf/adaptivity/merge_policies.hpp"
#include "aancf/adaptivity/refinement_policy.hpp"
#include "aancf/adaptivity/state_transfer.hpp"
#include "aancf/mesh/mesh_change.hpp"

namespace aancf {

/// One logged mesh change. Energies are T + U + V [J] of the whole system just before and after it.
struct adaptation_log_entry {
    double t;                ///< [s]
    mesh_action action;      ///< divide or merge
    std::size_t element;     ///< index of the element divided, or of the first of the merged pair (before the change)
    double x0, x1;           ///< material coordinates spanned by the element(s) concerned [m]
    double length;           ///< reference length of the divided element, or of the merged one [m]
    double dq_d0, dq_d1;     ///< |jump| of the deleted node's position [m] and slope [-] (0 for a divide)
    double energy_before, energy_after;
};

template <class Refinement, class MergePolicy>
class adaptive_driver {
public:
    adaptive_driver(Refinement refinement, MergePolicy merge_policy)
        : refinement_(std::move(refinement)), merge_policy_(std::move(merge_policy)) {}

    const Refinement& refinement() const { return refinement_; }
    const MergePolicy& merge_policy() const { return merge_policy_; }
    const std::vector<adaptation_log_entry>& events() const { return events_; }

    /// The hook: marks and executes changes after a converged step; returns true if the mesh changed
    /// (the simulation then restarts its stepper on the new mesh).
    template <class Simulation>
    bool operator()(Simulation& sim) {
        ++steps_;
        if (!refinement_.is_check_step(steps_)) return false;
        auto& problem = sim.problem();
        auto& state = sim.mutable_state();
        const adaptation_marks marks = refinement_.mark(problem, state.q, merge_policy_);
        if (marks.empty()) return false;
        // the observer logs each change with the energy just before and after it
        double before = mechanical_energy(problem, state);
        apply_marks(problem, state.q, state.q_dot, state.q_ddot, marks, [&](const auto& event) {
            const double after = mechanical_energy(problem, state);
            const auto& c = event.change;
            events_.push_back({state.t, c.action, c.element, c.x0, c.x1, c.x1 - c.x0, event.jumps.position_norm(),
                               event.jumps.slope_norm(), before, after});
            before = after;
        });
        return true;
    }

private:
    template <class Problem, class State>
    static double mechanical_energy(const Problem& problem, const State& state) {
        return problem.kinetic_energy(state.q_dot) + problem.strain_energy(state.q) + problem.gravity_potential(state.q);
    }

    Refinement refinement_;
    MergePolicy merge_policy_;
    std::size_t steps_ = 0;
    std::vector<adaptation_log_entry> events_;
};

}  // namespace aancf
