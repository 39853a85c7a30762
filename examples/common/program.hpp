#pragma once
/// @file program.hpp
/// The shared program layer: a program is its model plus a few lines. The run loop itself (run_loop.hpp)
/// is compiled once, in the library aancf_program_runs, for all programs.
///
///     int main(int argc, char** argv) { return aancf_program::run_program<falling_cable_model>(argc, argv); }
///
/// The layer parses and validates the options (program_options.hpp, mesh_options.hpp), checks the size of
/// the run, prepares the output folder (run_folder.hpp), writes run.json at the start and at the end,
/// integrates with HHT-alpha (THEORY.md section 3) on the mesh the options select, and writes, in SI units:
///   history.csv    t,elements,tip_x,tip_y,tip_vx,tip_vy,kinetic,strain,gravity,dissipated,total
///   events.csv     t,action,element,x0,x1,length,dq_d0,dq_d1,energy_before,energy_after
///   snapshots.csv  t,node,s,x,y
///   curvature.csv  t,s,curvature  (signed in the plane; |kappa| in space)
///   shape.csv      t,s,x,y  (the centre line sampled densely at the snapshot times, for drawing it)
///   probes.csv     t,s,x,y  (with --probes: the material points s at every output time)
/// With --dim 3 (the spatial cable, docs/SPATIAL.md) the positions and the tip velocity have z too:
///   history.csv    t,elements,tip_x,tip_y,tip_z,tip_vx,tip_vy,tip_vz,kinetic,strain,gravity,dissipated,total
///   snapshots.csv  t,node,s,x,y,z;  shape.csv and probes.csv  t,s,x,y,z;  run.json "dim": 3
///   vtk/cable.pvd, vtk/cable_NNNN.vtp  with --vtk-every DT > 0: the centre line for ParaView every DT
///   run.json       program, parameters, status, counters, health, wall time of the integration alone,
///                  the latest checkpoint ("checkpoint": "checkpoint.bin")
///   checkpoint.bin with --checkpoint-every DT, and when a signal stops the run: the whole state of the run
///                  (checkpoint.hpp, docs/CHECKPOINT.md); --restart DIR/checkpoint.bin --out NEW continues it
///                  bit for bit into NEW, which then holds the whole run
/// The tip is the last node of the initial mesh (the end at s = length).
/// While it runs, a terminal shows one progress line on stderr (run_progress.hpp; not with --quiet, never
/// when stderr is a file or a pipe). The run loop (run_loop_impl.hpp) passes every step and output time to
/// the observers that write these files (run_outputs.hpp), the checkpoints (run_checkpointer.hpp), run.json
/// (run_report.hpp) and the progress line.
///
/// Exit status: 0 completed; 1 failed (a step that cannot be completed, a failed write: the message names
/// the file and the error); 2 bad options, or an --out folder that a run still going holds, before anything
/// is written; 3 stopped by --strict when a health
/// monitor was exceeded (status "unhealthy"); 128 + N interrupted by signal N (SIGINT, SIGTERM, SIGHUP:
/// the current step is finished, every file flushed, a checkpoint written, run.json says "interrupted").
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
/// checked by `is_program_model` below; `static constexpr bool spatial = true;` if it runs in space too
/// (--dim 3: make_problem and initial_state for the spatial elements of run_loop.hpp).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <aancf/assembly/cable_problem.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "program_options.hpp"
#include "run_folder.hpp"
#include "run_loop.hpp"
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

/// Runs validated parameters: prepares the folder (locking it, clearing it with --overwrite), writes run.json
/// ("running"), integrates and writes the outputs, rewrites run.json. Signals are caught while it runs.
/// For programs, benchmarks and tests; run_program() adds the command line and the messages. A folder that
/// cannot be made or that another run holds (exit status 2) gets nothing written.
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
    std::unique_ptr<run_folder> folder;
    try {
        folder = std::make_unique<run_folder>(p.output.out, p.output.overwrite);
    } catch (const std::exception& error) {  // it cannot be made (1), or another run holds it (usage_error, 2)
        if (dynamic_cast<const usage_error*>(&error)) failed.exit_status = 2;
        failed.error = error.what();
        failed.wrote_output = false;
        return failed;
    }
    try {
        folder->write_report(report);
    } catch (const std::exception& error) {  // the first run.json could not be written
        failed.error = error.what();
        return failed;
    }
    return with_element_type<is_spatial_model<Model>::value>(p.cable, [&](auto element) {
        using Element = typename decltype(element)::type;
        model_interface<Element> interface;
        interface.name = Model::name;
        interface.make_problem = [&](const program_parameters& q) { return model.template make_problem<Element>(q); };
        interface.initial_state = [&](const aancf::cable_problem<Element>& problem, const program_parameters& q) {
            return model.initial_state(problem, q);
        };
        return run_with<Element>(interface, p, *folder, report);
    });
}

/// Throws usage_error if the cable's section cannot be made of the options (a diameter so small that its
/// area or second moment is 0 in double precision): such values are refused before anything is written,
/// as aancf-run refuses them in a scenario.
inline void check_section(const program_parameters& p) {
    try {
        (void)cable_properties_of(p);
    } catch (const std::invalid_argument& error) {
        throw usage_error("--diameter " + format_number(p.cable.diameter) + ", --youngs-modulus " +
                          format_number(p.cable.youngs_modulus) + ", --density " + format_number(p.cable.density) +
                          ": " + error.what());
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
    try {
        check_section(p);
    } catch (const usage_error& error) {
        std::cerr << Model::name << ": " << error.what() << '\n';
        return 2;
    }
    const run_summary s = run_model(model, p);
    if (s.status == "completed") {
        std::cout << Model::name << ": " << p.mesh.mesh << " mesh, " << p.mesh.elements
                  << " elements, t = " << p.integrator.t_end << " s: tip (" << s.tip_x << ", " << s.tip_y;
        if (p.cable.dim == 3) std::cout << ", " << s.tip_z;
        std::cout << ") m, " << s.counters.steps << " steps in " << s.wall_time << " s; output in " << p.output.out
                  << "/\n";
    } else if (!s.wrote_output) {
        std::cerr << Model::name << ": " << s.error << (s.exit_status == 2 ? "" : " (status failed; nothing written)")
                  << '\n';
    } else {
        std::cerr << Model::name << ": " << s.error << " at t = " << s.final_time << " s (status " << s.status
                  << "; partial output kept in " << p.output.out << ")\n";
    }
    return s.exit_status;
}

}  // namespace aancf_program
