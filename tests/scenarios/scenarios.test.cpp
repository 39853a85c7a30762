// The scenarios that ship with aancf-run (examples/scenarios/, docs/SCENARIOS.md), each run through the program and
// checked against an independent reference computed here: the extensible elastica (shooting with Boost.Odeint's
// Dormand-Prince 5(4) at 1e-13), Euler-Bernoulli frequencies, Irvine's elastic catenary, the compound pendulum,
// and the programs falling_cable and taut_pulse; in space (cable.dim = 3) the planar references turned onto a
// skew axis, the bending frequencies in equal pairs, and falling_cable --dim 3. Also: malformed scenarios are
// refused with the key and its line (exit 2, nothing written), and the [adaptivity] table is the shared mesh
// options of falling_cable.
#include <catch2/catch.hpp>

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <string>
#include <vector>

#include "scenario_runner.hpp"

// (a namespace of its own: test_scenarios compiles its files as one unit, CMake UNITY_BUILD)
namespace scenarios_test {

namespace {

using scenario_runner::csv_table;
using scenario_runner::read_csv;
namespace fs = std::filesystem;
constexpr double pi = 3.14159265358979323846;

// --- the extensible elastica ----------------------------------------------------------------------------
// A rod along x from the origin, clamped there, with N = EA (lambda - 1) and M = EI theta' (theta the tangent's
// angle, ' = d/ds along the reference length), under a dead tip force F and a dead load w per reference length.
// n(s) = F + w (L - s) is the force the part beyond s exerts on [0, s] (n' = -w); with t = (cos theta, sin theta):
//   x' = lambda cos theta,  y' = lambda sin theta,  theta' = m / EI,  m' = -lambda (t x n),  lambda = 1 + n.t / EA,
// theta(0) = 0, r(0) = 0, m(L) = 0: shooting on m(0) (secant).
struct elastica {
    double length, EA, EI;
    std::array<double, 2> tip_force, load;  // [N], [N/m]

    using state = std::array<double, 4>;  // x, y, theta, m

