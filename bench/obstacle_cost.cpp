/// obstacle_cost: what the contact with a rigid circle costs per time step (obstacle_contact.hpp, THEORY.md section
/// 11.1).
///
///     obstacle_cost [window=0.5] [repeats=7] [arc_elements=100] [points=8]
///
/// A wire rope (EA = 1e6 N, EI = 1 N m^2, rho A = 0.5 kg/m, d_h = 12 mm) wrapped half round a sheave of R = 0.5 m
/// (k = 1e9 Pa/m, c = 1e4 Pa s/m: a penetration of 0.17 mm under the 1 kN tension), over `arc_elements` elements
/// on the arc and the same element length on the two straight parts of 0.3 m (138 elements for 100); pinned at the
/// foot of one straight part, pulled down at the other end by T(t) = 1 kN (1 + 0.1 sin(2 pi t / 0.1 s)), under
/// gravity; dt = 1 ms, HHT alpha = -0.1 with modified Newton (aancf-run's defaults), `window` seconds. Variants:
///   sheave slipping      mu = 0.3 (v_s = 1 mm/s), the sheave turning at 0.5 rad/s: the friction slips (25 cm/s)
///                        all along the wrap, and holds the capstan's tension ratio e^(mu pi) = 2.6;
///   sheave at rest       mu = 0.3, the sheave still: the pulsating cable sticks and slips (its slip crosses v_s);
///   sheave, frictionless mu = 0: the normal contact alone (with its damping);
///   straight, no contact the same cable (the same element count and length) hanging straight from its pin under
///                        the same pull: the tensioned cable without the obstacle.
/// `points` Gauss points per element for the contact (8, add_obstacle_contact's default). Each starts from its own
/// static equilibrium (aancf::static_solver, not timed). Each variant runs with the chain solver (as aancf-run
/// steps), with CHOLMOD (simplicial Schur), with the full saddle-point LU (SparseLU) and with the non-symmetric chain
/// solver (chain-lu, block LU): the first two factorise the symmetric part of the iteration matrix, the last two the
/// whole, with the friction's non-symmetric tangent (THEORY.md section 11.1). The 16 runs are interleaved and repeated (after one warm-up round that is not counted), each
/// round in a rotated order, so that machine noise hits all alike. Prints per run microseconds per step and per
/// Newton iteration (median, min-max over the repeats), Newton iterations, factorisations and force evaluations per
/// step, and the ratios of the sheave's medians to the straight cable's with the same solver, with the spread of
/// the per-round ratios. The bound checked is 1.5x per step (with the chain and CHOLMOD).
///
/// The straight cable's motion is another (axial only) and Newton may need another number of iterations per step:
/// the per-iteration ratio divides that out; what it keeps is what the contact costs per iteration (its forces, and
/// its tangent where the iteration matrix is refactorised) and the refactorisations per iteration it causes.
///
/// Then where an iteration's time goes: one forces() and one forces_and_iteration_matrix() of the wrapped cable
/// without and with the contact (the slipping variant's), at the same state (its state at the end of the window).
///
/// Timed: the steps alone, the first one excluded (it sizes every buffer), with hht_index3::advance; not timed:
/// making the problem, the static equilibrium, initialize(). Left out: the energy bookkeeping per step (the loads'
/// dissipated power), the contact summary (wrap angle, resultant: once per output in aancf-run), outputs.
#include <aancf/analysis/static_solver.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/linear_solver/chain.hpp>
#include <aancf/linear_solver/cholmod.hpp>
#include <aancf/loads/obstacle_contact.hpp>

#include "bench_timing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace {

using aancf_bench::largest;
using aancf_bench::median;
using aancf_bench::microseconds_per_call;
using aancf_bench::smallest;

using problem_type = aancf::cable_problem<aancf::ancf_cable_element<double>>;
using clock_type = std::chrono::steady_clock;
using vec2 = Eigen::Vector2d;
using tf = aancf::time_function<double>;

constexpr double EA = 1e6, EI = 1.0, rho_A = 0.5, d_h = 0.012, radius = 0.5, stiffness = 1e9, damping = 1e4;
constexpr double tension = 1e3, straight = 0.3, dt = 1e-3;
const double pi = std::acos(-1.0);

