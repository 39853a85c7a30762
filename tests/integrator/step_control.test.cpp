// Tests of the error-controlled HHT step (include/aancf/integrator/step_control.hpp, THEORY.md section 3.7) on the
// paper's falling cable: the global error falls with the tolerance at second order in the number of steps and stays
// below it; output times are met exactly; the step shrinks at a fast event and grows away from it; steps far beyond
// the stiff axial period stay stable; a checkpointed run continues bit for bit; bad options and a step that would
// fall below dt_min are refused with their names. The references are fixed-step runs on the same mesh with a step
// 20-100 times smaller, whose own time error is below 1 % of the errors measured. About 10 s at -O2.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "aancf/adaptivity/policy_state.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/integrator/simulation.hpp"
#include "aancf/integrator/step_control.hpp"
#include "aancf/linear_solver/chain.hpp"
#include "benchmark_cable.hpp"

// (a namespace of its own: test_integrator compiles its files as one unit, CMake UNITY_BUILD)
namespace step_control_test {

namespace {

using vec2 = Eigen::Vector2d;
using problem_type = aancf::cable_problem<>;
using state_type = aancf::dynamic_state<double>;
using stepper_type = aancf::hht_index3<aancf::block_chain_solver<4, false>>;  // as the programs step (run_loop.hpp)
using simulation_type = aancf::simulation<problem_type, stepper_type>;

// The paper's cable, clamped, released at rest (benchmark_cable.hpp).
problem_type falling_cable(int elements) { return aancf_test::benchmark_cable(elements); }
using aancf_test::released_at_rest;

// The controller's options for the error per unit step over t_ref [s].
aancf::step_control_options per_unit_step(double tolerance, double t_ref) {
    aancf::step_control_options o;
    o.tolerance = tolerance;
    o.reference_time = t_ref;
    return o;
}

vec2 tip(const state_type& s) { return s.q.tail<4>().head<2>(); }

// The tip every 0.01 s up to t_end, with fixed steps dt or (tolerance > 0) the controller's from a first step dt.
struct tip_path {
    std::vector<vec2> tips;
    aancf::step_control_counters counters;
};
tip_path run_falling_cable(int elements, double t_end, double dt, double tolerance) {
    problem_type cable = falling_cable(elements);
    stepper_type stepper;
    simulation_type sim(cable, stepper, released_at_rest(cable));
    if (tolerance > 0) sim.set_step_control(per_unit_step(tolerance, t_end), dt);
    tip_path path;
    const int outputs = static_cast<int>(std::lround(t_end / 0.01));
    for (int k = 1; k <= outputs; ++k) {
        sim.run_to(k * 0.01, dt);
        path.tips.push_back(tip(sim.state()));
    }
    if (tolerance > 0) path.counters = sim.step_control().counters();
    return path;
}

double largest_distance(const tip_path& a, const tip_path& b) {
    double worst = 0;
    for (std::size_t k = 0; k < a.tips.size(); ++k) worst = std::max(worst, (a.tips[k] - b.tips[k]).norm());
    return worst;
}

}  // namespace

TEST_CASE("the controlled step's error follows the tolerance, at second order in the steps", "[step_control][order]") {
    // The falling cable on 12 elements over 1 s (the fall, the first swing and the whip at the clamp), the tip
    // every 0.01 s against fixed steps of 2.5e-5 s, whose time error is ~1e-8 m (second order from the table:
    // 4.2e-6 m at 2.5e-4 s). Over three decades of the tolerance:
    const double t_end = 1;
    const tip_path reference = run_falling_cable(12, t_end, 2.5e-5, 0);
    std::vector<double> tolerances{1e-3, 1e-4, 1e-5, 1e-6}, errors, steps;
    for (double tolerance : tolerances) {
        const tip_path run = run_falling_cable(12, t_end, 1e-3, tolerance);
        errors.push_back(largest_distance(run, reference));
        steps.push_back(double(run.counters.accepted));
        INFO("[tolerance " << tolerance << " m] error " << errors.back() << " m with " << steps.back() << " steps, "
                           << run.counters.rejected_error << " rejected, h in [" << run.counters.smallest << ", "
                           << run.counters.largest << "] s");
        // the promise: the error per unit step, summed over the run, stays below tol
        CHECK(errors.back() < tolerance);
        // calibration: error / tol within a band over the decades (below: the largest over the smallest)
        CHECK(errors.back() > 0.02 * tolerance);
    }
    std::vector<double> ratios;
    for (std::size_t k = 0; k < errors.size(); ++k) ratios.push_back(errors[k] / tolerances[k]);
    const double spread =
        *std::max_element(ratios.begin(), ratios.end()) / *std::min_element(ratios.begin(), ratios.end());
    // proportional: a control of the error per step would give error ~ tol^(2/3), a spread of 10 over three decades;
    // measured 3.7 (the estimate from the change of acceleration also sees the stiff modes HHT damps, which weigh
    // more on long steps)
    INFO("error / tolerance varies by " << spread << "x over three decades");
    CHECK(spread < 6);
    // second order: error ~ steps^-2, the slope of log error against log steps over the three decades (a first
    // order method would give -1, the per-step control of a second order one -2 as well but with error ~ tol^(2/3))
    const double slope = std::log(errors.back() / errors.front()) / std::log(steps.back() / steps.front());
    INFO("log error / log steps slope " << slope);
    CHECK(slope < -1.6);
    CHECK(slope > -2.5);
}

TEST_CASE("Newton stops at a fraction of the controlled step's error, not far below it", "[step_control][newton]") {
    // The falling cable on 36 elements for 1 s at a tolerance of 3e-3 m per second (the preset's at TOL 1e-3):
    // with Newton's tolerance at 0.3 % of the error a step is allowed (the default) against the fixed-step
    // tolerance alone (newton_fraction = 0). Measured with the whole tangent (the non-symmetric chain, as the
    // programs step controlled runs) and the kept matrix turned (THEORY.md section 3.2, (3.2a)): 366 against 823
    // Newton iterations, 28 against 25 factorisations (the turned matrix serves both; turned node by node 522 against
    // 776 and 64 against 255; at 1 % before the kept matrix was turned: 567 against 682, 199 against 296); the
    // largest tip error against the paper's step 4.0e-4 m against 2.5e-4 m. The errors
    // differ as the step sequences do (the estimate sees the iterate Newton stopped at: 1.6e-4 to 5.0e-4 m for
    // fractions from 1e-3 to 3e-2), all far within the 3e-3 m the tolerance allows over the second.
    const auto run = [](double fraction) {
        problem_type cable = falling_cable(36);
        stepper_type stepper;
        simulation_type sim(cable, stepper, released_at_rest(cable));
        auto o = per_unit_step(3e-3, 1.0);
        o.newton_fraction = fraction;
        sim.set_step_control(o, 1e-3);
        tip_path path;
        for (int k = 1; k <= 100; ++k) {
            sim.run_to(k * 0.01, 1e-3);
            path.tips.push_back(tip(sim.state()));
        }
        return std::make_pair(path, stepper.counters());
    };
    const auto [relaxed, relaxed_counters] = run(aancf::step_control_options{}.newton_fraction);
    const auto [tight, tight_counters] = run(0.0);
    const tip_path reference = run_falling_cable(36, 1.0, 2.5e-4, 0);
    const double relaxed_error = largest_distance(relaxed, reference), tight_error = largest_distance(tight, reference);
    INFO("Newton iterations " << relaxed_counters.newton_iterations << " against " << tight_counters.newton_iterations
                              << ", factorisations " << relaxed_counters.factorizations << " against "
                              << tight_counters.factorizations << "; errors " << relaxed_error << " and " << tight_error
                              << " m");
    // (quadratic convergence makes the tight tolerance cheap: the iterations a relaxed one saves are fewer)
    CHECK(relaxed_counters.newton_iterations < 0.9 * tight_counters.newton_iterations);
    // and no more matrices than a fifth beyond the tight one's (1.12x measured: the steps differ)
    CHECK(relaxed_counters.factorizations < 1.2 * tight_counters.factorizations);
    CHECK(relaxed_error < 2.5 * tight_error);  // of the same size (1.8x measured: other steps, not a Newton drift)
    CHECK(relaxed_error < 0.5 * 3e-3);         // and far within what the tolerance allows over the second
}

TEST_CASE("the controlled step meets every output time exactly and reports its steps", "[step_control][output]") {
    problem_type cable = falling_cable(6);
    stepper_type stepper;
    simulation_type sim(cable, stepper, released_at_rest(cable));
    sim.set_step_control(per_unit_step(1e-4, 0.5), 1e-3);
    // output times that no step divides evenly (thirds of a hundredth), and one right after another
    std::vector<double> times;
    for (int k = 1; k <= 150; ++k) times.push_back(k / 300.0);
    times.push_back(0.5 + 1e-7);
    for (double t : times) {
        sim.run_to(t, 1e-3);
        REQUIRE(sim.state().t == t);  // bit for bit: the last step of each interval lands on it
    }
    const auto& c = sim.step_control().counters();
    CHECK(c.accepted == stepper.counters().steps);
    CHECK(c.smallest <= c.largest);
    CHECK(c.smallest <= 1.0000001e-7);  // the sliver to 0.5 + 1e-7 s is a step of its own
}

TEST_CASE("the controlled step shrinks at a fast event and grows away from it", "[step_control][event]") {
    // The falling cable's clamp jerked up by 2 cm in 4 ms at t = 0.2 s (a quintic smooth step: continuous
    // acceleration, jerk ~ a/tau^3 = 3e5 m/s^3 against gravity's smooth fall): the steps in the jerk must be a
    // fraction of those before it, and grow again after it has passed.
    const double a = 0.02, t0 = 0.2, tau = 4e-3;
    problem_type cable(aancf::line_mesh<double>(3.0, 12),
                       aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1), {}, vec2(0, -9.81));
    const auto s = [=](double t) {
        const double x = std::clamp((t - t0) / tau, 0.0, 1.0);
        return x * x * x * (10 - 15 * x + 6 * x * x);
    };
    const auto s2 = [=](double t) {
        const double x = (t - t0) / tau;
        if (x <= 0 || x >= 1) return 0.0;
        return (60 * x - 180 * x * x + 120 * x * x * x) / (tau * tau);
    };
    cable.add_constraint(aancf::prescribed_node<double>(
        cable.mesh().node_at(0).id, [=](double t) -> vec2 { return vec2(0, a * s(t)); },
        [=](double t) -> vec2 { return vec2(0, a * s2(t)); }));
    stepper_type stepper;
    simulation_type sim(cable, stepper, released_at_rest(cable));
    sim.set_step_control(per_unit_step(1e-4, 0.4), 1e-3);
    double before = 0, during = 1, after = 0, last = 0;
    sim.run_to(0.4, 1e-3, [&](simulation_type& run) {
        const double t = run.state().t, h = t - last;
        last = t;
        if (t > 0.1 && t < t0) before = std::max(before, h);
        if (t > t0 && t < t0 + tau) during = std::min(during, h);
        if (t > t0 + 0.1) after = std::max(after, h);
        return false;
    });
    INFO("largest step before the jerk " << before << " s, smallest in it " << during << " s, largest after " << after
                                         << " s");
    CHECK(during < before / 4);
    CHECK(after > 4 * during);
}

