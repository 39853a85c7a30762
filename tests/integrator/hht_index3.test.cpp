// Tests of the HHT-alpha index-3 stepper and the simulation driver (include/aancf/integrator/,
// THEORY.md sections 2, 3 and 5) on the assembled cable problem:
//   - physics limits with closed-form answers: a stiff cable swings like a rigid bar pendulum (exact
//     large-amplitude period), a cantilever vibrates at the Euler-Bernoulli frequency, a cantilever with
//     a tip mass sags by the beam-theory deflection;
//   - the method itself: second-order convergence in h, supports and prescribed motion held at every
//     step, the energy balance with and without Kelvin-Voigt damping, identical trajectories with every
//     linear-solver policy;
//   - the contract: parameter validation, rejected steps that leave the state alone, step_failure
//     messages and the run counters.
// Each case documents its parameters and why its tolerance is what it is. The whole file runs in well
// under a minute at -O2 on two cores (meshes of 4-16 elements, runs of at most 2.5 s of model time).
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aancf/assembly/cable_problem.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/integrator/simulation.hpp"
#include "aancf/linear_solver/chain.hpp"
#include "aancf/linear_solver/cholmod.hpp"
#include "aancf/linear_solver/saddle_point.hpp"
#include "benchmark_cable.hpp"

// (a namespace of its own: test_integrator compiles its files as one unit, CMake UNITY_BUILD)
namespace hht_index3_test {

namespace {

using vec2 = Eigen::Vector2d;
using problem_type = aancf::cable_problem<>;
using state_type = aancf::dynamic_state<double>;
using stepper_type = aancf::hht_index3<aancf::cholmod_schur_solver>;

const double pi = 3.14159265358979323846;

// --- models -------------------------------------------------------------------------------------

using aancf_test::benchmark_cable;
using aancf_test::released_at_rest;

// The paper's benchmark on `cable` for 1 s (4000 steps of 2.5e-4 s) from the release, with the chain solver and
// the options o: the final state and the counters (and no step may be rejected).
std::pair<state_type, aancf::hht_counters> benchmark_for_one_second(const problem_type& cable,
                                                                    const aancf::hht_options& o) {
    aancf::hht_index3<aancf::chain_solver> stepper(o);
    state_type state = released_at_rest(cable);
    stepper.initialize(cable, state);
    for (int k = 1; k <= 4000; ++k) stepper.advance(cable, state, k * 2.5e-4 - state.t);
    CHECK(stepper.counters().rejected_steps == 0);
    return std::make_pair(state, stepper.counters());
}

// Newton converged far below the default tolerances (full Newton to 1e-15): the reference of a Newton error.
aancf::hht_options converged_newton() {
    aancf::hht_options converged;
    converged.update = aancf::jacobian_update::every_iteration;
    converged.increment_abs = converged.increment_rel = converged.residual_abs = converged.residual_rel = 1e-15;
    converged.max_iterations = 30;
    return converged;
}

// The largest distance between a node's position in s and in reference [m].
double largest_position_error(const problem_type& cable, const state_type& s, const state_type& reference) {
    double worst = 0;
    for (std::size_t j = 0; j < cable.mesh().node_count(); ++j)
        worst =
            std::max(worst, (s.q - reference.q).segment<2>(static_cast<Eigen::Index>(4 * j)).lpNorm<Eigen::Infinity>());
    return worst;
}

std::size_t tip_offset(const problem_type& cable) { return 4 * (cable.mesh().node_count() - 1); }
vec2 tip_position(const problem_type& cable, const state_type& s) { return s.q.segment<2>(tip_offset(cable)); }

aancf::hht_options options_with(double alpha, aancf::jacobian_update update = aancf::jacobian_update::every_iteration) {
    aancf::hht_options o;
    o.alpha = alpha;
    o.update = update;
    return o;
}

// Advances `state` to t_end in equal steps h, calling after_step(state) after each one.
template <class Stepper, class AfterStep>
void integrate(Stepper& stepper, const problem_type& problem, state_type& state, double t_end, double h,
               AfterStep&& after_step) {
    const long steps = std::lround((t_end - state.t) / h);
    const double t0 = state.t;
    for (long k = 1; k <= steps; ++k) {
        stepper.advance(problem, state, t0 + static_cast<double>(k) * h - state.t);
        after_step(state);
    }
}

// Times at which the sampled signal x(t) crosses zero downwards (direction < 0) or upwards (> 0),
// linearly interpolated between samples. Both uses below cross where the signal's second time
// derivative vanishes, so the interpolation error is O(h^3 |x'''| / |x'|), orders below what is measured.
std::vector<double> zero_crossings(const std::vector<double>& t, const std::vector<double>& x, int direction) {
    std::vector<double> out;
    for (std::size_t k = 1; k < x.size(); ++k) {
        const bool down = x[k - 1] > 0 && x[k] <= 0, up = x[k - 1] < 0 && x[k] >= 0;
        if ((direction < 0 && down) || (direction > 0 && up))
            out.push_back(t[k - 1] + (t[k] - t[k - 1]) * x[k - 1] / (x[k - 1] - x[k]));
    }
    return out;
}

// Complete elliptic integral of the first kind, K(k) = pi / (2 AGM(1, sqrt(1 - k^2))).
double elliptic_k(double k) {
    double a = 1, b = std::sqrt(1 - k * k);
    while (std::abs(a - b) > 1e-15 * a) {
        const double next = (a + b) / 2;
        b = std::sqrt(a * b);
        a = next;
    }
    return pi / (2 * a);
}

double max_abs(const Eigen::VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

// |Phi(q, t)|_inf of the problem's constraints at a state.
double constraint_violation(const problem_type& problem, const state_type& state) {
    Eigen::VectorXd phi;
    Eigen::SparseMatrix<double> jacobian = problem.constraint_jacobian_pattern();
    problem.constraints(state.t, state.q, phi, jacobian);
    return max_abs(phi);
}

// The node positions r_j (not the slopes) of a state, stacked.
Eigen::VectorXd node_positions(const Eigen::VectorXd& q) {
    Eigen::VectorXd r(q.size() / 2);
    for (Eigen::Index j = 0; j < q.size() / 4; ++j) r.segment<2>(2 * j) = q.segment<2>(4 * j);
    return r;
}

}  // namespace

// ------------------------------------------------------------------------------------------------

TEST_CASE("the AGM gives the complete elliptic integral K", "[integrator][reference]") {
    // Reference values of K(k) (Abramowitz & Stegun 17.3, k^2 = m): K(0) = pi/2, K(1/sqrt 2) = 1.854074677301372.
    // 1e-14 is a few ulps: the AGM converges quadratically and stops at relative 1e-15.
    CHECK(elliptic_k(0.0) == Approx(pi / 2).epsilon(1e-14));
    CHECK(elliptic_k(std::sin(pi / 4)) == Approx(1.854074677301372).epsilon(1e-14));
}

TEST_CASE("a very stiff pinned cable swings like a rigid bar pendulum", "[integrator][physics]") {
    // A short thick steel rod: L = 1 m, d = 5 cm, E = 2e11 Pa, rho = 7800 kg/m^3, undamped, 4 elements, pinned
    // at x = 0 and released horizontally at rest. Its first free-pinned bending frequency,
    // 3.927^2 sqrt(EI / (rho A L^4)) ~ 970 rad/s, and first axial frequency, (pi/2) sqrt(E/rho)/L ~ 8000 rad/s,
    // are far above the pendulum's sqrt(3g/(2L)) ~ 3.8 rad/s, and the largest strain (the pin force
    // 2.5 m g ~ 380 N over EA ~ 4e8 N) is ~1e-6: the rod is rigid to ~1e-5, far inside the 0.1 % tested.
    // Exact period of a uniform bar pinned at one end and released from 90 degrees:
    //   T = 4 sqrt(2L/(3g)) K(sin(pi/4)) = 1.93349... s.
    const double L = 1, g = 9.81;
    problem_type rod(aancf::line_mesh<double>(L, 4), aancf::cable_properties<double>::circular(2e11, 7800, 0.05, 0.0),
                     {}, vec2(0, -g));
    rod.add_constraint(aancf::pinned_node<double>(rod.mesh().node_at(0).id, {0, 0}));
    const double exact = 4 * std::sqrt(2 * L / (3 * g)) * elliptic_k(std::sin(pi / 4));

    // alpha = 0: no numerical damping, so the swing keeps its amplitude. h = 1 ms: HHT's period error on the
    // pendulum mode is ~(omega h)^2/12 ~ 1e-6 (omega <= 5.4 rad/s at the bottom), and omega h ~ 1 on the first
    // bending mode keeps that mode resolved.
    stepper_type stepper(options_with(0.0));
    state_type state = released_at_rest(rod);
    stepper.initialize(rod, state);
    std::vector<double> t{state.t}, x{tip_position(rod, state)(0)};
    // 1.3 periods: the tip passes its lowest point (x = 0) downwards-left at T/4 and 5T/4, right at 3T/4.
    integrate(stepper, rod, state, 2.5, 1e-3, [&](const state_type& s) {
        t.push_back(s.t);
        x.push_back(tip_position(rod, s)(0));
    });
    const auto leftwards = zero_crossings(t, x, -1), rightwards = zero_crossings(t, x, +1);
    REQUIRE(leftwards.size() == 2);
    REQUIRE(rightwards.size() == 1);
    const double period = leftwards[1] - leftwards[0];
    const double half_period = rightwards[0] - leftwards[0];
    INFO("[stiff pendulum] period " << period << " s, exact " << exact << " s, error " << 100 * (period / exact - 1)
                                    << " %; half period error " << 100 * (2 * half_period / exact - 1) << " %");
    CHECK(period == Approx(exact).epsilon(1e-3));
    CHECK(2 * half_period == Approx(exact).epsilon(1e-3));
    // The first passage through the bottom is at T/4 (the swing starts at rest at 90 degrees).
    CHECK(leftwards[0] == Approx(exact / 4).epsilon(1e-3));
}

TEST_CASE("HHT-I3 converges with second order in the time step", "[integrator][order]") {
    // The falling cable (6 elements, clamped, C = 0.1 s as the paper), alpha = -0.1. Tip position at
    // t = 0.2 s with h = 4 ms, h/2, h/4, h/8 (the asymptotic range starts near h = 8 ms); differences
    // e1 = |x_h - x_h/2|, e2, e3: for a second-order method e_k / e_k+1 -> 4.
    // Full Newton: a modified Newton stops wherever its last refresh left it, within the tolerance and
    // differently for each step size, while full Newton converges quadratically far below it. (Measured,
    // jacobian_update::when_slow gives the same ratios to 1e-3 here, so either would do; full Newton keeps
    // the test independent of the refresh heuristics.)
    const double h = 4e-3, t_end = 0.2;
    std::vector<vec2> tips;
    for (int level = 0; level < 4; ++level) {
        const problem_type cable = benchmark_cable(6);
        stepper_type stepper(options_with(-0.1));
        state_type state = released_at_rest(cable);
        stepper.initialize(cable, state);
        integrate(stepper, cable, state, t_end, h / std::pow(2.0, level), [](const state_type&) {});
        REQUIRE(state.t == Approx(t_end).margin(1e-12));
        tips.push_back(tip_position(cable, state));
    }
    const double e1 = (tips[0] - tips[1]).norm(), e2 = (tips[1] - tips[2]).norm(), e3 = (tips[2] - tips[3]).norm();
    INFO("[order] e1 " << e1 << " m, e2 " << e2 << " m, e3 " << e3 << " m; ratios " << e1 / e2 << ", " << e2 / e3);
    // The smallest difference must stand far above what the Newton stopping test leaves (the increment
    // test, at most 1e-10 m per step by the options' defaults, and far less with full Newton's quadratic
    // convergence; even 1e-10 m at each of the 400 steps of h/8, accumulating randomly, is 2e-9 m), or the
    // ratios would measure noise: 1e-8 m keeps that pollution below 20 % of e3, i.e. +-0.2 on the ratios.
    CHECK(e3 > 1e-8);
    // Second order: 4 asymptotically; [3.5, 4.5] leaves room for the O(h^3) term at these step sizes.
    CHECK(e1 / e2 > 3.5);
    CHECK(e1 / e2 < 4.5);
    CHECK(e2 / e3 > 3.5);
    CHECK(e2 / e3 < 4.5);
}

TEST_CASE("clamped and pinned supports hold at every step", "[integrator][constraints]") {
    // 0.3 s of the benchmark as falling_cable runs it (dt = 2.5e-4 s, alpha = -0.1, modified Newton),
    // 6 and 12 elements, clamped and pinned at x = 0. Newton accepts a step only after an iterate with
    // |Phi| <= 1e-11 (hht_options::constraint_tolerance) and a correction that reduces it further (these
    // constraints are linear in q, so one correction makes them exact to round-off): 1e-10 holds with
    // margin unless a step is accepted unconverged.
    const int elements = GENERATE(6, 12);
    const std::string support = GENERATE(as<std::string>{}, "clamped", "pinned");
    CAPTURE(elements, support);
    problem_type cable = benchmark_cable(elements, support);
    stepper_type stepper(options_with(-0.1, aancf::jacobian_update::when_slow));
    aancf::simulation sim(cable, stepper, released_at_rest(cable));
    double worst_phi = 0, worst_root = 0, worst_slope = 0;
    long steps = 0;
    sim.run_to(0.3, 2.5e-4, [&](auto& s) {
        const auto& q = s.state().q;
        worst_phi = std::max(worst_phi, constraint_violation(s.problem(), s.state()));
        worst_root = std::max({worst_root, std::abs(q(0)), std::abs(q(1))});  // r(0) = (0, 0)
        worst_slope = std::max(worst_slope, std::abs(q(3)));                  // r_x,y(0) = 0 if clamped
        ++steps;
        return false;
    });
    INFO("[supports] " << support << ' ' << elements << " elements: max |Phi| " << worst_phi << ", max |r(0)| "
                       << worst_root << ", max |r_x,y(0)| " << worst_slope);
    REQUIRE(steps == 1200);
    CHECK(worst_phi <= 1e-10);
    CHECK(worst_root <= 1e-10);  // the position rows, read off q directly rather than through Phi
    if (support == "clamped") {
        CHECK(worst_slope <= 1e-10);
    } else {
        // A pinned root must turn freely: by 0.3 s the root slope has rotated by well over 1e-3 rad (the
        // cable swings down by ~0.3 rad), so a pin that secretly clamps fails here.
        CHECK(std::abs(sim.state().q(3)) > 1e-3);
    }
    // The cable really fell (free fall would be 0.44 m in 0.3 s), so the supports were loaded.
    CHECK(tip_position(cable, sim.state())(1) < -0.1);
}

TEST_CASE("the energy balance holds with and without Kelvin-Voigt damping", "[integrator][energy]") {
    // 1 s of the benchmark, clamped, 12 elements, dt = 2.5e-4 s, alpha = 0 (HHT's numerical dissipation
    // vanishes; the trapezoidal rule conserves the energy of the linearised system exactly), full Newton.
    // Undamped: T + U + V is conserved; damped (C = 0.1 s): T + U + V + W_d is, with W_d integrated by
    // simulation with the trapezoidal rule. What remains is the O(h^2) error of the nonlinear terms and
    // of the W_d quadrature; the brief's bound is 1e-3 of the peak kinetic energy.
    const double damping = GENERATE(0.0, 0.1);
    CAPTURE(damping);
    problem_type cable = benchmark_cable(12, "clamped", damping);
    stepper_type stepper(options_with(0.0));
    aancf::simulation sim(cable, stepper, released_at_rest(cable));
    const double initial = sim.energies().total;
    double drift = 0, peak_kinetic = 0, mechanical_change = 0;
    sim.run_to(1.0, 2.5e-4, [&](auto& s) {
        const auto e = s.energies();
        drift = std::max(drift, std::abs(e.total - initial));
        mechanical_change = std::max(mechanical_change, std::abs(e.kinetic + e.strain + e.gravity - initial));
        peak_kinetic = std::max(peak_kinetic, e.kinetic);
        return false;
    });
    const auto e = sim.energies();
    INFO("[energy] C = " << damping << ": max |E - E0| " << drift << " J = " << drift / peak_kinetic
                         << " of the peak kinetic energy " << peak_kinetic << " J; dissipated " << e.dissipated
                         << " J");
    REQUIRE(sim.state().t == Approx(1.0).margin(1e-12));
    // The cable fell and swung: the peak kinetic energy is of the order of m g L / 2 ~ 27 J.
    REQUIRE(peak_kinetic > 1.0);
    CHECK(drift <= 1e-3 * peak_kinetic);
    if (damping == 0) {
        CHECK(e.dissipated == 0);
    } else {
        // The damping matters, so the damped balance tests W_d: T + U + V alone changes by far more than
        // the tolerance.
        CHECK(e.dissipated > 0);
        CHECK(mechanical_change > 10 * 1e-3 * peak_kinetic);
    }
}

TEST_CASE("a cantilever vibrates at the Euler-Bernoulli first natural frequency", "[integrator][physics]") {
    // Steel cantilever L = 1 m, d = 1 cm (EI = 98.2 N m^2, rho A = 0.613 kg/m), 16 elements, no gravity, no
    // damping, alpha = 0, full Newton. Started at rest in the Euler-Bernoulli first mode shape with a tip
    // deflection of 1e-4 L: a linear problem (the axial strain it implies is ~1e-8) that rings at
    //   omega_1 = 1.8751041^2 sqrt(EI / (rho A L^4)) = 44.5 rad/s, T_1 = 0.141 s.
    // 16 cubic elements put the discrete first frequency within ~1e-8 of that, h = 2.5e-4 s (T_1/565) makes
    // HHT's period error (omega h)^2/12 ~ 1e-5, and the higher modes that the not-quite-discrete mode shape
    // excites are ~1e-4 of the amplitude: 0.5 % is a generous bound.
    const double L = 1, beta_l = 1.8751040687119611;
    const auto properties = aancf::cable_properties<double>::circular(2e11, 7800, 0.01, 0.0);
    problem_type beam(aancf::line_mesh<double>(L, 16), properties, {}, vec2(0, 0));
    beam.add_constraint(aancf::clamped_node<double>(beam.mesh().node_at(0).id, {0, 0}, {1, 0}));
    const double omega =
        beta_l * beta_l * std::sqrt(properties.bending_stiffness() / (properties.mass_per_length() * L * L * L * L));
    const double b = beta_l / L;
    const double sigma = (std::cosh(beta_l) + std::cos(beta_l)) / (std::sinh(beta_l) + std::sin(beta_l));
    auto shape = [&](double x) {  // w(x): w(0) = w'(0) = 0 (clamped), w''(L) = w'''(L) = 0 (free)
        return std::cosh(b * x) - std::cos(b * x) - sigma * (std::sinh(b * x) - std::sin(b * x));
    };
    auto slope = [&](double x) {  // w'(x)
        return b * (std::sinh(b * x) + std::sin(b * x) - sigma * (std::cosh(b * x) - std::cos(b * x)));
    };
    const double amplitude = 1e-4 * L;
    state_type state = released_at_rest(beam);
    for (std::size_t j = 0; j < beam.mesh().node_count(); ++j) {
        const double x = beam.mesh().node_at(j).s;
        state.q(4 * j + 1) = amplitude * shape(x) / shape(L);
        state.q(4 * j + 3) = amplitude * slope(x) / shape(L);
    }
    stepper_type stepper(options_with(0.0));
    stepper.initialize(beam, state);
    std::vector<double> t{state.t}, y{tip_position(beam, state)(1)};
    const double period = 2 * pi / omega;
    integrate(stepper, beam, state, 0.5, 2.5e-4, [&](const state_type& s) {  // 3.5 periods
        t.push_back(s.t);
        y.push_back(tip_position(beam, s)(1));
    });
    // y(t) = a cos(omega t): downward crossings at T/4, 5T/4, 9T/4, 13T/4, upward at 3T/4, 7T/4, 11T/4
    // (0.5 s = 3.54 T). A count other than that means spurious crossings (higher modes of comparable
    // amplitude) or a frequency far off.
    const auto down = zero_crossings(t, y, -1), up = zero_crossings(t, y, +1);
    REQUIRE(down.size() == 4);
    REQUIRE(up.size() == 3);
    // the mean period over the three (down) and two (up) whole periods spanned
    const double measured = ((down.back() - down.front()) + (up.back() - up.front())) / 5;
    INFO("[cantilever] period " << measured << " s, Euler-Bernoulli " << period << " s, error "
                                << 100 * (measured / period - 1) << " %");
    CHECK(measured == Approx(period).epsilon(5e-3));
    // alpha = 0 keeps the amplitude: the last peak is within 1 % of the first (a check that the run is
    // the free vibration intended, not a decaying or drifting one).
    const double late_peak = *std::max_element(y.end() - static_cast<long>(period / 2.5e-4), y.end(),
                                               [](double a, double c) { return std::abs(a) < std::abs(c); });
    CHECK(std::abs(late_peak) == Approx(amplitude).epsilon(1e-2));
}

namespace {

// 0.2 s of the benchmark (6 elements, clamped, alpha = -0.1, full Newton, dt = 2.5e-4 s) with a solver policy.
template <class Solver>
Eigen::VectorXd benchmark_positions_with() {
    const problem_type cable = benchmark_cable(6);
    aancf::hht_index3<Solver> stepper(options_with(-0.1));
    state_type state = released_at_rest(cable);
    stepper.initialize(cable, state);
    integrate(stepper, cable, state, 0.2, 2.5e-4, [](const state_type&) {});
    REQUIRE(stepper.counters().steps == 800 + 20);  // the first step a ramp of 21 (hht_options::start_ramp)
    REQUIRE(stepper.counters().rejected_steps == 0);
    return node_positions(state.q);
}

}  // namespace

TEST_CASE("every linear-solver policy gives the same trajectory", "[integrator][solvers]") {
    // The policies solve the same Newton systems (the symmetric ones with the symmetrised tangent, the LU
    // one with the full tangent); full Newton converges quadratically, far below its increment test
    // (<= 1e-10 m), so the trajectories agree to round-off amplified over 800 steps, except that the LU
    // policy's different (unsymmetrised) matrix stops Newton at a slightly different iterate. 1e-9 m is
    // ten times the largest increment tolerance a step may be left with.
    const Eigen::VectorXd reference = benchmark_positions_with<aancf::cholmod_schur_solver>();
    const std::vector<std::pair<std::string, Eigen::VectorXd>> others = {
        {"chain_solver", benchmark_positions_with<aancf::chain_solver>()},
        {"cholmod_supernodal_schur_solver", benchmark_positions_with<aancf::cholmod_supernodal_schur_solver>()},
        {"cholmod_simplicial_schur_solver", benchmark_positions_with<aancf::cholmod_simplicial_schur_solver>()},
        {"eigen_schur_solver", benchmark_positions_with<aancf::eigen_schur_solver>()},
        {"eigen_ldlt_saddle_solver", benchmark_positions_with<aancf::eigen_ldlt_saddle_solver>()},
        {"eigen_lu_saddle_solver", benchmark_positions_with<aancf::eigen_lu_saddle_solver>()},
        {"chain_lu_solver", benchmark_positions_with<aancf::chain_lu_solver>()}};
    // The run went somewhere: the tip has fallen by ~0.2 m.
    REQUIRE(reference(reference.size() - 1) < -0.1);
    for (const auto& [name, positions] : others) {
        const double difference = max_abs(positions - reference);
        INFO("[solvers] " << name << " vs cholmod_schur_solver: max node position difference " << difference << " m");
        CAPTURE(name, difference);
        CHECK(difference <= 1e-9);
    }
}

namespace {

// 0.2 s of the benchmark with a follower force of 30 N normal to the tip (its load stiffness is not symmetric), with a
// solver policy and full Newton: the node positions and the Newton iterations per step.
template <class Solver>
std::pair<Eigen::VectorXd, double> follower_run() {
    problem_type cable = benchmark_cable(6);
    cable.add_point_force(aancf::follower_force<double>(cable.mesh().node_at(6).id, Eigen::Vector2d(0, -30)));
    aancf::hht_index3<Solver> stepper(options_with(-0.1));
    state_type state = released_at_rest(cable);
    stepper.initialize(cable, state);
    integrate(stepper, cable, state, 0.2, 2.5e-4, [](const state_type&) {});
    const auto& c = stepper.counters();
    return {node_positions(state.q), static_cast<double>(c.newton_iterations) / static_cast<double>(c.steps)};
}

}  // namespace

TEST_CASE("the non-symmetric chain solver gives Newton the whole tangent of a follower load", "[integrator][solvers]") {
    // chain_lu_solver factorises the same (whole, non-symmetric) iteration matrix as the saddle-point LU, so full
    // Newton takes the same iterations to the same states (1e-9 m: as in the test above); the symmetric chain
    // solver drops the follower's unsymmetric load stiffness and Newton converges linearly: more iterations.
    const auto [lu_positions, lu_iterations] = follower_run<aancf::eigen_lu_saddle_solver>();
    const auto [chain_lu_positions, chain_lu_iterations] = follower_run<aancf::chain_lu_solver>();
    const auto [chain_positions, chain_iterations] = follower_run<aancf::chain_solver>();
    INFO("Newton iterations per step: LU " << lu_iterations << ", chain-lu " << chain_lu_iterations << ", chain "
                                           << chain_iterations);
    CHECK(max_abs(chain_lu_positions - lu_positions) <= 1e-9);
    CHECK(chain_lu_iterations == Approx(lu_iterations).epsilon(0.01));
    CHECK(chain_iterations > 1.005 * chain_lu_iterations);   // measured 1.562 against 1.539 per step (+1.5 %)
    CHECK(max_abs(chain_positions - lu_positions) <= 1e-8);  // the same motion, converged by other iterates
}

namespace {

// The benchmark on 20 elements (15 cm, the recommended preset's mesh at TOL 1e-3) from 0.5 s to 1 s in steps of h
// with full Newton, from the state a run at the paper's step reaches at 0.5 s: the node positions at 1 s and the
// stepper's counters.
struct swing_result {
    Eigen::VectorXd positions;
    aancf::hht_counters counters;
    double iterations_per_step() const {
        return static_cast<double>(counters.newton_iterations) / static_cast<double>(counters.steps);
    }
};
template <class Solver>
swing_result damped_swing(const state_type& at_half_second, double h) {
    const problem_type cable = benchmark_cable(20);
    aancf::hht_index3<Solver> stepper(options_with(-0.1));
    state_type state = at_half_second;
    stepper.initialize(cable, state);
    integrate(stepper, cable, state, 1.0, h, [](const state_type&) {});
    return {node_positions(state.q), stepper.counters()};
}

}  // namespace

TEST_CASE("at long steps the Kelvin-Voigt damping's skew tangent needs the non-symmetric chain solver",
          "[integrator][solvers]") {
    // The damping's tangent X C g (H e_dot)^T has a skew part weighted by beta h^2 against the mass, in the ratio
    // beta (E C / rho) omega h^2 / L^2 (THEORY.md section 3.5): about 0.1 at the paper's step, about 10 at the
    // controlled steps of 5 ms. The symmetric chain drops it; at 5 ms full Newton then converges linearly (measured
    // 8.6 iterations per step against 1.86 with the whole tangent, and 52 of the 100 steps did not converge within
    // 12 iterations and were retried as halves), at 2.5e-4 s it costs nothing (1.005 against 1.005).
    const problem_type cable = benchmark_cable(20);
    aancf::hht_index3<aancf::chain_solver> stepper(options_with(-0.1, aancf::jacobian_update::when_slow));
    state_type start = released_at_rest(cable);
    stepper.initialize(cable, start);
    integrate(stepper, cable, start, 0.5, 2.5e-4, [](const state_type&) {});
    for (double h : {5e-3, 2.5e-4}) {
        const swing_result lu = damped_swing<aancf::chain_lu_solver>(start, h);
        const swing_result chain = damped_swing<aancf::chain_solver>(start, h);
        CAPTURE(h, lu.iterations_per_step(), chain.iterations_per_step(), chain.counters.rejected_steps);
        CHECK(lu.counters.rejected_steps == 0);  // the whole tangent takes every step as it comes
        if (h > 1e-3) {
            CHECK(chain.iterations_per_step() > 3 * lu.iterations_per_step());
        } else {
            CHECK(chain.iterations_per_step() < 1.05 * lu.iterations_per_step());
            // the same steps to the same states, each converged to Newton's tolerance (1e-12 m)
            CHECK(max_abs(chain.positions - lu.positions) <= 1e-9);
        }
    }
}

TEST_CASE("modified Newton backs off from matrices kept across steps that fail at their first use",
          "[integrator][newton]") {
    // The 20-element benchmark from 0.5 s in steps of 5 ms with the whole tangent (as a controlled run steps) and the
    // kept matrix unturned: the iteration matrix changes faster than a step, and a matrix kept from the step before
    // made corrections that grew (two corrections lost per step before the refresh). The back-off (THEORY.md section
    // 3.2) starts steps with a fresh matrix after failures in a row and tries a kept one again later. Measured: 2.07
    // iterations and 1.03 factorisations per step; without the back-off 3.79 and 1.28 (a kept matrix tried and lost
    // at each step; measured when the matrix turned node by node failed here as the unturned one does). Turned by
    // (3.2a) the kept matrix serves these steps: 2.98 iterations and 0.30 factorisations per step, no failure in a row.
    const problem_type cable = benchmark_cable(20);
    state_type state = released_at_rest(cable);
    {
        aancf::hht_index3<aancf::chain_solver> paper_step(options_with(-0.1, aancf::jacobian_update::when_slow));
        paper_step.initialize(cable, state);
        integrate(paper_step, cable, state, 0.5, 2.5e-4, [](const state_type&) {});
    }
    aancf::hht_options unturned = options_with(-0.1, aancf::jacobian_update::when_slow);
    unturned.rotate_kept_matrix = false;
    aancf::hht_index3<aancf::chain_lu_solver> stepper(unturned);
    stepper.initialize(cable, state);
    int most_failures = 0, fresh_starts = 0;
    integrate(stepper, cable, state, 1.0, 5e-3, [&](const state_type&) {
        most_failures = std::max(most_failures, stepper.history().kept_matrix_failures);
        fresh_starts = std::max(fresh_starts, stepper.history().fresh_start_steps);
    });
    const auto& c = stepper.counters();
    const double iterations = double(c.newton_iterations) / double(c.steps),
                 factorizations = double(c.factorizations) / double(c.steps);
    CAPTURE(iterations, factorizations, most_failures, fresh_starts, c.rejected_steps);
    CHECK(c.rejected_steps == 0);
    CHECK(most_failures >= 2);  // kept matrices failed in a row ...
    CHECK(fresh_starts >= 1);   // ... and steps started fresh
    // bounds between the two: the back-off must save most of the lost corrections (2.08 measured, 3.79 without) and
    // the refreshes they caused (1.04, 1.28 without)
    CHECK(iterations < 2.5);
    CHECK(factorizations < 1.15);
}

namespace {
// q with each node's position and slope turned by Q (a rigid rotation of the cable about the origin).
template <int D>
Eigen::VectorXd turned(const Eigen::VectorXd& q, const Eigen::Matrix<double, D, D>& Q) {
    Eigen::VectorXd out = q;
    for (Eigen::Index k = 0; k < q.size() / D; ++k) out.segment<D>(D * k) = Q * q.segment<D>(D * k);
    return out;
}

// The matrix R of rotate_as_nodes(q_from, q_to, ., false), column by column.
template <class Problem>
Eigen::MatrixXd rotation_matrix(const Problem& cable, const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to) {
    const Eigen::Index n = cable.dofs();
    Eigen::MatrixXd R(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
        Eigen::VectorXd e = Eigen::VectorXd::Unit(n, i);
        cable.rotate_as_nodes(q_from, q_to, e, false);
        R.col(i) = e;
    }
    return R;
}

// A(Q q, Q q_dot) against R A(q, q_dot) R^T for a free cable (no constraint), R as rotate_as_nodes makes it. In the
// plane (and in space for a cable bent in a plane that Q turns about its normal) R = diag(Q, ..., Q) and the turned
// matrix is exact: the elastic and damping forces are objective, the mass is m I, gravity has no tangent. Returns
// |A(Q q) - R A R^T| / |A(Q q) - A| (the turned matrix's error against the unturned one's).
template <int D, class Problem>
double turned_matrix_error(const Problem& cable, const Eigen::Matrix<double, D, D>& Q, bool bent_in_plane) {
    const Eigen::Index n = cable.dofs();
    Eigen::VectorXd q =
        cable.straight_configuration(Eigen::Matrix<double, D, 1>::Zero(), Eigen::Matrix<double, D, 1>::Unit(0));
    std::srand(7);
    Eigen::VectorXd bend = 0.02 * Eigen::VectorXd::Random(n);  // bent and stretched by up to 2 %
    if (bent_in_plane)
        for (Eigen::Index k = 0; k < n / D; ++k) bend.segment<D - 2>(D * k + 2).setZero();
    q += bend;
    const Eigen::VectorXd q_dot = 0.5 * Eigen::VectorXd::Random(n);  // moving, stretching and bending
    const double h = 1e-3, beta = 0.3025, gamma = 0.6;               // the HHT coefficients at alpha = -0.1
    const auto matrix_at = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& x_dot) {
        Eigen::SparseMatrix<double> A = cable.iteration_matrix_pattern(false);
        Eigen::VectorXd forces;
        cable.forces_and_iteration_matrix(0.0, x, x_dot, 1 / 0.9, gamma * h, beta * h * h, false, forces, A);
        return Eigen::MatrixXd(A);
    };
    const Eigen::MatrixXd A = matrix_at(q, q_dot), A_turned = matrix_at(turned<D>(q, Q), turned<D>(q_dot, Q));
    const Eigen::MatrixXd R = rotation_matrix(cable, q, turned<D>(q, Q));
    Eigen::MatrixXd blocks = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index k = 0; k < n / D; ++k) blocks.template block<D, D>(D * k, D * k) = Q;
    const double scale = A.cwiseAbs().maxCoeff();
    CAPTURE(scale, bent_in_plane);
    CHECK((A_turned - A).cwiseAbs().maxCoeff() > 1e-2 * scale);  // the rotation matters
    if (bent_in_plane) {
        // R is diag(Q, ..., Q) to round-off: each node's slope turned by Q is Q times it, whatever its length
        CHECK((R - blocks).cwiseAbs().maxCoeff() < 1e-14);
        // exact to the round-off of A's largest entries (its terms sum products of the coordinates, each rounded
        // at eps |A|; 1e-12 leaves a factor of 50 over what was measured)
        CHECK((A_turned - R * A * R.transpose()).cwiseAbs().maxCoeff() < 1e-12 * scale);
    }
    return (A_turned - R * A * R.transpose()).cwiseAbs().maxCoeff() / (A_turned - A).cwiseAbs().maxCoeff();
}
}  // namespace

