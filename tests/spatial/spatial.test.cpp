// Tests of the spatial (3D) ANCF cable (issue 9; THEORY.md section 7): the element (exact tangents against
// finite differences for every policy and both damping forms, rigid motions, objective against global-rate
// damping, exact mass and gravity, planar data giving the planar element's numbers), and the assembled
// problem and stepper (a 3D run that stays in a plane equals the 2D run). One translation unit for all 3D
// tests, to keep the build short.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <type_traits>

#include "aancf/element/ancf_cable.hpp"
#include "aancf/element/quadrature.hpp"

namespace {

using vec3 = Eigen::Vector3d;
using vec12 = Eigen::Matrix<double, 12, 1>;
using mat12 = Eigen::Matrix<double, 12, 12>;
using vec8 = Eigen::Matrix<double, 8, 1>;
using mat8 = Eigen::Matrix<double, 8, 8>;

template <class Axial, class Bending>
using element3 = aancf::ancf_cable_element<double, Axial, Bending, 3>;
template <class Axial, class Bending>
using element2 = aancf::ancf_cable_element<double, Axial, Bending, 2>;
using green_geometric = element3<aancf::green_lagrange_strain, aancf::geometric_curvature>;
using green_material = element3<aancf::green_lagrange_strain, aancf::material_curvature>;
using engineering_geometric = element3<aancf::engineering_strain, aancf::geometric_curvature>;
using engineering_material = element3<aancf::engineering_strain, aancf::material_curvature>;

template <class Element>
using planar_of = element2<typename Element::axial_strain, typename Element::curvature_measure>;

// A section with EA = EI/L^2 for L = 0.5 m (so that bending is not hidden behind the axial terms in max-norm
// comparisons), separate damping times (a time used for the wrong term shows).
aancf::cable_properties<double> balanced_section(aancf::damping_form form = aancf::damping_form::objective) {
    return aancf::cable_properties<double>::section(1e6, 1200, 1e-2, 1e-2 * 0.25)
        .with_damping(0.05, 0.2)
        .with_damping_form(form);
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }
double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return max_abs(a - b) / max_abs(b); }

// A bent, stretched element in general position (no coordinate zero, curvature out of every plane).
vec12 bent_element(double L) {
    vec12 e;
    e << 0.1, -0.2, 0.3,                        // r_a
        0.9, 0.25, -0.35,                       // r_x,a
        0.1 + 0.8 * L, -0.2 + 0.4 * L, 0.3 + 0.1 * L,  // r_b
        0.7, 0.55, 0.4;                         // r_x,b
    return e;
}

vec12 some_velocity() {
    vec12 v;
    v << 0.3, -0.1, 0.2, 0.5, -0.4, 0.35, -0.2, 0.6, -0.3, 0.1, 0.45, -0.25;
    return v;
}

// e_dot of the rigid motion r_dot = w x r + v0 (slopes: w x r_x).
vec12 rigid_velocity(const vec12& e, const vec3& w, const vec3& v0) {
    vec12 v;
    for (int k = 0; k < 4; ++k) v.segment<3>(3 * k) = w.cross(vec3(e.segment<3>(3 * k)));
    v.segment<3>(0) += v0;
    v.segment<3>(6) += v0;
    return v;
}

vec12 rotated(const vec12& e, const Eigen::Matrix3d& R, const vec3& shift = vec3::Zero()) {
    vec12 out;
    for (int k = 0; k < 4; ++k) out.segment<3>(3 * k) = R * e.segment<3>(3 * k);
    out.segment<3>(0) += shift;
    out.segment<3>(6) += shift;
    return out;
}

// The planar vector (x, y, r_x,x, r_x,y per node) embedded in space at z = 0 (and back).
vec12 embed(const vec8& e) {
    vec12 out = vec12::Zero();
    for (int k = 0; k < 4; ++k) out.segment<2>(3 * k) = e.segment<2>(2 * k);
    return out;
}
vec8 planar_part(const vec12& e) {
    vec8 out;
    for (int k = 0; k < 4; ++k) out.segment<2>(2 * k) = e.segment<2>(3 * k);
    return out;
}
mat8 planar_part(const mat12& m) {
    mat8 out;
    for (int k = 0; k < 4; ++k)
        for (int l = 0; l < 4; ++l) out.block<2, 2>(2 * k, 2 * l) = m.block<2, 2>(3 * k, 3 * l);
    return out;
}

