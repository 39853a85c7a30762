#pragma once
/// @file simulation.hpp
/// Runs a problem with a stepper over time, keeps the energy balance, and lets a hook change the mesh
/// between steps (THEORY.md sections 2-4).
///
/// The dissipated energy W_d = Int_0^t q_dot^T (-Q_d) dt is integrated with the trapezoidal rule over
/// every step (second order, like HHT itself), so T + U + V + W_d stays constant up to the integrator's
/// own numerical dissipation (alpha < 0) and, on an adaptive mesh, the jumps of a merge. The power at the
/// end of a step is the one the stepper computed in its last force evaluation of the step (a stepper with
/// damping_power(), as hht_index3), which is the converged state to within the Newton increment
/// tolerance, so no extra pass over the elements is made; for another stepper the problem's
/// damping_power(q, q_dot) is evaluated after each step. With loads added as types (cable_problem's
/// has_added_loads: buoyancy, drag, a seabed), their potential enters the balance (energy_sample::loads) and
/// their dissipated power W_d's integrand, evaluated after each step (THEORY.md section 2.4). After a step in which
/// the problem's time-dependent model changed abruptly (its changes_abruptly(t_n, t_n+1): a winch that min_length
/// stops, THEORY.md section 11.3) the stepper restarts, as after a mesh change, before the hook sees the state.
///
///     aancf::simulation sim(cable, stepper, {0, q0, v0});
///     sim.run_to(3.0, 2.5e-4);                                // steps of 2.5e-4 s, the last one shortened to hit 3 s
///     sim.run_to(4.0, 2.5e-4, [](auto&) { return false; });   // a hook after each step; true if it changed the mesh
///     auto e = sim.energies();                                 // e.kinetic, e.strain, e.gravity, e.dissipated,
///         e.total
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "aancf/integrator/dae_problem.hpp"
#include "aancf/integrator/step_control.hpp"
#include "aancf/io/state_stream.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// Energies of a state [J]: kinetic T, strain U, gravity potential V, dissipated W_d and their sum.
struct energy_sample {
    double kinetic = 0, strain = 0, gravity = 0, dissipated = 0, total = 0;
    double loads = 0;  ///< the potential of the loads added as types [J] (0 without; in total)
};

/// Where a run_to() in progress is: the time it started from and the steps it has taken (step k ends at
/// start + k dt). After its last step, {t_target, 0}: the next run_to starts there.
struct run_position {
    double start = 0;  ///< [s]
    double steps = 0;  ///< a whole number
};

/// What the simulation itself carries between steps (a checkpoint's part): the dissipated energy,
/// the damping power and time of the last step (the trapezoidal rule's left end) and the run position.
struct simulation_state {
    double dissipated = 0;  ///< W_d [J]
    double power = 0;       ///< [W]
    double last_time = 0;   ///< [s]
    run_position position;

    /// The 5 doubles in the order of docs/CHECKPOINT.md ("simulation").
    void save_state(state_writer& out) const {
        out.write_double(dissipated);
        out.write_double(power);
        out.write_double(last_time);
        out.write_double(position.start);
        out.write_double(position.steps);
    }
    void load_state(state_reader& in) {
        dissipated = in.read_double("dissipated energy");
        power = in.read_double("damping power");
        last_time = in.read_double("last time");
        position.start = in.read_double("run position start");
        position.steps = in.read_double("run position steps");
    }
};