TEST_CASE("controlled steps far beyond the stiff axial period stay stable", "[step_control][stiff]") {
    // 36 elements: an element's axial period 2 L_e / sqrt(E / rho) = 2 (3/36) / 506 = 3.3e-4 s. With tol = 1e-3 m
    // the controller takes steps several times longer (it follows the slow motion, and HHT damps the stiff modes
    // it does not resolve) and the run stays within its tolerance of a fixed-step reference (dt = 1.25e-4 s).
    const double axial_period = 2 * (3.0 / 36) / std::sqrt(2e9 / 7800);
    const tip_path reference = run_falling_cable(36, 1.0, 1.25e-4, 0);
    const tip_path run = run_falling_cable(36, 1.0, 1e-3, 1e-3);
    const double error = largest_distance(run, reference);
    INFO("largest step " << run.counters.largest << " s = " << run.counters.largest / axial_period
                         << " axial periods; error " << error << " m");
    CHECK(run.counters.largest > 3 * axial_period);
    CHECK(error < 1e-3);
}

TEST_CASE("a checkpointed controlled run continues bit for bit", "[step_control][checkpoint]") {
    // The simulation's and the stepper's states (the controller's next step, PI memory and counters among them)
    // through their bytes into a new simulation at t = 0.25 s: the next 0.25 s are the same floating-point
    // computation, so the states and the saved bytes are equal exactly.
    const aancf::step_control_options o = per_unit_step(1e-4, 0.5);
    problem_type cable = falling_cable(8);
    stepper_type stepper;
    simulation_type sim(cable, stepper, released_at_rest(cable));
    sim.set_step_control(o, 1e-3);
    sim.run_to(0.25, 1e-3);
    const std::string sim_bytes = aancf::state_bytes(sim), stepper_bytes = aancf::state_bytes(stepper),
                      controller_bytes = aancf::state_bytes(sim.step_control());
    const state_type at_checkpoint = sim.state();
    sim.run_to(0.5, 1e-3);

    problem_type cable2 = falling_cable(8);
    stepper_type stepper2;
    simulation_type restarted(cable2, stepper2, released_at_rest(cable2));
    restarted.set_step_control(o, 1e-3);
    aancf::load_state_bytes(restarted, sim_bytes, "simulation");
    aancf::load_state_bytes(restarted.step_control(), controller_bytes, "step control");
    restarted.restart_from_checkpoint(at_checkpoint);
    aancf::load_state_bytes(stepper2, stepper_bytes, "stepper");
    stepper2.restart_from_checkpoint(cable2, restarted.state());
    restarted.run_to(0.5, 1e-3);
    CHECK(restarted.state().q == sim.state().q);
    CHECK(restarted.state().q_dot == sim.state().q_dot);
    CHECK(restarted.step_control().counters().accepted == sim.step_control().counters().accepted);
    CHECK(aancf::state_bytes(restarted) == aancf::state_bytes(sim));
    CHECK(aancf::state_bytes(restarted.step_control()) == aancf::state_bytes(sim.step_control()));
    CHECK(aancf::state_bytes(stepper2) == aancf::state_bytes(stepper));

    // a truncated controller state is refused
    aancf::step_controller truncated;
    REQUIRE_THROWS_AS(
        aancf::load_state_bytes(truncated, controller_bytes.substr(0, controller_bytes.size() - 4), "step control"),
        aancf::state_stream_error);
}