const aancf::damping_form both_forms[] = {aancf::damping_form::objective, aancf::damping_form::global_rate};

// The turning-of-khat part of the objective bending damping's stiffness (docs/SPATIAL.md, section 2), written
// from the policy's public kappa and G = dkappa/d(r_x, r_xx) at the element's bending Gauss points:
//   K_turn = Int EI C B^T G^T [(khat . kdot)(I - P) + khat kdot^T (I - P)] G B / |kappa| dx,  B = d(r_x, r_xx)/de.
// Zero for the global-rate form.
template <class Element>
mat12 turning_term(const Element& element, const vec12& e, const vec12& e_dot) {
    mat12 K = mat12::Zero();
    const auto& p = element.properties();
    if (p.bending_damping_form != aancf::damping_form::objective) return K;
    const double L = element.length();
    const auto rule = aancf::gauss_legendre_unit<double>(element.orders().bending);
    for (std::size_t k = 0; k < rule.size(); ++k) {
        const auto s = aancf::hermite_shape(rule.points[k] * L, L);
        Eigen::Matrix<double, 6, 12> B = Eigen::Matrix<double, 6, 12>::Zero();
        for (int n = 0; n < 4; ++n) {
            B.block<3, 3>(0, 3 * n) = s.dx(n) * Eigen::Matrix3d::Identity();
            B.block<3, 3>(3, 3 * n) = s.dxx(n) * Eigen::Matrix3d::Identity();
        }
        const Eigen::Matrix<double, 6, 1> x = B * e, x_dot = B * e_dot;
        const vec3 a = x.head<3>(), b = x.tail<3>();
        const auto ev = Element::curvature_measure::template evaluate<double, false>(a, b);
        const vec3 kdot = ev.jacobian * x_dot;
        const double magnitude = ev.value.norm();
        const vec3 unit = ev.value / magnitude;
        const Eigen::Matrix3d normal = Eigen::Matrix3d::Identity() - unit * unit.transpose();
        const Eigen::Matrix3d turn = (unit.dot(kdot) * normal + unit * (normal * kdot).transpose()) / magnitude;
        K += rule.weights[k] * L * p.EI * p.damping_bending * B.transpose() * ev.jacobian.transpose() * turn *
             ev.jacobian * B;
    }
    return K;
}

}  // namespace

TEMPLATE_TEST_CASE("3D element: K and D match central finite differences of the forces, both damping forms",
                   "[spatial][element][tangent]", green_geometric, green_material, engineering_geometric,
                   engineering_material) {
    const double L = 0.5;
    for (const auto form : both_forms) {
        CAPTURE(aancf::to_string(form));
        const TestType element(L, balanced_section(form));
        const vec12 e = bent_element(L), e_dot = some_velocity();
        vec12 Q;
        mat12 K, D;
        element.internal_forces_and_tangents(e, e_dot, Q, K, D);
        // Central differences with step h = 1e-6 relative to O(1) coordinates: truncation O(h^2 |Q'''|) ~ 1e-12 and
        // cancellation O(eps |Q| / h) ~ 1e-10 of max |K|; 1e-7 leaves room for the larger third derivatives of the
        // 1/|r_x|^p and |kappa| terms and still fails for any wrong term (those are O(1) relative).
        const double h = 1e-6;
        mat12 K_fd, D_fd;
        for (int j = 0; j < 12; ++j) {
            vec12 plus = e, minus = e, Qp, Qm;
            plus(j) += h;
            minus(j) -= h;
            element.internal_forces(plus, e_dot, Qp);
            element.internal_forces(minus, e_dot, Qm);
            K_fd.col(j) = -(Qp - Qm) / (2 * h);
            vec12 vp = e_dot, vm = e_dot;
            vp(j) += h;
            vm(j) -= h;
            element.internal_forces(e, vp, Qp);
            element.internal_forces(e, vm, Qm);
            D_fd.col(j) = -(Qp - Qm) / (2 * h);
        }
        CHECK(relative_difference(K, K_fd) < 1e-7);
        CHECK(relative_difference(D, D_fd) < 1e-7);

        // the combined and the symmetric kernels give the same forces and c_D D + c_K K (its symmetric part)
        const double c_D = 0.7, c_K = 1.3;
        vec12 Q_combined, Q_symmetric;
        mat12 A, A_upper;
        double power_combined = 0, power_symmetric = 0;
        element.internal_forces_and_combined_tangent(e, e_dot, c_D, c_K, Q_combined, A, &power_combined);
        element.internal_forces_and_symmetric_tangent(e, e_dot, c_D, c_K, Q_symmetric, A_upper, &power_symmetric);
        const mat12 expected = c_D * D + c_K * K;
        // the same terms summed in another order: round-off of the largest entries
        CHECK(relative_difference(A, expected) < 1e-13);
        // the symmetric kernel: the symmetric part, without the turning-of-khat term of the objective form
        const mat12 frozen = expected - c_K * turning_term(element, e, e_dot);
        const mat12 symmetric = (frozen + frozen.transpose()) / 2;
        for (int c = 0; c < 12; ++c)
            for (int r = 0; r <= c; ++r) CHECK(std::abs(A_upper(r, c) - symmetric(r, c)) <= 1e-13 * max_abs(symmetric));
        if (form == aancf::damping_form::objective) CHECK(max_abs(turning_term(element, e, e_dot)) > 1e-6 * max_abs(K));
        CHECK(relative_difference(Q_combined, Q) < 1e-15);
        CHECK(relative_difference(Q_symmetric, Q) < 1e-15);
        // the damping power from the same pass equals -e_dot . Q_d (Q_d: Q minus the force at rest)
        vec12 Q_elastic;
        element.internal_forces(e, vec12::Zero(), Q_elastic);
        const double power = -e_dot.dot(Q - Q_elastic);
        CHECK(power > 0);
        CHECK(std::abs(power_combined - power) < 1e-12 * std::abs(power));
        CHECK(std::abs(element.damping_power(e, e_dot) - power) < 1e-12 * std::abs(power));
    }
}

