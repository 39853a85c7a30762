/// The runner of aancf-run, compiled once (the static library aancf_scenario_runner) for the program and the
/// Python package (python/): any planar or spatial (cable.dim = 3) cable problem from a TOML scenario file,
/// with a static, dynamic or modal analysis; docs/SCENARIOS.md documents every key, the outputs and the exit
/// statuses.
///
///     aancf-run examples/scenarios/cantilever_tip_force.toml --out out/cantilever [--quiet] [--overwrite]
///
/// Writes into --out (default out/<scenario name>): result.json (status, analysis, tip, tip_displacement,
/// load_factor | frequencies and rigid_body_modes, counters, wall times), run.json (the shared program
/// layer's report), configuration.csv (s,x,y,axial_strain,axial_force,curvature,bending_moment of the final
/// configuration; s,x,y,z,... with |kappa| and EI |kappa| in space); for dynamics the files of falling_cable
/// (history.csv, with contact_length,touchdown_s on a seabed and wrap_angle_<k>,contact_force_<k> per obstacle,
/// events.csv, snapshots.csv, curvature.csv, shape.csv, probes.csv, vtk/) through the shared run loop
/// (examples/common); for modes
/// modes.csv (mode,omega,s,x,y; mode,omega,s,x,y,z in space). A malformed scenario exits with status 2 before anything
/// is written.
#include <nlohmann/json.hpp>

#include <aancf/analysis/adaptive_static.hpp>
#include <aancf/analysis/modal.hpp>
#include <aancf/analysis/static_solver.hpp>
#include <aancf/scenario/read_scenario.hpp>
#include <aancf/scenario/scenario_problem.hpp>
#include <aancf/version.hpp>
#ifdef AANCF_RUN_HAS_SPECTRA
#include <aancf/analysis/modal_spectra.hpp>
#endif

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "checked_output.hpp"
#include "line_outputs.hpp"
#include "mesh_options.hpp"
#include "program_options.hpp"
#include "run_folder.hpp"
#include "run_loop.hpp"
#include "run_signals.hpp"
#include "scenario_runner.hpp"
#include "scenario_start.hpp"

/// The scenario component of the library, which this program runs.
namespace aancf_run = aancf::scenarios;