TEST_CASE("a kept iteration matrix turns with the nodes: A(Q q) = R A(q) R^T", "[integrator][newton]") {
    const auto section = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
    SECTION("planar") {
        const problem_type cable(aancf::line_mesh<double>(3.0, 5), section, {}, vec2(0, -9.81));
        const double theta = 0.7;
        Eigen::Matrix2d Q;
        Q << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
        CHECK(turned_matrix_error<2>(cable, Q, true) < 1e-10);
    }
    SECTION("spatial, both forms of the bending damping") {
        for (const bool objective : {true, false}) {
            auto properties = section;
            if (!objective) properties.bending_damping_form = aancf::damping_form::global_rate;
            const aancf::cable_problem<aancf::spatial_cable_element<double>> cable(
                aancf::line_mesh<double>(3.0, 5), properties, {}, Eigen::Vector3d(0, -9.81, 0));
            CAPTURE(objective);
            // about the normal of the plane the cable is bent in: exact
            const Eigen::Matrix3d about_normal = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            CHECK(turned_matrix_error<3>(cable, about_normal, true) < 1e-10);
            // any rotation of a cable bent in space: each node turns by the least rotation of its slope, which
            // misses Q's twist about the slope (the cable has no twist coordinate to tell it), so the turned
            // matrix is not exact; measured 0.021 of the unturned one's error
            const Eigen::Matrix3d any =
                Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
            CHECK(turned_matrix_error<3>(cable, any, false) < 0.2);
        }
    }
    SECTION(
        "T turns each slope into the direction of the other, leaves constrained nodes and translations, and "
        "its transpose is T^T") {
        problem_type cable = benchmark_cable(4, "pinned");
        const state_type start = released_at_rest(cable);
        std::srand(11);
        const Eigen::VectorXd bent = start.q + 0.3 * Eigen::VectorXd::Random(start.q.size());
        const Eigen::MatrixXd T = rotation_matrix(cable, start.q, bent);
        const Eigen::Index n = T.rows();
        Eigen::MatrixXd transposed(n, n);
        for (Eigen::Index i = 0; i < n; ++i) {
            Eigen::VectorXd e = Eigen::VectorXd::Unit(n, i);
            cable.rotate_as_nodes(start.q, bent, e, true);
            transposed.col(i) = e;
        }
        CHECK((transposed - T.transpose()).cwiseAbs().maxCoeff() < 1e-14);
        // the pinned root's rows are the identity's: Phi_q T = Phi_q, so the constraint rows S was factorised with
        // stay those of the turned matrix
        CHECK((T.topRows(4) - Eigen::MatrixXd::Identity(n, n).topRows(4)).cwiseAbs().maxCoeff() == 0);
        for (Eigen::Index j = 1; j < 5; ++j) {
            const vec2 from = start.q.segment<2>(4 * j + 2), to = bent.segment<2>(4 * j + 2);
            CHECK((T.block<2, 2>(4 * j + 2, 4 * j + 2) * from.normalized() - to.normalized()).norm() < 1e-14);
            // a slope turns alone (its rows hold only its node's rotation)
            CHECK(T.block(4 * j + 2, 0, 2, n).cwiseAbs().sum() ==
                  Approx(T.block<2, 2>(4 * j + 2, 4 * j + 2).cwiseAbs().sum()).epsilon(1e-15));
        }
        // a translation stays a translation: T (a, 0, a, 0, ...) = (a, 0, a, 0, ...) behind a fixed root
        Eigen::VectorXd translation = Eigen::VectorXd::Zero(n);
        for (Eigen::Index j = 0; j < 5; ++j) translation.segment<2>(4 * j) = vec2(0.3, -0.7);
        CHECK((T * translation - translation).cwiseAbs().maxCoeff() < 1e-15);
    }
}

