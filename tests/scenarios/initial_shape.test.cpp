// The scenario key `[cable] initial_shape = [[s, x, y], ...]` (in space [s, x, y, z]): the cable starts on the
// not-a-knot cubic spline through the rows (include/aancf/model/spline_shape.hpp). Its order of convergence on a
// smooth curve (the elastic catenary), the straight start from rows on a line, the mooring line's statics from
// rows sampled off its catenary against the "catenary" start, the same line in a turned vertical plane in space,
// and the refusals of malformed rows.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <aancf/model/catenary.hpp>
#include <aancf/model/spline_shape.hpp>
#include <aancf/scenario/read_scenario.hpp>
#include <aancf/scenario/scenario_problem.hpp>

#include "scenario_runner.hpp"

// (a namespace of its own: test_scenarios compiles its files as one unit, CMake UNITY_BUILD)
namespace initial_shape_test {

namespace {

constexpr double pi = 3.14159265358979323846;

/// The rows "[[s, x, y], ...]" (with z when given) as TOML, to 17 digits.
std::string toml_rows(const std::vector<std::vector<double>>& rows) {
    std::ostringstream out;
    out.precision(17);
    out << "[";
    for (std::size_t k = 0; k < rows.size(); ++k) {
        out << (k ? ", [" : "[");
        for (std::size_t i = 0; i < rows[k].size(); ++i) out << (i ? ", " : "") << std::showpoint << rows[k][i];
        out << "]";
    }
    out << "]";
    return out.str();
}

/// A cable of length 100 m on `shape` with `elements` elements, pinned at both ends, for the reader alone.
std::string cable_text(const std::string& shape, int elements) {
    return "[cable]\nlength = 100.0\nelements = " + std::to_string(elements) +
           "\nEA = 1e6\nEI = 0.0\nrhoA = 10.0\ninitial_shape = " + shape +
           "\n\n[[support]]\nat = \"start\"\ntype = \"pinned\"\n\n[[support]]\nat = \"end\"\ntype = "
           "\"pinned\"\n\n[analysis]\ntype = \"static\"\n";
}

/// The mooring line's catenary (mooring_line.toml, THEORY.md section 10.5): its submerged weight on the bed at
/// -200 m, from the anchor (0, -200) to the fairlead (800, -20).
aancf::elastic_catenary<double> mooring_catenary() {
    const double d = 0.0766;
    aancf::catenary_line<double> line;
    line.length = 850.0;
    line.axial_stiffness = 7.536e8;
    line.weight_per_length = (113.35 - 1025.0 * pi * d * d / 4) * 9.81;
    return {line, 800.0, 180.0};
}

/// mooring_line.toml's statics alone (its dynamic keys dropped), with the fairlead held by a pin, started from
/// `shape` (the `to` line dropped unless it is "catenary").
std::string mooring_static_text(const std::string& shape) {
    std::map<std::string, std::string> replace{
        {"t_end", ""}, {"dt", ""}, {"output_every", ""}, {"start_from_static", ""}, {"envelope", ""}};
    replace["initial_shape"] = "initial_shape = " + shape;
    if (shape != "\"catenary\"") replace["to"] = "";
    std::string text = scenario_runner::scenario_text("mooring_line", replace);
    text.replace(text.find("type = \"dynamic\""), 16, "type = \"static\"");
    return text;
}

/// The rows of the mooring catenary at n + 1 points uniformly spaced in s, in the vertical plane through the
/// anchor turned by `angle` about the vertical (y) axis: [s, x, y] in the plane (angle = 0 and planar), else
/// [s, x cos, y, x sin].
std::vector<std::vector<double>> mooring_rows(int n, bool spatial, double angle = 0) {
    const auto shape = mooring_catenary();
    std::vector<std::vector<double>> rows;
    for (int k = 0; k <= n; ++k) {
        const double s = k == n ? 850.0 : 850.0 * k / n;
        const auto p = shape.at(s);
        if (spatial)
            rows.push_back({s, p.x * std::cos(angle), -200.0 + p.z, p.x * std::sin(angle)});
        else
            rows.push_back({s, p.x, -200.0 + p.z});
    }
    return rows;
}

/// aancf-run on a static scenario text with a support at each end, which must succeed.
scenario_runner::run_output run_static(const std::string& text, const std::string& tag) {
    auto run = scenario_runner::run_text(text, tag);
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    REQUIRE(run.result["reactions"].size() == 2);
    return run;
}

/// |F| [N] of the second (the fairlead's) reaction of a planar run.
double fairlead_tension(const scenario_runner::run_output& run) {
    const auto& force = run.result["reactions"][1]["force"];
    return std::hypot(double(force[0]), double(force[1]));
}

/// The largest difference [N] between the reactions of a planar run and another's: planar too, or in space with
/// the plane turned by `angle` about the vertical y axis, where (f_x, f_y) is (f_x cos, f_y, f_x sin).
double reactions_difference(const scenario_runner::run_output& planar, const scenario_runner::run_output& other,
                            bool spatial, double angle = 0) {
    double difference = 0;
    for (std::size_t k = 0; k < 2; ++k) {
        const auto &a = planar.result["reactions"][k]["force"], &b = other.result["reactions"][k]["force"];
        const double fx = a[0], fy = a[1];
        const double turned_x = spatial ? fx * std::cos(angle) : fx;
        difference = std::max({difference, std::abs(double(b[0]) - turned_x), std::abs(double(b[1]) - fy)});
        if (spatial) difference = std::max(difference, std::abs(double(b[2]) - fx * std::sin(angle)));
    }
    return difference;
}

}  // namespace

TEST_CASE("initial_shape rows: the nodes on the spline through a catenary converge at its order",
          "[scenario][initial_shape]") {
    // a freely hanging elastic catenary, 100 m of EA = 1e6 N under w = 100 N/m: stretched by up to 0.5 %, so the
    // slopes carry the stretch the rows imply
    aancf::catenary_line<double> line;
    line.length = 100.0;
    line.axial_stiffness = 1e6;
    line.weight_per_length = 100.0;
    line.on_seabed = false;
    const aancf::elastic_catenary<double> curve(line, 80.0, 10.0);
    const int elements = 37;  // nodes between the rows (37 is prime to every row count)
    std::vector<double> position_error, slope_error;
    for (int n : {8, 16, 32, 64}) {
        std::vector<std::vector<double>> rows;
        for (int k = 0; k <= n; ++k) {
            const double s = k == n ? 100.0 : 100.0 * k / n;
            rows.push_back({s, curve.x(s), curve.z(s)});
        }
        const auto s = aancf::scenarios::read_scenario(cable_text(toml_rows(rows), elements), "rows.toml");
        REQUIRE(s.cable.initial_shape == "rows");
        const auto mesh = aancf::scenarios::initial_mesh(s);
        const Eigen::VectorXd q = aancf::scenarios::initial_configuration<2>(s, mesh);
        double position = 0, slope = 0;
        for (std::size_t j = 0; j < mesh.node_count(); ++j) {
            const double sj = mesh.node_at(j).s;
            position = std::max(position, (q.segment<2>(4 * j) - Eigen::Vector2d(curve.x(sj), curve.z(sj))).norm());
            slope = std::max(slope, (q.segment<2>(4 * j + 2) - curve.slope(sj)).norm());
        }
        // the end nodes lie on the first and the last row exactly (the Hermite basis is exact at t = 0 and 1)
        CHECK(q(0) == rows.front()[1]);
        CHECK(q(1) == rows.front()[2]);
        CHECK(q(4 * elements) == rows.back()[1]);
        CHECK(q(4 * elements + 1) == rows.back()[2]);
        position_error.push_back(position);
        slope_error.push_back(slope);
    }
    for (std::size_t k = 0; k + 1 < position_error.size(); ++k) {
        const double position_order = std::log2(position_error[k] / position_error[k + 1]);
        const double slope_order = std::log2(slope_error[k] / slope_error[k + 1]);
        INFO("rows " << (8 << k) << " -> " << (16 << k) << ": position error " << position_error[k] << " -> "
                     << position_error[k + 1] << " m (order " << position_order << "), slope error " << slope_error[k]
                     << " -> " << slope_error[k + 1] << " (order " << slope_order << ")");
        // not-a-knot: O(h^4) in position, O(h^3) in slope (de Boor, chapter IV); measured 4.4, 5.4, 4.0 and 3.4,
        // 3.2, 3.1 over the three halvings; 3.7 and 2.7 leave room below the asymptotic 4 and 3, and a natural
        // spline (its straight ends: measured 2.0, 4.0, 2.8 and 1.0 on the same rows) or a linear interpolant
        // (O(h^2), O(h)) would fail them
        CHECK(position_order >= 3.7);
        CHECK(slope_order >= 2.7);
    }
    // 65 rows on the 100 m catenary: measured 1.1e-6 m and 1.0e-5 (of the slope, against its 0.5 % stretch)
    CHECK(position_error.back() <= 2e-6);
    CHECK(slope_error.back() <= 2e-5);
}

TEST_CASE("cubic_spline_curve: not-a-knot reproduces a cubic through uneven rows; bad rows are refused",
          "[scenario][initial_shape]") {
    // r(s) cubic in each coordinate: the not-a-knot spline is that cubic (its end conditions hold for it, and the
    // spline is unique), so through 6 unevenly spaced rows it is met to round-off of the O(10) values
    const auto r = [](double s) { return Eigen::Vector2d(1 + 2 * s - 0.5 * s * s + 0.3 * s * s * s, s - s * s * s); };
    const auto dr = [](double s) { return Eigen::Vector2d(2 - s + 0.9 * s * s, 1 - 3 * s * s); };
    const std::vector<double> s{0.0, 0.3, 1.1, 1.5, 2.6, 3.0};
    Eigen::Matrix2Xd points(2, 6);
    for (int k = 0; k < 6; ++k) points.col(k) = r(s[k]);
    const aancf::cubic_spline_curve<double, 2> curve(s, points);
    double position = 0, slope = 0;
    for (int i = 0; i <= 300; ++i) {
        const double x = 0.01 * i;
        position = std::max(position, (curve.position(x) - r(x)).norm());
        slope = std::max(slope, (curve.derivative(x) - dr(x)).norm());
    }
    INFO("position " << position << ", slope " << slope);
    CHECK(position <= 1e-13);  // measured 7.9e-15
    CHECK(slope <= 1e-12);     // measured 1.8e-14
    // three rows: the parabola through them
    const Eigen::Matrix2Xd parabola = (Eigen::Matrix2Xd(2, 3) << 1, 2, 5, 0, 3, 6).finished();  // x = s^2 + 1
    const aancf::cubic_spline_curve<double, 2> three({0.0, 1.0, 2.0}, parabola);
    CHECK(three.position(0.5)(0) == Approx(1.25).epsilon(1e-14));
    CHECK(three.derivative(1.5)(0) == Approx(3.0).epsilon(1e-14));
    CHECK(three.derivative(1.5)(1) == Approx(3.0).epsilon(1e-14));
    // refused: s not ascending, one row, a point not finite; a mesh the rows do not span
    CHECK_THROWS_WITH((aancf::cubic_spline_curve<double, 2>({0.0, 2.0, 1.0, 3.0}, Eigen::Matrix2Xd::Zero(2, 4))),
                      Catch::Contains("s must be strictly ascending"));
    CHECK_THROWS_WITH((aancf::cubic_spline_curve<double, 2>({0.0}, Eigen::Matrix2Xd::Zero(2, 1))),
                      Catch::Contains("at least 2"));
    Eigen::Matrix2Xd bad = Eigen::Matrix2Xd::Zero(2, 2);
    bad(1, 1) = std::nan("");
    CHECK_THROWS_WITH((aancf::cubic_spline_curve<double, 2>({0.0, 1.0}, bad)), Catch::Contains("finite"));
    CHECK_THROWS_WITH(aancf::spline_nodal_coordinates(curve, aancf::line_mesh<double>(2.0, 4)),
                      Catch::Contains("last row's s"));
}

TEST_CASE("initial_shape rows: rows on a straight line give the straight start", "[scenario][initial_shape]") {
    // the straight start of stretch 0.01 along d = (0.6, -0.8) from (2, 3), r = start + 1.01 s d; the same line
    // through 7 rows unevenly spaced
    const std::string straight =
        "[cable]\nlength = 100.0\nelements = 23\nstart = [2.0, 3.0]\ndirection = [0.6, "
        "-0.8]\nstretch = 0.01\nEA = 1e6\nEI = 0.0\nrhoA = 10.0\n\n[analysis]\ntype = "
        "\"static\"\n";
    const auto reference = aancf::scenarios::read_scenario(straight, "straight.toml");
    const auto mesh = aancf::scenarios::initial_mesh(reference);
    const Eigen::VectorXd q_straight = aancf::scenarios::initial_configuration<2>(reference, mesh);
    std::vector<std::vector<double>> rows;
    for (double s : {0.0, 3.0, 17.5, 40.0, 41.0, 77.7, 100.0})
        rows.push_back({s, 2.0 + 1.01 * s * 0.6, 3.0 - 1.01 * s * 0.8});
    const auto s = aancf::scenarios::read_scenario(cable_text(toml_rows(rows), 23), "rows.toml");
    const Eigen::VectorXd q = aancf::scenarios::initial_configuration<2>(s, mesh);
    REQUIRE(q.size() == q_straight.size());
    double position = 0, slope = 0;
    for (Eigen::Index j = 0; j < q.size() / 4; ++j) {
        position = std::max(position, (q.segment<2>(4 * j) - q_straight.segment<2>(4 * j)).norm());
        slope = std::max(slope, (q.segment<2>(4 * j + 2) - q_straight.segment<2>(4 * j + 2)).norm());
    }
    INFO("position " << position << " m, slope " << slope);
    // round-off: the spline of a line is the line (every d_k equal), up to the rounding of the rows' divided
    // differences and the Hermite sums, a few eps times the 100 m coordinates and the unit slopes
    CHECK(position <= 1e-12 * 100.0);
    CHECK(slope <= 1e-12);
    // two rows, the ends alone: the straight line through them
    const auto two = aancf::scenarios::read_scenario(cable_text(toml_rows({rows.front(), rows.back()}), 23), "2.toml");
    const Eigen::VectorXd q_two = aancf::scenarios::initial_configuration<2>(two, mesh);
    CHECK((q_two - q_straight).cwiseAbs().maxCoeff() <= 1e-12 * 100.0);
}

TEST_CASE("initial_shape rows: the mooring line's statics from rows off its catenary reach the catenary start's",
          "[scenario][initial_shape][seabed]") {
    const auto from_catenary = run_static(mooring_static_text("\"catenary\""), "rows_mooring_catenary");
    // 86 rows, 10 m apart: the spline misses the catenary by up to 6.5 mm in position and 2.6e-3 in slope, next
    // to the touchdown (408 m; its curvature jumps there), a start the statics must correct
    const auto from_rows = run_static(mooring_static_text(toml_rows(mooring_rows(85, false))), "rows_mooring_rows");
    const double T_F = fairlead_tension(from_catenary);
    const double difference = reactions_difference(from_catenary, from_rows, false);
    INFO("fairlead tension " << T_F << " N, the reactions differ by " << difference << " N");
    // one equilibrium, reached from both starts to the solver's relative tolerance, 1e-10 (of the residual,
    // the forces of the order of T_F); Newton's last step takes both far below it: measured 6.3e-9 N, 9e-15 T_F
    CHECK(difference <= 1e-10 * T_F);
    CHECK(std::abs(double(from_rows.result["touchdown_s"]) - double(from_catenary.result["touchdown_s"])) <= 1e-6);
}

TEST_CASE("initial_shape rows in space: rows in a turned vertical plane give the planar statics turned",
          "[scenario][initial_shape][spatial]") {
    const double angle = pi / 6;
    const auto planar = run_static(mooring_static_text(toml_rows(mooring_rows(85, false))), "rows_mooring_planar");
    // the same line in space: dim = 3, the plane turned by 30 degrees about the vertical, the fairlead pinned
    std::string text = mooring_static_text(toml_rows(mooring_rows(85, true, angle)));
    const auto replace = [&](const std::string& from, const std::string& to) {
        const auto at = text.find(from);
        REQUIRE(at != std::string::npos);
        text.replace(at, from.size(), to);
    };
    replace("gravity = [0.0, -9.81]", "gravity = [0.0, -9.81, 0.0]");
    replace("[cable]\n", "[cable]\ndim = 3\n");
    replace("start = [0.0, -200.0]", "start = [0.0, -200.0, 0.0]");
    // the fairlead: prescribed x (at rest in statics) and slider y of the planar line; in space also z held
    replace("coordinate = \"y\"",
            "coordinate = \"y\"\n\n[[support]]\nat = \"end\"\ntype = \"slider\"\ncoordinate = \"z\"");
    const auto spatial = run_static(text, "rows_mooring_spatial");
    const double T_F = fairlead_tension(planar);
    const double difference = reactions_difference(planar, spatial, true, angle);
    INFO("fairlead tension " << T_F << " N, planar and spatial reactions differ by " << difference << " N");
    // the same discrete equilibrium in a turned frame, each solved to the solver's relative tolerance 1e-10;
    // measured 5.2e-10 N, 8e-16 T_F (round-off)
    CHECK(difference <= 1e-10 * T_F);
    CHECK(std::abs(double(spatial.result["touchdown_s"]) - double(planar.result["touchdown_s"])) <= 1e-6);
}

TEST_CASE("Malformed initial_shape rows: exit 2 naming the key, nothing written", "[scenario][initial_shape]") {
    namespace fs = std::filesystem;
    struct bad_case {
        const char* name;
        std::string rows;
        std::vector<std::string> message;
        std::string keep_to = "";  // a `to` line left in
    };
    const std::vector<bad_case> cases = {
        {"descending",
         "[[0.0, 0.0, -200.0], [500.0, 400.0, -200.0], [400.0, 500.0, -150.0], [850.0, 800.0, -20.0]]",
         {"cable.initial_shape", "row 3 of 4", "ascending"}},
        {"first_not_zero", "[[1.0, 0.0, -200.0], [850.0, 800.0, -20.0]]", {"cable.initial_shape", "first row", "0"}},
        {"last_not_length",
         "[[0.0, 0.0, -200.0], [800.0, 800.0, -20.0]]",
         {"cable.initial_shape", "last row", "length, 850 m"}},
        {"row_of_3d",
         "[[0.0, 0.0, -200.0, 0.0], [850.0, 800.0, -20.0, 0.0]]",
         {"cable.initial_shape", "row 1 of 2", "[s, x, y]", "cable.dim = 3"}},
        {"short_row", "[[0.0, 0.0, -200.0], [850.0, 800.0]]", {"cable.initial_shape", "row 2 of 2", "3 finite"}},
        {"not_finite",
         "[[0.0, 0.0, -200.0], [425.0, nan, -100.0], [850.0, 800.0, -20.0]]",
         {"cable.initial_shape", "row 2 of 3", "finite"}},
        {"infinite_s",
         "[[0.0, 0.0, -200.0], [inf, 1.0, -100.0], [850.0, 800.0, -20.0]]",
         {"cable.initial_shape", "row 2 of 3", "finite"}},
        {"rows_too_close",
         "[[0.0, 0.0, -200.0], [1e-310, 100.0, -200.0], [850.0, 800.0, -20.0]]",
         {"cable.initial_shape", "gives no spline", "finite"}},
        {"one_row", "[[0.0, 0.0, -200.0]]", {"cable.initial_shape", "2 to 100000 rows", "got 1"}},
        {"not_a_shape", "\"spline\"", {"cable.initial_shape", "\"straight\", \"catenary\" or rows", "got \"spline\""}},
        {"to_with_rows",
         "[[0.0, 0.0, -200.0], [850.0, 800.0, -20.0]]",
         {"cable.to", "catenary"},
         "to = [800.0, -20.0]"},
        {"stretch_with_rows",
         "[[0.0, 0.0, -200.0], [850.0, 800.0, -20.0]]",
         {"cable.stretch", "rows"},
         "stretch = 0.01"},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        std::string text = mooring_static_text(c.rows);
        if (!c.keep_to.empty()) text.replace(text.find("EA ="), 0, c.keep_to + "\n");
        const auto run = scenario_runner::run_text(text, std::string("bad_rows_") + c.name);
        INFO(run.messages);
        CHECK(run.exit_status == 2);
        CHECK(!fs::exists(run.folder));
        for (const auto& part : c.message) CHECK(run.messages.find(part) != std::string::npos);
    }
    // in space a planar row is too short
    const auto s3 = cable_text("[[0.0, 0.0, 0.0], [100.0, 100.0, 0.0]]", 4);
    std::string text = s3;
    text.replace(text.find("length ="), 0, "dim = 3\n");
    const auto run = scenario_runner::run_text(text, "bad_rows_planar_in_space");
    INFO(run.messages);
    CHECK(run.exit_status == 2);
    CHECK(!fs::exists(run.folder));
    CHECK(run.messages.find("row 1 of 2 must be 4 finite numbers [s, x, y, z]") != std::string::npos);
}

}  // namespace initial_shape_test
