// time_accuracy: accuracy per cost with the time axis (docs/RESULTS.md, "One tolerance in space and time").
//
//   time_accuracy [--case falling|pulse|both] [--repeats 5] [--quick]
//
// For each case: its reference (the falling cable: uniform 144 at half the paper's dt; the pulse: uniform 384 at
// half its dt), a cloud of fixed pairs (uniform elements x fixed dt, wide enough to hold the cheapest pair for each
// accuracy) and the recommended preset with its error-controlled step over its tolerance (--preset recommended
// --tolerance TOL: the mesh's tolerance and the time tolerance TOL L per second, as the programs set them). Every run
// is timed `repeats` times, interleaved (one pass over all runs, then the next), and the median of the integration's
// wall time is reported; a ratio of two runs is the median over the passes of their ratio within the pass (a pass's
// runs share the machine's speed of the moment, which on a shared machine drifts by tens of per cent between passes).
// Printed: each run's error (the largest distance of the probes from the reference over the output times) and time,
// and the targets as ratios measured in this run:
//   - the preset reaching the error of the case's target uniform mesh at its default dt, against the cheapest
//     fixed pair that reaches it (<= 0.5x) and, for the falling cable, against the target itself (<= 0.15x);
//   - calibration: the preset's error / TOL over its tolerances (the largest over the smallest, <= 3).
// Left out of the times: the references, the model's set-up and the output (the runner records the probes only).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "accuracy_per_cost.hpp"