TEMPLATE_TEST_CASE("3D element: the elastic force is -dU/de", "[spatial][element][energy]", green_geometric,
                   engineering_material) {
    const double L = 0.5;
    const TestType element(L, balanced_section());
    const vec12 e = bent_element(L);
    vec12 Q;
    element.internal_forces(e, vec12::Zero(), Q);
    const double h = 1e-6;
    vec12 gradient;
    for (int j = 0; j < 12; ++j) {
        vec12 plus = e, minus = e;
        plus(j) += h;
        minus(j) -= h;
        gradient(j) = (element.strain_energy(plus) - element.strain_energy(minus)) / (2 * h);
    }
    // central differences of U ~ 1e4 J at h = 1e-6: cancellation eps U / h ~ 2e-6 against |Q| ~ 1e5
    CHECK(relative_difference(-gradient, Q) < 1e-8);
}

TEMPLATE_TEST_CASE("3D element: rigid motions give no elastic force; only objective damping ignores a rigid rotation",
                   "[spatial][element][rigid]", green_geometric, green_material, engineering_geometric,
                   engineering_material) {
    const double L = 0.5;
    std::mt19937 random(7);
    std::uniform_real_distribution<double> uniform(-1, 1);
    for (int trial = 0; trial < 5; ++trial) {
        const vec3 axis = vec3(uniform(random), uniform(random), uniform(random)).normalized();
        const Eigen::Matrix3d R = Eigen::AngleAxisd(3 * uniform(random), axis).toRotationMatrix();
        const vec3 shift(uniform(random), uniform(random), uniform(random));
        // a straight, unstretched element in any orientation has no strain and no elastic force
        vec12 straight;
        const vec3 t = R * vec3(1, 0, 0);
        straight << shift, t, shift + L * t, t;
        const TestType element(L, balanced_section());
        vec12 Q;
        element.internal_forces(straight, vec12::Zero(), Q);
        // the forces are O(EA) = 1e4 N per unit strain; round-off of the unit slope gives ~1e-16 strain
        CHECK(max_abs(Q) < 1e-9);
        CHECK(element.strain_energy(straight) < 1e-20);

        // a bent element rotated rigidly: the same energy, the forces rotated with it
        const vec12 e = bent_element(L), e_rotated = rotated(e, R, shift);
        vec12 Q0, Q1;
        element.internal_forces(e, vec12::Zero(), Q0);
        element.internal_forces(e_rotated, vec12::Zero(), Q1);
        CHECK(std::abs(element.strain_energy(e_rotated) - element.strain_energy(e)) < 1e-12 * element.strain_energy(e));
        CHECK(relative_difference(Q1, rotated(Q0, R)) < 1e-12);

        // a rigid velocity (rotation about an arbitrary axis through an arbitrary point, and a translation)
        const vec3 w = 2.5 * vec3(uniform(random), uniform(random), uniform(random));
        const vec12 rigid = rigid_velocity(e_rotated, w, vec3(uniform(random), uniform(random), uniform(random)));
        for (const auto form : both_forms) {
            const TestType damped(L, balanced_section(form));
            vec12 Q_moving, Q_rest;
            damped.internal_forces(e_rotated, rigid, Q_moving);
            damped.internal_forces(e_rotated, vec12::Zero(), Q_rest);
            const double damping_force = max_abs(Q_moving - Q_rest), elastic_force = max_abs(Q_rest);
            if (form == aancf::damping_form::objective) {
                // zero to round-off of the rates (the axial rate a . (w x a) and khat . (w x kappa) vanish)
                CHECK(damping_force < 1e-12 * elastic_force);
                CHECK(damped.damping_power(e_rotated, rigid) < 1e-12 * elastic_force);
            } else {
                // the global rate of kappa is w x kappa: its damping force is C |w| EI |kappa| / L ~ 0.01 of the
                // elastic force here; it must show
                CHECK(damping_force > 1e-4 * elastic_force);
                CHECK(damped.damping_power(e_rotated, rigid) > 0);
            }
        }
    }
}