    std::array<double, 2> n(double s) const {
        return {tip_force[0] + load[0] * (length - s), tip_force[1] + load[1] * (length - s)};
    }
    void rhs(const state& y, state& dy, double s) const {
        const auto f = n(s);
        const double c = std::cos(y[2]), sn = std::sin(y[2]);
        const double lambda = 1 + (f[0] * c + f[1] * sn) / EA;
        dy[0] = lambda * c;
        dy[1] = lambda * sn;
        dy[2] = y[3] / EI;
        dy[3] = -lambda * (c * f[1] - sn * f[0]);
    }
    /// The states at the sorted points `at` (from 0 to length) for the root moment m0.
    std::vector<state> integrate(double m0, const std::vector<double>& at, double tolerance) const {
        namespace odeint = boost::numeric::odeint;
        auto stepper = odeint::make_dense_output(tolerance, tolerance, odeint::runge_kutta_dopri5<state>());
        state y{0, 0, 0, m0};
        std::vector<state> out;
        odeint::integrate_times(
            stepper, [this](const state& x, state& dx, double s) { rhs(x, dx, s); }, y, at.begin(), at.end(),
            1e-3 * length, [&](const state& x, double) { out.push_back(x); });
        return out;
    }
    /// The solution at the sorted points `at` (the last one must be length): the secant method on m(0), the
    /// loads raised from a tenth in ten steps (continuation: each step starts from the last root moment, on the
    /// branch of the straight rod; from the straight rod's guess alone the secant method wanders off for
    /// F L^2 / EI = 10).
    std::vector<state> solve(const std::vector<double>& at, double tolerance = 1e-13) const {
        elastica scaled = *this;
        double m0 = 0;
        for (int step = 1; step <= 10; ++step) {
            const double f = step / 10.0;
            scaled.tip_force = {f * tip_force[0], f * tip_force[1]};
            scaled.load = {f * load[0], f * load[1]};
            const auto end_moment = [&](double m) { return scaled.integrate(m, {0.0, length}, tolerance).back()[3]; };
            const double straight = scaled.tip_force[1] * length + scaled.load[1] * length * length / 2;
            double a = step == 1 ? straight : m0, b = step == 1 ? 0.9 * straight : m0 * (1 + 0.1 / step);
            double fa = end_moment(a), fb = end_moment(b);
            const double scale = std::abs(straight) + 1;
            for (int k = 0; k < 100 && std::abs(fb) > 1e-14 * scale && fb != fa; ++k) {
                const double c = b - fb * (b - a) / (fb - fa);
                a = b;
                fa = fb;
                b = c;
                fb = end_moment(b);
            }
            REQUIRE(std::abs(fb) <= 1e-14 * scale);
            m0 = b;
        }
        return integrate(m0, at, tolerance);
    }
};

/// The cantilever scenarios' rod (examples/scenarios/cantilever_*.toml).
elastica cantilever(std::array<double, 2> tip_force, std::array<double, 2> load) {
    return {2.0, 1e6, 833.3333333333333, tip_force, load};
}

double rate(double coarse, double fine) { return std::log2(coarse / fine); }

/// The largest |a - b| / max(1, |b|) over two tables' common numeric columns (same header and rows).
double largest_relative_difference(const csv_table& a, const csv_table& b) {
    REQUIRE(a.header == b.header);
    REQUIRE(a.rows.size() == b.rows.size());
    double largest = 0;
    for (std::size_t r = 0; r < a.rows.size(); ++r)
        for (std::size_t c = 0; c < a.header.size(); ++c) {
            const double x = a.rows[r][c], y = b.rows[r][c];
            if (std::isnan(x) && std::isnan(y)) continue;  // a text column (events.csv's action)
            largest = std::max(largest, std::abs(x - y) / std::max(1.0, std::abs(y)));
        }
    return largest;
}

/// Runs one of the programs (falling_cable, taut_pulse) with options into <out>/<tag>.
std::string run_program(const std::string& program, const std::string& options, const std::string& tag) {
    const std::string folder = scenario_runner::out_root() + "/" + tag;
    fs::remove_all(folder);
    const auto [status, messages] = scenario_runner::shell("'" + program + "' " + options + " --out '" + folder + "'",
                                                           scenario_runner::out_root() + "/" + tag + ".log");
    INFO(messages);
    REQUIRE(status == 0);
    return folder;
}

}  // namespace

TEST_CASE("falling_cable.toml: its history equals the falling_cable program's", "[scenario]") {
    const auto run = scenario_runner::run("falling_cable");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    REQUIRE(run.result["status"] == "completed");
    const std::string program = run_program(AANCF_FALLING_CABLE, "", "falling_cable_program");
    // The same model, mesh, integrator and output times built from the same numbers: the files are equal to the
    // last digit they print (12 significant digits), so any difference above 1e-12 is a different computation.
    for (const char* file : {"history.csv", "snapshots.csv", "curvature.csv"}) {
        INFO(file);
        CHECK(largest_relative_difference(read_csv(run.folder + "/" + file), read_csv(program + "/" + file)) <= 1e-12);
    }
    // result.json's tip is the history's last row
    const auto history = read_csv(run.folder + "/history.csv");
    CHECK(run.result["tip"][0].get<double>() == Approx(history.rows.back()[2]).epsilon(1e-11));
    CHECK(run.result["tip"][1].get<double>() == Approx(history.rows.back()[3]).epsilon(1e-11));
    CHECK(run.result["counters"]["steps"] == 12000 + 20);  // the first step a ramp of 21 (hht_options::start_ramp)
}

TEST_CASE("[adaptivity] is falling_cable's adaptive mesh: the same divides and merges, the same history",
          "[scenario]") {
    // 0.6 s: past the benchmark's first divides (0.37 s); the continuity merge, one non-default key
    const auto run =
        scenario_runner::run("falling_cable", {{"t_end", "t_end = 0.6"}, {"snapshots", "snapshots = [0.5]"}},
                             "_adaptive", "\n[adaptivity]\nmerge = \"continuity\"\n");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const std::string program = run_program(AANCF_FALLING_CABLE, "--mesh adaptive --merge continuity --t-end 0.6",
                                            "falling_cable_adaptive_program");
    const auto events = read_csv(run.folder + "/events.csv");
    REQUIRE(events.rows.size() >= 2);  // the mesh did change
    CHECK(largest_relative_difference(events, read_csv(program + "/events.csv")) <= 1e-12);
    CHECK(largest_relative_difference(read_csv(run.folder + "/history.csv"), read_csv(program + "/history.csv")) <=
          1e-12);
    CHECK(run.result["final_elements"].get<int>() > 6);
}

TEST_CASE("cantilever_tip_force.toml: the extensible elastica, converging at fourth order", "[scenario]") {
    const elastica rod = cantilever({0.0, -2083.3333333333333}, {0.0, 0.0});
    // the reference itself: two tolerances agree far below the errors measured (1e-10 m)
    const auto tip = rod.solve({0.0, rod.length}).back();
    const auto tip_loose = rod.solve({0.0, rod.length}, 1e-11).back();
    REQUIRE(std::hypot(tip[0] - tip_loose[0], tip[1] - tip_loose[1]) < 1e-10);

    std::vector<double> errors, position, force, moment;
    for (int elements : {4, 8, 16, 32, 64}) {
        const auto run =
            scenario_runner::run("cantilever_tip_force", {{"elements", "elements = " + std::to_string(elements)}},
                                 "_" + std::to_string(elements));
        INFO(run.messages);
        REQUIRE(run.exit_status == 0);
        REQUIRE(run.result["load_factor"] == 1.0);
        const double ex = run.result["tip"][0].get<double>() - tip[0], ey = run.result["tip"][1].get<double>() - tip[1];
        errors.push_back(std::hypot(ex, ey));
        // the tip displacement is the tip from the reference position (2, 0)
        CHECK(run.result["tip_displacement"][0].get<double>() == Approx(run.result["tip"][0].get<double>() - 2.0));
        if (elements < 16) continue;
        // configuration.csv along the cable: position, axial force n.t and bending moment m of the elastica
        const auto c = read_csv(run.folder + "/configuration.csv");
        const auto s = c.values("s");
        const auto exact = rod.solve(s);
        double p = 0, f = 0, m = 0;
        for (std::size_t k = 0; k < s.size(); ++k) {
            const auto& row = c.rows[k];
            p = std::max(p, std::hypot(row[1] - exact[k][0], row[2] - exact[k][1]));
            const auto n = rod.n(s[k]);
            const double N = n[0] * std::cos(exact[k][2]) + n[1] * std::sin(exact[k][2]);
            f = std::max(f, std::abs(row[c.column("axial_force")] - N));
            m = std::max(m, std::abs(row[c.column("bending_moment")] - exact[k][3]));
        }
        position.push_back(p);
        force.push_back(f);
        moment.push_back(m);
    }
    INFO("tip errors [m]: " << errors[0] << ", " << errors[1] << ", " << errors[2] << ", " << errors[3] << ", "
                            << errors[4]);
    INFO("16, 32, 64 elements: position " << position[0] << ", " << position[1] << ", " << position[2]
                                          << " m; axial force " << force[0] << ", " << force[1] << ", " << force[2]
                                          << " N; moment " << moment[0] << ", " << moment[1] << ", " << moment[2]
                                          << " N m");
    // cubic Hermite elements: the tip converges at fourth order or better (measured 4.9, 5.1, 4.7, 4.6)
    for (std::size_t k = 0; k + 1 < errors.size(); ++k) CHECK(rate(errors[k], errors[k + 1]) > 3.7);
    CHECK(errors[2] < 2e-5);  // the shipped 16 elements (measured 8.5e-6 m of a 1.6 m deflection)
    // along the cable: positions at fourth order too; the bending moment EI theta' from the second derivative
    // at second order; the axial force from the first derivative of position at better than second (measured 2.7):
    // it is the slowest, the membrane locking of the cubic cable element (EA L^2 / EI = 4800), 20 % of F at
    // 16 elements, 0.5 % at 64
    CHECK(rate(position[0], position[1]) > 3.7);
    CHECK(rate(position[1], position[2]) > 3.7);
    CHECK(rate(moment[0], moment[1]) > 1.7);
    CHECK(rate(moment[1], moment[2]) > 1.7);
    CHECK(rate(force[0], force[1]) > 2.0);
    CHECK(rate(force[1], force[2]) > 2.0);
}

TEST_CASE("cantilever_self_weight.toml: the elastica under its weight", "[scenario]") {
    const elastica rod = cantilever({0.0, 0.0}, {0.0, -78.0 * 9.81});
    const auto tip = rod.solve({0.0, rod.length}).back();
    std::vector<double> errors;
    for (int elements : {16, 32}) {
        const auto run =
            scenario_runner::run("cantilever_self_weight", {{"elements", "elements = " + std::to_string(elements)}},
                                 "_" + std::to_string(elements));
        INFO(run.messages);
        REQUIRE(run.exit_status == 0);
        errors.push_back(
            std::hypot(run.result["tip"][0].get<double>() - tip[0], run.result["tip"][1].get<double>() - tip[1]));
    }
    INFO("tip errors [m]: " << errors[0] << ", " << errors[1] << "; tip " << tip[0] << ", " << tip[1]);
    CHECK(errors[0] < 1e-5);                  // measured 3.0e-6 m of a 1.4 m deflection
    CHECK(rate(errors[0], errors[1]) > 3.7);  // fourth order or better, as for the tip force (measured 5.4)
}

namespace {
/// Euler-Bernoulli: omega_n = (beta_n L)^2 sqrt(EI / (rho A L^4)) for the scenarios' beam (L = 1, EI = 100,
/// rho A = 1): the relative errors of the four lowest bending frequencies of `run`.
std::vector<double> frequency_errors(const nlohmann::json& result, const std::array<double, 4>& beta_l) {
    std::vector<double> errors;
    for (std::size_t k = 0; k < 4; ++k) {
        const double exact = beta_l[k] * beta_l[k] * std::sqrt(100.0 / 1.0);
        errors.push_back(std::abs(result["frequencies"][k].get<double>() - exact) / exact);
    }
    return errors;
}

void check_modes(const std::string& name, const std::array<double, 4>& beta_l, int rigid_body_modes) {
    std::vector<std::vector<double>> errors;
    for (int elements : {8, 16, 32}) {
        const auto run = scenario_runner::run(name, {{"elements", "elements = " + std::to_string(elements)}},
                                              "_" + std::to_string(elements));
        INFO(run.messages);
        REQUIRE(run.exit_status == 0);
        REQUIRE(run.result["frequencies"].size() == 4);
        CHECK(run.result["rigid_body_modes"] == rigid_body_modes);
        errors.push_back(frequency_errors(run.result, beta_l));
        if (elements == 8) {  // the shipped mesh
            const auto modes = read_csv(run.folder + "/modes.csv");
            CHECK(modes.header == std::vector<std::string>{"mode", "omega", "s", "x", "y"});
            CHECK(modes.rows.size() == 4 * (8 * 15 + 1));
        }
    }
    for (std::size_t k = 0; k < 4; ++k) {
        INFO("mode " << k + 1 << ": relative errors " << errors[0][k] << ", " << errors[1][k] << ", " << errors[2][k]);
        // the shipped 8 elements: the first mode to 1e-4, the fourth (two elements per half wave) to 1e-2
        // (measured 8e-5 and 5e-3 free-free, 2.2e-3 clamped)
        CHECK(errors[0][k] < (k == 0 ? 1e-4 : 1e-2));
        // cubic Hermite elements: omega^2 and omega converge as h^4 (Rayleigh-Ritz, 2 (p + 1 - m) = 4); the
        // fourth mode is asymptotic from 16 elements on
        if (k < 3) CHECK(rate(errors[0][k], errors[1][k]) > 3.6);
        CHECK(rate(errors[1][k], errors[2][k]) > 3.8);
    }
}
}  // namespace

TEST_CASE("free_free_modes.toml: Euler-Bernoulli frequencies at fourth order, three rigid-body modes", "[scenario]") {
    check_modes("free_free_modes", {4.730040744862704, 7.853204624095838, 10.995607838001671, 14.137165491257464}, 3);
}

TEST_CASE("clamped_modes.toml: Euler-Bernoulli cantilever frequencies at fourth order", "[scenario]") {
    check_modes("clamped_modes", {1.8751040687119611, 4.6940911329741746, 7.8547574382376126, 10.995540734875467}, 0);
}

namespace {
// The skew frame of the spatial scenarios (spatial_*.toml): the cable along d = (1, 2, 2) / 3, the planar
// scenarios' y axis along n = (2, 1, -2) / 3 (d . n = 0); the planar (x, y) is x d + y n in space.
const std::array<double, 3> skew_d{1.0 / 3, 2.0 / 3, 2.0 / 3}, skew_n{2.0 / 3, 1.0 / 3, -2.0 / 3};
std::array<double, 3> turned(double x, double y) {
    return {x * skew_d[0] + y * skew_n[0], x * skew_d[1] + y * skew_n[1], x * skew_d[2] + y * skew_n[2]};
}
double distance(const std::array<double, 3>& a, const nlohmann::json& b) {
    return std::sqrt(std::pow(a[0] - b[0].get<double>(), 2) + std::pow(a[1] - b[1].get<double>(), 2) +
                     std::pow(a[2] - b[2].get<double>(), 2));
}
}  // namespace

TEST_CASE("spatial_cantilever.toml: the planar elastica turned onto a skew axis in space", "[scenario]") {
    const elastica rod = cantilever({0.0, -2083.3333333333333}, {0.0, 0.0});
    const auto tip = rod.solve({0.0, rod.length}).back();
    const auto run = scenario_runner::run("spatial_cantilever");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    REQUIRE(run.result["load_factor"] == 1.0);
    CHECK(run.result["dim"] == 3);
    REQUIRE(run.result["tip"].size() == 3);
    REQUIRE(run.result["tip_displacement"].size() == 3);
    // the elastica turned: the tolerance of the planar test at the same 16 elements (planar 8.5e-6 m)
    const double error = distance(turned(tip[0], tip[1]), run.result["tip"]);
    INFO("tip error " << error << " m");
    CHECK(error < 2e-5);
    for (int k = 0; k < 3; ++k)
        CHECK(run.result["tip_displacement"][k].get<double>() ==
              Approx(run.result["tip"][k].get<double>() - 2.0 * skew_d[k]).margin(1e-14));
    // the planar run of the same mesh: the spatial element on a planar problem is the planar element (the same
    // energy in a turned frame), so the two discrete equilibria are one, turned, up to the two Newton solves'
    // convergence (1e-12 relative residual, quadratic: the last step lands at round-off) and the round-off of
    // the turned loads and coordinates (measured 4e-16 m)
    const auto planar = scenario_runner::run("cantilever_tip_force", {}, "_for_spatial");
    INFO(planar.messages);
    REQUIRE(planar.exit_status == 0);
    const double discrete = distance(
        turned(planar.result["tip"][0].get<double>(), planar.result["tip"][1].get<double>()), run.result["tip"]);
    INFO("spatial tip - turned planar tip: " << discrete << " m");
    CHECK(discrete < 1e-12);
    // configuration.csv: the planar rows turned; the curvature and the moment are their sizes
    const auto c = read_csv(run.folder + "/configuration.csv"), c2 = read_csv(planar.folder + "/configuration.csv");
    CHECK(c.header ==
          std::vector<std::string>{"s", "x", "y", "z", "axial_strain", "axial_force", "curvature", "bending_moment"});
    REQUIRE(c.rows.size() == c2.rows.size());
    double position = 0, strain = 0, curvature = 0, moment = 0;
    for (std::size_t k = 0; k < c.rows.size(); ++k) {
        const auto& a = c.rows[k];
        const auto& b = c2.rows[k];
        REQUIRE(a[0] == b[0]);
        const auto r = turned(b[1], b[2]);
        position = std::max(position, std::hypot(a[1] - r[0], a[2] - r[1], a[3] - r[2]));
        strain = std::max(strain, std::abs(a[4] - b[3]));
        curvature = std::max(curvature, std::abs(a[6] - std::abs(b[5])));
        moment = std::max(moment, std::abs(a[7] - std::abs(b[6])));
    }
    INFO("largest differences: position " << position << " m, strain " << strain << ", curvature " << curvature
                                          << " 1/m, moment " << moment << " N m");
    // the same discrete solution (see the tip): positions as the tip; strain and curvature from its
    // derivatives, amplified by 1/h and 1/h^2 (h = 1/8 m), the moment by EI = 833 N m^2 (measured 7.5e-16 m,
    // 6.7e-15, 9.9e-14 1/m, 8.2e-11 N m)
    CHECK(position < 1e-12);
    CHECK(strain < 1e-11);
    CHECK(curvature < 1e-10);
    CHECK(moment < 1e-7);
}

TEST_CASE("spatial_modes.toml: each cantilever frequency twice, Euler-Bernoulli's", "[scenario]") {
    const std::array<double, 4> beta_l{1.8751040687119611, 4.6940911329741746, 7.8547574382376126, 10.995540734875467};
    const auto run = scenario_runner::run("spatial_modes");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    CHECK(run.result["dim"] == 3);
    REQUIRE(run.result["frequencies"].size() == 8);
    CHECK(run.result["rigid_body_modes"] == 0);
    const auto planar = scenario_runner::run("clamped_modes", {}, "_for_spatial");
    INFO(planar.messages);
    REQUIRE(planar.exit_status == 0);
    const auto& f = run.result["frequencies"];
    for (std::size_t k = 0; k < 4; ++k) {
        const double a = f[2 * k].get<double>(), b = f[2 * k + 1].get<double>();
        const double plane = planar.result["frequencies"][k].get<double>();
        const double exact = beta_l[k] * beta_l[k] * std::sqrt(100.0 / 1.0);
        INFO("pair " << k + 1 << ": " << a << ", " << b << " rad/s; planar " << plane << ", Euler-Bernoulli " << exact);
        // the pair: two bending planes through the axis, by symmetry the same frequency; and the planar
        // mesh's: the same discrete eigenproblem in each plane. The dense eigensolver resolves omega^2 to round-off
        // of the largest eigenvalue (the axial modes', ~1e8 times the first bending one's), so the lowest mode is
        // the least accurate (measured 3.3e-11 between the pair, 4.5e-11 from the planar one; 1e-13 for the fourth)
        CHECK(std::abs(a - b) / a < 1e-9);
        CHECK(std::abs(a - plane) / plane < 1e-9);
        CHECK(std::abs(b - plane) / plane < 1e-9);
        // Euler-Bernoulli to the planar test's bounds at these 8 elements
        CHECK(std::abs(a - exact) / exact < (k == 0 ? 1e-4 : 1e-2));
    }
    // modes.csv with z; a bending mode about the straight cable has no component along it (the linearised
    // axial and bending motions decouple)
    const auto modes = read_csv(run.folder + "/modes.csv");
    CHECK(modes.header == std::vector<std::string>{"mode", "omega", "s", "x", "y", "z"});
    CHECK(modes.rows.size() == 8 * (8 * 15 + 1));
    double axial = 0;
    for (const auto& row : modes.rows)
        axial = std::max(axial, std::abs(row[3] * skew_d[0] + row[4] * skew_d[1] + row[5] * skew_d[2]));
    INFO("largest axial component of a bending mode: " << axial << " (shapes scaled to 1)");
    CHECK(axial < 1e-12);  // round-off of the eigenvectors (measured 1.9e-15)
}

TEST_CASE("A spatial dynamic scenario: its history equals falling_cable --dim 3's", "[scenario]") {
    // falling_cable.toml in space, 0.5 s: gravity along -y and the initial v_z = V s / L as a velocity table
    // (linear between its two rows, whose slope rate is V / L); falling_cable --dim 3 --initial-velocity-profile
    // linear builds the same numbers. The bending damping in its two forms, the objective one at a delta of
    // its own (the keys damping_form, objective_damping_scale are the program's options)
    struct variant {
        const char* tag;
        std::string keys, options;
    };
    for (const variant& v :
         {variant{"objective", "\nobjective_damping_scale = 0.5", "--objective-damping-scale 0.5"},
          variant{"global_rate", "\ndamping_form = \"global-rate\"", "--damping-form global-rate"}}) {
        INFO(v.tag);
        const std::string text = scenario_runner::scenario_text(
            "falling_cable",
            {{"gravity", "gravity = [0.0, -9.81, 0.0]"},
             {"length",
              "dim = 3\nlength = 3.0\ninitial_velocity = [[0.0, 0.0, 0.0, 0.0], [3.0, 0.0, 0.0, 2.0]]" + v.keys},
             {"t_end", "t_end = 0.5"},
             {"snapshots", "snapshots = [0.25, 0.5]"}});
        const auto run = scenario_runner::run_text(text, std::string("falling_cable_spatial_") + v.tag);
        INFO(run.messages);
        REQUIRE(run.exit_status == 0);
        CHECK(run.result["dim"] == 3);
        const std::string program = run_program(AANCF_FALLING_CABLE,
                                                "--dim 3 --initial-velocity-profile linear --initial-velocity 2 "
                                                "--t-end 0.5 --snapshots 0.25,0.5 " +
                                                    v.options,
                                                std::string("falling_cable_spatial_program_") + v.tag);
        // the same computation: equal to the last printed digit, as in the plane
        for (const char* file : {"history.csv", "snapshots.csv"}) {
            INFO(file);
            const auto a = read_csv(run.folder + "/" + file);
            CHECK(a.header == read_csv(program + "/" + file).header);
            CHECK(largest_relative_difference(a, read_csv(program + "/" + file)) <= 1e-12);
        }
        const auto history = read_csv(run.folder + "/history.csv");
        CHECK(history.header[4] == "tip_z");
        CHECK(std::abs(history.rows.back()[4]) > 0.1);  // it did move out of the plane (v_z = 2 m/s at the tip)
        REQUIRE(run.result["tip"].size() == 3);
        CHECK(run.result["tip"][2].get<double>() == Approx(history.rows.back()[4]).epsilon(1e-11));
    }
}

TEST_CASE("Malformed spatial scenarios: a vector of the wrong length, what space does not define", "[scenario]") {
    struct bad_case {
        const char* name;
        std::string scenario;
        std::map<std::string, std::string> replace;
        std::string prepend;
        std::vector<std::string> message;
    };
    const std::vector<bad_case> cases = {
        {"dim",
         "spatial_cantilever",
         {{"dim", "dim = 4"}},
         "",
         {":6:", "cable.dim", "2 (planar) or 3 (spatial)", "got 4"}},
        {"force_length",
         "spatial_cantilever",
         {{"force", "force = [0.0, -2083.3]"}},
         "",
         {":21:", "load.force", "3 finite numbers [x, y, z] (cable.dim = 3)"}},
        {"direction_length",
         "spatial_cantilever",
         {{"direction", "direction = [1.0, 2.0]"}},
         "",
         {":9:", "cable.direction", "3 finite numbers"}},
        {"gravity_length",
         "spatial_cantilever",
         {},
         "gravity = [0.0, -9.81]\n",
         {":1:", "gravity", "3 finite numbers [x, y, z] (cable.dim = 3)"}},
        {"follower",
         "spatial_cantilever",
         {{"force", "force = [0.0, -2083.3]\nframe = \"follower\""}},
         "",
         {":22:", "load.frame", "planar only"}},
        {"velocity_rows",
         "spatial_cantilever",
         {{"rhoA", "rhoA = 78.0\ninitial_velocity = [[0.0, 1.0, 2.0]]"}},
         "",
         {":13:", "cable.initial_velocity", "[s, v_x, v_y, v_z]"}},
        {"planar_z",
         "cantilever_tip_force",
         {{"force", "force = [0.0, -1.0, 0.0]"}},
         "",
         {":19:", "load.force", "two finite numbers", "set cable.dim = 3"}},
        {"planar_damping_form",
         "cantilever_tip_force",
         {{"rhoA", "rhoA = 78.0\ndamping_form = \"objective\""}},
         "",
         {":11:", "cable.damping_form", "is for a cable in space (cable.dim = 3)"}},
        {"planar_coordinate_z",
         "cantilever_tip_force",
         {},
         "",
         {":29:", "support.coordinate", "\"slope_y\", got \"z\""}},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        std::string text = c.prepend + scenario_runner::scenario_text(c.scenario, c.replace);
        if (std::string(c.name) == "planar_coordinate_z")
            text += "\n[[support]]\nat = \"end\"\ntype = \"slider\"\ncoordinate = \"z\"\n";
        const auto run = scenario_runner::run_text(text, std::string("bad_spatial_") + c.name);
        INFO(run.messages);
        CHECK(run.exit_status == 2);
        CHECK(!fs::exists(run.folder));
        for (const auto& part : c.message) CHECK(run.messages.find(part) != std::string::npos);
    }
}

TEST_CASE("catenary.toml: Irvine's elastic catenary", "[scenario]") {
    // L0 = 10 m unstretched, span 10.01 m, w = 9.81 N/m, EA = 1e5 N: H from the span equation
    // S = H L0 / EA + (2 H / w) asinh(w L0 / (2 H)) (increasing in H: bisection), V = w L0 / 2.
    const double L0 = 10, span = 10.01, w = 9.81, EA = 1e5, V = w * L0 / 2;
    const auto span_of = [&](double H) { return H * L0 / EA + 2 * H / w * std::asinh(w * L0 / (2 * H)); };
    double low = 1e-3, high = 1e6;
    for (int k = 0; k < 200; ++k) {
        const double mid = (low + high) / 2;
        (span_of(mid) < span ? low : high) = mid;
    }
    const double H = (low + high) / 2;
    const auto x_of = [&](double s) { return H * s / EA + H / w * (std::asinh(V / H) - std::asinh((V - w * s) / H)); };
    const auto y_of = [&](double s) {
        return -(w * s / EA * (V / w - s / 2) +
                 H / w * (std::sqrt(1 + (V / H) * (V / H)) - std::sqrt(1 + ((V - w * s) / H) * ((V - w * s) / H))));
    };
    const auto tension = [&](double s) { return std::hypot(H, V - w * s); };

    const auto run = scenario_runner::run("catenary");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto c = read_csv(run.folder + "/configuration.csv");
    double position = 0, force = 0;
    for (const auto& row : c.rows) {
        position = std::max(position, std::hypot(row[1] - x_of(row[0]), row[2] - y_of(row[0])));
        force = std::max(force, std::abs(row[c.column("axial_force")] - tension(row[0])));
    }
    INFO("sag " << -y_of(L0 / 2) << " m, H = " << H << " N; errors: position " << position << " m, tension " << force
                << " N");
    REQUIRE(-y_of(L0 / 2) > 0.2);  // a real sag, not a straight line
    // 20 cubic elements on a smooth curve: positions to 2e-8 m, the tension (from the strain, an order lower)
    // to 5e-3 N of 378 N (measured 4.5e-9 m and 1.7e-3 N)
    CHECK(position < 2e-8);
    CHECK(force < 5e-3);
    CHECK(run.result["tip"][0].get<double>() == Approx(span).epsilon(1e-14));  // the pinned end stays
}

TEST_CASE("pendulum_tip_mass.toml: energy conserved, the compound pendulum's period", "[scenario]") {
    const auto run = scenario_runner::run("pendulum_tip_mass");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto h = read_csv(run.folder + "/history.csv");
    const auto t = h.values("t"), x = h.values("tip_x"), y = h.values("tip_y"), total = h.values("total"),
               kinetic = h.values("kinetic");
    // start_from_static: at rest in the stretched equilibrium, tip at -(L + (M + m/2) g L / EA)
    CHECK(y.front() == Approx(-(1 + (1 + 0.5e-3) * 9.81 / 1e6)).epsilon(1e-9));
    CHECK(kinetic.front() == Approx(0.5 * (1 + 1e-3 / 3) * 0.01).epsilon(1e-9));  // (M + m/3) (0.1 m/s)^2 / 2
    // HHT with alpha = 0 and no damping conserves energy up to O(dt^2) (measured 1e-9 of the kinetic energy)
    const double peak = *std::max_element(kinetic.begin(), kinetic.end());
    double drift = 0;
    for (double e : total) drift = std::max(drift, std::abs(e - total.front()));
    INFO("energy drift " << drift / peak << " of the peak kinetic energy");
    CHECK(drift < 1e-6 * peak);
    // the period from the upward zero crossings of tip_x (linear interpolation between rows 1 ms apart)
    std::vector<double> crossings;
    for (std::size_t k = 1; k < x.size(); ++k)
        if (x[k - 1] < 0 && x[k] >= 0)
            crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * -x[k - 1] / (x[k] - x[k - 1]));
    REQUIRE(crossings.size() >= 2);
    const double period = crossings[1] - crossings[0];
    // the compound pendulum: I = (M + m/3) L^2 about the pin, torque (M + m/2) g L sin(theta); L stretched by
    // the tension; the amplitude theta0 from the energy, the period 2 K(sin(theta0/2)) / pi times the small one
    const double M = 1, m = 1e-3, g = 9.81, L = 1 + (M + m / 2) * g / 1e6;
    const double omega = 0.1;  // the initial angular velocity [rad/s]
    const double theta0 = std::acos(1 - (M + m / 3) * L * omega * omega / (2 * (M + m / 2) * g));
    const double exact =
        2 * pi * std::sqrt(L * (M + m / 3) / (g * (M + m / 2))) * 2 / pi * std::comp_ellint_1(std::sin(theta0 / 2));
    INFO("period " << std::setprecision(10) << period << " s, compound pendulum " << exact << " s");
    // HHT's period error (omega dt)^2 / 12 = 8e-7, the cable's flexibility below that: 1e-5
    CHECK(period == Approx(exact).epsilon(1e-5));
}

