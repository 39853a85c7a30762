#pragma once
/// @file program.hpp
/// The shared program layer: a program is its model plus a few lines.
///
///     int main(int argc, char** argv) { return aancf_program::run_program<falling_cable_model>(argc, argv); }
///
/// The layer parses and validates the options (program_options.hpp, mesh_options.hpp), checks the size of
/// the run, prepares the output folder (run_folder.hpp), writes run.json at the start and at the end,
/// integrates with HHT-alpha (THEORY.md section 3) on the mesh the options select, and writes, in SI units:
///   history.csv    t,elements,tip_x,tip_y,tip_vx,tip_vy,kinetic,strain,gravity,dissipated,total
///   events.csv     t,action,element,x0,x1,length,dq_d0,dq_d1,energy_before,energy_after
///   snapshots.csv  t,node,s,x,y
///   curvature.csv  t,s,curvature
///   shape.csv      t,s,x,y  (the centre line sampled densely at the snapshot times, for drawing it)
///   probes.csv     t,s,x,y  (with --probes: the material points s at every output time)
///   vtk/cable.pvd, vtk/cable_NNNN.vtp  with --vtk-every DT > 0: the centre line for ParaView every DT
///   run.json       program, parameters, status, counters, health, wall time of the integration alone
/// The tip is the last node of the initial mesh (the end at s = length).
///
/// Exit status: 0 completed; 1 failed (a step that cannot be completed, a failed write: the message names
/// the file and the error); 2 bad options, before anything is written; 3 stopped by --strict when a health
/// monitor was exceeded (status "unhealthy"); 128 + N interrupted by signal N (SIGINT, SIGTERM, SIGHUP:
/// the current step is finished, every file flushed, run.json says "interrupted").
///
/// A model (falling_cable_model.hpp, taut_pulse_model.hpp) is a type with
///     static constexpr const char* name, *description;
///     void set_defaults(program_parameters&) const;          // its defaults of the shared options
///     void add_options(CLI::App&);                            // its own options
///     void validate(const program_parameters&) const;         // throws std::invalid_argument naming the option
///     void to_json(nlohmann::json& parameters) const;         // its options in run.json
///     template <class Element> aancf::cable_problem<Element> make_problem(const program_parameters&) const;
///     template <class Problem> aancf::dynamic_state<double> initial_state(const Problem&,
///                                                                          const program_parameters&) const;
/// checked by `is_program_model` below.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <aancf/aancf.hpp>
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/io/vtk.hpp>
#include <aancf/linear_solver/chain.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "checked_output.hpp"
#include "mesh_options.hpp"
#include "program_options.hpp"
#include "run_folder.hpp"
#include "run_health.hpp"
#include "run_signals.hpp"