namespace aancf_runner {

namespace {

using aancf_run::scenario;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point start) {
    return std::chrono::duration<double>(clock_type::now() - start).count();
}

/// The shared program layer's parameters of a scenario: the element type's strain measures, the dynamic
/// analysis' integrator and outputs, the mesh and adaptivity options. Their validation (the shared one)
/// names command-line options; the messages are translated to the scenario's keys.
aancf_program::program_parameters program_parameters_of(const scenario& s, const std::string& out, bool overwrite) {
    aancf_program::program_parameters p;
    p.cable.dim = s.cable.dim;
    p.cable.damping_form =
        s.cable.properties.bending_damping_form == aancf::damping_form::global_rate ? "global-rate" : "objective";
    p.cable.objective_damping_scale = s.cable.properties.objective_damping_scale;
    p.cable.length = s.cable.length;
    p.cable.axial_strain = s.cable.axial_strain == "green" ? "green" : "engineering";
    p.cable.curvature = s.cable.curvature;
    p.cable.axial_points = s.cable.axial_points;
    p.cable.bending_points = s.cable.bending_points;
    p.mesh = s.mesh;
    const auto& a = s.analysis;
    if (a.type == "dynamic") {
        p.integrator.t_end = a.t_end;
        p.integrator.dt = a.dt;
        p.integrator.alpha = a.alpha;
        p.integrator.newton = a.newton;
        p.integrator.time_tolerance = a.time_tolerance;
        p.integrator.dt_min = a.dt_min;
        p.integrator.dt_max = a.dt_max;
        p.output.output_every = a.output_every;
    } else {  // not integrated: any valid values
        p.integrator.t_end = 1;
        p.integrator.dt = 1;
        p.output.output_every = 1;
    }
    p.output.snapshots = a.type == "dynamic" ? s.output.snapshots : std::vector<double>{};
    p.output.probes = s.output.probes;
    p.output.vtk_every = s.output.vtk_every;
    p.output.curvature_samples = s.output.samples;
    p.output.out = out;
    p.output.overwrite = overwrite;
    return p;
}

/// "--dt must be ..." -> the scenario key of the option (the option tables' scenario names; the limits of a
/// run's size, which a scenario cannot set, by their values).
std::string scenario_key_of_option(const std::string& message) {
    std::vector<std::pair<std::string, std::string>> names = {{"--max-steps", "(the limit of 1e8 steps)"},
                                                              {"--max-memory", "(the memory limit of 16384 MB)"}};
    for (const auto& e : aancf_program::program_option_table().entries())
        if (!e.scenario_name.empty()) names.emplace_back("--" + e.option, e.scenario_name);
    for (const auto& e : aancf_program::mesh_options::table().entries())
        if (!e.scenario_name.empty()) names.emplace_back("--" + e.option, e.scenario_name);
    std::string text = message;
    for (const auto& [option, key] : names) {
        for (std::size_t at = text.find(option); at != std::string::npos; at = text.find(option, at + 1)) {
            const std::size_t after = at + option.size();
            if (after < text.size() && (std::isalnum(static_cast<unsigned char>(text[after])) || text[after] == '-'))
                continue;
            text.replace(at, option.size(), key);
        }
    }
    std::string key;
    return aancf_run::detail::translate_option_message(text, key);
}

/// A number with all 17 significant digits (configuration.csv, modes.csv: references compare to 1e-10).
struct full_precision_rows {
    std::ostringstream line;
    full_precision_rows() { line << std::setprecision(17); }
    template <class... Values>
    std::string row(const Values&... values) {
        line.str("");
        bool first = true;
        ((line << (first ? "" : ",") << values, first = false), ...);
        line << '\n';
        return line.str();
    }
};

/// The size of the reaction at the winch's exit on the cable [N] at the state: the tension the winch holds
/// (cable_problem::winch_reaction; THEORY.md section 11.3).
template <class Problem>
double winch_tension(const Problem& cable, const aancf::dynamic_state<double>& state) {
    return cable.winch_reaction(state.t, state.q, state.lambda).norm();
}

/// configuration.csv of configuration q: `samples` points per element (both ends; shared nodes once). In space
/// the position has z and the curvature and the moment are sizes, |kappa| and EI |kappa|.
template <class Problem>
void write_configuration(const aancf_program::run_folder& folder, const Problem& cable, const Eigen::VectorXd& q,
                         int samples) {
    constexpr int dim = Problem::dim, n = Problem::node_dofs, element_dofs = Problem::element_dofs;
    aancf_program::row_file file(folder.file("configuration.csv"));
    file.text(dim == 3 ? "s,x,y,z,axial_strain,axial_force,curvature,bending_moment\n"
                       : "s,x,y,axial_strain,axial_force,curvature,bending_moment\n");
    full_precision_rows rows;
    const auto& mesh = cable.mesh();
    for (std::size_t i = 0; i < mesh.element_count(); ++i) {
        const double s0 = mesh.element_start(i), h = mesh.element_length(i);
        for (int k = (i == 0 ? 0 : 1); k < samples; ++k) {
            // the element's own points (its end is the next element's start: the element of s0 + h would be
            // the next one, so evaluate through the element itself)
            const double x = h * k / (samples - 1);
            const double s = k + 1 == samples ? mesh.node_at(i + 1).s : s0 + x;
            const auto& element = cable.element(i);
            const auto e = q.template segment<element_dofs>(n * static_cast<Eigen::Index>(i));
            const Eigen::Matrix<double, dim, 1> r = element.position(e, x);
            const double eps = element.axial_strain_at(e, x), kappa = aancf_run::curvature_magnitude(element, e, x);
            const double force = aancf_run::axial_force(element, cable.properties(), e, x);
            const double moment = aancf_run::bending_moment(element, cable.properties(), e, x);
            if constexpr (dim == 3)
                file.text(rows.row(s, r(0), r(1), r(2), eps, force, kappa, moment));
            else
                file.text(rows.row(s, r(0), r(1), eps, force, kappa, moment));
        }
        file.flush();
    }
    file.close();
}

/// modes.csv: each mode's displacement shape at `samples` points per element, scaled so that its largest
/// displacement component along the cable is 1 and positive (in space with z: mode,omega,s,x,y,z).
template <class Problem>
void write_modes(const aancf_program::run_folder& folder, const Problem& cable, const aancf::modal_result& modes,
                 int samples) {
    constexpr int dim = Problem::dim, n = Problem::node_dofs, element_dofs = Problem::element_dofs;
    aancf_program::row_file file(folder.file("modes.csv"));
    file.text(dim == 3 ? "mode,omega,s,x,y,z\n" : "mode,omega,s,x,y\n");
    full_precision_rows rows;
    const auto& mesh = cable.mesh();
    for (std::size_t m = 0; m < modes.frequencies.size(); ++m) {
        const Eigen::VectorXd v = modes.shapes.col(static_cast<Eigen::Index>(m));
        std::vector<std::array<double, 4>> points;
        double largest = 0, sign = 1;
        for (std::size_t i = 0; i < mesh.element_count(); ++i) {
            const double s0 = mesh.element_start(i), h = mesh.element_length(i);
            for (int k = (i == 0 ? 0 : 1); k < samples; ++k) {
                const double x = h * k / (samples - 1);
                const Eigen::Matrix<double, dim, 1> u =
                    cable.element(i).position(v.template segment<element_dofs>(n * Eigen::Index(i)), x);
                points.push_back(
                    {k + 1 == samples ? mesh.node_at(i + 1).s : s0 + x, u(0), u(1), dim == 3 ? u(dim - 1) : 0.0});
                for (int d = 0; d < dim; ++d)
                    if (std::abs(u(d)) > largest) {
                        largest = std::abs(u(d));
                        sign = u(d) < 0 ? -1 : 1;
                    }
            }
        }
        const double scale = largest > 0 ? sign / largest : 1;
        for (const auto& p : points) {
            if constexpr (dim == 3)
                file.text(rows.row(m + 1, modes.frequencies[m], p[0], scale * p[1], scale * p[2], scale * p[3]));
            else
                file.text(rows.row(m + 1, modes.frequencies[m], p[0], scale * p[1], scale * p[2]));
        }
        file.flush();
    }
    file.close();
}

/// What a run ends with.
struct outcome {
    std::string status = "completed";
    int exit_status = 0;
    std::string error;
};

template <int Dim>
nlohmann::json vector_json(const Eigen::Matrix<double, Dim, 1>& v) {
    nlohmann::json out = nlohmann::json::array();
    for (int d = 0; d < Dim; ++d) out.push_back(v(d));
    return out;
}

nlohmann::json static_counters(const aancf::static_result& r) {
    return {{"load_steps", r.load_steps},         {"rejected_steps", r.rejected_steps},
            {"iterations", r.iterations},         {"backtracks", r.backtracks},
            {"factorizations", r.factorizations}, {"force_evaluations", r.force_evaluations}};
}

/// The static equilibrium of `cable` from the scenario's initial configuration (throws aancf::static_failure);
/// `wall` [s] its wall time, a failed solve's too.
template <class Problem>
aancf::static_result static_equilibrium(const scenario& s, Problem& cable, double& wall) {
    aancf::static_solver<> solver(s.analysis.statics);
    const auto t0 = clock_type::now();
    try {
        auto r = solver.solve(cable, aancf_run::initial_configuration(s, cable));
        wall = seconds_since(t0);
        return r;
    } catch (...) {
        wall = seconds_since(t0);
        throw;
    }
}

template <class Element>
struct analysis_run {
    const scenario& s;
    const aancf_program::program_parameters& p;
    const aancf_program::run_folder& folder;
    nlohmann::json& report;  ///< run.json
    nlohmann::json& result;  ///< result.json

