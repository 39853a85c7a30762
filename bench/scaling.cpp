/// scaling: how the HHT-I3 stepper scales with the number of elements (docs/RESULTS.md).
///
///     scaling [--steps N] [--skip K] [--sizes 100,1000,...] [--solver chain|cholmod] [--kept-matrix turned|unturned]
///             [--out FILE.csv] [--no-figure]
///
/// Two cables of the paper's section (d = 1 cm, E = 2e9 Pa, rho = 7800 kg/m^3, Kelvin-Voigt 0.1 s, clamped at
/// x = 0, released horizontally at rest under gravity, alpha = -0.1, dt = 2.5e-4 s, modified Newton):
///   refined       the 3 m cable divided into N elements (element length 3/N m: 30 um at 1e5);
///   fixed_length  N elements of 3/36 m (the paper's 36-element mesh), a cable N/12 m long.
/// Every (cable, N) runs the same 1 + `steps` steps from the release (default 20; the first step, which sizes
/// every buffer, is not timed, its rejections are counted), so that every size is timed over the same stretch of
/// motion, the early steps after the release where the clamp's boundary layer makes Newton work hardest; with
/// --skip K the K steps after the first are taken untimed too, so that `--skip 39 --steps 161` times steps 41-201,
/// the window after the release transient. --kept-matrix unturned steps with hht_options::rotate_kept_matrix off
/// (the modified Newton iteration's kept matrix used as it was made, as before THEORY.md section 3.2 turned it). A
/// small mesh repeats the whole run (a fresh problem each time, same counters) until at least 2e5
/// element-steps are timed, and its time is the median repetition's. Each size runs in a process of its own
/// (this program started again with --single), so that the peak resident memory read from the operating
/// system (getrusage ru_maxrss) is that size's alone. Prints and writes the CSV (default out/scaling.csv)
///     cable,elements,element_length,steps,seconds,us_per_step_per_element,newton_per_step,
///     factorizations_per_step,rejected_steps,fallbacks,peak_rss_kib,bytes_per_element,tip_x,tip_y,
///     us_per_newton_per_element
/// (the last: the steps' time divided among their Newton iterations, the solver's cost apart from how many
/// iterations the motion needs)
/// and, unless --no-figure, draws it with scripts/plot_scaling.py (/usr/bin/python3 with matplotlib) into
/// the same folder. The default run takes about a minute on two cores; it is not run in CI (only built).
/// The time is that of the steps alone (initialize(), the problem's set-up and the first step excluded).
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/linear_solver/chain.hpp>
#include <aancf/linear_solver/cholmod.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef AANCF_SOURCE_DIR
#define AANCF_SOURCE_DIR "."
#endif

