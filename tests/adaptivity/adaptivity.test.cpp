// Tests of the adaptive driver (include/aancf/adaptivity/adaptive_driver.hpp; THEORY.md sections 3-5) in
// real runs of the paper's benchmark: a 3 m cable, d = 1 cm, E = 2e9 Pa, rho = 7800 kg/m^3, Kelvin-Voigt
// C = 0.1 s, clamped at x = 0, released horizontally at rest, 6 initial elements, HHT-I3 with alpha = -0.1
// and dt = 2.5e-4 s, phi_max = 0.6 rad, phi_min = 0.25 rad, l_max = 0.9 m, 3 s of model time.
//
// The run is composed from the library as examples/common/program.hpp composes it (cable_problem +
// clamped_node + hht_index3<cholmod_schur_solver> + simulation + adaptive_driver), with three probes:
//   - the hook wraps the driver and, whenever it returns true, records the mesh and the state right after
//     the change (before the simulation restarts the stepper) and again after the next step;
//   - the stepper is wrapped to record, right after every initialize() that simulation::on_topology_change()
//     makes, whether the restart state is consistent, and whether the first step after it was rejected;
//   - the estimator is wrapped to record at which driver steps it is asked for indicators (a check).
// All three only observe and forward; the run is the one the benchmark program makes. The test cases assert
// on the records after the run, so a failure names the change (INFO) instead of stopping the run.
//
// The mesh-level properties (divide exactness, merge jumps, mass conservation, policy decisions on
// constructed shapes) are tested in tests/mesh/line_mesh.test.cpp and not repeated here.
//
// Runtime: one 3 s adaptive run takes about 0.3 s at -O2; every test case makes at most two (measured 1.3 s
// for the six cases under ctest, two cores).
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "aancf/adaptivity/adaptive_driver.hpp"
#include "aancf/adaptivity/bending_angle_estimator.hpp"
#include "aancf/adaptivity/look_ahead.hpp"
#include "aancf/adaptivity/merge_rules.hpp"
#include "aancf/adaptivity/recovery_estimator.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/integrator/simulation.hpp"
#include "aancf/linear_solver/cholmod.hpp"

