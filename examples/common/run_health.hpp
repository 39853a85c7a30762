#pragma once
/// @file run_health.hpp
/// Run health monitors: a bad run is detected while it runs, not when it finally fails.
///
/// - Energy balance: E = T + U + V + W_d - W_s (kinetic, strain, gravity potential, dissipated, and the
///   work W_s = Int q_dot^T (-Phi_q^T lambda) dt that the supports do, non-zero for prescribed motion) is
///   constant up to HHT's numerical dissipation and the jumps of merges (THEORY.md sections 2-4). The monitor
///   takes |E(t) - E(0)| / max_{t' <= t} (T + U)(t'), the error relative to the peak kinetic plus strain
///   energy so far (the mechanical energy without the potential of gravity, whose zero is arbitrary), at
///   every output time. `support_work` integrates W_s with the trapezoidal rule over every step, as
///   simulation.hpp integrates W_d.
/// - Mesh-change rate: the mesh changes (divides and merges) per step, averaged over the last `window`
///   steps; churn (a mesh that changes every few steps) is checked after every step. The initial passes of an
///   adaptive mesh, before the first step, are not counted (start_mesh_changes).
///
/// The default thresholds (health_options in program_options.hpp) were chosen by measurement on the
/// paper's benchmark, falling_cable with dt = 2.5e-4 s (README.md, "Run health"):
///   uniform 6-72 elements: energy error below 1e-4; adaptive plain merge: 0.134 at most (its merges' energy
///   jumps, the paper's Fig. 13), at most 3 changes in any 100 steps; continuity merge: 0.0008, 2 changes.
///   Undamped (--damping 0) adaptive plain merge: energy error 0.25 exceeded at 0.41 s, 20 changes in 100
///   steps at 0.76 s; it fails at 1.83 s after 29,494 changes. Hence 0.25 and 0.2 changes per step.
/// A monitor that is exceeded warns once through the diagnostics sink (aancf/diagnostics.hpp) and is
/// recorded in run.json ("health"); with --strict the run stops with status "unhealthy".
///
///     aancf_program::health_monitor health(options);
///     health.check_energy(t, energies, work.work()); // at output times (work: a support_work)
///     health.check_mesh_changes(t, changes);     // after each step, changes = events logged so far
///     if (options.strict && health.exceeded()) stop();
#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <aancf/diagnostics.hpp>
#include <aancf/io/state_stream.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "program_options.hpp"

namespace aancf_program {

/// W_s, the work of the constraint forces -Phi_q^T lambda on the cable [J], integrated step by step.
class support_work {
public:
    /// After every accepted step (and once for the initial state).
    template <class Simulation>
    void after_step(const Simulation& sim) {
        const auto& problem = sim.problem();
        const auto& state = sim.state();
        if (problem.constraint_count() == 0) return;
        if (!have_pattern_ || pattern_version_ != problem.topology_version()) {
            jacobian_ = problem.constraint_jacobian_pattern();
            pattern_version_ = problem.topology_version();
            have_pattern_ = true;
        }
        problem.constraints(state.t, state.q, phi_, jacobian_);
        const double power = -state.lambda.dot(jacobian_ * state.q_dot);
        if (have_previous_) work_ += (state.t - previous_time_) / 2 * (previous_power_ + power);
        previous_power_ = power;
        previous_time_ = state.t;
        have_previous_ = true;
    }
    double work() const { return work_; }

    /// For a checkpoint (checkpoint.hpp, aancf/adaptivity/policy_state.hpp): the integral so far and its left end.
    void save_state(aancf::state_writer& out) const {
        out.write_bool(have_previous_);
        out.write_double(previous_power_);
        out.write_double(previous_time_);
        out.write_double(work_);
    }
    void load_state(aancf::state_reader& in) {
        have_previous_ = in.read_bool("have_previous");
        previous_power_ = in.read_double("previous_power");
        previous_time_ = in.read_double("previous_time");
        work_ = in.read_double("work");
    }

private:
    Eigen::SparseMatrix<double> jacobian_;
    Eigen::VectorXd phi_;
    std::size_t pattern_version_ = 0;
    bool have_pattern_ = false, have_previous_ = false;
    double previous_power_ = 0, previous_time_ = 0, work_ = 0;
};

class health_monitor {
public:
    health_monitor(const health_options& options, std::string program)
        : options_(options), program_(std::move(program)), window_(std::size_t(options.mesh_change_window), 0) {}

    /// At an output time: T, U, V and W_d [J] (any type with kinetic, strain, total members), W_s [J].
    template <class Energies>
    void check_energy(double t, const Energies& e, double support_work) {
        const double total = e.total - support_work;
        support_work_ = support_work;
        if (!have_initial_) {
            initial_total_ = total;
            have_initial_ = true;
        }
        peak_ = std::max(peak_, e.kinetic + e.strain);
        const double error = std::abs(total - initial_total_);
        const double relative = peak_ > 0 ? error / peak_ : 0.0;
        if (!std::isfinite(relative) || relative > max_energy_error_) {
            max_energy_error_ = std::isfinite(relative) ? relative : max_energy_error_;
            max_energy_error_time_ = t;
        }
        const bool bad =
            !std::isfinite(total) || (options_.max_energy_error > 0 && relative > options_.max_energy_error);
        if (bad && energy_exceeded_at_ < 0) {
            energy_exceeded_at_ = t;
            warn("energy balance error " + format_number(error) + " J is " + format_number(relative) +
                 " of the peak kinetic + strain energy " + format_number(peak_) + " J at t = " + format_number(t) +
                 " s, more than --max-energy-error " + format_number(options_.max_energy_error));
        }
    }

