// The shipped winch scenarios with a reference of their own: crane_hoist.toml (a payload hoisted while it swings)
// against the variable-length pendulum (l^2 theta')' = -g l sin(theta) (THEORY.md section 11.4), and
// tether_deploy.toml (a tether paid out in still water, in space) against the steady payout's force balance
// T = (w_s - c_t u^2) l + M g (section 11.5), with the same run in the plane.
#include <catch2/catch.hpp>

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "aancf/model/time_function.hpp"
#include "scenario_runner.hpp"

namespace {
constexpr double g = 9.81;

/// crane_hoist.toml's reel-in and its length at t = 0.
const auto hoist_rate = aancf::time_function<double>::smooth_step(1.0, 2.0, 0.0, -0.5);

/// theta(t) of the pendulum of length l(t) = l0 + Int_0^t u, (l^2 theta')' = -g l sin(theta), that is
/// theta'' = -(g/l) sin(theta) - 2 (l'/l) theta', from rest at theta0, at the sorted times `at`.
std::vector<double> hoisted_pendulum(double l0, double theta0, const std::vector<double>& at) {
    namespace odeint = boost::numeric::odeint;
    using state = std::array<double, 2>;  // theta, theta'
    const auto rhs = [l0](const state& y, state& dy, double t) {
        const double l = l0 + hoist_rate.integral(0.0, t), l_dot = hoist_rate(t).value;
        dy[0] = y[1];
        dy[1] = -g / l * std::sin(y[0]) - 2 * l_dot / l * y[1];
    };
    auto stepper = odeint::make_dense_output(1e-11, 1e-11, odeint::runge_kutta_dopri5<state>());
    state y{theta0, 0.0};
    std::vector<double> out;
    odeint::integrate_times(stepper, rhs, y, at.begin(), at.end(), 1e-3,
                            [&](const state& x, double) { out.push_back(x[0]); });
    return out;
}

/// The largest |theta| over the rows with t in [from, to].
double amplitude(const std::vector<double>& t, const std::vector<double>& theta, double from, double to) {
    double largest = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] >= from && t[k] <= to) largest = std::max(largest, std::abs(theta[k]));
    return largest;
}
}  // namespace

TEST_CASE("crane_hoist.toml: the hoisted payload swings as the variable-length pendulum", "[scenario][winch]") {
    const auto run = scenario_runner::run("crane_hoist");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto history = scenario_runner::read_csv(run.folder + "/history.csv");
    const auto t = history.values("t"), x = history.values("tip_x"), y = history.values("tip_y");
    const auto length = history.values("length");
    // the pivot is the winch's exit at the origin; l0 is the free length at the start, stretched
    const double l0 = std::hypot(x[0], y[0]);
    std::vector<double> theta(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) theta[k] = std::atan2(x[k], -y[k]);
    const auto reference = hoisted_pendulum(l0, theta[0], t);
    REQUIRE(reference.size() == t.size());
    double worst = 0, worst_length = 0, worst_model_length = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        worst = std::max(worst, std::abs(theta[k] - reference[k]));
        const double l = l0 + hoist_rate.integral(0.0, t[k]);
        worst_length = std::max(worst_length, std::abs(std::hypot(x[k], y[k]) - l));
        worst_model_length =
            std::max(worst_model_length, std::abs(length[k] - (10.0 + hoist_rate.integral(0.0, t[k]))));
    }
    // the swing's amplitude: released at theta0, the largest |theta| over the last 4 s (about a period at 5 m)
    const double last = amplitude(t, theta, t.back() - 4.0, t.back());
    const double last_ref = amplitude(t, reference, t.back() - 4.0, t.back());
    INFO("theta0 " << theta[0] << " rad, largest |theta - theta_ref| " << worst << " rad, free length off by "
                   << worst_length << " m; amplitude " << theta[0] << " -> " << last << " rad (reference " << last_ref
                   << ")");
    // released straight along the direction 0.2 rad out (history.csv's 12 digits)
    CHECK(std::abs(theta[0] - 0.2) < 1e-10);
    CHECK(worst_model_length <= 1e-9);
    // the free length is the model's plus the stretch (M g cos(theta) + M l theta'^2) l / EA <= 1.1e-3 m, which the
    // release from the unstretched cable overshoots to at most twice that: 2.5e-3 m (measured 1.8e-3 m), 2.5e-4 of
    // l, the ODE's frequency off by half that
    CHECK(worst_length < 2.5e-3);
    // the cable's mass m = rhoA l shifts the frequency by m/(12 M) <= 8.3e-4 relative (THEORY.md section 11.4):
    // over the run's 2.3 swings a phase of 2 pi 2.3 x 8.3e-4 = 0.012 rad, on the amplitude up to 0.33 rad 4e-3
    // rad; with the cable's flexibility, of the same order, 5e-3 rad (measured 2.4e-3 rad)
    CHECK(worst < 5e-3);
    // shortening the pendulum from 10 m to 4.75 m grows the swing (the adiabatic l^(-3/4): 1.75 times; measured
    // 1.65 over the last 4 s), as the ODE's to the phase error's share, 5e-3 rad of 0.33 rad: 2e-2
    CHECK(last / theta[0] > 1.5);
    CHECK(last == Approx(last_ref).epsilon(2e-2));
}

