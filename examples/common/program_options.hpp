#pragma once
/// @file program_options.hpp
/// The options every program shares (the cable's material and section, the integrator, the outputs,
/// the limits of a run and its health monitors), their validation, and the parsing of a command line
/// against a model (program.hpp describes the model). The mesh options are in mesh_options.hpp.
/// docs/PARAMETERS.md lists every option with its unit, range and the error a bad value gets.
///
///     falling_cable_model model;
///     aancf_program::program_parameters p;
///     auto outcome = aancf_program::parse_and_validate(model, p, {"--elements", "12"});
///     if (!outcome.proceed) { print(outcome.message); return outcome.exit_status; }   // 0 (--help) or 2
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/step_control.hpp>
#include <aancf/model/cable_properties.hpp>
#include <aancf/version.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "checkpoint.hpp"
#include "mesh_options.hpp"
#include "option_table.hpp"
#include "run_folder.hpp"

namespace aancf_program {

/// Material and section of a homogeneous cable with a solid circular section; gravity along -y.
struct cable_options {
    double length = 3;                    ///< [m]
    double diameter = 0.01;               ///< [m]
    double youngs_modulus = 2e9;          ///< [Pa]
    double density = 7800;                ///< [kg/m^3]
    double damping = 0.1;                 ///< Kelvin-Voigt coefficient C [s]
    double gravity = 9.81;                ///< [m/s^2], along -y
    std::string axial_strain = "green";   ///< green | engineering
    std::string curvature = "geometric";  ///< geometric | material
    int axial_points = 5, bending_points = 3;
    /// In space, the rate the bending damping acts on: objective | global-rate (docs/SPATIAL.md section 2).
    std::string damping_form = "objective";
    int dim = 2;  ///< 2: the planar cable; 3: the spatial cable (docs/SPATIAL.md)
    /// In space, the objective form's curvature scale delta [1/m] (docs/SPATIAL.md section 6).
    double objective_damping_scale = aancf::cable_properties<double>::default_objective_damping_scale;
};

/// The HHT-alpha integrator (THEORY.md section 3).
struct integrator_options {
    double t_end = 3;                 ///< [s]
    double dt = 2.5e-4;               ///< [s]
    double alpha = -0.1;              ///< HHT alpha in [-1/3, 0]
    std::string newton = "modified";  ///< full | modified
    /// The error-controlled step (aancf/integrator/step_control.hpp): the position error [m] a second of simulated
    /// time may accumulate from the time steps [m/s]; 0 (the default): fixed steps of dt. With it, dt is the first
    /// step. Per second rather than per run, so that a run continued from a checkpoint to a later --t-end takes the
    /// very steps of the run that went there in one go.
    double time_tolerance = 0;
    double dt_min = 0;                                        ///< [s] 0: 1e-10 s
    double dt_max = std::numeric_limits<double>::infinity();  ///< [s]
    bool step_controlled() const { return time_tolerance > 0; }
    /// The controller's options of these (the error per unit step, over a reference time of 1 s).
    aancf::step_control_options step_control() const {
        aancf::step_control_options o;
        o.tolerance = time_tolerance;
        o.reference_time = 1;
        o.dt_min = dt_min > 0 ? dt_min : 1e-10;
        o.dt_max = dt_max;
        return o;
    }
};

/// What a run writes and where.
struct output_options {
    double output_every = 0.01;                                      ///< [s]
    std::vector<double> snapshots = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};  ///< [s]
    int curvature_samples = 16;  ///< curvature samples per element (both ends included)
    double vtk_every = 0;        ///< ParaView frames every vtk_every seconds (0: none) [s]
    std::vector<double> probes;  ///< material coordinates written to probes.csv [m] (none: no file)
    std::string out = "out/run";
    bool overwrite = false;  ///< replace an earlier run in `out`
    bool quiet = false;      ///< no progress display on a terminal (run_progress.hpp)
};

/// Documented limits on the size of a run, checked before anything is computed (run_size below).
struct limit_options {
    double max_steps = 1e8;     ///< most time steps (t_end / dt, plus one per output time)
    double max_memory = 16384;  ///< most memory the estimate may reach [MB]
};

/// Run health monitors (program.hpp): a warning when one is exceeded; with strict, the run stops.
struct health_options {
    /// |E(t) - E(0)| / max(T + U) so far, E = T + U + V + W_d, checked at every output time; 0: off.
    double max_energy_error = 0.25;
    /// mesh changes per step, averaged over the last mesh_change_window steps; 0: off.
    double max_mesh_change_rate = 0.2;
    int mesh_change_window = 100;  ///< [steps]
    bool strict = false;           ///< stop with status "unhealthy" when a monitor is exceeded
};