    using problem_type = aancf::cable_problem<Element>;

    void tip_of(const problem_type& cable, const Eigen::VectorXd& q) {
        constexpr int dim = problem_type::dim;
        const Eigen::Matrix<double, dim, 1> tip = cable.tip_position(q);
        result["tip"] = vector_json<dim>(tip);
        result["tip_displacement"] = vector_json<dim>(tip - s.reference_position<dim>(s.cable.length));
    }

    /// result.json's reactions, seabed contact and sensors.csv of a static state (q, mu): the equilibrium, or the
    /// last converged state of a failed one (multipliers of another size: none converged, no reactions).
    void static_line_outputs(const problem_type& cable, const Eigen::VectorXd& q, const Eigen::VectorXd& mu) {
        using outputs = aancf_run_outputs::line_outputs<problem_type>;
        if (mu.size() == cable.constraint_count()) result["reactions"] = outputs::reactions_json(cable, q, mu);
        if (s.seabed.given) {
            const auto contact =
                aancf_run_outputs::contact_extent(cable, q, aancf_run::scenario_seabed<problem_type::dim>(s));
            result["contact_length"] = contact.length;
            result["touchdown_s"] = contact.touchdown_s ? nlohmann::json(*contact.touchdown_s) : nlohmann::json();
            result["touchdown"] =
                contact.touchdown_s ? vector_json<problem_type::dim>(contact.touchdown) : nlohmann::json();
        }
        outputs lines(s, folder, false);
        lines.write(cable, 0.0, q, Eigen::VectorXd::Zero(q.size()), mu);
        lines.close();
    }

