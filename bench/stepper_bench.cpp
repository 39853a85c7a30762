/// stepper_bench: the speed of the HHT-I3 stepper on the paper's benchmark (THEORY.md section 5).
///
///     stepper_bench [t_end=3] [repeats=3]
///
/// Part 1 runs the clamped falling cable on uniform meshes of 6 to 144 elements (dt = 2.5e-4 s) with the
/// default stepper (chain solver, modified Newton) and prints, per mesh, microseconds per step, Newton
/// iterations, factorisations and force evaluations per step (median of `repeats` runs), and the heap
/// allocations per step of the steady stepping (zero: every buffer is sized by the first steps).
/// Part 2 runs every saddle-point solver policy (and the chain with full Newton) on 36 elements side by
/// side in one run, interleaved so that machine noise hits all alike, and prints each one's time relative
/// to the default, its Newton iterations and factorisations per step, and how far its tip ends from the
/// default's (at the Newton tolerance's level: the LU policy's unsymmetrised matrix takes other iterates).
/// Part 3 checks that the policies solve the same systems: full Newton (converged far below its
/// tolerance) for 0.2 s on 36 elements, every policy's tip within 1e-9 m of the chain's (exit status 1
/// if one is not).
/// Part 4 measures the Newton starts, correction norms and the turned kept matrix of hht_options side by side on 36
/// elements over 1 s (iterations, factorisations and their ratios, the Newton error each leaves), and the two
/// predictor choices on 1e4 elements (the figures of docs/RESULTS.md, "The stepper's Newton iteration").
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/linear_solver/chain.hpp>
#include <aancf/linear_solver/cholmod.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <utility>
#include <string>
#include <vector>

// Counts heap allocations, to show that a step allocates nothing once the first steps have sized every
// buffer: Eigen allocates with malloc and CHOLMOD too (its workspaces are reused, see cholmod.hpp), so the
// count interposes glibc's malloc family (elsewhere it counts nothing and says so).
static std::size_t allocations = 0;
#if defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t size) {
    ++allocations;
    return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
    ++allocations;
    return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
    ++allocations;
    return __libc_realloc(p, size);
}
}
static constexpr bool counting_allocations = true;
#else
static constexpr bool counting_allocations = false;
#endif