TEMPLATE_TEST_CASE("3D element: mass matrix and gravity are the integrals of rho A S^T S and rho A S^T g",
                   "[spatial][element][mass]", green_geometric, engineering_material) {
    const double L = 0.37;
    const TestType element(L, balanced_section());
    const double rhoA = balanced_section().rhoA;
    // 4 Gauss points integrate the degree-6 product S^T S exactly
    const auto rule = aancf::gauss_legendre_unit<double>(4);
    mat12 M = mat12::Zero();
    vec12 Qg = vec12::Zero();
    const vec3 g(0.3, -9.81, 1.2);
    for (std::size_t k = 0; k < rule.size(); ++k) {
        const auto s = aancf::hermite_shape(rule.points[k] * L, L);
        Eigen::Matrix<double, 3, 12> S = Eigen::Matrix<double, 3, 12>::Zero();
        for (int n = 0; n < 4; ++n) S.block<3, 3>(0, 3 * n) = s.value(n) * Eigen::Matrix3d::Identity();
        M += rule.weights[k] * L * rhoA * S.transpose() * S;
        Qg += rule.weights[k] * L * rhoA * S.transpose() * g;
    }
    CHECK(relative_difference(element.mass_matrix(), M) < 1e-14);  // round-off of a sum of 4 terms
    CHECK(relative_difference(element.gravity_force(g), Qg) < 1e-14);
    const vec12 v = some_velocity();
    CHECK(std::abs(element.kinetic_energy(v) - v.dot(M * v) / 2) < 1e-14 * v.dot(M * v));
}

TEMPLATE_TEST_CASE("3D element: planar data give the planar element's forces, tangents and energies",
                   "[spatial][element][planar]", green_geometric, green_material, engineering_geometric,
                   engineering_material) {
    const double L = 0.5;
    vec8 e2, v2;
    e2 << 0.1, -0.2, 0.9, 0.25, 0.5, 0.05, 0.7, -0.55;
    v2 << 0.3, -0.1, 0.5, -0.4, -0.2, 0.6, 0.1, 0.45;
    for (const auto form : both_forms) {
        CAPTURE(aancf::to_string(form));
        const TestType spatial(L, balanced_section(form));
        const planar_of<TestType> planar(L, balanced_section(form));
        vec12 Q3;
        mat12 K3, D3;
        vec8 Q2;
        mat8 K2, D2;
        spatial.internal_forces_and_tangents(embed(e2), embed(v2), Q3, K3, D3);
        planar.internal_forces_and_tangents(e2, v2, Q2, K2, D2);
        // the same terms, in 3-vectors with zero z parts: equal to round-off; the out-of-plane forces are zero
        CHECK(relative_difference(planar_part(Q3), Q2) < 1e-14);
        CHECK(relative_difference(planar_part(K3), K2) < 1e-13);
        CHECK(relative_difference(planar_part(D3), D2) < 1e-13);
        for (int k = 0; k < 4; ++k) CHECK(Q3(3 * k + 2) == 0);
        CHECK(std::abs(spatial.strain_energy(embed(e2)) - planar.strain_energy(e2)) < 1e-14 * planar.strain_energy(e2));
        CHECK(std::abs(spatial.damping_power(embed(e2), embed(v2)) - planar.damping_power(e2, v2)) <
              1e-14 * planar.damping_power(e2, v2));
        // the bending angle: the planar signed angle is the z component of the spatial bending vector, exactly
        CHECK(spatial.bending_vector(embed(e2))(2) == planar.bending_angle(e2));
        CHECK(spatial.bending_angle(embed(e2)) == std::abs(planar.bending_angle(e2)));
    }
}