namespace {
/// An arc of curvature kappa [1/m] from the origin along x: positions and unit slopes at the nodes.
Eigen::VectorXd arc(int elements, double length, double kappa) {
    Eigen::VectorXd q(4 * (elements + 1));
    for (int j = 0; j <= elements; ++j) {
        const double s = length * j / elements, phi = kappa * s;
        q.segment<2>(4 * j) = vec2(std::sin(phi) / kappa, (1 - std::cos(phi)) / kappa);
        q.segment<2>(4 * j + 2) = vec2(std::cos(phi), std::sin(phi));
    }
    return q;
}
}  // namespace

TEST_CASE("a kept matrix turned on a fine mesh keeps the stiffness of a smooth axial field", "[integrator][newton]") {
    // THEORY.md section 3.2: S made on an arc of curvature 0.2 1/m is turned to the arc of 0.3 1/m; on a smooth axial
    // field w of the first arc (u(s) = sin(pi s / 6) along the cable), w^T S w against (T w)^T A (T w), A the matrix
    // on the second arc. T turns the elements' relative positions, so the ratio is that of the change of shape alone
    // and does not depend on the mesh (measured 0.9784 on 36, 300, 3000 and 30,000 elements, within 2e-5); turning
    // the positions node by node carries the first arc's curvature into the relative positions, which the bending
    // stiffness of elements short against the diameter resists the more the shorter they are (measured 1.00015 on
    // 36 elements, 1.013 on 300, 2.33 on 3000, 134 on 30,000; on the refined 3 m cable of 1e5 elements, 14 steps after
    // a fresh matrix, it made the turned matrix 24 % too soft on Newton's correction, which then overshot by 30 %).
    // Bounds: the shape's own 2.2 % with 40 % to spare; the two meshes 50 times the measured difference apart; the
    // node-by-node turn's error on 3000 elements at 40 % of what was measured.
    const auto section = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
    const double h = 2.5e-4, beta = 0.3025, gamma = 0.6, k_from = 0.2, k_to = 0.3;
    const auto ratios = [&](int elements) {
        problem_type cable(aancf::line_mesh<double>(3.0, elements), section, {}, vec2(0, -9.81));
        cable.add_constraint(aancf::clamped_node<double>(cable.mesh().node_at(0).id, {0, 0}, {1, 0}));
        const Eigen::VectorXd q_from = arc(elements, 3.0, k_from), q_to = arc(elements, 3.0, k_to);
        const Eigen::VectorXd rest = Eigen::VectorXd::Zero(q_from.size());
        const auto matrix_at = [&](const Eigen::VectorXd& q) {
            Eigen::SparseMatrix<double> A = cable.iteration_matrix_pattern(false);
            Eigen::VectorXd forces;
            cable.forces_and_iteration_matrix(0.0, q, rest, 1 / 0.9, gamma * h, beta * h * h, false, forces, A);
            return A;
        };
        const Eigen::SparseMatrix<double> S = matrix_at(q_from), A = matrix_at(q_to);
        Eigen::VectorXd w = rest, node_by_node = rest;
        for (int j = 1; j <= elements; ++j) {
            const double s = 3.0 * j / elements, u = std::sin(M_PI * s / 6), du = M_PI / 6 * std::cos(M_PI * s / 6);
            const vec2 t = q_from.segment<2>(4 * j + 2), normal(-t.y(), t.x());
            w.segment<2>(4 * j) = u * t;
            w.segment<2>(4 * j + 2) = du * t + u * k_from * normal;  // d(u t)/ds
            const double turn = (k_to - k_from) * s;
            const Eigen::Matrix2d R = Eigen::Rotation2Dd(turn).toRotationMatrix();
            node_by_node.segment<2>(4 * j) = R * w.segment<2>(4 * j);
            node_by_node.segment<2>(4 * j + 2) = R * w.segment<2>(4 * j + 2);
        }
        Eigen::VectorXd v = w;
        cable.rotate_as_nodes(q_from, q_to, v, false);
        const double old_energy = w.dot(S * w);
        return std::make_pair(v.dot(A * v) / old_energy, node_by_node.dot(A * node_by_node) / old_energy);
    };
    const auto coarse = ratios(300), fine = ratios(3000);
    CAPTURE(coarse.first, coarse.second, fine.first, fine.second);
    CHECK(std::abs(fine.first - coarse.first) < 1e-3);
    CHECK(std::abs(fine.first - 1) < 0.03);
    CHECK(fine.second - 1 > 0.5);
}

