// aancf-run on mooring_line_bending.toml (THEORY.md section 10.7, docs/ADAPTIVITY.md): the bending boundary layer
// at the touchdown point against its closed form in statics, and the adaptive mesh that follows the touchdown
// point through the fairlead's surge against a fixed mesh that is fine wherever the touchdown point goes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_runner.hpp"

// (a namespace of its own: test_scenarios compiles its files as one unit, CMake UNITY_BUILD)
namespace touchdown_test {

namespace {
using scenario_runner::read_csv;
constexpr double pi = 3.14159265358979323846;
constexpr double EI = 2.0e5, d_h = 0.0766;
const double submerged_weight = (113.35 - 1025.0 * pi * d_h * d_h / 4) * 9.81;  // w_s [N/m]

/// The scenario's text with its [adaptivity] table replaced by `table` (empty: a fixed mesh).
std::string with_adaptivity(std::string text, const std::string& table) {
    const auto from = text.find("\n[adaptivity]\n") + 1, to = text.find("\n[output]\n") + 1;
    return text.replace(from, to - from, table);
}

/// The largest bending moment of envelope.csv and where it is.
std::pair<double, double> largest_moment(const std::string& folder) {
    const auto envelope = read_csv(folder + "/envelope.csv");
    const auto s = envelope.values("s"), m = envelope.values("bending_moment_max");
    const auto k = std::max_element(m.begin(), m.end()) - m.begin();
    return {m[k], s[k]};
}

/// The nodes of a fixed graded mesh by hand: elements of `fine` m over [a, b] (the zone the touchdown point
/// sweeps), 42.5 m elsewhere (the scenario's coarse mesh), halving in between.
std::vector<double> graded_nodes(double fine, double a, double b) {
    const double L = 850, coarse = 42.5;
    std::vector<double> levels;
    for (double h = coarse / 2; h > 1.01 * fine; h /= 2) levels.push_back(h);
    double span = 0;
    for (double h : levels) span += h;
    std::vector<double> nodes;
    const double left = a - span, right = b + span;
    const int n_left = std::max(1, int(std::lround(left / coarse)));
    for (int i = 0; i <= n_left; ++i) nodes.push_back(i * left / n_left);
    for (double h : levels) nodes.push_back(nodes.back() + h);
    const int n_fine = int(std::lround((b - a) / fine));
    for (int i = 1; i <= n_fine; ++i) nodes.push_back(a + i * (b - a) / n_fine);
    for (auto h = levels.rbegin(); h != levels.rend(); ++h) nodes.push_back(nodes.back() + *h);
    const int n_right = std::max(1, int(std::lround((L - right) / coarse)));
    for (int i = 1; i <= n_right; ++i) nodes.push_back(right + i * (L - right) / n_right);
    nodes.back() = L;
    return nodes;
}

std::string nodes_line(const std::vector<double>& nodes) {
    std::ostringstream line;
    line.precision(17);
    line << "nodes = [";
    for (std::size_t i = 0; i < nodes.size(); ++i) line << (i ? ", " : "") << nodes[i];
    line << "]";
    return line.str();
}
}  // namespace

TEST_CASE("mooring_line_bending.toml statics: the moment rises to EI w_s / H at the touchdown point",
          "[scenario][seabed][adaptivity]") {
    // the scenario's statics with its [adaptivity] at a tenth of its tolerance (0.05 J^(1/2)): the dynamic run's
    // 0.5 leaves the static layer, whose moment is a twelfth of the dynamic one, to 2.6 % (29 elements)
    std::string text = scenario_runner::scenario_text("mooring_line_bending", {{"t_end", ""},
                                                                               {"dt", ""},
                                                                               {"output_every", ""},
                                                                               {"start_from_static", ""},
                                                                               {"envelope", ""},
                                                                               {"check_every", ""},
                                                                               {"min_dwell", ""},
                                                                               {"tolerance", "tolerance = 0.05"}});
    text.replace(text.find("type = \"dynamic\""), 16, "type = \"static\"");
    const auto run = scenario_runner::run_text(text, "mooring_bending_static");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    CHECK(bool(run.result["adaptivity"]["converged"]));
    const double H = -double(run.result["reactions"][0]["force"][0]);
    const auto configuration = read_csv(run.folder + "/configuration.csv");
    const auto s = configuration.values("s"), moment = configuration.values("bending_moment");
    const auto k = std::max_element(moment.begin(), moment.end()) - moment.begin();
    const double touchdown = run.result["touchdown_s"];
    INFO("H " << H << " N, largest moment " << moment[k] << " N m at s = " << s[k] << " m, touchdown " << touchdown
              << " m, " << run.result["final_elements"] << " elements");
    // Away from the boundary layer the line is the catenary, whose curvature at its lowest point is w_s / H
    // (per reference length: the stretch cancels, THEORY.md section 10.7); on the bed side the beam on the
    // elastic foundation under tension, EI y'''' - H y'' + k d_h y = 0, has real roots (H^2 > 4 EI k d_h) and
    // no overshoot, so the moment rises monotonically to EI w_s / H, short of it by the catenary's own decrease
    // over the layer, of order sqrt(EI/H) w_s / H = 1.4e-3 (uniform 640 to 2560 elements: -2.6e-4). The
    // adaptive mesh's peak, sampled at 16 points per element: measured +4.0e-4 at 63 elements; 5e-3 would
    // catch a layer left unresolved (the scenario's 0.5 J^(1/2) leaves it 2.6 % high, as 160 uniform elements do)
    CHECK(std::abs(moment[k] / (EI * submerged_weight / H) - 1) <= 5e-3);
    // the peak lies within a few layer widths of the end of the contact (measured 7.6 m beyond it)
    CHECK(std::abs(s[k] - touchdown) <= 10.0);
}

TEST_CASE("mooring_line_bending.toml: the adaptive mesh follows the touchdown point and keeps the peak moment",
          "[scenario][seabed][adaptivity]") {
    const std::vector<double> times{2.5, 5.0, 7.5, 9.0};  // lifting off, turning, landing fast, landed
    const auto adaptive = scenario_runner::run("mooring_line_bending", {}, "", "snapshots = [2.5, 5.0, 7.5, 9.0]\n");
    INFO(adaptive.messages);
    REQUIRE(adaptive.exit_status == 0);
    // the fixed mesh by hand: 0.66 m (42.5 m / 64) over the zone the touchdown point sweeps (measured 297 to
    // 421 m), 42.5 m elsewhere; its peak moment is within 1.2 % of the converged value (docs/RESULTS.md)
    const auto nodes = graded_nodes(42.5 / 64, 290.0, 425.0);
    std::string text = with_adaptivity(scenario_runner::scenario_text("mooring_line_bending", {}), "");
    text.replace(text.find("elements = 20"), 13, nodes_line(nodes));
    const auto graded = scenario_runner::run_text(text, "mooring_line_bending_graded");
    INFO(graded.messages);
    REQUIRE(graded.exit_status == 0);

    const auto [m_adaptive, s_adaptive] = largest_moment(adaptive.folder);
    const auto [m_graded, s_graded] = largest_moment(graded.folder);
    const auto history = read_csv(adaptive.folder + "/history.csv");
    const auto t = history.values("t"), touchdown = history.values("touchdown_s"), count = history.values("elements");
    double mean_count = 0;
    for (double n : count) mean_count += n / double(count.size());
    const auto [low, high] = std::minmax_element(touchdown.begin(), touchdown.end());
    INFO("largest moment: adaptive " << m_adaptive << " N m at s = " << s_adaptive << " m, graded " << m_graded
                                     << " N m at s = " << s_graded << " m; touchdown " << *low << " to " << *high
                                     << " m; elements: mean " << mean_count << ", at most "
                                     << *std::max_element(count.begin(), count.end()) << ", graded "
                                     << nodes.size() - 1);
    // the touchdown point runs along 124 m of line (a mesh refined once, where the line starts, would miss it)
    CHECK(*high - *low > 100.0);
    // both meshes are as fine where the moment peaks (at the touchdown point, landing fast), so their peaks agree
    // well within their own error of 1.2 % (measured 0.04 %); 2 % is the bound on the error
    CHECK(std::abs(m_adaptive - m_graded) <= 0.02 * m_graded);
    CHECK(std::abs(s_adaptive - s_graded) <= 5.0);
    // at most 0.3 times the graded mesh's elements on average over the run (measured 52 of 227: 0.23)
    CHECK(mean_count <= 0.3 * double(nodes.size() - 1));

    // no churn: an interval of the mesh is divided again only where the touchdown point turns back or a wave
    // passes (measured: of 668 intervals divided, 599 once, 57 twice, 12 three or four times); a marker that
    // flip-flops divides the same intervals at every check
    std::map<std::pair<double, double>, int> divided;  // (x0, x1) of each divided element: how often
    std::ifstream events(adaptive.folder + "/events.csv");
    std::string line;
    std::getline(events, line);  // t,action,element,x0,x1,...
    while (std::getline(events, line)) {
        const auto cells = scenario_runner::split(line);
        if (cells.at(1) == "divide") ++divided[{std::stod(cells.at(3)), std::stod(cells.at(4))}];
    }
    std::size_t repeated = 0;
    for (const auto& [interval, times_divided] : divided) repeated += times_divided > 2;
    INFO(divided.size() << " intervals divided, " << repeated << " more than twice");
    CHECK(divided.size() > 100);
    CHECK(double(repeated) <= 0.05 * double(divided.size()));

    // at the snapshot times the mesh at least four halvings finer than the coarse one reaches the touchdown point, to
    // within the 1 m it moves between two checks (check_every = 5 steps, 0.025 s; the scenario's comment): the
    // fine zone runs with it and may be a check ahead (measured: the touchdown point in an element of 1.5, 1.1,
    // 0.23, 0.93 m; with the Newton tolerances of THEORY.md section 3.2 in one of 3.55, 2.0, 0.31, 0.78 m, at 2.5 s
    // 0.59 m behind the fine zone it moves towards at 35 m/s), and the coarse mesh is kept away from it
    const auto snapshots = read_csv(adaptive.folder + "/snapshots.csv");
    const auto snapshot_t = snapshots.values("t"), snapshot_s = snapshots.values("s");
    for (double time : times) {
        std::vector<double> mesh;
        for (std::size_t i = 0; i < snapshot_t.size(); ++i)
            if (std::abs(snapshot_t[i] - time) < 1e-9) mesh.push_back(snapshot_s[i]);
        const auto row = std::find_if(t.begin(), t.end(), [&](double x) { return std::abs(x - time) < 1e-9; });
        REQUIRE(row != t.end());
        const double at = touchdown[std::size_t(row - t.begin())];
        const auto right = std::upper_bound(mesh.begin(), mesh.end(), at);
        REQUIRE(right != mesh.begin());
        REQUIRE(right != mesh.end());
        double longest = 0, to_fine = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i + 1 < mesh.size(); ++i) {
            longest = std::max(longest, mesh[i + 1] - mesh[i]);
            if (mesh[i + 1] - mesh[i] <= 42.5 / 16 + 1e-9)  // the distance from the touchdown point to this element
                to_fine = std::min(to_fine, std::max({0.0, mesh[i] - at, at - mesh[i + 1]}));
        }
        INFO("t = " << time << " s: touchdown at " << at << " m in an element of " << *right - *(right - 1) << " m, "
                    << to_fine << " m from the fine zone; the longest " << longest << " m");
        CHECK(to_fine <= 1.0);
        CHECK(*right - *(right - 1) <= 42.5 / 8 + 1e-9);
        CHECK(longest == Approx(42.5));
    }
}

}  // namespace touchdown_test