namespace detail {
template <class Stepper, class = void>
struct reports_damping_power : std::false_type {};
template <class Stepper>
struct reports_damping_power<Stepper, std::void_t<decltype(double(std::declval<const Stepper&>().damping_power()))>>
    : std::true_type {};

/// A problem with loads added as types (cable_problem: has_added_loads, added_load_potential, added_load_power),
/// whose energy terms enter the balance.
/// A problem with a winch (cable_problem: has_winch, winch_power), whose power enters the balance.
template <class Problem, class = void>
struct has_winch_power : std::false_type {};
template <class Problem>
struct has_winch_power<Problem, std::void_t<decltype(bool(std::declval<const Problem&>().has_winch())),
                                            decltype(double(std::declval<const Problem&>().winch_power(
                                                0.0, std::declval<const typename Problem::vector&>(),
                                                std::declval<const typename Problem::vector&>(),
                                                std::declval<const typename Problem::vector&>())))>> : std::true_type {
};

/// A problem whose time-dependent model can change abruptly (dae_problem.hpp: changes_abruptly).
template <class Problem, class = void>
struct has_abrupt_changes : std::false_type {};
template <class Problem>
struct has_abrupt_changes<Problem,
                          std::void_t<decltype(bool(std::declval<const Problem&>().changes_abruptly(0.0, 0.0)))>>
    : std::true_type {};

/// A stepper that can take error-controlled steps (hht_index3): local_error(state, h, tol, rtol) of an attempt,
/// try_step with an accept predicate and set_increment_floor(m), Newton's tolerance per attempt (step_control.hpp).
template <class Stepper, class = void>
struct measures_local_error : std::false_type {};
template <class Stepper>
struct measures_local_error<Stepper, std::void_t<decltype(double(std::declval<const Stepper&>().local_error(
                                                     std::declval<const dynamic_state<double>&>(), 0.0, 0.0, 0.0))),
                                                 decltype(std::declval<Stepper&>().set_increment_floor(0.0))>>
    : std::true_type {};

template <class Problem, class = void>
struct has_added_load_energy : std::false_type {};
template <class Problem>
struct has_added_load_energy<Problem, std::void_t<decltype(bool(std::declval<const Problem&>().has_added_loads())),
                                                  decltype(double(std::declval<const Problem&>().added_load_potential(
                                                      0.0, std::declval<const typename Problem::vector&>()))),
                                                  decltype(double(std::declval<const Problem&>().added_load_power(
                                                      0.0, std::declval<const typename Problem::vector&>(),
                                                      std::declval<const typename Problem::vector&>())))>>
    : std::true_type {};
}  // namespace detail

/// Problem: a problem of integrator/dae_problem.hpp with its energies (has_energies_v), and
/// damping_power(q, q_dot) for a Stepper without damping_power(); Stepper: initialize, restart and advance as
/// hht_index3's (which checks that Problem is the DAE problem it integrates).
template <class Problem, class Stepper>
class simulation {
    static_assert((check_constrained_problem<Problem>(), check_energies<Problem>(), true));
    static_assert(detail::reports_damping_power<Stepper>::value || detail::has_damping_power<Problem>::value,
                  "aancf: simulation needs the damping power: a Stepper with `double damping_power() const` or "
                  "a Problem with `double damping_power(q, q_dot) const` (see aancf/integrator/dae_problem.hpp)");

public:
    simulation(Problem& problem, Stepper& stepper, dynamic_state<double> initial)
        : problem_(problem), stepper_(stepper), state_(std::move(initial)) {
        stepper_.initialize(problem_, state_);
        power_ = power_now();
    }

    Problem& problem() { return problem_; }
    const Problem& problem() const { return problem_; }
    const Stepper& stepper() const { return stepper_; }
    const dynamic_state<double>& state() const { return state_; }
    /// For a mesh-change hook: the state to transfer (then call on_topology_change()).
    dynamic_state<double>& mutable_state() { return state_; }
    double dissipated_energy() const { return dissipated_; }
    /// Where the run_to() in progress (or the last one) is.
    const run_position& position() const { return position_; }

    /// The simulation's own part of a checkpoint, in the state protocol of aancf/adaptivity/policy_state.hpp:
    /// the dissipated energy, the damping power and time of the last step and the run position
    /// (simulation_state). The stepper's part is the stepper's own (hht_index3::save_state), and the state
    /// (t, q, q_dot, q_dd, lambda) is set by restart_from_checkpoint() after load_state(), on the restored
    /// problem; then the stepper restarts from its own checkpoint (hht_index3::restart_from_checkpoint).
    /// An error-controlled step's controller is a part of its own (step_control(): save_state, load_state).
    void save_state(state_writer& out) const {
        simulation_state{dissipated_, power_, last_time_, position_}.save_state(out);
    }
    /// Reads what save_state() wrote; throws state_stream_error if it is truncated, std::invalid_argument for
    /// non-finite values or a run position that is not a step count.
    void load_state(state_reader& in) {
        simulation_state saved;
        saved.load_state(in);
        require_parameter(
            std::isfinite(saved.dissipated) && std::isfinite(saved.power) && std::isfinite(saved.last_time),
            "simulation::load_state", "dissipated energy, power and time", "finite", saved.dissipated);
        require_parameter(std::isfinite(saved.position.start) && saved.position.steps >= 0 &&
                              saved.position.steps == std::floor(saved.position.steps) && saved.position.steps < 1e15,
                          "simulation::load_state", "position.steps", "a whole number >= 0", saved.position.steps);
        dissipated_ = saved.dissipated;
        power_ = saved.power;
        last_time_ = saved.last_time;
        position_ = saved.position;
    }
    /// Sets the state of a checkpoint (after load_state()); the stepper is restarted separately on the restored
    /// problem. Throws std::invalid_argument for a non-finite time.
    void restart_from_checkpoint(dynamic_state<double> state) {
        require_parameter(std::isfinite(state.t), "simulation::restart_from_checkpoint", "t", "finite", state.t, "s");
        state_ = std::move(state);
    }

