// The shipped winch scenarios with a reference of their own: crane_hoist.toml (a payload hoisted over a sheave while
// it swings) against the variable-length pendulum that unwraps from the sheave (THEORY.md section 11.4), and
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

// (a namespace of its own: test_scenarios compiles its files as one unit, CMake UNITY_BUILD)
namespace winch_scenarios_test {

namespace {
constexpr double g = 9.81;

/// crane_hoist.toml's reel-in, and the radius of the cable's centre line on its sheave (R + d_h/2).
const auto hoist_rate = aancf::time_function<double>::smooth_step(1.0, 2.0, 0.0, -0.5);
constexpr double sheave_radius = 0.26;

/// theta(t) of the payload on a string that unwraps from a circle of radius r about the origin (THEORY.md section
/// 11.4): l_f theta'' = -g sin(theta) - 2 l_0' theta' - r theta'^2, l_f = l_0(t) + r theta, l_0(t) = l00 +
/// Int_0^t u, from rest at theta0, at the sorted times `at`. With r = 0: the pendulum of a fixed pivot,
/// (l^2 theta')' = -g l sin(theta).
std::vector<double> hoisted_pendulum(double r, double l00, double theta0, const std::vector<double>& at) {
    namespace odeint = boost::numeric::odeint;
    using state = std::array<double, 2>;  // theta, theta'
    const auto rhs = [r, l00](const state& y, state& dy, double t) {
        const double l0 = l00 + hoist_rate.integral(0.0, t), l0_dot = hoist_rate(t).value;
        dy[0] = y[1];
        dy[1] = (-g * std::sin(y[0]) - 2 * l0_dot * y[1] - r * y[1] * y[1]) / (l0 + r * y[0]);
    };
    auto stepper = odeint::make_dense_output(1e-11, 1e-11, odeint::runge_kutta_dopri5<state>());
    state y{theta0, 0.0};
    std::vector<double> out;
    odeint::integrate_times(stepper, rhs, y, at.begin(), at.end(), 1e-3,
                            [&](const state& x, double) { out.push_back(x[0]); });
    return out;
}

/// The angle from the vertical of the string from a circle of radius r about the origin to the payload at (x, y):
/// it leaves the circle at the tangent point r (cos(theta), sin(theta)), so (x, y) . (cos, sin) = r.
double unwrapped_angle(double r, double x, double y) { return std::atan2(y, x) + std::acos(r / std::hypot(x, y)); }

/// The largest |theta| over the rows with t in [from, to].
double amplitude(const std::vector<double>& t, const std::vector<double>& theta, double from, double to) {
    double largest = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] >= from && t[k] <= to) largest = std::max(largest, std::abs(theta[k]));
    return largest;
}
}  // namespace

TEST_CASE("crane_hoist.toml: the payload hoisted over a sheave swings as the pendulum that unwraps from it",
          "[scenario][winch][obstacle]") {
    const auto run = scenario_runner::run("crane_hoist");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto history = scenario_runner::read_csv(run.folder + "/history.csv");
    const auto t = history.values("t"), x = history.values("tip_x"), y = history.values("tip_y");
    const auto length = history.values("length"), elements = history.values("elements");
    const double r = sheave_radius, L0 = 7.35640704496667;
    std::vector<double> theta(t.size()), pivot_theta(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
        theta[k] = unwrapped_angle(r, x[k], y[k]);
        pivot_theta[k] = std::atan2(x[k] - r, -y[k]);  // about the tangent point of the vertical, (r, 0)
    }
    // l00: the free length at theta = 0 from the released state (the tangent point's distance less r theta0)
    const double l_free = std::hypot(x[0] - r * std::cos(theta[0]), y[0] - r * std::sin(theta[0]));
    const auto reference = hoisted_pendulum(r, l_free - r * theta[0], theta[0], t);
    const auto pivot = hoisted_pendulum(0.0, std::hypot(x[0] - r, y[0]), pivot_theta[0], t);
    REQUIRE(reference.size() == t.size());
    double worst = 0, worst_pivot = 0, worst_model_length = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        worst = std::max(worst, std::abs(theta[k] - reference[k]));
        worst_pivot = std::max(worst_pivot, std::abs(pivot_theta[k] - pivot[k]));
        worst_model_length = std::max(worst_model_length, std::abs(length[k] - (L0 + hoist_rate.integral(0.0, t[k]))));
    }
    // the swing's amplitude: released at theta0, the largest |theta| over the last 3.5 s (a period at 3 m)
    const double last = amplitude(t, theta, t.back() - 3.5, t.back());
    const double last_ref = amplitude(t, reference, t.back() - 3.5, t.back());
    INFO("theta0 " << theta[0] << " rad, largest |theta - theta_ref| " << worst << " rad (about a fixed pivot: "
                   << worst_pivot << " rad); amplitude " << theta[0] << " -> " << last << " rad (reference " << last_ref
                   << "), " << elements.front() << " -> " << elements.back() << " elements");
    // released straight along the direction 0.2 rad out, from the tangent point (the rows' spline: 1e-9 rad)
    CHECK(std::abs(theta[0] - 0.2) < 1e-8);
    CHECK(worst_model_length <= 1e-9);
    // the cable's mass m = rhoA l shifts the frequency by m/(12 M) <= 6e-4 relative (THEORY.md section 11.4):
    // over the run's 1.7 swings a phase of 2 pi 1.7 x 6e-4 = 6.4e-3 rad, on the amplitude of 0.2 to 0.3 rad 1.6e-3
    // rad; with the cable's flexibility and stretch (1e-4), of the same order: 3e-3 rad (measured 1.7e-3 rad)
    CHECK(worst < 3e-3);
    // the sheave's part: about a fixed pivot at the tangent point the error is several times larger (measured
    // 5.1e-3 rad, the unwrapping's r theta against l)
    CHECK(worst_pivot > 2 * worst);
    // shortening the pendulum from 6 m to 3 m grows the swing (the adiabatic l^(-3/4): 1.68 times; measured 1.52), as the ODE's to
    // the phase error's share, 3e-3 rad of 0.3 rad: 2e-2
    CHECK(last / theta[0] > 1.4);
    CHECK(last == Approx(last_ref).epsilon(2e-2));
    CHECK(elements.back() < elements.front());  // the winch merged what it reeled in (3 m of 50 mm elements)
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

}  // namespace winch_scenarios_test