TEST_CASE("modified Newton with the kept matrix turned keeps it over the swing of the benchmark",
          "[integrator][newton]") {
    // The paper's benchmark on 36 elements for 1 s at its step: the cable swings through 90 degrees, and a matrix
    // kept unturned stops contracting once the stiff axial direction it was made with (EA/L_e = 1.9e6 N/m, 800 times
    // that with the Kelvin-Voigt damping at this step, against the mass term's 2e6 N/m across) has turned by about
    // a milliradian (THEORY.md section 3.2). Turned, it contracts well for its first tens of steps, where a step
    // needs one correction; later its rate grows, unseen by a step that stops after one correction, and its errors
    // add up, which hht_options::max_kept_steps (16) stops. Measured: turned 4053 Newton iterations, 271
    // factorisations, a Newton error of 1.5e-10 m; unturned (with the limit too) 5301, 328, 9.2e-9 m; turned without
    // the limit 4899, 38, 5.3e-7 m. The bounds leave room for other platforms' round-off and fail if the matrix is
    // not turned or not renewed; 5e-8 m is the Newton error the tolerances allow (the bound of the Newton starts'
    // test below).
    const problem_type cable = benchmark_cable(36);
    aancf::hht_options unturned, unlimited;
    unturned.rotate_kept_matrix = false;
    unlimited.max_kept_steps = 0;
    const auto [turned_state, turned_counters] = benchmark_for_one_second(cable, aancf::hht_options{});
    const auto [unturned_state, unturned_counters] = benchmark_for_one_second(cable, unturned);
    const auto [unlimited_state, unlimited_counters] = benchmark_for_one_second(cable, unlimited);
    const state_type reference = benchmark_for_one_second(cable, converged_newton()).first;
    const double turned_error = largest_position_error(cable, turned_state, reference),
                 unturned_error = largest_position_error(cable, unturned_state, reference),
                 unlimited_error = largest_position_error(cable, unlimited_state, reference);
    CAPTURE(turned_counters.newton_iterations, turned_counters.factorizations, unturned_counters.newton_iterations,
            unturned_counters.factorizations, unlimited_counters.newton_iterations, unlimited_counters.factorizations,
            turned_error, unturned_error, unlimited_error);
    CHECK(turned_counters.newton_iterations < 0.85 * double(unturned_counters.newton_iterations));
    CHECK(turned_counters.factorizations < unturned_counters.factorizations);
    CHECK(turned_error < 5e-8);
    CHECK(unturned_error < 5e-8);
    // without the limit the turned matrix serves for hundreds of steps, and its errors add up
    CHECK(2 * unlimited_counters.factorizations < turned_counters.factorizations);
    CHECK(unlimited_error > 10 * turned_error);
}