    energy_sample energies() const {
        energy_sample e;
        if constexpr (detail::has_winch_power<Problem>::value) problem_.set_time(state_.t);  // the winch's element
        if constexpr (detail::has_configuration_kinetic_energy<Problem>::value)
            e.kinetic = problem_.kinetic_energy(state_.q, state_.q_dot);  // with M(q) (THEORY.md section 10.6)
        else
            e.kinetic = problem_.kinetic_energy(state_.q_dot);
        e.strain = problem_.strain_energy(state_.q);
        e.gravity = problem_.gravity_potential(state_.q);
        e.dissipated = dissipated_;
        e.total = e.kinetic + e.strain + e.gravity + e.dissipated;
        if constexpr (detail::has_added_load_energy<Problem>::value)
            if (problem_.has_added_loads()) {
                e.loads = problem_.added_load_potential(state_.t, state_.q);
                e.total += e.loads;
            }
        return e;
    }

    /// After the hook changed the problem's topology and transferred the state: the stepper's restart()
    /// (pattern, symbolic analysis, q_dd and lambda consistent on the new mesh; the old HHT history means
    /// nothing there).
    void on_topology_change() {
        stepper_.restart(problem_, state_);
        power_ = power_now();
        if (controlled_) controller_.restart();  // the step it had stays (step_control.hpp)
    }

    /// From now on, run_to() and resume_to() take error-controlled steps (step_control.hpp; THEORY.md section 3.7),
    /// the first of size first_step [s], instead of fixed ones; their dt is then ignored. The Stepper must offer
    /// try_step(problem, state, h, accept), local_error(state, h, tol, rtol) and set_increment_floor(m), as hht_index3
    /// does. Throws
    /// std::invalid_argument for options out of range.
    void set_step_control(const step_control_options& options, double first_step) {
        static_assert(detail::measures_local_error<Stepper>::value,
                      "aancf: an error-controlled step needs a Stepper with local_error(state, h, tol, rtol), "
                      "try_step(problem, state, h, accept) and set_increment_floor(m), as hht_index3 (see "
                      "aancf/integrator/step_control.hpp)");
        controller_ = step_controller(options, first_step);
        controlled_ = true;
    }
    bool step_controlled() const { return controlled_; }
    /// The controller (its counters: steps taken and rejected, the smallest and largest step), and its state for a
    /// checkpoint: aancf::state_bytes(sim.step_control()) saves it, aancf::load_state_bytes(sim.step_control(), ...)
    /// restores it (after set_step_control()).
    const step_controller& step_control() const { return controller_; }
    step_controller& step_control() { return controller_; }

    /// Advances to t_target in steps of dt; the last step is shortened so that the run ends exactly at
    /// t_target (dt itself is never changed; a remainder below 1e-9 dt, round-off of a whole number of
    /// steps, is taken with the last step rather than as a sliver step of its own). After each step calls
    /// hook(*this), which returns true if it changed the mesh (then on_topology_change() runs here).
    /// Step k ends at t_start + k dt, so equal steps do not accumulate round-off in t.
    template <class Hook>
    void run_to(double t_target, double dt, Hook&& hook) {
        resume_to(t_target, dt, std::forward<Hook>(hook), run_position{state_.t, 0});
    }