TEST_CASE("the step controller refuses bad options and a step below dt_min", "[step_control][errors]") {
    const auto refused = [](auto change, const std::string& name) {
        aancf::step_control_options o;
        change(o);
        REQUIRE_THROWS_WITH(o.validate(), Catch::Contains(name));
    };
    refused([](auto& o) { o.tolerance = 0; }, "tolerance");
    refused([](auto& o) { o.tolerance = -1e-3; }, "tolerance");
    refused([](auto& o) { o.tolerance = std::nan(""); }, "tolerance");
    refused([](auto& o) { o.dt_min = 1e-2, o.dt_max = 1e-3; }, "dt_min");
    refused([](auto& o) { o.dt_max = 0; }, "dt_max");
    refused([](auto& o) { o.safety = 1.5; }, "safety");
    refused([](auto& o) { o.max_shrink = 1; }, "max_shrink");
    REQUIRE_THROWS_WITH(aancf::step_controller(aancf::step_control_options{}, 0.0), Catch::Contains("first step"));

    // a tolerance no step above dt_min can meet: the run fails naming dt_min, at the start, and its state is the
    // last accepted one
    problem_type cable = falling_cable(6);
    stepper_type stepper;
    simulation_type sim(cable, stepper, released_at_rest(cable));
    aancf::step_control_options o;
    o.tolerance = 1e-15;
    o.dt_min = 1e-4;
    sim.set_step_control(o, 1e-3);
    REQUIRE_THROWS_AS(sim.run_to(0.1, 1e-3), aancf::step_failure);
    CHECK(sim.state().t < 1e-3);
    CHECK(sim.state().q.allFinite());
    try {
        sim.run_to(0.1, 1e-3);
    } catch (const aancf::step_failure& failure) {
        CHECK_THAT(failure.what(), Catch::Contains("dt_min"));
    }
}

