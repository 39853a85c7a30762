// Tests of the spatial (3D) ANCF cable (THEORY.md section 7): the element (exact tangents against
// finite differences for every policy and both damping forms, rigid motions, objective against global-rate
// damping, exact mass and gravity, planar data giving the planar element's numbers), and the assembled
// problem and stepper (a 3D run that stays in a plane equals the 2D run). One translation unit for all 3D
// tests, to keep the build short.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>
#include <type_traits>
#include <vector>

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
// comparisons), separate damping times (a time used for the wrong term shows); the objective damping's curvature
// scale delta [1/m] (docs/SPATIAL.md section 6) the default unless given.
constexpr double default_delta = aancf::cable_properties<double>::default_objective_damping_scale;
aancf::cable_properties<double> balanced_section(aancf::damping_form form = aancf::damping_form::objective,
                                                 double delta = default_delta) {
    return aancf::cable_properties<double>::section(1e6, 1200, 1e-2, 1e-2 * 0.25)
        .with_damping(0.05, 0.2)
        .with_damping_form(form)
        .with_objective_damping_scale(delta);
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }
double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return max_abs(a - b) / max_abs(b); }

// A bent, stretched element in general position (no coordinate zero, curvature out of every plane).
vec12 bent_element(double L) {
    vec12 e;
    e << 0.1, -0.2, 0.3,                               // r_a
        0.9, 0.25, -0.35,                              // r_x,a
        0.1 + 0.8 * L, -0.2 + 0.4 * L, 0.3 + 0.1 * L,  // r_b
        0.7, 0.55, 0.4;                                // r_x,b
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

// The element's bending Gauss points as the policy sees them: kappa, G = dkappa/d(r_x, r_xx), kappa_dot = G x_dot,
// B = d(r_x, r_xx)/de and the weight w L, from the policy's public evaluate().
struct bending_point {
    vec3 kappa, kappa_dot;
    Eigen::Matrix<double, 3, 6> G;
    Eigen::Matrix<double, 6, 12> B;
    double weight;
};
template <class Element>
std::vector<bending_point> bending_points(const Element& element, const vec12& e, const vec12& e_dot) {
    std::vector<bending_point> out;
    const double L = element.length();
    const auto rule = aancf::gauss_legendre_unit<double>(element.orders().bending);
    for (std::size_t k = 0; k < rule.size(); ++k) {
        const auto s = aancf::hermite_shape(rule.points[k] * L, L);
        bending_point p;
        p.B.setZero();
        for (int n = 0; n < 4; ++n) {
            p.B.block<3, 3>(0, 3 * n) = s.dx(n) * Eigen::Matrix3d::Identity();
            p.B.block<3, 3>(3, 3 * n) = s.dxx(n) * Eigen::Matrix3d::Identity();
        }
        const Eigen::Matrix<double, 6, 1> x = p.B * e, x_dot = p.B * e_dot;
        const auto ev =
            Element::curvature_measure::template evaluate<double, false>(vec3(x.head<3>()), vec3(x.tail<3>()));
        p.kappa = ev.value;
        p.G = ev.jacobian;
        p.kappa_dot = p.G * x_dot;
        p.weight = rule.weights[k] * L;
        out.push_back(p);
    }
    return out;
}

// The turning part of the objective bending damping's stiffness (docs/SPATIAL.md, section 2): with
// u = P_delta kdot, P_delta = (kappa kappa^T + delta^2 I)/s, s = |kappa|^2 + delta^2, its derivative in kappa
//   T = d(P_delta kdot)/dkappa = [(kappa . kdot) I + kappa kdot^T - 2 u kappa^T] / s,
//   K_turn = Int EI C B^T G^T T G B dx.
// Zero for the global-rate form.
template <class Element>
mat12 turning_term(const Element& element, const vec12& e, const vec12& e_dot) {
    mat12 K = mat12::Zero();
    const auto& p = element.properties();
    if (p.bending_damping_form != aancf::damping_form::objective) return K;
    const double delta = p.objective_damping_scale;
    for (const auto& b : bending_points(element, e, e_dot)) {
        const double s = b.kappa.squaredNorm() + delta * delta;
        const Eigen::Matrix3d P = (b.kappa * b.kappa.transpose() + delta * delta * Eigen::Matrix3d::Identity()) / s;
        const vec3 u = P * b.kappa_dot;
        const Eigen::Matrix3d turn = (b.kappa.dot(b.kappa_dot) * Eigen::Matrix3d::Identity() +
                                      b.kappa * b.kappa_dot.transpose() - 2 * u * b.kappa.transpose()) /
                                     s;
        K += b.weight * p.EI * p.damping_bending * b.B.transpose() * b.G.transpose() * turn * b.G * b.B;
    }
    return K;
}

// K and D by central differences of the forces (step h).
template <class Element>
void finite_difference_tangents(const Element& element, const vec12& e, const vec12& e_dot, double h, mat12& K_fd,
                                mat12& D_fd) {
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
        mat12 K_fd, D_fd;
        finite_difference_tangents(element, e, e_dot, 1e-6, K_fd, D_fd);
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
        // the symmetric kernel: the symmetric part, with the turning term of the objective form (bounded by
        // |kappa_dot|/delta: docs/SPATIAL.md section 6), which is > 1e-6 of K here: leaving it out would show
        const mat12 symmetric = (expected + expected.transpose()) / 2;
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

TEMPLATE_TEST_CASE("3D element: rigid motions give no elastic force, only objective damping ignores a rigid rotation",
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
            // the unregularised objective form (delta = 0): exactly objective (the regularised one is tested below)
            const TestType damped(L, balanced_section(form, 0.0));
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

namespace {
// A nearly straight element in general position: straight along t, unstretched, its end slope turned by
// `turn` [rad] towards n (perpendicular to t), so that |kappa| L ~ turn.
vec12 nearly_straight_element(double L, double turn) {
    const vec3 t = vec3(0.8, 0.4, 0.1).normalized();
    const vec3 n = t.cross(vec3(0.2, -0.5, 0.9)).normalized();
    const vec3 r0(0.1, -0.2, 0.3);
    vec12 e;
    e << r0, t, r0 + L * t, t + turn * n;
    return e;
}

// The damping force of the element at (e, e_dot), -D e_dot: the Kelvin-Voigt force is linear in e_dot (P_delta
// depends on kappa only), so this is Q(e, e_dot) - Q(e, 0) without the cancellation against the elastic force.
template <class Element>
vec12 damping_force(const Element& element, const vec12& e, const vec12& e_dot) {
    vec12 Q;
    mat12 K, D;
    element.internal_forces_and_tangents(e, e_dot, Q, K, D);
    return -D * e_dot;
}

}  // namespace

TEST_CASE(
    "3D element: the regularised objective damping near a straight cable: an exact, bounded tangent and the "
    "global rate",
    "[spatial][element][damping][straight]") {
    const double L = 0.5, delta = 1e-2;
    // |kappa| L ~ 1e-9: above straight_angle (1e-10), so the unregularised form projects on khat there
    const vec12 e = nearly_straight_element(L, 1e-9), e_dot = some_velocity();
    const green_geometric regularised(L, balanced_section(aancf::damping_form::objective, delta));
    const green_geometric unregularised(L, balanced_section(aancf::damping_form::objective, 0.0));
    const green_geometric global(L, balanced_section(aancf::damping_form::global_rate));
    double largest_curvature = 0;
    for (const auto& b : bending_points(regularised, e, e_dot))
        largest_curvature = std::max(largest_curvature, b.kappa.norm());
    REQUIRE(largest_curvature * L > 1e-10);
    REQUIRE(largest_curvature * L < 1e-8);

    vec12 Q, Q_global, Q_unregularised;
    mat12 K, D, K_global, D_global, K_unregularised, D_unregularised;
    regularised.internal_forces_and_tangents(e, e_dot, Q, K, D);
    global.internal_forces_and_tangents(e, e_dot, Q_global, K_global, D_global);
    unregularised.internal_forces_and_tangents(e, e_dot, Q_unregularised, K_unregularised, D_unregularised);

    INFO("nearly straight (|kappa| L = " << largest_curvature * L << "): max |K| regularised " << max_abs(K)
                                         << ", global rate " << max_abs(K_global) << ", unregularised "
                                         << max_abs(K_unregularised));
    // The exact tangent. Central differences: the quadratic term kappa x (kdot x kappa)/delta^2 of u, composed with
    // the nonlinear kappa(e) and G(e), gives a truncation ~ h^2 EI C |kdot| |dkappa/de|^2 |dG/de| / delta^2, measured
    // 0.37 h^2/1e-6 of max |K| (1e-6 relative at h = 1e-6, 1e-8 at h = 1e-7, scaling as h^2/delta^2; the bent
    // state's test has |kappa| >> delta and no such term); cancellation eps |Q| / h stays ~1e-9 relative at 1e-7.
    mat12 K_fd, D_fd;
    finite_difference_tangents(regularised, e, e_dot, 1e-7, K_fd, D_fd);
    CHECK(relative_difference(K, K_fd) < 1e-7);
    CHECK(relative_difference(D, D_fd) < 1e-7);

    // Where the cable is straight, P_delta = I - O(|kappa|^2/delta^2) (here 1e-13): the global-rate form's force and
    // D to round-off, and its K plus the turning term, O(EI C |kappa| |kdot| / delta^2 |G|^2), which vanishes with
    // |kappa| (measured 1.5e-4 of K here). K - K_global is that term to the round-off of K's sums (measured 5e-12
    // of max |K|; 1e-10 is 1e-6 of the turning term, which is checked with that accuracy).
    CHECK(relative_difference(Q, Q_global) < 1e-12);
    CHECK(relative_difference(D, D_global) < 1e-12);
    const mat12 turning = turning_term(regularised, e, e_dot);
    CHECK(max_abs(K - K_global - turning) < 1e-10 * max_abs(K_global));
    CHECK(max_abs(turning) > 1e-5 * max_abs(K_global));
    CHECK(max_abs(turning) < 1e-3 * max_abs(K_global));
    // The unregularised form damps only the rate along khat (an O(1) different force) and its tangent has the
    // turning of khat, ~ EI C |kdot| / |kappa|: ~1e9 times the global-rate tangent here.
    CHECK(relative_difference(Q_unregularised, Q_global) > 1e-2);
    CHECK(max_abs(K_unregularised) > 1e4 * max_abs(K_global));

    // A rigid rotation of the nearly straight element: the regularised form damps kdot = w x kappa as the global
    // rate does (to |kappa|^2/delta^2: both forms compute the same kdot, and u = kdot - O(1e-13) kdot); the
    // unregularised one does not (khat . (w x kappa) = 0, to the round-off of kdot, ~1e-16 |G| |x_dot| against
    // |w x kappa| ~ 1e-8: 1e-7 relative at most). The damping force here as Q(e, v) - Q(e, 0): the elastic force
    // of the nearly straight element is of the damping force's size, while -D v would cancel terms 1e9 larger.
    const vec12 rigid = rigid_velocity(e, vec3(0.7, -1.9, 1.3), vec3(0.3, 0.2, -0.1));
    const auto moving_minus_rest = [&](const green_geometric& element) {
        vec12 Q_moving, Q_rest;
        element.internal_forces(e, rigid, Q_moving);
        element.internal_forces(e, vec12::Zero(), Q_rest);
        return vec12(Q_moving - Q_rest);
    };
    const vec12 F = moving_minus_rest(regularised), F_global = moving_minus_rest(global);
    CHECK(max_abs(F_global) > 0);
    CHECK(relative_difference(F, F_global) < 1e-12);
    CHECK(max_abs(moving_minus_rest(unregularised)) < 1e-4 * max_abs(F_global));
}

TEST_CASE("cable_properties: the objective damping scale delta is validated, naming it", "[spatial][properties]") {
    const auto section = balanced_section();
    CHECK(section.objective_damping_scale == default_delta);
    CHECK(section.with_objective_damping_scale(0.0).objective_damping_scale == 0.0);  // the unregularised form
    CHECK_THROWS_WITH(section.with_objective_damping_scale(-1e-3), Catch::Contains("objective_damping_scale"));
    CHECK_THROWS_AS(section.with_objective_damping_scale(std::nan("")), std::invalid_argument);
    CHECK_THROWS_AS(section.with_objective_damping_scale(HUGE_VAL), std::invalid_argument);
}

TEST_CASE(
    "3D element: the regularised objective damping of a rigidly rotating bent cable is O(delta^2/|kappa|^2) "
    "of the global rate's",
    "[spatial][element][damping][rigid]") {
    const double L = 0.5;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, vec3(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
    const vec12 e = rotated(bent_element(L), R, vec3(0.2, 0.1, -0.4));
    const vec3 w(1.7, -0.6, 2.1);
    const vec12 rigid = rigid_velocity(e, w, vec3(-0.3, 0.5, 0.2));
    const green_geometric global(L, balanced_section(aancf::damping_form::global_rate));
    const vec12 F_global = damping_force(global, e, rigid);
    double smallest_curvature = 1e300;
    for (const auto& b : bending_points(global, e, rigid))
        smallest_curvature = std::min(smallest_curvature, b.kappa.norm());
    REQUIRE(smallest_curvature > 0.5);  // a bent element: delta << |kappa|
    vec12 scaled[2];
    const double deltas[2] = {1e-3, 1e-2};
    for (int k = 0; k < 2; ++k) {
        const double delta = deltas[k];
        const green_geometric element(L, balanced_section(aancf::damping_form::objective, delta));
        const vec12 F = damping_force(element, e, rigid);
        // Exactly: kdot = w x kappa is normal to kappa, so P_delta kdot = delta^2/(|kappa|^2 + delta^2) kdot at each
        // Gauss point (and the axial rate vanishes); the force written from the policy's public kappa and G
        // agrees to round-off: the force is delta^2/s ~ 4e-7 of the terms it is summed from (P_delta's O(1)
        // entries, rounded to 1e-16, applied to O(1) rates), so 1e-16/4e-7 = 3e-10 times the cancellation
        // among the 12 products -D e_dot (measured 1.3e-8 at delta = 1e-3); 1e-7 still fails for any wrong factor.
        vec12 expected = vec12::Zero();
        const auto& p = element.properties();
        for (const auto& b : bending_points(element, e, rigid))
            expected -= b.weight * p.EI * p.damping_bending * delta * delta / (b.kappa.squaredNorm() + delta * delta) *
                        b.B.transpose() * b.G.transpose() * b.kappa_dot;
        CHECK(relative_difference(F, expected) < 1e-7);
        // |F| <= delta^2/|kappa|_min^2 of the global-rate force's terms (a factor 2 for the mixing of Gauss points)
        CHECK(max_abs(F) < 2 * delta * delta / (smallest_curvature * smallest_curvature) * max_abs(F_global));
        scaled[k] = F / (delta * delta);
    }
    // F / delta^2 = Sum_g f_g / (|kappa_g|^2 + delta^2) tends to a limit as delta -> 0 with a relative change
    // O(delta^2/|kappa|^2) (<= 4e-4 here): the force scales as delta^2 (a linear scaling would differ by 10 x)
    CHECK(relative_difference(scaled[0], scaled[1]) <
          2 * deltas[1] * deltas[1] / (smallest_curvature * smallest_curvature));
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
#include "aancf/integrator/hht_index3.hpp"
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
    // order (relative 1e-16 per operation); Newton stops within its increment tolerance (1.9e-12 m per step on
    // the 3 m cable, see hht_options) at an iterate that the round-off may move (by one iteration, or by
    // another choice of the Newton start where two guesses are about as good, hht_index3::predict), so the runs
    // may differ by that much per step. Such a difference d implies a velocity difference gamma / (beta h) d =
    // 8e3 /s times it, which moves the cable by at most 3 s times that over the run: 4.6e-8 m from one step,
    // and the steps' differences, of either sign, add up to about that (measured 1.4e-8 m uniform, 2.1e-8 m
    // adaptive), so 5e-8 m; energies of ~60 J move by the cable's weight (18 N) times such a position
    // difference, and by its mass times its speed (3 m/s) times the velocity difference, which is gamma /
    // (beta h) = 8e3 /s times one step's difference: 9e-7 J and 1e-7 J, so 1e-6 J (measured 5.9e-8 J uniform,
    // 1.4e-7 J adaptive). A wrong term anywhere (a mass, a force, a constraint row) is orders of magnitude
    // larger.
    INFO("largest tip difference " << position << " m, energy difference " << energy << " J over "
                                   << planar.samples.size() << " samples, " << planar.events.size() << " mesh events");
    CHECK(position < 5e-8);
    CHECK(energy < 1e-6);
    REQUIRE(spatial.events.size() == planar.events.size());
    for (std::size_t k = 0; k < planar.events.size(); ++k) {
        CHECK(spatial.events[k].t == planar.events[k].t);
        CHECK(spatial.events[k].action == planar.events[k].action);
        CHECK(spatial.events[k].element == planar.events[k].element);
    }
}

}  // namespace

TEST_CASE("A 3D run in a plane equals the 2D run: the paper's benchmark, uniform mesh, both damping forms",
          "[spatial][problem][planar]") {
    for (const auto form : both_forms) {
        CAPTURE(aancf::to_string(form));
        check_planar_run_equals(run_paper_benchmark<3>(false, form, 12, 3.0),
                                run_paper_benchmark<2>(false, form, 12, 3.0));
    }
}

TEST_CASE("A 3D run in a plane equals the 2D run: the paper's adaptive benchmark (bending-angle estimator)",
          "[spatial][problem][planar][adaptive]") {
    const auto planar = run_paper_benchmark<2>(true, aancf::damping_form::objective, 6, 3.0);
    REQUIRE(planar.events.size() > 10);  // the paper's mesh history: divides and merges
    check_planar_run_equals(run_paper_benchmark<3>(true, aancf::damping_form::objective, 6, 3.0), planar);
}

// ------------------------------------------------------------------------------------------------------------
// The spatial benchmarks S1-S3 (docs/SPATIAL.md section 4) on the falling_cable model
// (examples/falling_cable/falling_cable_model.hpp).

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
    p.cable.dim = 3;  // the spatial cable (the model checks its options for it)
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
    // the 1e-6 relative over the run that this test allows.
    double drift = 0, energy_error = 0, peak = 0, out_of_plane = 0;
    for (const auto& s : run) {
        drift = std::max(drift, std::abs(s.angular_momentum(1) - H0) / std::abs(H0));
        energy_error = std::max(energy_error, std::abs(s.energy.total - run.front().energy.total));
        peak = std::max(peak, s.energy.kinetic + s.energy.strain);
        out_of_plane = std::max(out_of_plane, std::abs(s.tip(2)));
    }
    INFO("S3, 12 elements, 1 s: angular momentum drift " << drift << " relative, energy balance error "
                                                         << energy_error / peak << " of the peak " << peak << " J");
    // The run leaves the plane: the spin carries the tip out of the x-y plane.
    CHECK(out_of_plane > 0.1);
    CHECK(drift < 1e-6);
    // Undamped: T + U + V changes only by HHT's numerical dissipation (alpha = -0.1 damps the axial and the high
    // bending modes): the 2D standard of the programs' health monitor is 0.25 of the peak kinetic + strain
    // energy; the measured figure is far below that (bench/spatial_bench scenarios), 1 % is the bound.
    CHECK(energy_error < 1e-2 * peak);
}

TEST_CASE("S1 (the paper's cable at rest) stays in its plane, S2 (clamped, damped, v_z = V (s/L)^2) leaves it",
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

TEST_CASE("S2 on 144 elements: the regularised objective damping steps through the straight release",
          "[spatial][benchmark][S2][damping]") {
    // The cable is released straight and moving (|kappa| ~ 0 where the rate kappa_dot is not): the unregularised
    // form failed the first step here (12 halvings, docs/SPATIAL.md section 6). 0.1 s = 400 steps of 2.5e-4 s, the
    // phase in which the cable first bends.
    const auto model = spatial_model("clamped", "quadratic", 2.0);
    aancf_program::program_parameters p;
    p.cable.damping = 0.1;
    p.cable.dim = 3;  // the spatial cable (the model checks its options for it)
    p.mesh.elements = 144;
    model.validate(p);
    auto cable = model.make_problem<aancf::spatial_cable_element<>>(p);
    REQUIRE(cable.properties().bending_damping_form == aancf::damping_form::objective);
    REQUIRE(cable.properties().objective_damping_scale == default_delta);
    aancf::hht_options options;
    options.alpha = p.integrator.alpha;
    aancf::hht_index3<aancf::spatial_chain_solver> stepper(options);
    aancf::simulation sim(cable, stepper, model.initial_state(cable, p));
    const double E0 = sim.energies().total;
    sim.run_to(0.1, p.integrator.dt);
    const auto& n = sim.stepper().counters();
    // no step rejected; Newton in a few iterations per step (measured ~2, the global-rate form ~1.5; the
    // unregularised form needed > 10 with rejections on 36 elements): 4 leaves room and fails for a broken tangent
    CHECK(n.rejected_steps == 0);
    CHECK(static_cast<double>(n.newton_iterations) < 4.0 * static_cast<double>(n.steps));
    // the energy balance T + U + V + W_d holds to HHT's numerical dissipation, as in the S2 test above
    const auto e = sim.energies();
    CHECK(std::abs(e.total - E0) < 1e-2 * (e.kinetic + e.strain));
    CHECK(e.dissipated > 0);
    CHECK(std::abs(sim.problem().tip_position(sim.state().q)(2)) > 0.05);  // moving out of the plane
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
        // the bending moment EI kappa, a vector in space (cable_problem::bending_moment; returning EI * kappa by `auto`
        // once referred to a temporary curvature), as large as the planar one. 1e-8 N m: the coordinates agree to
        // 1e-10 m, which differentiated twice over elements of 0.125 m is 1e-10/0.125^2 = 6.4e-9 1/m, times EI = 1;
        // ~5e-9 of the largest moment, P times the reach 0.75 m = 2.2 N m
        for (const double s : {0.05, 0.3, 0.61, 0.9}) {
            CAPTURE(s);
            const Eigen::Vector3d moment = spatial.bending_moment(result.q, s);
            CHECK(moment == (section.bending_stiffness() * spatial.curvature(result.q, s)).eval());
            CHECK(std::abs(moment.norm() - std::abs(planar.bending_moment(planar_result.q, s))) < 1e-8);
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