/// The set-up of one variant.
struct setup {
    std::string name;
    bool wrapped = true;  ///< over the sheave's path (else straight down)
    double friction = 0, omega = 0;
    bool contact = true;  ///< with the sheave's contact (only where wrapped)
};

aancf::rigid_obstacle<double, 2> sheave(const setup& s) {
    return aancf::rigid_obstacle<double, 2>({tf::constant(0.0), tf::constant(0.0)}, radius, stiffness, damping,
                                            s.friction, 1e-3, tf::constant(s.omega));
}

/// The cable's path: up x = -rho from (-rho, -straight), clockwise over the top, down x = rho; or straight down
/// from (-rho, -straight) (the same length). Position and unit tangent at arc length s.
std::pair<vec2, vec2> path(const setup& s, double at, double rho) {
    if (!s.wrapped) return {vec2(-rho, -straight - at), vec2(0, -1)};
    if (at <= straight) return {vec2(-rho, at - straight), vec2(0, 1)};
    const double arc = rho * pi;
    if (at <= straight + arc) {
        const double phi = pi - (at - straight) / rho;
        return {rho * vec2(std::cos(phi), std::sin(phi)), vec2(std::sin(phi), -std::cos(phi))};
    }
    return {vec2(rho, -(at - straight - arc)), vec2(0, -1)};
}

struct model {
    problem_type cable;
    Eigen::VectorXd q_static;
};

/// The problem of the set-up on `arc_elements` elements over the arc, and its static equilibrium (at load 1 kN) if
/// `statics` (else the path).
model make_model(const setup& s, int arc_elements, int points, bool statics = true) {
    const double rho = radius + d_h / 2 - tension / (stiffness * d_h * radius);
    const double length = 2 * straight + rho * pi;
    const int elements = static_cast<int>(std::lround(arc_elements * length / (rho * pi)));
    problem_type cable(aancf::line_mesh<double>(length, elements),
                       aancf::cable_properties<double>::resultants(EA, EI, rho_A));
    cable.set_gravity(vec2(0, -9.81));
    if (s.wrapped && s.contact) aancf::add_obstacle_contact(cable, sheave(s), d_h, points);
    cable.add_constraint(aancf::pinned_node<double>(cable.start_node_id(), path(s, 0, rho).first));
    cable.add_point_force(aancf::dead_force<double>(cable.mesh().nodes().back().id, vec2(0, -tension),
                                                    tf::sine(0.1, 0.1, 0.0, 0.0, 1e9, 1.0)));
    Eigen::VectorXd q(4 * (elements + 1));
    for (int j = 0; j <= elements; ++j) {
        const auto [r, t] = path(s, length * j / elements, rho);
        q.segment<2>(4 * j) = r;
        q.segment<2>(4 * j + 2) = t;
    }
    if (!statics) return {std::move(cable), std::move(q)};
    aancf::static_options options;
    options.tolerance = 1e-10;
    Eigen::VectorXd q_static = aancf::static_solver<>(options).solve(cable, q).q;
    return {std::move(cable), std::move(q_static)};
}

aancf::hht_options stepper_options() {
    aancf::hht_options options;
    options.alpha = -0.1;
    options.update = aancf::jacobian_update::when_slow;
    return options;
}

struct measurement {
    double seconds = 0;
    aancf::hht_counters counters;  ///< of the timed steps (the first step's subtracted)
    Eigen::VectorXd q, q_dot;      ///< the state at the end
};

/// `window` seconds of steps of dt from the model's static equilibrium (at rest).
template <class Solver>
measurement run_window(const model& m, double window) {
    aancf::hht_index3<Solver> stepper(stepper_options());
    aancf::dynamic_state<double> state;
    state.q = m.q_static;
    state.q_dot.setZero(m.q_static.size());
    stepper.initialize(m.cable, state);
    const int steps = static_cast<int>(window / dt + 0.5);
    stepper.advance(m.cable, state, dt);  // sizes every buffer: not timed
    const aancf::hht_counters first = stepper.counters();
    const auto start = clock_type::now();
    for (int k = 2; k <= steps; ++k) stepper.advance(m.cable, state, k * dt - state.t);
    measurement out;
    out.seconds = std::chrono::duration<double>(clock_type::now() - start).count();
    out.counters = stepper.counters();
    out.counters.steps -= first.steps;
    out.counters.newton_iterations -= first.newton_iterations;
    out.counters.factorizations -= first.factorizations;
    out.counters.force_evaluations -= first.force_evaluations;
    out.q = state.q;
    out.q_dot = state.q_dot;
    return out;
}

