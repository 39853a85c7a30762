// accuracy_per_cost: the accuracy-per-cost benchmark (docs/RESULTS.md shows its output).
//
//   accuracy_per_cost [--case falling|pulse|both] [--repeats 3] [--out out/accuracy_per_cost] [--quick]
//
// For each case it computes its own reference (the falling cable: uniform 144 at the same dt; the pulse:
// uniform 384 at half the dt, its convergence shown against uniform 192 at half the dt), then runs uniform
// meshes, graded meshes, the paper's adaptive policies and the library's estimators and markers over a range
// of tolerances. Wall times are of the integration alone, measured `repeats` times with the runs interleaved
// (one pass over all runs, then the next), and the median is reported. It writes accuracy_per_cost.csv, a
// markdown table (accuracy_per_cost.md) with each run's equivalent uniform mesh and the accuracy-per-cost targets,
// and, with /usr/bin/python3 and matplotlib, the two accuracy-per-cost fronts (error against time-averaged
// elements and against wall time) as PNG figures (bench/plot_accuracy_per_cost.py).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "accuracy_per_cost.hpp"

namespace {

using namespace accuracy;

struct named_run {
    std::string name, family;
    run_configuration config;
    double tolerance = 0;  ///< for the adaptive families (0: none)
};

struct case_definition {
    std::string name;
    model_parameters model;
    int reference_elements;
    double reference_dt;
    std::vector<named_run> runs;
    std::vector<int> target_uniforms;  ///< the uniform meshes whose errors are targets
    double target_elements_ratio, target_time_ratio_first, target_time_ratio_second;
};

std::string number(double v, int digits = 3) {
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
}

run_configuration uniform(int n) {
    run_configuration c;
    c.elements = n;
    return c;
}

run_configuration graded(int n, double ratio) {
    run_configuration c;
    c.mesh = "graded";
    c.elements = n;
    c.grading = ratio;
    return c;
}

/// The paper's AANCF on the case's initial mesh (bending angle, thresholds 0.6 / 0.25 rad, l_max 0.9 m).
run_configuration paper(int elements, const std::string& merge) {
    run_configuration c;
    c.mesh = "adaptive";
    c.elements = elements;
    c.merge = merge;
    return c;
}

/// The recommended preset (aancf::recommended_adaptivity) at a tolerance, with optional changes.
run_configuration preset(int elements, double tolerance, aancf::recommended_adaptivity changes) {
    run_configuration c;
    c.mesh = "adaptive";
    c.elements = elements;
    changes.tolerance = tolerance;
    c.preset = changes;
    return c;
}

/// The policies one by one: an estimator in a norm with the tolerance marker, or the fraction marker.
run_configuration policies(int elements, const std::string& estimator, const std::string& norm,
                           const std::string& marker, double tolerance) {
    run_configuration c;
    c.mesh = "adaptive";
    c.elements = elements;
    c.estimator = estimator;
    c.norm = norm;
    c.marker = marker;
    c.tolerance = tolerance;
    c.rules = aancf::adaptation_rules{};
    c.rules.check_every_steps = 10;
    return c;
}

/// The look-ahead and dwell times [s], the coarsening margin and the initial adaptation passes of a run.
run_configuration with_times(run_configuration c, double look_ahead, double dwell, double margin, int initial) {
    c.look_ahead = look_ahead;
    c.rules.min_dwell = dwell;
    c.coarsening_margin = margin;
    c.initial_passes = initial;
    return c;
}

std::vector<double> decades(double first, int count, double factor) {
    std::vector<double> out;
    for (int k = 0; k < count; ++k) out.push_back(first * std::pow(factor, -k));
    return out;
}

case_definition falling_case(bool quick) {
    case_definition c{"falling_cable", model_parameters::falling_cable(), 144, 2.5e-4, {}, {24, 36}, 0, 0.6, 0.5};
    const double dt = c.model.dt();
    for (int n : quick ? std::vector<int>{6, 12, 24, 36} : std::vector<int>{6, 12, 18, 24, 36, 48, 72})
        c.runs.push_back({"uniform " + std::to_string(n), "uniform", uniform(n)});
    for (auto [n, r] : quick ? std::vector<std::pair<int, double>>{{14, 1.1}}
                             : std::vector<std::pair<int, double>>{
                                   {14, 1.05}, {14, 1.1}, {14, 1.15}, {20, 1.05}, {20, 1.1}, {24, 1.05}})
        c.runs.push_back(
            {"graded " + std::to_string(n) + " x" + std::to_string(r).substr(0, 4), "graded", graded(n, r)});
    c.runs.push_back({"paper AANCF, plain merge", "paper", paper(6, "plain")});
    c.runs.push_back({"paper AANCF, continuity merge", "paper", paper(6, "continuity")});
    aancf::recommended_adaptivity recommended{1, dt};
    for (double tol : quick ? std::vector<double>{3e-3, 1e-3} : decades(1e-1, 19, std::pow(10.0, 0.25)))
        c.runs.push_back({"recommended TOL " + number(tol), "recommended", preset(6, tol, recommended), tol});
    if (!quick) {
        for (double tol : decades(1e-3, 4, std::sqrt(10.0))) {
            const auto timed = [&](run_configuration r) { return with_times(r, 200 * dt, 200 * dt, 4, 0); };
            c.runs.push_back({"recovery, displacement norm, TOL " + number(tol * 1e-1), "recovery displacement",
                              timed(policies(6, "recovery", "displacement", "tolerance", tol * 1e-1)), tol * 1e-1});
            c.runs.push_back({"curvature jump, slope norm, TOL " + number(tol), "jump slope",
                              timed(policies(6, "curvature-jump", "slope", "tolerance", tol)), tol});
            c.runs.push_back({"recovery, energy norm, TOL " + number(tol * 100), "recovery energy",
                              timed(policies(6, "recovery", "energy", "tolerance", tol * 100)), tol * 100});
            auto fraction = timed(policies(6, "recovery", "slope", "fraction", tol));
            fraction.fraction = 0.3;
            fraction.coarsen_fraction = 0.01;
            c.runs.push_back({"recovery, slope norm, fraction 0.3, TOL " + number(tol), "fraction", fraction, tol});
        }
    }
    return c;
}

case_definition pulse_case(bool quick) {
    case_definition c{"taut_pulse", model_parameters::taut_pulse(), 384, 1.25e-5, {}, {48, 96}, 0.4, 0.5, 0.5};
    const double dt = c.model.dt();
    for (int n : quick ? std::vector<int>{12, 24, 48} : std::vector<int>{12, 24, 36, 48, 72, 96, 144})
        c.runs.push_back({"uniform " + std::to_string(n), "uniform", uniform(n)});
    c.runs.push_back({"paper AANCF, plain merge", "paper", paper(12, "plain")});
    c.runs.push_back({"paper AANCF, continuity merge", "paper", paper(12, "continuity")});
    aancf::recommended_adaptivity recommended{1, dt};
    for (double tol : quick ? std::vector<double>{1e-3, 3e-4} : decades(1e-2, 13, std::pow(10.0, 0.25)))
        c.runs.push_back({"recommended TOL " + number(tol), "recommended", preset(12, tol, recommended), tol});
    if (!quick) {
        for (double tol : decades(1e-4, 5, std::sqrt(10.0))) {
            const auto timed = [&](run_configuration r) { return with_times(r, 200 * dt, 400 * dt, 8, 8); };
            c.runs.push_back({"recovery, displacement norm, TOL " + number(tol), "recovery displacement",
                              timed(policies(12, "recovery", "displacement", "tolerance", tol)), tol});
            c.runs.push_back({"curvature jump, displacement norm, TOL " + number(tol), "jump displacement",
                              timed(policies(12, "curvature-jump", "displacement", "tolerance", tol)), tol});
        }
    }
    return c;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

/// The number of uniform elements that would give `error`, by log-log interpolation of the uniform runs
/// (NaN outside their range).
double equivalent_uniform(const std::vector<std::pair<double, double>>& uniform_runs, double error) {
    for (std::size_t k = 0; k + 1 < uniform_runs.size(); ++k) {
        const auto [n0, e0] = uniform_runs[k];
        const auto [n1, e1] = uniform_runs[k + 1];
        if (error <= e0 && error >= e1) {
            const double f = (std::log(error) - std::log(e0)) / (std::log(e1) - std::log(e0));
            return std::exp(std::log(n0) + f * (std::log(n1) - std::log(n0)));
        }
    }
    return std::nan("");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"accuracy_per_cost: error against cost of uniform, graded and adaptive meshes"};
    std::string which = "both", out = "out/accuracy_per_cost";
    int repeats = 3;
    bool quick = false;
    app.add_option("--case", which, "falling | pulse | both")->capture_default_str();
    app.add_option("--repeats", repeats, "timed runs of each configuration (the median is reported)")
        ->capture_default_str();
    app.add_option("--out", out, "output folder")->capture_default_str();
    app.add_flag("--quick", quick, "a few runs of each family only (a smoke test)");
    CLI11_PARSE(app, argc, argv);
    if (which != "falling" && which != "pulse" && which != "both") {
        std::cerr << "accuracy_per_cost: --case must be falling, pulse or both, got " << which << '\n';
        return 2;
    }
    if (repeats < 1) {
        std::cerr << "accuracy_per_cost: --repeats must be >= 1, got " << repeats << '\n';
        return 2;
    }
    std::vector<case_definition> cases;
    if (which != "pulse") cases.push_back(falling_case(quick));
    if (which != "falling") cases.push_back(pulse_case(quick));

    std::filesystem::create_directories(out);
    std::ofstream csv(std::filesystem::path(out) / "accuracy_per_cost.csv");
    std::ofstream table(std::filesystem::path(out) / "accuracy_per_cost.md");
    csv << "case,name,family,tolerance,average_elements,max_elements,final_elements,error,wall_median,wall_min,"
           "wall_max,check_fraction,mesh_changes,rejected_steps,equivalent_uniform\n";
    csv << std::setprecision(10);
    for (auto& c : cases) {
        std::cout << "== " << c.name << ": reference uniform " << c.reference_elements << " at dt = " << c.reference_dt
                  << " s" << std::endl;
        model_parameters reference_model = c.model;
        reference_model.program.integrator.dt = c.reference_dt;
        const run_result reference = run(reference_model, uniform(c.reference_elements));
        const double reference_check = max_distance(run(reference_model, uniform(c.reference_elements / 2)), reference);
        std::cout << "   reference converged: uniform " << c.reference_elements / 2 << " differs from it by "
                  << reference_check << " m" << std::endl;

        std::vector<run_result> results(c.runs.size());
        std::vector<std::vector<double>> walls(c.runs.size());
        for (int r = 0; r < repeats; ++r)
            for (std::size_t k = 0; k < c.runs.size(); ++k) {
                const run_result result = run(c.model, c.runs[k].config);
                if (r == 0) {
                    results[k] = result;
                    std::cout << "   " << std::left << std::setw(44) << c.runs[k].name << " error "
                              << number(max_distance(result, reference)) << " m, elements "
                              << number(result.average_elements) << ", " << number(result.wall_time) << " s"
                              << std::endl;
                }
                walls[k].push_back(result.wall_time);
            }

        std::vector<std::pair<double, double>> uniform_runs;        // (elements, error)
        std::map<int, std::pair<double, double>> uniform_by_count;  // elements -> (error, wall)
        for (std::size_t k = 0; k < c.runs.size(); ++k)
            if (c.runs[k].family == "uniform") {
                const double error = max_distance(results[k], reference);
                uniform_runs.emplace_back(results[k].average_elements, error);
                uniform_by_count[c.runs[k].config.elements] = {error, median(walls[k])};
            }

        table << "## " << c.name << "\n\nReference: uniform " << c.reference_elements << " at dt = " << c.reference_dt
              << " s (uniform " << c.reference_elements / 2 << " differs from it by " << number(reference_check, 2)
              << " m). Error: the largest distance over the output times of the probes (";
        for (std::size_t p = 0; p < c.model.probes.size(); ++p) table << (p ? ", " : "") << "s = " << c.model.probes[p];
        table << " m) to the reference. Wall time: integration alone, median of " << repeats
              << " interleaved runs.\n\n";
        table << "| run | time-averaged elements | max | error [m] | wall [s] | equivalent uniform | elements / "
                 "equivalent "
                 "| changes | check share |\n|---|---|---|---|---|---|---|---|---|\n";
        for (std::size_t k = 0; k < c.runs.size(); ++k) {
            const auto& r = results[k];
            const double error = max_distance(r, reference), wall = median(walls[k]);
            const double equivalent = equivalent_uniform(uniform_runs, error);
            const double check_share = r.wall_time > 0 ? r.check_time / r.wall_time : 0.0;
            csv << c.name << ',' << '"' << c.runs[k].name << '"' << ',' << c.runs[k].family << ','
                << c.runs[k].tolerance << ',' << r.average_elements << ',' << r.max_elements << ',' << r.final_elements
                << ',' << error << ',' << wall << ',' << *std::min_element(walls[k].begin(), walls[k].end()) << ','
                << *std::max_element(walls[k].begin(), walls[k].end()) << ',' << check_share << ',' << r.mesh_changes
                << ',' << r.rejected_steps << ',' << equivalent << '\n';
            table << "| " << c.runs[k].name << " | " << number(r.average_elements) << " | " << r.max_elements << " | "
                  << number(error) << " | " << number(wall) << " | " << number(equivalent) << " | "
                  << number(r.average_elements / equivalent) << " | " << r.mesh_changes << " | "
                  << number(100 * check_share, 2) << " % |\n";
        }
        // the targets: each named uniform mesh's error with at most the elements ratio and the time
        // ratio, by the recommended preset at some tolerance
        table << "\nTargets: the recommended preset reaching a uniform mesh's error with at most the "
                 "element and time ratios given (time-averaged elements; median wall times of this run):\n\n"
              << "| target | uniform error [m] | best recommended run | its elements | elements ratio | its wall | "
                 "time ratio | met |\n|---|---|---|---|---|---|---|---|\n";
        for (std::size_t t = 0; t < c.target_uniforms.size(); ++t) {
            const int n = c.target_uniforms[t];
            const auto found = uniform_by_count.find(n);
            if (found == uniform_by_count.end()) continue;
            const auto [target_error, target_wall] = found->second;
            const double time_ratio_goal = t == 0 ? c.target_time_ratio_first : c.target_time_ratio_second;
            const double element_ratio_goal =
                c.target_elements_ratio > 0 ? c.target_elements_ratio : (t == 0 ? 14.0 / 24 : 20.0 / 36);
            std::size_t best = c.runs.size();
            for (std::size_t k = 0; k < c.runs.size(); ++k) {
                if (c.runs[k].family != "recommended") continue;
                if (max_distance(results[k], reference) > target_error) continue;
                if (best == c.runs.size() || results[k].average_elements < results[best].average_elements) best = k;
            }
            if (best == c.runs.size()) {
                table << "| uniform " << n << " | " << number(target_error) << " | none reaches it | | | | | no |\n";
                continue;
            }
            const double elements_ratio = results[best].average_elements / n;
            const double time_ratio = median(walls[best]) / target_wall;
            const bool met = elements_ratio <= element_ratio_goal && time_ratio <= time_ratio_goal;
            table << "| uniform " << n << " (<= " << number(element_ratio_goal, 2)
                  << "x elements, <= " << time_ratio_goal << "x time) | " << number(target_error) << " | "
                  << c.runs[best].name << " | " << number(results[best].average_elements) << " | "
                  << number(elements_ratio) << " | " << number(median(walls[best])) << " | " << number(time_ratio)
                  << " | " << (met ? "yes" : "no") << " |\n";
        }
        table << '\n';
    }
    csv.close();
    table.close();
    std::cout << "accuracy_per_cost: " << out << "/accuracy_per_cost.csv and accuracy_per_cost.md" << std::endl;
    const std::filesystem::path script =
        std::filesystem::path(AANCF_SOURCE_DIR) / "bench" / "plot_accuracy_per_cost.py";
    if (std::filesystem::exists("/usr/bin/python3") && std::filesystem::exists(script)) {
        const std::string command = "/usr/bin/python3 '" + script.string() + "' '" + out + "'";
        if (std::system(command.c_str()) != 0) std::cerr << "accuracy_per_cost: the plot script failed\n";
    }
    return 0;
}
