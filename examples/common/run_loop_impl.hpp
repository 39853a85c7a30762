#pragma once
/// @file run_loop_impl.hpp
/// The definition of run_with() (run_loop.hpp): included only by run_loop_elements.cpp and
/// run_loop_spatial_elements.cpp, which instantiate
/// it for every element type. It integrates with HHT-alpha (THEORY.md section 3) and passes every step
/// and every output time to the observers that write the files listed in program.hpp, the checkpoints,
/// the progress display and run.json.
#include <nlohmann/json.hpp>

#include <aancf/aancf.hpp>
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/linear_solver/chain.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "checked_output.hpp"
#include "checkpoint.hpp"
#include "mesh_options.hpp"
#include "program_options.hpp"
#include "run_checkpointer.hpp"
#include "run_folder.hpp"
#include "run_health.hpp"
#include "run_loop.hpp"
#include "run_outputs.hpp"
#include "run_progress.hpp"
#include "run_report.hpp"
#include "run_signals.hpp"

namespace aancf_program {

/// Thrown from the step hook to stop a run after a complete step: by a signal, or by --strict.
struct run_stopped {
    int signal = 0;  ///< the signal, or 0 for an unhealthy run
    std::string reason;
};

inline const char* signal_name(int signal) {
    switch (signal) {
        case SIGINT:
            return "SIGINT";
        case SIGTERM:
            return "SIGTERM";
        case SIGHUP:
            return "SIGHUP";
        default:
            return "a signal";
    }
}

/// The chain solver in blocks of a node's coordinates (the fastest policy of bench/stepper_bench), symmetric or not.
template <class Element, bool Symmetric>
using chain_solver_of = aancf::block_chain_solver<aancf::cable_problem<Element>::node_dofs, Symmetric>;

/// The cable being integrated and what follows it step by step: the problem, the stepper (with the chain solver
/// `Solver`, chosen by needs_nonsymmetric_solver()), the simulation, the mesh hook, the supports' work and the
/// health monitors; their state is what a checkpoint holds of the model.
template <class Element, class Hook, class Solver = chain_solver_of<Element, true>>
struct cable_run {
    using problem_type = aancf::cable_problem<Element>;
    static constexpr int dim = problem_type::dim, node_dofs = problem_type::node_dofs;
    using stepper_type = aancf::hht_index3<Solver>;

    static aancf::hht_options stepper_options(const program_parameters& p) {
        aancf::hht_options options;
        options.alpha = p.integrator.alpha;
        options.update =
            p.integrator.newton == "full" ? aancf::jacobian_update::every_iteration : aancf::jacobian_update::when_slow;
        return options;
    }

    /// The run of `cable` (the model's make_problem(p)).
    cable_run(const model_interface<Element>& model, const program_parameters& p, problem_type cable, Hook mesh_hook)
        : problem(std::move(cable)),
          stepper(stepper_options(p)),
          sim(problem, stepper, model.initial_state(problem, p)),
          hook(std::move(mesh_hook)),
          health(p.health, model.name),
          tip_id(problem.mesh().node_at(problem.mesh().node_count() - 1).id) {
        if (p.integrator.step_controlled()) sim.set_step_control(p.integrator.step_control(), p.integrator.dt);
    }
    cable_run(const cable_run&) = delete;  // the simulation refers to the problem and the stepper
    cable_run& operator=(const cable_run&) = delete;

    problem_type problem;
    stepper_type stepper;
    aancf::simulation<problem_type, stepper_type> sim;
    Hook hook;
    health_monitor health;
    support_work work_of_supports;
    const std::size_t tip_id;             ///< the tip: the last node of the initial mesh
    std::size_t mesh_changes_before = 0;  ///< mesh changes of the runs this one restarts
    double integration_time = 0;          ///< [s] wall time of the steps, of the runs restarted too

    std::size_t mesh_changes() const { return mesh_changes_before + hook.events().size(); }

    /// The model's part of a checkpoint.
    void save(run_checkpoint& c) const {
        c.mesh_changes = mesh_changes();
        c.integration_time = integration_time;
        const auto& mesh = sim.problem().mesh();
        c.nodes = mesh.nodes();
        c.next_node_id = mesh.next_id();
        c.topology_version = mesh.topology_version();
        c.state = sim.state();
        c.stepper = aancf::state_bytes(stepper);
        c.simulation = aancf::state_bytes(sim);
        c.support_work = aancf::state_bytes(work_of_supports);
        c.health = aancf::state_bytes(health);
        c.mesh_hook = aancf::state_bytes(hook);
        if (sim.step_controlled()) c.step_control = aancf::state_bytes(sim.step_control());
        if (holds_tension()) c.winch_drive = aancf::state_bytes(problem.winch_drive());
    }
    /// True with a constant-tension winch, whose drive is a part of the checkpoint.
    bool holds_tension() const { return problem.has_winch() && problem.winch_holds_tension(); }