namespace {
/// Newton's tests as hht_index3 calls them in an iteration: the residual test (which these cases keep failing), then
/// the verdict on iteration k's correction of `increment` [m], made with a fresh matrix or not; the measured rate is
/// carried from call to call as the stepper carries it.
struct newton_judge {
    aancf::newton_convergence& convergence;
    double contraction = 1;
    aancf::newton_verdict operator()(int k, double increment, bool fresh_matrix) {
        REQUIRE_FALSE(convergence.accepts_residual(k, 1.0, 1.0, 0.0));
        return convergence.judge(k, increment, 1.0, fresh_matrix, contraction);
    }
};
}  // namespace

TEST_CASE("modified Newton measures a matrix's rate only between two of its own corrections", "[integrator][newton]") {
    // A kept matrix's correction of 1e-6 m, then a fresh matrix's of 0.9e-6 m (more than contraction_limit = 0.25
    // times it: a slow rate were it one matrix's), then that matrix's next of 0.5e-6 m (its own rate 0.56): the
    // fresh one goes on; its second, judged against its first, asks for a refresh.
    aancf::hht_options o;
    o.update = aancf::jacobian_update::when_slow;
    aancf::newton_convergence c(o);
    newton_judge judge{c};
    using v = aancf::newton_verdict;
    c.begin_step();
    CHECK(judge(0, 1e-6, false) == v::iterate);
    CHECK(judge(1, 0.9e-6, true) == v::iterate);
    CHECK(judge(2, 0.5e-6, false) == v::refresh);
    // a kept matrix's own slow rate is refreshed as before
    c.begin_step();
    CHECK(judge(0, 1e-6, false) == v::iterate);
    CHECK(judge(1, 0.9e-6, false) == v::refresh);
}

TEST_CASE("modified Newton undoes a reused matrix's correction that grew by more than divergence_growth",
          "[integrator][newton]") {
    // A fresh matrix's correction of 1e-6 m; that matrix's next of 1.5e-6 m grew, but by less than divergence_growth
    // = 2: a refresh at the corrected iterate. From 1e-6 m again, a reused correction of 3e-6 m: undone (retract), and
    // the next correction, of a matrix made at the iterate before it, is judged against the 1e-6 m that led there.
    aancf::hht_options o;
    o.update = aancf::jacobian_update::when_slow;
    REQUIRE(o.divergence_growth == 2);
    aancf::newton_convergence c(o);
    newton_judge judge{c};
    using v = aancf::newton_verdict;
    c.begin_step();
    CHECK(judge(0, 1e-6, true) == v::iterate);
    CHECK(judge(1, 1.5e-6, false) == v::refresh);
    c.begin_step();
    CHECK(judge(0, 1e-6, true) == v::iterate);
    CHECK(judge(1, 3e-6, false) == v::retract);
    // a fresh correction of 2.5e-6 m: more than twice the 1e-6 m before the undone one, so it counts as a growth
    // from a fresh matrix (against the undone 3e-6 m it would not); a second such growth ends the attempt
    CHECK(judge(2, 2.5e-6, true) == v::refresh);
    CHECK(judge(3, 6e-6, true) == v::diverges);
    // full Newton (a matrix made at every iterate) never retracts: its growths are judged by the divergence test
    o.update = aancf::jacobian_update::every_iteration;
    aancf::newton_convergence full(o);
    newton_judge judge_full{full};
    full.begin_step();
    CHECK(judge_full(0, 1e-6, true) == v::iterate);
    CHECK(judge_full(1, 3e-6, true) == v::iterate);
}

TEST_CASE("hht_index3 rejects bad parameters and states", "[integrator][errors]") {
    SECTION("alpha outside [-1/3, 0]") {
        const double alpha = GENERATE(0.5, 1e-3, -0.34, -1.0, std::numeric_limits<double>::quiet_NaN());
        CAPTURE(alpha);
        REQUIRE_THROWS_AS(stepper_type(options_with(alpha)), std::invalid_argument);
        REQUIRE_THROWS_WITH(stepper_type(options_with(alpha)), Catch::Contains("alpha"));
    }
    SECTION("the ends of [-1/3, 0] are allowed") {
        REQUIRE_NOTHROW(stepper_type(options_with(0.0)));
        REQUIRE_NOTHROW(stepper_type(options_with(-1.0 / 3)));
    }
    SECTION("other options") {
        aancf::hht_options o;
        o.max_iterations = 0;
        REQUIRE_THROWS_WITH(stepper_type(o), Catch::Contains("max_iterations"));
        o = {};
        o.max_halvings = -1;
        REQUIRE_THROWS_WITH(stepper_type(o), Catch::Contains("max_halvings"));
        o = {};
        o.constraint_tolerance = 0;
        REQUIRE_THROWS_WITH(stepper_type(o), Catch::Contains("constraint_tolerance"));
        for (const double growth : {1.0, 0.5, std::numeric_limits<double>::quiet_NaN()}) {
            o = {};
            o.divergence_growth = growth;
            REQUIRE_THROWS_WITH(stepper_type(o), Catch::Contains("divergence_growth"));
        }
    }
    const problem_type cable = benchmark_cable(6);
    stepper_type stepper;
    SECTION("a state with NaN or infinity") {
        const double bad = GENERATE(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity());
        const int where = GENERATE(0, 1, 2);  // q, q_dot, t
        CAPTURE(bad, where);
        state_type state = released_at_rest(cable);
        if (where == 0) state.q(5) = bad;
        if (where == 1) state.q_dot(9) = bad;
        if (where == 2) state.t = bad;
        REQUIRE_THROWS_AS(stepper.initialize(cable, state), std::invalid_argument);
        const char* named = where == 2 ? "t " : where == 0 ? "q " : "q_dot";  // "state.q contains NaN ..."
        REQUIRE_THROWS_WITH(stepper.initialize(cable, state), Catch::Contains(named));
    }
    SECTION("a state of the wrong size") {
        state_type state = released_at_rest(cable);
        state.q.conservativeResize(state.q.size() - 4);
        REQUIRE_THROWS_AS(stepper.initialize(cable, state), std::invalid_argument);
    }
    SECTION("a non-positive step") {
        state_type state = released_at_rest(cable);
        stepper.initialize(cable, state);
        const double h = GENERATE(0.0, -1e-3, std::numeric_limits<double>::quiet_NaN());
        REQUIRE_THROWS_AS(stepper.try_step(cable, state, h), std::invalid_argument);
        REQUIRE_THROWS_WITH(stepper.try_step(cable, state, h), Catch::Contains("h"));
    }
    SECTION("a step on another problem, even one of the same size and state") {
        const problem_type other = benchmark_cable(6);
        state_type state = released_at_rest(cable);
        stepper.initialize(cable, state);
        REQUIRE_THROWS_AS(stepper.try_step(other, state, 1e-3), std::logic_error);
        REQUIRE_THROWS_WITH(stepper.try_step(other, state, 1e-3), Catch::Contains("another problem"));
        REQUIRE_NOTHROW(stepper.try_step(cable, state, 1e-3));  // the problem it was initialised on
    }
    SECTION("a step on a changed topology without initialize()") {
        problem_type changing = benchmark_cable(6);
        state_type state = released_at_rest(changing);
        stepper.initialize(changing, state);
        changing.divide(2);
        REQUIRE_THROWS_AS(stepper.try_step(changing, state, 1e-3), std::logic_error);
    }
}

