/// environment_cost: what the loads of water and seabed cost per time step (docs/RESULTS.md, "The cost of water
/// and seabed").
///
///     environment_cost [window=10] [repeats=7] [elements=0] [full_run=1]
///
/// The mooring line of examples/scenarios/mooring_line.toml (read with aancf::scenarios::read_scenario_file, made
/// into the problem with make_problem) on the same mesh (the scenario's 40 elements, or `elements` if positive)
/// and the same dt (0.01 s), started from its static equilibrium with water and seabed and stepped for `window`
/// seconds of the fairlead's surge (the first period of x_F(t) = 800 + 5 (1 - cos(2 pi t / 10)) m, which moves the
/// touchdown point), in three variants:
///   water and seabed    the scenario: buoyancy, Morison drag, added mass, seabed contact;
///   water, no seabed    the same without [seabed] (the laid part sinks through where the bed was);
///   neither (vacuum)    without [water] and [seabed]: gravity and the supports only (the cable falls).
/// Each variant runs with the programs' solver (the chain, as aancf-run steps) and with CHOLMOD (simplicial Schur),
/// the scenario's HHT options (alpha, modified Newton). The 6 runs are interleaved and repeated (after one
/// warm-up round that is not counted), each round in a rotated order, so that machine noise hits all alike. Prints
/// per run microseconds per step and per Newton iteration (median, min-max over the repeats), Newton iterations,
/// factorisations and force evaluations per step, and the ratios of the variants' medians to vacuum's with the
/// spread of the per-round ratios (each round's runs are adjacent in time). The bound checked is 1.5x per step.
///
/// The vacuum cable falls, a motion other than the moored line's, and Newton converges in another number of
/// iterations per step (3.1 against 2.7 on 40 elements): the per-step ratio mixes what the loads cost with how
/// hard the motion is for Newton. The per-iteration ratio divides that out and is the fairer one: each iteration
/// evaluates every load's force (and M(q) q_dd with the added mass), and its tangent when the iteration matrix is
/// refactorised. It keeps one difference the loads make: the contact's refactorisations per iteration.
///
/// Then where an iteration's time goes: one forces(), one forces_and_iteration_matrix() and one M(q) v of the
/// cable alone and with each load alone, all at the same state (the full scenario's at the end of the window).
///
/// Timed: the steps alone, the first one excluded (it sizes every buffer), with hht_index3::advance; not timed:
/// reading the scenario, making the problem, the static equilibrium, initialize(). Left out: the simulation's
/// energy bookkeeping per step (the loads' dissipated power; the whole runs below include it), writing outputs
/// (history.csv, sensors, envelope at every output time, as aancf-run does), adaptivity (the mesh is fixed).
///
/// Then, if full_run is 1, once per mesh (the window's, and 2 and 4 times as many elements): the whole scenario as
/// aancf-run runs it (static start, then the 60 s surge with the chain solver and the scenario's options, through
/// aancf::simulation::run_to), its static and integration wall times, steps, Newton iterations, and the largest
/// fairlead tension over the run against the finest mesh's (the outputs excluded).
#include <aancf/analysis/static_solver.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/linear_solver/chain.hpp>
#include <aancf/linear_solver/cholmod.hpp>
#include <aancf/loads/added_mass.hpp>
#include <aancf/scenario/read_scenario.hpp>
#include <aancf/scenario/scenario_problem.hpp>

#include "bench_timing.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#ifndef AANCF_SOURCE_DIR
#define AANCF_SOURCE_DIR "."
#endif

