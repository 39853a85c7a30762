#pragma once
/// @file falling_cable_study.hpp
/// The paper's benchmark (THEORY.md section 5): a cable of 3 m, clamped (or pinned) at x = 0, released
/// horizontally at rest under gravity. One run writes, into its output folder:
///   history.csv    t,elements,tip_x,tip_y,tip_vx,tip_vy,kinetic,strain,gravity,dissipated,total
///   events.csv     t,action,element,x0,x1,length,dq_d0,dq_d1,energy_before,energy_after
///   snapshots.csv  t,node,s,x,y
///   curvature.csv  t,s,curvature
///   shape.csv      t,s,x,y  (the centre line sampled densely at the snapshot times, for drawing it)
///   vtk/cable.pvd, vtk/cable_NNNN.vtp  with --vtk-every DT > 0: the centre line for ParaView every DT
///   run.json       parameters, counters, wall time of the integration alone
/// All values in SI units (m, s, kg, J, rad, 1/m).
#include <nlohmann/json.hpp>

#include <aancf/aancf.hpp>
#include <aancf/adaptivity/adaptive_driver.hpp>
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/io/vtk.hpp>
#include <aancf/linear_solver/chain.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace falling_cable {

/// The benchmark's parameters; defaults are the paper's values and THEORY.md's assumptions.
struct scenario {
    std::string mesh = "uniform";        ///< uniform | adaptive
    int elements = 6;                    ///< elements of the (initial) mesh
    std::string support = "clamped";     ///< clamped | pinned, the condition at x = 0
    double t_end = 3;                    ///< [s]
    double dt = 2.5e-4;                  ///< [s]
    double alpha = -0.1;                 ///< HHT alpha
    double length = 3;                   ///< [m]
    double diameter = 0.01;              ///< [m]
    double youngs_modulus = 2e9;         ///< [Pa]
    double density = 7800;               ///< [kg/m^3]
    double damping = 0.1;                ///< Kelvin-Voigt coefficient C [s]
    double gravity = 9.81;               ///< [m/s^2], along -y
    std::string axial_strain = "green";  ///< green | engineering
    std::string curvature = "geometric"; ///< geometric | material
    int axial_points = 5, bending_points = 3;
    std::string newton = "modified";     ///< full | modified
    // adaptive mesh (the paper's sect. 7-8; THEORY.md section 4)
    std::string merge = "plain";         ///< plain | continuity
    double phi_max = 0.6;                ///< divide when |phi| > phi_max [rad]
    double phi_min = 0.25;               ///< merge when |phi_i + phi_i+1| < phi_min [rad]
    double l_max = 0.9;                  ///< longest merged element [m]
    double delta0 = 1e-4;                ///< continuity merge: bound on |dq_d0| [m]
    double delta1 = 1e-2;                ///< continuity merge: bound on |dq_d1| [-]
    double min_length = 1e-3;            ///< shortest element a divide may make [m]
    int max_elements = 10000;            ///< most elements a divide may make
    int check_every = 1;                 ///< run the refinement policy after every check_every-th step
    double output_every = 0.01;          ///< [s]
    std::vector<double> snapshots = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};  ///< [s]
    int curvature_samples = 16;          ///< curvature samples per element (both ends included)
    double vtk_every = 0;                ///< ParaView frames every vtk_every seconds (0: none) [s]
    std::string out = "out/falling_cable";

    /// Drops default snapshot times after t_end (so a short run keeps the defaults that fit); call it only
    /// when the user did not give --snapshots, whose times validate() checks.
    void drop_default_snapshots_after_end() {
        snapshots.erase(std::remove_if(snapshots.begin(), snapshots.end(), [&](double t) { return t > t_end; }),
                        snapshots.end());
    }

    /// Throws std::invalid_argument naming the option and its value.
    void validate() const {
        auto fail = [](const std::string& option, const std::string& condition, const std::string& value) {
            throw std::invalid_argument("--" + option + " must be " + condition + ", got " + value);
        };
        auto number = [](double v) {
            std::ostringstream s;
            s << std::setprecision(17) << v;
            return s.str();
        };
        auto positive = [&](const char* option, double v) {
            if (!(std::isfinite(v) && v > 0)) fail(option, "positive and finite", number(v));
        };
        if (mesh != "uniform" && mesh != "adaptive") fail("mesh", "uniform or adaptive", mesh);
        if (elements < 1) fail("elements", ">= 1", std::to_string(elements));
        if (support != "clamped" && support != "pinned") fail("support", "clamped or pinned", support);
        positive("t-end", t_end);
        positive("dt", dt);
        if (!(std::isfinite(alpha) && alpha >= -1.0 / 3 && alpha <= 0)) fail("alpha", "in [-1/3, 0]", number(alpha));
        positive("length", length);
        positive("diameter", diameter);
        positive("youngs-modulus", youngs_modulus);
        positive("density", density);
        if (!(std::isfinite(damping) && damping >= 0)) fail("damping", "non-negative and finite", number(damping));
        if (!(std::isfinite(gravity))) fail("gravity", "finite", number(gravity));
        if (axial_strain != "green" && axial_strain != "engineering")
            fail("axial-strain", "green or engineering", axial_strain);
        if (curvature != "geometric" && curvature != "material") fail("curvature", "geometric or material", curvature);
        if (axial_points < 1 || axial_points > 64) fail("axial-points", "in [1, 64]", std::to_string(axial_points));
        if (bending_points < 1 || bending_points > 64)
            fail("bending-points", "in [1, 64]", std::to_string(bending_points));
        if (newton != "full" && newton != "modified") fail("newton", "full or modified", newton);
        if (merge != "plain" && merge != "continuity") fail("merge", "plain or continuity", merge);
        positive("phi-max", phi_max);
        positive("phi-min", phi_min);
        if (!(phi_min < phi_max)) fail("phi-min", "less than --phi-max (" + number(phi_max) + ")", number(phi_min));
        positive("l-max", l_max);
        positive("delta0", delta0);
        positive("delta1", delta1);
        positive("min-length", min_length);
        if (max_elements < 1) fail("max-elements", ">= 1", std::to_string(max_elements));
        if (check_every < 1) fail("check-every", ">= 1", std::to_string(check_every));
        positive("output-every", output_every);
        for (double s : snapshots)
            if (!(std::isfinite(s) && s >= 0 && s <= t_end)) fail("snapshots", "times in [0, t-end]", number(s));
        if (curvature_samples < 2) fail("curvature-samples", ">= 2", std::to_string(curvature_samples));
        if (!(std::isfinite(vtk_every) && vtk_every >= 0)) fail("vtk-every", "non-negative and finite", number(vtk_every));
        if (out.empty()) fail("out", "a folder name", "''");
    }

    nlohmann::json to_json() const {
        return {{"mesh", mesh},           {"elements", elements},
                {"support", support},     {"t_end", t_end},
                {"dt", dt},               {"alpha", alpha},
                {"length", length},       {"diameter", diameter},
                {"youngs_modulus", youngs_modulus},
                {"density", density},     {"damping", damping},
                {"gravity", gravity},     {"axial_strain", axial_strain},
                {"curvature", curvature}, {"axial_points", axial_points},
                {"bending_points", bending_points},
                {"newton", newton},       {"output_every", output_every},
                {"merge", merge},         {"phi_max", phi_max},
                {"phi_min", phi_min},     {"l_max", l_max},
                {"delta0", delta0},       {"delta1", delta1},
                {"min_length", min_length}, {"max_elements", max_elements},
                {"check_every", check_every},
                {"snapshots", snapshots}, {"curvature_samples", curvature_samples},
                {"vtk_every", vtk_every},
                {"out", out}};
    }
};

