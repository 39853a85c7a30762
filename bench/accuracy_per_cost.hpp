#pragma once
/// @file accuracy_per_cost.hpp
/// The runner of bench/accuracy_per_cost: one run of the falling cable or the taut-cable pulse on a uniform,
/// graded or adaptive mesh, with the positions of material points at every output time, the time-averaged
/// element count and the wall time of the integration alone.
#include <aancf/aancf.hpp>

#include "falling_cable_model.hpp"
#include "run_loop.hpp"
#include "taut_pulse_model.hpp"
#include <aancf/adaptivity/any_policy.hpp>
#include <aancf/linear_solver/chain.hpp>
#include <aancf/linear_solver/cholmod.hpp>

#include <chrono>
#include <optional>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace accuracy {

using vector2 = Eigen::Vector2d;
/// The models' default elements: the falling cable's (Green-Lagrange strain, geometric curvature) and the
/// pulse's (engineering strain, taut_pulse_model.hpp).
using falling_element = aancf_program::element_green_geometric;
using pulse_element = aancf_program::element_engineering_geometric;

enum class model_kind { falling_cable, taut_pulse };

/// A benchmark case: the example program's model with its defaults (examples/falling_cable,
/// examples/taut_pulse: one owner of each model), the probes whose positions measure the error, and the
/// interval at which they are sampled.
struct model_parameters {
    model_kind kind = model_kind::falling_cable;
    aancf_program::program_parameters program;  ///< the model's defaults; dt, t_end and the cable from here
    std::vector<double> probes;                 ///< material coordinates whose positions are recorded [m]
    double output_every = 0.01;                 ///< [s]
    bool keep_meshes = false;                   ///< record the node coordinates at every output time

    double dt() const { return program.integrator.dt; }
    double t_end() const { return program.integrator.t_end; }
    double length() const { return program.cable.length; }

    static model_parameters falling_cable() {
        model_parameters m;
        falling_cable_model{}.set_defaults(m.program);
        m.probes = {m.program.cable.length};  // the tip
        return m;
    }
    static model_parameters taut_pulse() {
        model_parameters m;
        m.kind = model_kind::taut_pulse;
        taut_pulse_model{}.set_defaults(m.program);
        m.probes = m.program.output.probes;
        m.output_every = 5e-4;
        return m;
    }
};

/// The mesh and the adaptivity of one run.
struct run_configuration {
    std::string mesh = "uniform";  ///< uniform | graded | adaptive
    int elements = 6;
    double grading = 1;                              ///< graded: ratio of consecutive element lengths away from s = 0
    std::string estimator = "bending-angle";         ///< bending-angle | curvature-jump | recovery
    std::string marker = "threshold";                ///< threshold | tolerance | fraction
    double divide_above = 0.6, merge_below = 0.25;   ///< threshold marker (the paper's phi_max, phi_min)
    double tolerance = 1e-3;                         ///< tolerance and fraction markers
    double coarsening_margin = 4;                    ///< tolerance marker
    double fraction = 0.5, coarsen_fraction = 0.01;  ///< fraction marker
    double look_ahead = 0;                           ///< [s]
    double switch_time = -1;
    int switch_kind = 0;
    std::string norm = "displacement";
    int initial_passes = 0;
    /// mesh "adaptive" with a preset: aancf::recommended_adaptivity (its dt is the run's), not the fields above
    std::optional<aancf::recommended_adaptivity> preset;  ///< adapt_initial_mesh passes before the first step
    std::string merge = "plain";                          ///< plain | continuity
    double dt = 0;              ///< [s] the step (0: the model's); with time_tolerance the first step
    double time_tolerance = 0;  ///< > 0: the error-controlled step (step_control.hpp) [m/s], as the programs
    double delta0 = 1e-4, delta1 = 1e-2;
    aancf::adaptation_rules rules = paper_rules();

    static aancf::adaptation_rules paper_rules() {
        aancf::adaptation_rules r;
        r.l_max = 0.9;
        return r;
    }
};

struct run_result {
    std::vector<double> times;                    ///< output times [s]
    std::vector<std::vector<vector2>> positions;  ///< positions[k][p]: probe p at times[k] [m]
    std::vector<std::size_t> elements_at;         ///< element count at times[k]
    std::vector<std::vector<double>> nodes_at;    ///< node coordinates at times[k] (with keep_meshes)
    double average_elements = 0;                  ///< time average of the element count
    std::size_t max_elements = 0, final_elements = 0;
    double wall_time = 0;   ///< integration alone [s]
    double check_time = 0;  ///< of which in adaptivity checks [s]
    std::size_t steps = 0, rejected_steps = 0, mesh_changes = 0, checks = 0;
    std::size_t newton_iterations = 0, factorizations = 0, force_evaluations = 0;
    double min_element = 0;                 ///< shortest element ever [m]
    std::size_t controller_rejections = 0;  ///< with time_tolerance: steps the controller rejected
};

