// The winch scenarios of aancf-run (examples/scenarios/lowering.toml and tension_winch.toml; THEORY.md sections
// 11.3 and 11.6) against their references: the tension at the winch against the inextensible (M + rhoA l)(g - l''),
// the model's length against the paid-out length, no jump of the tension at a division, the same run in space, a
// reel-in that min_length stops (said in run.json), a constant-tension winch's tension, law and max_rate, and the
// winch's bad input (exit 2 naming the key, nothing written).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "aancf/model/time_function.hpp"
#include "scenario_runner.hpp"

// (a namespace of its own: test_scenarios compiles its files as one unit, CMake UNITY_BUILD)
namespace winch_test {

namespace {
/// The overrides that run a planar vertical scenario in space, in the plane z = 0 (gravity and the cable along -y).
const std::map<std::string, std::string> vertical_in_space = {{"gravity", "gravity = [0.0, -9.81, 0.0]"},
                                                              {"direction", "dim = 3\ndirection = [0.0, -1.0, 0.0]"}};
const auto lowering_rate = aancf::time_function<double>::smooth_step(0.5, 1.5, 0.0, 0.5);
constexpr double tip_mass = 10.0, rhoA = 1.0, g = 9.81, L0 = 10.0;

struct lowering_check {
    double worst = 0, jump_at_division = 0, jump_elsewhere = 0, length_error = 0;
    int divisions = 0;
};

lowering_check check_history(const scenario_runner::csv_table& history) {
    lowering_check c;
    const auto t = history.values("t"), tension = history.values("winch_tension_1"), length = history.values("length");
    const auto elements = history.values("elements");
    for (std::size_t k = 0; k < t.size(); ++k) {
        const double l = L0 + lowering_rate.integral(0.0, t[k]);
        const double exact = (tip_mass + rhoA * l) * (g - lowering_rate(t[k]).rate);
        c.worst = std::max(c.worst, std::abs(tension[k] - exact) / exact);
        c.length_error = std::max(c.length_error, std::abs(length[k] - l));
        if (k == 0) continue;
        const double jump = std::abs(tension[k] - tension[k - 1]);
        const bool divided = elements[k] != elements[k - 1];
        c.divisions += divided;
        double& worst_jump = divided ? c.jump_at_division : c.jump_elsewhere;
        worst_jump = std::max(worst_jump, jump);
    }
    return c;
}
}  // namespace

TEST_CASE("lowering.toml: the winch's tension is (M + rhoA l)(g - l''), with no jump at a division",
          "[scenario][winch]") {
    const auto run = scenario_runner::run("lowering");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto history = scenario_runner::read_csv(run.folder + "/history.csv");
    const lowering_check c = check_history(history);
    INFO("worst relative tension error " << c.worst << ", largest tension step " << c.jump_at_division
                                         << " N over a division, " << c.jump_elsewhere << " N elsewhere");
    // the static start holds the stiff cable to the static solver's tolerance (its tension 4e-4 off, which the
    // undamped axial mode then keeps), the static strain is 2e-6: 1e-3
    CHECK(c.worst < 1e-3);
    // the length is the paid-out length's closed form (history.csv's 12 significant digits of 12 m: 1e-10)
    CHECK(c.length_error <= 1e-9);
    CHECK(c.divisions == 2);
    CHECK(c.jump_at_division <= c.jump_elsewhere);
    CHECK(double(run.result["winch"]["final_length"]) == Approx(L0 + lowering_rate.integral(0.0, 4.5)).epsilon(1e-14));
    CHECK(run.result["winch"]["stopped_at_min_length"] == false);

    SECTION("in space the same run has the same tension") {
        const auto spatial = scenario_runner::run("lowering", vertical_in_space, "_3d");
        INFO(spatial.messages);
        REQUIRE(spatial.exit_status == 0);
        const auto tension = history.values("winch_tension_1");
        const auto tension_3d = scenario_runner::read_csv(spatial.folder + "/history.csv").values("winch_tension_1");
        REQUIRE(tension_3d.size() == tension.size());
        double worst = 0;
        for (std::size_t k = 0; k < tension.size(); ++k) worst = std::max(worst, std::abs(tension_3d[k] - tension[k]));
        // the motion stays in the plane: the two cables differ by round-off in Newton's iterates (its tolerance
        // 1e-9 m of a cable with EA = 1e8 N: 0.1 N at most; measured below 1e-6 N)
        CHECK(worst < 1e-3);
    }
}

TEST_CASE("A reel-in that would go below min_length stops there and says so", "[scenario][winch]") {
    const auto run = scenario_runner::run(
        "lowering",
        {{"rate", "rate = { type = \"smooth_step\", start = 0.5, end = 1.5, from = 0.0, to = -0.5 }"},
         {"min_length", "min_length = 9.0"}},
        "_reel_in");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    CHECK(run.result["winch"]["stopped_at_min_length"] == true);
    CHECK(double(run.result["winch"]["final_length"]) == Approx(9.0).epsilon(1e-14));
    // 1 m reeled in: without the stop, 1.75 m by 4.5 s; the stop comes when the paid-out length reaches -1 m
    const double stop = double(run.result["winch"]["stopped_at"]);
    CHECK(stop > 3.0);
    CHECK(stop < 3.5);
    const auto history = scenario_runner::read_csv(run.folder + "/history.csv");
    CHECK(history.values("winch_rate_1").back() == 0.0);
    // After the stop (THEORY.md section 11.3) the stepper restarts and the run stays physical: the stopped winch does
    // no work and HHT's alpha only takes energy out, so the cable's energy (kinetic + strain + gravity's potential)
    // never rises above its value at the last output before the stop (1e-6 J: the 12 digits of ~1280 J); the
    // winch's tension stays below 20 kN (the relief wave v sqrt(EA rhoA) = 5 kN, doubled where it reflects, on the
    // static 186 N; measured 7.7 kN). Without the restart: 3.9e8 J and 1.7e8 N 0.02 s after the stop.
    const auto t = history.values("t"), rate = history.values("winch_rate_1"),
               tension = history.values("winch_tension_1");
    const auto kinetic = history.values("kinetic"), strain = history.values("strain"),
               gravity = history.values("gravity");
    std::size_t first_stopped = 0;
    while (first_stopped < t.size() && !(t[first_stopped] > 1.5 && rate[first_stopped] == 0.0)) ++first_stopped;
    REQUIRE(first_stopped > 0);
    REQUIRE(first_stopped < t.size());
    const double before = kinetic[first_stopped - 1] + strain[first_stopped - 1] + gravity[first_stopped - 1];
    double rise = -1e300, largest_tension = 0;
    for (std::size_t k = first_stopped; k < t.size(); ++k) {
        rise = std::max(rise, kinetic[k] + strain[k] + gravity[k] - before);
        largest_tension = std::max(largest_tension, std::abs(tension[k]));
    }
    INFO("stop at t = " << t[first_stopped] << " s; energy rise " << rise << " J; largest tension " << largest_tension);
    CHECK(rise < 1e-6);
    CHECK(largest_tension < 2e4);
}

TEST_CASE("tension_winch.toml: the winch holds its set tension, and the length moves as (M + rhoA l)(g - l'') = T",
          "[scenario][winch]") {
    const auto run = scenario_runner::run("tension_winch");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto history = scenario_runner::read_csv(run.folder + "/history.csv");
    const auto t = history.values("t"), tension = history.values("winch_tension_1"), length = history.values("length");
    const auto rate = history.values("winch_rate_1"), elements = history.values("elements");
    const auto set = aancf::time_function<double>::smooth_step(0.5, 1.5, 196.2, 180.0);
    double worst_tension = 0, worst_law = 0, fastest = 0;
    for (std::size_t k = 1; k + 1 < t.size(); ++k) {
        const double T_set = set(t[k]).value;
        if (elements[k] == elements[k - 1])
            worst_tension = std::max(worst_tension, std::abs(tension[k] - T_set) / T_set);
        // l'' by central differences of the output's lengths (0.01 s apart; 12 digits of 12 m: 1e-7 m/s^2 of
        // round-off, truncation h^2 l'''' / 12 ~ 1e-5 m/s^2)
        const double h = t[k + 1] - t[k], l_dd = (length[k + 1] - 2 * length[k] + length[k - 1]) / (h * h);
        worst_law = std::max(worst_law, std::abs((tip_mass + rhoA * length[k]) * (g - l_dd) - T_set) / T_set);
        fastest = std::max(fastest, rate[k]);
    }
    INFO("tension error " << worst_tension << " of T_set, law error " << worst_law << ", fastest " << fastest
                          << " m/s");
    // the drive's tolerance, 1e-6 of T_set, at the steps without a division (at one the stepper's restart solves
    // the multipliers afresh); history.csv's 12 digits: 1e-11
    CHECK(worst_tension <= 1.01e-6);
    // the inextensible law: the cable's stretch (2e-5 m) changes by 10 % over the run, and the differences'
    // truncation: measured 2e-6 of T_set; bound 1e-4
    CHECK(worst_law < 1e-4);
    CHECK(fastest < 3.0);  // below max_rate: the drive, not the limit, set the rate
    CHECK(elements.back() > elements.front());

    SECTION("with max_rate = 1 m/s the winch runs at it once it gets there, and the tension is what the cable makes") {
        const auto capped = scenario_runner::run("tension_winch", {{"max_rate", "max_rate = 1.0"}}, "_max_rate");
        INFO(capped.messages);
        REQUIRE(capped.exit_status == 0);
        const auto h = scenario_runner::read_csv(capped.folder + "/history.csv");
        const auto u = h.values("winch_rate_1"), T = h.values("winch_tension_1"), time = h.values("t");
        const auto at_limit = std::find(u.begin(), u.end(), 1.0);
        REQUIRE(at_limit != u.end());
        for (auto k = at_limit; k != u.end(); ++k) CHECK(*k == 1.0);
        CHECK(T.back() > set(time.back()).value);  // it cannot let go as fast as T_set asks
    }
    SECTION("with an error-controlled step the winch holds its tension and the law as well") {
        // time_tolerance 1e-5 (THEORY.md section 3.7): steps of 1 to 10 ms, outputs at the same times
        const auto controlled =
            scenario_runner::run("tension_winch", {{"dt", "dt = 1e-3\ntime_tolerance = 1e-5"}}, "_controlled");
        INFO(controlled.messages);
        REQUIRE(controlled.exit_status == 0);
        const auto h = scenario_runner::read_csv(controlled.folder + "/history.csv");
        const auto time = h.values("t"), T = h.values("winch_tension_1"), l = h.values("length");
        const auto count = h.values("elements");
        const auto report = nlohmann::json::parse(scenario_runner::read_text(controlled.folder + "/run.json"));
        const double steps = report["step_control"]["steps"];
        REQUIRE(time.size() == t.size());
        double worst_T = 0, worst_l = 0;
        for (std::size_t k = 1; k < time.size(); ++k) {
            if (count[k] == count[k - 1])
                worst_T = std::max(worst_T, std::abs(T[k] - set(time[k]).value) / set(time[k]).value);
            worst_l = std::max(worst_l, std::abs(l[k] - length[k]));
        }
        INFO("tension error " << worst_T << " of T_set, length off the fixed steps' by " << worst_l << " m, " << steps
                              << " steps");
        CHECK(worst_T <= 1.01e-6);  // the drive's tolerance, at every step
        // both within 3e-6 m of the inextensible law (the library's test): 1e-5
        CHECK(worst_l < 1e-5);
        CHECK(steps < 1500);  // fewer than the fixed run's 3000 (measured 599)
    }
    SECTION("in space the same run has the same length and tension") {
        const auto spatial = scenario_runner::run("tension_winch", vertical_in_space, "_3d");
        INFO(spatial.messages);
        REQUIRE(spatial.exit_status == 0);
        const auto h3 = scenario_runner::read_csv(spatial.folder + "/history.csv");
        const auto length_3d = h3.values("length"), tension_3d = h3.values("winch_tension_1");
        REQUIRE(length_3d.size() == length.size());
        double worst_l = 0, worst_T = 0;
        for (std::size_t k = 0; k < length.size(); ++k) {
            worst_l = std::max(worst_l, std::abs(length_3d[k] - length[k]));
            worst_T = std::max(worst_T, std::abs(tension_3d[k] - tension[k]));
        }
        // in the plane of the motion: the drive's secant stops within 1e-6 of T_set (2e-4 N) in either model,
        // at slightly different points (round-off in Newton's iterates), which the length integrates (~1e-7 m)
        CHECK(worst_T < 1e-3);
        CHECK(worst_l < 1e-5);
    }
}

TEST_CASE("Malformed winches: exit 2 naming the key, nothing written", "[scenario][winch]") {
    namespace fs = std::filesystem;
    struct bad_case {
        const char* name;
        std::map<std::string, std::string> replace;
        std::string append;
        std::vector<std::string> message;
    };
    const std::vector<bad_case> cases = {
        {"not_an_end", {}, "", {"support.at", "winch"}},
        {"rate_and_tension", {{"min_length", "min_length = 1.0\ntension = 5e3"}}, "", {"support.tension", "rate"}},
        {"tension_without_max_rate", {{"rate", "tension = 5e3"}}, "", {"support.max_rate", "required"}},
        {"negative_tension", {{"rate", "tension = -5e3\nmax_rate = 1.0"}}, "", {"support.tension", "positive"}},
        {"zero_max_rate", {{"rate", "tension = 5e3\nmax_rate = 0.0"}}, "", {"support.max_rate", "positive"}},
        {"max_rate_with_rate", {{"min_length", "min_length = 1.0\nmax_rate = 1.0"}}, "", {"support.max_rate"}},
        {"tension_tolerance_with_rate",
         {{"min_length", "min_length = 1.0\ntension_tolerance = 1e-6"}},
         "",
         {"support.tension_tolerance"}},
        {"tension_tolerance_one",
         {{"rate", "tension = 5e3\nmax_rate = 1.0\ntension_tolerance = 1.0"}},
         "",
         {"support.tension_tolerance"}},
        {"negative_max_rate", {{"min_length", "min_length = 1.0\nmax_rate = -1.0"}}, "", {"support.max_rate"}},
        {"no_rate", {{"rate", ""}}, "", {"support.rate", "required"}},
        {"min_length_too_long", {{"min_length", "min_length = 10.0"}}, "", {"support.min_length"}},
        {"also_clamped", {}, "\n[[support]]\nat = \"start\"\ntype = \"clamped\"\n", {"support.type", "winch"}},
        {"two_winches",
         {},
         "\n[[support]]\nat = \"end\"\ntype = \"winch\"\nrate = 0.1\n",
         {"support.type", "at most one winch"}},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        std::string text = scenario_runner::scenario_text("lowering", c.replace, c.append);
        if (std::string(c.name) == "not_an_end")  // the winch on node 3
            text.replace(text.find("at = \"start\""), 12, "at = \"3\"");
        const auto run = scenario_runner::run_text(text, std::string("bad_winch_") + c.name);
        INFO(run.messages);
        CHECK(run.exit_status == 2);
        CHECK(!fs::exists(run.folder));
        for (const auto& part : c.message) CHECK(run.messages.find(part) != std::string::npos);
    }
}

TEST_CASE("The winch's divisions and the estimator's are one mesh", "[scenario][winch][adaptivity]") {
    // lowering.toml bent by a sideways load on its top 3 m, on the paper's adaptive mesh (bending angles 0.02 /
    // 0.005 rad: the estimator divides the element at the winch and its neighbours) against a fixed mesh of 80
    // elements (0.125 m, which the winch keeps making), both from the static equilibrium (a small pre-stretch: the
    // straight start is slack)
    const std::map<std::string, std::string> common = {{"EI", "EI = 10.0\nstretch = 2e-6"}};
    const std::string bend = "\n[[load]]\ntype = \"distributed\"\nintensity = [30.0, 0.0]\nstart = 0.0\nend = 3.0\n";
    auto adaptive_text = scenario_runner::scenario_text("lowering", common,
                                                        bend +
                                                            "\n[adaptivity]\nphi_max = 0.02\n"
                                                            "phi_min = 0.005\n");
    auto fine_replace = common;
    fine_replace["elements"] = "elements = 80";
    const auto adaptive = scenario_runner::run_text(adaptive_text, "lowering_adaptive");
    const auto fine =
        scenario_runner::run_text(scenario_runner::scenario_text("lowering", fine_replace, bend), "lowering_fine");
    INFO(adaptive.messages << fine.messages);
    REQUIRE(adaptive.exit_status == 0);
    REQUIRE(fine.exit_status == 0);
    const auto a = scenario_runner::read_csv(adaptive.folder + "/history.csv");
    const auto f = scenario_runner::read_csv(fine.folder + "/history.csv");
    REQUIRE(a.rows.size() == f.rows.size());
    const auto ax = a.values("tip_x"), ay = a.values("tip_y"), fx = f.values("tip_x"), fy = f.values("tip_y");
    const auto a_length = a.values("length"), f_length = f.values("length"), elements = a.values("elements");
    double tip = 0, length = 0;
    for (std::size_t k = 0; k < ax.size(); ++k) {
        tip = std::max(tip, std::hypot(ax[k] - fx[k], ay[k] - fy[k]));
        length = std::max(length, std::abs(a_length[k] - f_length[k]));
    }
    const auto events = scenario_runner::read_csv(adaptive.folder + "/events.csv");
    INFO("largest tip distance " << tip << " m, " << events.rows.size() << " mesh changes, " << elements.back()
                                 << " elements at the end");
    // the tip swings 0.8 m out; the paper's thresholds leave the adaptive mesh's bending error at the 1e-4 m level
    // (measured 7.2e-4 m over the run, 2e-4 m at its end): 2e-3 m
    CHECK(tip < 2e-3);
    CHECK(length <= 1e-9);  // both models hold the paid-out length (history.csv's 12 digits)
    // no churn between the winch's merges and the estimator's divisions (with the winch's element_length alone:
    // 3381 changes in 4500 steps; measured 679)
    CHECK(events.rows.size() < 1000);
}

TEST_CASE("capstan.toml reeled in by a winch over the sheave: the capstan's tensions", "[scenario][winch][obstacle]") {
    // the capstan's tight end, pulled down at 0.05 sin(pi t) m/s by a prescribed motion, made a winch at the end
    // that reels in at that rate: the cable slips over the circle in the same way, so the winch holds the tension
    // that the capstan's end reaction is. The two differ by where the tight end's material goes (the capstan's end
    // moves 16 mm down, the winch's exit stays: the span's weight 1.6e-3 N) and by the axial waves their ends start
    // (measured 4.8e-4 of the tension at most): 1e-3
    std::string text = scenario_runner::scenario_text("capstan", {});
    const auto first = text.find("[[support]]"), loads = text.find("[[load]]");
    text.replace(first, loads - first,
                 "[[support]]\nat = \"end\"\ntype = \"winch\"\nrate = { type = \"sine\", amplitude = -0.05, period = "
                 "2.0 }\n\n");
    const auto winch = scenario_runner::run_text(text, "capstan_winch");
    const auto capstan = scenario_runner::run("capstan", {}, "_for_winch");
    INFO(winch.messages << capstan.messages);
    REQUIRE(winch.exit_status == 0);
    REQUIRE(capstan.exit_status == 0);
    const auto history = scenario_runner::read_csv(winch.folder + "/history.csv");
    const auto reactions = scenario_runner::read_csv(capstan.folder + "/reactions.csv");
    const auto tension = history.values("winch_tension_1"), fx = reactions.values("fx"), fy = reactions.values("fy");
    REQUIRE(tension.size() == fx.size());
    double worst = 0;
    for (std::size_t k = 0; k < tension.size(); ++k) {
        const double end = std::hypot(fx[k], fy[k]);
        worst = std::max(worst, std::abs(tension[k] - end) / end);
    }
    INFO("largest relative difference " << worst << "; winch at the end " << tension.back() << " N");
    CHECK(worst < 1e-3);
    // the reel-in: the paid-out length is -0.05/pi m by t = 0.5 s (history.csv's 12 digits)
    CHECK(history.values("length").back() == Approx(3.58608347196013 - 0.05 / std::acos(-1.0)).margin(1e-9));
}

TEST_CASE(
    "capstan.toml pulled by a constant-tension winch: it holds T_set while the cable sticks, and the capstan's "
    "tension while it slips at max_rate",
    "[scenario][winch][obstacle]") {
    // the capstan's tight end made a constant-tension winch whose set tension rises smoothly from 200 N to 300 N over
    // 1 s: below T_slack e^(mu theta) = 256.6 N friction holds the cable (the winch reels in only its stretch, a
    // millimetre per second); above it the cable slips, the weight rises, and the winch reaches max_rate = 0.2 m/s,
    // from where the cable slips at that speed and the winch holds what the capstan law gives
    std::string text = scenario_runner::scenario_text("capstan", {{"t_end", "t_end = 2.0"}});
    const auto first = text.find("[[support]]"), loads = text.find("[[load]]");
    text.replace(first, loads - first,
                 "[[support]]\nat = \"end\"\ntype = \"winch\"\ntension = { type = \"smooth_step\", start = 0.0, end = "
                 "1.0, from = 200.0, to = 300.0 }\nmax_rate = 0.2\n\n");
    const auto run = scenario_runner::run_text(text, "capstan_tension_winch");
    INFO(run.messages);
    REQUIRE(run.exit_status == 0);
    const auto history = scenario_runner::read_csv(run.folder + "/history.csv");
    const auto t = history.values("t"), tension = history.values("winch_tension_1"), u = history.values("winch_rate_1");
    const auto set = aancf::time_function<double>::smooth_step(0.0, 1.0, 200.0, 300.0);
    const double capstan = 100.0 * std::exp(0.3 * std::acos(-1.0));
    double worst_stick = 0, worst_slip = 0;
    for (std::size_t k = 1; k < t.size(); ++k) {  // (row 0: the static start's 100 N)
        if (t[k] <= 0.5) worst_stick = std::max(worst_stick, std::abs(tension[k] - set(t[k]).value) / set(t[k]).value);
        if (t[k] >= 1.6) {
            worst_slip = std::max(worst_slip, std::abs(tension[k] - capstan) / capstan);
            CHECK(u[k] == -0.2);  // reeling in at max_rate
        }
    }
    INFO("sticking: the tension off T_set by " << worst_stick << "; slipping at max_rate: off the capstan's by "
                                               << worst_slip);
    // the drive's tolerance, 1e-6 of T_set (measured 6.9e-7)
    CHECK(worst_stick <= 1.01e-6);
    // the capstan's 1 % (as capstan.toml's test); the transient after the winch reaches max_rate (the weight's
    // acceleration stopped) decays from 7 % at 0.9 s to 0.15 % at 1.5 s (measured 0.19 % from 1.6 s)
    CHECK(worst_slip < 1e-2);
}

}  // namespace winch_test