    /// The outputs of a static state (q, mu): result.json's tip, configuration.csv, the line outputs.
    void static_state_outputs(const problem_type& cable, const Eigen::VectorXd& q, const Eigen::VectorXd& mu) {
        tip_of(cable, q);
        write_configuration(folder, cable, q, s.output.samples);
        static_line_outputs(cable, q, mu);
    }

    /// A static analysis that failed: its last converged state's outputs, and the outcome that says why.
    outcome failed_static(const problem_type& cable, const aancf::static_failure& failure) {
        result["load_factor"] = failure.load_factor;
        static_state_outputs(cable, failure.q, failure.multipliers);
        return {"failed", 1, failure.what()};
    }

    /// Adaptive statics: solve, estimate, refine / coarsen until the estimate meets adaptivity.tolerance.
    outcome run_adaptive_static() {
        outcome o;
        auto cable = aancf_run::make_problem<Element>(s);
        aancf_program::adaptive_mesh<problem_type> mesh(s.mesh);
        const auto t0 = clock_type::now();
        try {
            const auto r = adaptive_equilibrium(s, cable, mesh);
            result["load_factor"] = r.last.load_factor;
            nlohmann::json cycles = nlohmann::json::array();
            int iterations = 0, load_steps = 0;
            for (const auto& c : r.cycles) {
                cycles.push_back({{"elements", c.elements},
                                  {"estimate", c.estimate},
                                  {"load_steps", c.load_steps},
                                  {"iterations", c.iterations}});
                iterations += c.iterations;
                load_steps += c.load_steps;
            }
            result["adaptivity"] = {{"converged", r.converged},
                                    {"cycles", cycles},
                                    {"estimate", r.cycles.back().estimate},
                                    {"tolerance", s.mesh.tolerance},
                                    {"mesh_changes", mesh.events().size()}};
            if (!r.converged) result["adaptivity"]["reason"] = r.reason;
            result["counters"] = static_counters(r.last);
            result["counters"]["iterations_all_cycles"] = iterations;
            result["counters"]["load_steps_all_cycles"] = load_steps;
            result["final_elements"] = cable.mesh().element_count();
            static_state_outputs(cable, r.last.q, r.last.multipliers);
        } catch (const aancf::static_failure& failure) {
            o = failed_static(cable, failure);
        }
        result["wall_time_static_s"] = seconds_since(t0);
        return o;
    }

