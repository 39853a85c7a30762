/// winch_cost: what a payout costs against what its time-averaged element count predicts (model/winch.hpp,
/// THEORY.md section 11.3; docs/RESULTS.md, "The cost of a winch").
///
///     winch_cost [repeats=5] [t_end=30]
///
/// The cable of lowering.toml's kind (rhoA = 1 kg/m, EA = 1e8 N, EI = 10 N m^2, a 10 kg tip mass, 1 m elements)
/// paid out from a winch at the origin: the rate rises smoothly to 1 m/s over the first second and holds, so that
/// by t_end = 30 s the cable has grown from 10 m to 39.5 m and from 10 to 39 elements (29 divisions); dt = 2 ms
/// (15000 steps), HHT alpha = -0.05 with modified Newton and the chain solver, as aancf-run steps. Against it, fixed
/// cables without a winch of N = 10, 20, 30, 40 elements (N m long, the same tip mass), each hanging from a pin that
/// moves down as the payout's material does (x = 0, y = -P(t), P the paid-out length: the same motion, a tensioned
/// cable in rigid translation), for the same steps. The fixed runs' wall time per step is fitted by least squares
/// as a + b N, and the payout run's prediction is that fit at each of its steps' element count, summed (a + b N_avg
/// per step). Printed: per run the microseconds per step (median, min-max over the repeats), Newton iterations,
/// factorisations and force evaluations per step; the payout's measured over predicted time, median and spread of
/// the per-round ratios; and its factorisations against the fixed runs' rate at its mean element count, per
/// division (what a division costs the factorisations beyond the restart after it).
///
/// The runs are interleaved and repeated (after one warm-up round that is not counted), each round in a rotated
/// order, so that machine noise hits all alike. Timed: simulation::run_to over the whole window, with the winch's
/// mesh hook (a division, the state's transfer and the stepper's restart included) and the simulation's energy
/// bookkeeping (the winch's power); not timed: making the problems and their static equilibria. Left out: outputs.
#include <aancf/adaptivity/winch_mesh.hpp>
#include <aancf/analysis/static_solver.hpp>
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/linear_solver/chain.hpp>

#include "bench_timing.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using aancf_bench::largest;
using aancf_bench::median;
using aancf_bench::smallest;
using problem_type = aancf::cable_problem<>;
using stepper_type = aancf::hht_index3<aancf::chain_solver>;
using vec2 = Eigen::Vector2d;
constexpr double rhoA = 1.0, tip_mass = 10.0, g = 9.81, dt = 2e-3;
const auto payout_rate = aancf::time_function<double>::smooth_step(0.0, 1.0, 0.0, 1.0);

aancf::hht_options stepper_options() {
    aancf::hht_options o;
    o.alpha = -0.05;
    return o;
}

/// A run's figures: wall time [s], steps, Newton iterations, factorisations, force evaluations, elements per step.
struct run_figures {
    double seconds = 0, steps = 0, iterations = 0, factorizations = 0, forces = 0, mean_elements = 0;
    int divisions = 0;
};

/// The cable of `elements` 1 m elements hanging from the origin with the tip mass, on a winch or on a pin that
/// moves down with the paid-out length, from its static equilibrium.
problem_type make_cable(int elements, bool winch, Eigen::VectorXd& q) {
    problem_type cable(aancf::line_mesh<double>(elements, elements),
                       aancf::cable_properties<double>::resultants(1e8, 10.0, rhoA, 0.0), {}, vec2(0, -g));
    q = cable.straight_configuration(vec2(0, 0), vec2(0, -1));
    cable.add_point_mass({cable.end_node_id(), tip_mass});
    if (winch) {
        cable.add_constraint(aancf::pinned_node<double>(cable.start_node_id(), vec2(0, 0)));
        aancf::winch<double> w;
        w.rate = payout_rate;
        cable.set_winch(w);
    } else {
        const auto down = aancf::time_function<double>::custom([](double t) { return -payout_rate.integral(0.0, t); },
                                                               [](double t) { return -payout_rate(t).value; },
                                                               [](double t) { return -payout_rate(t).rate; });
        cable.add_constraint(aancf::prescribed_coordinate<double>(cable.start_node_id(), aancf::node_coordinate::x, 0.0,
                                                                  aancf::time_function<double>::constant(0)));
        cable.add_constraint(
            aancf::prescribed_coordinate<double>(cable.start_node_id(), aancf::node_coordinate::y, 0.0, down));
    }
    q = aancf::static_solver<>().solve(cable, q).q;
    return cable;
}