namespace {

using problem_type = aancf::cable_problem<>;
using state_type = aancf::dynamic_state<double>;
using stepper_type = aancf::hht_index3<aancf::cholmod_schur_solver>;

const double pi = 3.14159265358979323846;

// The benchmark (THEORY.md sections 5.1 and 5.2).
constexpr double cable_length = 3.0;    // [m]
constexpr double diameter = 0.01;       // [m]
constexpr double youngs_modulus = 2e9;  // [Pa]
constexpr double density = 7800;        // [kg/m^3]
constexpr double damping = 0.1;         // Kelvin-Voigt C [s]
constexpr int initial_elements = 6;
constexpr double time_step = 2.5e-4;                                           // [s]
constexpr double end_time = 3.0;                                               // [s]
const double axial_stiffness = youngs_modulus * pi * diameter * diameter / 4;  // EA = 1.571e5 N

// Node coordinates of the benchmark's meshes are dyadic: 0.5 m elements halved or joined. Every coordinate
// the run can produce down to 0.5/64 m is a multiple of this grid (the measured finest is 0.5/16 m).
constexpr double dyadic_grid = 0.5 / 64;  // [m]

aancf::bending_angle_parameters<double> paper_parameters(std::size_t check_every = 1) {
    aancf::bending_angle_parameters<double> p;  // the defaults are the paper's
    p.phi_max = 0.6;
    p.phi_min = 0.25;
    p.l_max = 0.9;
    p.check_every = check_every;
    return p;
}

double max_abs(const Eigen::VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

// --- probes -------------------------------------------------------------------------------------

// What the restart (hht_index3::initialize() called by simulation::on_topology_change()) left behind.
struct restart_record {
    double t = 0;
    double acceleration_constraint_residual = 0;  // ||Phi_q q_dd - gamma||_inf [m/s^2, 1/s^2]
    double acceleration_scale = 0;                // ||q_dd||_inf
    double projection_change = 0;                 // ||q_dd after restart - q_dd transferred||_inf
    double lambda_residual = 0;                   // ||Phi_q M^-1 (Q - Phi_q^T lambda) - gamma||-type check, see below
    double force_scale = 0;                       // max(||Phi_q^T lambda||, ||Q||)_inf [N]
    std::size_t first_step_rejections = 0;        // rejected attempts of the first step after the restart
    bool first_step_done = false;
};

// hht_index3 with a probe on restart() and on the first step after it. Forwards everything.
class restart_probing_stepper {
public:
    explicit restart_probing_stepper(aancf::hht_options options) : inner_(options) {}

    template <class Problem>
    void initialize(const Problem& problem, state_type& state) {
        inner_.initialize(problem, state);
        ++initializations_;
    }

    template <class Problem>
    void restart(const Problem& problem, state_type& state) {
        const Eigen::VectorXd transferred = state.q_ddot;
        inner_.restart(problem, state);
        ++initializations_;
        restart_record r;
        r.t = state.t;
        Eigen::VectorXd phi, gamma, forces;
        Eigen::SparseMatrix<double> jacobian = problem.constraint_jacobian_pattern();
        problem.constraints(state.t, state.q, phi, jacobian);
        problem.constraint_acceleration_rhs(state.t, state.q, state.q_dot, gamma);
        problem.forces(state.t, state.q, state.q_dot, forces);
        r.acceleration_constraint_residual = max_abs(jacobian * state.q_ddot - gamma);
        r.acceleration_scale = max_abs(state.q_ddot);
        r.projection_change = max_abs(state.q_ddot - transferred);
        // lambda is the index-1 multiplier of the new mesh: with a the index-1 accelerations,
        // M a = Q - Phi_q^T lambda and Phi_q a = gamma; check the second through a dense solve
        const Eigen::MatrixXd mass = Eigen::MatrixXd(problem.mass_matrix());
        const Eigen::VectorXd constraint_force = jacobian.transpose() * state.lambda;
        const Eigen::VectorXd a = mass.ldlt().solve(forces - constraint_force);
        r.lambda_residual = max_abs(jacobian * a - gamma);
        r.force_scale = std::max(max_abs(constraint_force), max_abs(forces));
        restarts_.push_back(r);
    }

    template <class Problem>
    void advance(const Problem& problem, state_type& state, double h) {
        const std::size_t rejected = inner_.counters().rejected_steps;
        inner_.advance(problem, state, h);
        if (!restarts_.empty() && !restarts_.back().first_step_done) {
            restarts_.back().first_step_rejections = inner_.counters().rejected_steps - rejected;
            restarts_.back().first_step_done = true;
        }
    }

    const aancf::hht_counters& counters() const { return inner_.counters(); }
    std::size_t initializations() const { return initializations_; }
    const std::vector<restart_record>& restarts() const { return restarts_; }

private:
    stepper_type inner_;
    std::size_t initializations_ = 0;
    std::vector<restart_record> restarts_;
};

// The paper's bending-angle estimator with a record of the driver's step count at every check (the driver asks
// for indicators only when a check is due). Forwards everything.
struct recording_estimator {
    aancf::bending_angle_estimator inner;
    std::shared_ptr<std::vector<std::size_t>> checked_at = std::make_shared<std::vector<std::size_t>>();

    template <class Problem>
    void indicators(const aancf::adaptation_context<Problem>& ctx, std::vector<double>& eta) {
        checked_at->push_back(ctx.steps);
        inner.indicators(ctx, eta);
    }
    template <class Problem>
    double merged_indicator(const aancf::adaptation_context<Problem>& ctx, std::size_t i,
                            const std::vector<double>& eta) const {
        return inner.merged_indicator(ctx, i, eta);
    }
};

// The mesh and state right after one hook call that changed the mesh.
struct change_record {
    double t = 0;
    std::size_t first_event = 0, end_event = 0;  // the driver's events [first, end) of this call
    bool divides_only = true;
    // supports and identities
    double root_position = 0;    // |r(0)| [m]
    double root_slope_y = 0;     // |r_x,y(0)|
    double constraint_rows = 0;  // ||Phi(q)||_inf through the problem's rebuilt constraint rows
    double root_position_after_step = -1, root_slope_y_after_step = -1;  // the same after the next step
    bool root_keeps_id = false, tip_keeps_id = false, ends_in_place = false;
    // the mesh
    double length_sum_error = 0;       // |sum L_i - L| / L
    double grid_offset = 0;            // max_j |s_j / grid - round(s_j / grid)|
    double shortest = 0, longest = 0;  // element lengths [m]
    std::size_t elements = 0, replayed_elements = 0;
    // energies [J]
    double total_before = 0, total_after = 0;  // simulation::energies().total (with the dissipated energy)
    double kinetic_before = 0, kinetic_after = 0, gravity_before = 0, gravity_after = 0;
};

struct run_result {
    std::vector<aancf::adaptation_log_entry> events;
    std::vector<change_record> changes;
    std::vector<restart_record> restarts;
    std::size_t initializations = 0;
    std::vector<std::pair<double, std::size_t>> element_count;  // (t, count) at t = 0 and after every hook call
    std::vector<std::size_t> marked_at;                         // driver step counts at which mark() ran
    std::vector<double> hook_times;                             // t of every hook call
    std::vector<std::pair<double, std::size_t>> root_domain;    // (t, elements starting in [0, 0.5) m) at 0.5, 1, 1.5 s
    aancf::hht_counters counters;
    std::size_t hook_calls = 0, changing_hook_calls = 0;
    std::size_t final_elements = 0;
    double final_time = 0;
};

// The hook: calls the driver and records the changes it makes (asserted by the test cases afterwards).
template <class Driver>
struct probing_hook {
    Driver& driver;
    run_result& out;
    std::size_t root_id, tip_id;

    template <class Simulation>
    bool operator()(Simulation& sim) {
        ++out.hook_calls;
        out.hook_times.push_back(sim.state().t);
        if (!out.changes.empty() && out.changes.back().root_position_after_step < 0) {
            // the first step after the last change (and after the restart) has converged
            out.changes.back().root_position_after_step = sim.state().q.template head<2>().norm();
            out.changes.back().root_slope_y_after_step = std::abs(sim.state().q(3));
        }
        const auto& problem = sim.problem();
        const auto& state = sim.state();
        change_record c;
        c.t = state.t;
        c.first_event = driver.events().size();
        c.total_before = sim.energies().total;
        c.kinetic_before = problem.kinetic_energy(state.q_dot);
        c.gravity_before = problem.gravity_potential(state.q);

        const bool changed = driver(sim);

        const auto& mesh = problem.mesh();
        out.element_count.emplace_back(state.t, mesh.element_count());
        for (double t : {0.5, 1.0, 1.5})
            if (std::abs(state.t - t) < time_step / 2) {
                std::size_t n = 0;
                for (std::size_t i = 0; i < mesh.element_count(); ++i) n += mesh.element_start(i) < 0.5 ? 1 : 0;
                out.root_domain.emplace_back(state.t, n);
            }
        if (!changed) return false;
        ++out.changing_hook_calls;
        c.end_event = driver.events().size();
        c.total_after = sim.energies().total;
        c.kinetic_after = problem.kinetic_energy(state.q_dot);
        c.gravity_after = problem.gravity_potential(state.q);
        for (std::size_t k = c.first_event; k < c.end_event; ++k)
            if (driver.events()[k].action != aancf::mesh_action::divide) c.divides_only = false;

        c.root_position = state.q.template head<2>().norm();
        c.root_slope_y = std::abs(state.q(3));
        Eigen::VectorXd phi;
        Eigen::SparseMatrix<double> jacobian = problem.constraint_jacobian_pattern();
        problem.constraints(state.t, state.q, phi, jacobian);
        c.constraint_rows = max_abs(phi);
        const std::size_t last = mesh.node_count() - 1;
        c.root_keeps_id = mesh.node_at(0).id == root_id;
        c.tip_keeps_id = mesh.node_at(last).id == tip_id;
        c.ends_in_place = mesh.node_at(0).s == 0 && mesh.node_at(last).s == cable_length;

        double sum = 0;
        c.shortest = mesh.element_length(0);
        c.longest = c.shortest;
        for (std::size_t i = 0; i < mesh.element_count(); ++i) {
            const double length = mesh.element_length(i);
            sum += length;
            c.shortest = std::min(c.shortest, length);
            c.longest = std::max(c.longest, length);
        }
        c.length_sum_error = std::abs(sum - cable_length) / cable_length;
        for (const auto& node : mesh.nodes()) {
            const double units = node.s / dyadic_grid;
            c.grid_offset = std::max(c.grid_offset, std::abs(units - std::round(units)));
        }
        long replayed = initial_elements;
        for (const auto& e : driver.events()) replayed += e.action == aancf::mesh_action::divide ? 1 : -1;
        c.elements = mesh.element_count();
        c.replayed_elements = static_cast<std::size_t>(replayed);
        out.changes.push_back(c);
        return true;
    }
};

// One 3 s adaptive run of the benchmark with the given adaptive driver.
template <class Driver>
run_result run_benchmark(Driver driver) {
    problem_type cable(aancf::line_mesh<double>(cable_length, initial_elements),
                       aancf::cable_properties<double>::circular(youngs_modulus, density, diameter, damping), {},
                       Eigen::Vector2d(0, -9.81));
    const std::size_t root_id = cable.mesh().node_at(0).id;
    const std::size_t tip_id = cable.mesh().node_at(cable.mesh().node_count() - 1).id;
    cable.add_constraint(aancf::clamped_node<double>(root_id, {0, 0}, {1, 0}));

    aancf::hht_options options;  // the benchmark program's defaults: modified Newton
    options.alpha = -0.1;
    restart_probing_stepper stepper(options);
    state_type initial;
    initial.q = cable.straight_configuration({0, 0}, {1, 0});
    initial.q_dot.setZero(initial.q.size());

    run_result out;
    out.element_count.emplace_back(0.0, cable.mesh().element_count());
    aancf::simulation sim(cable, stepper, initial);
    probing_hook<decltype(driver)> hook{driver, out, root_id, tip_id};
    sim.run_to(end_time, time_step, hook);

    out.events = driver.events();
    out.restarts = stepper.restarts();
    out.initializations = stepper.initializations();
    out.counters = stepper.counters();
    out.final_elements = sim.problem().mesh().element_count();
    out.final_time = sim.state().t;
    return out;
}

run_result run_plain(std::size_t check_every = 1) {
    // the paper's AANCF (paper_adaptive_driver) with the estimator wrapped
    const auto p = paper_parameters(check_every);
    recording_estimator estimator;
    auto checked_at = estimator.checked_at;
    run_result out = run_benchmark(aancf::adaptive_driver(estimator, aancf::threshold_marker(p.phi_max, p.phi_min),
                                                          aancf::plain_merge{}, p.rules()));
    out.marked_at = *checked_at;
    return out;
}

run_result run_continuity() {
    return run_benchmark(aancf::paper_adaptive_driver(paper_parameters(), aancf::continuity_merge<double>(1e-4, 1e-2)));
}

// Each test case is its own process under ctest; a run is made at most once per process.
const run_result& plain_run() {
    static const run_result run = run_plain();
    return run;
}
const run_result& continuity_run() {
    static const run_result run = run_continuity();
    return run;
}

double energy_change(const aancf::adaptation_log_entry& e) { return e.energy_after - e.energy_before; }

}  // namespace

// ------------------------------------------------------------------------------------------------

TEST_CASE("plain merge run: supports, node identities and the dyadic mesh hold after every change",
          "[adaptivity][driver]") {
    const run_result& run = plain_run();
    REQUIRE(run.final_time == end_time);
    // measured: 24 changes (12 divides, 12 merges), one per hook call
    REQUIRE(run.changes.size() >= 10);
    REQUIRE(std::any_of(run.events.begin(), run.events.end(),
                        [](const auto& e) { return e.action == aancf::mesh_action::divide; }));
    REQUIRE(std::any_of(run.events.begin(), run.events.end(),
                        [](const auto& e) { return e.action == aancf::mesh_action::merge; }));
    REQUIRE(run.changes.back().end_event == run.events.size());

    for (const change_record& c : run.changes) {
        INFO("change at t = " << c.t << " s (" << c.elements << " elements)");
        // Supports: a change never touches node 0's coordinates (a divide inserts after it, a merge deletes an
        // interior node), so r(0) and r_x,y(0) keep the converged step's values, which HHT-I3 holds to its
        // constraint tolerance 1e-11; measured <= 5e-26. 1e-10 leaves the stepper's own tolerance a factor 10.
        CHECK(c.root_position <= 1e-10);
        CHECK(c.root_slope_y <= 1e-10);
        // the same through the problem's rebuilt constraint rows: the clamp follows node id 0
        CHECK(c.constraint_rows <= 1e-10);
        // and after the restart and the next step (measured <= 3e-28)
        CHECK(c.root_position_after_step >= 0);  // the next step was taken
        CHECK(c.root_position_after_step <= 1e-10);
        CHECK(c.root_slope_y_after_step <= 1e-10);

        CHECK(c.root_keeps_id);
        CHECK(c.tip_keeps_id);
        CHECK(c.ends_in_place);  // s = 0 and s = L exactly
        // Lengths sum to L: node coordinates are dyadic and exact in binary, so the sum is exact (measured 0);
        // 1e-12 relative allows the round-off of a sum of ~15 terms.
        CHECK(c.length_sum_error <= 1e-12);
        // Node coordinates are multiples of 0.5/64 m: each divide halves, each merge joins whole elements, so
        // coordinates stay dyadic (measured offset 0 exactly); 1e-9 grid units = 8e-12 m of round-off allowed.
        CHECK(c.grid_offset <= 1e-9);
        // the policy's length limits: merged elements <= l_max (with its own 1e-12 slack), divides >= min_length
        CHECK(c.longest <= 0.9 * (1 + 1e-12));
        CHECK(c.shortest >= 1e-3);
        // the driver's log replayed from 6 elements (divide +1, merge -1) gives the problem's mesh
        CHECK(c.replayed_elements == c.elements);
    }
    long replayed = initial_elements;
    for (const auto& e : run.events) replayed += e.action == aancf::mesh_action::divide ? 1 : -1;
    CHECK(replayed == static_cast<long>(run.final_elements));
}

TEST_CASE("plain merge run: divides keep the energy and merges make the paper's energy jumps",
          "[adaptivity][driver][energy]") {
    const run_result& run = plain_run();

    // Divides: the state transfer is exact, so only the quadrature of the bending term changes (the axial
    // term, degree 8 in xi, is exact with 5 Gauss points). Measured |dE| <= 2.1e-5 J, at most 9.1e-6 of
    // |T + U + V| (the 0.0625 m root element at 1.13 s); the bound 1e-4 leaves a factor 11.
    std::size_t divides = 0;
    for (const auto& e : run.events) {
        if (e.action != aancf::mesh_action::divide) continue;
        ++divides;
        INFO("divide at t = " << e.t << " s of [" << e.x0 << ", " << e.x1 << "] m: E " << e.energy_before << " -> "
                              << e.energy_after << " J");
        CHECK(e.dq_d0 == 0);
        CHECK(e.dq_d1 == 0);
        CHECK(std::abs(energy_change(e)) <= 1e-4 * std::abs(e.energy_before));
    }
    CHECK(divides >= 5);  // measured 12
    // Kinetic and gravity energies are exactly kept by a divide (consistent mass and gravity integrate the
    // unchanged cubic exactly): measured <= 2.2e-16 of |T| + |V|; 1e-13 allows round-off over ~60 DOFs.
    std::size_t divide_calls = 0;
    for (const change_record& c : run.changes) {
        if (!c.divides_only) continue;
        ++divide_calls;
        INFO("divide at t = " << c.t << " s");
        const double scale = std::abs(c.kinetic_before) + std::abs(c.gravity_before);
        CHECK(std::abs(c.kinetic_after - c.kinetic_before) <= 1e-13 * scale);
        CHECK(std::abs(c.gravity_after - c.gravity_before) <= 1e-13 * scale);
    }
    CHECK(divide_calls == divides);  // one change per hook call in this run

    // Merges: the paper's energy jumps. Measured (t [s], dE [J], |dq_d0| [m], L_merged [m]):
    //   0.566 +1.266 3.48e-3 0.75 | 1.042 +0.505 2.90e-3 0.875 | 2.263 +0.303 1.08e-3 0.375 |
    //   2.686 +0.880 1.95e-3 0.8125 | 2.739 +0.112 1.03e-3 0.6875 | seven more below 0.025 J.
    const aancf::adaptation_log_entry* largest = nullptr;
    std::vector<double> large_jump_times;
    for (const auto& e : run.events) {
        if (e.action != aancf::mesh_action::merge) continue;
        if (!largest || std::abs(energy_change(e)) > std::abs(energy_change(*largest))) largest = &e;
        if (std::abs(energy_change(e)) > 0.2) large_jump_times.push_back(e.t);
    }
    REQUIRE(largest != nullptr);
    CHECK(std::abs(energy_change(*largest)) > 0.1);
    // THEORY.md section 4.3: a position jump dq_d0 of the deleted node stretches the merged element, which stores
    // about EA dq_d0^2 / (2 L) (a uniform stretch by |dq_d0|). The true change of the axial strain is not
    // uniform and only the axial part of the jump counts, and the stress already present adds a term linear in
    // dq_d0, so this is an order-of-magnitude estimate: for the five jumps above 0.1 J measured / estimate is
    // 1.00, 0.67, 1.24, 2.39, 0.92 (and 0.996 for the largest, 1.266 J vs 1.271 J); a factor 3 each way.
    const double estimate = axial_stiffness * largest->dq_d0 * largest->dq_d0 / (2 * largest->length);
    INFO("largest merge jump at t = " << largest->t << " s: dE = " << energy_change(*largest)
                                      << " J, EA dq_d0^2/(2L) = " << estimate << " J");
    CHECK(std::abs(energy_change(*largest)) <= 3 * estimate);
    CHECK(std::abs(energy_change(*largest)) >= estimate / 3);
    // The paper reports the jumps at 0.54, 1.03, 2.26 and 2.67 s. Measured: exactly four above 0.2 J (the
    // next is 0.11 J), at 0.566, 1.042, 2.263, 2.686 s; 0.05 s allows the 0.026 s of the first one.
    const std::vector<double> paper = {0.54, 1.03, 2.26, 2.67};
    REQUIRE(large_jump_times.size() == paper.size());
    for (std::size_t k = 0; k < paper.size(); ++k) CHECK(std::abs(large_jump_times[k] - paper[k]) < 0.05);
}

TEST_CASE("continuity-optimised merge: bounded jumps, no early merges and no energy jumps",
          "[adaptivity][driver][energy][continuity]") {
    const run_result& plain = plain_run();
    const run_result& gentle = continuity_run();
    REQUIRE(gentle.final_time == end_time);

    std::size_t merges = 0;
    double largest_jump = 0;
    for (const auto& e : gentle.events) {
        if (e.action != aancf::mesh_action::merge) continue;
        ++merges;
        INFO("merge at t = " << e.t << " s of [" << e.x0 << ", " << e.x1 << "] m: |dq_d0| = " << e.dq_d0
                             << " m, |dq_d1| = " << e.dq_d1 << ", dE = " << energy_change(e) << " J");
        // the logged jumps come from the same q and the same (dyadic, exact) lengths as the policy's
        // decision, so they meet the bounds exactly, without slack
        CHECK(e.dq_d0 <= 1e-4);
        CHECK(e.dq_d1 <= 1e-2);
        // the paper: the early merges (0.54 and 1.03 s) disappear; measured: the first merge is at 2.154 s
        CHECK(e.t >= 2.0);
        largest_jump = std::max(largest_jump, std::abs(energy_change(e)));
    }
    CHECK(merges >= 3);  // measured 9: the continuity run coarsens too (it ends with 7 elements, plain with 6)
    // ... while the plain run does merge early (measured at 0.566 and 1.042 s)
    CHECK(std::any_of(plain.events.begin(), plain.events.end(),
                      [](const auto& e) { return e.action == aancf::mesh_action::merge && e.t < 1.2; }));
    // Bounded jumps store at most about EA delta0^2/(2 L) ~ 1e-3 J of axial energy plus what the slope jump
    // and the stress present add; measured largest |dE| = 0.016 J (2.839 s), against 1.27 J with plain merge.
    CHECK(largest_jump < 0.05);

    // The total energy T + U + V + W_d just before and just after each hook call that merged (W_d does not
    // change in the hook): measured largest |change| 0.016 J (plain merge: up to 1.27 J).
    std::size_t merge_calls = 0;
    for (const change_record& c : gentle.changes) {
        if (c.divides_only) continue;
        ++merge_calls;
        INFO("merge at t = " << c.t << " s: total " << c.total_before << " -> " << c.total_after << " J");
        CHECK(std::abs(c.total_after - c.total_before) < 0.05);
    }
    CHECK(merge_calls >= 3);
}

TEST_CASE("plain merge run: the paper's mesh history under THEORY.md's assumptions", "[adaptivity][driver][paper]") {
    const run_result& run = plain_run();
    REQUIRE(!run.events.empty());
    REQUIRE(run.element_count.size() == run.hook_calls + 1);

    // The count grows first: the first changes are divides at the clamped root (measured 0.373 and 0.505 s).
    CHECK(run.events.front().action == aancf::mesh_action::divide);
    CHECK(run.events.front().x0 == 0);
    // Peak: the paper's count grows until ~1.8 s, THEORY.md's reference peaks near 1.2-1.9 s; measured 14
    // elements from 1.821 s. [1.2, 2.0] s widens THEORY.md's range by 0.1 s.
    std::size_t peak = 0;
    double peak_time = 0;
    for (const auto& [t, n] : run.element_count)
        if (n > peak) {
            peak = n;
            peak_time = t;
        }
    INFO("peak of " << peak << " elements first reached at t = " << peak_time << " s");
    CHECK(peak > static_cast<std::size_t>(initial_elements));
    CHECK(peak_time >= 1.2);
    CHECK(peak_time <= 2.0);

    // The smallest element reaches 0.0625 m = 0.5/8 (the paper's smallest; measured from 0.680 s). Measured
    // further: the 0.0625 m root element is divided once more at 1.130 s, so this run's smallest is
    // 0.03125 m, one level finer than the paper's; it never goes below that.
    double shortest = cable_length;
    bool reached = false;
    for (const change_record& c : run.changes) {
        shortest = std::min(shortest, c.shortest);
        if (c.shortest == 0.0625) reached = true;  // dyadic: exact
    }
    CHECK(reached);
    CHECK(shortest >= 0.03125);

    // Root domain 0-0.5 m (elements starting there): the paper has 2, 4, 6 at 0.5, 1.0, 1.5 s and THEORY.md's
    // reference 2-3, 4, 6; measured 2, 4, 8.
    REQUIRE(run.root_domain.size() == 3);
    CHECK(run.root_domain[0].second >= 2);
    CHECK(run.root_domain[0].second <= 3);
    CHECK(run.root_domain[1].second == 4);
    CHECK(run.root_domain[2].second >= 6);
    CHECK(run.root_domain[2].second <= 8);

    // Back to 6 elements at 3 s (measured: the last merge at 2.896 s leaves 6).
    CHECK(run.final_elements == static_cast<std::size_t>(initial_elements));

    // Time-averaged count, trapezoid over the steps: measured 9.838 (the paper 9.3, THEORY.md about 9-10).
    double area = 0;
    const auto& n = run.element_count;
    for (std::size_t k = 1; k < n.size(); ++k)
        area += (n[k].first - n[k - 1].first) *
                (static_cast<double>(n[k].second) + static_cast<double>(n[k - 1].second)) / 2;
    const double average = area / (n.back().first - n.front().first);
    INFO("time-averaged element count " << average);
    CHECK(average >= 8);
    CHECK(average <= 11.5);
}

TEST_CASE("restart after a mesh change: consistent accelerations, converging steps, one symbolic analysis each",
          "[adaptivity][driver][restart]") {
    const run_result& run = plain_run();
    REQUIRE(run.changing_hook_calls >= 10);  // measured 24
    // simulation::on_topology_change() ran once after every hook call that changed the mesh
    REQUIRE(run.restarts.size() == run.changing_hook_calls);
    CHECK(run.initializations == 1 + run.changing_hook_calls);

    for (const restart_record& r : run.restarts) {
        INFO("restart at t = " << r.t << " s: ||q_dd|| = " << r.acceleration_scale
                               << ", ||Phi_q q_dd - gamma|| = " << r.acceleration_constraint_residual
                               << ", ||q_dd - q_dd,transferred|| = " << r.projection_change
                               << ", index-1 residual of lambda " << r.lambda_residual);
        // restart() keeps the transferred accelerations, projected onto Phi_q q_dd = gamma (hht_index3.hpp explains
        // why). The projection is a Cholesky + Schur solve: the constraint rows hold to round-off (bound 1e-12
        // relative, the solve's error is ~1e-14). The root node is never changed, so the transferred q_dd already
        // satisfies the clamp and the projection moves it only by round-off (bound 1e-10 relative).
        CHECK(r.acceleration_constraint_residual <= 1e-12 * std::max(1.0, r.acceleration_scale));
        CHECK(r.projection_change <= 1e-10 * std::max(1.0, r.acceleration_scale));
        // lambda is the new mesh's index-1 multiplier: the accelerations it implies meet the constraints. The
        // dense LDLT of M has a condition number up to ~1e10 (slope DOFs of 1/32 m elements), hence 1e-5 of the
        // force scale in m/s^2 per N (measured below 1e-7).
        CHECK(r.lambda_residual <= 1e-5 * std::max(1.0, r.force_scale));
        // the first step on the new mesh converges at once
        CHECK(r.first_step_done);
        CHECK(r.first_step_rejections == 0);
    }
    // No rejected steps over the whole run. (With restart_accelerations::index1 there were 9, all within three
    // steps of a restart: index-1 accelerations of 1e3-1e7 m/s^2 at the new node's stiff, damped modes.)
    CHECK(run.counters.rejected_steps == 0);
    // one symbolic analysis at the start and one per hook call that changed the mesh (measured 25 = 1 + 24)
    CHECK(run.counters.symbolic_analyses == 1 + run.changing_hook_calls);
}

TEST_CASE("check_every = 10: the policy marks only after every 10th step", "[adaptivity][driver][check_every]") {
    const run_result every10 = run_plain(10);
    REQUIRE(every10.final_time == end_time);
    REQUIRE(every10.hook_calls == 12000);
    // mark() ran exactly at driver steps 10, 20, ..., 12000
    REQUIRE(every10.marked_at.size() == every10.hook_calls / 10);
    bool all_tenth = true;
    for (std::size_t k = 0; k < every10.marked_at.size(); ++k)
        all_tenth = all_tenth && every10.marked_at[k] == 10 * (k + 1);
    CHECK(all_tenth);

    // Event times are multiples of 10 dt: t = k h with h = 3 s / 12000, so t / (10 dt) is an integer up to the
    // round-off of t (measured: integers to 1e-12); 1e-9 of 10 dt = 2.5e-12 s.
    REQUIRE(every10.events.size() >= 10);  // measured 24, the same sequence as every step, 0-3 ms later
    for (const auto& e : every10.events) {
        INFO("event at t = " << e.t << " s");
        const double units = e.t / (10 * time_step);
        CHECK(std::abs(units - std::round(units)) <= 1e-9);
    }

    // The same check fails for the run that marks after every step (measured first event at 0.37275 s =
    // 149.1 x 10 dt), and that run marks 12000 times.
    const run_result& every1 = plain_run();
    CHECK(every1.marked_at.size() == every1.hook_calls);
    CHECK(std::any_of(every1.events.begin(), every1.events.end(), [](const auto& e) {
        const double units = e.t / (10 * time_step);
        return std::abs(units - std::round(units)) > 0.05;
    }));
}

// ------------------------------------------------------------------------------------------------
// The policy decomposition, dwell, user policies
// ------------------------------------------------------------------------------------------------

namespace {

// The paper's AANCF rules written out in one function (sect. 7.2; THEORY.md section 4.4), as the library had
// them before they were split into an estimator, a marker and the shared rules, and computed independently
// of those: the bending angle from the end slopes of q, the divide and merge rules in one pass.
template <class MergeRule>
aancf::adaptation_marks paper_rules_written_out(const problem_type& problem, const Eigen::VectorXd& q,
                                                const aancf::bending_angle_parameters<double>& p, const MergeRule& rule,
                                                double t) {
    const auto& mesh = problem.mesh();
    const std::size_t n = mesh.element_count();
    std::vector<double> phi(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d a0 = q.segment<2>(4 * i + 2), a1 = q.segment<2>(4 * i + 6);
        phi[i] = std::atan2(a0(0) * a1(1) - a0(1) * a1(0), a0.dot(a1));
    }
    aancf::adaptation_marks marks;
    for (std::size_t i = 0; i < n; ++i)
        if (std::abs(phi[i]) > p.phi_max && mesh.element_length(i) / 2 >= p.min_length) marks.divide.push_back(i);
    const std::size_t room = p.max_elements > n ? p.max_elements - n : 0;
    if (marks.divide.size() > room) {
        std::stable_sort(marks.divide.begin(), marks.divide.end(),
                         [&](std::size_t a, std::size_t b) { return std::abs(phi[a]) > std::abs(phi[b]); });
        marks.divide.resize(room);
        std::sort(marks.divide.begin(), marks.divide.end());
    }
    const auto direction = [&](double angle) { return std::abs(angle) > p.straight_angle ? (angle > 0 ? 1 : -1) : 0; };
    std::vector<bool> dividing(n, false);
    for (std::size_t i : marks.divide) dividing[i] = true;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        if (dividing[i] || dividing[i + 1]) continue;
        if (direction(phi[i]) * direction(phi[i + 1]) < 0) continue;
        if (!(std::abs(phi[i] + phi[i + 1]) < p.phi_min)) continue;
        if (!(mesh.node_at(i + 2).s - mesh.node_at(i).s <= p.l_max * (1 + 1e-12))) continue;
        if (problem.node_carries_attachment(mesh.node_at(i + 1).id)) continue;
        const aancf::merge_candidate<double> candidate{
            t,
            i,
            mesh.node_at(i).id,
            mesh.node_at(i + 1).id,
            mesh.node_at(i + 2).id,
            mesh.node_at(i).s,
            mesh.node_at(i + 1).s,
            mesh.node_at(i + 2).s,
            aancf::predict_merge_jumps(mesh.element_length(i), mesh.element_length(i + 1),
                                       Eigen::Matrix<double, 12, 1>(q.segment<12>(4 * i))),
            std::abs(phi[i] + phi[i + 1])};
        if (!rule.allows(candidate)) continue;
        marks.merge.push_back(i);
        ++i;
    }
    return marks;
}

// A hook that marks with paper_rules_written_out after every step and executes the marks.
template <class MergeRule>
struct written_out_paper_hook {
    aancf::bending_angle_parameters<double> p;
    MergeRule rule;
    std::vector<aancf::adaptation_log_entry> events;
    template <class Simulation>
    bool operator()(Simulation& sim) {
        auto& state = sim.mutable_state();
        const auto marks = paper_rules_written_out(sim.problem(), state.q, p, rule, state.t);
        if (marks.empty()) return false;
        aancf::apply_marks(sim.problem(), state.q, state.q_dot, state.q_ddot, marks, [&](const auto& event) {
            const auto& c = event.change;
            events.push_back({state.t, c.action, c.element, c.x0, c.x1, c.x1 - c.x0, event.jumps.position_norm(),
                              event.jumps.slope_norm(), 0, 0, c.s_node});
        });
        return true;
    }
};

// The benchmark's run with any hook; the tip position after every step.
struct tip_history {
    std::vector<Eigen::Vector2d> tip;
    std::size_t final_elements = 0;
};
struct start_as_is {
    template <class Simulation>
    void operator()(Simulation&) const {}
};
template <class Hook, class Start = start_as_is>
tip_history run_with_hook(Hook& hook, double t_end = end_time, int elements = initial_elements, Start start = {}) {
    problem_type cable(aancf::line_mesh<double>(cable_length, elements),
                       aancf::cable_properties<double>::circular(youngs_modulus, density, diameter, damping), {},
                       Eigen::Vector2d(0, -9.81));
    const std::size_t tip_id = cable.mesh().node_at(cable.mesh().node_count() - 1).id;
    cable.add_constraint(aancf::clamped_node<double>(cable.mesh().node_at(0).id, {0, 0}, {1, 0}));
    stepper_type stepper;
    state_type initial;
    initial.q = cable.straight_configuration({0, 0}, {1, 0});
    initial.q_dot.setZero(initial.q.size());
    aancf::simulation sim(cable, stepper, initial);
    start(sim);
    tip_history out;
    sim.run_to(t_end, time_step, [&](auto& s) {
        const bool changed = hook(s);
        out.tip.push_back(s.state().q.template segment<2>(4 * *s.problem().mesh().index_of(tip_id)));
        return changed;
    });
    out.final_elements = sim.problem().mesh().element_count();
    return out;
}

// The elements of a run, rebuilt from its events: (x0, x1) -> (time made, made by a merge).
struct element_birth {
    double x0, x1, born;
    bool by_merge;
};
// Replays the events on the initial uniform mesh; calls check(event, left, right) before each merge with the
// two elements it joins, and check(event, element, element) before each divide.
template <class Check>
void replay_births(const std::vector<aancf::adaptation_log_entry>& events, Check&& check) {
    std::vector<element_birth> elements;
    for (int i = 0; i < initial_elements; ++i)
        elements.push_back(
            {cable_length * i / initial_elements, cable_length * (i + 1) / initial_elements, -1e300, false});
    const auto find = [&](double x0) {
        for (std::size_t k = 0; k < elements.size(); ++k)
            if (std::abs(elements[k].x0 - x0) <= 1e-12) return k;
        FAIL("no element starts at " << x0);
        return std::size_t(0);
    };
    for (const auto& e : events) {
        const std::size_t k = find(e.x0);
        if (e.action == aancf::mesh_action::divide) {
            check(e, elements[k], elements[k]);
            elements[k] = {e.x0, e.s_node, e.t, false};
            elements.insert(elements.begin() + static_cast<std::ptrdiff_t>(k + 1),
                            element_birth{e.s_node, e.x1, e.t, false});
        } else {
            check(e, elements[k], elements[k + 1]);
            elements[k] = {e.x0, e.x1, e.t, true};
            elements.erase(elements.begin() + static_cast<std::ptrdiff_t>(k + 1));
        }
    }
}

}  // namespace