namespace {

struct result {
    double seconds = 0;
    aancf::hht_counters counters;
    std::size_t fallbacks = 0;
    double tip_x = 0, tip_y = 0;
};

template <class Solver>
result run(const std::string& cable_kind, int elements, int steps, int skip, bool turned) {
    const double length = cable_kind == "refined" ? 3.0 : elements * (3.0 / 36);
    const auto section = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
    aancf::cable_problem<> cable(aancf::line_mesh<double>(length, elements), section, {}, Eigen::Vector2d(0, -9.81));
    cable.add_constraint(aancf::clamped_node<double>(cable.mesh().node_at(0).id, {0, 0}, {1, 0}));
    aancf::hht_options options;
    options.rotate_kept_matrix = turned;
    aancf::hht_index3<Solver> stepper(options);
    aancf::dynamic_state<double> state;
    state.q = cable.straight_configuration({0, 0}, {1, 0});
    state.q_dot.setZero(state.q.size());
    stepper.initialize(cable, state);
    stepper.advance(cable, state, 2.5e-4);  // the first step sizes every buffer: not timed, not counted
    for (int k = 2; k <= skip + 1; ++k) stepper.advance(cable, state, k * 2.5e-4 - state.t);  // --skip: nor these
    const aancf::hht_counters first = stepper.counters();
    const auto start = std::chrono::steady_clock::now();
    for (int k = skip + 2; k <= skip + steps + 1; ++k) stepper.advance(cable, state, k * 2.5e-4 - state.t);
    result r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.counters = stepper.counters();
    r.counters.steps -= first.steps;
    r.counters.newton_iterations -= first.newton_iterations;
    r.counters.factorizations -= first.factorizations;  // rejected_steps: all of them, the untimed steps' too
    r.fallbacks = stepper.linear_solver().fallbacks();
    r.tip_x = state.q(cable.dofs() - 4);
    r.tip_y = state.q(cable.dofs() - 3);
    return r;
}

/// The child: one size, `repeats` runs of it, one line "seconds newton factorizations rejected fallbacks steps
/// rss tip_x tip_y" (the median run's seconds; the runs are deterministic, so the counters are any run's).
int single(const std::string& solver, const std::string& cable, int elements, int steps, int repeats, int skip,
           bool turned) {
    std::vector<double> seconds;
    result r;
    for (int k = 0; k < repeats; ++k) {
        r = solver == "cholmod" ? run<aancf::cholmod_schur_solver>(cable, elements, steps, skip, turned)
                                : run<aancf::chain_solver>(cable, elements, steps, skip, turned);
        seconds.push_back(r.seconds);
    }
    std::nth_element(seconds.begin(), seconds.begin() + repeats / 2, seconds.end());
    r.seconds = seconds[static_cast<std::size_t>(repeats / 2)];
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);  // ru_maxrss in KiB on Linux
    std::printf("%.9g %zu %zu %zu %zu %zu %ld %.12g %.12g\n", r.seconds, r.counters.newton_iterations,
                r.counters.factorizations, r.counters.rejected_steps, r.fallbacks, r.counters.steps,
                static_cast<long>(usage.ru_maxrss), r.tip_x, r.tip_y);
    return 0;
}