    outcome run_static() {
        if (s.adaptive) return run_adaptive_static();
        outcome o;
        auto cable = aancf_run::make_problem<Element>(s);
        double wall = 0;
        try {
            const auto r = static_equilibrium(s, cable, wall);
            result["load_factor"] = r.load_factor;
            result["counters"] = static_counters(r);
            result["scaled_residual"] = r.scaled_residual;
            result["constraint_violation"] = r.constraint_violation;
            static_state_outputs(cable, r.q, r.multipliers);
        } catch (const aancf::static_failure& failure) {
            o = failed_static(cable, failure);
        }
        result["wall_time_static_s"] = wall;
        return o;
    }

    outcome run_modes() {
        outcome o;
        auto cable = aancf_run::make_problem<Element>(s);
        Eigen::VectorXd q = aancf_run::initial_configuration(s, cable);
        if (s.analysis.about == "static") {
            double wall = 0;
            try {
                const auto r = static_equilibrium(s, cable, wall);
                q = r.q;
                result["static_counters"] = static_counters(r);
            } catch (const aancf::static_failure& failure) {
                result["wall_time_static_s"] = wall;
                result["load_factor"] = failure.load_factor;
                tip_of(cable, failure.q);
                return {"failed", 1, std::string("the static equilibrium to take the modes about: ") + failure.what()};
            }
            result["wall_time_static_s"] = wall;
        }
        aancf::modal_options options;
        options.count = s.analysis.count;
        const auto t0 = clock_type::now();
#ifdef AANCF_RUN_HAS_SPECTRA
        const auto modes = aancf::modal_analysis<aancf::automatic_modal_eigensolver>(cable, q, options);
#else
        const auto modes = aancf::modal_analysis(cable, q, options);
#endif
        result["wall_time_modes_s"] = seconds_since(t0);
        result["frequencies"] = modes.frequencies;
        result["rigid_body_modes"] = modes.rigid_body_modes;
        result["counters"] = {{"reduced_dofs", modes.reduced_dofs}, {"eigensolver", modes.method}};
        tip_of(cable, q);
        write_configuration(folder, cable, q, s.output.samples);
        write_modes(folder, cable, modes, s.output.samples);
        if (modes.frequencies.size() < std::size_t(s.analysis.count))
            result["note"] = "the system has only " + std::to_string(modes.frequencies.size()) + " elastic modes";
        return o;
    }