TEST_CASE("taut_pulse.toml: its history and probes equal the taut_pulse program's", "[scenario]") {
    const auto run = scenario_runner::run("taut_pulse");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const std::string program = run_program(AANCF_TAUT_PULSE, "", "taut_pulse_program");
    // The left end's motion is the same function written two ways (a sin^2(pi t / tau) in the program, a sine
    // with offset and phase here) and held by two constraints (y, x) instead of one: equal up to round-off
    // (1e-16 in y(t)). That round-off can move the iterate where Newton stops (by one iteration, or by another
    // choice of the Newton start where two guesses are about as good, hht_index3::predict), within its
    // tolerance of 1.9e-12 m per step, and the largest effect of that is on the strain energy of the taut
    // cable: its tension (157 N) times the change of its stretch. Differences of either sign over 4000 steps
    // add up to about sqrt(4000) x 1.9e-12 = 1.2e-10 m, 1.9e-8 J (measured 2.9e-8 J of 1.04 J; at most 4000 x
    // 1.9e-12 m x 157 N = 1.2e-6 J if they all had one sign): 2e-7 relative (to max(1, |value|)). A wrong term
    // (a support that moves another way) is orders of magnitude larger.
    for (const char* file : {"history.csv", "probes.csv", "snapshots.csv"}) {
        INFO(file);
        CHECK(largest_relative_difference(read_csv(run.folder + "/" + file), read_csv(program + "/" + file)) <= 2e-7);
    }
}