TEST_CASE("a step that cannot converge is rejected and leaves the state unchanged", "[integrator][errors]") {
    // One Newton iteration allowed and a zero increment tolerance: the one correction cannot pass the
    // increment test (it would have to be exactly zero) nor be at round-off (the state is moving, so it is
    // ~1e-9 m), so every attempt fails, whatever the step size.
    aancf::hht_options o;
    o.max_iterations = 1;
    o.increment_abs = 0;
    o.increment_rel = 0;
    o.max_halvings = 2;
    const problem_type cable = benchmark_cable(6);
    stepper_type stepper(o);
    state_type state = released_at_rest(cable);
    // Take the state off its rest position first with a normal stepper, so that it is not trivially zero.
    {
        stepper_type normal;
        normal.initialize(cable, state);
        for (int k = 0; k < 20; ++k) normal.advance(cable, state, 2.5e-4);
        stepper.initialize(cable, state);
    }
    const state_type before = state;

    SECTION("try_step") {
        const aancf::step_result result = stepper.try_step(cable, state, 2.5e-4);
        INFO("[rejected step] " << result.reason << "; correction " << result.increment << " m");
        CHECK_FALSE(result.converged);
        CHECK(result.iterations == 1);
        // the premise above: the correction was not at round-off (64 eps |q| ~ 4e-14 m here)
        CHECK(result.increment > 1e-13);
        CHECK_FALSE(result.reason.empty());
        CHECK(result.residual > 0);
        CHECK(stepper.counters().rejected_steps == 0);  // counted by advance(), not by try_step()
    }
    SECTION("advance throws step_failure naming time, step, residual and iterations") {
        std::string message;
        try {
            stepper.advance(cable, state, 2.5e-4);
        } catch (const aancf::step_failure& failure) {
            message = failure.what();
        }
        INFO(message);
        REQUIRE_FALSE(message.empty());  // empty if nothing (or something else) was thrown
        CHECK_THAT(message, Catch::Contains("t ="));
        CHECK_THAT(message, Catch::Contains("h ="));
        CHECK_THAT(message, Catch::Contains("residual"));
        CHECK_THAT(message, Catch::Contains("iterations"));
        // the full step, its half and its quarter (max_halvings = 2) were each rejected once
        CHECK(stepper.counters().rejected_steps == 3);
    }
    // Either way: bit for bit the state the attempt started from, and no step counted.
    CHECK(state.t == before.t);
    CHECK(state.q == before.q);
    CHECK(state.q_dot == before.q_dot);
    CHECK(state.q_ddot == before.q_ddot);
    CHECK(state.lambda == before.lambda);
    CHECK(stepper.counters().steps == 0);
}

TEST_CASE("a diverging Newton iteration is abandoned after a few iterations", "[integrator][errors]") {
    // The 3 m cable on 1e4 elements (element length 0.3 mm) released with a step of 3e-2 s, 120x the
    // benchmark's: the first step's Newton iteration runs away (its correction grows by orders of magnitude per
    // iteration, with fresh matrices). Without the divergence test it would use all max_iterations = 12
    // iterations, each with a new tangent and factorisation, and fail anyway (checked below with the test
    // disabled). Measured, the corrections: 4.6e-3 (fresh), 2.4e-4 (kept), 5.3e-3 (kept, grew), 1.5 (fresh,
    // grew), 2.5e7 m (fresh, grew): the test stops at the second growth in a row from fresh matrices, the
    // fifth iteration (a growth from a kept matrix does not count, hht_options::divergence_growth).
    const problem_type cable = benchmark_cable(10000);
    const auto first_step = [&](double growth) {
        aancf::hht_options o;
        o.divergence_growth = growth;
        aancf::hht_index3<aancf::chain_solver> stepper(o);
        state_type state = released_at_rest(cable);
        stepper.initialize(cable, state);
        const state_type before = state;
        const aancf::step_result result = stepper.try_step(cable, state, 3e-2);
        CHECK(state.t == before.t);  // a rejected attempt leaves the state alone
        CHECK(state.q == before.q);
        return result;
    };
    const aancf::step_result detected = first_step(2);
    INFO("[diverging step] " << detected.reason << " after " << detected.iterations << " iterations");
    CHECK_FALSE(detected.converged);
    CHECK_THAT(detected.reason, Catch::Contains("diverges"));
    CHECK(detected.iterations <= 5);
    const aancf::step_result undetected = first_step(std::numeric_limits<double>::infinity());
    CHECK_FALSE(undetected.converged);
    CHECK(undetected.iterations == 12);
    CHECK(undetected.increment > 1.0);  // its last correction is still metres: it was nowhere near converging
}

TEST_CASE("both predictor choices reach the same state on a finely meshed cable", "[integrator][predictor]") {
    // The 3 m cable on 1e4 elements, 20 steps of 2.5e-4 s after the release (the clamp's boundary layer), with
    // one guess of the Newton start for all coordinates and with each coordinate's own guess (how many
    // factorisations each needs there is measured by bench/stepper_bench). Both solve the same equations, so
    // they end where the Newton tolerance allows: each step within 1e-12 + 3e-13 x 3 = 1.9e-12 m, and an error
    // a step leaves moves the later ones through the velocity it implies (gamma/(beta h) = 8e3 /s times it,
    // over the 5 ms left: x40), so within 20 x 1.9e-12 x 40 = 1.5e-9; the bound 5e-9 leaves room for the
    // coordinates' norm used here, whose slopes have no length scale (measured 4.3e-11, a slope). In the
    // coordinates' norm (hht_options::correction) the per-coordinate start's jagged guesses show at once.
    const problem_type cable = benchmark_cable(10000);
    const auto run = [&](aancf::predictor_choice choice) {
        aancf::hht_options o;
        o.predictor = choice;
        o.correction = aancf::correction_norm::coordinates;
        aancf::hht_index3<aancf::chain_solver> stepper(o);
        state_type state = released_at_rest(cable);
        stepper.initialize(cable, state);
        for (int k = 1; k <= 21; ++k) stepper.advance(cable, state, k * 2.5e-4 - state.t);
        return std::make_pair(state, stepper.counters().rejected_steps);
    };
    const auto [global_state, global_rejected] = run(aancf::predictor_choice::global);
    const auto [local_state, local_rejected] = run(aancf::predictor_choice::per_coordinate);
    CHECK(global_rejected == 0);
    CHECK(local_rejected == 0);
    CHECK(global_state.t == local_state.t);
    const double difference = (global_state.q - local_state.q).lpNorm<Eigen::Infinity>();
    CAPTURE(difference);
    CHECK(difference < 5e-9);
}

TEST_CASE("the fitted Newton start has one and then two terms in the first steps after a start",
          "[integrator][predictor]") {
    // The 3 m cable on 3e4 elements, released at rest. After the first step only q_dd,0 is kept besides the
    // converged q_dd,1, so the fit is w_0 q_dd,n alone; after the second it has the difference term too; from
    // the third on all three. (The weights of the missing terms are exactly 0: their columns are zero.) Each
    // is at least as close as the guesses it replaces (hold and stiff, then the line as well); how many Newton
    // iterations that saves is measured by bench/stepper_bench. The 20 steps after the first are not rejected.
    const problem_type cable = benchmark_cable(30000);
    aancf::hht_options o;
    o.start_ramp = 0;  // the first step is one step (the ramp's sub-steps would be the history)
    aancf::hht_index3<aancf::chain_solver> stepper(o);
    state_type state = released_at_rest(cable);
    stepper.initialize(cable, state);
    const auto all_fitted = [&] {
        const auto& p = stepper.history().predictor;
        return std::all_of(p.begin(), p.end(), [](auto c) { return c == aancf::acceleration_predictor::fitted; });
    };
    stepper.advance(cable, state, 2.5e-4);
    CHECK(all_fitted());
    CHECK(stepper.history().fitted_weights[1] == 0);
    CHECK(stepper.history().fitted_weights[2] == 0);
    stepper.advance(cable, state, 2.5e-4);
    CHECK(all_fitted());
    CHECK(stepper.history().fitted_weights[1] != 0);
    CHECK(stepper.history().fitted_weights[2] == 0);
    stepper.advance(cable, state, 2.5e-4);
    CHECK(all_fitted());
    CHECK(stepper.history().fitted_weights[2] != 0);
    for (int k = 4; k <= 21; ++k) stepper.advance(cable, state, k * 2.5e-4 - state.t);
    CHECK(all_fitted());
    CHECK(stepper.counters().rejected_steps == 0);
    CHECK(stepper.counters().steps == 21);
}

TEST_CASE("the extrapolated Newton starts are exact for accelerations linear and quadratic in time",
          "[integrator][predictor]") {
    // The guesses of q_dd(t_n + h) from q_dd at t_n, t_n - h_1 and t_n - h_1 - h_2 (detail::
    // extrapolation_coefficients_for), on steps equal and unequal, growing and shrinking. Exactness to
    // round-off: the values are O(10) and the coefficients at most O(10) (h / h_1 <= 2.5), so 1e-12 relative is
    // some 50 ulps of the sums.
    const std::vector<std::array<double, 3>> steps{{2.5e-4, 2.5e-4, 2.5e-4},
                                                   {2.5e-4, 1.25e-4, 2.5e-4},
                                                   {1e-3, 4e-4, 7e-4},
                                                   {0.3, 1.0, 2.0},
                                                   {2.5e-4, 2.5e-4, 1e-5}};
    for (const auto& step : steps) {
        const double h = step[0], h_1 = step[1], h_2 = step[2];  // (C++17 lambdas cannot capture structured bindings)
        CAPTURE(h, h_1, h_2);
        const double scale = h + h_1 + h_2;  // the samples' span, so that the polynomials stay O(10)
        const auto quadratic = [&](double t) { return 1.7 - 4.1 * (t / scale) + 9.3 * (t / scale) * (t / scale); };
        const auto linear = [&](double t) { return -2.2 + 6.4 * (t / scale); };
        const aancf::detail::extrapolation_coefficients c = aancf::detail::extrapolation_coefficients_for(h, h_1, h_2);
        const auto parabola = [&](const auto& f) {
            return f(0) + c.c1 * (f(0) - f(-h_1)) + c.c2 * (f(-h_1) - f(-h_1 - h_2));
        };
        CHECK(std::abs(parabola(quadratic) - quadratic(h)) <= 1e-12 * 10);
        CHECK(std::abs(parabola(linear) - linear(h)) <= 1e-12 * 10);
        CHECK(std::abs(linear(0) + c.ratio * (linear(0) - linear(-h_1)) - linear(h)) <= 1e-12 * 10);
        // the line is not exact for the parabola (the test above is not a tautology): off by f'' h (h + h_1) / 2
        const double curvature_term = 2 * 9.3 / (scale * scale) * h * (h + h_1) / 2;
        CHECK(std::abs(quadratic(0) + c.ratio * (quadratic(0) - quadratic(-h_1)) - quadratic(h)) ==
              Approx(curvature_term).epsilon(1e-9));
    }
    // equal steps: 3 q_dd,n - 3 q_dd,n-1 + q_dd,n-2, exactly (powers of two of the step are exact)
    const aancf::detail::extrapolation_coefficients equal =
        aancf::detail::extrapolation_coefficients_for(0.25, 0.25, 0.25);
    CHECK(equal.ratio == 1);
    CHECK(equal.c1 == 2);
    CHECK(equal.c2 == -1);
    // no older step: the line only
    const aancf::detail::extrapolation_coefficients line = aancf::detail::extrapolation_coefficients_for(0.5, 0.25, 0);
    CHECK(line.ratio == 2);
    CHECK(line.c1 == 0);
    CHECK(line.c2 == 0);
}