    /// The state, the stepper, the monitors and the mesh hook as they were at checkpoint c (docs/CHECKPOINT.md).
    void restore(const run_checkpoint& c) {
        if (c.state.q.size() != static_cast<Eigen::Index>(node_dofs * c.nodes.size()))
            throw std::invalid_argument("the checkpoint's state has " + std::to_string(c.state.q.size()) +
                                        " coordinates for " + std::to_string(c.nodes.size()) + " nodes, not " +
                                        std::to_string(node_dofs) + " per node as a cable in " + std::to_string(dim) +
                                        "D has");
        problem.restore_mesh(aancf::line_mesh<double>::restore(c.nodes, static_cast<std::size_t>(c.next_node_id),
                                                               static_cast<std::size_t>(c.topology_version)));
        if (holds_tension() != !c.winch_drive.empty())
            throw std::invalid_argument(holds_tension()
                                            ? "the checkpoint has no constant-tension winch, and this run has"
                                            : "the checkpoint has a constant-tension winch, and this run has not");
        if (holds_tension()) aancf::load_state_bytes(problem.winch_drive(), c.winch_drive, "checkpoint winch drive");
        // each part loads its own state; the simulation and the stepper then restart on the restored problem
        aancf::load_state_bytes(sim, c.simulation, "checkpoint simulation");
        sim.restart_from_checkpoint(c.state);
        aancf::load_state_bytes(stepper, c.stepper, "checkpoint stepper");
        stepper.restart_from_checkpoint(problem, sim.state());
        aancf::load_state_bytes(work_of_supports, c.support_work, "checkpoint support work");
        aancf::load_state_bytes(health, c.health, "checkpoint health monitors");
        aancf::load_state_bytes(hook, c.mesh_hook, "checkpoint mesh hook");
        if (sim.step_controlled() != !c.step_control.empty())
            throw std::invalid_argument(sim.step_controlled()
                                            ? "the checkpoint has fixed steps, and this run controls its step"
                                            : "the checkpoint has an error-controlled step, and this run fixed steps");
        if (sim.step_controlled())
            aancf::load_state_bytes(sim.step_control(), c.step_control, "checkpoint step control");
        mesh_changes_before = static_cast<std::size_t>(c.mesh_changes);
        integration_time = c.integration_time;
    }

    /// After an accepted step: the element at a winch divides and merges as cable is paid out and reeled in
    /// (winch_mesh.hpp), then the mesh hook sees the state. Returns whether the hook changed the mesh (the
    /// simulation then restarts on it: simulation::on_topology_change).
    template <class Simulation>
    bool change_mesh(Simulation& sim) {
        if (sim.problem().has_winch() && aancf::update_winch_mesh(sim.problem(), sim.mutable_state()))
            sim.on_topology_change();
        return winch_aware_hook(sim);
    }

    /// The mesh hook; with a winch, on the state's material form (winch_mesh.hpp), so that a division or merge of
    /// the element at the winch transfers the material's velocity and acceleration, as the winch's own do. The
    /// state is left as it was (to the bit) when the hook changes nothing.
    template <class Simulation>
    bool winch_aware_hook(Simulation& sim) {
        if (!sim.problem().has_winch()) return hook(sim);
        auto& state = sim.mutable_state();
        const auto& cable = sim.problem();
        const Eigen::VectorXd rates = state.q_dot, accelerations = state.q_ddot;
        state.q_dot = cable.material_rates(state.t, state.q, rates);
        state.q_ddot = cable.material_accelerations(state.t, state.q, rates, accelerations);
        const bool changed = hook(sim);
        if (!changed) {
            state.q_dot = rates;
            state.q_ddot = accelerations;
            return false;
        }
        const Eigen::VectorXd zero = Eigen::VectorXd::Zero(state.q.size());
        state.q_dot -= cable.material_rates(state.t, state.q, zero);
        state.q_ddot -= cable.material_accelerations(state.t, state.q, state.q_dot, zero);
        return true;
    }

