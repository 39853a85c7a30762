#pragma once
/// @file run_loop_impl.hpp
/// The definition of run_with() (run_loop.hpp): included only by run_loop_elements.cpp, which instantiates
/// it for every element type. It integrates with HHT-alpha (THEORY.md section 3) and writes the files
/// listed in program.hpp.
#include <nlohmann/json.hpp>

#include <aancf/aancf.hpp>
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/io/vtk.hpp>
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
#include "run_folder.hpp"
#include "run_health.hpp"
#include "run_loop.hpp"
#include "run_signals.hpp"

namespace aancf_program {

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

/// An output file of the run loop: its name in the folder, its header, whether this run writes it.
struct output_file_slot {
    const char* name;
    const char* header;
    bool wanted;
    row_file* file;
};

/// run_with() with the mesh hook given (mesh_options.hpp's with_mesh_hook chooses it).
template <class Element, class Hook>
run_summary run_with_hook(const model_interface<Element>& model, const program_parameters& p, Hook hook,
                          const run_folder& folder, nlohmann::json report) {
    run_summary summary;
    const double time_tolerance = 1e-9 * std::max(1.0, p.integrator.t_end);
    const run_checkpoint* restart = p.restart_from.get();
    auto problem = model.make_problem(p);
    using problem_type = decltype(problem);
    constexpr int dim = problem_type::dim, node_dofs = problem_type::node_dofs, element_dofs = problem_type::element_dofs;
    constexpr bool spatial = dim == 3;
    const std::size_t tip_id = problem.mesh().node_at(problem.mesh().node_count() - 1).id;

    aancf::hht_options options;
    options.alpha = p.integrator.alpha;
    options.update = p.integrator.newton == "full" ? aancf::jacobian_update::every_iteration
                                                   : aancf::jacobian_update::when_slow;
    // the fastest policy (bench/stepper_bench): the chain solver in blocks of a node's coordinates
    aancf::hht_index3<aancf::block_chain_solver<node_dofs>> stepper(options);
    aancf::simulation sim(problem, stepper, model.initial_state(problem, p));

    health_monitor health(p.health, model.name);
    support_work work_of_supports;
    row_file history, events, snapshots, curvature, shape, probes;
    // the headers of program.hpp; in space with z (and curvature.csv has |kappa|)
    const std::vector<output_file_slot> files = {
        {"history.csv",
         spatial ? "t,elements,tip_x,tip_y,tip_z,tip_vx,tip_vy,tip_vz,kinetic,strain,gravity,dissipated,total\n"
                 : "t,elements,tip_x,tip_y,tip_vx,tip_vy,kinetic,strain,gravity,dissipated,total\n",
         true, &history},
        {"events.csv", "t,action,element,x0,x1,length,dq_d0,dq_d1,energy_before,energy_after\n", true, &events},
        {"snapshots.csv", spatial ? "t,node,s,x,y,z\n" : "t,node,s,x,y\n", true, &snapshots},
        {"curvature.csv", "t,s,curvature\n", true, &curvature},
        {"shape.csv", spatial ? "t,s,x,y,z\n" : "t,s,x,y\n", true, &shape},
        {"probes.csv", spatial ? "t,s,x,y,z\n" : "t,s,x,y\n", !p.output.probes.empty(), &probes}};
    std::unique_ptr<aancf::vtk_collection> vtk;
    double next_vtk_time = 0, integration_time = 0, checkpoint_time = 0;
    std::size_t events_written = 0, mesh_changes_before = 0, checkpoints = 0;
    double last_recorded_time = -1, next_checkpoint_time = p.checkpoint.every, last_checkpoint_time = -1;
    const auto mesh_changes = [&]() { return mesh_changes_before + hook.events().size(); };

    auto is_snapshot = [&](double t) {
        return std::any_of(p.output.snapshots.begin(), p.output.snapshots.end(),
                           [&](double ts) { return std::abs(ts - t) <= time_tolerance; });
    };
    auto record = [&](bool snapshot) {
        const auto& state = sim.state();
        const auto& cable = sim.problem();
        const auto& mesh = cable.mesh();
        last_recorded_time = state.t;
        if (vtk && state.t >= next_vtk_time - time_tolerance) {
            vtk->write(state.t, aancf::sample_centre_line(cable, state.q, p.output.curvature_samples));
            next_vtk_time = (std::floor((state.t + time_tolerance) / p.output.vtk_every) + 1) * p.output.vtk_every;
        }
        const auto tip = static_cast<Eigen::Index>(node_dofs * *mesh.index_of(tip_id));
        const auto e = sim.energies();
        if constexpr (spatial)
            history.row(state.t, double(mesh.element_count()), state.q(tip), state.q(tip + 1), state.q(tip + 2),
                        state.q_dot(tip), state.q_dot(tip + 1), state.q_dot(tip + 2), e.kinetic, e.strain, e.gravity,
                        e.dissipated, e.total);
        else
            history.row(state.t, double(mesh.element_count()), state.q(tip), state.q(tip + 1), state.q_dot(tip),
                        state.q_dot(tip + 1), e.kinetic, e.strain, e.gravity, e.dissipated, e.total);
        for (double s : p.output.probes) {
            const std::size_t i = mesh.element_containing(s);
            const auto& element = cable.element(i);
            const double x = std::clamp(s - mesh.element_start(i), 0.0, element.length());
            const auto r = element.position(state.q.template segment<element_dofs>(node_dofs * i), x);
            if constexpr (spatial)
                probes.row(state.t, s, r(0), r(1), r(2));
            else
                probes.row(state.t, s, r(0), r(1));
        }
        history.flush();
        probes.flush();
        health.check_energy(state.t, e, work_of_supports.work());
        if (!snapshot) return;
        for (std::size_t j = 0; j < mesh.node_count(); ++j) {
            const auto r = state.q.template segment<dim>(static_cast<Eigen::Index>(node_dofs * j));
            if constexpr (spatial)
                snapshots.row(state.t, double(j), mesh.node_at(j).s, r(0), r(1), r(2));
            else
                snapshots.row(state.t, double(j), mesh.node_at(j).s, r(0), r(1));
        }
        for (std::size_t i = 0; i < mesh.element_count(); ++i) {
            const auto& element = cable.element(i);
            const auto qe = state.q.template segment<element_dofs>(node_dofs * i);
            for (int k = 0; k < p.output.curvature_samples; ++k) {
                const double x = element.length() * k / (p.output.curvature_samples - 1);
                curvature.row(state.t, mesh.element_start(i) + x, aancf::curvature_scalar(element.curvature(qe, x)));
                if (k + 1 < p.output.curvature_samples || i + 1 == mesh.element_count()) {
                    const auto r = element.position(qe, x);
                    if constexpr (spatial)
                        shape.row(state.t, mesh.element_start(i) + x, r(0), r(1), r(2));
                    else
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
    // The checkpoint (checkpoint.hpp) of the run as it is now, between two steps with every row written;
    // run.json then names it.
    auto write_checkpoint = [&]() {
        const auto started = std::chrono::steady_clock::now();
        write_events();
        run_checkpoint c;
        c.program = model.name;
        c.aancf_version = aancf::version_string;
        c.command_lines = p.command_lines;
        c.parameters_json = report["parameters"].dump();
        c.last_recorded_time = last_recorded_time;
        c.next_vtk_time = next_vtk_time;
        if (vtk)
            for (const auto& frame : vtk->entries()) c.vtk_times.push_back(frame.t);
        for (const auto& slot : files) {
            if (slot.file->path().empty()) continue;
            slot.file->flush();
            c.files.push_back({slot.name, slot.file->bytes_written(), slot.file->crc()});
        }
        c.mesh_changes = mesh_changes();
        c.integration_time = integration_time;
        const auto& mesh = sim.problem().mesh();
        c.nodes = mesh.nodes();
        c.next_node_id = mesh.next_id();
        c.topology_version = mesh.topology_version();
        c.state = sim.state();
        c.stepper = stepper.saved_state();
        c.simulation = sim.saved_state();
        c.support_work = work_of_supports.saved_state();
        c.health = health.saved_state();
        c.mesh_hook = hook.saved_state();
        write_checkpoint_file(folder.file(checkpoint_file_name), c);
        report["checkpoint"] = checkpoint_file_name;
        report["checkpoint_time"] = c.state.t;
        folder.write_report(report);
        last_checkpoint_time = c.state.t;
        ++checkpoints;
        checkpoint_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    };
    auto checkpoint_if_due = [&]() {
        const double t = sim.state().t, every = p.checkpoint.every;
        if (!(every > 0) || t < next_checkpoint_time - time_tolerance) return;
        write_checkpoint();
        next_checkpoint_time = (std::floor((t + time_tolerance) / every) + 1) * every;
    };
    // After every step (simulation::run_to calls it): the mesh hook, then the health of the mesh changes;
    // a signal or an unhealthy --strict run stops here, after a complete step and its mesh change.
    auto step_hook = [&](auto& s) {
        work_of_supports.after_step(s);
        const bool changed = hook(s);
        health.check_mesh_changes(s.state().t, mesh_changes());
        const int signal = interrupt_guard::pending();
        if (signal != 0 || (p.health.strict && health.exceeded())) {
            if (changed) s.on_topology_change();
            throw run_stopped{signal, signal != 0 ? std::string() : health.warnings().front()};
        }
        return changed;
    };

    try {
        if (restart) {  // the state, the stepper, the monitors and the mesh hook as they were (docs/CHECKPOINT.md)
            const auto& c = *restart;
            if (c.state.q.size() != static_cast<Eigen::Index>(node_dofs * c.nodes.size()))
                throw std::invalid_argument("the checkpoint's state has " + std::to_string(c.state.q.size()) +
                                            " coordinates for " + std::to_string(c.nodes.size()) + " nodes, not " +
                                            std::to_string(node_dofs) + " per node as a cable in " +
                                            std::to_string(dim) + "D has");
            problem.restore_mesh(aancf::line_mesh<double>::restore(c.nodes, static_cast<std::size_t>(c.next_node_id),
                                                                   static_cast<std::size_t>(c.topology_version)));
            sim.restore(c.state, c.simulation);
            stepper.restore(problem, sim.state(), c.stepper);
            work_of_supports.restore(c.support_work);
            health.restore(c.health);
            hook.restore(c.mesh_hook);
            mesh_changes_before = static_cast<std::size_t>(c.mesh_changes);
            integration_time = c.integration_time;
            next_vtk_time = c.next_vtk_time;
            last_recorded_time = c.last_recorded_time;
            if (p.checkpoint.every > 0)
                next_checkpoint_time =
                    (std::floor((c.state.t + time_tolerance) / p.checkpoint.every) + 1) * p.checkpoint.every;
        } else {
            work_of_supports.after_step(sim);
        }
        // the files: with a restart, the rows up to the checkpoint copied from its folder, then the rows after
        const std::filesystem::path source =
            restart ? std::filesystem::absolute(p.checkpoint.restart).parent_path() : std::filesystem::path();
        for (const auto& slot : files) {
            if (!slot.wanted) continue;
            *slot.file = row_file(folder.file(slot.name));
            const output_file_mark* mark = nullptr;
            if (restart)
                for (const auto& m : restart->files)
                    if (m.name == slot.name) mark = &m;
            if (mark) {
                slot.file->text(output_prefix(source, *mark));  // checked against its CRC-32 again
                slot.file->flush();
            } else
                slot.file->text(slot.header);
        }
        if (p.output.vtk_every > 0) {
            vtk = std::make_unique<aancf::vtk_collection>(folder.file("vtk"), "cable");
            if (restart && !restart->vtk_times.empty()) {
                std::vector<aancf::vtk_collection::entry> frames;
                for (std::size_t k = 0; k < restart->vtk_times.size(); ++k) {
                    const std::string name = vtk_frame_name(k);
                    std::error_code error;
                    std::filesystem::copy_file(source / "vtk" / name, folder.file("vtk") / name,
                                               std::filesystem::copy_options::overwrite_existing, error);
                    if (error)
                        throw output_error("copying " + (source / "vtk" / name).string() + " failed: " + error.message());
                    frames.push_back({restart->vtk_times[k], name});
                }
                vtk->resume(std::move(frames));
            }
        }

        const auto times = output_times(p);
        std::size_t first = 1;
        if (!restart) {
            hook.prepare(sim);
            write_events();
            record(is_snapshot(0));
            if (p.health.strict && health.exceeded()) throw run_stopped{0, health.warnings().front()};
        } else {
            const double t = sim.state().t;
            first = 0;
            while (first < times.size() && times[first] <= t + time_tolerance) ++first;
            // stopped right at an output time, before its rows: write them now
            if (first > 0 && std::abs(times[first - 1] - t) <= time_tolerance && last_recorded_time < t - time_tolerance) {
                write_events();
                record(is_snapshot(t));
                if (p.health.strict && health.exceeded()) throw run_stopped{0, health.warnings().front()};
            }
        }
        for (std::size_t k = first; k < times.size(); ++k) {
            if (const int signal = interrupt_guard::pending()) throw run_stopped{signal, {}};
            const auto t0 = std::chrono::steady_clock::now();
            try {
                sim.resume_to(times[k], p.integrator.dt, step_hook, sim.position());
            } catch (...) {
                integration_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                throw;
            }
            integration_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            write_events();
            record(is_snapshot(times[k]));
            if (model.progress)
                model.progress({sim.state().t, p.integrator.t_end, sim.stepper().counters().steps,
                                sim.problem().mesh().element_count(), integration_time});
            if (p.health.strict && health.exceeded()) throw run_stopped{0, health.warnings().front()};
            checkpoint_if_due();
        }
        if (p.checkpoint.every > 0 && last_checkpoint_time != sim.state().t) write_checkpoint();
        for (auto* file : {&history, &events, &snapshots, &curvature, &shape, &probes}) file->close();
        summary.status = "completed";
    } catch (const run_stopped& stop) {
        summary.status = stop.signal != 0 ? "interrupted" : "unhealthy";
        summary.exit_status = stop.signal != 0 ? 128 + stop.signal : 3;
        summary.error = stop.signal != 0 ? std::string("interrupted by ") + signal_name(stop.signal)
                                         : "stopped by --strict: " + stop.reason;
        if (stop.signal != 0) report["signal"] = stop.signal;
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
        // keep what was computed: the events so far and every buffered row; an interrupted run also its
        // checkpoint, after the complete step it stopped at
        try {
            write_events();
            for (auto* file : {&history, &events, &snapshots, &curvature, &shape, &probes}) file->close();
            if (summary.status == "interrupted") write_checkpoint();
        } catch (const std::exception& error) {
            if (summary.status != "failed") summary.error += "; " + std::string(error.what());
            summary.status = "failed";
            summary.exit_status = 1;
        }
    }

    const auto& c = sim.stepper().counters();
    summary.final_time = sim.state().t;
    summary.wall_time = integration_time;
    summary.counters = c;
    const auto tip = static_cast<Eigen::Index>(node_dofs * *sim.problem().mesh().index_of(tip_id));
    summary.tip_x = sim.state().q(tip);
    summary.tip_y = sim.state().q(tip + 1);
    if constexpr (spatial) summary.tip_z = sim.state().q(tip + 2);
    summary.final_elements = sim.problem().mesh().element_count();
    if (model.final_state) model.final_state(sim.problem(), sim.state());
    report["status"] = summary.status;
    if (!summary.error.empty()) report["error"] = summary.error;
    report["final_time"] = summary.final_time;
    report["final_elements"] = summary.final_elements;
    report["mesh_changes"] = mesh_changes();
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
    if (checkpoints > 0) report["checkpoints"] = {{"written", checkpoints}, {"wall_time_s", checkpoint_time}};
    try {
        folder.write_report(report);
    } catch (const output_error& error) {
        summary.error += (summary.error.empty() ? "" : "; ") + std::string(error.what());
        summary.status = "failed";
        summary.exit_status = 1;
    }
    return summary;
}

template <class Element>
run_summary run_with(const model_interface<Element>& model, const program_parameters& p, const run_folder& folder,
                     nlohmann::json report) {
    return with_mesh_hook<aancf::cable_problem<Element>>(p.mesh, [&](auto hook) {
        return run_with_hook<Element>(model, p, std::move(hook), folder, std::move(report));
    });
}

/// The explicit instantiations of run_with for the four element types of a dimension (run_loop.hpp's
/// program_elements<DIM>), for run_loop_elements.cpp (2) and run_loop_spatial_elements.cpp (3); only the
/// default one where the build asks for it (-DAANCF_PROGRAM_ELEMENTS=default: the sanitizer build, where the
/// run loop's instantiations were a third of the compile time).
#ifdef AANCF_PROGRAM_DEFAULT_ELEMENT_ONLY
#define AANCF_PROGRAM_RUN_LOOPS(DIM)                                                                              \
    template run_summary run_with(const model_interface<program_elements<DIM>::green_geometric>&,                 \
                                  const program_parameters&, const run_folder&, nlohmann::json);
#else
#define AANCF_PROGRAM_RUN_LOOPS(DIM)                                                                              \
    template run_summary run_with(const model_interface<program_elements<DIM>::green_geometric>&,                 \
                                  const program_parameters&, const run_folder&, nlohmann::json);                  \
    template run_summary run_with(const model_interface<program_elements<DIM>::green_material>&,                  \
                                  const program_parameters&, const run_folder&, nlohmann::json);                  \
    template run_summary run_with(const model_interface<program_elements<DIM>::engineering_geometric>&,           \
                                  const program_parameters&, const run_folder&, nlohmann::json);                  \
    template run_summary run_with(const model_interface<program_elements<DIM>::engineering_material>&,            \
                                  const program_parameters&, const run_folder&, nlohmann::json);
#endif

}  // namespace aancf_program