TEST_CASE("the paper's AANCF composed from estimator, marker and rules equals its rules written out",
          "[adaptivity][driver][paper]") {
    // Two full 3 s runs of the benchmark, one with paper_adaptive_driver, one with the rules written out in
    // one function (above): the same changes at the same times, and the same trajectory. Both compute the
    // same floating-point operations in the same order, so the tip histories agree to the bit; 1e-12 m
    // allows for a compiler that contracts them differently.
    for (bool continuity : {false, true}) {
        INFO((continuity ? "continuity" : "plain") << " merge");
        const auto p = paper_parameters();
        tip_history library, written;
        std::vector<aancf::adaptation_log_entry> library_events, written_events;
        if (continuity) {
            auto driver = aancf::paper_adaptive_driver(p, aancf::continuity_merge<double>(1e-4, 1e-2));
            library = run_with_hook(driver);
            library_events = driver.events();
            written_out_paper_hook<aancf::continuity_merge<double>> hook{
                p, aancf::continuity_merge<double>(1e-4, 1e-2), {}};
            written = run_with_hook(hook);
            written_events = hook.events;
        } else {
            auto driver = aancf::paper_adaptive_driver(p, aancf::plain_merge{});
            library = run_with_hook(driver);
            library_events = driver.events();
            written_out_paper_hook<aancf::plain_merge> hook{p, aancf::plain_merge{}, {}};
            written = run_with_hook(hook);
            written_events = hook.events;
        }
        REQUIRE(library_events.size() >= 10);  // measured 24 (plain) and 19 (continuity) changes
        REQUIRE(library_events.size() == written_events.size());
        for (std::size_t k = 0; k < library_events.size(); ++k) {
            INFO("change " << k);
            CHECK(library_events[k].t == written_events[k].t);
            CHECK(library_events[k].action == written_events[k].action);
            CHECK(library_events[k].element == written_events[k].element);
            CHECK(library_events[k].x0 == written_events[k].x0);
            CHECK(library_events[k].x1 == written_events[k].x1);
        }
        REQUIRE(library.tip.size() == written.tip.size());
        double largest = 0;
        for (std::size_t k = 0; k < library.tip.size(); ++k)
            largest = std::max(largest, (library.tip[k] - written.tip[k]).norm());
        CHECK(largest <= 1e-12);
    }
}