    /// The tip's coordinates in the state now.
    Eigen::Matrix<double, dim, 1> tip() const {
        const auto at = static_cast<Eigen::Index>(node_dofs * *sim.problem().mesh().index_of(tip_id));
        return sim.state().q.template segment<dim>(at);
    }
};

/// Adds the wall time of its life to `total` [s], however it ends (a step that throws too).
class wall_timer {
public:
    explicit wall_timer(double& total) : total_(total) {}
    wall_timer(const wall_timer&) = delete;
    wall_timer& operator=(const wall_timer&) = delete;
    ~wall_timer() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

private:
    double& total_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// The run loop: integrates from output time to output time and passes every accepted step and every output
/// time to its observers: the output writers (run_outputs.hpp), the health monitors, the checkpointer
/// (run_checkpointer.hpp), the progress display (run_progress.hpp) and, at the end, the run report
/// (run_report.hpp).
template <class Element, class Hook, class Solver>
class run_loop {
public:
    using problem_type = aancf::cable_problem<Element>;

    run_loop(const model_interface<Element>& model, const program_parameters& p, problem_type cable, Hook hook,
             const run_folder& folder, nlohmann::json report)
        : model_(model),
          p_(p),
          folder_(folder),
          tolerance_(1e-9 * std::max(1.0, p.integrator.t_end)),
          run_(model, p, std::move(cable), std::move(hook)),
          outputs_(p, run_.tip_id, tolerance_, run_.sim.problem().has_added_loads(),
                   {model.history_columns, model.history_cells}),
          checkpoints_(p.checkpoint.every, tolerance_),
          report_(folder, std::move(report)),
          progress_(progress_display::wanted(p.output.quiet), p.restart_from ? p.restart_from->state.t : 0.0,
                    p.integrator.t_end) {}

    /// The whole run; never throws for a failed run: the summary says what happened.
    run_summary run() {
        run_summary summary;
        try {
            const auto times = output_times(p_);
            for (std::size_t k = start(times); k < times.size(); ++k) {
                if (const int signal = interrupt_guard::pending()) throw run_stopped{signal, {}};
                advance_to(times[k]);
                observe(times[k]);
                if (checkpoints_.due(times[k])) write_checkpoint();
            }
            if (checkpoints_.due_at_end(run_.sim.state().t)) write_checkpoint();
            outputs_.close();
            summary.status = "completed";
        } catch (const run_stopped& stop) {
            summary.status = stop.signal != 0 ? "interrupted" : "unhealthy";
            summary.exit_status = stop.signal != 0 ? 128 + stop.signal : 3;
            summary.error = stop.signal != 0 ? std::string("interrupted by ") + signal_name(stop.signal)
                                             : "stopped by --strict: " + stop.reason;
            if (stop.signal != 0) report_.stopped_by(stop.signal);
        } catch (const std::exception& error) {  // a step that cannot be completed, a failed write
            summary.status = "failed";
            summary.exit_status = 1;
            summary.error = error.what();
        }
        if (summary.status != "completed") keep_partial_output(summary);
        progress_.finish();
        finish(summary);
        return summary;
    }

private:
    /// Opens the files (after a restart: restores the run and copies the rows up to the checkpoint) and
    /// writes the rows of the start; returns the index of the first output time to integrate to.
    std::size_t start(const std::vector<double>& times) {
        const run_checkpoint* restart = p_.restart_from.get();
        if (restart) {
            run_.restore(*restart);
            checkpoints_.restarted_at(restart->state.t);
        } else {
            run_.work_of_supports.after_step(run_.sim);
        }
        const std::filesystem::path source =
            restart ? std::filesystem::absolute(p_.checkpoint.restart).parent_path() : std::filesystem::path();
        outputs_.open(folder_.path(), restart, source);
        if (!restart) {
            run_.hook.prepare(run_.sim);
            run_.health.start_mesh_changes(run_.mesh_changes());
            observe(0);
            return 1;
        }
        const double t = run_.sim.state().t;
        std::size_t first = 0;
        while (first < times.size() && times[first] <= t + tolerance_) ++first;
        // stopped right at an output time, before its rows: write them now
        if (first > 0 && std::abs(times[first - 1] - t) <= tolerance_ && outputs_.last_recorded_time() < t - tolerance_)
            observe(t);
        return first;
    }

    /// Integrates to output time t; the steps' wall time counts as integration time.
    void advance_to(double t) {
        const wall_timer timer(run_.integration_time);
        run_.sim.resume_to(
            t, p_.integrator.dt, [this](auto& sim) { return this->after_step(sim); }, run_.sim.position());
    }