TEST_CASE("the fitted Newton start is the least-squares combination of the last three accelerations",
          "[integrator][predictor]") {
    // detail::fit_extrapolation_weights on 400 coordinates of O(1). (1) A target that is an exact combination
    // w_0 a + w_1 (a - p) + w_2 (p - o) gives back its weights and a zero error, to round-off: the scaled
    // normal equations of three well-separated columns lose a few digits at most (1e-10 relative). (2) With a
    // target off the span, the fit's error is at most that of every single guess the stepper could take
    // (each is a combination in the span), and its residual is orthogonal to the three columns (the normal
    // equations hold to round-off, 1e-10 of the norms' product). (3) A zero column (an acceleration held constant) gets
    // the weight 0.
    const Eigen::Index n = 400;
    Eigen::VectorXd a(n), p(n), o(n), noise(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const double x = 0.01 * static_cast<double>(i);
        o(i) = std::sin(3 * x) + 0.3 * std::cos(17 * x);
        p(i) = std::sin(3 * x + 0.2) - 0.25 * std::cos(17 * x);
        a(i) = std::sin(3 * x + 0.4) + 0.2 * std::cos(17 * x);
        noise(i) = std::cos(41 * x + 0.1 * x * x);
    }
    const std::array<double, 3> w{0.9, 1.7, -0.6};
    const Eigen::VectorXd exact = w[0] * a + w[1] * (a - p) + w[2] * (p - o);
    const auto residual_of = [&](const Eigen::VectorXd& target, const aancf::detail::extrapolation_fit& f) {
        return Eigen::VectorXd(target - f.weights[0] * a - f.weights[1] * (a - p) - f.weights[2] * (p - o));
    };
    const aancf::detail::extrapolation_fit fit = aancf::detail::fit_extrapolation_weights(exact, a, p, o);
    REQUIRE(fit.valid);
    for (int j = 0; j < 3; ++j) CHECK(fit.weights[j] == Approx(w[j]).epsilon(1e-10));
    CHECK(residual_of(exact, fit).squaredNorm() <= 1e-20 * exact.squaredNorm());

    const Eigen::VectorXd target = exact + 0.1 * noise;
    const aancf::detail::extrapolation_fit noisy = aancf::detail::fit_extrapolation_weights(target, a, p, o);
    REQUIRE(noisy.valid);
    const double beta = 0.3025;  // alpha = -0.1
    const aancf::detail::extrapolation_coefficients c = aancf::detail::extrapolation_coefficients_for(1, 1, 1);
    const std::vector<Eigen::VectorXd> guesses{a, a + c.ratio * (a - p), -(1 - 2 * beta) / (2 * beta) * a,
                                               a + c.c1 * (a - p) + c.c2 * (p - o)};
    const Eigen::VectorXd residual = residual_of(target, noisy);
    for (const Eigen::VectorXd& guess : guesses) CHECK(residual.squaredNorm() <= (target - guess).squaredNorm());
    for (const Eigen::VectorXd& column : {Eigen::VectorXd(a), Eigen::VectorXd(a - p), Eigen::VectorXd(p - o)})
        CHECK(std::abs(residual.dot(column)) <= 1e-10 * residual.norm() * column.norm());

    const aancf::detail::extrapolation_fit held = aancf::detail::fit_extrapolation_weights(2 * a, a, a, a);
    REQUIRE(held.valid);
    CHECK(held.weights[0] == Approx(2).epsilon(1e-14));
    CHECK(held.weights[1] == 0);
    CHECK(held.weights[2] == 0);
}

TEST_CASE("every Newton start and correction norm converges to the benchmark's state within the tolerance",
          "[integrator][predictor][contraction]") {
    // The paper's benchmark on 36 elements for 1 s (4000 steps of 2.5e-4 s), modified Newton at the default
    // tolerances, with each Newton start (the line only, the parabola added, hht_options::quadratic_predictor,
    // and the fitted guess added too, hht_options::fitted_predictor, the default) and, with the line, each
    // correction norm (hht_options::correction), against a run converged far below the tolerance (full Newton,
    // 1e-15). The starts and norms change how many iterations a step takes (bench/stepper_bench measures them
    // side by side), not what it converges to: every run ends within the Newton error that the tolerances
    // allow. The bound, 5e-8 m, is 1/10 of the time-step error (5e-7 m at this step) that
    // hht_options::increment_abs is argued from; measured 1.3e-8 to 2.6e-8 m (the fitted start errs the same
    // way from step to step, so its steps' errors add up more coherently than the others'). No step may be
    // rejected (benchmark_for_one_second checks it).
    const problem_type cable = benchmark_cable(36);
    aancf::hht_options quadratic;
    quadratic.fitted_predictor = false;
    aancf::hht_options linear = quadratic;
    linear.quadratic_predictor = false;
    aancf::hht_options coordinates = linear;
    coordinates.correction = aancf::correction_norm::coordinates;
    const state_type reference = benchmark_for_one_second(cable, converged_newton()).first;
    for (const auto& [name, options] :
         std::vector<std::pair<std::string, aancf::hht_options>>{{"fitted (default)", aancf::hht_options{}},
                                                                 {"quadratic", quadratic},
                                                                 {"linear", linear},
                                                                 {"linear, coordinates' norm", coordinates}}) {
        const state_type state = benchmark_for_one_second(cable, options).first;
        const double error = largest_position_error(cable, state, reference);
        CAPTURE(name, error);
        CHECK(state.t == reference.t);
        CHECK(error < 5e-8);
    }
}

TEST_CASE("the run counters are consistent", "[integrator][counters]") {
    // 400 steps of 2.5e-4 s of the benchmark (6 elements) on a fixed mesh, with full and modified Newton.
    const auto update = GENERATE(aancf::jacobian_update::every_iteration, aancf::jacobian_update::when_slow);
    const bool full = update == aancf::jacobian_update::every_iteration;
    CAPTURE(full);
    const problem_type cable = benchmark_cable(6);
    stepper_type stepper(options_with(-0.1, update));
    state_type state = released_at_rest(cable);
    stepper.initialize(cable, state);
    integrate(stepper, cable, state, 0.1, 2.5e-4, [](const state_type&) {});
    const auto& c = stepper.counters();
    INFO("[counters] " << (full ? "full" : "modified") << " Newton: steps " << c.steps << ", rejected "
                       << c.rejected_steps << ", iterations " << c.newton_iterations << ", factorizations "
                       << c.factorizations << ", symbolic " << c.symbolic_analyses << ", forces " << c.force_evaluations
                       << ", jacobians " << c.jacobian_evaluations);
    CHECK(c.steps == 400 + 20);  // the first step a ramp of 21 (hht_options::start_ramp)
    CHECK(c.rejected_steps == 0);
    CHECK(c.symbolic_analyses == 1);        // one fixed mesh: one symbolic analysis, in initialize()
    CHECK(c.newton_iterations >= c.steps);  // a step is accepted only after at least one correction
    CHECK(c.factorizations >= 1);
    CHECK(c.factorizations <= c.newton_iterations + 1);        // at most one per iteration, plus initialize()'s
    CHECK(c.factorizations <= c.jacobian_evaluations);         // every factorisation of a freshly evaluated matrix
    CHECK(c.force_evaluations >= c.newton_iterations);         // every correction needs a residual
    if (!full) CHECK(c.factorizations < c.newton_iterations);  // modified Newton does reuse factorisations
    // initialize() again (as after a mesh change) repeats the symbolic analysis
    stepper.initialize(cable, state);
    CHECK(c.symbolic_analyses == 2);
}

TEST_CASE("a prescribed node follows its path at every step", "[integrator][constraints]") {
    // The benchmark cable (6 elements, C = 0.1 s, alpha = -0.1, dt = 2.5e-4 s, 0.3 s) with its root driven
    // along r(t) = a (1 - cos w t) (1, 1/2), a = 5 cm, w = 4 pi rad/s (r(0) = 0 and r'(0) = 0, so the
    // rest state is consistent). Newton accepts a step after an iterate with |Phi| <= 1e-11 m and a
    // correction that makes this linear constraint exact, so 1e-10 m holds unless a step is accepted
    // unconverged or the path is evaluated at the wrong time (a lag of one step would be ~1e-4 m).
    const double a = 0.05, w = 4 * pi;
    const vec2 direction(1, 0.5);
    problem_type cable(aancf::line_mesh<double>(3.0, 6),
                       aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1), {}, vec2(0, -9.81));
    auto path = [=](double t) -> vec2 { return a * (1 - std::cos(w * t)) * direction; };
    auto acceleration = [=](double t) -> vec2 { return a * w * w * std::cos(w * t) * direction; };
    cable.add_constraint(aancf::prescribed_node<double>(cable.mesh().node_at(0).id, path, acceleration));
    stepper_type stepper(options_with(-0.1));
    state_type state = released_at_rest(cable);
    stepper.initialize(cable, state);
    double worst = 0, farthest = 0;
    integrate(stepper, cable, state, 0.3, 2.5e-4, [&](const state_type& s) {
        worst = std::max(worst, (s.q.segment<2>(0) - path(s.t)).lpNorm<Eigen::Infinity>());
        farthest = std::max(farthest, s.q.segment<2>(0).norm());
    });
    INFO("[prescribed] max |r_0 - r(t)| " << worst << " m over a path reaching " << farthest << " m");
    CHECK(worst <= 1e-10);
    CHECK(farthest > 0.1);  // the node did travel: 2 a |(1, 1/2)| = 0.11 m at w t = pi
}

