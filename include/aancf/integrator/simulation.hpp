#pragma once
/// @file simulation.hpp
/// Runs a problem with a stepper over time, keeps the energy balance, and lets a hook change the mesh
/// between steps (THEORY.md sections 2-4).
///
/// The dissipated energy W_d = Int_0^t q_dot^T (-Q_d) dt is integrated with the trapezoidal rule over
/// every step (second order, like HHT itself), so T + U + V + W_d stays constant up to the integrator's
/// own numerical dissipation (alpha < 0) and, on an adaptive mesh, the jumps of a merge.
///
///     aancf::simulation sim(cable, stepper, {0, q0, v0});
///     sim.run_to(3.0, 2.5e-4, [](auto&) { return false; });   // the hook returns true if it changed the mesh
///     auto e = sim.energies();                                 // e.kinetic, e.strain, e.gravity, e.dissipated, e.total
#include <cmath>
#include <stdexcept>

#include "aancf/integrator/hht_index3.hpp"
#include "aancf/model/cable_properties.hpp"

namespace aancf {

/// Energies of a state [J]: kinetic T, strain U, gravity potential V, dissipated W_d and their sum.
struct energy_sample {
    double kinetic = 0, strain = 0, gravity = 0, dissipated = 0, total = 0;
};

template <class Problem, class Stepper>
class simulation {
public:
    simulation(Problem& problem, Stepper& stepper, dynamic_state<double> initial)
        : problem_(problem), stepper_(stepper), state_(std::move(initial)) {
        stepper_.initialize(problem_, state_);
        power_ = problem_.damping_power(state_.q, state_.q_dot);
    }

    Problem& problem() { return problem_; }
    const Problem& problem() const { return problem_; }
    const Stepper& stepper() const { return stepper_; }
    const dynamic_state<double>& state() const { return state_; }
    /// For a mesh-change hook: the state to transfer (then call on_topology_change()).
    dynamic_state<double>& mutable_state() { return state_; }
    double dissipated_energy() const { return dissipated_; }

    energy_sample energies() const {
        energy_sample e;
        e.kinetic = problem_.kinetic_energy(state_.q_dot);
        e.strain = problem_.strain_energy(state_.q);
        e.gravity = problem_.gravity_potential(state_.q);
        e.dissipated = dissipated_;
        e.total = e.kinetic + e.strain + e.gravity + e.dissipated;
        return e;
    }

    /// After the hook changed the problem's topology and transferred the state: the stepper's restart()
    /// (pattern, symbolic analysis, q_dd and lambda consistent on the new mesh; the old HHT history means
    /// nothing there).
    void on_topology_change() {
        stepper_.restart(problem_, state_);
        power_ = problem_.damping_power(state_.q, state_.q_dot);
    }

    /// Advances to t_target in equal steps no larger than dt; after each step calls hook(*this), which
    /// returns true if it changed the mesh (then on_topology_change() runs here).
    template <class Hook>
    void run_to(double t_target, double dt, Hook&& hook) {
        require_positive(dt, "simulation::run_to", "dt", "s");
        require_parameter(std::isfinite(t_target), "simulation::run_to", "t_target", "finite", t_target, "s");
        const double span = t_target - state_.t;
        if (span <= 0) return;
        // equal steps that land exactly on t_target; a span that is a whole number of dt within
        // round-off does not get an extra sliver step
        const long steps = std::max(1L, static_cast<long>(std::ceil(span / dt * (1 - 1e-9))));
        const double t_start = state_.t, h = span / static_cast<double>(steps);
        for (long k = 1; k <= steps; ++k) {
            const double t_next = k == steps ? t_target : t_start + static_cast<double>(k) * h;
            stepper_.advance(problem_, state_, t_next - state_.t);
            const double power = problem_.damping_power(state_.q, state_.q_dot);
            dissipated_ += step_dissipation(power);
            if (hook(*this)) on_topology_change();
        }
    }

private:
    double step_dissipation(double power) {
        const double h = state_.t - last_time_;
        last_time_ = state_.t;
        const double w = h / 2 * (power_ + power);
        power_ = power;
        return w;
    }

    Problem& problem_;
    Stepper& stepper_;
    dynamic_state<double> state_;
    double dissipated_ = 0;
    double power_ = 0;
    double last_time_ = state_.t;
};

}  // namespace aancf