    outcome run_dynamic() {
        aancf_program::model_interface<Element> model;
        model.name = "aancf-run";
        dynamic_start<Element> start(s);  // a static_failure in either function ends the run as "failed"
        model.make_problem = [&](const aancf_program::program_parameters&) { return start.make_problem(); };
        model.initial_state = [&](const problem_type& cable, const aancf_program::program_parameters&) {
            return start.initial_state(cable);
        };
        model.restartable = false;  // aancf-run has no --restart: a signal writes no checkpoint
        std::optional<aancf_run_outputs::line_outputs<problem_type>> lines;  // opened with the run's folder
        model.at_output = [&](const problem_type& cable, const aancf::dynamic_state<double>& state) {
            if (!lines) lines.emplace(s, folder, true);
            lines->write(cable, state.t, state.q, state.q_dot, state.lambda);
        };
        if (s.seabed.given || !s.obstacles.empty()) {
            // history.csv's contact_length,touchdown_s (a seabed), then wrap_angle_<k>,contact_force_<k> (the
            // obstacles, k = 1, 2, ... in file order)
            constexpr int dim = problem_type::dim;
            std::optional<aancf::seabed<double, dim>> bed;
            if (s.seabed.given) {
                bed.emplace(aancf_run::scenario_seabed<dim>(s));
                model.history_columns = ",contact_length,touchdown_s";
            }
            std::vector<aancf::rigid_obstacle<double, dim>> obstacles;
            for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
                obstacles.push_back(aancf_run::scenario_obstacle<dim>(s, k));
                const std::string n = std::to_string(k + 1);
                model.history_columns += ",wrap_angle_" + n + ",contact_force_" + n;
            }
            model.history_cells = [bed, obstacles, d_h = s.cable.diameter_hydro](
                                      const problem_type& cable, const aancf::dynamic_state<double>& state,
                                      aancf_program::row_file& row) {
                if (bed) {
                    const auto contact = aancf_run_outputs::contact_extent(cable, state.q, *bed);
                    row.cells(contact.length);
                    if (contact.touchdown_s)
                        row.cells(*contact.touchdown_s);
                    else
                        row.cells("");
                }
                for (const auto& obstacle : obstacles) {
                    const auto contact = aancf::obstacle_contact(cable, obstacle, d_h, state.t, state.q, state.q_dot);
                    row.cells(contact.wrap_angle, contact.contact_force);
                }
            };
        }
        std::optional<double> winch_stopped_at;  // the first output time at which min_length held the reel-in
        if (std::any_of(s.supports.begin(), s.supports.end(), [](const auto& x) { return x.type == "winch"; })) {
            model.history_columns += ",length,winch_tension_1,winch_rate_1";
            model.history_cells = [before = model.history_cells, &winch_stopped_at](
                                      const problem_type& cable, const aancf::dynamic_state<double>& state,
                                      aancf_program::row_file& row) {
                if (before) before(cable, state, row);
                cable.set_time(state.t);
                row.cells(cable.mesh().length(), winch_tension(cable, state), cable.winch_rate(state.t).first);
                if (!winch_stopped_at && cable.winch_stopped(state.t)) winch_stopped_at = state.t;
            };
        }
        std::optional<problem_type> final_problem;
        Eigen::VectorXd final_q;
        model.final_state = [&](const problem_type& cable, const aancf::dynamic_state<double>& state) {
            final_problem.emplace(cable);
            final_q = state.q;
        };
        const auto summary = aancf_program::run_with<Element>(model, p, folder, report);
        outcome o{summary.status, summary.exit_status, summary.error};
        const auto& c = summary.counters;
        result["counters"] = {{"steps", c.steps},
                              {"rejected_steps", c.rejected_steps},
                              {"newton_iterations", c.newton_iterations},
                              {"factorizations", c.factorizations},
                              {"force_evaluations", c.force_evaluations},
                              {"jacobian_evaluations", c.jacobian_evaluations}};
        result["final_time"] = summary.final_time;
        result["final_elements"] = summary.final_elements;
        result["wall_time_integration_s"] = summary.wall_time;
        if (const auto& statics = start.equilibrium()) {
            result["static_counters"] = static_counters(*statics);
            result["wall_time_static_s"] = start.static_wall_time();
        }
        if (const auto& adapted = start.adapted()) {
            result["static_adaptivity"] = {{"converged", adapted->converged},
                                           {"estimate", adapted->cycles.back().estimate},
                                           {"cycles", adapted->cycles.size()},
                                           {"elements", adapted->cycles.back().elements}};
        }
        if (final_problem) {
            tip_of(*final_problem, final_q);
            try {
                write_configuration(folder, *final_problem, final_q, s.output.samples);
            } catch (const aancf_program::output_error& e) {
                if (o.exit_status == 0) o = {"failed", 1, e.what()};
            }
        }
        try {  // the rows so far, whatever the run's status, and the envelope over them
            if (lines) lines->close();
        } catch (const aancf_program::output_error& e) {
            if (o.exit_status == 0) o = {"failed", 1, e.what()};
        }
        report = summary.report;  // the run loop's final run.json; it must say what result.json says
        if (final_problem && final_problem->has_winch()) {  // the model's length, and whether min_length held it
            final_problem->set_time(summary.final_time);
            nlohmann::json winch = {{"final_length", final_problem->mesh().length()},
                                    {"paid_out", final_problem->mesh().length() - s.cable.length},
                                    {"stopped_at_min_length", winch_stopped_at.has_value()}};
            if (winch_stopped_at) winch["stopped_at"] = *winch_stopped_at;
            if (final_problem->winch_holds_tension())  // the constant-tension drive's work (THEORY.md section 11.6)
                winch["tension_drive"] = {{"condition_checks", final_problem->winch_drive().checks()},
                                          {"rate_corrections", final_problem->winch_drive().corrections()}};
            result["winch"] = winch;
            report["winch"] = winch;
            folder.write_report(report);
        }
        if (o.status != summary.status) {
            report["status"] = o.status;
            report["error"] = o.error;
            folder.write_report(report);
        }
        return o;
    }