    /// After every accepted step (simulation::resume_to calls it): the supports' work, the mesh hook, the
    /// health of the mesh changes and the progress display; a signal or an unhealthy --strict run stops here,
    /// after a complete step and its mesh change.
    template <class Simulation>
    bool after_step(Simulation& sim) {
        run_.work_of_supports.after_step(sim);
        if (sim.step_controlled()) check_step_count(sim.step_control().counters());
        const bool changed = run_.change_mesh(sim);
        run_.health.check_mesh_changes(sim.state().t, run_.mesh_changes());
        progress_.step(sim.state().t, run_.stepper.counters().steps, sim.problem().mesh().element_count());
        const int signal = interrupt_guard::pending();
        if (signal != 0 || (p_.health.strict && run_.health.exceeded())) {
            if (changed) sim.on_topology_change();
            throw run_stopped{signal, signal != 0 ? std::string() : run_.health.warnings().front()};
        }
        return changed;
    }

    /// With an error-controlled step the number of steps is the controller's: --max-steps bounds the attempts.
    void check_step_count(const aancf::step_control_counters& c) const {
        const double attempts = double(c.accepted + c.rejected_error + c.rejected_newton);
        if (attempts > p_.limits.max_steps)
            throw aancf::step_failure("the error-controlled step took " + format_number(attempts) +
                                      " step attempts by t = " + format_number(run_.sim.state().t) +
                                      " s, more than --max-steps " + format_number(p_.limits.max_steps) +
                                      " (raise --max-steps or --time-tolerance)");
    }

    /// At output time t: the mesh changes so far, the rows of t, the energy balance; --strict stops an
    /// unhealthy run here.
    void observe(double t) {
        outputs_.write_events(run_.hook.events());
        const auto& state = run_.sim.state();
        const aancf::energy_sample e = run_.sim.energies();
        const bool snapshot = std::any_of(p_.output.snapshots.begin(), p_.output.snapshots.end(),
                                          [&](double ts) { return std::abs(ts - t) <= tolerance_; });
        outputs_.write({run_.sim.problem(), state, e, snapshot});
        if (model_.at_output) model_.at_output(run_.sim.problem(), state);
        run_.health.check_energy(state.t, e, run_.work_of_supports.work());
        if (p_.health.strict && run_.health.exceeded()) throw run_stopped{0, run_.health.warnings().front()};
    }

    /// The checkpoint (checkpoint.hpp) of the run as it is now, between two steps with every row written;
    /// run.json then names it.
    void write_checkpoint() {
        double wall_time = 0;
        {
            const wall_timer timer(wall_time);
            outputs_.write_events(run_.hook.events());
            run_checkpoint c;
            c.program = model_.name;
            c.aancf_version = aancf::version_string;
            c.command_lines = p_.command_lines;
            c.parameters_json = report_.parameters().dump();
            outputs_.save(c);
            run_.save(c);
            checkpoints_.write(folder_.file(checkpoint_file_name), c);
            report_.checkpoint_written(c.state.t);
        }
        checkpoints_.add_wall_time(wall_time);
    }

    /// Keeps what was computed: the events so far and every buffered row; an interrupted run also its
    /// checkpoint, after the complete step it stopped at (if its program can restart from it).
    void keep_partial_output(run_summary& summary) {
        try {
            outputs_.write_events(run_.hook.events());
            outputs_.close();
            if (summary.status == "interrupted" && model_.restartable) write_checkpoint();
        } catch (const std::exception& error) {
            if (summary.status != "failed") summary.error += "; " + std::string(error.what());
            summary.status = "failed";
            summary.exit_status = 1;
        }
    }

    /// The summary, the model's final state and the final run.json.
    void finish(run_summary& summary) {
        const auto& sim = run_.sim;
        summary.final_time = sim.state().t;
        summary.wall_time = run_.integration_time;
        summary.counters = sim.stepper().counters();
        const auto tip = run_.tip();
        summary.tip_x = tip(0);
        summary.tip_y = tip(1);
        if constexpr (problem_type::dim == 3) summary.tip_z = tip(2);
        summary.final_elements = sim.problem().mesh().element_count();
        if (model_.final_state) model_.final_state(sim.problem(), sim.state());
        run_end end;
        end.mesh_changes = run_.mesh_changes();
        end.solver_fallbacks = run_.stepper.linear_solver().fallbacks();
        end.health = run_.health.to_json();
        end.checkpoints = checkpoints_.written();
        end.checkpoint_wall_time = checkpoints_.wall_time();
        if (sim.step_controlled()) {
            const auto& c = sim.step_control().counters();
            end.step_control = {{"time_tolerance", p_.integrator.time_tolerance},
                                {"steps", c.accepted},
                                {"rejected_steps", c.rejected_error + c.rejected_newton},
                                {"rejected_for_error", c.rejected_error},
                                {"rejected_for_newton", c.rejected_newton},
                                {"smallest_step", c.accepted ? c.smallest : 0.0},
                                {"largest_step", c.largest},
                                {"next_step", sim.step_control().next_step()}};
        }
        report_.finish(summary, end);
    }