run_figures run(int elements, bool winch, double t_end) {
    Eigen::VectorXd q;
    problem_type cable = make_cable(elements, winch, q);
    stepper_type stepper(stepper_options());
    aancf::simulation<problem_type, stepper_type> sim(cable, stepper, {0.0, q, Eigen::VectorXd::Zero(q.size())});
    run_figures f;
    double element_steps = 0;
    const auto start = std::chrono::steady_clock::now();
    sim.run_to(t_end, dt, [&](auto& s) {
        const bool changed = winch && aancf::update_winch_mesh(s.problem(), s.mutable_state());
        f.divisions += changed;
        element_steps += double(s.problem().mesh().element_count());
        return changed;
    });
    f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& c = stepper.counters();
    f.steps = double(c.steps);
    f.iterations = double(c.newton_iterations) / f.steps;
    f.factorizations = double(c.factorizations) / f.steps;
    f.forces = double(c.force_evaluations) / f.steps;
    f.mean_elements = element_steps / f.steps;
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
    const double t_end = argc > 2 ? std::atof(argv[2]) : 30.0;
    if (repeats < 1 || !(t_end > 1)) {
        std::fprintf(stderr, "usage: winch_cost [repeats >= 1] [t_end > 1 s]\n");
        return 2;
    }
    const std::vector<int> fixed_sizes = {10, 20, 30, 40};
    const int runs = int(fixed_sizes.size()) + 1;  // the fixed cables, then the payout
    std::vector<std::vector<double>> seconds(runs);
    std::vector<run_figures> last(runs);
    std::vector<double> ratios;
    for (int round = 0; round <= repeats; ++round) {  // round 0 warms up
        std::vector<run_figures> figures(runs);
        for (int k = 0; k < runs; ++k) {
            const int r = (k + round) % runs;
            figures[r] = r < int(fixed_sizes.size()) ? run(fixed_sizes[r], false, t_end) : run(10, true, t_end);
        }
        if (round == 0) continue;
        // the fixed runs' time per step, a + b N by least squares
        double sn = 0, st = 0, snn = 0, snt = 0;
        for (std::size_t k = 0; k < fixed_sizes.size(); ++k) {
            const double n = fixed_sizes[k], per_step = figures[k].seconds / figures[k].steps;
            sn += n, st += per_step, snn += n * n, snt += n * per_step;
        }
        const double m = double(fixed_sizes.size()), b = (m * snt - sn * st) / (m * snn - sn * sn),
                     a = (st - b * sn) / m;
        const run_figures& payout = figures.back();
        ratios.push_back(payout.seconds / (payout.steps * (a + b * payout.mean_elements)));
        for (int k = 0; k < runs; ++k) seconds[k].push_back(figures[k].seconds);
        last = figures;
    }
    std::printf("winch_cost: %d rounds, t_end %.1f s, dt %.0e s\n", repeats, t_end, dt);
    std::printf("%-22s %10s %19s %8s %8s %8s %9s\n", "run", "us/step", "(min-max)", "newton", "factor", "forces",
                "elements");
    for (int k = 0; k < runs; ++k) {
        const bool payout = k == runs - 1;
        const std::string name = payout ? "payout 10 -> " + std::to_string(10 + last[k].divisions) + " el."
                                        : "fixed " + std::to_string(fixed_sizes[k]) + " el., moving pin";
        const double scale = 1e6 / last[k].steps;
        std::printf("%-22s %10.1f (%7.1f - %7.1f) %8.2f %8.3f %8.2f %9.1f\n", name.c_str(), median(seconds[k]) * scale,
                    smallest(seconds[k]) * scale, largest(seconds[k]) * scale, last[k].iterations,
                    last[k].factorizations, last[k].forces, last[k].mean_elements);
    }
    // the fixed runs' factorisations per step at the payout's mean element count (linear between the sizes)
    const run_figures& payout = last.back();
    double fixed_rate = last.front().factorizations;
    for (std::size_t k = 0; k + 1 < fixed_sizes.size(); ++k)
        if (payout.mean_elements >= fixed_sizes[k] && payout.mean_elements <= fixed_sizes[k + 1]) {
            const double w = (payout.mean_elements - fixed_sizes[k]) / (fixed_sizes[k + 1] - fixed_sizes[k]);
            fixed_rate = (1 - w) * last[k].factorizations + w * last[k + 1].factorizations;
        }
    const double extra = (payout.factorizations - fixed_rate) * payout.steps;
    std::printf(
        "payout: %d divisions, mean %.2f elements; time against the fixed runs' fit at its element counts: "
        "%.3f (min %.3f, max %.3f over the rounds)\n",
        payout.divisions, payout.mean_elements, median(ratios), smallest(ratios), largest(ratios));
    std::printf(
        "payout: %.0f factorisations beyond the fixed runs' rate, %.2f per division (the restart after a "
        "division factorises once)\n",
        extra, payout.divisions ? extra / payout.divisions : 0.0);
    return 0;
}