    outcome run() {
        if (s.analysis.type == "static") return run_static();
        if (s.analysis.type == "modes") return run_modes();
        return run_dynamic();
    }
};

/// result.json at the end of a run: its status, error and wall time [s].
void finish_result(const aancf_program::run_folder& folder, nlohmann::json& result, const outcome& o, double wall) {
    result["status"] = o.status;
    if (!o.error.empty()) result["error"] = o.error;
    result["wall_time_s"] = wall;
    aancf_program::write_file_atomically(folder.file("result.json"), aancf_program::report_text(result));
}

}  // namespace

template <class Element>
typename dynamic_start<Element>::problem_type dynamic_start<Element>::make_problem() {
    auto cable = aancf_run::make_problem<Element>(s_);
    if (starts_from_adaptive_static(s_)) {
        aancf_program::adaptive_mesh<problem_type> mesh(s_.mesh);
        const auto t0 = clock_type::now();
        adapted_ = adaptive_equilibrium(s_, cable, mesh);
        static_wall_ = seconds_since(t0);
    }
    return cable;
}

template <class Element>
aancf::dynamic_state<double> dynamic_start<Element>::initial_state(const problem_type& cable) {
    aancf::dynamic_state<double> initial;
    initial.q = aancf_run::initial_configuration(s_, cable);
    initial.q_dot = aancf_run::initial_velocity(s_, cable);
    if (adapted_) {
        equilibrium_ = adapted_->last;  // the equilibrium on the adapted mesh the run starts on
    } else if (s_.analysis.start_from_static) {
        problem_type copy = cable;
        equilibrium_ = static_equilibrium(s_, copy, static_wall_);
    }
    if (equilibrium_) initial.q = equilibrium_->q;
    return initial;
}

#define AANCF_RUNNER_DYNAMIC_START(Element) template class dynamic_start<Element>;
AANCF_FOR_PROGRAM_ELEMENTS(AANCF_RUNNER_DYNAMIC_START, 2)
AANCF_FOR_PROGRAM_ELEMENTS(AANCF_RUNNER_DYNAMIC_START, 3)
#undef AANCF_RUNNER_DYNAMIC_START