/// The position of material point s on the current mesh.
template <class Problem>
vector2 position_at(const Problem& problem, const Eigen::VectorXd& q, double s) {
    const std::size_t i = problem.mesh().element_containing(s);
    return problem.element(i).position(q.segment<8>(4 * static_cast<Eigen::Index>(i)),
                                       s - problem.mesh().element_start(i));
}

/// A hook that keeps the mesh and integrates the element count over time.
/// The hook of a fixed mesh; for a study of when the error is made it can change the mesh once, at
/// switch_time, dividing every element (switch_kind +1) or merging pairs (-1).
struct fixed_mesh_hook {
    double switch_time = -1;  ///< >= 0: at this time divide (+1) or merge (-1) every element once
    int switch_kind = 0;
    template <class Simulation>
    bool operator()(Simulation& sim) {
        if (switch_time >= 0 && sim.state().t >= switch_time - 1e-12) {
            switch_time = -1;
            aancf::adaptation_marks marks;
            const std::size_t n = sim.problem().mesh().element_count();
            for (std::size_t i = 0; i < n; ++i)
                if (switch_kind > 0)
                    marks.divide.push_back(i);
                else if (i % 2 == 0 && i + 1 < n)
                    marks.merge.push_back(i);
            auto& st = sim.mutable_state();
            aancf::apply_marks(sim.problem(), st.q, st.q_dot, st.q_ddot, marks);
            return true;
        }
        return false;
    }
};

inline aancf::estimate_norm norm_named(const std::string& name) {
    if (name == "energy") return aancf::estimate_norm::energy;
    if (name == "slope") return aancf::estimate_norm::slope;
    if (name == "displacement") return aancf::estimate_norm::displacement;
    throw std::invalid_argument("unknown norm " + name);
}

template <class Problem>
aancf::any_estimator<Problem> make_estimator(const run_configuration& c) {
    if (c.estimator == "bending-angle") return aancf::look_ahead(aancf::bending_angle_estimator{}, c.look_ahead);
    if (c.estimator == "curvature-jump")
        return aancf::look_ahead(aancf::curvature_jump_estimator{norm_named(c.norm)}, c.look_ahead);
    if (c.estimator == "recovery")
        return aancf::look_ahead(aancf::recovery_estimator{norm_named(c.norm)}, c.look_ahead);
    throw std::invalid_argument("unknown estimator " + c.estimator);
}

template <class Problem>
aancf::any_marker<Problem> make_marker(const run_configuration& c) {
    if (c.marker == "threshold") return aancf::threshold_marker(c.divide_above, c.merge_below);
    if (c.marker == "tolerance") return aancf::tolerance_marker(c.tolerance, c.coarsening_margin);
    if (c.marker == "fraction") return aancf::fraction_marker(c.fraction, c.coarsen_fraction, c.tolerance);
    throw std::invalid_argument("unknown marker " + c.marker);
}

inline aancf::any_merge_rule make_merge_rule(const run_configuration& c) {
    if (c.merge == "plain") return aancf::plain_merge{};
    if (c.merge == "continuity") return aancf::continuity_merge<double>(c.delta0, c.delta1);
    throw std::invalid_argument("unknown merge rule " + c.merge);
}

