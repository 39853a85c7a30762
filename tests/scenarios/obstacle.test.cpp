// aancf-run with [[obstacle]] tables (THEORY.md section 11): the shipped scenarios capstan.toml (the
// Euler-Eytelwein law while the cable slips, in the plane and on a turned cylinder in space, and no slip on a
// sheave turning with the cable) and atwood.toml (the acceleration and the tensions of the Atwood machine with a
// heavy cable), history.csv's wrap_angle_<k>,contact_force_<k>, and the refusals of malformed obstacles.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_runner.hpp"

// (a namespace of its own: test_scenarios compiles its files as one unit, CMake UNITY_BUILD)
namespace obstacle_test {

namespace {
using scenario_runner::read_csv;
constexpr double pi = 3.14159265358979323846, g = 9.81;

/// The last row of a CSV table whose first column (t) is `t`, for the material point s (sensors.csv) or every row.
std::vector<double> row_at(const scenario_runner::csv_table& table, double t, double s) {
    for (const auto& row : table.rows)
        if (std::abs(row[0] - t) <= 1e-9 && std::abs(row[1] - s) <= 1e-9) return row;
    throw std::runtime_error("no row at t = " + std::to_string(t) + ", s = " + std::to_string(s));
}

/// The scenario's text turned into space: cable.dim = 3, the plane (x, y) turned by `angle` about y (x -> x cos a,
/// z -> -x sin a), the circle a cylinder along the turned z axis (sin a, 0, cos a), the rows [s, x, y] into
/// [s, x cos a, y, -x sin a], and a slider on z at the pulled end (in the plane the slider on x holds it sideways).
std::string in_space(std::string text, double angle) {
    const double c = std::cos(angle), sn = std::sin(angle);
    std::istringstream in(text);
    std::ostringstream out;
    out.precision(17);
    std::string line;
    while (std::getline(in, line)) {
        double s = 0, x = 0, y = 0;
        if (line.rfind("    [", 0) == 0 && std::sscanf(line.c_str(), " [%lf, %lf, %lf]", &s, &x, &y) == 3) {
            out << "    [" << s << ", " << x * c << ", " << y << ", " << -x * sn << "],\n";
        } else if (line == "[cable]") {
            out << line << "\ndim = 3\n";
        } else if (line.rfind("gravity =", 0) == 0) {
            out << "gravity = [0.0, -9.81, 0.0]\n";
        } else if (line.rfind("type = \"circle\"", 0) == 0) {
            out << "type = \"cylinder\"\naxis = [" << sn << ", 0.0, " << c << "]\n";
        } else if (line.rfind("center =", 0) == 0) {
            out << "center = [0.0, 0.0, 0.0]\n";
        } else {
            out << line << "\n";
        }
    }
    return out.str() + "\n[[support]]\nat = \"end\"\ntype = \"slider\"\ncoordinate = \"z\"\n";
}

/// The capstan's tensions where the cable meets and leaves the circle at the end of the run: the ends' axial
/// force (sensors.csv) with the weight of the span below each tangent point added, rhoA g times the end's depth
/// below the centre (the spans hang straight down, at rest or at a steady speed at t = P/4).
struct capstan_tensions {
    double slack = 0, tight = 0, wrap_angle = 0, turn = 0;
};
capstan_tensions capstan_measured(const scenario_runner::run_output& run, int dim) {
    const double rhoA = 0.01, L = 3.58608347196013, t_end = 0.5;
    const auto sensors = read_csv(run.folder + "/sensors.csv");
    const auto slack = row_at(sensors, t_end, 0.0), tight = row_at(sensors, t_end, L);
    const std::size_t y = 3, force = sensors.column("axial_force");
    capstan_tensions out;
    out.slack = slack[force] - rhoA * g * slack[y];
    out.tight = tight[force] - rhoA * g * tight[y];
    const auto history = read_csv(run.folder + "/history.csv");
    out.wrap_angle = history.values("wrap_angle_1").back();
    // the angle the cable's tangent turns through from one end to the other (configuration.csv at t_end)
    const auto configuration = read_csv(run.folder + "/configuration.csv");
    const auto& rows = configuration.rows;
    const auto direction = [&](std::size_t a, std::size_t b) {
        std::vector<double> d(3, 0.0);
        for (int i = 0; i < dim; ++i) d[i] = rows[b][1 + i] - rows[a][1 + i];
        const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (double& v : d) v /= n;
        return d;
    };
    const auto in = direction(0, 1), out_dir = direction(rows.size() - 2, rows.size() - 1);
    const double dot = in[0] * out_dir[0] + in[1] * out_dir[1] + in[2] * out_dir[2];
    const double cross = std::hypot(in[1] * out_dir[2] - in[2] * out_dir[1], in[2] * out_dir[0] - in[0] * out_dir[2],
                                    in[0] * out_dir[1] - in[1] * out_dir[0]);
    out.turn = std::atan2(cross, dot);
    return out;
}
}  // namespace

TEST_CASE("capstan.toml: while the cable slips, T_tight = T_slack e^(mu theta), in the plane and in space",
          "[scenario][obstacle]") {
    const double mu = 0.3, weight = 10.193679918450561 * g;
    for (const int dim : {2, 3}) {
        INFO("cable.dim = " << dim);
        const std::string text = scenario_runner::scenario_text("capstan", {});
        const auto run = dim == 2 ? scenario_runner::run_text(text, "capstan")
                                  : scenario_runner::run_text(in_space(text, pi / 6), "capstan_3d");
        INFO(run.messages);
        REQUIRE(run.exit_status == 0);
        const auto history = read_csv(run.folder + "/history.csv");
        REQUIRE(history.header.size() >= 2);
        CHECK(history.header[history.header.size() - 2] == "wrap_angle_1");
        CHECK(history.header.back() == "contact_force_1");
        const auto m = capstan_measured(run, dim);
        INFO("T_slack " << m.slack << " N, T_tight " << m.tight << " N, ratio " << m.tight / m.slack << ", e^(mu pi) "
                        << std::exp(mu * pi) << ", wrap_angle_1 " << m.wrap_angle << ", turn " << m.turn);
        // the slack side holds the weight: it rises at almost the pull's steady speed (measured 100.33 N with its
        // span's 0.1 N, the mass's acceleration 0.02 m/s^2 as the stretch settles)
        CHECK(std::abs(m.slack - weight) <= 5e-3 * weight);
        // the spans hang straight down: the tangent turns through pi (measured to 1e-5 rad)
        CHECK(std::abs(m.turn - pi) <= 1e-3);
        // the law on the tangent's turn, within 1 %: the slip 0.05 m/s is 50 v_s (the friction is full Coulomb,
        // phi(u) = u / |u|); the cable's inertia rhoA v^2 = 2.5e-5 N, the bending EI / R^2 = 0.004 N and the wrapped
        // cable's weight (rhoA g R = 0.05 N) are below 5e-4 of the tensions; the penalty (a radius smaller by 50
        // micrometres) leaves the law, which is free of the radius, as it is. Measured +0.04 %
        CHECK(std::abs(m.tight / m.slack / std::exp(mu * pi) - 1) <= 0.01);
        // and on the wrap angle of history.csv: the tangent's turning over the contact, short of the whole turn by
        // what the bending turns the cable outside it (over about sqrt(EI / T) = 2 to 3 mm at each end) and the
        // resolution of the contact's edges within their elements (measured 3.1372 rad at 144 elements, 3.1278
        // with EI = 0.01 N m^2, 3.1195 with that at 72); the ratio +0.17 % off e^(mu theta)
        CHECK(std::abs(m.wrap_angle - pi) <= 0.03);
        CHECK(std::abs(m.tight / m.slack / std::exp(mu * m.wrap_angle) - 1) <= 0.01);
        // the pulled end's reaction (reactions.csv) is the tension there, to the sensor's accuracy (measured 9e-4:
        // the sensor is the end element's elastic force EA eps)
        const auto reactions = read_csv(run.folder + "/reactions.csv");
        const auto& last = reactions.rows.back();
        const double reaction = std::sqrt(last[3] * last[3] + last[4] * last[4] + (dim == 3 ? last[5] * last[5] : 0));
        const auto sensors = read_csv(run.folder + "/sensors.csv");
        CHECK(std::abs(reaction - sensors.rows.back()[sensors.column("axial_force")]) <= 2e-3 * reaction);
        // contact_force_1: the circle's resultant on the cable balances the two spans' pull T_s + T_t and the
        // wrapped cable's weight (0.016 N), all along y: measured 1.3e-3 off the sensors' tensions (which are
        // 9e-4 below the reaction at the pulled end)
        const double resultant = history.values("contact_force_1").back();
        CHECK(std::abs(resultant - (m.slack + m.tight)) <= 2e-3 * (m.slack + m.tight));
    }
    // the spatial run is the planar one turned by 30 degrees about y: the same equations in turned coordinates,
    // round-off propagated through the stick and the slip (measured 3.2e-5 N of 257 N)
    const auto planar = read_csv(scenario_runner::out_root() + "/capstan/sensors.csv");
    const auto spatial = read_csv(scenario_runner::out_root() + "/capstan_3d/sensors.csv");
    REQUIRE(planar.rows.size() == spatial.rows.size());
    const std::size_t f2 = planar.column("axial_force"), f3 = spatial.column("axial_force");
    double largest = 0;
    for (std::size_t k = 0; k < planar.rows.size(); ++k)
        largest = std::max(largest, std::abs(planar.rows[k][f2] - spatial.rows[k][f3]));
    CHECK(largest <= 1e-6 * 257.0);
}

TEST_CASE("capstan.toml on a sheave that turns with the cable: no slip, no tension difference",
          "[scenario][obstacle]") {
    // the circle turns at omega(t) = -v(t) / r0, v(t) = 0.05 sin(2 pi t / P) m/s the pull's speed and r0 the
    // radius of the cable's centre line: its surface moves with the cable. A centre given as a motion table.
    const double r0 = 0.504980198019802;
    std::ostringstream omega;
    omega.precision(17);
    omega << "angular_velocity = { type = \"sine\", amplitude = " << -0.05 / r0 << ", period = 2.0 }";
    const auto run =
        scenario_runner::run("capstan",
                             {{"friction_velocity", omega.str() + "\nfriction_velocity = 1e-3"},
                              {"center", "center = { x = 0.0, y = { type = \"constant\", value = 0.0 } }"}},
                             "_turning");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto m = capstan_measured(run, 2);
    INFO("T_slack " << m.slack << " N, T_tight " << m.tight << " N");
    // the only slip is the creep of the stretch settling, far below v_s, where the regularised friction is
    // viscous: measured 0.70 % of tension difference, against e^(mu pi) - 1 = 157 % on a fixed circle (and more on
    // one turning the other way)
    CHECK(std::abs(m.tight / m.slack - 1) <= 0.02);
}

TEST_CASE("atwood.toml: a = (m1 - m2) g / (m1 + m2 + rhoA L), the tension the same on both sides",
          "[scenario][obstacle]") {
    const auto run = scenario_runner::run("atwood");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const double m1 = 1.1, m2 = 1.0, rhoA = 0.05, L = 3.5864034982273, r0 = 0.5049796492220651, t_end = 0.5;
    // the inextensible machine with the cable's weight: as m1 falls by x, rhoA x of cable passes from m2's span to
    // m1's, so x'' = a + kappa x, kappa = 2 rhoA g / M, M = m1 + m2 + rhoA L (the wrapped cable's weight pulls
    // neither way, the arc being symmetric about the top): x = a (cosh(sqrt(kappa) t) - 1) / kappa
    const double M = m1 + m2 + rhoA * L, a = (m1 - m2) * g / M, kappa = 2 * rhoA * g / M, root = std::sqrt(kappa);
    const auto history = read_csv(run.folder + "/history.csv");
    const auto t = history.values("t"), y = history.values("tip_y");  // the tip: m2, rising by x
    // a from the least-squares fit of y = c0 + c1 t + a h(t), h = (cosh(sqrt(kappa) t) - 1) / kappa, over
    // t in [0.1, 0.5] s: c0 + c1 t takes up the release's axial transient (a delay of the masses against each
    // other, gone by 0.1 s)
    double N[3][3] = {}, b[3] = {};
    for (std::size_t k = 0; k < t.size(); ++k) {
        if (t[k] < 0.1 - 1e-9) continue;
        const double basis[3] = {1.0, t[k], (std::cosh(root * t[k]) - 1) / kappa};
        for (int i = 0; i < 3; ++i) {
            b[i] += basis[i] * y[k];
            for (int j = 0; j < 3; ++j) N[i][j] += basis[i] * basis[j];
        }
    }
    for (int i = 0; i < 3; ++i)  // Gaussian elimination of the 3 x 3 normal equations
        for (int j = i + 1; j < 3; ++j) {
            const double f = N[j][i] / N[i][i];
            for (int l = 0; l < 3; ++l) N[j][l] -= f * N[i][l];
            b[j] -= f * b[i];
        }
    const double c2 = b[2] / N[2][2];
    INFO("a " << c2 << " m/s^2, the machine's " << a);
    // within 1e-3 relative: the stiff cable (EA = 1e6 N) stretches by 1e-5 under the masses and its stretch
    // hardly changes after the release; the contact is frictionless and its penalty only makes the wrapped radius
    // 20 micrometres smaller. What remains is the discretisation: the cable's elements passing over the
    // circle make a ripple of the contact's and the bending's energy (1e-3 of a at 72 elements, 7e-5 at the
    // scenario's 144: measured -6.8e-5)
    CHECK(std::abs(c2 / a - 1) <= 1e-3);

    // the tensions at t_end, a(t) = a cosh(sqrt(kappa) t): at the masses m1 (g - a(t)) and m2 (g + a(t)), and on
    // the arc at the two material points then at one height 0.2 m round from either tangent point, equal but
    // for the inertia of the cable between them, rhoA (pi r0 - 0.4) a(t)
    const double a_end = a * std::cosh(root * t_end);
    const auto sensors = read_csv(run.folder + "/sensors.csv");
    const std::size_t force = sensors.column("axial_force");
    const double T1 = row_at(sensors, t_end, 0.0)[force], T2 = row_at(sensors, t_end, L)[force];
    const double T_left = row_at(sensors, t_end, 1.2541)[force], T_right = row_at(sensors, t_end, 2.4405)[force];
    INFO("T1 " << T1 << " N (" << m1 * (g - a_end) << "), T2 " << T2 << " N (" << m2 * (g + a_end) << "), on the arc "
               << T_left << " N and " << T_right << " N, difference " << T_left - T_right << " N ("
               << rhoA * (pi * r0 - 0.4) * a_end << ")");
    // the masses: to 1e-3, the ripple of the tension over time (+-5e-4, measured +5.4e-4 at t_end)
    CHECK(std::abs(T1 - m1 * (g - a_end)) <= 1e-3 * T1);
    CHECK(std::abs(T2 - m2 * (g + a_end)) <= 1e-3 * T2);
    // the two sides of the circle: equal to 1e-3 of the tension after the cable's inertia (measured 7e-4, the
    // cubic element's axial force on the curved cable; the raw difference is 1.9e-3 of it, and friction would make
    // it mu theta, a third, for each 0.1 of mu)
    CHECK(std::abs(T_left - T_right - rhoA * (pi * r0 - 0.4) * a_end) <= 1e-3 * T_left);
    // the energy balance closes (the obstacle's potential in load_potential, its damping in dissipated): total
    // constant to 1e-6 of the 0.055 J of kinetic energy gained (measured 1.2e-7 J)
    const auto total = history.values("total");
    double drift = 0;
    for (double e : total) drift = std::max(drift, std::abs(e - total.front()));
    CHECK(drift <= 1e-6);
}

TEST_CASE("Malformed obstacles: exit 2 naming the key, nothing written", "[scenario][obstacle]") {
    namespace fs = std::filesystem;
    struct bad_case {
        const char* name;
        std::map<std::string, std::string> replace;
        bool spatial;
        std::vector<std::string> message;
    };
    const std::vector<bad_case> cases = {
        {"radius_zero", {{"radius", "radius = 0.0"}}, false, {"obstacle.radius", "positive"}},
        {"radius_negative", {{"radius", "radius = -0.5"}}, false, {"obstacle.radius", "positive"}},
        {"radius_missing", {{"radius", ""}}, false, {"obstacle.radius", "required"}},
        {"no_diameter", {{"diameter_hydro", ""}}, false, {"cable.diameter_hydro", "required", "[[obstacle]]"}},
        {"stiffness_missing", {{"stiffness", ""}}, false, {"obstacle.stiffness", "required"}},
        {"stiffness_zero", {{"stiffness", "stiffness = 0.0"}}, false, {"obstacle.stiffness", "positive"}},
        {"damping_negative", {{"damping", "damping = -1.0"}}, false, {"obstacle.damping", "non-negative"}},
        {"friction_negative", {{"friction", "friction = -0.3"}}, false, {"obstacle.friction", "non-negative"}},
        {"friction_velocity_zero",
         {{"friction_velocity", "friction_velocity = 0.0"}},
         false,
         {"obstacle.friction_velocity", "positive"}},
        {"angular_velocity_text",
         {{"friction_velocity", "angular_velocity = \"fast\""}},
         false,
         {"obstacle.angular_velocity", "time function"}},
        {"angular_velocity_bad_function",
         {{"friction_velocity", "angular_velocity = { type = \"ramp\", start = 1.0, end = 0.5 }"}},
         false,
         {"obstacle.angular_velocity", "time function"}},
        {"center_three_numbers", {{"center", "center = [0.0, 0.0, 0.0]"}}, false, {"obstacle.center", "cable.dim = 3"}},
        {"center_missing", {{"center", ""}}, false, {"obstacle.center", "required"}},
        {"center_motion_without_y", {{"center", "center = { x = 0.0 }"}}, false, {"obstacle.center.y", "required"}},
        {"center_motion_z_in_plane",
         {{"center", "center = { x = 0.0, y = 0.0, z = 0.0 }"}},
         false,
         {"obstacle.center.z", "not a key"}},
        {"cylinder_in_plane",
         {{"type = \"circle\"", "type = \"cylinder\""}},
         false,
         {"obstacle.type", "\"circle\" in the plane"}},
        {"axis_in_plane", {{"radius", "radius = 0.5\naxis = [0.0, 0.0, 1.0]"}}, false, {"obstacle.axis", "space"}},
        {"unknown_key", {{"radius", "radius_m = 0.5"}}, false, {"obstacle.radius_m", "not a key"}},
        {"circle_in_space", {{"axis", ""}, {"type = \"cylinder\"", "type = \"circle\""}}, true, {"obstacle.type"}},
        {"cylinder_without_axis", {{"axis", ""}}, true, {"obstacle.axis", "required"}},
        {"axis_zero", {{"axis", "axis = [0.0, 0.0, 0.0]"}}, true, {"obstacle.axis", "positive length"}},
        {"radius_zero_in_space", {{"radius", "radius = 0.0"}}, true, {"obstacle.radius", "positive"}},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        std::string text = scenario_runner::scenario_text("capstan", {});
        if (c.spatial) text = in_space(text, pi / 6);
        // the replacements of scenario_text, on the (possibly turned) text: each line that starts with the key
        std::istringstream in(text);
        std::string line, edited;
        while (std::getline(in, line)) {
            for (const auto& [key, value] : c.replace) {
                const bool literal = key.find(' ') != std::string::npos;  // a whole line's start, e.g. type = "circle"
                if (line.rfind(literal ? key : key + " =", 0) == 0) line = value;
            }
            edited += line + "\n";
        }
        const auto run = scenario_runner::run_text(edited, std::string("bad_obstacle_") + c.name);
        INFO(run.messages);
        CHECK(run.exit_status == 2);
        CHECK(!fs::exists(run.folder));
        for (const auto& part : c.message) CHECK(run.messages.find(part) != std::string::npos);
    }
}

}  // namespace obstacle_test