TEST_CASE("3D element: the bending angle is the angle between the end tangents", "[spatial][element][angle]") {
    const double L = 0.5;
    const green_geometric element(L, balanced_section());
    const vec12 e = bent_element(L);
    const vec3 a0 = e.segment<3>(3), a1 = e.segment<3>(9);
    const double angle = std::acos(a0.normalized().dot(a1.normalized()));
    CHECK(std::abs(element.bending_angle(e) - angle) < 1e-14);
    const vec3 vector = element.bending_vector(e);
    CHECK(std::abs(vector.norm() - angle) < 1e-14);
    CHECK(std::abs(vector.normalized().dot(a0.cross(a1).normalized()) - 1) < 1e-14);
}

// ------------------------------------------------------------------------------------------------------------
// The assembled spatial problem and the stepper: the paper's benchmark in space, moving in its plane.

#include "aancf/adaptivity/adaptive_driver.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/integrator/simulation.hpp"
#include "aancf/linear_solver/chain.hpp"

namespace {

// The paper's benchmark (THEORY.md section 5): L = 3 m, d = 1 cm, E = 2e9 Pa, rho = 7800 kg/m^3, C = 0.1 s,
// clamped at x = 0, released horizontal under gravity along -y.
struct benchmark_sample {
    double t;
    std::size_t elements;
    Eigen::Vector3d tip;  // z = 0 in the plane
    aancf::energy_sample energy;
};
struct benchmark_run {
    std::vector<benchmark_sample> samples;
    std::vector<aancf::adaptation_log_entry> events;
    double largest_z = 0;  // max |z| and |r_x,z| over all nodes and samples (3D only)
};

template <int Dim>
benchmark_run run_paper_benchmark(bool adaptive, aancf::damping_form form, int elements, double t_end) {
    using element = aancf::ancf_cable_element<double, aancf::green_lagrange_strain, aancf::geometric_curvature, Dim>;
    using problem_type = aancf::cable_problem<element>;
    using vector_d = typename problem_type::space_vector;
    problem_type cable(aancf::line_mesh<double>(3.0, elements),
                       aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1).with_damping_form(form));
    vector_d gravity = vector_d::Zero(), origin = vector_d::Zero(), along = vector_d::Zero();
    gravity(1) = -9.81;
    along(0) = 1;
    cable.set_gravity(gravity);
    cable.add_constraint(aancf::clamped_node<double, Dim>(cable.start_node_id(), origin, along));
    aancf::hht_options options;
    options.alpha = -0.1;
    aancf::hht_index3<aancf::block_chain_solver<2 * Dim>> stepper(options);
    aancf::dynamic_state<double> initial;
    initial.q = cable.straight_configuration(origin, along);
    initial.q_dot.setZero(initial.q.size());
    aancf::simulation sim(cable, stepper, initial);
    auto driver = aancf::paper_adaptive_driver(aancf::bending_angle_parameters<double>{}, aancf::plain_merge{});
    benchmark_run run;
    const double dt = 2.5e-4, every = 0.05;
    for (int k = 1; k * every <= t_end + 1e-12; ++k) {
        if (adaptive)
            sim.run_to(k * every, dt, driver);
        else
            sim.run_to(k * every, dt);
        const auto& q = sim.state().q;
        benchmark_sample sample{sim.state().t, sim.problem().mesh().element_count(), Eigen::Vector3d::Zero(),
                                sim.energies()};
        sample.tip.template head<Dim>() = sim.problem().tip_position(q);
        run.samples.push_back(sample);
        if constexpr (Dim == 3)
            for (Eigen::Index j = 0; j < q.size() / 6; ++j)
                run.largest_z = std::max({run.largest_z, std::abs(q(6 * j + 2)), std::abs(q(6 * j + 5))});
    }
    run.events = driver.events();
    return run;
}