/// Output times: the output grid k * output_every up to t_end, t_end itself, and the snapshot times.
inline std::vector<double> output_times(const scenario& s) {
    std::vector<double> times;
    const long count = static_cast<long>(std::floor(s.t_end / s.output_every * (1 + 1e-12)));
    for (long k = 0; k <= count; ++k) times.push_back(std::min(s.t_end, static_cast<double>(k) * s.output_every));
    times.push_back(s.t_end);
    times.insert(times.end(), s.snapshots.begin(), s.snapshots.end());
    std::sort(times.begin(), times.end());
    std::vector<double> unique;
    for (double t : times)
        if (unique.empty() || t - unique.back() > 1e-9 * std::max(1.0, s.t_end)) unique.push_back(t);
    return unique;
}

/// Writes a row of numbers with full precision.
inline void write_row(std::ostream& out, std::initializer_list<double> values) {
    bool first = true;
    for (double v : values) {
        if (!first) out << ',';
        out << v;
        first = false;
    }
    out << '\n';
}

/// Result of one run, for programs that call it (bench, tests).
struct run_summary {
    double wall_time = 0;  ///< [s] of the integration alone
    aancf::hht_counters counters;
    double tip_x = 0, tip_y = 0;
    std::size_t final_elements = 0;
};

/// The adaptive driver a scenario asks for (refinement policy plus merge policy).
template <class MergePolicy>
auto make_driver(const scenario& s, MergePolicy merge) {
    aancf::bending_angle_parameters<double> p;
    p.phi_max = s.phi_max;
    p.phi_min = s.phi_min;
    p.l_max = s.l_max;
    p.min_length = s.min_length;
    p.max_elements = static_cast<std::size_t>(s.max_elements);
    p.check_every = static_cast<std::size_t>(s.check_every);
    return aancf::paper_adaptive_driver(p, std::move(merge));
}