namespace {
// The falling cable scaled in length by s with everything else similar: L, d and E times s (so that rho g L / E
// stays), rho and g the same, C, the step and the times times sqrt(s). Positions scale by s, energies by s^4.
struct scaled_run {
    std::vector<vec2> tips;  ///< / s
    double balance = 0;      ///< max |E(t) - E(0)| / max (T + U) over the output times
};
scaled_run run_scaled(double s, int elements, double dt, double t_end) {
    const double r = std::sqrt(s);
    problem_type cable(aancf::line_mesh<double>(3.0 * s, elements),
                       aancf::cable_properties<double>::circular(2e9 * s, 7800, 0.01 * s, 0.1 * r), {}, vec2(0, -9.81));
    cable.add_constraint(aancf::clamped_node<double>(cable.mesh().node_at(0).id, {0, 0}, {1, 0}));
    stepper_type stepper;
    simulation_type sim(cable, stepper, released_at_rest(cable));
    scaled_run out;
    double peak = 0;
    const double e0 = sim.energies().total;
    const int outputs = static_cast<int>(std::lround(t_end / 0.01));
    for (int k = 1; k <= outputs; ++k) {
        sim.run_to(k * 0.01 * r, dt * r);
        out.tips.push_back(tip(sim.state()) / s);
        const auto e = sim.energies();
        peak = std::max(peak, e.kinetic + e.strain);
        out.balance = std::max(out.balance, std::abs(e.total - e0) / peak);
    }
    return out;
}
}  // namespace