namespace {

using namespace accuracy;

struct timed_run {
    std::string name;
    bool preset = false;
    int elements = 0;
    double dt = 0, tolerance = 0;
    run_configuration config;
    run_result result{};  // filled by the runs below
    std::vector<double> walls{};
    double error = 0;
    double wall() const {
        std::vector<double> w = walls;
        std::sort(w.begin(), w.end());
        return w[w.size() / 2];
    }
};

/// The median over the passes of a's wall time over b's in the same pass.
double median_ratio(const timed_run& a, const timed_run& b) {
    std::vector<double> ratios;
    for (std::size_t k = 0; k < a.walls.size() && k < b.walls.size(); ++k) ratios.push_back(a.walls[k] / b.walls[k]);
    std::sort(ratios.begin(), ratios.end());
    return ratios[ratios.size() / 2];
}

std::string number(double v, int digits = 3) {
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
}

run_configuration fixed_pair(int elements, double dt) {
    run_configuration c;
    c.elements = elements;
    c.dt = dt;
    return c;
}

run_configuration recommended(const model_parameters& m, int elements, double tolerance) {
    run_configuration c;
    c.mesh = "adaptive";
    c.elements = elements;
    aancf::recommended_adaptivity preset{tolerance, m.dt()};
    c.preset = preset;
    c.time_tolerance = aancf::options::recommended_time_tolerance(tolerance, m.length());
    return c;
}

struct case_definition {
    std::string name;
    model_parameters model;
    int reference_elements, initial_elements, target_elements;
    std::vector<int> elements;
    std::vector<double> dts, tolerances;
    bool target_against_itself;  ///< the 0.15x target against the target uniform mesh at its dt
};

int run_case(const case_definition& c, int repeats) {
    model_parameters reference_model = c.model;
    reference_model.program.integrator.dt = c.model.dt() / 2;
    const run_result reference = run(reference_model, fixed_pair(c.reference_elements, 0));
    std::cout << "== " << c.name << ": reference uniform " << c.reference_elements << " at dt = " << c.model.dt() / 2
              << " s" << std::endl;
    std::vector<timed_run> runs;
    for (int n : c.elements)
        for (double dt : c.dts)
            runs.push_back({"uniform " + std::to_string(n) + ", dt " + number(dt), false, n, dt, 0, fixed_pair(n, dt)});
    for (double tol : c.tolerances)
        runs.push_back({"recommended TOL " + number(tol), true, c.initial_elements, c.model.dt(), tol,
                        recommended(c.model, c.initial_elements, tol)});
    for (int r = 0; r < repeats; ++r)
        for (auto& run_k : runs) {
            run_k.result = run(c.model, run_k.config);
            run_k.walls.push_back(run_k.result.wall_time);
        }
    std::cout << "| run | error [m] | wall [s] | steps | Newton | factorisations | average elements "
                 "|\n|---|---|---|---|---|---"
                 "|---|\n";
    for (auto& run_k : runs) {
        run_k.error = max_distance(run_k.result, reference);
        std::cout << "| " << run_k.name << " | " << number(run_k.error) << " | " << number(run_k.wall()) << " | "
                  << run_k.result.steps << " | " << run_k.result.newton_iterations << " | "
                  << run_k.result.factorizations << " | " << number(run_k.result.average_elements) << " |\n";
    }
    // the target: the target uniform mesh at the model's dt
    const auto target = std::find_if(runs.begin(), runs.end(), [&](const timed_run& r) {
        return !r.preset && r.elements == c.target_elements && r.dt == c.model.dt();
    });
    int failures = 0;
    if (target == runs.end()) {
        std::cout << "no target run\n";
        return 1;
    }
    const double goal = target->error;
    const auto cheapest = [&](bool preset) {
        const timed_run* best = nullptr;
        for (const auto& r : runs)
            if (r.preset == preset && r.error <= goal && (!best || r.wall() < best->wall())) best = &r;
        return best;
    };
    const timed_run *pair = cheapest(false), *preset = cheapest(true);
    std::cout << "\ntarget: the error of uniform " << c.target_elements << " at dt " << number(c.model.dt()) << " s, "
              << number(goal) << " m\n";
    if (!preset) {
        std::cout << "  no preset run reaches it: target missed\n";
        ++failures;
    } else {
        const double against_pair = median_ratio(*preset, *pair), against_target = median_ratio(*preset, *target);
        std::cout << "  cheapest fixed pair: " << pair->name << ", " << number(pair->wall()) << " s\n"
                  << "  cheapest preset run: " << preset->name << ", " << number(preset->error) << " m, "
                  << number(preset->wall()) << " s\n"
                  << "  preset / cheapest pair " << number(against_pair)
                  << "x (target <= 0.5x: " << (against_pair <= 0.5 ? "met" : "missed") << ")\n";
        if (against_pair > 0.5) ++failures;
        if (c.target_against_itself) {
            std::cout << "  preset / uniform " << c.target_elements << " at its dt " << number(against_target)
                      << "x (target <= 0.15x: " << (against_target <= 0.15 ? "met" : "missed") << ")\n";
            if (against_target > 0.15) ++failures;
        }
    }
    double lowest = std::numeric_limits<double>::infinity(), highest = 0;
    for (const auto& r : runs)
        if (r.preset) {
            lowest = std::min(lowest, r.error / r.tolerance);
            highest = std::max(highest, r.error / r.tolerance);
        }
    std::cout << "  calibration: error / TOL in [" << number(lowest) << ", " << number(highest) << "] m/rad, spread "
              << number(highest / lowest) << "x (target <= 3x: " << (highest / lowest <= 3 ? "met" : "missed")
              << ")\n\n";
    return failures;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"time_accuracy: error against wall time of fixed pairs and the one-tolerance preset"};
    std::string which = "both";
    int repeats = 5;
    bool quick = false;
    app.add_option("--case", which, "falling | pulse | both")->capture_default_str();
    app.add_option("--repeats", repeats, "timed runs of each configuration (the median is reported)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_flag("--quick", quick, "fewer runs (a smoke test)");
    CLI11_PARSE(app, argc, argv);

    std::vector<case_definition> cases;
    if (which == "falling" || which == "both") {
        case_definition c{"falling_cable", model_parameters::falling_cable(), 144, 6, 36, {}, {}, {}, true};
        c.elements = quick ? std::vector<int>{24, 36} : std::vector<int>{12, 18, 24, 36, 48};
        c.dts = quick ? std::vector<double>{2.5e-4, 2e-3} : std::vector<double>{2.5e-4, 5e-4, 1e-3, 2e-3, 4e-3};
        c.tolerances =
            quick ? std::vector<double>{1e-3} : std::vector<double>{1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5};
        cases.push_back(c);
    }
    if (which == "pulse" || which == "both") {
        case_definition c{"taut_pulse", model_parameters::taut_pulse(), 384, 12, 96, {}, {}, {}, false};
        c.elements = quick ? std::vector<int>{48, 96} : std::vector<int>{24, 48, 72, 96, 144};
        c.dts = quick ? std::vector<double>{2.5e-5} : std::vector<double>{1.25e-5, 2.5e-5, 5e-5, 1e-4};
        c.tolerances = quick ? std::vector<double>{1e-4} : std::vector<double>{1e-3, 3e-4, 1e-4, 3e-5, 1e-5};
        cases.push_back(c);
    }
    int failures = 0;
    for (const auto& c : cases) failures += run_case(c, repeats);
    std::cout << (failures ? std::to_string(failures) + " target(s) missed\n" : "all targets met\n");
    return 0;  // a benchmark reports; the figures go to docs/RESULTS.md
}
