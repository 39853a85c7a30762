// adapt_lab: one run of accuracy_per_cost's runner from the command line, for parameter studies.
//   adapt_lab --model falling|pulse [--reference FILE] [run options]
// Prints one line: error (against the reference file, written first if absent) and costs.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "accuracy_per_cost.hpp"

using namespace accuracy;

static void save(const run_result& r, const std::string& file) {
    std::ofstream out(file);
    out.precision(17);
    for (std::size_t k = 0; k < r.times.size(); ++k) {
        out << r.times[k];
        for (const auto& p : r.positions[k]) out << ' ' << p(0) << ' ' << p(1);
        out << '\n';
    }
}
static run_result load(const std::string& file) {
    run_result r;
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        double t, x, y;
        s >> t;
        r.times.push_back(t);
        std::vector<vector2> p;
        while (s >> x >> y) p.emplace_back(x, y);
        r.positions.push_back(p);
    }
    return r;
}

int main(int argc, char** argv) {
    CLI::App app{"adapt_lab"};
    std::string model = "falling", reference_file, divide_at = "midpoint", trace;
    run_configuration c;
    int reference_elements = 144;
    double reference_dt = 0, dt = 0, damping = -1;
    app.add_option("--model", model);
    app.add_option("--reference", reference_file);
    app.add_option("--trace", trace, "write t, error, elements per output time");
    app.add_option("--reference-elements", reference_elements);
    app.add_option("--reference-dt", reference_dt);
    app.add_option("--dt", dt);
    app.add_option("--damping", damping);
    app.add_option("--mesh", c.mesh);
    app.add_option("--elements", c.elements);
    app.add_option("--grading", c.grading);
    app.add_option("--estimator", c.estimator);
    app.add_option("--marker", c.marker);
    app.add_option("--divide-above", c.divide_above);
    app.add_option("--merge-below", c.merge_below);
    app.add_option("--tolerance", c.tolerance);
    app.add_option("--margin", c.coarsening_margin);
    app.add_option("--fraction", c.fraction);
    app.add_option("--coarsen-fraction", c.coarsen_fraction);
    app.add_option("--look-ahead", c.look_ahead);
    app.add_option("--switch-time", c.switch_time);
    app.add_option("--switch-kind", c.switch_kind);
    app.add_option("--norm", c.norm);
    app.add_option("--initial-passes", c.initial_passes);
    app.add_option("--merge", c.merge);
    app.add_option("--delta0", c.delta0);
    app.add_option("--delta1", c.delta1);
    app.add_option("--l-max", c.rules.l_max);
    app.add_option("--min-length", c.rules.min_length);
    app.add_option("--min-dwell", c.rules.min_dwell);
    app.add_option("--hysteresis", c.rules.hysteresis);
    app.add_option("--check-every-steps", c.rules.check_every_steps);
    app.add_option("--check-interval", c.rules.check_interval);
    app.add_option("--divide-at", divide_at);
    app.add_option("--min-split", c.rules.min_split_fraction);
    int dense = 0;
    std::string mesh_trace;
    app.add_option("--mesh-trace", mesh_trace, "write t and the node coordinates per output time");
    app.add_option("--dense-probes", dense, "probe N + 1 equally spaced points (with --trace: dump positions)");
    CLI11_PARSE(app, argc, argv);
    c.rules.divide_at =
        divide_at == "equidistribute" ? aancf::divide_point::equidistribute : aancf::divide_point::midpoint;
    model_parameters m = model == "falling" ? model_parameters::falling_cable() : model_parameters::taut_pulse();
    if (dt > 0) m.program.integrator.dt = dt;
    if (damping >= 0) m.program.cable.damping = damping;
    if (dense > 0) {
        m.probes.clear();
        for (int k = 0; k <= dense; ++k) m.probes.push_back(m.length() * k / dense);
        const run_result r = run(m, c);
        std::ofstream out(trace);
        for (std::size_t k = 0; k < r.times.size(); ++k)
            for (std::size_t p = 0; p < m.probes.size(); ++p)
                out << r.times[k] << ' ' << m.probes[p] << ' ' << r.positions[k][p](0) << ' ' << r.positions[k][p](1)
                    << '\n';
        return 0;
    }
    if (reference_file.empty()) reference_file = "/tmp/adapt_lab_reference_" + model + ".txt";
    if (!std::filesystem::exists(reference_file)) {
        model_parameters mr = m;
        if (reference_dt > 0) mr.program.integrator.dt = reference_dt;
        run_configuration rc;
        rc.elements = reference_elements;
        save(run(mr, rc), reference_file);
    }
    const run_result reference = load(reference_file);
    m.keep_meshes = !mesh_trace.empty();
    const run_result r = run(m, c);
    if (!mesh_trace.empty()) {
        std::ofstream out(mesh_trace);
        for (std::size_t k = 0; k < r.times.size(); ++k) {
            out << r.times[k];
            for (double s : r.nodes_at[k]) out << ' ' << s;
            out << '\n';
        }
    }
    if (!trace.empty()) {
        std::ofstream out(trace);
        for (std::size_t k = 0; k < r.times.size(); ++k) {
            double worst = 0;
            for (std::size_t p = 0; p < r.positions[k].size(); ++p)
                worst = std::max(worst, (r.positions[k][p] - reference.positions[k][p]).norm());
            out << r.times[k] << ' ' << worst << ' ' << r.elements_at[k] << '\n';
        }
    }
    std::cout.precision(4);
    std::cout << "error " << max_distance(r, reference) << " avg " << r.average_elements << " max " << r.max_elements
              << " final " << r.final_elements << " newton " << r.newton_iterations << " fact " << r.factorizations
              << " forces " << r.force_evaluations << " wall " << r.wall_time << " check " << r.check_time
              << " changes " << r.mesh_changes << " checks " << r.checks << " rejected " << r.rejected_steps << " hmin "
              << r.min_element << '\n';
}
