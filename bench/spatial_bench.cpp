// The spatial cable (docs/SPATIAL.md) against the planar one, measured side by side in one run, and the
// spatial benchmarks S1-S3 (docs/SPATIAL.md section 4) on the falling_cable model:
//   cost       - the element kernel the HHT iteration matrix is built from (forces and the symmetric tangent),
//                ns per element, planar and spatial batches interleaved, median over repeats; and the whole
//                stepper on the paper's benchmark (clamped, 36 elements, 0.5 s; the spatial run stays in the
//                plane), us per element-step, runs interleaved; each with the ratio spatial / planar.
//   scenarios  - S1 (the paper's cable), S2 (clamped, C = 0.1 s, v_z = 2 (s/L)^2 m/s), S3 (pinned, undamped,
//                v_z = s/L m/s) at 3 s on uniform meshes of 36 and 144 elements: the tip position; for S3 the
//                largest relative change of the angular momentum about the vertical axis through the pin and
//                the largest energy balance error |T + U + V + W_d - E_0| relative to the peak T + U.
//   damping    - S2 on 36 and 144 elements with the bending damping forms side by side in one run (docs/SPATIAL.md
//                section 5): global-rate, then objective with each curvature scale delta given (by default the
//                default delta and delta = 0, the unregularised form), each with the symmetric chain solver
//                (Newton with the tangent's symmetric part) and the non-symmetric one (chain6-lu: the whole
//                tangent), and global-rate with chain6-lu: wall time (and its ratio to the global-rate chain run),
//                steps, rejected steps, Newton iterations per step and the tip at t_end (3 s by default), or
//                where the step failed.
//
//     spatial_bench [cost | scenarios | all = default]
//     spatial_bench damping [t_end [delta [delta ...]]]      (t_end [s], delta [1/m])
#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "aancf/assembly/cable_problem.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/integrator/simulation.hpp"
#include "aancf/linear_solver/chain.hpp"
#include "falling_cable_model.hpp"

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point start) {
    return std::chrono::duration<double>(clock_type::now() - start).count();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// A batch of bent, moving elements of 0.5 m (the paper's 6-element mesh) in random orientations.
template <int Dim>
struct element_batch {
    using element = aancf::ancf_cable_element<double, aancf::green_lagrange_strain, aancf::geometric_curvature, Dim>;
    std::vector<typename element::element_vector> e, e_dot;
    explicit element_batch(int count) {
        std::mt19937 rng(42);
        std::uniform_real_distribution<double> u(-1, 1);
        for (int i = 0; i < count; ++i) {
            typename element::element_vector x, v;
            for (int k = 0; k < 4 * Dim; ++k) {
                const bool position = (k / Dim) % 2 == 0;
                x(k) = position ? u(rng) : 0.0;
                v(k) = u(rng);
            }
            typename element::space_vector t = element::space_vector::Zero();
            for (int d = 0; d < Dim; ++d) t(d) = u(rng);
            t.normalize();
            x.template segment<Dim>(2 * Dim) = x.template segment<Dim>(0) + 0.5 * t;
            x.template segment<Dim>(Dim) = t + 0.1 * element::space_vector::Random();
            x.template segment<Dim>(3 * Dim) = t + 0.1 * element::space_vector::Random();
            e.push_back(x);
            e_dot.push_back(v);
        }
    }
    // One pass over the batch; returns a checksum (so that the work is not optimised away) and the time [ns/element].
    double time(double& checksum) const {
        const element cable(0.5, aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1));
        typename element::element_vector Q;
        typename element::element_matrix A;
        const auto start = clock_type::now();
        for (std::size_t i = 0; i < e.size(); ++i) {
            cable.internal_forces_and_symmetric_tangent(e[i], e_dot[i], 0.3, 1e-8, Q, A);
            checksum += Q(0) + A(0, 2 * Dim);
        }
        return 1e9 * seconds_since(start) / static_cast<double>(e.size());
    }
};