TEST_CASE(
    "min_dwell holds in a real run: no element is merged within it of its making, none divided within "
    "it of the merge that made it",
    "[adaptivity][driver][dwell]") {
    // the recovery estimator with a 50 ms look-ahead and the tolerance marker: a run with many divides and
    // merges; with min_dwell = 0.1 s the dwell rule must hold at every change, and without it (0) it is
    // broken (the same policies then merge elements a few checks after making them)
    std::size_t broken_without = 0, merges_with = 0;
    for (double dwell : {0.1, 0.0}) {
        aancf::adaptation_rules rules;
        rules.min_dwell = dwell;
        rules.check_every_steps = 10;
        aancf::adaptive_driver driver(aancf::look_ahead(aancf::recovery_estimator(aancf::estimate_norm::slope), 0.05),
                                      aancf::tolerance_marker(1e-3, 2), aancf::plain_merge{}, rules);
        run_with_hook(driver);
        const auto& events = driver.events();
        REQUIRE(events.size() >= 20);
        std::size_t violations = 0, merges = 0;
        replay_births(events,
                      [&](const aancf::adaptation_log_entry& e, const element_birth& a, const element_birth& b) {
                          if (e.action == aancf::mesh_action::merge) {
                              ++merges;
                              if (e.t - a.born < 0.1 || e.t - b.born < 0.1) ++violations;
                          } else if (a.by_merge && e.t - a.born < 0.1) {
                              ++violations;
                          }
                      });
        if (dwell > 0) {
            CHECK(violations == 0);
            merges_with = merges;
        } else {
            broken_without = violations;
        }
    }
    CHECK(merges_with >= 5);     // the rule was exercised
    CHECK(broken_without >= 1);  // and it is what prevents the short-lived elements
}