TEST_CASE("a tip mass adds the beam-theory deflection of a cantilever", "[integrator][physics][loads]") {
    // Steel cantilever L = 1 m, d = 2 cm (EI = 1571 N m^2, rho A g = 24.0 N/m), 8 elements, with and without
    // a 2 kg point mass at the tip, brought to rest by dynamic relaxation: Kelvin-Voigt C = 0.05 s (about
    // critical for the first mode, omega_1 ~ 43 rad/s with the mass; the higher modes decay at ~1/C =
    // 20 /s), alpha = -0.1, dt = 1e-3 s, 1.2 s. Linear beam theory:
    //   own weight   delta_q = rho A g L^4 / (8 EI) = 1.9 mm,   tip load   delta_P = m g L^3 / (3 EI) = 4.2 mm.
    // Cubic Hermite elements give the exact nodal deflections of both; the geometric nonlinearity is of
    // relative size (delta/L)^2 ~ 4e-5 and the residual transient e^-24 ~ 1e-10: 5e-4 is ten times that.
    const double L = 1, m = 2, g = 9.81;
    const auto properties = aancf::cable_properties<double>::circular(2e11, 7800, 0.02, 0.05);
    const double EI = properties.bending_stiffness(), weight = properties.mass_per_length() * g;
    auto static_tip = [&](bool with_mass, double& speed) {
        problem_type beam(aancf::line_mesh<double>(L, 8), properties, {}, vec2(0, -g));
        beam.add_constraint(aancf::clamped_node<double>(beam.mesh().node_at(0).id, {0, 0}, {1, 0}));
        if (with_mass) beam.add_point_mass({beam.mesh().node_at(8).id, m});
        stepper_type stepper(options_with(-0.1));
        state_type state = released_at_rest(beam);
        stepper.initialize(beam, state);
        integrate(stepper, beam, state, 1.2, 1e-3, [](const state_type&) {});
        speed = max_abs(state.q_dot);
        return -tip_position(beam, state)(1);
    };
    double speed_without = 0, speed_with = 0;
    const double without = static_tip(false, speed_without), with = static_tip(true, speed_with);
    const double delta_q = weight * L * L * L * L / (8 * EI), delta_p = m * g * L * L * L / (3 * EI);
    INFO("[tip mass] deflection " << without << " m (beam theory " << delta_q << "), with mass " << with
                                  << " m (beam theory " << delta_q + delta_p << "); final speeds " << speed_without
                                  << ", " << speed_with << " m/s");
    // at rest: the transient is gone (a speed of 1e-6 m/s is ~1e-5 of the peak, below the 5e-4 tested)
    CHECK(speed_without < 1e-6);
    CHECK(speed_with < 1e-6);
    CHECK(without == Approx(delta_q).epsilon(5e-4));
    CHECK(with - without == Approx(delta_p).epsilon(5e-4));
}

TEST_CASE("a tip point force gives the beam-theory deflection of a cantilever", "[integrator][physics][loads]") {
    // The cantilever of the tip-mass test without gravity, loaded by a point force P = 30 N down at the tip and
    // brought to rest the same way: delta = P L^3 / (3 EI) = 6.4 mm. Cubic Hermite elements give this nodal
    // deflection exactly; the geometric nonlinearity is of relative size (delta/L)^2 ~ 4e-5, the residual
    // transient ~1e-10: 5e-4 is ten times that. The force must also point where it is told: no x deflection
    // beyond the nonlinear shortening (delta^2 / L order, < 1e-4 m).
    const double L = 1, P = 30;
    const auto properties = aancf::cable_properties<double>::circular(2e11, 7800, 0.02, 0.05);
    problem_type beam(aancf::line_mesh<double>(L, 8), properties, {}, vec2(0, 0));
    beam.add_constraint(aancf::clamped_node<double>(beam.mesh().node_at(0).id, {0, 0}, {1, 0}));
    beam.add_point_force({beam.mesh().node_at(8).id, [&](double) { return vec2(0, -P); }});
    CHECK(beam.node_carries_attachment(beam.mesh().node_at(8).id));
    stepper_type stepper(options_with(-0.1));
    state_type state = released_at_rest(beam);
    stepper.initialize(beam, state);
    integrate(stepper, beam, state, 1.2, 1e-3, [](const state_type&) {});
    const double delta = P * L * L * L / (3 * properties.bending_stiffness());
    INFO("[tip force] deflection " << -tip_position(beam, state)(1) << " m (beam theory " << delta << ")");
    CHECK(max_abs(state.q_dot) < 1e-6);
    CHECK(-tip_position(beam, state)(1) == Approx(delta).epsilon(5e-4));
    CHECK(std::abs(tip_position(beam, state)(0) - L) < 1e-4);
}

TEST_CASE("run_to takes steps of dt and shortens only the last one to land on the target", "[integrator][simulation]") {
    // The benchmark (6 elements). 0.0105 s is 42 steps of 2.5e-4 s (a whole number within round-off: no
    // sliver step); 0.0106 s is 42 steps and a last one of 1e-4 s. Every step but the last is dt to
    // round-off of t (1e-15 s at t ~ 1e-2 s), and the run ends exactly at the target.
    problem_type cable = benchmark_cable(6);
    stepper_type stepper;
    aancf::simulation sim(cable, stepper, released_at_rest(cable));
    std::vector<double> times{0.0};
    auto record = [&](auto& s) {
        times.push_back(s.state().t);
        return false;
    };
    sim.run_to(0.0105, 2.5e-4, record);
    CHECK(sim.state().t == 0.0105);
    REQUIRE(times.size() == 43);
    sim.run_to(0.0106, 2.5e-4, record);
    CHECK(sim.state().t == 0.0106);
    REQUIRE(times.size() == 44);
    for (std::size_t k = 1; k + 1 < times.size(); ++k) CHECK(times[k] - times[k - 1] == Approx(2.5e-4).margin(1e-15));
    CHECK(times.back() - times[times.size() - 2] == Approx(1e-4).margin(1e-15));
    // the overload without a hook, and a target in the past, which does nothing
    sim.run_to(0.011, 2.5e-4);
    CHECK(sim.state().t == 0.011);
    sim.run_to(0.005, 2.5e-4);
    CHECK(sim.state().t == 0.011);
    // 43 to 0.0106 (the first a ramp of 21 sub-steps, hht_options::start_ramp), then 2.5e-4 and 1.5e-4 to 0.011
    CHECK(stepper.counters().steps == 43 + 20 + 2);
}

TEST_CASE("the damping power of the last force evaluation is the converged state's", "[integrator][energy]") {
    // The stepper's damping_power() comes from its last force evaluation, the converged iterate before its
    // final correction (at most 1e-12 m by the increment test, i.e. ~1e-8 m/s in q_dot at h = 2.5e-4 s):
    // relative to the power of a falling, damped cable (velocities ~1 m/s) that is ~1e-8; 1e-6 bounds it.
    problem_type cable = benchmark_cable(12);
    stepper_type stepper(options_with(-0.1, aancf::jacobian_update::when_slow));
    state_type state = released_at_rest(cable);
    stepper.initialize(cable, state);
    CHECK(stepper.damping_power() == 0);  // at rest
    double largest = 0;
    for (int k = 0; k < 800; ++k) {
        stepper.advance(cable, state, 2.5e-4);
        const double exact = cable.damping_power(state.q, state.q_dot);
        largest = std::max(largest, exact);
        CHECK(stepper.damping_power() == Approx(exact).epsilon(1e-6).margin(1e-9 * largest));
    }
    REQUIRE(largest > 1e-3);  // the damping did work [W]
}

TEST_CASE("a stepper restarted from its saved state continues bit for bit", "[integrator][checkpoint]") {
    // The benchmark cable on 8 elements with the modified Newton iteration (jacobian_update::when_slow), so a
    // factorisation is kept across steps and the restart must refactorise the saved iteration matrix. The
    // stepper's state goes through save_state into a state_writer's bytes and back with load_state into a new
    // stepper, which restarts on the problem at the saved state: every later step is the very same
    // floating-point computation, so the states, the counters and the saved bytes are equal exactly (no
    // tolerance: any difference is a state the checkpoint missed).
    const problem_type cable = benchmark_cable(8);
    aancf::hht_options o;
    o.update = aancf::jacobian_update::when_slow;
    const double h = 2.5e-4;
    aancf::hht_index3<aancf::chain_solver> original(o);
    state_type state = released_at_rest(cable);
    original.initialize(cable, state);
    for (int k = 1; k <= 40; ++k) original.advance(cable, state, k * h - state.t);
    aancf::state_writer out;
    original.save_state(out);
    const state_type at_checkpoint = state;
    for (int k = 41; k <= 80; ++k) original.advance(cable, state, k * h - state.t);

    aancf::hht_index3<aancf::chain_solver> restarted(o);
    aancf::state_reader in(out.bytes(), "stepper state");
    restarted.load_state(in);
    in.expect_end();
    restarted.restart_from_checkpoint(cable, at_checkpoint);
    state_type continued = at_checkpoint;
    for (int k = 41; k <= 80; ++k) restarted.advance(cable, continued, k * h - continued.t);

    CHECK(original.counters().factorizations < original.counters().newton_iterations);  // a factorisation was kept
    CHECK(continued.t == state.t);
    CHECK(continued.q == state.q);
    CHECK(continued.q_dot == state.q_dot);
    CHECK(continued.q_ddot == state.q_ddot);
    CHECK(continued.lambda == state.lambda);
    CHECK(restarted.counters().steps == original.counters().steps);
    CHECK(restarted.counters().factorizations == original.counters().factorizations);
    CHECK(restarted.counters().newton_iterations == original.counters().newton_iterations);
    aancf::state_writer original_end, restarted_end;
    original.save_state(original_end);
    restarted.save_state(restarted_end);
    CHECK(restarted_end.bytes() == original_end.bytes());

    SECTION("a restart needs a loaded state, and a truncated state is refused") {
        aancf::hht_index3<aancf::chain_solver> fresh(o);
        REQUIRE_THROWS_AS(fresh.restart_from_checkpoint(cable, at_checkpoint), std::logic_error);
        const std::string truncated = out.bytes().substr(0, out.bytes().size() - 8);
        aancf::state_reader short_in(truncated, "stepper state");
        REQUIRE_THROWS_AS(fresh.load_state(short_in), aancf::state_stream_error);
    }
}

}  // namespace hht_index3_test