template <int Dim>
double stepper_microseconds_per_element_step(int elements, double t_end) {
    using element = aancf::ancf_cable_element<double, aancf::green_lagrange_strain, aancf::geometric_curvature, Dim>;
    const falling_cable_model model;
    aancf_program::program_parameters p;
    p.mesh.elements = elements;
    auto cable = model.make_problem<element>(p);
    aancf::hht_options options;
    options.alpha = p.integrator.alpha;
    aancf::hht_index3<aancf::block_chain_solver<2 * Dim>> stepper(options);
    aancf::simulation sim(cable, stepper, model.initial_state(cable, p));
    const auto start = clock_type::now();
    sim.run_to(t_end, p.integrator.dt);
    return 1e6 * seconds_since(start) / (elements * t_end / p.integrator.dt);
}

void cost() {
    const element_batch<2> planar(20000);
    const element_batch<3> spatial(20000);
    double checksum = 0;
    std::vector<double> t2, t3;
    for (int repeat = 0; repeat < 15; ++repeat) {
        t2.push_back(planar.time(checksum));
        t3.push_back(spatial.time(checksum));
    }
    std::printf("element kernel (forces + symmetric tangent), median of 15 interleaved batches of 20000:\n");
    std::printf("  planar %.1f ns, spatial %.1f ns per element: ratio %.2f   (checksum %.3g)\n", median(t2), median(t3),
                median(t3) / median(t2), checksum);
    std::vector<double> s2, s3;
    for (int repeat = 0; repeat < 5; ++repeat) {
        s2.push_back(stepper_microseconds_per_element_step<2>(36, 0.5));
        s3.push_back(stepper_microseconds_per_element_step<3>(36, 0.5));
    }
    std::printf("stepper (paper's benchmark, 36 elements, 0.5 s, median of 5 interleaved runs):\n");
    std::printf("  planar %.3f us, spatial %.3f us per element-step: ratio %.2f\n", median(s2), median(s3),
                median(s3) / median(s2));
}

void scenario(const char* name, const char* support, const char* profile, double V, double damping, int elements) {
    falling_cable_model model;
    model.support = support;
    model.initial_velocity_profile = profile;
    model.initial_velocity = V;
    aancf_program::program_parameters p;
    p.cable.damping = damping;
    p.cable.dim = 3;  // the spatial cable (the model checks its options for it)
    p.mesh.elements = elements;
    model.validate(p);
    auto cable = model.make_problem<aancf::spatial_cable_element<>>(p);
    aancf::hht_options options;
    options.alpha = p.integrator.alpha;
    aancf::hht_index3<aancf::spatial_chain_solver> stepper(options);
    aancf::simulation sim(cable, stepper, model.initial_state(cable, p));
    const auto momentum = [&] {
        return sim.problem().angular_momentum(sim.state().q, sim.state().q_dot, Eigen::Vector3d::Zero())(1);
    };
    const double H0 = momentum(), E0 = sim.energies().total;
    double drift = 0, energy_error = 0, peak = 0;
    const auto start = clock_type::now();
    for (int k = 1; k <= 300; ++k) {
        sim.run_to(0.01 * k, p.integrator.dt);
        const auto e = sim.energies();
        if (H0 != 0) drift = std::max(drift, std::abs(momentum() - H0) / std::abs(H0));
        energy_error = std::max(energy_error, std::abs(e.total - E0));
        peak = std::max(peak, e.kinetic + e.strain);
    }
    const Eigen::Vector3d tip = sim.problem().tip_position(sim.state().q);
    std::printf("%s %4d elements: tip at 3 s (% .6f, % .6f, % .6f) m; energy balance error %.2e of the peak %.4g J",
                name, elements, tip(0), tip(1), tip(2), energy_error / peak, peak);
    if (H0 != 0) std::printf("; angular momentum about the vertical axis: H0 = %.6f kg m^2/s, drift %.2e", H0, drift);
    std::printf("  [%.1f s]\n", seconds_since(start));
}