/// A hook for uniform meshes: never changes anything, logs nothing.
struct fixed_mesh {
    std::vector<aancf::adaptation_log_entry> none;
    template <class Simulation>
    bool operator()(Simulation&) { return false; }
    const std::vector<aancf::adaptation_log_entry>& events() const { return none; }
};

/// Runs one scenario with the element type and mesh hook chosen by the caller; writes the output files.
template <class Element, class Hook>
run_summary run(const scenario& s, Hook hook) {
    namespace fs = std::filesystem;
    using problem_type = aancf::cable_problem<Element>;
    const auto properties =
        aancf::cable_properties<double>::circular(s.youngs_modulus, s.density, s.diameter, s.damping);
    problem_type cable(aancf::line_mesh<double>(s.length, s.elements), properties,
                       aancf::quadrature_orders{s.axial_points, s.bending_points}, {0.0, -s.gravity});
    const std::size_t root_id = cable.mesh().node_at(0).id;
    const std::size_t tip_id = cable.mesh().node_at(cable.mesh().node_count() - 1).id;
    if (s.support == "clamped")
        cable.add_constraint(aancf::clamped_node<double>(root_id, {0, 0}, {1, 0}));
    else
        cable.add_constraint(aancf::pinned_node<double>(root_id, {0, 0}));

    aancf::hht_options options;
    options.alpha = s.alpha;
    options.update = s.newton == "full" ? aancf::jacobian_update::every_iteration : aancf::jacobian_update::when_slow;
    aancf::hht_index3<aancf::chain_solver> stepper(options);  // the fastest policy (bench/stepper_bench)
    aancf::dynamic_state<double> initial;
    initial.q = cable.straight_configuration({0, 0}, {1, 0});
    initial.q_dot.setZero(initial.q.size());

    fs::create_directories(s.out);
    std::ofstream history(fs::path(s.out) / "history.csv"), events(fs::path(s.out) / "events.csv"),
        snapshots(fs::path(s.out) / "snapshots.csv"), curvature(fs::path(s.out) / "curvature.csv"),
        shape(fs::path(s.out) / "shape.csv");
    for (auto* f : {&history, &events, &snapshots, &curvature, &shape}) {
        if (!*f) throw std::runtime_error("cannot write into folder " + s.out);
        *f << std::setprecision(12);
    }
    history << "t,elements,tip_x,tip_y,tip_vx,tip_vy,kinetic,strain,gravity,dissipated,total\n";
    events << "t,action,element,x0,x1,length,dq_d0,dq_d1,energy_before,energy_after\n";
    snapshots << "t,node,s,x,y\n";
    curvature << "t,s,curvature\n";
    shape << "t,s,x,y\n";

    aancf::simulation sim(cable, stepper, initial);
    std::unique_ptr<aancf::vtk_collection> vtk;
    if (s.vtk_every > 0) vtk = std::make_unique<aancf::vtk_collection>(fs::path(s.out) / "vtk", "cable");
    double next_vtk_time = 0;
    auto record = [&](bool snapshot) {
        const auto& state = sim.state();
        const auto& problem = sim.problem();
        if (vtk && state.t >= next_vtk_time - 1e-9 * std::max(1.0, s.t_end)) {
            vtk->write(state.t, aancf::sample_centre_line(problem, state.q, s.curvature_samples));
            while (next_vtk_time <= state.t + 1e-9 * std::max(1.0, s.t_end)) next_vtk_time += s.vtk_every;
        }
        const std::size_t tip = 4 * *problem.mesh().index_of(tip_id);
        const auto e = sim.energies();
        write_row(history, {state.t, double(problem.mesh().element_count()), state.q(tip), state.q(tip + 1),
                            state.q_dot(tip), state.q_dot(tip + 1), e.kinetic, e.strain, e.gravity, e.dissipated,
                            e.total});
        if (!snapshot) return;
        const auto& mesh = problem.mesh();
        for (std::size_t j = 0; j < mesh.node_count(); ++j)
            write_row(snapshots, {state.t, double(j), mesh.node_at(j).s, state.q(4 * j), state.q(4 * j + 1)});
        for (std::size_t i = 0; i < mesh.element_count(); ++i) {
            const auto& element = problem.element(i);
            const auto qe = state.q.template segment<8>(4 * i);
            for (int k = 0; k < s.curvature_samples; ++k) {
                const double x = element.length() * k / (s.curvature_samples - 1);
                write_row(curvature, {state.t, mesh.element_start(i) + x, element.curvature(qe, x)});
                if (k + 1 < s.curvature_samples || i + 1 == mesh.element_count()) {
                    const auto r = element.position(qe, x);
                    write_row(shape, {state.t, mesh.element_start(i) + x, r(0), r(1)});
                }
            }
        }
    };
    std::size_t events_written = 0;
    auto write_events = [&]() {
        const auto& log = hook.events();
        for (; events_written < log.size(); ++events_written) {
            const auto& e = log[events_written];
            events << e.t << ',' << aancf::to_string(e.action) << ',' << e.element << ',' << e.x0 << ',' << e.x1 << ','
                   << e.length << ',' << e.dq_d0 << ',' << e.dq_d1 << ',' << e.energy_before << ',' << e.energy_after
                   << '\n';
        }
        events.flush();
        history.flush();
    };
    auto is_snapshot = [&](double t) {
        return std::any_of(s.snapshots.begin(), s.snapshots.end(),
                           [&](double ts) { return std::abs(ts - t) <= 1e-9 * std::max(1.0, s.t_end); });
    };

    nlohmann::json report = {{"program", "falling_cable"}, {"aancf_version", aancf::version_string},
                             {"parameters", s.to_json()}};
    run_summary summary;
    const auto times = output_times(s);
    double integration_time = 0;
    try {
        record(is_snapshot(0));
        for (std::size_t k = 1; k < times.size(); ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            sim.run_to(times[k], s.dt, hook);
            integration_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            write_events();
            record(is_snapshot(times[k]));
        }
        report["status"] = "completed";
    } catch (const std::exception& error) {
        write_events();
        report["status"] = "failed";
        report["error"] = error.what();
    }
    const auto& c = sim.stepper().counters();
    summary.wall_time = integration_time;
    summary.counters = c;
    const std::size_t tip = 4 * *sim.problem().mesh().index_of(tip_id);
    summary.tip_x = sim.state().q(tip);
    summary.tip_y = sim.state().q(tip + 1);
    summary.final_elements = sim.problem().mesh().element_count();
    report["final_time"] = sim.state().t;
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
    report["wall_time_integration_s"] = integration_time;
    report["microseconds_per_step"] = c.steps ? 1e6 * integration_time / double(c.steps) : 0.0;
    std::ofstream(fs::path(s.out) / "run.json") << report.dump(2) << '\n';
    if (report["status"] != "completed")
        throw std::runtime_error(report["error"].get<std::string>() + " (partial output kept in " + s.out + ")");
    return summary;
}

/// Dispatches on the mesh kind and merge policy named in the scenario.
template <class Element>
run_summary run_with_element(const scenario& s) {
    if (s.mesh == "uniform") return run<Element>(s, fixed_mesh{});
    if (s.merge == "plain") return run<Element>(s, make_driver(s, aancf::plain_merge{}));
    return run<Element>(s, make_driver(s, aancf::continuity_merge<double>(s.delta0, s.delta1)));
}

/// Dispatches on the strain policies named in the scenario.
inline run_summary run_scenario(const scenario& s) {
    s.validate();
    using namespace aancf;
    if (s.axial_strain == "green" && s.curvature == "geometric")
        return run_with_element<ancf_cable_element<double, green_lagrange_strain, geometric_curvature>>(s);
    if (s.axial_strain == "green")
        return run_with_element<ancf_cable_element<double, green_lagrange_strain, material_curvature>>(s);
    if (s.curvature == "geometric")
        return run_with_element<ancf_cable_element<double, engineering_strain, geometric_curvature>>(s);
    return run_with_element<ancf_cable_element<double, engineering_strain, material_curvature>>(s);
}

}  // namespace falling_cable