struct variant {
    std::string name, solver;
    std::function<measurement()> run;
    std::vector<double> per_step, per_iteration;  ///< [us], one per round
    measurement last;
};

/// One forces() and one forces_and_iteration_matrix() (the full pattern, the non-symmetric tangent) of the
/// wrapped cable without the contact and with it, at (q, q_dot).
void cost_per_load(const setup& with_friction, int arc_elements, int points, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& q_dot) {
    setup bare = with_friction;
    bare.contact = false;
    const model with = make_model(with_friction, arc_elements, points, false),
                without = make_model(bare, arc_elements, points, false);
    const std::vector<std::pair<std::string, const problem_type*>> problems{
        {"cable alone (gravity, supports)", &without.cable}, {"+ obstacle (spring, resistance)", &with.cable}};
    std::printf(
        "\nwhere an iteration's time goes, %zu elements, at the slipping variant's state at the end of the "
        "window [us per call] (the contact's own: minus the cable alone's)\n",
        with.cable.mesh().element_count());
    std::printf("%-34s %10s %8s %12s %8s\n", "problem", "forces", "own", "forces+A", "own");
    double base_forces = 0, base_matrix = 0;
    for (std::size_t k = 0; k < problems.size(); ++k) {
        const problem_type& cable = *problems[k].second;
        Eigen::VectorXd Q(cable.dofs());
        auto A = cable.iteration_matrix_pattern();
        const double forces = microseconds_per_call([&] { cable.forces(0.5, q, q_dot, Q); });
        const double matrix = microseconds_per_call(
            [&] { cable.forces_and_iteration_matrix(0.5, q, q_dot, 1e6, 1e3, 1.0, false, Q, A); });
        if (k == 0) base_forces = forces, base_matrix = matrix;
        std::printf("%-34s %10.2f %8.2f %12.2f %8.2f\n", problems[k].first.c_str(), forces, forces - base_forces,
                    matrix, matrix - base_matrix);
    }
    const auto summary = aancf::obstacle_contact(with.cable, sheave(with_friction), d_h, 0.5, q, q_dot, points);
    std::printf("the contact there: wrap angle %.4f rad (pi = %.4f), |resultant| %.1f N\n", summary.wrap_angle, pi,
                summary.contact_force);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const double window = argc > 1 ? std::atof(argv[1]) : 0.5;
        const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 7;
        const int arc_elements = argc > 3 ? std::atoi(argv[3]) : 100;
        const int points = argc > 4 ? std::atoi(argv[4]) : 8;
        if (!(window >= 2 * dt && window <= 100) || arc_elements < 4 || points < 4) {
            std::fprintf(stderr, "obstacle_cost: window must be in [2 dt, 100] s, arc_elements >= 4, points >= 4\n");
            return 2;
        }
        const std::vector<setup> setups{{"sheave slipping", true, 0.3, 0.5, true},
                                        {"sheave at rest", true, 0.3, 0.0, true},
                                        {"sheave, frictionless", true, 0.0, 0.0, true},
                                        {"straight, no contact", false, 0.0, 0.0, false}};
        std::vector<model> models;
        for (const setup& s : setups) models.push_back(make_model(s, arc_elements, points));
        std::printf(
            "obstacle_cost: a wire over a sheave, %d elements on the arc, %zu in all, %d Gauss points per element for "
            "the contact, dt = %g s, %g s of the pulsating pull from the static equilibrium (%d steps, the first not "
            "timed), median of %d interleaved rounds\n\n",
            arc_elements, models.front().cable.mesh().element_count(), points, dt, window,
            static_cast<int>(window / dt + 0.5), repeats);
        std::vector<variant> variants;
        const auto add = [&](const std::string& name, const char* solver, std::function<measurement()> run) {
            variant v;
            v.name = name;
            v.solver = solver;
            v.run = std::move(run);
            variants.push_back(std::move(v));
        };
        for (std::size_t k = 0; k < setups.size(); ++k) {
            const model* m = &models[k];
            add(setups[k].name, "chain", [=] { return run_window<aancf::chain_solver>(*m, window); });
            add(setups[k].name, "CHOLMOD", [=] { return run_window<aancf::cholmod_schur_solver>(*m, window); });
            add(setups[k].name, "LU", [=] { return run_window<aancf::eigen_lu_saddle_solver>(*m, window); });
            add(setups[k].name, "chain-lu", [=] { return run_window<aancf::chain_lu_solver>(*m, window); });
        }
        for (auto& v : variants) v.last = v.run();  // warm-up round, not counted
        for (int r = 0; r < repeats; ++r)
            for (std::size_t k = 0; k < variants.size(); ++k) {
                variant& v = variants[(k + std::size_t(r)) % variants.size()];  // a rotated order each round
                v.last = v.run();
                v.per_step.push_back(1e6 * v.last.seconds / double(v.last.counters.steps));
                v.per_iteration.push_back(1e6 * v.last.seconds / double(v.last.counters.newton_iterations));
            }

        std::printf("%-22s %-8s %24s %24s %9s %10s %9s %9s\n", "variant", "solver", "us/step (min-max)",
                    "us/Newton (min-max)", "Newton/st", "factor./st", "forces/st", "rejected");
        for (const auto& v : variants) {
            const auto& c = v.last.counters;
            const double steps = double(c.steps);
            std::printf("%-22s %-8s %8.1f (%6.1f-%6.1f) %8.1f (%6.1f-%6.1f) %9.2f %10.3f %9.2f %9zu\n", v.name.c_str(),
                        v.solver.c_str(), median(v.per_step), smallest(v.per_step), largest(v.per_step),
                        median(v.per_iteration), smallest(v.per_iteration), largest(v.per_iteration),
                        double(c.newton_iterations) / steps, double(c.factorizations) / steps,
                        double(c.force_evaluations) / steps, c.rejected_steps);
        }

        // ratios to the straight cable with the same solver: of the medians, and the spread of the rounds' ratios
        const double bound = 1.5;
        bool within = true;
        std::printf(
            "\nratio to the straight cable, same solver: ratio of the medians (min-max of the %d rounds' "
            "ratios)\n",
            repeats);
        std::printf("%-22s %-8s %24s %24s\n", "variant", "solver", "per step", "per Newton iteration");
        const std::size_t solvers = 4;
        for (std::size_t k = 0; k + solvers < variants.size(); ++k) {
            const variant &v = variants[k], &base = variants[variants.size() - solvers + k % solvers];
            std::vector<double> step_ratios, iteration_ratios;
            for (int r = 0; r < repeats; ++r) {
                step_ratios.push_back(v.per_step[r] / base.per_step[r]);
                iteration_ratios.push_back(v.per_iteration[r] / base.per_iteration[r]);
            }
            const double per_step = median(v.per_step) / median(base.per_step);
            const double per_iteration = median(v.per_iteration) / median(base.per_iteration);
            if (v.solver != "LU") within = within && per_step <= bound;
            std::printf("%-22s %-8s %8.2f (%5.2f-%5.2f) %12.2f (%5.2f-%5.2f)\n", v.name.c_str(), v.solver.c_str(),
                        per_step, smallest(step_ratios), largest(step_ratios), per_iteration,
                        smallest(iteration_ratios), largest(iteration_ratios));
        }
        std::printf(
            "bound: the sheave at most %.1fx the straight cable per step (every variant, chain and CHOLMOD): %s\n",
            bound, within ? "met" : "NOT met");
        cost_per_load(setups.front(), arc_elements, points, variants.front().last.q, variants.front().last.q_dot);
        return 0;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "obstacle_cost: %s\n", error.what());
        return 2;
    }
}