// S2 with the given bending damping form and curvature scale delta [1/m] and the stepper's saddle-point Solver: the
// falling_cable model's cable and clamp (model.make_problem), with the properties changed.
template <class Solver = aancf::spatial_chain_solver>
void damping_run(const char* label, aancf::damping_form form, double delta, int elements, double t_end,
                 double global_rate_seconds, double* seconds_out) {
    falling_cable_model model;
    model.initial_velocity_profile = "quadratic";
    model.initial_velocity = 2.0;
    aancf_program::program_parameters p;
    p.cable.damping = 0.1;
    p.cable.dim = 3;  // the spatial cable (the model checks its options for it)
    p.mesh.elements = elements;
    model.validate(p);
    const auto& c = p.cable;
    using problem_type = aancf::cable_problem<aancf::spatial_cable_element<>>;
    problem_type cable(
        aancf::line_mesh<double>(c.length, elements),
        aancf_program::cable_properties_of(p).with_damping_form(form).with_objective_damping_scale(delta),
        aancf::quadrature_orders{c.axial_points, c.bending_points}, Eigen::Vector3d(0, -c.gravity, 0));
    cable.add_constraint(
        aancf::clamped_node<double, 3>(cable.mesh().node_at(0).id, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()));
    aancf::hht_options options;
    options.alpha = p.integrator.alpha;
    aancf::hht_index3<Solver> stepper(options);
    aancf::simulation sim(cable, stepper, model.initial_state(cable, p));
    std::string failure;
    const auto start = clock_type::now();
    try {
        sim.run_to(t_end, p.integrator.dt);
    } catch (const aancf::step_failure& error) {
        failure = error.what();
    }
    const double seconds = seconds_since(start);
    if (seconds_out) *seconds_out = seconds;
    const auto& n = sim.stepper().counters();
    std::printf("S2 %4d elements, %-28s %-9s %7.2f s", elements, label, Solver::name, seconds);
    if (global_rate_seconds > 0) std::printf(" (x%5.2f)", seconds / global_rate_seconds);
    std::printf("  %6zu steps, %4zu rejected, %.2f Newton iterations per step", n.steps, n.rejected_steps,
                n.steps ? static_cast<double>(n.newton_iterations) / static_cast<double>(n.steps) : 0.0);
    if (failure.empty()) {
        const Eigen::Vector3d tip = sim.problem().tip_position(sim.state().q);
        std::printf("; tip at %g s (% .6f, % .6f, % .6f) m\n", t_end, tip(0), tip(1), tip(2));
    } else {
        std::printf("; FAILED at t = %.6g s: %s\n", sim.state().t, failure.c_str());
    }
    std::fflush(stdout);
}

void damping_forms(double t_end, const std::vector<double>& deltas) {
    for (int elements : {36, 144}) {
        double reference = 0;
        damping_run("global-rate", aancf::damping_form::global_rate, 0.0, elements, t_end, 0, &reference);
        char label[64];
        for (double delta : deltas) {
            std::snprintf(label, sizeof label, "objective, delta = %g 1/m", delta);
            damping_run(label, aancf::damping_form::objective, delta, elements, t_end, reference, nullptr);
            // the non-symmetric chain solver: Newton with the objective form's whole tangent
            damping_run<aancf::spatial_chain_lu_solver>(label, aancf::damping_form::objective, delta, elements, t_end,
                                                        reference, nullptr);
        }
        damping_run<aancf::spatial_chain_lu_solver>("global-rate", aancf::damping_form::global_rate, 0.0, elements,
                                                    t_end, reference, nullptr);
    }
}

void scenarios() {
    for (int elements : {36, 144}) {
        scenario("S1", "clamped", "quadratic", 0.0, 0.1, elements);
        scenario("S2", "clamped", "quadratic", 2.0, 0.1, elements);
        scenario("S3", "pinned", "linear", 1.0, 0.0, elements);
    }
}

}  // namespace

int main(int argc, char** argv) {
    const std::string what = argc > 1 ? argv[1] : "all";
    if (what == "damping") {
        const double t_end = argc > 2 ? std::stod(argv[2]) : 3.0;
        std::vector<double> deltas;
        for (int k = 3; k < argc; ++k) deltas.push_back(std::stod(argv[k]));
        if (deltas.empty()) deltas = {aancf::cable_properties<double>::default_objective_damping_scale, 0.0};
        damping_forms(t_end, deltas);
        return 0;
    }
    if (what != "all" && what != "cost" && what != "scenarios") {
        std::fprintf(stderr, "spatial_bench: the argument must be cost, scenarios, damping or all, got %s\n",
                     what.c_str());
        return 2;
    }
    if (what != "scenarios") cost();
    if (what != "cost") scenarios();
    return 0;
}