namespace {

using aancf_bench::largest;
using aancf_bench::median;
using aancf_bench::microseconds_per_call;
using aancf_bench::smallest;

using element_type = aancf::ancf_cable_element<double>;
using problem_type = aancf::cable_problem<element_type>;
using clock_type = std::chrono::steady_clock;

/// The scenario's cable with all its loads (make_problem: buoyancy, drag, added mass, the seabed's contact).
problem_type make_cable(const aancf::scenarios::scenario& s) { return aancf::scenarios::make_problem<element_type>(s); }

/// The stepper's options as aancf-run makes them from the scenario (examples/common/run_loop_impl.hpp).
aancf::hht_options scenario_options(const aancf::scenarios::scenario& s) {
    aancf::hht_options options;
    options.alpha = s.analysis.alpha;
    options.update =
        s.analysis.newton == "full" ? aancf::jacobian_update::every_iteration : aancf::jacobian_update::when_slow;
    return options;
}

struct measurement {
    double seconds = 0;
    aancf::hht_counters counters;  ///< of the timed steps (the first step's subtracted; rejected: all)
    double middle_y = 0;           ///< the height of the mesh's middle node at the end [m]
    Eigen::VectorXd q, q_dot;      ///< the state at the end
};

/// `window` seconds of steps of s.analysis.dt from the static equilibrium q_static (at rest).
template <class Solver>
measurement run_window(const aancf::scenarios::scenario& s, const Eigen::VectorXd& q_static, double window) {
    problem_type cable = make_cable(s);
    aancf::hht_index3<Solver> stepper(scenario_options(s));
    aancf::dynamic_state<double> state;
    state.q = q_static;
    state.q_dot.setZero(q_static.size());
    stepper.initialize(cable, state);
    const double dt = s.analysis.dt;
    const int steps = static_cast<int>(window / dt + 0.5);
    stepper.advance(cable, state, dt);  // sizes every buffer: not timed
    const aancf::hht_counters first = stepper.counters();
    const auto start = clock_type::now();
    for (int k = 2; k <= steps; ++k) stepper.advance(cable, state, k * dt - state.t);
    measurement m;
    m.seconds = std::chrono::duration<double>(clock_type::now() - start).count();
    m.counters = stepper.counters();
    m.counters.steps -= first.steps;
    m.counters.newton_iterations -= first.newton_iterations;
    m.counters.factorizations -= first.factorizations;
    m.counters.force_evaluations -= first.force_evaluations;
    m.middle_y = state.q(4 * Eigen::Index(cable.mesh().node_count() / 2) + 1);
    m.q = state.q;
    m.q_dot = state.q_dot;
    return m;
}

struct variant {
    std::string name, solver;
    std::function<measurement()> run;
    std::vector<double> per_step{}, per_iteration{};  ///< [us], one per round
    measurement last{};
};

/// Where the time of an iteration goes: the cable alone and with each load of the scenario alone, at the state
/// (q, q_dot) that the full scenario reaches at the end of the window (on the bed, moving): one forces(), one
/// forces_and_iteration_matrix() (the full pattern, symmetric parts: what a Cholesky solver gets) and, with the
/// added mass, one mass_times(q, v) (which the stepper calls for the residual's M(q) q_dd).
void cost_per_load(const aancf::scenarios::scenario& full, const aancf::scenarios::scenario& vacuum,
                   const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) {
    const auto& c = full.cable;
    const aancf::water<double, 2> fluid = aancf::scenarios::scenario_water<2>(full);
    const aancf::seabed<double, 2> bed = aancf::scenarios::scenario_seabed<2>(full);
    std::vector<std::pair<std::string, problem_type>> problems;
    problems.emplace_back("cable alone (gravity, supports)", make_cable(vacuum));
    problems.emplace_back("+ buoyancy", make_cable(vacuum));
    problems.back().second.add_line_load(aancf::buoyancy<double, 2>(fluid, c.diameter_hydro));
    problems.emplace_back("+ Morison drag", make_cable(vacuum));
    problems.back().second.add_line_load(
        aancf::morison_drag<double, 2>(fluid, c.diameter_hydro, c.drag_normal, c.drag_axial));
    problems.emplace_back("+ added mass", make_cable(vacuum));
    problems.back().second.add_line_load(
        aancf::added_mass<double, 2>(fluid, c.diameter_hydro, c.added_mass_normal, c.added_mass_axial));
    problems.emplace_back("+ seabed (spring, resistance)", make_cable(vacuum));
    aancf::add_seabed_contact(problems.back().second, bed, c.diameter_hydro);
    problems.emplace_back("the scenario (all of them)", make_cable(full));

    const std::size_t elements = problems.front().second.mesh().element_count();
    std::printf(
        "\nwhere an iteration's time goes, %zu elements, at the full scenario's state at the end of the window "
        "[us per call] (the load's own: minus the cable alone's)\n",
        elements);
    std::printf("%-32s %10s %8s %12s %8s %12s\n", "problem", "forces", "own", "forces+A", "own", "M(q) v");
    double base_forces = 0, base_matrix = 0;
    for (std::size_t k = 0; k < problems.size(); ++k) {
        const problem_type& cable = problems[k].second;
        Eigen::VectorXd Q(cable.dofs()), Mv(cable.dofs());
        auto A = cable.iteration_matrix_pattern();
        const double forces = microseconds_per_call([&] { cable.forces(0.0, q, q_dot, Q); });
        const double matrix =
            microseconds_per_call([&] { cable.forces_and_iteration_matrix(0.0, q, q_dot, 1e4, 1e2, 1.0, true, Q, A); });
        if (k == 0) {
            base_forces = forces;
            base_matrix = matrix;
        }
        std::printf("%-32s %10.2f %8.2f %12.2f %8.2f", problems[k].first.c_str(), forces, forces - base_forces, matrix,
                    matrix - base_matrix);
        if (cable.has_configuration_mass())
            std::printf(" %12.2f\n", microseconds_per_call([&] { cable.mass_times(q, q_dot, Mv); }));
        else
            std::printf(" %12s\n", "-");
    }
}

/// The whole scenario once on `elements` uniform elements, as aancf-run runs it without its outputs: the static
/// start (on a copy, as aancf-run), then t_end in steps of dt with the chain solver through simulation::run_to
/// (which keeps the energy balance's dissipation each step). The largest fairlead tension over the steps is the
/// elastic axial force EA eps at s = L (the Kelvin-Voigt part left out).
struct whole_run {
    std::size_t elements = 0;
    double static_seconds = 0, seconds = 0, largest_fairlead_tension = 0;
    aancf::hht_counters counters;
};
whole_run run_whole(aancf::scenarios::scenario s, int elements) {
    s.cable.elements = elements;
    s.cable.nodes.clear();
    problem_type cable = make_cable(s), copy = cable;
    auto t0 = clock_type::now();
    aancf::static_solver<> statics(s.analysis.statics);
    const aancf::static_result equilibrium = statics.solve(copy, aancf::scenarios::initial_configuration(s, copy));
    whole_run w;
    w.static_seconds = std::chrono::duration<double>(clock_type::now() - t0).count();
    aancf::hht_index3<aancf::chain_solver> stepper(scenario_options(s));
    aancf::dynamic_state<double> initial;
    initial.q = equilibrium.q;
    initial.q_dot = aancf::scenarios::initial_velocity(s, cable);
    const double length = s.cable.length;
    t0 = clock_type::now();
    aancf::simulation sim(cable, stepper, initial);
    sim.run_to(s.analysis.t_end, s.analysis.dt, [&](auto& simulation) {
        w.largest_fairlead_tension =
            std::max(w.largest_fairlead_tension, cable.axial_force(simulation.state().q, length));
        return false;
    });
    w.seconds = std::chrono::duration<double>(clock_type::now() - t0).count();
    w.elements = cable.mesh().element_count();
    w.counters = stepper.counters();
    return w;
}

/// The whole scenario on its mesh and on 2 and 4 times as many elements: wall time, steps, and how far the
/// largest fairlead tension is from the finest mesh's.
void whole_runs(const aancf::scenarios::scenario& s, int elements) {
    std::vector<whole_run> runs;
    for (int factor : {1, 2, 4}) runs.push_back(run_whole(s, factor * elements));
    std::printf(
        "\nthe whole scenario once per mesh (static start, then %g s of dt = %g s, chain solver, simulation"
        "::run_to, no outputs):\n",
        s.analysis.t_end, s.analysis.dt);
    std::printf("%9s %11s %16s %7s %9s %10s %11s %10s %22s %12s\n", "elements", "static [s]", "integration [s]",
                "steps", "rejected", "Newton/st", "factor./st", "us/step", "max fairlead T [N]", "vs finest");
    const double finest = runs.back().largest_fairlead_tension;
    for (const auto& w : runs) {
        const double steps = double(w.counters.steps);
        std::printf("%9zu %11.3f %16.2f %7zu %9zu %10.2f %11.3f %10.1f %22.1f %12.2e\n", w.elements, w.static_seconds,
                    w.seconds, w.counters.steps, w.counters.rejected_steps,
                    double(w.counters.newton_iterations) / steps, double(w.counters.factorizations) / steps,
                    1e6 * w.seconds / steps, w.largest_fairlead_tension,
                    (w.largest_fairlead_tension - finest) / finest);
    }
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const double window = argc > 1 ? std::atof(argv[1]) : 10.0;
        const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 7;
        const int elements = argc > 3 ? std::atoi(argv[3]) : 0;
        const bool whole = argc > 4 ? std::atoi(argv[4]) != 0 : true;
        const std::string file = std::string(AANCF_SOURCE_DIR) + "/examples/scenarios/mooring_line.toml";
        aancf::scenarios::scenario full = aancf::scenarios::read_scenario_file(file);
        if (!(window >= 2 * full.analysis.dt && window <= full.analysis.t_end)) {
            std::fprintf(stderr, "environment_cost: window must be in [2 dt, t_end] = [%g, %g] s, got %s\n",
                         2 * full.analysis.dt, full.analysis.t_end, argv[1]);
            return 2;
        }
        if (elements > 0) {
            full.cable.elements = elements;
            full.cable.nodes.clear();
        }
        aancf::scenarios::scenario no_seabed = full, vacuum = full;
        no_seabed.seabed.given = false;
        vacuum.water.given = vacuum.seabed.given = false;

        // the same start for every variant: the static equilibrium of the full scenario
        problem_type cable = make_cable(full);
        const Eigen::VectorXd q_static = aancf::static_solver<>(full.analysis.statics)
                                             .solve(cable, aancf::scenarios::initial_configuration(full, cable))
                                             .q;
        const std::size_t element_count = cable.mesh().element_count();
        std::printf(
            "environment_cost: %s, %zu elements, dt = %g s, %g s of the surge from the static equilibrium "
            "(%d steps, the first not timed), median of %d interleaved rounds\n",
            file.c_str(), element_count, full.analysis.dt, window, static_cast<int>(window / full.analysis.dt + 0.5),
            repeats);
        std::printf("loads of the full scenario: %zu line loads (configuration-dependent mass: %s)\n\n",
                    cable.line_loads().size(), cable.has_configuration_mass() ? "yes" : "no");

        const std::vector<std::pair<std::string, const aancf::scenarios::scenario*>> environments{
            {"water and seabed", &full}, {"water, no seabed", &no_seabed}, {"neither (vacuum)", &vacuum}};
        std::vector<variant> variants;
        for (const auto& [name, s] : environments) {
            variants.push_back(
                {name, "chain", [&, s = s] { return run_window<aancf::chain_solver>(*s, q_static, window); }});
            variants.push_back({name, "CHOLMOD",
                                [&, s = s] { return run_window<aancf::cholmod_schur_solver>(*s, q_static, window); }});
        }
        for (auto& v : variants) v.last = v.run();  // warm-up round, not counted
        for (int r = 0; r < repeats; ++r)
            for (std::size_t k = 0; k < variants.size(); ++k) {
                variant& v = variants[(k + std::size_t(r)) % variants.size()];  // a rotated order each round
                v.last = v.run();
                const double steps = double(v.last.counters.steps);
                v.per_step.push_back(1e6 * v.last.seconds / steps);
                v.per_iteration.push_back(1e6 * v.last.seconds / double(v.last.counters.newton_iterations));
            }

        std::printf("%-18s %-8s %22s %22s %8s %9s %8s %9s %13s\n", "variant", "solver", "us/step (min-max)",
                    "us/Newton (min-max)", "Newton/st", "factor./st", "forces/st", "rejected", "y_middle [m]");
        for (const auto& v : variants) {
            const auto& c = v.last.counters;
            const double steps = double(c.steps);
            std::printf("%-18s %-8s %8.1f (%5.1f-%5.1f) %8.1f (%5.1f-%5.1f) %8.2f %9.3f %8.2f %9zu %13.2f\n",
                        v.name.c_str(), v.solver.c_str(), median(v.per_step), smallest(v.per_step), largest(v.per_step),
                        median(v.per_iteration), smallest(v.per_iteration), largest(v.per_iteration),
                        double(c.newton_iterations) / steps, double(c.factorizations) / steps,
                        double(c.force_evaluations) / steps, c.rejected_steps, v.last.middle_y);
        }

        // ratios to vacuum with the same solver: of the medians, and the spread of the rounds' ratios
        const double bound = 1.5;
        bool within = true;
        std::printf("\nratio to vacuum, same solver: ratio of the medians (min-max of the %d rounds' ratios)\n",
                    repeats);
        std::printf("%-18s %-8s %24s %24s\n", "variant", "solver", "per step", "per Newton iteration");
        for (std::size_t k = 0; k + 2 < variants.size(); ++k) {
            const variant &v = variants[k], &base = variants[variants.size() - 2 + k % 2];
            std::vector<double> step_ratios, iteration_ratios;
            for (int r = 0; r < repeats; ++r) {
                step_ratios.push_back(v.per_step[r] / base.per_step[r]);
                iteration_ratios.push_back(v.per_iteration[r] / base.per_iteration[r]);
            }
            const double per_step = median(v.per_step) / median(base.per_step);
            const double per_iteration = median(v.per_iteration) / median(base.per_iteration);
            if (k < 2) within = within && per_step <= bound;
            std::printf("%-18s %-8s %8.2f (%5.2f-%5.2f) %12.2f (%5.2f-%5.2f)\n", v.name.c_str(), v.solver.c_str(),
                        per_step, smallest(step_ratios), largest(step_ratios), per_iteration,
                        smallest(iteration_ratios), largest(iteration_ratios));
        }
        std::printf("bound: water and seabed at most %.1fx vacuum per step (both solvers): %s\n", bound,
                    within ? "met" : "NOT met");
        cost_per_load(full, vacuum, variants[0].last.q, variants[0].last.q_dot);
        if (whole) whole_runs(full, int(element_count));
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "environment_cost: %s\n", error.what());
        return 2;
    }
}
