// Tests of the SUNDIALS IDA reference integrator (include/aancf/integrator/sundials_ida.hpp,
// THEORY.md sections 2-3), and through it of the HHT-I3 stepper:
//   - the cross-check: HHT-I3 (alpha = -0.1 and 0) on the paper's falling cable converges with second
//     order in h to IDA's solution of the index-1 equations, an integrator that shares nothing with it
//     but the problem interface; so HHT integrates the right equations, not merely its own;
//   - the reference itself: without damping it conserves T + U + V to its tolerance and its (linear)
//     supports do not drift; its state carries the index-1 accelerations and multipliers;
//   - the contract: bad input is std::invalid_argument, IDA failures are std::runtime_error naming the
//     SUNDIALS call and its flag.
// Meshes of 6 elements (56 ODE unknowns: the dense difference-quotient Jacobian is what a reference can
// afford at that size), at most 1 s of model time; the file runs in about 2 s at -O2.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "aancf/assembly/cable_problem.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/integrator/sundials_ida.hpp"
#include "aancf/linear_solver/cholmod.hpp"
#include "aancf/loads/added_mass.hpp"
#include "aancf/loads/water.hpp"

namespace {

using vec2 = Eigen::Vector2d;
using problem_type = aancf::cable_problem<>;
using state_type = aancf::dynamic_state<double>;
using reference_type = aancf::ida_reference<problem_type>;

// The paper's cable (THEORY.md section 5): L = 3 m, d = 1 cm, E = 2e9 Pa, rho = 7800 kg/m^3, g = 9.81 m/s^2,
// Kelvin-Voigt C [s], clamped at x = 0 (r = 0, r_x parallel to +x), lying along +x.
problem_type benchmark_cable(int elements, double damping = 0.1) {
    problem_type cable(aancf::line_mesh<double>(3.0, elements),
                       aancf::cable_properties<double>::circular(2e9, 7800, 0.01, damping), {},
                       Eigen::Vector2d(0, -9.81));
    cable.add_constraint(aancf::clamped_node<double>(cable.mesh().node_at(0).id, {0, 0}, {1, 0}));
    return cable;
}

Eigen::VectorXd horizontal(const problem_type& cable) { return cable.straight_configuration({0, 0}, {1, 0}); }
Eigen::VectorXd at_rest(const problem_type& cable) { return Eigen::VectorXd::Zero(cable.dofs()); }
vec2 tip(const problem_type& cable, const Eigen::VectorXd& q) {
    return q.segment<2>(4 * static_cast<Eigen::Index>(cable.mesh().node_count() - 1));
}
double max_abs(const Eigen::VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

// HHT-I3 with full Newton and tolerances 10x below the defaults: the Newton error (<= 1e-13 m per step,
// and far less with full Newton's quadratic convergence, over at most 4000 steps) stays orders below the
// smallest time-step error measured here (8e-9 m).
aancf::hht_options tight_full_newton(double alpha) {
    aancf::hht_options o;
    o.alpha = alpha;
    o.update = aancf::jacobian_update::every_iteration;
    o.increment_abs = o.increment_rel = o.residual_abs = o.residual_rel = 1e-13;
    return o;
}

// The output times of the cross-check: early (the cable still nearly straight), mid-fall, and after the
// swing through the vertical (tip at (-1.2, -2.3) m: large rotations, the nonlinear regime).
constexpr std::array<double, 3> output_times{0.2, 0.5, 1.0};

// HHT-I3 (CHOLMOD Schur solver) from rest in equal steps h; the states at output_times.
std::vector<state_type> hht_run(const problem_type& cable, double alpha, double h) {
    aancf::hht_index3<aancf::cholmod_schur_solver> stepper(tight_full_newton(alpha));
    state_type state{0.0, horizontal(cable), at_rest(cable), {}, {}};
    stepper.initialize(cable, state);
    std::vector<state_type> out;
    long k = 0;
    for (const double t : output_times) {
        const long steps = std::lround(t / h);
        for (++k; k <= steps; ++k) stepper.advance(cable, state, static_cast<double>(k) * h - state.t);
        --k;
        REQUIRE(state.t == Approx(t).margin(1e-12));
        out.push_back(state);
    }
    REQUIRE(stepper.counters().rejected_steps == 0);
    return out;
}

// IDA from rest; the states (with accelerations and multipliers) at output_times.
std::vector<state_type> ida_run(const problem_type& cable, aancf::ida_options options, aancf::ida_statistics& stats) {
    reference_type ida(cable, 0.0, horizontal(cable), at_rest(cable), options);
    std::vector<state_type> out;
    for (const double t : output_times) {
        out.push_back(ida.state_at(t));
        REQUIRE(out.back().t == t);  // IDA stops exactly on t (IDASetStopTime)
    }
    stats = ida.statistics();
    return out;
}

// A cable whose forces fail from t = fail_after on: by throwing, or by returning NaN.
struct failing_cable : problem_type {
    failing_cable(problem_type base, double from, bool throwing)
        : problem_type(std::move(base)), fail_after(from), by_throwing(throwing) {}
    void forces(double t, const vector& q, const vector& q_dot, vector& Q) const {
        problem_type::forces(t, q, q_dot, Q);
        if (t < fail_after) return;
        if (by_throwing) throw std::domain_error("failing_cable: forces refused at t = " + std::to_string(t));
        Q.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    double fail_after;
    bool by_throwing;
};

}  // namespace

TEST_CASE("HHT-I3 converges with second order to the IDA reference", "[sundials][cross-check]") {
    // The falling cable with the paper's damping C = 0.1 s, 6 elements. HHT at h = 1e-3, 5e-4, 2.5e-4 s
    // against IDA; for a second-order method integrating the same equations, |x_h - x_ref| falls by 4 per
    // halving (only if the reference's own error is far below HHT's, checked first).
    const problem_type cable = benchmark_cable(6);

    // The reference: IDA at rtol 1e-12, atol 1e-14. Its error is below the difference to a run at the
    // default tolerances (rtol 1e-10, 100x looser), which must be below 2 % of HHT's smallest error, so
    // that it moves the ratios below by at most ~4 % (4 +- 0.16, inside [3, 5] with room to spare).
    aancf::ida_options tight;
    tight.relative_tolerance = 1e-12;
    tight.absolute_tolerance = 1e-14;
    aancf::ida_statistics tight_stats, default_stats;
    const auto reference = ida_run(cable, tight, tight_stats);
    const auto loose = ida_run(cable, {}, default_stats);

    const std::array<double, 3> steps{1e-3, 5e-4, 2.5e-4};
    // Tip error bounds at h = 2.5e-4 s, per output time: twice the largest of the two alphas measured
    // (8.7e-9, 7.0e-8, 4.6e-7 m at 0.2, 0.5, 1 s with Debian 12's GCC 12, alpha = -0.1; alpha = 0 is
    // 10-30 % smaller). The ratios show these are in the asymptotic range (e = c h^2 to 1 %), so they
    // are HHT's leading error constant: a change of method (gamma, beta, the alpha weighting) or of the
    // equations moves them by far more than 2x, while a different compiler or CHOLMOD ordering only moves
    // round-off (1e-12 m). The 1 s value agrees with hht_options' documented 5e-7 m on 36 elements.
    const std::array<double, 3> tip_bound{2e-8, 1.5e-7, 1e-6};
    std::array<double, 3> reference_error{};
    for (std::size_t i = 0; i < output_times.size(); ++i) {
        reference_error[i] = (tip(cable, reference[i].q) - tip(cable, loose[i].q)).norm();
        INFO("[cross-check] t = " << output_times[i] << " s: reference tip " << tip(cable, reference[i].q).transpose()
                                  << " m, IDA rtol 1e-10 vs 1e-12 " << reference_error[i] << " m");
    }

    for (const double alpha : {-0.1, 0.0}) {
        std::array<std::array<double, 3>, 3> tip_error{}, lambda_error{}, acceleration_error{};  // [time][h]
        for (std::size_t j = 0; j < steps.size(); ++j) {
            const auto run = hht_run(cable, alpha, steps[j]);
            for (std::size_t i = 0; i < output_times.size(); ++i) {
                tip_error[i][j] = (tip(cable, run[i].q) - tip(cable, reference[i].q)).norm();
                lambda_error[i][j] = max_abs(run[i].lambda - reference[i].lambda);
                acceleration_error[i][j] = max_abs(run[i].q_ddot - reference[i].q_ddot);
            }
        }
        for (std::size_t i = 0; i < output_times.size(); ++i) {
            const auto& e = tip_error[i];
            const auto& l = lambda_error[i];
            const auto& a = acceleration_error[i];
            CAPTURE(alpha, output_times[i]);
            INFO("[cross-check] alpha " << alpha << ", t = " << output_times[i] << " s: tip error " << e[0] << ", "
                                        << e[1] << ", " << e[2] << " m (ratios " << e[0] / e[1] << ", " << e[1] / e[2]
                                        << "); lambda " << l[0] / l[1] << ", " << l[1] / l[2] << " (error " << l[2]
                                        << " N of " << max_abs(reference[i].lambda) << "); q_dd " << a[0] / a[1] << ", "
                                        << a[1] / a[2] << " (error " << a[2] << " of " << max_abs(reference[i].q_ddot)
                                        << ")");
            REQUIRE(reference_error[i] < 0.02 * e[2]);
            // Second order in the positions: 4 per halving; [3, 5] leaves room for the O(h^3) term.
            CHECK(e[0] / e[1] > 3);
            CHECK(e[0] / e[1] < 5);
            CHECK(e[1] / e[2] > 3);
            CHECK(e[1] / e[2] < 5);
            CHECK(e[2] < tip_bound[i]);
            // The multipliers (the root's reaction) converge with second order too.
            CHECK(l[0] / l[1] > 3);
            CHECK(l[1] / l[2] > 3);
            // The accelerations converge: with second order for alpha = 0; for alpha < 0 only with first,
            // as HHT's q_dd,n+1 approximates q_dd(t_n+1 + alpha h) (measured: the error is alpha h times
            // the jerk to 1 %), which is the method's property, not an error of the implementation.
            if (alpha == 0) {
                CHECK(a[0] / a[1] > 3);
                CHECK(a[1] / a[2] > 3);
            } else {
                CHECK(a[0] / a[1] > 1.6);
                CHECK(a[1] / a[2] > 1.6);
            }
        }
    }
}

TEST_CASE("the IDA reference conserves energy without damping and its supports do not drift", "[sundials][energy]") {
    // The falling cable without damping (C = 0), 6 elements, 0.2 s, sampled every 1 ms. T + U + V is then
    // constant for the exact solution (THEORY.md section 2). IDA's local error is held below rtol |y| +
    // atol = 1e-10 m (or m/s) per step; over its ~7000 steps such errors, accumulating randomly, stay near
    // 1e-8 of the state and so of the energy: the bound is 1e-8 of the largest |V| (measured: 7e-13,
    // IDA's errors stay far inside its tolerance).
    const problem_type cable = benchmark_cable(6, 0.0);
    reference_type ida(cable, 0.0, horizontal(cable), at_rest(cable));
    Eigen::VectorXd q = horizontal(cable), v = at_rest(cable);
    auto mechanical_energy = [&](const problem_type& p) {
        return p.kinetic_energy(v) + p.strain_energy(q) + p.gravity_potential(q);
    };
    const double initial = mechanical_energy(cable);
    double drift = 0, scale = 0, worst_phi = ida.constraint_violation();
    for (int k = 1; k <= 200; ++k) {
        ida.integrate_to(1e-3 * k, q, v);
        drift = std::max(drift, std::abs(mechanical_energy(cable) - initial));
        scale = std::max(scale, std::abs(cable.gravity_potential(q)));
        worst_phi = std::max(worst_phi, ida.constraint_violation());
    }
    const auto stats = ida.statistics();
    INFO("[energy] C = 0: max |E - E0| " << drift << " J = " << drift / scale << " of max |V| " << scale
                                         << " J; max |Phi| " << worst_phi << " m; " << stats.steps << " steps, "
                                         << stats.residual_evaluations << " + " << stats.jacobian_residual_evaluations
                                         << " residuals, order " << stats.last_order << ", last step "
                                         << stats.last_step << " s");
    // The cable fell (free fall is 0.2 m in 0.2 s), so there was energy to conserve.
    REQUIRE(scale > 1.0);
    REQUIRE(cable.kinetic_energy(v) > 1.0);
    CHECK(drift <= 1e-8 * scale);
    // The clamp is linear in q and its rows of the index-1 system give Phi_dd = 0 exactly, so Phi moves only
    // by Newton residuals and round-off (measured 7e-16 m).
    CHECK(worst_phi < 1e-8);
    // The supports are constant rows: the saddle-point matrix was factorised once.
    CHECK(stats.saddle_point_factorizations == 1);

    // The energy test discriminates: with the paper's damping the same run loses far more than the bound.
    const problem_type damped = benchmark_cable(6, 0.1);
    reference_type ida_damped(damped, 0.0, horizontal(damped), at_rest(damped));
    ida_damped.integrate_to(0.2, q, v);
    const double loss = initial - mechanical_energy(damped);
    INFO("[energy] C = 0.1 s: T + U + V lost " << loss << " J by 0.2 s");
    CHECK(loss > 1e4 * 1e-8 * scale);
}

TEST_CASE("the IDA reference's state is the index-1 state", "[sundials][state]") {
    // At t = 0 the accelerations and multipliers are those of HHT's consistent start (the same index-1
    // system, solved by another policy: Eigen's LL^T here, CHOLMOD there), to round-off; later they satisfy
    // the index-1 equations M q_dd + Phi_q^T lambda = Q, Phi_q q_dd = gamma (= 0 for the clamp).
    const problem_type cable = benchmark_cable(6);
    reference_type ida(cable, 0.0, horizontal(cable), at_rest(cable));
    const state_type s0 = ida.state_at(0.0);
    state_type hht{0.0, horizontal(cable), at_rest(cable), {}, {}};
    aancf::hht_index3<aancf::cholmod_schur_solver>().initialize(cable, hht);
    CHECK(max_abs(s0.q_ddot - hht.q_ddot) <= 1e-10 * max_abs(hht.q_ddot));
    CHECK(max_abs(s0.lambda - hht.lambda) <= 1e-10 * max_abs(hht.lambda));

    const state_type s = ida.state_at(0.1);
    REQUIRE(s.t == 0.1);
    REQUIRE(ida.time() == 0.1);
    Eigen::VectorXd Q, phi, Mq;
    Eigen::SparseMatrix<double> G = cable.constraint_jacobian_pattern();
    cable.forces(s.t, s.q, s.q_dot, Q);
    cable.constraints(s.t, s.q, phi, G);
    cable.mass_times(s.q_ddot, Mq);
    const Eigen::VectorXd residual = Mq + G.transpose() * s.lambda - Q;
    CHECK(max_abs(residual) <= 1e-9 * max_abs(Q));
    CHECK(max_abs(G * s.q_ddot) <= 1e-12 * max_abs(s.q_ddot));
    // integrate_to to the current time changes nothing
    Eigen::VectorXd q, v;
    ida.integrate_to(0.1, q, v);
    CHECK(q == s.q);
    CHECK(v == s.q_dot);
    const auto stats = ida.statistics();
    CHECK(stats.steps > 0);
    CHECK(stats.residual_evaluations > stats.steps);
    CHECK(stats.jacobian_evaluations > 0);
}

TEST_CASE("ida_reference rejects bad input", "[sundials][errors]") {
    problem_type cable = benchmark_cable(4);
    const Eigen::VectorXd q0 = horizontal(cable), v0 = at_rest(cable);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    SECTION("a NaN or infinite state") {
        Eigen::VectorXd q = q0, v = v0;
        q(5) = nan;
        REQUIRE_THROWS_AS(reference_type(cable, 0.0, q, v0), std::invalid_argument);
        REQUIRE_THROWS_WITH(reference_type(cable, 0.0, q, v0), Catch::Contains("q0") && Catch::Contains("NaN"));
        v(7) = std::numeric_limits<double>::infinity();
        REQUIRE_THROWS_AS(reference_type(cable, 0.0, q0, v), std::invalid_argument);
        REQUIRE_THROWS_WITH(reference_type(cable, 0.0, q0, v), Catch::Contains("v0"));
        REQUIRE_THROWS_AS(reference_type(cable, nan, q0, v0), std::invalid_argument);
    }
    SECTION("a mass that depends on the configuration (the added mass of water)") {
        problem_type wet = cable;
        const aancf::water<double, 2> sea(1025.0, Eigen::Vector2d(0, -9.81), 10.0);
        wet.add_line_load(aancf::added_mass<double, 2>(sea, 0.01, 1.0, 0.0));
        REQUIRE_THROWS_WITH(reference_type(wet, 0.0, q0, v0), Catch::Contains("depends on its configuration"));
        CHECK_NOTHROW(reference_type(cable, 0.0, q0, v0));  // the dry cable's mass is constant
    }
    SECTION("a state of the wrong size") {
        REQUIRE_THROWS_AS(reference_type(cable, 0.0, q0.head(8), v0), std::invalid_argument);
        REQUIRE_THROWS_WITH(reference_type(cable, 0.0, q0, Eigen::VectorXd::Zero(3)), Catch::Contains("size 3"));
    }
    SECTION("a start off the constraints") {
        Eigen::VectorXd q = q0;
        q(1) = 1e-3;  // the clamped root 1 mm above its support
        REQUIRE_THROWS_AS(reference_type(cable, 0.0, q, v0), std::invalid_argument);
        REQUIRE_THROWS_WITH(reference_type(cable, 0.0, q, v0), Catch::Contains("violates the constraints"));
    }
    SECTION("bad options") {
        aancf::ida_options o;
        o.relative_tolerance = 0;
        REQUIRE_THROWS_WITH(reference_type(cable, 0.0, q0, v0, o), Catch::Contains("relative_tolerance"));
        o = {};
        o.absolute_tolerance = -1;
        REQUIRE_THROWS_WITH(reference_type(cable, 0.0, q0, v0, o), Catch::Contains("absolute_tolerance"));
        o = {};
        o.max_order = 6;
        REQUIRE_THROWS_WITH(reference_type(cable, 0.0, q0, v0, o), Catch::Contains("max_order"));
        o = {};
        o.max_steps = 0;
        REQUIRE_THROWS_AS(reference_type(cable, 0.0, q0, v0, o), std::invalid_argument);
    }
    SECTION("an output time in the past, or NaN") {
        reference_type ida(cable, 0.0, q0, v0);
        Eigen::VectorXd q, v;
        ida.integrate_to(0.01, q, v);
        REQUIRE_THROWS_AS(ida.integrate_to(0.005, q, v), std::invalid_argument);
        REQUIRE_THROWS_AS(ida.integrate_to(nan, q, v), std::invalid_argument);
        CHECK(ida.time() == 0.01);
    }
    SECTION("a mesh change under the reference") {
        reference_type ida(cable, 0.0, q0, v0);
        cable.divide(2);
        Eigen::VectorXd q, v;
        REQUIRE_THROWS_AS(ida.integrate_to(0.01, q, v), std::logic_error);
    }
}

TEST_CASE("ida_reference reports IDA's failures naming the call and the flag", "[sundials][errors]") {
    const problem_type cable = benchmark_cable(4);
    const Eigen::VectorXd q0 = horizontal(cable), v0 = at_rest(cable);
    Eigen::VectorXd q, v;
    SECTION("too much work") {
        // 0.2 s takes ~1000 steps at the default tolerances; 5 are allowed per call
        aancf::ida_options o;
        o.max_steps = 5;
        reference_type ida(cable, 0.0, q0, v0, o);
        REQUIRE_THROWS_AS(ida.integrate_to(0.2, q, v), std::runtime_error);
        REQUIRE_THROWS_WITH(ida.integrate_to(0.2, q, v),
                            Catch::Contains("IDASolve") && Catch::Contains("IDA_TOO_MUCH_WORK"));
        // the state is where IDA stopped, strictly inside the interval, and still usable: the limit is per
        // call, so calling again goes on from there and arrives
        CHECK(ida.time() > 0);
        CHECK(ida.time() < 0.2);
        CHECK(ida.q().allFinite());
        int calls = 2;
        for (; ida.time() < 0.2 && calls < 10000; ++calls) {
            try {
                ida.integrate_to(0.2, q, v);
            } catch (const std::runtime_error&) {}
        }
        CHECK(ida.time() == 0.2);
        CHECK(calls > 100);
        CHECK(ida.statistics().steps > 500);
    }
    SECTION("the problem throws in the residual") {
        const failing_cable failing(cable, 0.01, true);
        aancf::ida_reference<failing_cable> ida(failing, 0.0, q0, v0);
        ida.integrate_to(0.005, q, v);  // fine before the failure
        REQUIRE_THROWS_AS(ida.integrate_to(0.02, q, v), std::runtime_error);
        REQUIRE_THROWS_WITH(ida.integrate_to(0.02, q, v), Catch::Contains("IDASolve") &&
                                                              Catch::Contains("IDA_RES_FAIL") &&
                                                              Catch::Contains("forces refused"));
    }
    SECTION("the forces turn NaN") {
        // A recoverable residual failure: IDA retries with ever smaller steps that creep up to t = 0.01 s
        // until the step limit (2000 here, to keep the test short) stops it; the message says why.
        const failing_cable failing(cable, 0.01, false);
        aancf::ida_options o;
        o.max_steps = 2000;
        aancf::ida_reference<failing_cable> ida(failing, 0.0, q0, v0, o);
        REQUIRE_THROWS_WITH(ida.integrate_to(0.02, q, v), Catch::Contains("IDASolve") && Catch::Contains("flag -") &&
                                                              Catch::Contains("acceleration was not finite"));
        CHECK(ida.time() <= 0.01);
        CHECK(ida.q().allFinite());
    }
}