/// Checkpoints and restarts (checkpoint.hpp, docs/CHECKPOINT.md).
struct checkpoint_options {
    /// Write a checkpoint at the first output time at or after every multiple of this, and at the end of
    /// the run [s]; 0: only when a signal interrupts the run.
    double every = 0;
    std::string restart;  ///< --restart FILE: continue the run of this checkpoint
};

/// Hard bounds of the ranges in docs/PARAMETERS.md.
constexpr double hard_max_steps = 1e12;  ///< so that dt / t_end >= 1e-12, far above round-off

struct program_parameters;
/// The options of program_parameters except the mesh's (mesh_options::table()), each declared once.
inline const option_table<program_parameters>& program_option_table();

/// Everything a program reads from its command line, except its model's own options.
struct program_parameters {
    cable_options cable;
    mesh_options mesh;
    integrator_options integrator;
    output_options output;
    limit_options limits;
    health_options health;
    checkpoint_options checkpoint;
    /// The command lines that made these parameters: the run's, then each restart's (the checkpoint keeps
    /// them, so that a restart rebuilds the very same parameters); set by parse_and_validate.
    std::vector<std::vector<std::string>> command_lines;
    /// With --restart: the checkpoint, read and checked by parse_and_validate.
    std::shared_ptr<const run_checkpoint> restart_from;

    /// Drops default snapshot times after t_end (so a short run keeps the defaults that fit); called when
    /// the user did not give --snapshots, whose times validate() checks.
    void drop_default_snapshots_after_end() {
        auto& s = output.snapshots;
        const double t_end = integrator.t_end;
        s.erase(std::remove_if(s.begin(), s.end(), [&](double t) { return t > t_end; }), s.end());
    }

    /// Throws std::invalid_argument naming the option and its value.
    void validate() const {
        mesh.validate();
        if (mesh.grading != 1) {
            try {
                aancf::line_mesh<double>::graded(cable.length, mesh.elements, mesh.grading);
            } catch (const std::invalid_argument&) {
                reject_option("grading",
                              "moderate enough for --elements " + std::to_string(mesh.elements) +
                                  " to keep every element longer than zero",
                              format_number(mesh.grading));
            }
        }
        program_option_table().validate(*this);
#ifdef AANCF_PROGRAM_DEFAULT_ELEMENT_ONLY  // examples/CMakeLists.txt: AANCF_PROGRAM_ELEMENTS
        const auto& c = cable;
        if (c.axial_strain != "green" || c.curvature != "geometric")
            throw std::invalid_argument("--axial-strain " + c.axial_strain + " --curvature " + c.curvature +
                                        ": this build of the programs runs only green and geometric "
                                        "(configured with -DAANCF_PROGRAM_ELEMENTS=default)");
#endif
    }