/// One run with the given element type and the chain solver `Solver` (the programs' choice, run_with below).
template <class Element, class Solver>
run_result run_with_solver(const model_parameters& m, const run_configuration& c, aancf_program::program_parameters p,
                           aancf::cable_problem<Element> cable) {
    using problem_type = aancf::cable_problem<Element>;
    const aancf::dynamic_state<double> initial = m.kind == model_kind::falling_cable
                                                     ? falling_cable_model{}.initial_state(cable, p)
                                                     : taut_pulse_model{}.initial_state(cable, p);

    aancf::hht_options options;
    aancf::hht_index3<Solver> stepper(options);
    aancf::simulation sim(cable, stepper, initial);
    const double dt = c.dt > 0 ? c.dt : m.dt();
    if (c.time_tolerance > 0) {
        p.integrator.time_tolerance = c.time_tolerance;
        sim.set_step_control(p.integrator.step_control(), dt);  // the programs' controller (program_options.hpp)
    }

    run_result out;
    double element_time = 0, last_t = 0;
    out.min_element = 1e300;
    auto observe_mesh = [&](const auto& s) {
        const auto& mesh = s.problem().mesh();
        element_time += double(mesh.element_count()) * (s.state().t - last_t);
        last_t = s.state().t;
        out.max_elements = std::max(out.max_elements, mesh.element_count());
        for (std::size_t i = 0; i < mesh.element_count(); ++i)
            out.min_element = std::min(out.min_element, mesh.element_length(i));
    };
    auto record = [&]() {
        out.times.push_back(sim.state().t);
        std::vector<vector2> p;
        for (double s : m.probes) p.push_back(position_at(sim.problem(), sim.state().q, s));
        out.positions.push_back(p);
        out.elements_at.push_back(sim.problem().mesh().element_count());
        if (m.keep_meshes) {
            std::vector<double> nodes;
            for (const auto& node : sim.problem().mesh().nodes()) nodes.push_back(node.s);
            out.nodes_at.push_back(nodes);
        }
    };
    const long outputs = std::lround(m.t_end() / m.output_every);
    auto integrate = [&](auto& hook) {
        auto counting = [&](auto& s) {
            const bool changed = hook(s);
            observe_mesh(s);
            return changed;
        };
        record();
        for (long k = 1; k <= outputs; ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            sim.run_to(std::min(m.t_end(), double(k) * m.output_every), dt, counting);
            out.wall_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            record();
        }
    };
    auto adaptive_run = [&](auto& driver, int initial_passes) {
        if (initial_passes > 0) aancf::adapt_initial_mesh(driver, sim, initial_passes);
        integrate(driver);
        out.mesh_changes = driver.events().size();
        out.checks = driver.state().checks;
        out.check_time = driver.check_seconds();
    };
    if (c.mesh == "adaptive" && c.preset) {
        auto preset = *c.preset;
        preset.dt = dt;
        if (c.time_tolerance > 0) preset.check_interval = double(preset.check_every_steps) * dt;
        auto driver = preset.driver();
        adaptive_run(driver, preset.initial_passes);
    } else if (c.mesh == "adaptive") {
        aancf::adaptive_driver driver(make_estimator<problem_type>(c), make_marker<problem_type>(c), make_merge_rule(c),
                                      c.rules);
        adaptive_run(driver, c.initial_passes);
    } else {
        fixed_mesh_hook hook;
        hook.switch_time = c.switch_time;
        hook.switch_kind = c.switch_kind;
        integrate(hook);
    }
    out.average_elements = element_time / m.t_end();
    out.final_elements = sim.problem().mesh().element_count();
    out.steps = stepper.counters().steps;
    out.rejected_steps = stepper.counters().rejected_steps;
    out.newton_iterations = stepper.counters().newton_iterations;
    out.factorizations = stepper.counters().factorizations;
    out.force_evaluations = stepper.counters().force_evaluations;
    if (sim.step_controlled())
        out.controller_rejections =
            sim.step_control().counters().rejected_error + sim.step_control().counters().rejected_newton;
    return out;
}

/// One run with the given element type, with the chain solver the programs choose (needs_nonsymmetric_solver).
template <class Element>
run_result run_with(const model_parameters& m, const run_configuration& c) {
    aancf_program::program_parameters p = m.program;
    p.mesh.elements = c.elements;
    p.mesh.grading = c.mesh == "graded" ? c.grading : 1.0;
    aancf::cable_problem<Element> cable = m.kind == model_kind::falling_cable
                                              ? falling_cable_model{}.make_problem<Element>(p)
                                              : taut_pulse_model{}.make_problem<Element>(p);
    if (aancf_program::needs_nonsymmetric_solver(cable, c.time_tolerance > 0))
        return run_with_solver<Element, aancf::chain_lu_solver>(m, c, std::move(p), std::move(cable));
    return run_with_solver<Element, aancf::chain_solver>(m, c, std::move(p), std::move(cable));
}

/// One run of the model's case.
inline run_result run(const model_parameters& m, const run_configuration& c) {
    return m.kind == model_kind::falling_cable ? run_with<falling_element>(m, c) : run_with<pulse_element>(m, c);
}

/// max over the output times and probes of the distance to the reference [m].
inline double max_distance(const run_result& run, const run_result& reference) {
    if (run.positions.size() != reference.positions.size())
        throw std::invalid_argument("max_distance: the runs have different output times");
    double worst = 0;
    for (std::size_t k = 0; k < run.positions.size(); ++k)
        for (std::size_t p = 0; p < run.positions[k].size(); ++p)
            worst = std::max(worst, (run.positions[k][p] - reference.positions[k][p]).norm());
    return worst;
}

}  // namespace accuracy