TEST_CASE("Malformed scenarios: exit 2 naming the key and its line, nothing written", "[scenario]") {
    struct bad_case {
        const char* name;
        std::map<std::string, std::string> replace;
        std::string append;
        std::vector<std::string> message;  // what the message must contain
    };
    const std::vector<bad_case> cases = {
        {"misspelt_key",
         {{"elements", "elemnts = 16"}},
         "",
         {":7:", "cable.elemnts", "is not a key of [cable]", "elements"}},
        {"wrong_type",
         {{"elements", "elements = \"sixteen\""}},
         "",
         {":7:", "cable.elements", "an integer in [1, 100000]"}},
        {"bad_choice", {}, "", {":14:", "support.type", "\"pinned\", \"clamped\", \"fixed\""}},
        {"negative_EA", {{"EA", "EA = -1.0"}}, "", {":8:", "cable.EA", "positive"}},
        {"node_out_of_range", {{"at", "at = 17"}}, "", {":13:", "support.at", "a node index in [0, 16]"}},
        {"bad_time_function",
         {{"force", "force = [0.0, -1.0]\ntime = { type = \"ramp\", start = 1.0, end = 0.5 }"}},
         "",
         {"load.time", "ramp"}},
        {"unknown_table", {}, "\n[outputs]\nsamples = 4\n", {"outputs", "is not a key of the top level"}},
        {"adaptivity_option",
         {},
         "\n[adaptivity]\nphi_min = 0.7\n",
         {":27:", "adaptivity.phi_min", "adaptivity.phi_max"}},
        {"syntax", {{"EI", "EI = 833.3.3"}}, "", {":9:", "not valid TOML"}},
        {"missing_analysis_key",
         {{"load_steps", ""}, {"tolerance", ""}},
         "",
         {":21:", "analysis.t_end", "is required"}},
        {"static_key_of_dynamic", {}, "", {":23:", "analysis.load_steps", "is not a key of [analysis]"}},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        const std::string name = c.name;
        std::string text = scenario_runner::scenario_text("cantilever_tip_force", {});
        if (name == "bad_choice") {  // the support's type, not the load's or the analysis'
            text.replace(text.find("type = \"clamped\""), 16, "type = \"clamp\"");
        } else if (name == "missing_analysis_key" || name == "static_key_of_dynamic") {
            text = scenario_runner::scenario_text("cantilever_tip_force", c.replace);
            text.replace(text.find("type = \"static\""), 15, "type = \"dynamic\"");
        } else if (std::string(c.name) == "node_out_of_range") {
            text.replace(text.find("at = \"start\""), 12, "at = 17");
        } else {
            text = scenario_runner::scenario_text("cantilever_tip_force", c.replace);
        }
        text += c.append;
        const auto run = scenario_runner::run_text(text, std::string("bad_") + c.name);
        INFO(run.messages);
        CHECK(run.exit_status == 2);
        CHECK(!fs::exists(run.folder));
        for (const auto& part : c.message) CHECK(run.messages.find(part) != std::string::npos);
    }
    // a contradictory model (a fixed end that also slides) is refused before anything is written
    const auto run = scenario_runner::run("cantilever_tip_force", {}, "_contradictory",
                                          "\n[[support]]\nat = \"start\"\ntype = \"pinned\"\n");
    INFO(run.messages);
    CHECK(run.exit_status == 2);
    CHECK(run.messages.find("not well posed") != std::string::npos);
    CHECK(!fs::exists(run.folder));
}