    /// The run.json "parameters" of these options (the model adds its own).
    nlohmann::json to_json() const {
        nlohmann::json p;
        mesh.to_json(p);
        program_option_table().to_json(*this, p);
        return p;
    }
};
namespace detail {
/// The entries of program_option_table(), by group, in the order of --help and of the checks.
namespace program_entries {
using p = program_parameters;
using c = cable_options;
using i = integrator_options;
using o = output_options;
using l = limit_options;
using h = health_options;
inline bool spatial(const p& q) { return q.cable.dim == 3; }

/// The integrator: end time, step, HHT alpha, Newton variant.
inline void add_integrator(option_table<p>& t) {
    t.add("t-end", "t_end", &p::integrator, &i::t_end, "s", "end time [s]").positive().in_scenario_as("analysis.t_end");
    t.add("dt", "dt", &p::integrator, &i::dt, "s", "time step [s]").positive().in_scenario_as("analysis.dt");
    t.add("alpha", "alpha", &p::integrator, &i::alpha, "-", "HHT alpha in [-1/3, 0]")
        .range(-1.0 / 3, 0, false, false, true, "in [-1/3, 0]")
        .documented_range("[-1/3, 0]")
        .in_scenario_as("analysis.alpha");
    t.add("newton", "newton", &p::integrator, &i::newton, "-",
          "full | modified (keep the factorisation while it converges fast)")
        .one_of({"full", "modified"})
        .checked_after("bending-points");
    const auto controlled = [](const p& q) { return q.integrator.step_controlled(); };
    t.add("time-tolerance", "time_tolerance", &p::integrator, &i::time_tolerance, "m/s",
          "error-controlled step: the position error a second of the run may accumulate from the steps [m/s] "
          "(--dt: the first step)")
        .non_negative()
        .says("positive and finite")
        .no_default_shown()
        .documented_range("positive")
        .json_only_if(controlled)
        .in_scenario_as("analysis.time_tolerance");
    t.add("dt-min", "dt_min", &p::integrator, &i::dt_min, "s",
          "with --time-tolerance: the smallest step [s] (0: 1e-10 s); a step that needs less fails the run")
        .non_negative()
        .json_only_if(controlled)
        .in_scenario_as("analysis.dt_min")
        .then([](const p& q, const aancf::options::option_spelling& spell) {
            const auto& g = q.integrator;
            if (!g.step_controlled() && (g.dt_min != 0 || g.dt_max != std::numeric_limits<double>::infinity()))
                refuse_option(g.dt_min != 0 ? "dt-min" : "dt-max",
                              "given only with {time-tolerance} (with fixed steps of {dt} it means nothing)",
                              format_number(g.dt_min != 0 ? g.dt_min : g.dt_max), spell);
        });
    t.add("dt-max", "dt_max", &p::integrator, &i::dt_max, "s", "with --time-tolerance: the largest step [s]")
        .range(0, std::numeric_limits<double>::infinity(), true, false, false, "positive")
        .infinity_as_text()
        .json_only_if(controlled)
        .in_scenario_as("analysis.dt_max")
        .then([](const p& q, const aancf::options::option_spelling& spell) {
            const auto& g = q.integrator;
            if (g.dt_min > g.dt_max)
                refuse_option("dt-min", "at most {dt-max} (" + format_number(g.dt_max) + " s)", format_number(g.dt_min),
                              spell);
            if (g.step_controlled() && g.dt > g.dt_max)
                refuse_option("dt", "at most {dt-max} (" + format_number(g.dt_max) + " s) with {time-tolerance}",
                              format_number(g.dt), spell);
            if (g.step_controlled() && g.dt < g.dt_min)
                refuse_option("dt", "at least {dt-min} (" + format_number(g.dt_min) + " s) with {time-tolerance}",
                              format_number(g.dt), spell);
        });
}

/// The cable: its length, section, material, strain measures, Gauss points and dimension.
inline void add_cable(option_table<p>& t) {
    t.add("length", "length", &p::cable, &c::length, "m", "cable length [m]").positive().in_scenario_as("cable.length");
    t.add("diameter", "diameter", &p::cable, &c::diameter, "m", "cable diameter [m]").positive();
    t.add("youngs-modulus", "youngs_modulus", &p::cable, &c::youngs_modulus, "Pa", "Young's modulus [Pa]").positive();
    t.add("density", "density", &p::cable, &c::density, "kg/m^3", "density [kg/m^3]").positive();
    t.add("damping", "damping", &p::cable, &c::damping, "s", "Kelvin-Voigt damping coefficient C [s]").non_negative();
    t.add("gravity", "gravity", &p::cable, &c::gravity, "m/s^2", "gravitational acceleration along -y [m/s^2]")
        .range(-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), false, false, true,
               "finite")
        .documented_range("finite");
    t.add("axial-strain", "axial_strain", &p::cable, &c::axial_strain, "-", "green | engineering")
        .one_of({"green", "engineering"});
    t.add("curvature", "curvature", &p::cable, &c::curvature, "-", "geometric | material")
        .one_of({"geometric", "material"});
    t.add("axial-points", "axial_points", &p::cable, &c::axial_points, "-", "Gauss points of the axial term")
        .range(1, 64, false, false, true, "in [1, 64]")
        .checked_after("objective-damping-scale");
    t.add("bending-points", "bending_points", &p::cable, &c::bending_points, "-", "Gauss points of the bending term")
        .range(1, 64, false, false, true, "in [1, 64]")
        .checked_after("axial-points");
    t.add("dim", "dim", &p::cable, &c::dim, "-", "2: the planar cable; 3: the spatial cable (docs/SPATIAL.md)")
        .one_of({"2", "3"})
        .says("2 (planar) or 3 (spatial)")
        .json_only_if(spatial);
    t.add("damping-form", "damping_form", &p::cable, &c::damping_form, "-",
          "in space, what the bending damping acts on: objective | global-rate (the same in the plane)")
        .one_of({"objective", "global-rate"})
        .json_only_if(spatial);
    t.add("objective-damping-scale", "objective_damping_scale", &p::cable, &c::objective_damping_scale, "1/m",
          "in space, the objective damping's curvature scale delta [1/m] (docs/SPATIAL.md section 6)")
        .non_negative(" (1/m)")
        .json_only_if(spatial);
}

/// The outputs: what is written, where, and how often.
inline void add_outputs(option_table<p>& t) {
    t.add("output-every", "output_every", &p::output, &o::output_every, "s", "output interval of history.csv [s]")
        .positive()
        .in_scenario_as("analysis.output_every");
    t.add("snapshots", "snapshots", &p::output, &o::snapshots, "s",
          "snapshot times [s], comma separated (defaults after --t-end are dropped)")
        .documented_range("comma list, each in [0, `--t-end`]")
        .in_scenario_as("output.snapshots")
        .then([](const p& q, const option_spelling& spell) {
            for (double s : q.output.snapshots)
                if (!(std::isfinite(s) && s >= 0 && s <= q.integrator.t_end))
                    refuse_option("snapshots", "times in [0, t-end]", format_number(s), spell);
        });
    t.add("curvature-samples", "curvature_samples", &p::output, &o::curvature_samples, "-",
          "curvature samples per element")
        .range(2, max_curvature_samples, false, false, true, "in [2, " + std::to_string(max_curvature_samples) + "]")
        .in_scenario_as("output.samples");
    t.add("vtk-every", "vtk_every", &p::output, &o::vtk_every, "s",
          "ParaView frames (vtk/cable.pvd) every DT seconds; 0: none")
        .non_negative()
        .in_scenario_as("output.vtk_every");
    t.add("probes", "probes", &p::output, &o::probes, "m",
          "material coordinates s [m], comma separated: probes.csv (t,s,x,y; in space with z) at every output time")
        .documented_range("comma list of at most " + std::to_string(max_probes) +
                          " material coordinates in [0, `--length`]")
        .in_scenario_as("output.probes")
        .then([](const p& q, const option_spelling& spell) {
            const auto& probes = q.output.probes;
            if (probes.size() > max_probes)
                refuse_option("probes", "at most " + std::to_string(max_probes) + " material coordinates",
                              std::to_string(probes.size()), spell);
            for (double s : probes)
                if (!(std::isfinite(s) && s >= 0 && s <= q.cable.length))
                    refuse_option("probes",
                                  "material coordinates in [0, {length} " + format_number(q.cable.length) + "]",
                                  format_number(s), spell);
        });
    t.add("out", "out", &p::output, &o::out, "-", "output folder")
        .documented_range("a folder name")
        .then([](const p& q, const option_spelling& spell) {
            if (q.output.out.empty()) refuse_option("out", "a folder name", "''", spell);
        });
    t.add("overwrite", "overwrite", &p::output, &o::overwrite, "-", "replace an earlier run (a run.json) in --out")
        .documented_range("flag");
    // no key: the progress display changes no result, so it is neither in run.json nor compared on a restart
    t.add("quiet", "", &p::output, &o::quiet, "-", "no progress display (shown only when stderr is a terminal)")
        .documented_range("flag");
}

/// The limits of a run, its health monitors, checkpoints and restarts.
inline void add_limits(option_table<p>& t) {
    t.add("max-steps", "max_steps", &p::limits, &l::max_steps, "steps",
          "most time steps a run may need (t-end / dt + output times)")
        .range(1, hard_max_steps, false, false, true, "a whole number in [1, 1e12]")
        .documented_range("whole number in [1, 1e12]")
        .then([](const p& q, const option_spelling& spell) {
            const double n = q.limits.max_steps;
            if (n != std::floor(n)) refuse_option("max-steps", "a whole number in [1, 1e12]", format_number(n), spell);
        });
    t.add("max-memory", "max_memory_mb", &p::limits, &l::max_memory, "MB", "most memory a run may need, estimated [MB]")
        .positive()
        .says("positive and finite (MB)");
    t.add("max-energy-error", "max_energy_error", &p::health, &h::max_energy_error, "-",
          "health: energy balance error relative to the peak kinetic + strain energy; 0: off")
        .non_negative(" (0: off)");
    t.add("max-mesh-change-rate", "max_mesh_change_rate", &p::health, &h::max_mesh_change_rate, "1/step",
          "health: mesh changes per step over --mesh-change-window steps; 0: off")
        .non_negative(" (0: off)");
    t.add("mesh-change-window", "mesh_change_window", &p::health, &h::mesh_change_window, "steps",
          "health: window of the mesh-change rate [steps]")
        .range(1, 1000000, false, false, true, "in [1, 1000000] steps")
        .documented_range("integer in [1, 1e6]");
    t.add("strict", "strict", &p::health, &h::strict, "-",
          "stop with status \"unhealthy\" (exit 3) when a health monitor is exceeded")
        .documented_range("flag");
    // checkpoints and restarts
    t.add("checkpoint-every", "checkpoint_every", &p::checkpoint, &checkpoint_options::every, "s",
          "write checkpoint.bin at the first output time after every DT and at the end [s]; 0: only "
          "when interrupted")
        .non_negative(" (0: only at an interruption)");
    t.add("restart", "", &p::checkpoint, &checkpoint_options::restart, "-",
          "continue the run of this checkpoint into a new --out folder (--t-end and the output options "
          "may be given anew)")
        .no_default_shown()
        .documented_range("a checkpoint file written by the same program");
}

}  // namespace program_entries
}  // namespace detail