void check_planar_run_equals(const benchmark_run& spatial, const benchmark_run& planar) {
    REQUIRE(spatial.samples.size() == planar.samples.size());
    // The motion stays in its plane exactly: the out-of-plane forces are exact zeros (z = 0, r_x,z = 0 give
    // zero out-of-plane curvature components and forces), and so are the solver's out-of-plane increments.
    CHECK(spatial.largest_z == 0);
    double position = 0, energy = 0;
    for (std::size_t k = 0; k < planar.samples.size(); ++k) {
        const auto &a = spatial.samples[k], &b = planar.samples[k];
        CHECK(a.elements == b.elements);
        position = std::max(position, (a.tip - b.tip).norm());
        energy = std::max({energy, std::abs(a.energy.kinetic - b.energy.kinetic),
                           std::abs(a.energy.strain - b.energy.strain), std::abs(a.energy.total - b.energy.total)});
    }
    // Round-off: the 6 x 6 and the 4 x 4 chain solvers and the 3-vector kernels sum the same terms in another
    // order (relative 1e-16 per operation); Newton stops at its increment tolerance (3e-12 relative, see
    // hht_options) at an iteration that the round-off may move by one, so the runs may differ by that much per
    // step, accumulated over 12000 steps of a motion that does not amplify perturbations: 1e-8 m on a 3 m
    // cable and 1e-7 J on energies of ~60 J. A wrong term anywhere (a mass, a force, a constraint row) is
    // orders of magnitude larger.
    CHECK(position < 1e-8);
    CHECK(energy < 1e-7);
    REQUIRE(spatial.events.size() == planar.events.size());
    for (std::size_t k = 0; k < planar.events.size(); ++k) {
        CHECK(spatial.events[k].t == planar.events[k].t);
        CHECK(spatial.events[k].action == planar.events[k].action);
        CHECK(spatial.events[k].element == planar.events[k].element);
    }
    WARN("largest tip difference " << position << " m, energy difference " << energy << " J over "
                                   << planar.samples.size() << " samples, " << planar.events.size() << " mesh events");
}

}  // namespace

TEST_CASE("A 3D run in a plane equals the 2D run: the paper's benchmark, uniform mesh, both damping forms",
          "[spatial][problem][planar]") {
    for (const auto form : both_forms) {
        CAPTURE(aancf::to_string(form));
        check_planar_run_equals(run_paper_benchmark<3>(false, form, 12, 3.0), run_paper_benchmark<2>(false, form, 12, 3.0));
    }
}

TEST_CASE("A 3D run in a plane equals the 2D run: the paper's adaptive benchmark (bending-angle estimator)",
          "[spatial][problem][planar][adaptive]") {
    const auto planar = run_paper_benchmark<2>(true, aancf::damping_form::objective, 6, 3.0);
    REQUIRE(planar.events.size() > 10);  // the paper's mesh history: divides and merges
    check_planar_run_equals(run_paper_benchmark<3>(true, aancf::damping_form::objective, 6, 3.0), planar);
}

// ------------------------------------------------------------------------------------------------------------
// The spatial benchmarks of issue 9 on the falling_cable model (examples/falling_cable/falling_cable_model.hpp).

#include "falling_cable_model.hpp"

namespace {

struct spatial_sample {
    double t;
    Eigen::Vector3d tip;
    aancf::energy_sample energy;
    Eigen::Vector3d angular_momentum;  // about the root (the pin)
};

// The model with the options of S1 (V = 0), S2 or S3 on a uniform mesh; samples every `every` seconds.
std::vector<spatial_sample> run_spatial_benchmark(const falling_cable_model& model, double damping, int elements,
                                                  double t_end, double every) {
    aancf_program::program_parameters p;
    p.cable.damping = damping;
    p.mesh.elements = elements;
    model.validate(p);
    using element = aancf::spatial_cable_element<>;
    auto cable = model.make_problem<element>(p);
    aancf::hht_options options;
    options.alpha = p.integrator.alpha;  // the program's default, -0.1
    aancf::hht_index3<aancf::spatial_chain_solver> stepper(options);
    aancf::simulation sim(cable, stepper, model.initial_state(cable, p));
    std::vector<spatial_sample> samples;
    const auto sample = [&] {
        const auto& s = sim.state();
        samples.push_back({s.t, sim.problem().tip_position(s.q), sim.energies(),
                           sim.problem().angular_momentum(s.q, s.q_dot, Eigen::Vector3d::Zero())});
    };
    sample();
    for (int k = 1; k * every <= t_end + 1e-12; ++k) {
        sim.run_to(k * every, p.integrator.dt);
        sample();
    }
    return samples;
}

falling_cable_model spatial_model(const char* support, const char* profile, double V) {
    falling_cable_model model;
    model.support = support;
    model.initial_velocity_profile = profile;
    model.initial_velocity = V;
    return model;
}

}  // namespace