TEST_CASE("Refusals that name what is wrong: an empty --out, a folder for a file, a length too large", "[scenario]") {
    const std::string program = std::string("'") + AANCF_RUN_PROGRAM + "' ";
    const std::string scenario = std::string(AANCF_SCENARIOS) + "/cantilever_tip_force.toml";
    fs::create_directories(scenario_runner::out_root());
    {  // --out "" as falling_cable refuses it, not the default folder
        const auto [status, messages] = scenario_runner::shell(program + "'" + scenario + "' --out '' --quiet",
                                                               scenario_runner::out_root() + "/empty_out.log");
        INFO(messages);
        CHECK(status == 2);
        CHECK(messages.find("aancf-run: --out must be a folder name, got ''") != std::string::npos);
        CHECK(!fs::exists("out/cantilever_tip_force"));
    }
    {  // a folder given as the scenario: said so, not "[cable] is required"
        const std::string folder = scenario_runner::out_root() + "/a_folder.toml";
        fs::create_directories(folder);
        const auto [status, messages] =
            scenario_runner::shell(program + "'" + folder + "' --out '" + folder + "_out' --quiet",
                                   scenario_runner::out_root() + "/folder.log");
        INFO(messages);
        CHECK(status == 2);
        CHECK(messages.find(folder + ": is a directory, not a scenario file") != std::string::npos);
        CHECK(messages.find("[cable]") == std::string::npos);
        CHECK(!fs::exists(folder + "_out"));
    }
    {  // a length whose mesh has no finite node coordinates (1e308 x 2 overflows): the file, line and key
        const auto run = scenario_runner::run("cantilever_tip_force", {{"length", "length = 1e308"}}, "_length_1e308");
        INFO(run.messages);
        CHECK(run.exit_status == 2);
        CHECK(run.messages.find("_length_1e308.toml:6: cable.length must be small enough that length x cable.elements "
                                "(16) is finite (m), got 1e+308") != std::string::npos);
        CHECK(!fs::exists(run.folder));
    }
}