namespace aancf_program {

/// The element of every model at the default strain measures, for the concept check.
using default_element = aancf::ancf_cable_element<double>;

template <class Model, class = void>
struct is_program_model : std::false_type {};
template <class Model>
struct is_program_model<
    Model, std::void_t<decltype(Model::name), decltype(Model::description),
                       decltype(std::declval<const Model&>().set_defaults(std::declval<program_parameters&>())),
                       decltype(std::declval<Model&>().add_options(std::declval<CLI::App&>())),
                       decltype(std::declval<const Model&>().validate(std::declval<const program_parameters&>())),
                       decltype(std::declval<const Model&>().to_json(std::declval<nlohmann::json&>())),
                       decltype(std::declval<const Model&>().template make_problem<default_element>(
                           std::declval<const program_parameters&>()))>> : std::true_type {};

/// Result of one run.
struct run_summary {
    std::string status;       ///< completed | failed | interrupted | unhealthy
    int exit_status = 0;      ///< as in the file comment
    std::string error;        ///< why it did not complete
    double final_time = 0;    ///< [s]
    double wall_time = 0;     ///< [s] of the integration alone
    aancf::hht_counters counters;
    double tip_x = 0, tip_y = 0;
    std::size_t final_elements = 0;
};

/// Thrown from the step hook to stop a run after a complete step: by a signal, or by --strict.
struct run_stopped {
    int signal = 0;           ///< the signal, or 0 for an unhealthy run
    std::string reason;
};

inline const char* signal_name(int signal) {
    switch (signal) {
        case SIGINT: return "SIGINT";
        case SIGTERM: return "SIGTERM";
        case SIGHUP: return "SIGHUP";
        default: return "a signal";
    }
}

/// Runs the model with the element type and mesh hook chosen by the caller into `folder`; `report` holds
/// the run.json written at the start. Never throws for a failed run: the summary says what happened.
template <class Element, class Model, class Hook>
run_summary run_with(const Model& model, const program_parameters& p, Hook hook, const run_folder& folder,
                     nlohmann::json report) {
    run_summary summary;
    const double time_tolerance = 1e-9 * std::max(1.0, p.integrator.t_end);
    auto problem = model.template make_problem<Element>(p);
    const std::size_t tip_id = problem.mesh().node_at(problem.mesh().node_count() - 1).id;

    aancf::hht_options options;
    options.alpha = p.integrator.alpha;
    options.update = p.integrator.newton == "full" ? aancf::jacobian_update::every_iteration
                                                   : aancf::jacobian_update::when_slow;
    aancf::hht_index3<aancf::chain_solver> stepper(options);  // the fastest policy (bench/stepper_bench)
    aancf::simulation sim(problem, stepper, model.initial_state(problem, p));

    health_monitor health(p.health, Model::name);
    support_work work_of_supports;
    work_of_supports.after_step(sim);
    row_file history, events, snapshots, curvature, shape, probes;
    std::unique_ptr<aancf::vtk_collection> vtk;
    double next_vtk_time = 0, integration_time = 0;
    std::size_t events_written = 0;

    auto is_snapshot = [&](double t) {
        return std::any_of(p.output.snapshots.begin(), p.output.snapshots.end(),
                           [&](double ts) { return std::abs(ts - t) <= time_tolerance; });
    };
    auto record = [&](bool snapshot) {
        const auto& state = sim.state();
        const auto& cable = sim.problem();
        const auto& mesh = cable.mesh();
        if (vtk && state.t >= next_vtk_time - time_tolerance) {
            vtk->write(state.t, aancf::sample_centre_line(cable, state.q, p.output.curvature_samples));
            next_vtk_time = (std::floor((state.t + time_tolerance) / p.output.vtk_every) + 1) * p.output.vtk_every;
        }
        const std::size_t tip = 4 * *mesh.index_of(tip_id);
        const auto e = sim.energies();
        history.row(state.t, double(mesh.element_count()), state.q(tip), state.q(tip + 1), state.q_dot(tip),
                    state.q_dot(tip + 1), e.kinetic, e.strain, e.gravity, e.dissipated, e.total);
        for (double s : p.output.probes) {
            const std::size_t i = mesh.element_containing(s);
            const auto& element = cable.element(i);
            const double x = std::clamp(s - mesh.element_start(i), 0.0, element.length());
            const auto r = element.position(state.q.template segment<8>(4 * i), x);
            probes.row(state.t, s, r(0), r(1));
        }
        history.flush();
        probes.flush();
        health.check_energy(state.t, e, work_of_supports.work());
        if (!snapshot) return;
        for (std::size_t j = 0; j < mesh.node_count(); ++j)
            snapshots.row(state.t, double(j), mesh.node_at(j).s, state.q(4 * j), state.q(4 * j + 1));
        for (std::size_t i = 0; i < mesh.element_count(); ++i) {
            const auto& element = cable.element(i);
            const auto qe = state.q.template segment<8>(4 * i);
            for (int k = 0; k < p.output.curvature_samples; ++k) {
                const double x = element.length() * k / (p.output.curvature_samples - 1);
                curvature.row(state.t, mesh.element_start(i) + x, element.curvature(qe, x));
                if (k + 1 < p.output.curvature_samples || i + 1 == mesh.element_count()) {
                    const auto r = element.position(qe, x);
                    shape.row(state.t, mesh.element_start(i) + x, r(0), r(1));
                }
            }
        }
        snapshots.flush();
        curvature.flush();
        shape.flush();
    };
    auto write_events = [&]() {
        const auto& log = hook.events();
        for (; events_written < log.size(); ++events_written) {
            const auto& e = log[events_written];
            events.row(e.t, aancf::to_string(e.action), e.element, e.x0, e.x1, e.length, e.dq_d0, e.dq_d1,
                       e.energy_before, e.energy_after);
        }
        events.flush();
    };
    // After every step (simulation::run_to calls it): the mesh hook, then the health of the mesh changes;
    // a signal or an unhealthy --strict run stops here, after a complete step and its mesh change.
    auto step_hook = [&](auto& s) {
        work_of_supports.after_step(s);
        const bool changed = hook(s);
        health.check_mesh_changes(s.state().t, hook.events().size());
        const int signal = interrupt_guard::pending();
        if (signal != 0 || (p.health.strict && health.exceeded())) {
            if (changed) s.on_topology_change();
            throw run_stopped{signal, signal != 0 ? std::string() : health.warnings().front()};
        }
        return changed;
    };

    try {
        history = row_file(folder.file("history.csv"));
        events = row_file(folder.file("events.csv"));
        snapshots = row_file(folder.file("snapshots.csv"));
        curvature = row_file(folder.file("curvature.csv"));
        shape = row_file(folder.file("shape.csv"));
        history.text("t,elements,tip_x,tip_y,tip_vx,tip_vy,kinetic,strain,gravity,dissipated,total\n");
        events.text("t,action,element,x0,x1,length,dq_d0,dq_d1,energy_before,energy_after\n");
        snapshots.text("t,node,s,x,y\n");
        curvature.text("t,s,curvature\n");
        shape.text("t,s,x,y\n");
        if (!p.output.probes.empty()) {
            probes = row_file(folder.file("probes.csv"));
            probes.text("t,s,x,y\n");
        }
        if (p.output.vtk_every > 0) vtk = std::make_unique<aancf::vtk_collection>(folder.file("vtk"), "cable");

        const auto times = output_times(p);
        record(is_snapshot(0));
        if (p.health.strict && health.exceeded()) throw run_stopped{0, health.warnings().front()};
        for (std::size_t k = 1; k < times.size(); ++k) {
            if (const int signal = interrupt_guard::pending()) throw run_stopped{signal, {}};
            const auto t0 = std::chrono::steady_clock::now();
            try {
                sim.run_to(times[k], p.integrator.dt, step_hook);
            } catch (...) {
                integration_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                throw;
            }
            integration_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            write_events();
            record(is_snapshot(times[k]));
            if (p.health.strict && health.exceeded()) throw run_stopped{0, health.warnings().front()};
        }
        for (auto* file : {&history, &events, &snapshots, &curvature, &shape, &probes}) file->close();
        summary.status = "completed";
    } catch (const run_stopped& stop) {
        summary.status = stop.signal != 0 ? "interrupted" : "unhealthy";
        summary.exit_status = stop.signal != 0 ? 128 + stop.signal : 3;
        summary.error = stop.signal != 0 ? std::string("interrupted by ") + signal_name(stop.signal)
                                         : "stopped by --strict: " + stop.reason;
        if (stop.signal != 0) report["signal"] = stop.signal;
        // CHECKPOINT (issue 11, a later task): write the checkpoint of the state here, after the complete
        // step, and name it in run.json ("checkpoint": "<file name in the folder>").
    } catch (const output_error& error) {
        summary.status = "failed";
        summary.exit_status = 1;
        summary.error = error.what();
    } catch (const std::exception& error) {
        summary.status = "failed";
        summary.exit_status = 1;
        summary.error = error.what();
    }
    if (summary.status != "completed") {
        // keep what was computed: the events so far and every buffered row
        try {
            write_events();
            for (auto* file : {&history, &events, &snapshots, &curvature, &shape, &probes}) file->close();
        } catch (const output_error& error) {
            if (summary.status != "failed") summary.error += "; " + std::string(error.what());
            summary.status = "failed";
            summary.exit_status = 1;
        }
    }

    const auto& c = sim.stepper().counters();
    summary.final_time = sim.state().t;
    summary.wall_time = integration_time;
    summary.counters = c;
    const std::size_t tip = 4 * *sim.problem().mesh().index_of(tip_id);
    summary.tip_x = sim.state().q(tip);
    summary.tip_y = sim.state().q(tip + 1);
    summary.final_elements = sim.problem().mesh().element_count();
    report["status"] = summary.status;
    if (!summary.error.empty()) report["error"] = summary.error;
    report["final_time"] = summary.final_time;
    report["final_elements"] = summary.final_elements;
    report["mesh_changes"] = hook.events().size();
    report["counters"] = {{"steps", c.steps},
                          {"rejected_steps", c.rejected_steps},
                          {"newton_iterations", c.newton_iterations},
                          {"factorizations", c.factorizations},
                          {"symbolic_analyses", c.symbolic_analyses},
                          {"force_evaluations", c.force_evaluations},
                          {"jacobian_evaluations", c.jacobian_evaluations},
                          {"cholesky_fallbacks_to_lu", stepper.linear_solver().fallbacks()}};
    report["health"] = health.to_json();
    report["wall_time_integration_s"] = integration_time;
    report["microseconds_per_step"] = c.steps ? 1e6 * integration_time / double(c.steps) : 0.0;
    try {
        folder.write_report(report);
    } catch (const output_error& error) {
        summary.error += (summary.error.empty() ? "" : "; ") + std::string(error.what());
        summary.status = "failed";
        summary.exit_status = 1;
    }
    return summary;
}

/// Calls f(element_tag<Element>{}) with the element type of the strain measures the options name.
template <class Element>
struct element_tag {
    using type = Element;
};
template <class F>
decltype(auto) with_element_type(const cable_options& c, F&& f) {
    using namespace aancf;
    if (c.axial_strain == "green" && c.curvature == "geometric")
        return f(element_tag<ancf_cable_element<double, green_lagrange_strain, geometric_curvature>>{});
    if (c.axial_strain == "green")
        return f(element_tag<ancf_cable_element<double, green_lagrange_strain, material_curvature>>{});
    if (c.curvature == "geometric")
        return f(element_tag<ancf_cable_element<double, engineering_strain, geometric_curvature>>{});
    return f(element_tag<ancf_cable_element<double, engineering_strain, material_curvature>>{});
}

/// Runs validated parameters: prepares the folder (clearing it with --overwrite), writes run.json
/// ("running"), integrates and writes the outputs, rewrites run.json. Signals are caught while it runs.
/// For programs, benchmarks and tests; run_program() adds the command line and the messages.
template <class Model>
run_summary run_model(const Model& model, const program_parameters& p) {
    static_assert(is_program_model<Model>::value,
                  "a program model needs name, description, set_defaults(program_parameters&), "
                  "add_options(CLI::App&), validate(const program_parameters&), to_json(nlohmann::json&), "
                  "make_problem<Element>(const program_parameters&) and initial_state(problem, parameters): "
                  "see program.hpp");
    interrupt_guard signals;
    nlohmann::json report = initial_report(model, p);
    run_summary failed;
    failed.status = "failed";
    failed.exit_status = 1;
    try {
        const run_folder folder(p.output.out, p.output.overwrite);
        folder.write_report(report);
        return with_element_type(p.cable, [&](auto element) {
            using Element = typename decltype(element)::type;
            return with_mesh_hook(p.mesh, [&](auto hook) {
                return run_with<Element>(model, p, std::move(hook), folder, report);
            });
        });
    } catch (const std::exception& error) {  // the folder or the first run.json could not be written
        failed.error = error.what();
        return failed;
    }
}

/// The whole program: parse and validate (exit 2 before anything is written), run, report.
template <class Model>
int run_program(int argc, char** argv) {
    Model model;
    program_parameters p;
    const parse_outcome outcome = parse_and_validate(model, p, std::vector<std::string>(argv + 1, argv + argc));
    if (!outcome.proceed) {
        (outcome.exit_status == 0 ? std::cout : std::cerr) << outcome.message << '\n';
        return outcome.exit_status;
    }
    const run_summary s = run_model(model, p);
    if (s.status == "completed") {
        std::cout << Model::name << ": " << p.mesh.mesh << " mesh, " << p.mesh.elements
                  << " elements, t = " << p.integrator.t_end << " s: tip (" << s.tip_x << ", " << s.tip_y << ") m, "
                  << s.counters.steps << " steps in " << s.wall_time << " s; output in " << p.output.out << "/\n";
    } else {
        std::cerr << Model::name << ": " << s.error << " at t = " << s.final_time << " s (status " << s.status
                  << "; partial output kept in " << p.output.out << ")\n";
    }
    return s.exit_status;
}

}  // namespace aancf_program