/// The table of program_parameters' options: --help's order, the validation's, run.json's keys ("dim" and the
/// spatial keys only in space: the planar run.json stays as it was), aancf-run's scenario keys for its
/// messages, and docs/PARAMETERS.md's rows (test_option_table checks them).
inline const option_table<program_parameters>& program_option_table() {
    static const option_table<program_parameters> t = [] {
        option_table<program_parameters> t;
        detail::program_entries::add_integrator(t);
        detail::program_entries::add_cable(t);
        detail::program_entries::add_outputs(t);
        detail::program_entries::add_limits(t);
        return t;
    }();
    return t;
}

/// The cable's material and section as the library takes them.
inline aancf::cable_properties<double> cable_properties_of(const program_parameters& p) {
    return aancf::cable_properties<double>::circular(p.cable.youngs_modulus, p.cable.density, p.cable.diameter,
                                                     p.cable.damping)
        .with_damping_form(p.cable.damping_form == "global-rate" ? aancf::damping_form::global_rate
                                                                 : aancf::damping_form::objective)
        .with_objective_damping_scale(p.cable.objective_damping_scale);
}

/// The cable of the shared options on its initial uniform mesh, gravity along -y, no supports yet (planar or, for
/// a spatial Element, in space: docs/SPATIAL.md).
template <class Element>
aancf::cable_problem<Element> make_cable(const program_parameters& p) {
    const auto& c = p.cable;
    const auto mesh = p.mesh.grading == 1 ? aancf::line_mesh<double>(c.length, p.mesh.elements)
                                          : aancf::line_mesh<double>::graded(c.length, p.mesh.elements, p.mesh.grading);
    using problem_type = aancf::cable_problem<Element>;
    typename problem_type::space_vector gravity = problem_type::space_vector::Zero();
    gravity(1) = -c.gravity;
    return problem_type(mesh, cable_properties_of(p), aancf::quadrature_orders{c.axial_points, c.bending_points},
                        gravity);
}