namespace {
// A user's estimator, written here and nowhere in the library: h_e times the largest |curvature| of five
// samples along the element (a turning angle), and for a merged pair the sum of the two.
struct user_turning_estimator {
    template <class Problem>
    void indicators(const aancf::adaptation_context<Problem>& ctx, std::vector<double>& eta) {
        eta.assign(ctx.element_count(), 0.0);
        for (std::size_t i = 0; i < eta.size(); ++i) {
            const auto& element = ctx.problem.element(i);
            double largest = 0;
            for (int k = 0; k <= 4; ++k)
                largest = std::max(largest,
                                   std::abs(element.curvature(ctx.element_coordinates(i), element.length() * k / 4)));
            eta[i] = element.length() * largest;
        }
    }
    template <class Problem>
    double merged_indicator(const aancf::adaptation_context<Problem>&, std::size_t i,
                            const std::vector<double>& eta) const {
        return eta[i] + eta[i + 1];
    }
};
// A user's merge rule: never coarsen the first 0.6 m (the clamped root).
struct keep_root_fine {
    bool allows(const aancf::merge_candidate<double>& c) const { return c.s_left >= 0.6; }
};
static_assert(aancf::is_estimator_v<user_turning_estimator, problem_type>);
static_assert(aancf::estimator_predicts_merges_v<user_turning_estimator, problem_type>);
static_assert(aancf::is_merge_rule_v<keep_root_fine>);
}  // namespace