namespace {

struct measurement {
    double microseconds_per_step;
    aancf::hht_counters counters;
    double tip_x, tip_y;
};

/// One run of the benchmark: clamped at x = 0, released horizontally at rest, to t_end.
template <class Solver>
measurement run_benchmark(int elements, double t_end, aancf::jacobian_update update) {
    const auto properties = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
    aancf::cable_problem<> cable(aancf::line_mesh<double>(3.0, elements), properties, {}, {0.0, -9.81});
    cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
    aancf::hht_options options;
    options.update = update;
    aancf::hht_index3<Solver> stepper(options);
    aancf::dynamic_state<double> initial;
    initial.q = cable.straight_configuration({0, 0}, {1, 0});
    initial.q_dot.setZero(initial.q.size());
    aancf::simulation sim(cable, stepper, initial);
    const auto start = std::chrono::steady_clock::now();
    sim.run_to(t_end, 2.5e-4, [](auto&) { return false; });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& c = stepper.counters();
    const Eigen::Index tip = cable.dofs() - 4;
    return {1e6 * seconds / double(c.steps), c, sim.state().q(tip), sim.state().q(tip + 1)};
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

/// A run of the benchmark (clamped, released at rest) on `elements` for `steps` steps of 2.5e-4 s with the
/// chain solver and `options`: the counters after the first step and at the end, the final q, the time.
struct options_run {
    aancf::hht_counters first, counters;
    Eigen::VectorXd q;
    double microseconds_per_step;
};
options_run run_with_options(int elements, int steps, const aancf::hht_options& options) {
    const auto properties = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
    aancf::cable_problem<> cable(aancf::line_mesh<double>(3.0, elements), properties, {}, {0.0, -9.81});
    cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
    aancf::hht_index3<aancf::chain_solver> stepper(options);
    aancf::dynamic_state<double> state;
    state.q = cable.straight_configuration({0, 0}, {1, 0});
    state.q_dot.setZero(state.q.size());
    stepper.initialize(cable, state);
    options_run run;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 1; k <= steps; ++k) {
        stepper.advance(cable, state, k * 2.5e-4 - state.t);
        if (k == 1) run.first = stepper.counters();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    run.counters = stepper.counters();
    run.q = state.q;
    run.microseconds_per_step = 1e6 * seconds / steps;
    return run;
}

/// The largest distance between a node's position in q and in reference [m] (planar nodes: x, y, slope).
double largest_position_error(const Eigen::VectorXd& q, const Eigen::VectorXd& reference) {
    double worst = 0;
    for (Eigen::Index j = 0; 4 * j < q.size(); ++j)
        worst = std::max(worst, (q - reference).segment<2>(4 * j).lpNorm<Eigen::Infinity>());
    return worst;
}

/// Part 4: the Newton starts (hht_options::quadratic_predictor, fitted_predictor) and correction norms
/// (hht_options::correction) on 36 elements over 1 s, side by side and interleaved: Newton iterations and
/// factorisations, their ratios to the linear start's, and the Newton error each leaves against a run
/// converged far below the tolerance (full Newton to 1e-15). Then the predictor choice
/// (hht_options::predictor) on the 3 m cable of 1e4 elements, steps 2-21 after the release, in the
/// coordinates' norm. tests/integrator checks that every one converges to the same state; this measures
/// what each costs.
void compare_newton_starts(int repeats) {
    aancf::hht_options quadratic, converged;
    quadratic.fitted_predictor = false;
    aancf::hht_options linear = quadratic;
    linear.quadratic_predictor = false;
    aancf::hht_options coordinates = linear;
    coordinates.correction = aancf::correction_norm::coordinates;
    aancf::hht_options unturned;  // the default but for the kept matrix (THEORY.md section 3.2)
    unturned.rotate_kept_matrix = false;
    aancf::hht_options unlimited;  // the default but for the kept matrix's age (hht_options::max_kept_steps)
    unlimited.max_kept_steps = 0;
    converged.update = aancf::jacobian_update::every_iteration;
    converged.increment_abs = converged.increment_rel = converged.residual_abs = converged.residual_rel = 1e-15;
    converged.max_iterations = 30;
    const int steps = 4000;
    const Eigen::VectorXd reference = run_with_options(36, steps, converged).q;
    const std::vector<std::pair<std::string, aancf::hht_options>> variants{
        {"linear start", linear},
        {"quadratic start", quadratic},
        {"fitted start (default)", aancf::hht_options{}},
        {"linear start, coordinates' norm", coordinates},
        {"fitted start, kept matrix unturned", unturned},
        {"fitted start, kept matrix without age limit", unlimited}};
    std::vector<std::vector<double>> times(variants.size());
    std::vector<options_run> last(variants.size());
    for (int r = 0; r < repeats; ++r)
        for (std::size_t v = 0; v < variants.size(); ++v) {
            last[v] = run_with_options(36, steps, variants[v].second);
            times[v].push_back(last[v].microseconds_per_step);
        }
    std::printf("\nNewton starts and correction norms, 36 elements, 1 s (%d steps), side by side (median of %d):\n",
                steps, repeats);
    std::printf("%-34s %9s %8s %8s %8s %8s %8s %10s %18s\n", "variant", "us/step", "ratio", "Newton", "ratio",
                "factor.", "ratio", "rejected", "position error [m]");
    const auto& base = last[0].counters;
    for (std::size_t v = 0; v < variants.size(); ++v) {
        const auto& c = last[v].counters;
        std::printf("%-34s %9.1f %8.2f %8zu %8.3f %8zu %8.3f %10zu %18.2e\n", variants[v].first.c_str(),
                    median(times[v]), median(times[v]) / median(times[0]), c.newton_iterations,
                    double(c.newton_iterations) / double(base.newton_iterations), c.factorizations,
                    double(c.factorizations) / double(base.factorizations), c.rejected_steps,
                    largest_position_error(last[v].q, reference));
    }
    aancf::hht_options global, per_coordinate;
    global.correction = per_coordinate.correction = aancf::correction_norm::coordinates;
    per_coordinate.predictor = aancf::predictor_choice::per_coordinate;
    const options_run g = run_with_options(10000, 21, global), p = run_with_options(10000, 21, per_coordinate);
    std::printf("\npredictor choice, 3 m cable on 1e4 elements, steps 2-21 after the release, coordinates' norm:\n");
    const auto print = [](const char* name, const options_run& run) {
        std::printf("  %-18s %6zu Newton iterations %5zu factorisations %3zu rejected\n", name,
                    run.counters.newton_iterations - run.first.newton_iterations,
                    run.counters.factorizations - run.first.factorizations, run.counters.rejected_steps);
    };
    print("global (default)", g);
    print("per coordinate", p);
    std::printf("  largest coordinate difference %.2e\n", (g.q - p.q).lpNorm<Eigen::Infinity>());
}

}  // namespace

int main(int argc, char** argv) {
    const double t_end = argc > 1 ? std::atof(argv[1]) : 3.0;
    const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
    if (!(t_end > 0)) {
        std::fprintf(stderr, "stepper_bench: t_end must be positive, got %s\n", argv[1]);
        return 2;
    }
    std::printf("stepper_bench: clamped falling cable, dt = 2.5e-4 s, t_end = %g s, median of %d runs\n", t_end,
                repeats);
    std::printf(
        "default stepper: chain solver (twisted block-tridiagonal Cholesky, supports eliminated), modified Newton\n\n");
    std::printf("%9s %10s %12s %14s %12s %12s %14s %14s\n", "elements", "us/step", "Newton/step", "factor./step",
                "forces/step", "rejected", "tip_x [m]", "tip_y [m]");
    for (int elements : {6, 12, 24, 36, 72, 144}) {
        std::vector<double> times;
        measurement m{};
        for (int r = 0; r < repeats; ++r) {
            m = run_benchmark<aancf::chain_solver>(elements, t_end, aancf::jacobian_update::when_slow);
            times.push_back(m.microseconds_per_step);
        }
        const double steps = double(m.counters.steps);
        std::printf("%9d %10.1f %12.2f %14.3f %12.2f %12zu %14.9f %14.9f\n", elements, median(times),
                    double(m.counters.newton_iterations) / steps, double(m.counters.factorizations) / steps,
                    double(m.counters.force_evaluations) / steps, m.counters.rejected_steps, m.tip_x, m.tip_y);
    }

    {  // allocations per step in the steady stepping of 36 elements (after 100 warm-up steps)
        const auto properties = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
        aancf::cable_problem<> cable(aancf::line_mesh<double>(3.0, 36), properties, {}, {0.0, -9.81});
        cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
        aancf::hht_index3<aancf::chain_solver> stepper;
        aancf::dynamic_state<double> state;
        state.q = cable.straight_configuration({0, 0}, {1, 0});
        state.q_dot.setZero(state.q.size());
        stepper.initialize(cable, state);
        for (int k = 0; k < 100; ++k) stepper.advance(cable, state, 2.5e-4);
        const std::size_t before = allocations, factorizations = stepper.counters().factorizations;
        for (int k = 0; k < 1000; ++k) stepper.advance(cable, state, 2.5e-4);
        if (counting_allocations)
            std::printf("\nheap allocations per step, 36 elements, steps 100-1100: %.3f (%zu factorisations)\n",
                        double(allocations - before) / 1000, stepper.counters().factorizations - factorizations);
        else
            std::printf("\nheap allocations: not counted (needs glibc)\n");
    }

    // Part 2: variants on 36 elements, interleaved.
    using update = aancf::jacobian_update;
    struct variant {
        std::string name;
        std::function<measurement()> run;
    };
    const double t_variant = std::min(t_end, 1.0);
    const std::vector<variant> variants = {
        {"chain, modified Newton (default)",
         [&] { return run_benchmark<aancf::chain_solver>(36, t_variant, update::when_slow); }},
        {"chain, full Newton",
         [&] { return run_benchmark<aancf::chain_solver>(36, t_variant, update::every_iteration); }},
        {"chain-lu (non-symmetric), modified Newton",
         [&] { return run_benchmark<aancf::chain_lu_solver>(36, t_variant, update::when_slow); }},
        {"CHOLMOD simplicial Schur, modified Newton",
         [&] { return run_benchmark<aancf::cholmod_schur_solver>(36, t_variant, update::when_slow); }},
        {"CHOLMOD supernodal Schur, modified Newton",
         [&] { return run_benchmark<aancf::cholmod_supernodal_schur_solver>(36, t_variant, update::when_slow); }},
        {"Eigen SimplicialLLT Schur, modified Newton",
         [&] { return run_benchmark<aancf::eigen_schur_solver>(36, t_variant, update::when_slow); }},
        {"Eigen SimplicialLDLT full KKT, modified Newton",
         [&] { return run_benchmark<aancf::eigen_ldlt_saddle_solver>(36, t_variant, update::when_slow); }},
        {"Eigen SparseLU full KKT, modified Newton",
         [&] { return run_benchmark<aancf::eigen_lu_saddle_solver>(36, t_variant, update::when_slow); }},
    };
    std::vector<std::vector<double>> times(variants.size());
    std::vector<measurement> last(variants.size());
    for (int r = 0; r < repeats; ++r)
        for (std::size_t v = 0; v < variants.size(); ++v) {
            last[v] = variants[v].run();
            times[v].push_back(last[v].microseconds_per_step);
        }
    const double reference = median(times[0]), agreement = 1e-9;
    std::printf("\n36 elements, t_end = %g s, variants measured side by side (median of %d, interleaved):\n", t_variant,
                repeats);
    std::printf("%-46s %9s %7s %12s %13s %12s %20s\n", "variant", "us/step", "ratio", "Newton/step", "factor./step",
                "forces/step", "|tip - default| [m]");
    for (std::size_t v = 0; v < variants.size(); ++v) {
        const double difference = std::hypot(last[v].tip_x - last[0].tip_x, last[v].tip_y - last[0].tip_y);
        const double steps = double(last[v].counters.steps);
        const bool policy = variants[v].name.find("full Newton") == std::string::npos;
        (void)agreement;
        std::printf("%-46s %9.1f %7.2f %12.2f %13.3f %12.2f %12.2e %s\n", variants[v].name.c_str(), median(times[v]),
                    median(times[v]) / reference, double(last[v].counters.newton_iterations) / steps,
                    double(last[v].counters.factorizations) / steps, double(last[v].counters.force_evaluations) / steps,
                    difference, !policy ? "(not a solver policy)" : "");
    }
    // Part 3: the policies agree (full Newton, 0.2 s)
    const auto full = update::every_iteration;
    const std::vector<std::pair<std::string, std::function<measurement()>>> policies = {
        {"chain", [&] { return run_benchmark<aancf::chain_solver>(36, 0.2, full); }},
        {"chain-lu", [&] { return run_benchmark<aancf::chain_lu_solver>(36, 0.2, full); }},
        {"CHOLMOD simplicial Schur", [&] { return run_benchmark<aancf::cholmod_schur_solver>(36, 0.2, full); }},
        {"CHOLMOD supernodal Schur",
         [&] { return run_benchmark<aancf::cholmod_supernodal_schur_solver>(36, 0.2, full); }},
        {"Eigen SimplicialLLT Schur", [&] { return run_benchmark<aancf::eigen_schur_solver>(36, 0.2, full); }},
        {"Eigen SimplicialLDLT full KKT",
         [&] { return run_benchmark<aancf::eigen_ldlt_saddle_solver>(36, 0.2, full); }},
        {"Eigen SparseLU full KKT", [&] { return run_benchmark<aancf::eigen_lu_saddle_solver>(36, 0.2, full); }},
    };
    const measurement chain = policies[0].second();
    std::printf("\nagreement of the solver policies (36 elements, full Newton, 0.2 s), |tip - chain| [m]:\n");
    bool agree = true;
    for (std::size_t v = 1; v < policies.size(); ++v) {
        const measurement m = policies[v].second();
        const double difference = std::hypot(m.tip_x - chain.tip_x, m.tip_y - chain.tip_y);
        agree = agree && difference <= agreement;
        std::printf("  %-32s %10.2e %s\n", policies[v].first.c_str(), difference,
                    difference <= agreement ? "ok" : "DIFFERS");
    }
    std::printf("check: every solver policy within %g m of the chain's: %s\n", agreement, agree ? "yes" : "NO");

    compare_newton_starts(repeats);

    std::printf("target: <= 15 us/step at 36 elements on an unloaded machine\n");
    return agree ? 0 : 1;
}