/// The size of a run, estimated before it starts.
struct run_size {
    double steps = 0;         ///< t_end / dt, rounded up
    double output_times = 0;  ///< history.csv rows: t = 0, every output_every, t_end and the snapshots
    double memory_mb = 0;     ///< estimated peak memory [MB]

    /// Estimates measured on falling_cable (Release): 19 MB for 2000 elements, 202 MB for 20000, i.e.
    /// about 10 kB per element (matrices, factor, element caches) on a base of 17 MB; the estimate takes
    /// 16 kB per element and 32 MB as a margin, 16 bytes per output time (the list of times, sorted), and,
    /// for VTK frames, 40 bytes per centre-line sample.
    static constexpr double bytes_per_element = 16e3, base_bytes = 32e6, bytes_per_output_time = 16,
                            bytes_per_sample = 40;

    explicit run_size(const program_parameters& p) {
        steps = std::ceil(p.integrator.t_end / p.integrator.dt);
        output_times = std::floor(p.integrator.t_end / p.output.output_every) + 2 + double(p.output.snapshots.size());
        const double elements = p.mesh.largest_element_count();
        double bytes = base_bytes + bytes_per_element * elements + bytes_per_output_time * output_times;
        if (p.output.vtk_every > 0) bytes += bytes_per_sample * elements * p.output.curvature_samples;
        memory_mb = bytes / 1e6;
    }

    /// Throws usage_error naming the options whose combination exceeds a limit.
    static void check(const program_parameters& p) {
        const run_size size(p);
        const auto& i = p.integrator;
        const auto& l = p.limits;
        const std::string limit = "--max-steps " + format_number(l.max_steps);
        if (!(size.steps <= l.max_steps))
            throw usage_error("--t-end " + format_number(i.t_end) + " s with --dt " + format_number(i.dt) +
                              " s needs " + format_number(size.steps) + " steps, more than " + limit +
                              " (raise --max-steps, or choose a larger --dt or a shorter --t-end)");
        if (!(size.output_times <= l.max_steps))
            throw usage_error("--t-end " + format_number(i.t_end) + " s with --output-every " +
                              format_number(p.output.output_every) + " s gives " + format_number(size.output_times) +
                              " output times, more than " + limit +
                              " (every output time ends a step; choose a larger --output-every)");
        if (!(size.steps + size.output_times <= l.max_steps))
            throw usage_error("--t-end " + format_number(i.t_end) + " s, --dt " + format_number(i.dt) +
                              " s and --output-every " + format_number(p.output.output_every) + " s need up to " +
                              format_number(size.steps + size.output_times) + " steps, more than " + limit);
        if (!(size.memory_mb <= l.max_memory))
            throw usage_error(
                p.mesh.element_count_options() +
                (p.output.vtk_every > 0
                     ? " with --curvature-samples " + std::to_string(p.output.curvature_samples) + " for --vtk-every"
                     : std::string()) +
                " needs an estimated " + format_number(std::ceil(size.memory_mb)) +
                " MB of memory, more than --max-memory " + format_number(l.max_memory) + " MB");
    }
};

