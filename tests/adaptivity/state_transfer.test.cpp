// Tests of the state transfer across mesh changes (state_transfer.hpp): the exact divide and the inexact
// merge of the state, their validation, and mass and momentum across changes (THEORY.md section 4; the paper,
// sections 7.3 and 8.1.2).
//
// Tolerances are relative to a scale named next to each assertion. Round-off of one evaluation of the
// cubic is a few ulp of the largest coordinate (|r| <= ~3.5 m here, ulp ~ 4.4e-16 m); it is largest in
// the curvature of the smallest elements (r_xx reads the nodes with weights 6/L^2), where a correct divide
// shows ~5e-14 of the largest |kappa|. So 1e-12 keeps a margin of ~20 above round-off, while any formula
// error (a wrong factor in r_m, a swapped node or length) shows at the 1e-3 level or above.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "aancf/adaptivity/state_transfer.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/element/ancf_cable.hpp"
#include "aancf/mesh/line_mesh.hpp"
#include "cable_fixtures.hpp"

// (a namespace of its own: test_estimators compiles its files as one unit, CMake UNITY_BUILD)
namespace state_transfer_test {

using namespace cable_fixtures;  // the paper's cable and the smooth fields, shared with marking.test.cpp

namespace {

using exudyn_element = aancf::ancf_cable_element<double, aancf::engineering_strain, aancf::material_curvature>;

/// U: 1 at the d-direction position coordinate of every node (a rigid translation, r_x = 0).
vec translation(Eigen::Index dofs, int d) {
    vec u = vec::Zero(dofs);
    for (Eigen::Index j = 0; j < dofs / 4; ++j) u(4 * j + d) = 1;
    return u;
}

}  // namespace

// ------------------------------------------------------------------------------------------------------
// Divide: exact (THEORY.md section 4.2, paper sect. 7.3.1)
// ------------------------------------------------------------------------------------------------------

namespace {

/// Divides a random smooth, moving state repeatedly (twice at the same place, then elsewhere) and compares
/// every field at 50 points per element with the original. With `exact_quadrature` the strain energy is
/// compared too: the continuum energy is unchanged by a divide, but a Gauss rule that is not exact for the
/// integrand (the default 3-point bending rule on a non-polynomial curvature) integrates a different function
/// on two halves, so the discrete energy changes by its quadrature error; 32 points make that error
/// ~1e-16 for these smooth fields.
template <class Element>
void check_divide_is_exact(aancf::quadrature_orders orders, bool exact_quadrature,
                           std::vector<double> fractions = {0.5, 0.5, 0.5, 0.5, 0.5}) {
    std::mt19937 rng(7);
    const aancf::cable_problem<Element> original(line_mesh<double>(3.0, 6), paper_properties(), orders, paper_gravity);
    const smooth_field shape(rng, 1.05, 0.15), velocity(rng, 0.0, 0.8, v2(0.3, -0.5)), acceleration(rng, 0.0, 5.0);
    const vec q0 = nodal_vector(original.mesh(), shape), qd0 = nodal_vector(original.mesh(), velocity),
              qdd0 = nodal_vector(original.mesh(), acceleration);

    // scales of the fields, for relative tolerances
    const auto scale = field_scales(original, q0, qd0, qdd0, sample_points(original.mesh(), 50));
    REQUIRE(scale.axial_strain > 1e-2);  // the state is really stretched and bent, not trivially straight
    REQUIRE(scale.curvature > 1e-1);
    const double U0 = original.strain_energy(q0), T0 = original.kinetic_energy(qd0);

    auto problem = original;
    vec q = q0, qd = qd0, qdd = qdd0;
    // element 2 = [1.0, 1.5]; then its left half [1.0, 1.25] (the same place), then [1.0, 1.125];
    // then the last element and the first one.
    const std::vector<std::size_t> elements{2u, 2u, 2u, 8u, 0u};
    for (std::size_t k = 0; k < elements.size(); ++k) {
        const auto change = problem.divide(elements[k], fractions[k]);
        REQUIRE(change.s_node == Approx(change.x0 + fractions[k] * (change.x1 - change.x0)).margin(1e-15));
        aancf::transfer_state(change, q, qd, qdd);
        REQUIRE(q.size() == problem.dofs());
        // sample the NEW mesh densely: 50 points per current element
        for (double s : sample_points(problem.mesh(), 50)) {
            const auto before = sample(original, q0, qd0, qdd0, s), after = sample(problem, q, qd, qdd, s);
            // position, slope, velocity, acceleration: 1e-12 of the field's scale (round-off is ~1e-15)
            REQUIRE((after.r - before.r).norm() <= 1e-12 * scale.r);
            REQUIRE((after.r_x - before.r_x).norm() <= 1e-12);  // |r_x| ~ 1
            REQUIRE((after.r_dot - before.r_dot).norm() <= 1e-12 * scale.r_dot);
            REQUIRE((after.r_dd - before.r_dd).norm() <= 1e-12 * scale.r_dd);
            // strains: r_x carries ~ulp(|r|)/L_min round-off, eps ~ that: 1e-12 of the largest |eps|;
            // curvature reads r_xx, whose shape functions scale with 6/L^2 (L down to 0.0625 m here), so
            // its round-off is ~1e-13 1/m against scale.curvature ~ 0.5 1/m: 1e-12 relative still holds.
            REQUIRE(std::abs(after.axial_strain - before.axial_strain) <= 1e-12 * scale.axial_strain);
            REQUIRE(std::abs(after.curvature - before.curvature) <= 1e-12 * scale.curvature);
        }
        // kinetic energy: the mass matrix is exact, so T is the exact integral on both meshes
        REQUIRE(std::abs(problem.kinetic_energy(qd) - T0) <= 1e-12 * T0);
        if (exact_quadrature) REQUIRE(std::abs(problem.strain_energy(q) - U0) <= 1e-12 * U0);
    }
    REQUIRE(problem.mesh().element_count() == 11);
}

}  // namespace

TEST_CASE("divide: the state is unchanged (default element, default quadrature)", "[transfer][divide]") {
    check_divide_is_exact<default_element>({}, false);
}

TEST_CASE("divide: the state and the strain energy are unchanged (default element, 32-point rules)",
          "[transfer][divide]") {
    check_divide_is_exact<default_element>({32, 32}, true);
}

TEST_CASE("divide: the state and the strain energy are unchanged (engineering strain, material curvature)",
          "[transfer][divide]") {
    check_divide_is_exact<exudyn_element>({32, 32}, true);
}

TEST_CASE("divide at any fraction: the state and the strain energy are unchanged (32-point rules)",
          "[transfer][divide]") {
    // a cubic restricted to [0, xi L] and [xi L, L] is two cubics (THEORY.md section 6.4): the same checks as
    // the midpoint division, at fractions that make unequal and very unequal neighbours
    const std::vector<double> fractions{0.3, 0.8, 0.6, 0.9, 0.2};  // shortest element 0.072 m (tolerances above)
    check_divide_is_exact<default_element>({32, 32}, true, fractions);
    check_divide_is_exact<exudyn_element>({32, 32}, true, fractions);
    check_divide_is_exact<default_element>({}, false, fractions);
}

TEST_CASE("divide: split_node at 1/2 is midpoint_node, and a fraction outside (0, 1) is refused",
          "[transfer][divide]") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::Matrix<double, 8, 1> e;
    for (int k = 0; k < 8; ++k) e(k) = u(rng);
    const double L = 0.37;
    // two formulas for one cubic at its centre: equal to round-off of O(1) values (a few ulp)
    CHECK((aancf::split_node(e, L, 0.5) - aancf::midpoint_node(e, L)).norm() <= 1e-15);
    line_mesh<double> mesh(3.0, 3);
    for (double xi : {0.0, 1.0, -0.2, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
        CHECK_THROWS_AS(mesh.divide(1, xi), std::invalid_argument);
        CHECK_THROWS_WITH(mesh.divide(1, xi), Catch::Contains("xi"));
    }
    CHECK(mesh.topology_version() == 0);
    const auto change = mesh.divide(1, 0.25);
    CHECK(change.s_node == 1.25);  // 1 + 0.25 * 1: exact in binary
    CHECK(change.node_fraction() == 0.25);
    CHECK(mesh.node_at(2).s == 1.25);
}

TEST_CASE("divide: midpoint_node is the cubic at the element centre", "[transfer][divide]") {
    // r_m, r_x,m against the element's own shape functions at x = L/2, for an arbitrary element vector
    Eigen::Matrix<double, 8, 1> e;
    e << 0.1, -0.2, 0.9, 0.3, 0.8, 0.1, 0.7, -0.6;
    const double L = 0.7;
    const default_element element(L, paper_properties());
    const auto m = aancf::midpoint_node(e, L);
    CHECK((m.head<2>() - element.position(e, L / 2)).norm() <= 1e-15);  // O(1) values: a few ulp
    CHECK((m.tail<2>() - element.slope(e, L / 2)).norm() <= 1e-15);
}

// ------------------------------------------------------------------------------------------------------
// Merge: exact for halves of one cubic, otherwise the change is fixed by the jumps (paper sect. 7.3.2)
// ------------------------------------------------------------------------------------------------------

TEST_CASE("merge: merging the two halves of one cubic restores q exactly with zero jumps", "[transfer][merge]") {
    std::mt19937 rng(11);
    default_problem problem(line_mesh<double>(3.0, 6), paper_properties(), {}, paper_gravity);
    const smooth_field shape(rng, 1.0, 0.2), velocity(rng, 0.0, 1.0);
    const vec q0 = nodal_vector(problem.mesh(), shape), qd0 = nodal_vector(problem.mesh(), velocity);
    vec q = q0, qd = qd0, qdd = vec::Zero(q0.size());

    for (std::size_t element : {0u, 3u, 5u}) {
        const auto divided = problem.divide(element);
        aancf::transfer_state(divided, q, qd, qdd);
        const double L1 = problem.mesh().element_length(element);
        const auto merged = problem.merge(element);
        REQUIRE(merged.node_id == divided.node_id);
        const auto jumps = aancf::merge_jumps_of(merged, q, L1), velocity_jumps = aancf::merge_jumps_of(merged, qd, L1);
        // r_new(L/2) and r_m are the same sum of the same products in another order: ~ulp(3 m) = 4e-16
        REQUIRE(jumps.position_norm() <= 1e-13);
        REQUIRE(jumps.slope_norm() <= 1e-13);
        REQUIRE(velocity_jumps.position_norm() <= 1e-13);
        REQUIRE(velocity_jumps.slope_norm() <= 1e-13);
        aancf::transfer_state(merged, q, qd, qdd);
        // deleting the inserted node gives back the old vectors (to the bit, here; 1e-13 as asked)
        REQUIRE((q - q0).lpNorm<Eigen::Infinity>() <= 1e-13);
        REQUIRE((qd - qd0).lpNorm<Eigen::Infinity>() <= 1e-13);
    }
    REQUIRE(problem.mesh().element_count() == 6);
}

TEST_CASE("merge: the change of the field is S3 dq_d0 + S4 dq_d1 (left) and S1 dq_d0 + S2 dq_d1 (right)",
          "[transfer][merge]") {
    // Derivation (THEORY.md section 1.1 shape functions, x local to each old element):
    //   before, on [0, L1]:  r = S(x; L1) [r_a, r_x,a, r_d, r_x,d]
    //   after, the merged cubic restricted to [0, L1] is itself a cubic, with end data (r_a, r_x,a) at 0 and
    //   (r_new(L1), r_new,x(L1)) = (r_d + dq_d0, r_x,d + dq_d1) at L1, so it is S(x; L1) of those data and
    //       r_after - r_before = S3(x; L1) dq_d0 + S4(x; L1) dq_d1        on the first element;
    //   likewise on the second (y = x - L1 in [0, L2]; the change is at its LEFT end):
    //       r_after - r_before = S1(y; L2) dq_d0 + S2(y; L2) dq_d1.
    //   The same holds for the slopes with S_x, and for velocities with the jumps of q_dot.
    std::mt19937 rng(5);
    const default_problem original(line_mesh<double>(std::vector<double>{0, 0.3, 0.7, 1.2, 1.5}), paper_properties(),
                                   {}, paper_gravity);
    const smooth_field shape(rng, 1.0, 0.3), velocity(rng, 0.0, 1.0, v2(0.1, 0.2));
    const vec q0 = nodal_vector(original.mesh(), shape), qd0 = nodal_vector(original.mesh(), velocity);

    auto problem = original;
    const double L1 = original.mesh().element_length(1), L2 = original.mesh().element_length(2);
    const auto change = problem.merge(1);  // elements [0.3, 0.7] and [0.7, 1.2]
    const auto jumps = aancf::merge_jumps_of(change, q0, L1), velocity_jumps = aancf::merge_jumps_of(change, qd0, L1);
    // predict_merge_jumps (what policies see) agrees with the jumps of the executed merge
    const auto predicted = aancf::predict_merge_jumps(L1, L2, Eigen::Matrix<double, 12, 1>(q0.segment<12>(4)));
    CHECK((predicted.position - jumps.position).norm() <= 1e-15);  // L1 + L2 vs x1 - x0: 1 ulp of L
    CHECK((predicted.slope - jumps.slope).norm() <= 1e-14);
    // a general pair: the merge is not exact (otherwise this test would show nothing)
    REQUIRE(jumps.position_norm() > 1e-5);
    REQUIRE(jumps.slope_norm() > 1e-4);
    REQUIRE(velocity_jumps.position_norm() > 1e-5);

    const vec q = aancf::transfer_merge(change, q0), qd = aancf::transfer_merge(change, qd0);
    const vec zero_before = vec::Zero(q0.size()), zero_after = vec::Zero(q.size());
    for (double s : sample_points(original.mesh(), 50)) {
        const auto before = sample(original, q0, qd0, zero_before, s), after = sample(problem, q, qd, zero_after, s);
        v2 dr = v2::Zero(), dr_x = v2::Zero(), dr_dot = v2::Zero();
        if (s > 0.3 && s < 0.7) {
            const auto S = aancf::hermite_shape(s - 0.3, L1);
            dr = S.value(2) * jumps.position + S.value(3) * jumps.slope;
            dr_x = S.dx(2) * jumps.position + S.dx(3) * jumps.slope;
            dr_dot = S.value(2) * velocity_jumps.position + S.value(3) * velocity_jumps.slope;
        } else if (s > 0.7 && s < 1.2) {
            const auto S = aancf::hermite_shape(s - 0.7, L2);
            dr = S.value(0) * jumps.position + S.value(1) * jumps.slope;
            dr_x = S.dx(0) * jumps.position + S.dx(1) * jumps.slope;
            dr_dot = S.value(0) * velocity_jumps.position + S.value(1) * velocity_jumps.slope;
        }
        // 1e-12 m against round-off ~1e-15 m of two cubic evaluations; a mistake in the derivation
        // (e.g. S4 for S2) is of the size of the jumps, > 1e-5
        REQUIRE((after.r - before.r - dr).norm() <= 1e-12);
        REQUIRE((after.r_x - before.r_x - dr_x).norm() <= 1e-12);
        REQUIRE((after.r_dot - before.r_dot - dr_dot).norm() <= 1e-12);
    }
}

TEST_CASE("transfer: size and kind of change are validated", "[transfer]") {
    default_problem problem(line_mesh<double>(3.0, 3), paper_properties(), {}, paper_gravity);
    const vec q = problem.straight_configuration({0, 0}, {1, 0});
    auto divided = problem.divide(1);
    CHECK_THROWS_AS(aancf::transfer_merge(divided, q), std::invalid_argument);
    CHECK_THROWS_WITH(aancf::transfer_divide(divided, vec(q.size() + 4)), Catch::Contains("size"));
    vec q1 = aancf::transfer_divide(divided, q);
    auto merged = problem.merge(1);
    CHECK_THROWS_WITH(aancf::transfer_divide(merged, q1), Catch::Contains("merge"));
    CHECK_THROWS_AS(aancf::merge_jumps_of(merged, q1, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(aancf::merge_jumps_of(merged, q1, merged.x1 - merged.x0), std::invalid_argument);
    CHECK_THROWS_WITH(aancf::predict_merge_jumps(-0.1, 0.5, Eigen::Matrix<double, 12, 1>::Zero().eval()),
                      Catch::Contains("L1"));
    // transfer_state checks all three vectors before changing any
    vec a = q1, b = q1, c(3);
    CHECK_THROWS_AS(aancf::transfer_state(merged, a, b, c), std::invalid_argument);
    CHECK(a.size() == q1.size());
    CHECK(b.size() == q1.size());
    aancf::transfer_state(merged, a, b, q1);
    CHECK(a.size() == q.size());
    CHECK(q1.size() == q.size());
}

// ------------------------------------------------------------------------------------------------------
// Mass and momentum
// ------------------------------------------------------------------------------------------------------

TEST_CASE("mass: total mass is kept over 50 random changes, and a divide keeps the momentum", "[transfer][mass]") {
    std::mt19937 rng(3);
    default_problem problem(line_mesh<double>(3.0, 6), paper_properties(), {}, paper_gravity);
    const double mass = paper_properties().mass_per_length() * 3.0;
    const smooth_field shape(rng, 1.0, 0.2), velocity(rng, 0.0, 1.0, v2(0.5, -1.0));
    vec q = nodal_vector(problem.mesh(), shape), qd = nodal_vector(problem.mesh(), velocity);
    vec qdd = vec::Zero(q.size());
    const auto total_mass = [&](int d) {
        const vec u = translation(problem.dofs(), d);
        return u.dot(problem.mass_matrix() * u);  // sum over elements of u^T M_e u = rho A L_e
    };
    // V: unit slope in x at every node; V^T M_e V = rho A L/420 (4L^2 + 4L^2 - 2 * 3L^2) = 2 rho A L^3/420:
    // not additive in L, so it shows that a change of the mesh changes M
    const auto slope_moment = [&]() {
        vec v = vec::Zero(problem.dofs());
        for (Eigen::Index j = 0; j < problem.dofs() / 4; ++j) v(4 * j + 2) = 1;
        return v.dot(problem.mass_matrix() * v);
    };
    int divides = 0, merges = 0;
    for (int step = 0; step < 50; ++step) {
        const std::size_t n = problem.mesh().element_count();
        const bool divide = n < 3 || (n < 24 && rng() % 5 < 3);
        const vec u0 = translation(problem.dofs(), 0), u1 = translation(problem.dofs(), 1);
        const v2 p_before(u0.dot(problem.mass_matrix() * qd), u1.dot(problem.mass_matrix() * qd));
        const double moment_before = slope_moment();
        if (divide) {
            const std::size_t i = rng() % n;
            const auto c = problem.divide(i);
            aancf::transfer_state(c, q, qd, qdd);
            ++divides;
            const vec w0 = translation(problem.dofs(), 0), w1 = translation(problem.dofs(), 1);
            const v2 p_after(w0.dot(problem.mass_matrix() * qd), w1.dot(problem.mass_matrix() * qd));
            // p = Int rho A r_dot dx, exact on both meshes; relative to m max|r_dot| (>= |p|), so
            // cancellation in p does not loosen the test: round-off ~ n ulp ~ 1e-15
            double max_speed = 0;
            for (Eigen::Index j = 0; j < qd.size() / 4; ++j)
                max_speed = std::max(max_speed, qd.segment<2>(4 * j).norm());
            REQUIRE((p_after - p_before).norm() <= 1e-13 * mass * max_speed);
            // the divide changes M too: the slope moment drops by 2 rho A/420 (L^3 - 2 (L/2)^3)
            const double L = c.x1 - c.x0, rhoA = paper_properties().mass_per_length();
            // (round-off: that of the two sums, ~1e-16 of moment_before per element; 1e-13 of it allows 25)
            REQUIRE(std::abs(slope_moment() - moment_before + rhoA * 2 / 420 * (L * L * L - L * L * L / 4)) <=
                    1e-13 * moment_before);
        } else {
            const std::size_t i = rng() % (n - 1);
            const double L1 = problem.mesh().element_length(i), L2 = problem.mesh().element_length(i + 1);
            const auto c = problem.merge(i);
            aancf::transfer_state(c, q, qd, qdd);
            ++merges;
            // the merge changes M: the slope moment grows by 2 rho A/420 ((L1+L2)^3 - L1^3 - L2^3) > 0
            const double L = c.x1 - c.x0, rhoA = paper_properties().mass_per_length();
            REQUIRE(std::abs(slope_moment() - moment_before -
                             rhoA * 2 / 420 * (L * L * L - L1 * L1 * L1 - L2 * L2 * L2)) <= 1e-13 * moment_before);
        }
        // total mass: a sum of ~n products rho A L_e, with L_e differences of node coordinates: a few ulp
        // per element, 1e-14 relative for up to ~25 elements
        REQUIRE(std::abs(total_mass(0) - mass) <= 1e-14 * mass);
        REQUIRE(std::abs(total_mass(1) - mass) <= 1e-14 * mass);
        REQUIRE(std::abs(problem.total_mass() - mass) <= 1e-14 * mass);
    }
    CHECK(divides >= 15);  // the sequence exercised both changes
    CHECK(merges >= 10);
}

}  // namespace state_transfer_test