TEST_CASE("S3 (pinned, undamped, v_z = V s/L): angular momentum about the vertical axis and energy are conserved",
          "[spatial][benchmark][S3]") {
    const auto run = run_spatial_benchmark(spatial_model("pinned", "linear", 1.0), 0.0, 12, 1.0, 0.01);
    const double L = 3, rhoA = 7800 * 3.14159265358979 * 0.01 * 0.01 / 4, V = 1;
    // The initial velocity is a rigid rotation about the vertical axis through the pin, w = -V/L e_y:
    // H_y = -rho A V L^2 / 3, exact for the cubic elements (v is linear in s).
    const double H0 = run.front().angular_momentum(1);
    CHECK(std::abs(H0 - (-rhoA * V * L * L / 3)) < 1e-13 * std::abs(H0));
    // Gravity (along -y) and the pin force (through the pin) exert no moment about the vertical axis through the
    // pin, and the internal forces none at all (they are rotation-invariant), so H_y is constant. HHT-alpha on
    // an index-3 system keeps it to the Newton tolerance per step (relative 3e-12 of the increments), far below
    // the 1e-6 relative over the run.
    double drift = 0, energy_error = 0, peak = 0, out_of_plane = 0;
    for (const auto& s : run) {
        drift = std::max(drift, std::abs(s.angular_momentum(1) - H0) / std::abs(H0));
        energy_error = std::max(energy_error, std::abs(s.energy.total - run.front().energy.total));
        peak = std::max(peak, s.energy.kinetic + s.energy.strain);
        out_of_plane = std::max(out_of_plane, std::abs(s.tip(2)));
    }
    // The run leaves the plane: the spin carries the tip out of the x-y plane.
    CHECK(out_of_plane > 0.1);
    CHECK(drift < 1e-6);
    // Undamped: T + U + V changes only by HHT's numerical dissipation (alpha = -0.1 damps the axial and the high
    // bending modes): the 2D standard of the programs' health monitor is 0.25 of the peak kinetic + strain
    // energy; the measured figure is far below that (reported by WARN), 1 % is the bound.
    CHECK(energy_error < 1e-2 * peak);
    WARN("S3, 12 elements, 1 s: angular momentum drift " << drift << " relative, energy balance error "
                                                         << energy_error / peak << " of the peak " << peak << " J");
}

TEST_CASE("S1 (the paper's cable at rest) stays in its plane; S2 (clamped, damped, v_z = V (s/L)^2) leaves it",
          "[spatial][benchmark][S2]") {
    const auto s1 = run_spatial_benchmark(spatial_model("clamped", "quadratic", 0.0), 0.1, 6, 0.5, 0.05);
    for (const auto& s : s1) CHECK(s.tip(2) == 0);
    const auto s2 = run_spatial_benchmark(spatial_model("clamped", "quadratic", 2.0), 0.1, 6, 0.5, 0.05);
    double out_of_plane = 0;
    for (const auto& s : s2) out_of_plane = std::max(out_of_plane, std::abs(s.tip(2)));
    CHECK(out_of_plane > 0.1);
    // damped: T + U + V + W_d stays constant to HHT's numerical dissipation (under 1 % of the peak energy, as S3)
    double energy_error = 0, peak = 0;
    for (const auto& s : s2) {
        energy_error = std::max(energy_error, std::abs(s.energy.total - s2.front().energy.total));
        peak = std::max(peak, s.energy.kinetic + s.energy.strain);
    }
    CHECK(energy_error < 1e-2 * peak);
    CHECK(s2.back().energy.dissipated > 0);
}

// ------------------------------------------------------------------------------------------------------------
// Static and modal analyses in space.

#include "aancf/analysis/modal.hpp"
#include "aancf/analysis/static_solver.hpp"