aancf_program::program_parameters prepare_run(const scenario& s, const std::string& file, const std::string& out,
                                              bool quiet, bool overwrite) {
    // no folder (a stepped Simulation writes none): the parameters still name one, as the checks need it
    aancf_program::program_parameters p = program_parameters_of(s, out.empty() ? "out" : out, overwrite);
    p.output.quiet = quiet;  // the shared progress display (run_progress.hpp) of the dynamic analysis
    try {
        p.validate();
        aancf_program::run_size::check(p);
    } catch (const std::invalid_argument& e) {
        throw aancf_program::usage_error(file + ": " + scenario_key_of_option(e.what()));
    }
    // the model itself: supports that contradict each other or the initial configuration, a pure cable
    // that is slack where a static analysis needs tension
    aancf_program::with_element_type<true>(p.cable, [&](auto tag) {
        using Element = typename decltype(tag)::type;
        const auto cable = aancf_run::make_problem<Element>(s);
        const bool statics = s.analysis.type == "static" || s.analysis.start_from_static ||
                             (s.analysis.type == "modes" && s.analysis.about == "static");
        try {
            cable.check_model(0.0, aancf_run::initial_configuration(s, cable),
                              statics ? aancf::model_purpose::static_equilibrium : aancf::model_purpose::dynamic);
        } catch (const std::invalid_argument& e) {
            throw aancf_program::usage_error(file + ": the model is not well posed: " + std::string(e.what()));
        }
        return 0;
    });
    if (!out.empty()) aancf_program::run_folder::check_available(out, overwrite);
    return p;
}

int run_analysis(const scenario& s, const aancf_program::program_parameters& p, const std::string& file,
                 const std::string& out, bool quiet, bool overwrite, bool console) {
    aancf_program::interrupt_guard signals;
    nlohmann::json report = {{"program", "aancf-run"},    {"aancf_version", aancf::version_string},
                             {"scenario", file},          {"analysis", s.analysis.type},
                             {"parameters", p.to_json()}, {"status", "running"}};
    nlohmann::json result = {{"status", "running"}, {"analysis", s.analysis.type}, {"scenario", file}};
    if (s.cable.dim == 3) result["dim"] = 3;  // the planar result.json stays as it was
    std::unique_ptr<aancf_program::run_folder> folder;
    try {
        folder = std::make_unique<aancf_program::run_folder>(out, overwrite);
    } catch (const aancf_program::usage_error& e) {  // another run holds the folder
        if (console) std::cerr << "aancf-run: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {  // it cannot be made
        if (console) std::cerr << "aancf-run: " << e.what() << " (status failed; nothing written)\n";
        return 1;
    }
    outcome o;
    const auto t0 = clock_type::now();
    try {
        folder->write_report(report);
        o = aancf_program::with_element_type<true>(p.cable, [&](auto tag) {
            using Element = typename decltype(tag)::type;
            analysis_run<Element> run{s, p, *folder, report, result};
            return run.run();
        });
        if (s.analysis.type != "dynamic") {  // the run loop writes run.json for dynamics
            report["status"] = o.status;
            if (!o.error.empty()) report["error"] = o.error;
            report["wall_time_s"] = seconds_since(t0);
            folder->write_report(report);
        }
        finish_result(*folder, result, o, seconds_since(t0));
    } catch (const std::exception& e) {  // run.json and result.json say so, as far as they can still be written
        o = {"failed", 1, e.what()};
        report["status"] = o.status;
        report["error"] = o.error;
        try {
            folder->write_report(report);
            finish_result(*folder, result, o, seconds_since(t0));
        } catch (const std::exception&) {}
        if (console)
            std::cerr << "aancf-run: " << e.what() << " (status failed; partial output kept in " << out << "/)\n";
        return 1;
    }
    if (o.exit_status != 0) {
        if (console)
            std::cerr << "aancf-run: " << o.error << " (status " << o.status << "; partial output kept in " << out
                      << "/)\n";
        return o.exit_status;
    }
    if (!quiet && console) {
        std::cout << "aancf-run: " << s.analysis.type << " analysis of " << file << " completed in "
                  << result["wall_time_s"].get<double>() << " s; tip (" << result["tip"][0].get<double>() << ", "
                  << result["tip"][1].get<double>();
        if (s.cable.dim == 3) std::cout << ", " << result["tip"][2].get<double>();
        std::cout << ") m; output in " << out << "/\n";
    }
    return 0;
}

}  // namespace aancf_runner