std::vector<int> parse_sizes(const std::string& text) {
    std::vector<int> sizes;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        const int n = std::atoi(item.c_str());
        if (n < 1) throw std::invalid_argument("--sizes must be positive integers, got '" + item + "'");
        sizes.push_back(n);
    }
    return sizes;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        int steps = 20, skip = 0;
        std::string solver = "chain", out = "out/scaling.csv", kept_matrix = "turned";
        std::vector<int> sizes = {100, 1000, 10000, 30000, 100000};
        bool figure = true;
        std::vector<std::string> args(argv + 1, argv + argc);
        if (args.size() >= 5 && args.size() <= 8 && args[0] == "--single")
            return single(args[1], args[2], std::atoi(args[3].c_str()), std::atoi(args[4].c_str()),
                          args.size() >= 6 ? std::max(1, std::atoi(args[5].c_str())) : 1,
                          args.size() >= 7 ? std::max(0, std::atoi(args[6].c_str())) : 0,
                          args.size() < 8 || args[7] != "unturned");
        for (std::size_t i = 0; i < args.size(); ++i) {
            auto value = [&]() -> std::string {
                if (i + 1 >= args.size()) throw std::invalid_argument(args[i] + " needs a value");
                return args[++i];
            };
            if (args[i] == "--steps") {
                steps = std::atoi(value().c_str());
                if (steps < 1) throw std::invalid_argument("--steps must be >= 1");
            } else if (args[i] == "--skip") {
                skip = std::atoi(value().c_str());
                if (skip < 0) throw std::invalid_argument("--skip must be >= 0");
            } else if (args[i] == "--sizes") {
                sizes = parse_sizes(value());
            } else if (args[i] == "--solver") {
                solver = value();
                if (solver != "chain" && solver != "cholmod")
                    throw std::invalid_argument("--solver must be chain or cholmod, got " + solver);
            } else if (args[i] == "--kept-matrix") {
                kept_matrix = value();
                if (kept_matrix != "turned" && kept_matrix != "unturned")
                    throw std::invalid_argument("--kept-matrix must be turned or unturned, got " + kept_matrix);
            } else if (args[i] == "--out") {
                out = value();
            } else if (args[i] == "--no-figure") {
                figure = false;
            } else {
                throw std::invalid_argument("unknown option " + args[i]);
            }
        }
        const std::filesystem::path csv_path(out);
        if (csv_path.has_parent_path()) std::filesystem::create_directories(csv_path.parent_path());
        std::ofstream csv(csv_path);
        if (!csv) throw std::runtime_error("cannot write " + out);
        csv << "cable,elements,element_length,steps,seconds,us_per_step_per_element,newton_per_step,"
               "factorizations_per_step,rejected_steps,fallbacks,peak_rss_kib,bytes_per_element,tip_x,tip_y,"
               "us_per_newton_per_element\n";
        std::printf(
            "scaling: %d steps of 2.5e-4 s after the first %d, every size (small ones repeated to 2e5 element-steps,"
            " median), solver %s, kept matrix %s, each size in its own process\n",
            steps, skip + 1, solver.c_str(), kept_matrix.c_str());
        std::printf("%-13s %9s %10s %11s %11s %11s %11s %9s %10s %10s %10s\n", "cable", "elements", "L_e [m]",
                    "us/step/el", "us/Newton/el", "Newton/st", "factor./st", "rejected", "fallbacks", "RSS [MiB]",
                    "B/element");
        const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
        for (const std::string cable : {"refined", "fixed_length"})
            for (int elements : sizes) {
                // the same steps for every size; a small mesh repeats them until at least 2e5 element-steps
                // are timed, so that it is not timed over a few microseconds
                const long element_steps = static_cast<long>(elements) * steps;
                const int repeats = static_cast<int>(std::max(1L, (200000 + element_steps - 1) / element_steps));
                const std::string command = "'" + self + "' --single " + solver + " " + cable + " " +
                                            std::to_string(elements) + " " + std::to_string(steps) + " " +
                                            std::to_string(repeats) + " " + std::to_string(skip) + " " + kept_matrix;
                std::unique_ptr<FILE, int (*)(FILE*)> child(popen(command.c_str(), "r"), pclose);
                if (!child) throw std::runtime_error("cannot start " + command);
                double seconds = 0, tip_x = 0, tip_y = 0;
                std::size_t newton = 0, factorizations = 0, rejected = 0, fallbacks = 0, taken = 0;
                long rss = 0;
                if (std::fscanf(child.get(), "%lf %zu %zu %zu %zu %zu %ld %lf %lf", &seconds, &newton, &factorizations,
                                &rejected, &fallbacks, &taken, &rss, &tip_x, &tip_y) != 9) {
                    std::printf("%-13s %9d  failed (see the message above)\n", cable.c_str(), elements);
                    continue;
                }
                const double length = 3.0 / (cable == "refined" ? elements : 36);
                const double per_element = 1e6 * seconds / double(taken) / elements;
                const double bytes = 1024.0 * double(rss) / elements;
                // the time of a step divided among its Newton iterations: what the solver costs apart from how
                // many iterations the problem needs (the refined cable needs more as its elements shrink)
                const double per_newton = 1e6 * seconds / double(std::max<std::size_t>(newton, 1)) / elements;
                std::printf("%-13s %9d %10.3g %11.3f %11.3f %11.2f %11.3f %9zu %10zu %10.1f %10.0f\n", cable.c_str(),
                            elements, length, per_element, per_newton, double(newton) / double(taken),
                            double(factorizations) / double(taken), rejected, fallbacks, double(rss) / 1024, bytes);
                std::fflush(stdout);
                csv << cable << ',' << elements << ',' << length << ',' << taken << ',' << seconds << ',' << per_element
                    << ',' << double(newton) / double(taken) << ',' << double(factorizations) / double(taken) << ','
                    << rejected << ',' << fallbacks << ',' << rss << ',' << bytes << ',' << tip_x << ',' << tip_y << ','
                    << per_newton << '\n';
            }
        csv.close();
        std::printf("wrote %s\n", out.c_str());
        if (figure) {
            const std::string script = std::string(AANCF_SOURCE_DIR) + "/scripts/plot_scaling.py";
            const std::string command = "/usr/bin/python3 '" + script + "' '" + out + "'";
            if (std::system(command.c_str()) != 0) std::printf("(no figure: %s failed)\n", command.c_str());
        }
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "scaling: %s\n", error.what());
        return 2;
    }
}