/// The output times: the grid k * output_every up to t_end, t_end itself, and the snapshot times
/// (run_size::check bounds their number). Times closer than 1e-9 max(1, t_end) s are one, and then the run
/// lands on t_end, else on the grid's time: a snapshot asked for at a time of the grid (0.35 s with output_every
/// = 0.01 s, where 35 * 0.01 is 0.35000000000000003 and not the double nearest 0.35) is written there and leaves
/// the run's steps as they are without it (a last step shorter by an ulp changes later round-off, and with it
/// the threshold decisions of an adaptive mesh).
inline std::vector<double> output_times(const program_parameters& p) {
    const double t_end = p.integrator.t_end, every = p.output.output_every;
    const double tolerance = 1e-9 * std::max(1.0, t_end);
    std::vector<std::pair<double, int>> times{{t_end, 0}};  // (time, precedence: t_end, the grid, a snapshot)
    const long count = static_cast<long>(std::floor(t_end / every * (1 + 1e-12)));
    for (long k = 0; k <= count; ++k) times.emplace_back(std::min(t_end, static_cast<double>(k) * every), 1);
    for (double t : p.output.snapshots) times.emplace_back(t, 2);
    std::sort(times.begin(), times.end());
    std::vector<double> unique;
    double group_start = 0;
    int group_precedence = 0;
    for (const auto& [t, precedence] : times) {
        if (unique.empty() || t - group_start > tolerance) {
            unique.push_back(t);
            group_start = t, group_precedence = precedence;
        } else if (precedence < group_precedence) {
            unique.back() = t, group_precedence = precedence;
        }
    }
    return unique;
}

/// apply_preset (mesh_options.hpp) and, with --preset recommended, the error-controlled step with the time
/// tolerance of recommended_time_tolerance(), unless --time-tolerance is given.
template <class Given>
void apply_presets(program_parameters& p, Given&& given) {
    if (p.mesh.preset == "recommended" && !given("--time-tolerance"))
        p.integrator.time_tolerance = recommended_time_tolerance(p.mesh.tolerance, p.cable.length);
    apply_preset(p.mesh, p.integrator.dt, given, p.integrator.step_controlled());
}

/// The run.json written when a run starts.
template <class Model>
nlohmann::json initial_report(const Model& model, const program_parameters& p) {
    nlohmann::json parameters = p.to_json();
    model.to_json(parameters);
    nlohmann::json report = {{"program", Model::name},
                             {"aancf_version", aancf::version_string},
                             {"parameters", parameters},
                             {"status", "running"}};
    if (p.cable.dim == 3) report["dim"] = 3;  // the planar run.json stays as it was
    if (p.restart_from)
        report["restarted_from"] = {{"checkpoint", p.checkpoint.restart}, {"time", p.restart_from->state.t}};
    return report;
}

/// What parsing a command line decided: run (proceed), or exit with exit_status and message
/// (0: --help, printed on stdout; 2: a bad option, printed on stderr).
struct parse_outcome {
    bool proceed = false;
    int exit_status = 0;
    std::string message;
};

/// Parses `args` into the model's options and `p` (options not given keep their values), then calls
/// after(app); false with `outcome` set for --help (0), a parse error or an std::invalid_argument from
/// after (2).
template <class Model, class After>
bool parse_into(Model& model, program_parameters& p, const std::vector<std::string>& args, parse_outcome& outcome,
                After&& after) {
    CLI::App app{std::string("aancf ") + Model::name + ": " + Model::description + " (SI units)"};
    add_mesh_options(app, p.mesh);
    model.add_options(app);
    program_option_table().add_to(app, p);
    try {
        std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
        app.parse(reversed);
    } catch (const CLI::CallForHelp&) {
        outcome.message = app.help();
        return false;
    } catch (const CLI::CallForAllHelp&) {
        outcome.message = app.help("", CLI::AppFormatMode::All);
        return false;
    } catch (const CLI::ParseError& e) {
        outcome.exit_status = e.get_exit_code() == 0 ? 0 : 2;
        outcome.message = std::string(Model::name) + ": " + e.what() + "\nRun with --help for more information.";
        return false;
    }
    try {
        after(app);
    } catch (const std::invalid_argument& e) {
        outcome.exit_status = 2;
        outcome.message = std::string(Model::name) + ": " + e.what();
        return false;
    }
    return true;
}