    /// run_to() continued from `from` (a run_to interrupted after from.steps steps, e.g. by a checkpoint and
    /// restart: position() tells where it was), so that the steps end where the uninterrupted ones would.
    template <class Hook>
    void resume_to(double t_target, double dt, Hook&& hook, run_position from) {
        require_positive(dt, "simulation::run_to", "dt", "s");
        require_parameter(std::isfinite(t_target), "simulation::run_to", "t_target", "finite", t_target, "s");
        if (!(t_target > state_.t)) return;
        if constexpr (detail::measures_local_error<Stepper>::value)
            if (controlled_) return controlled_run_to(t_target, std::forward<Hook>(hook));
        const double t_start = from.start, last_sliver = 1e-9 * dt;
        for (double k = from.steps + 1;; ++k) {
            const double planned = t_start + k * dt;
            const bool last = planned >= t_target - last_sliver;
            const double t_next = last ? t_target : planned, t_before = state_.t;
            stepper_.advance(problem_, state_, t_next - state_.t);
            if (last) state_.t = t_target;  // exactly, whatever the rounding of t + h
            dissipated_ += step_dissipation(power_now());
            position_ = last ? run_position{t_target, 0} : run_position{t_start, k};
            if (changed_abruptly(t_before)) on_topology_change();
            if (hook(*this)) on_topology_change();
            if (last) return;
        }
    }

    /// run_to without a hook (a fixed mesh).
    void run_to(double t_target, double dt) {
        run_to(t_target, dt, [](simulation&) { return false; });
    }

private:
    /// run_to() with the step controller's steps: each interval to t_target in equal steps (step_toward), each
    /// converged attempt judged by its local error; a rejected or failed attempt is retried smaller, down to dt_min
    /// (then step_failure). The last step lands on t_target exactly.
    template <class Hook>
    void controlled_run_to(double t_target, Hook&& hook) {
        const auto& o = controller_.options();
        while (state_.t < t_target) {
            const double t = state_.t, rest = t_target - t, h = controller_.step_toward(t, t_target);
            stepper_.set_increment_floor(o.newton_fraction * controller_.allowed_error(h));
            bool judged = false;
            const step_result result = stepper_.try_step(problem_, state_, h, [&](const step_result& attempt) {
                judged = true;
                const double error = stepper_.local_error(state_, h, o.tolerance, o.relative_tolerance);
                return controller_.judge(t, h, controller_.ratio(error, h), attempt.iterations, attempt.factorizations);
            });
            if (!result.converged) {
                if (!judged) controller_.newton_failed(t, h, result.reason);
                continue;
            }
            const bool last = h == rest;
            if (last) state_.t = t_target;  // exactly, whatever the rounding of t + h
            dissipated_ += step_dissipation(power_now());
            position_ = run_position{state_.t, 0};
            if (changed_abruptly(t)) on_topology_change();
            if (hook(*this)) on_topology_change();
            if (last) return;
        }
    }

    /// True if the problem's model changed abruptly in the step from t_before to the state's time.
    bool changed_abruptly(double t_before) const {
        if constexpr (detail::has_abrupt_changes<Problem>::value) return problem_.changes_abruptly(t_before, state_.t);
        return false;
    }

    /// The power dissipated now: the damping's, and the added loads' (drag, friction) where the problem has them.
    /// With a winch, less the power that enters at it (THEORY.md section 11.3): W_d then counts what the winch takes
    /// out and the material carries away, so that the total stays constant.
    double power_now() const {
        if constexpr (detail::has_winch_power<Problem>::value)
            if (problem_.has_winch())
                return loads_power_now() - problem_.winch_power(state_.t, state_.q, state_.q_dot, state_.lambda);
        return loads_power_now();
    }
    double loads_power_now() const {
        if constexpr (detail::has_added_load_energy<Problem>::value)
            if (problem_.has_added_loads())
                return damping_power_now() + problem_.added_load_power(state_.t, state_.q, state_.q_dot);
        return damping_power_now();
    }
    double damping_power_now() const {
        if constexpr (detail::reports_damping_power<Stepper>::value)
            return stepper_.damping_power();
        else
            return problem_.damping_power(state_.q, state_.q_dot);
    }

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
    run_position position_{state_.t, 0};
    bool controlled_ = false;
    step_controller controller_;
};

}  // namespace aancf