    /// Before the first step of a run (not of a restart): `changes` = the mesh changes logged so far, those of the
    /// adaptive mesh's initial passes on the initial state. They set the mesh up and are not churn: the rate counts
    /// the changes after them (a preset run's 25-50 initial changes read as 0.25-0.5 per step at its first step).
    void start_mesh_changes(std::size_t changes) { std::fill(window_.begin(), window_.end(), changes); }

    /// After a step: `changes` = mesh changes logged since the start.
    void check_mesh_changes(double t, std::size_t changes) {
        const std::size_t slot = steps_ % window_.size();
        const std::size_t before = window_[slot];  // changes W steps ago (in the first W steps: at the start)
        window_[slot] = changes;
        ++steps_;
        const double rate = double(changes - before) / double(window_.size());
        if (rate > max_rate_) {
            max_rate_ = rate;
            max_rate_time_ = t;
        }
        if (options_.max_mesh_change_rate > 0 && rate > options_.max_mesh_change_rate && rate_exceeded_at_ < 0) {
            rate_exceeded_at_ = t;
            warn(std::to_string(changes - before) + " mesh changes in the last " + std::to_string(window_.size()) +
                 " steps (" + format_number(rate) + " per step) at t = " + format_number(t) +
                 " s, more than --max-mesh-change-rate " + format_number(options_.max_mesh_change_rate));
        }
    }

    bool exceeded() const { return energy_exceeded_at_ >= 0 || rate_exceeded_at_ >= 0; }

    /// For a checkpoint (checkpoint.hpp, aancf/adaptivity/policy_state.hpp): everything the monitors remember
    /// (not the options).
    void save_state(aancf::state_writer& out) const {
        out.write_bool(have_initial_);
        for (double v : {initial_total_, peak_, support_work_, max_energy_error_, max_energy_error_time_,
                         energy_exceeded_at_, max_rate_, max_rate_time_, rate_exceeded_at_})
            out.write_double(v);
        out.write_size(window_.size());
        for (std::size_t v : window_) out.write_size(v);
        out.write_size(steps_);
        out.write_size(warnings_.size());
        for (const auto& w : warnings_) out.write_string(w);
    }
    /// Throws aancf::state_stream_error if the state does not fit these options (another window).
    void load_state(aancf::state_reader& in) {
        have_initial_ = in.read_bool("have_initial");
        for (double* v : {&initial_total_, &peak_, &support_work_, &max_energy_error_, &max_energy_error_time_,
                          &energy_exceeded_at_, &max_rate_, &max_rate_time_, &rate_exceeded_at_})
            *v = in.read_double("health value");
        const std::size_t window = in.read_count("mesh-change window", 8);
        if (window != window_.size())
            in.fail("mesh-change window of " + std::to_string(window) + " steps, the run's is " +
                    std::to_string(window_.size()));
        for (std::size_t& v : window_) v = in.read_size("mesh-change window entry", ~std::uint64_t(0));
        steps_ = in.read_size("health steps", ~std::uint64_t(0));
        warnings_.resize(in.read_count("health warnings", 8));
        for (auto& w : warnings_) w = in.read_string("health warning");
    }
    const std::vector<std::string>& warnings() const { return warnings_; }

    /// run.json "health".
    nlohmann::json to_json() const {
        auto at = [](double t) { return t >= 0 ? nlohmann::json(t) : nlohmann::json(nullptr); };
        return {{"healthy", !exceeded()},
                {"warnings", warnings_},
                {"energy_balance",
                 {{"threshold", options_.max_energy_error},
                  {"max_relative_error", max_energy_error_},
                  {"max_relative_error_time", max_energy_error_time_},
                  {"peak_kinetic_plus_strain_energy", peak_},
                  {"support_work", support_work_},
                  {"exceeded_at", at(energy_exceeded_at_)}}},
                {"mesh_change_rate",
                 {{"threshold", options_.max_mesh_change_rate},
                  {"window_steps", window_.size()},
                  {"max_changes_per_step", max_rate_},
                  {"max_changes_per_step_time", max_rate_time_},
                  {"exceeded_at", at(rate_exceeded_at_)}}}};
    }

private:
    void warn(const std::string& message) {
        warnings_.push_back(message);
        aancf::report_diagnostic(aancf::diagnostic_level::warning, program_ + " health", message);
    }

    health_options options_;
    std::string program_;
    bool have_initial_ = false;
    double initial_total_ = 0, peak_ = 0, support_work_ = 0;
    double max_energy_error_ = 0, max_energy_error_time_ = 0, energy_exceeded_at_ = -1;
    std::vector<std::size_t> window_;
    std::size_t steps_ = 0;
    double max_rate_ = 0, max_rate_time_ = 0, rate_exceeded_at_ = -1;
    std::vector<std::string> warnings_;
};

}  // namespace aancf_program
