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
        const mat12 symmetric = (expected + expected.transpose()) / 2;
        for (int c = 0; c < 12; ++c)
            for (int r = 0; r <= c; ++r) CHECK(std::abs(A_upper(r, c) - symmetric(r, c)) <= 1e-13 * max_abs(symmetric));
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