    const model_interface<Element>& model_;
    const program_parameters& p_;
    const run_folder& folder_;
    const double tolerance_;  ///< [s] two times closer than this are the same output time
    cable_run<Element, Hook, Solver> run_;
    run_outputs<problem_type> outputs_;
    run_checkpointer checkpoints_;
    run_report report_;
    progress_display progress_;
};

/// run_with() with the cable made, the mesh hook given (mesh_options.hpp's with_mesh_hook chooses it) and the chain
/// solver that needs_nonsymmetric_solver() chooses.
template <class Element, class Hook>
run_summary run_with_hook(const model_interface<Element>& model, const program_parameters& p,
                          aancf::cable_problem<Element> cable, Hook hook, const run_folder& folder,
                          nlohmann::json report) {
    if (needs_nonsymmetric_solver(cable, p.integrator.step_controlled()))
        return run_loop<Element, Hook, chain_solver_of<Element, false>>(model, p, std::move(cable), std::move(hook),
                                                                        folder, std::move(report))
            .run();
    return run_loop<Element, Hook, chain_solver_of<Element, true>>(model, p, std::move(cable), std::move(hook), folder,
                                                                   std::move(report))
        .run();
}

template <class Element>
run_summary run_with(const model_interface<Element>& model, const program_parameters& p, const run_folder& folder,
                     nlohmann::json report) {
    try {
        auto cable = model.make_problem(p);
        return with_mesh_hook<aancf::cable_problem<Element>>(p.mesh, [&](auto hook) {
            return run_with_hook<Element>(model, p, std::move(cable), std::move(hook), folder, report);
        });
    } catch (const std::exception& error) {  // the cable, its initial state or its mesh could not be made
        run_summary summary;
        summary.status = "failed";
        summary.exit_status = 1;
        summary.error = error.what();
        run_report(folder, std::move(report)).failed_at_start(summary);
        return summary;
    }
}

/// make_stepped_run's run: a cable_run on the chain solver `Solver`, with the mesh hook the options select.
template <class Element, class Solver>
class stepped_run_of final : public stepped_run<Element> {
public:
    using problem_type = aancf::cable_problem<Element>;
    using hook_type = mesh_hook<problem_type>;

    stepped_run_of(const model_interface<Element>& model, const program_parameters& p, problem_type cable)
        : dt_(p.integrator.dt), run_(model, p, std::move(cable), hook_type(p.mesh)) {
        run_.hook.prepare(run_.sim);
    }

    void advance_to(double t) override {
        run_.sim.run_to(t, dt_, [this](auto& sim) { return run_.change_mesh(sim); });
    }
    const problem_type& problem() const override { return run_.sim.problem(); }
    const aancf::dynamic_state<double>& state() const override { return run_.sim.state(); }
    aancf::hht_counters counters() const override { return run_.stepper.counters(); }
    Eigen::Matrix<double, problem_type::dim, 1> tip() const override { return run_.tip(); }

private:
    double dt_;  ///< [s] the fixed step, or the error-controlled step's first
    cable_run<Element, hook_type, Solver> run_;
};

template <class Element>
std::unique_ptr<stepped_run<Element>> make_stepped_run(const model_interface<Element>& model,
                                                       const program_parameters& p) {
    auto cable = model.make_problem(p);
    if (needs_nonsymmetric_solver(cable, p.integrator.step_controlled()))
        return std::make_unique<stepped_run_of<Element, chain_solver_of<Element, false>>>(model, p, std::move(cable));
    return std::make_unique<stepped_run_of<Element, chain_solver_of<Element, true>>>(model, p, std::move(cable));
}

/// The explicit instantiations of run_with and make_stepped_run for the element types of a dimension
/// (run_loop.hpp's AANCF_FOR_PROGRAM_ELEMENTS), for run_loop_elements.cpp (2) and run_loop_spatial_elements.cpp (3).
#define AANCF_PROGRAM_RUN_LOOP(Element)                                                                          \
    template run_summary run_with(const model_interface<Element>&, const program_parameters&, const run_folder&, \
                                  nlohmann::json);                                                               \
    template std::unique_ptr<stepped_run<Element>> make_stepped_run(const model_interface<Element>&,             \
                                                                    const program_parameters&);
#define AANCF_PROGRAM_RUN_LOOPS(DIM) AANCF_FOR_PROGRAM_ELEMENTS(AANCF_PROGRAM_RUN_LOOP, DIM)

}  // namespace aancf_program