TEST_CASE("the falling cable scaled in length by 1e-3 and 1e3 gives the scaled answer and keeps its balance",
          "[integrator][scaling]") {
    // 12 elements, dt = 1e-3 s (times sqrt(s)), 0.5 s. The discrete equations are similar too, so the scaled tips
    // may differ only by the Newton tolerances, which are absolute (1e-12 m) below ||q|| ~ 3 s: at s = 1e-3 they are
    // 3e-10 of the cable's length, 300 times the relative ones, and the whip at the clamp amplifies what 500 steps
    // leave (measured 3.9e-6 m of 3 m at s = 1e-3, 4e-10 m at s = 1e3). The energy balance is HHT's own numerical
    // dissipation at this step (alpha = -0.1: 1.9e-4 of the peak), the same at every scale.
    const scaled_run unit = run_scaled(1, 12, 1e-3, 0.5);
    for (double s : {1e-3, 1e3}) {
        const scaled_run scaled = run_scaled(s, 12, 1e-3, 0.5);
        double worst = 0;
        for (std::size_t k = 0; k < unit.tips.size(); ++k)
            worst = std::max(worst, (scaled.tips[k] - unit.tips[k]).norm());
        INFO("scale " << s << ": tips / s differ by " << worst << " m (of 3 m), balance " << scaled.balance
                      << " of the peak energy (unscaled " << unit.balance << ")");
        CHECK(worst < 1e-5);
        CHECK(scaled.balance == Approx(unit.balance).epsilon(0.01));
    }
    CHECK(unit.balance < 1e-3);
}

TEST_CASE("a cable far shorter than its diameter does not make energy at its start", "[integrator][scaling]") {
    // 1 mm long with d = 1 cm, at the paper's dt = 2.5e-4 s: every mode is far faster than the step (an element's
    // bending period ~1e-9 s), so the motion is quasi-static and the strain it holds is gravity's, ~1e-18 J. Before
    // the start ramp (hht_options::start_ramp) the first step carried the start's accelerations over 2.5e-4 s and
    // made 1.5e-5 J of strain energy, which the Kelvin-Voigt damping held; before the damping power was taken at the
    // converged state where Newton's last correction moved the velocities, W_d was off by 1e-8 J at dt = 1e-6 s.
    for (double dt : {2.5e-4, 1e-6}) {
        problem_type cable(aancf::line_mesh<double>(1e-3, 6),
                           aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1), {}, vec2(0, -9.81));
        cable.add_constraint(aancf::clamped_node<double>(cable.mesh().node_at(0).id, {0, 0}, {1, 0}));
        stepper_type stepper;
        simulation_type sim(cable, stepper, released_at_rest(cable));
        sim.run_to(dt == 1e-6 ? 1e-3 : 1e-2, dt);
        const auto e = sim.energies();
        INFO("dt " << dt << " s: T " << e.kinetic << " U " << e.strain << " V " << e.gravity << " W_d " << e.dissipated
                   << " total " << e.total << " J");
        // measured 2e-13 J (dt 2.5e-4) and 5e-15 J (1e-6): the bounds leave a factor 50, six orders below the defect
        CHECK(e.strain < 1e-11);
        CHECK(std::abs(e.total) < 1e-11);
    }
}

}  // namespace step_control_test