/// The run.json "parameters" keys a restart may change (--t-end, the output options, the limits of a run's
/// size and the checkpoint interval); every other one must be the checkpoint's.
inline bool restart_may_change(const std::string& key) {
    for (const char* k : {"t_end", "output_every", "snapshots", "curvature_samples", "vtk_every", "probes", "out",
                          "overwrite", "max_steps", "max_memory_mb", "checkpoint_every"})
        if (key == k) return true;
    return false;
}

/// The option of a run.json "parameters" key ("max_memory_mb" -> "--max-memory"; a model's "support" ->
/// "--support").
inline std::string option_of_key(const std::string& key) {
    for (const auto& e : program_option_table().entries())
        if (e.key == key) return "--" + e.option;
    for (const auto& e : mesh_options::table().entries())
        if (e.key == key) return "--" + e.option;
    std::string option = "--" + key;
    std::replace(option.begin(), option.end(), '_', '-');
    return option;
}

namespace detail {
template <class Model>
nlohmann::json parameters_json(const Model& model, const program_parameters& p) {
    nlohmann::json j = p.to_json();
    model.to_json(j);
    return j;
}

/// The model's default snapshot times up to t_end (for a run that never named --snapshots).
template <class Model>
std::vector<double> default_snapshots(double t_end) {
    Model model;
    program_parameters d;
    model.set_defaults(d);
    d.integrator.t_end = t_end;
    d.drop_default_snapshots_after_end();
    return d.output.snapshots;
}

/// A restart's folders: --out is not the checkpoint's own folder, and the files beside the checkpoint still hold
/// the rows (and VTK frames) it saw, which the restart copies. Throws usage_error naming the file.
inline void check_restart_folders(const std::string& file, const run_checkpoint& checkpoint,
                                  const program_parameters& p) {
    const auto refuse = [&](const std::string& why) { throw usage_error("--restart " + file + ": " + why); };
    namespace fs = std::filesystem;
    std::error_code error;
    const fs::path source = fs::weakly_canonical(fs::absolute(file).parent_path(), error);
    const fs::path target = fs::weakly_canonical(fs::absolute(p.output.out), error);
    if (!error && source == target)
        throw usage_error("--out " + p.output.out + " is the folder of the checkpoint (--restart " + file +
                          "); a restart continues into a new folder");
    const fs::path folder = fs::absolute(file).parent_path();
    try {
        for (const auto& mark : checkpoint.files) (void)output_prefix(folder, mark);
    } catch (const checkpoint_error& e) {
        refuse(e.what());
    }
    if (p.output.vtk_every > 0)
        for (std::size_t k = 0; k < checkpoint.vtk_times.size(); ++k)
            if (!fs::is_regular_file(folder / "vtk" / vtk_frame_name(k), error))
                refuse("its VTK frame " + (folder / "vtk" / vtk_frame_name(k)).string() + " is missing");
}

/// --restart FILE (docs/CHECKPOINT.md): reads and checks the checkpoint, rebuilds the parameters of the run
/// that wrote it from its command lines, then applies `args` (this restart's command line), refusing any
/// option that differs from the checkpoint's except --t-end, the output options and the limits. Throws
/// std::invalid_argument naming the option or the checkpoint and the reason.
template <class Model>
void prepare_restart(Model& model, program_parameters& p, const std::vector<std::string>& args) {
    const std::string file = p.checkpoint.restart;
    std::shared_ptr<run_checkpoint> checkpoint;
    try {
        checkpoint = std::make_shared<run_checkpoint>(read_checkpoint_file(file));
    } catch (const checkpoint_error& e) {
        throw usage_error(std::string("--restart ") + e.what());
    }
    const auto refuse = [&](const std::string& why) { throw usage_error("--restart " + file + ": " + why); };
    if (checkpoint->program != Model::name)
        refuse("a checkpoint of " + checkpoint->program + ", not of " + Model::name);
    if (checkpoint->command_lines.empty()) refuse("inconsistent checkpoint: it has no command line");

    // the parameters of the run that wrote it, from its command lines
    Model original_model;
    program_parameters original;
    original_model.set_defaults(original);
    bool snapshots_given = false;
    for (std::size_t k = 0; k < checkpoint->command_lines.size(); ++k) {
        parse_outcome o;
        const bool parsed = parse_into(original_model, original, checkpoint->command_lines[k], o, [&](CLI::App& app) {
            snapshots_given = snapshots_given || app.count("--snapshots") > 0;
            if (k == 0) apply_presets(original, [&](const char* option) { return app.count(option) > 0; });
        });
        if (!parsed) refuse("its command line (" + std::to_string(k + 1) + ") does not parse: " + o.message);
    }
    if (!snapshots_given) original.output.snapshots = default_snapshots<Model>(original.integrator.t_end);
    nlohmann::json saved;
    try {
        saved = nlohmann::json::parse(checkpoint->parameters_json);
    } catch (const nlohmann::json::exception&) {
        refuse("its parameters are not JSON");
    }
    const nlohmann::json replayed = parameters_json(original_model, original);
    if (!saved.is_object()) refuse("its parameters are not a JSON object");
    for (const auto& [key, value] : replayed.items())
        if (key != "out" && key != "overwrite" && (!saved.contains(key) || saved[key] != value))
            refuse("its parameter " + key + " is " + (saved.contains(key) ? saved[key].dump() : "missing") +
                   ", but its command line gives " + value.dump() + " (written by aancf " + checkpoint->aancf_version +
                   ")");
    if (saved.size() != replayed.size()) refuse("it has parameters this program does not know");

    // this restart's options on top
    model = original_model;
    p = original;
    p.output.out.clear();
    p.output.overwrite = false;
    p.checkpoint.restart.clear();
    const nlohmann::json before = parameters_json(model, p);
    bool snapshots_now = false;
    parse_outcome o;
    if (!parse_into(model, p, args, o, [&](CLI::App& app) { snapshots_now = app.count("--snapshots") > 0; }))
        throw usage_error(o.message);
    const nlohmann::json after = parameters_json(model, p);
    const auto differs = [&](const std::string& key, const nlohmann::json& now, const nlohmann::json& was) {
        throw usage_error(option_of_key(key) + " " + now.dump() + " differs from the checkpoint's " + was.dump() +
                          ": a restart (--restart " + file +
                          ") continues the same run; only --t-end, the output options, --max-steps, "
                          "--max-memory and --checkpoint-every may be given anew");
    };
    // --dim first: it also adds (or drops) the spatial keys (damping_form, ...), which would be named instead
    const auto dim_of = [](const nlohmann::json& j) { return j.contains("dim") ? j["dim"] : nlohmann::json(2); };
    if (dim_of(before) != dim_of(after)) differs("dim", dim_of(after), dim_of(before));
    for (const auto& [key, value] : after.items())
        if (!restart_may_change(key) && (!before.contains(key) || before[key] != value))
            differs(key, value, before.contains(key) ? before[key] : nlohmann::json());
    if (!snapshots_given && !snapshots_now) p.output.snapshots = default_snapshots<Model>(p.integrator.t_end);
    if (p.output.out.empty()) refuse("needs --out DIR, a new folder for the continued run");
    const double t = checkpoint->state.t;
    if (!(p.integrator.t_end > t + 1e-9 * std::max(1.0, t)))
        reject_option("t-end", "after the checkpoint's time " + format_number(t) + " s (--restart " + file + ")",
                      format_number(p.integrator.t_end));
    check_restart_folders(file, *checkpoint, p);
    p.command_lines = checkpoint->command_lines;
    p.command_lines.push_back(args);
    p.restart_from = std::move(checkpoint);
}
}  // namespace detail