TEST_CASE("a user's estimator and merge rule plug into the driver without library code", "[adaptivity][driver][user]") {
    aancf::adaptation_rules rules;
    rules.check_every_steps = 10;
    aancf::adaptive_driver driver(user_turning_estimator{}, aancf::threshold_marker(0.3, 0.1), keep_root_fine{}, rules);
    run_with_hook(driver);
    const auto& events = driver.events();
    std::size_t root_divides = 0, merges = 0;
    for (const auto& e : events) {
        if (e.action == aancf::mesh_action::divide && e.x0 < 0.5) ++root_divides;
        if (e.action == aancf::mesh_action::merge) {
            ++merges;
            CHECK(e.x0 >= 0.6);  // the user's rule held at every merge
        }
    }
    // the estimator drove refinement where the cable bends most, and coarsening happened elsewhere
    CHECK(root_divides >= 3);
    CHECK(merges >= 1);
}

TEST_CASE("check_interval: the checks follow simulated time, not steps", "[adaptivity][driver][schedule]") {
    aancf::adaptation_rules rules;
    rules.check_interval = 0.01;  // every 40 steps of 2.5e-4 s
    rules.l_max = 0.9;
    recording_estimator estimator;
    auto checked_at = estimator.checked_at;
    aancf::adaptive_driver driver(estimator, aancf::threshold_marker(0.6, 0.25), aancf::plain_merge{}, rules);
    run_with_hook(driver, 1.0);
    // 100 checks in 1 s: at steps 40, 80, ... (the interval compared with a relative 1e-9 slack)
    REQUIRE(checked_at->size() == 100);
    for (std::size_t k = 0; k < checked_at->size(); ++k) CHECK((*checked_at)[k] == 40 * (k + 1));
}