TEST_CASE("3D static cantilever under an out-of-plane tip force equals the planar one rotated",
          "[spatial][analysis][static]") {
    // The elastica of tests/analysis: L = 1 m, EI = 1 N m^2, EA = 1e4 N, P L^2 / EI = 3 (tip angle ~70 degrees),
    // the extensible-elastica element (engineering strain, material curvature), 8 elements, clamped along +x.
    using element2 = aancf::ancf_cable_element<double, aancf::engineering_strain, aancf::material_curvature>;
    using element3 = aancf::ancf_cable_element<double, aancf::engineering_strain, aancf::material_curvature, 3>;
    const auto section = aancf::cable_properties<double>::resultants(1e4, 1, 1);
    const double P = 3;
    aancf::cable_problem<element2> planar(aancf::line_mesh<double>(1.0, 8), section);
    planar.add_constraint(aancf::clamped_node<double>(planar.start_node_id(), {0, 0}, {1, 0}));
    planar.add_point_force(aancf::dead_force<double>(planar.end_node_id(), {0, -P}));
    aancf::static_solver<> planar_solver;
    const auto planar_result = planar_solver.solve(planar, planar.straight_configuration({0, 0}, {1, 0}));
    REQUIRE(planar_result.load_factor == 1.0);
    const Eigen::Vector2d tip2 = planar.tip_position(planar_result.q);
    REQUIRE(tip2(1) < -0.3);  // a large deflection
    // the force in the y-z plane at an angle a from -y: the planar solution rotated about x by a
    for (const double a : {3.14159265358979323846 / 2, 0.7}) {
        aancf::cable_problem<element3> spatial(aancf::line_mesh<double>(1.0, 8), section);
        spatial.add_constraint(aancf::clamped_node<double, 3>(spatial.start_node_id(), {0, 0, 0}, {1, 0, 0}));
        spatial.add_point_force(
            aancf::dead_force<double, 3>(spatial.end_node_id(), {0, -P * std::cos(a), -P * std::sin(a)}));
        aancf::static_solver<> solver;  // a solver keeps the pattern of its problem's topology: one per problem
        const auto result = solver.solve(spatial, spatial.straight_configuration({0, 0, 0}, {1, 0, 0}));
        REQUIRE(result.load_factor == 1.0);
        const Eigen::Vector3d tip = spatial.tip_position(result.q);
        const Eigen::Vector3d expected(tip2(0), tip2(1) * std::cos(a), tip2(1) * std::sin(a));
        // both solves stop at the static solver's residual tolerance; the tip is then exact to ~1e-12 m (the
        // same iterations up to the rotation; 1e-10 m leaves room for the different summation order)
        CHECK((tip - expected).norm() < 1e-10);
        for (std::size_t j = 0; j < spatial.mesh().node_count(); ++j) {
            const Eigen::Vector3d r = result.q.segment<3>(6 * static_cast<Eigen::Index>(j));
            const Eigen::Vector2d r2 = planar_result.q.segment<2>(4 * static_cast<Eigen::Index>(j));
            CHECK((r - Eigen::Vector3d(r2(0), r2(1) * std::cos(a), r2(1) * std::sin(a))).norm() < 1e-10);
        }
    }
}

TEST_CASE("3D free-free frequencies: every bending frequency twice, equal to the planar ones",
          "[spatial][analysis][modal]") {
    const auto steel = aancf::cable_properties<double>::circular(2e9, 7800, 0.01);
    const aancf::cable_problem<> planar(aancf::line_mesh<double>(1.0, 8), steel);
    const aancf::cable_problem<aancf::spatial_cable_element<>> spatial(aancf::line_mesh<double>(1.0, 8), steel);
    const auto modes2 = aancf::modal_analysis(planar, planar.straight_configuration({0, 0}, {1, 0}), {3});
    const auto modes3 = aancf::modal_analysis(spatial, spatial.straight_configuration({0, 0, 0}, {1, 0, 0}), {6});
    // rigid-body modes: 2 translations and 1 rotation in the plane; 3 translations and 2 rotations in space (the
    // rotation about the cable's own axis is no motion of a cable without torsion)
    CHECK(modes2.rigid_body_modes == 3);
    CHECK(modes3.rigid_body_modes == 5);
    REQUIRE(modes2.frequencies.size() == 3);
    REQUIRE(modes3.frequencies.size() == 6);
    // The bending stiffness is isotropic and the straight cable's in-plane and out-of-plane problems are the planar
    // one (tested element by element above), so the eigenvalues agree to the dense eigensolver's round-off
    // (relative 1e-12 of the largest eigenvalue scale, ~1e-9 of these low frequencies).
    for (int k = 0; k < 3; ++k) {
        CAPTURE(k);
        CHECK(modes3.frequencies[2 * k] == Approx(modes2.frequencies[k]).epsilon(1e-9));
        CHECK(modes3.frequencies[2 * k + 1] == Approx(modes2.frequencies[k]).epsilon(1e-9));
    }
}