/// True for a model that also runs the spatial cable (`static constexpr bool spatial = true;`, --dim 3).
template <class Model, class = void>
struct is_spatial_model : std::false_type {};
template <class Model>
struct is_spatial_model<Model, std::enable_if_t<Model::spatial>> : std::true_type {};

/// Parses `args` (without the program name) into the model's options and `p`, then validates them and
/// the size of the run; writes nothing. The model's set_defaults(p) runs first (program.hpp). With
/// --restart FILE the checkpoint is read and checked here too (detail::prepare_restart).
template <class Model>
parse_outcome parse_and_validate(Model& model, program_parameters& p, const std::vector<std::string>& args) {
    model.set_defaults(p);
    parse_outcome outcome;
    const bool parsed = parse_into(model, p, args, outcome, [&](CLI::App& app) {
        if (app.count("--snapshots") == 0) p.drop_default_snapshots_after_end();
        if (app.count("--restart") == 0) apply_presets(p, [&](const char* option) { return app.count(option) > 0; });
        if (app.count("--time-tolerance") && !(p.integrator.time_tolerance > 0))
            reject_option("time-tolerance", "positive and finite", format_number(p.integrator.time_tolerance));
    });
    if (!parsed) return outcome;
    try {
        if (!p.checkpoint.restart.empty())
            detail::prepare_restart(model, p, args);
        else
            p.command_lines = {args};
        p.validate();
        if (p.cable.dim == 3 && !is_spatial_model<Model>::value)
            reject_option("dim", std::string("2 (") + Model::name + " is a planar program)", "3");
        model.validate(p);
        run_size::check(p);
        run_folder::check_available(p.output.out, p.output.overwrite);
    } catch (const std::invalid_argument& e) {
        outcome.exit_status = 2;
        outcome.message = std::string(Model::name) + ": " + e.what();
        return outcome;
    }
    outcome.proceed = true;
    return outcome;
}

}  // namespace aancf_program