namespace {
/// tether_deploy.toml's payout, its tether and water.
const auto payout_rate = aancf::time_function<double>::smooth_step(1.0, 5.0, 0.0, 1.0);
constexpr double tether_L0 = 50.0, tether_rhoA = 1.5, tip_mass = 50.0, rho_w = 1025.0, d_h = 0.02, C_dt = 0.05;
const double pi = std::acos(-1.0);
const double submerged_weight = (tether_rhoA - rho_w * pi * d_h * d_h / 4) * g;  // w_s [N/m]
const double axial_drag = 0.5 * rho_w * pi * d_h * C_dt;                         // c_t [N s^2/m^3]
}  // namespace

TEST_CASE("tether_deploy.toml: at a steady payout the winch holds the submerged weight less the axial drag",
          "[scenario][winch]") {
    const auto run = scenario_runner::run("tether_deploy");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto history = scenario_runner::read_csv(run.folder + "/history.csv");
    const auto t = history.values("t"), tension = history.values("winch_tension_1");
    const auto tip_vz = history.values("tip_vz"), length = history.values("length");
    double worst = 0, worst_speed = 0, worst_static = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        const double l = tether_L0 + payout_rate.integral(0.0, t[k]);
        if (t[k] < 1.0)
            worst_static = std::max(worst_static, std::abs(tension[k] / (submerged_weight * l + tip_mass * g) - 1));
        if (t[k] < 7.0) continue;  // 2 s after the payout is steady
        const double u = payout_rate(t[k]).value;
        const double exact = (submerged_weight - axial_drag * u * u) * l + tip_mass * g;
        worst = std::max(worst, std::abs(tension[k] - exact) / exact);
        worst_speed = std::max(worst_speed, std::abs(tip_vz[k] + u));
    }
    INFO("static tension off by " << worst_static << ", steady tension by " << worst << " (relative), tip speed by "
                                  << worst_speed << " m/s; final length " << length.back() << " m, tension "
                                  << tension.back() << " N");
    // the elastic corrections (THEORY.md section 11.5): the buoyancy acts on the stretched length, epsilon
    // rho_w g A_h l / T <= 1.5e-5 at rest (measured 1.2e-5): 5e-5; in the steady payout the buoyancy and the axial
    // drag on the stretched length and the speed (1 + epsilon) u, 4e-5 of T, with what is left of the start's
    // transient: 1e-4 (measured 2.2e-5). The drag's share c_t u^2 l / T is 9 %, far beyond the tolerance.
    CHECK(worst_static < 5e-5);
    CHECK(worst < 1e-4);
    // the tip moves at u (1 + epsilon_w), epsilon_w = T / EA = 1.2e-4 the strain at the exit: 2e-4 m/s
    CHECK(worst_speed < 2e-4);

    SECTION("in the plane the same run has the same tension") {
        const auto planar = scenario_runner::run(
            "tether_deploy",
            {{"gravity", "gravity = [0.0, -9.81]"}, {"dim", ""}, {"direction", "direction = [0.0, -1.0]"}}, "_2d");
        INFO(planar.messages);
        REQUIRE(planar.exit_status == 0);
        const auto tension_2d = scenario_runner::read_csv(planar.folder + "/history.csv").values("winch_tension_1");
        REQUIRE(tension_2d.size() == tension.size());
        double largest = 0;
        for (std::size_t k = 0; k < tension.size(); ++k)
            largest = std::max(largest, std::abs(tension_2d[k] - tension[k]));
        INFO("largest difference " << largest << " N");
        // the motion stays in the vertical plane: the two runs differ by Newton's convergence within the steps
        // (measured 9e-5 N of 1157 N): 1e-3 N
        CHECK(largest < 1e-3);
    }
}