TEST_CASE("the recommended configuration: TOL is an accuracy knob, and the mesh does not churn",
          "[adaptivity][driver][recommended]") {
    // The falling cable at TOL = 1e-2 and 1e-3 rad against a uniform 72-element run (whose own error, 2e-4 m,
    // is far below the errors compared): a tenfold smaller TOL gives a smaller tip error (measured
    // 0.041 m and 0.0035 m); the mesh changes at most 40 times per simulated second (measured 8 and 18).
    const auto keep_mesh = [](auto&) { return false; };
    const tip_history reference = run_with_hook(keep_mesh, end_time, 72);
    std::vector<double> errors;
    for (double tolerance : {1e-2, 1e-3}) {
        const aancf::recommended_adaptivity preset{tolerance, time_step};
        auto driver = preset.driver();
        const tip_history run = run_with_hook(driver, end_time, initial_elements, [&](auto& sim) {
            aancf::adapt_initial_mesh(driver, sim, preset.initial_passes);
        });
        REQUIRE(run.tip.size() == reference.tip.size());
        double worst = 0;
        for (std::size_t k = 0; k < run.tip.size(); ++k)
            worst = std::max(worst, (run.tip[k] - reference.tip[k]).norm());
        INFO("TOL " << tolerance << ": error " << worst << " m, " << driver.events().size() << " changes");
        errors.push_back(worst);
        CHECK(double(driver.events().size()) / end_time <= 40);
    }
    CHECK(errors[1] < errors[0] / 3);  // measured 12x; a knob that does nothing or the wrong way fails
}