TEST_CASE("No progress display when the output is not a terminal", "[scenario]") {
    const auto text = scenario_runner::scenario_text("falling_cable", {{"t_end", "t_end = 0.05"}, {"snapshots", ""}});
    const auto run = scenario_runner::run_text(text, "falling_cable_not_a_terminal", "");  // without --quiet
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    CHECK(run.messages.find('\r') == std::string::npos);
    CHECK(run.messages.find("completed") != std::string::npos);  // the closing line on stdout stays
    const auto quiet = scenario_runner::run_text(text, "falling_cable_quiet", "--quiet");
    CHECK(quiet.messages.empty());
}

TEST_CASE("Adaptive statics: the estimate and the true error of the elastica fall together", "[scenario]") {
    const elastica rod = cantilever({0.0, -2083.3333333333333}, {0.0, 0.0});
    std::vector<double> estimates, errors, elements;
    for (const char* tolerance : {"0.3", "0.1", "0.03", "0.01"}) {
        // cantilever_tip_force.toml from 2 elements: the recovery estimator in the energy norm (J^1/2) to TOL
        const auto run = scenario_runner::run(
            "cantilever_tip_force", {{"elements", "elements = 2"}}, std::string("_adaptive_") + tolerance,
            std::string("\n[adaptivity]\nnorm = \"energy\"\ntolerance = ") + tolerance + "\n");
        INFO(run.messages);
        REQUIRE(run.exit_status == 0);
        const auto& a = run.result["adaptivity"];
        REQUIRE(a["converged"] == true);
        const double estimate = a["estimate"].get<double>();
        CHECK(estimate <= std::stod(tolerance));
        CHECK(a["cycles"].size() >= 2);
        // the true error in the same norm, (Int EI (kappa_h - theta')^2 ds)^(1/2) (the material curvature is
        // theta' exactly), by the trapezoidal rule on configuration.csv's 16 points per element; the curvature
        // jumps at the nodes, so each element's points are its own: a node's row belongs to the element before
        const auto c = read_csv(run.folder + "/configuration.csv");
        const auto s = c.values("s"), kappa = c.values("curvature");
        const auto exact = rod.solve(s);
        double integral = 0;
        for (std::size_t k = 1; k < s.size(); ++k) {
            const double e0 = kappa[k - 1] - exact[k - 1][3] / rod.EI, e1 = kappa[k] - exact[k][3] / rod.EI;
            integral += (s[k] - s[k - 1]) * rod.EI * (e0 * e0 + e1 * e1) / 2;
        }
        estimates.push_back(estimate);
        errors.push_back(std::sqrt(integral));
        elements.push_back(run.result["final_elements"].get<double>());
    }
    for (std::size_t k = 0; k < errors.size(); ++k) {
        INFO("TOL " << k << ": " << elements[k] << " elements, estimate " << estimates[k] << ", true " << errors[k]
                    << " J^1/2");
        // the effectivity index true / estimated: measured 1.4, 1.5, 3.2, 1.9 (the recovered curvature is poorer
        // at the free end and the root, where the patch is one-sided): the estimate tracks the error within 5
        CHECK(errors[k] / estimates[k] > 0.5);
        CHECK(errors[k] / estimates[k] < 5);
        if (k > 0) {  // both fall with the tolerance
            CHECK(estimates[k] < estimates[k - 1]);
            CHECK(errors[k] < errors[k - 1]);
        }
    }
}

}  // namespace scenarios_test
