// Tests of the adaptive mesh: line_mesh identities, the exact divide and the inexact merge of the state
// (state_transfer.hpp), mass and momentum across changes, the bending-angle refinement policy and the
// merge policies (THEORY.md section 4; the paper, sections 7.2, 7.3 and 8.1.2).
//
// Tolerances are relative to a scale named next to each assertion. Round-off of one evaluation of the
// cubic is a few ulp of the largest coordinate (|r| <= ~3.5 m here, ulp ~ 4.4e-16 m); it is largest in
// the curvature of the smallest elements (r_xx reads the nodes with weights 6/L^2), where a correct divide
// shows ~5e-14 of the largest |kappa|. So 1e-12 keeps a margin of ~20 above round-off, while any formula
// error (a wrong factor in r_m, a swapped node or length) shows at the 1e-3 level or above.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "aancf/adaptivity/adaptive_driver.hpp"
#include "aancf/adaptivity/marks.hpp"
#include "aancf/adaptivity/merge_rules.hpp"
#include "aancf/adaptivity/state_transfer.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/element/ancf_cable.hpp"
#include "aancf/mesh/line_mesh.hpp"

namespace {

using aancf::line_mesh;
using aancf::mesh_action;
using vec = Eigen::VectorXd;
using v2 = Eigen::Vector2d;
using default_element = aancf::ancf_cable_element<double>;
using exudyn_element = aancf::ancf_cable_element<double, aancf::engineering_strain, aancf::material_curvature>;
using default_problem = aancf::cable_problem<default_element>;

// The paper's cable (sect. 8): E = 2e9 Pa, rho = 7800 kg/m^3, d = 0.01 m, C = 0.1 s.
aancf::cable_properties<double> paper_properties() {
    return aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
}
const Eigen::Vector2d paper_gravity(0, -9.81);  // [m/s^2] (the problem's default is none)

/// A smooth random plane curve (or velocity field) r(s) = base + stretch s e_x + sum_k a_k sin(k s + p_k),
/// with its exact derivative, so nodal vectors are exact samples of a known C-infinity field.
struct smooth_field {
    v2 base = v2::Zero();
    double stretch = 0;
    std::array<v2, 3> amplitude{};
    std::array<v2, 3> phase{};

    smooth_field(std::mt19937& rng, double stretch_, double amplitude_scale, const v2& base_ = v2::Zero())
        : base(base_), stretch(stretch_) {
        std::uniform_real_distribution<double> u(-1, 1);
        for (int k = 0; k < 3; ++k) {
            amplitude[k] = amplitude_scale * v2(u(rng), u(rng)) / (k + 1);
            phase[k] = 3.0 * v2(u(rng), u(rng));
        }
    }
    v2 value(double s) const {
        v2 r = base + v2(stretch * s, 0);
        for (int k = 0; k < 3; ++k)
            for (int d = 0; d < 2; ++d) r(d) += amplitude[k](d) * std::sin((k + 1) * s + phase[k](d));
        return r;
    }
    v2 slope(double s) const {
        v2 r(stretch, 0);
        for (int k = 0; k < 3; ++k)
            for (int d = 0; d < 2; ++d) r(d) += amplitude[k](d) * (k + 1) * std::cos((k + 1) * s + phase[k](d));
        return r;
    }
};

template <class Mesh>
vec nodal_vector(const Mesh& mesh, const smooth_field& f) {
    vec q(4 * mesh.node_count());
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        q.segment<2>(4 * j) = f.value(mesh.node_at(j).s);
        q.segment<2>(4 * j + 2) = f.slope(mesh.node_at(j).s);
    }
    return q;
}

/// The fields a problem interpolates at material coordinate s.
struct field_sample {
    v2 r, r_x, r_dot, r_dd;
    double axial_strain, curvature;
};

template <class Problem>
field_sample sample(const Problem& p, const vec& q, const vec& q_dot, const vec& q_dd, double s) {
    const std::size_t i = p.mesh().element_containing(s);
    const double x = s - p.mesh().element_start(i);
    const auto& el = p.element(i);
    const Eigen::Matrix<double, 8, 1> e = q.segment<8>(4 * i);
    return {el.position(e, x),
            el.slope(e, x),
            el.position(q_dot.segment<8>(4 * i), x),
            el.position(q_dd.segment<8>(4 * i), x),
            el.axial_strain_at(e, x),
            el.curvature(e, x)};
}

/// `per_element` points strictly inside every element of the mesh.
template <class Mesh>
std::vector<double> sample_points(const Mesh& mesh, int per_element) {
    std::vector<double> s;
    for (std::size_t i = 0; i < mesh.element_count(); ++i)
        for (int k = 0; k < per_element; ++k)
            s.push_back(mesh.element_start(i) + mesh.element_length(i) * (k + 0.5) / per_element);
    return s;
}

/// U: 1 at the d-direction position coordinate of every node (a rigid translation, r_x = 0).
vec translation(Eigen::Index dofs, int d) {
    vec u = vec::Zero(dofs);
    for (Eigen::Index j = 0; j < dofs / 4; ++j) u(4 * j + d) = 1;
    return u;
}

/// q of piecewise circular arcs: element i turns the tangent by angles[i] (constant curvature
/// angles[i] / L_i), starting at the origin along +x; r_x is the unit tangent, so the bending angle of
/// element i is angles[i] up to round-off.
template <class Mesh>
vec arc_state(const Mesh& mesh, const std::vector<double>& angles) {
    REQUIRE(angles.size() == mesh.element_count());
    vec q(4 * mesh.node_count());
    v2 r = v2::Zero();
    double theta = 0;
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        q.segment<2>(4 * j) = r;
        q.segment<2>(4 * j + 2) = v2(std::cos(theta), std::sin(theta));
        if (j == mesh.element_count()) break;
        const double L = mesh.element_length(j), turn = angles[j], next = theta + turn;
        if (turn == 0)
            r += L * v2(std::cos(theta), std::sin(theta));
        else
            r += (L / turn) * v2(std::sin(next) - std::sin(theta), std::cos(theta) - std::cos(next));
        theta = next;
    }
    return q;
}

/// The largest magnitude of each field over the sample points (the scales of relative tolerances).
struct field_scale {
    double r = 0, r_dot = 0, r_dd = 0, axial_strain = 0, curvature = 0;
};

template <class Problem>
field_scale field_scales(const Problem& p, const vec& q, const vec& q_dot, const vec& q_dd,
                         const std::vector<double>& points) {
    field_scale m;
    for (double s : points) {
        const auto f = sample(p, q, q_dot, q_dd, s);
        m.r = std::max(m.r, f.r.norm());
        m.r_dot = std::max(m.r_dot, f.r_dot.norm());
        m.r_dd = std::max(m.r_dd, f.r_dd.norm());
        m.axial_strain = std::max(m.axial_strain, std::abs(f.axial_strain));
        m.curvature = std::max(m.curvature, std::abs(f.curvature));
    }
    return m;
}

}  // namespace

// ------------------------------------------------------------------------------------------------------
// line_mesh
// ------------------------------------------------------------------------------------------------------

TEST_CASE("line_mesh: construction, divide and merge records", "[mesh]") {
    line_mesh<double> mesh(3.0, 6);
    REQUIRE(mesh.node_count() == 7);
    REQUIRE(mesh.topology_version() == 0);
    for (std::size_t j = 0; j < 7; ++j) {
        CHECK(mesh.node_at(j).id == j);
        CHECK(mesh.node_at(j).s == Approx(0.5 * static_cast<double>(j)).margin(1e-15));  // j * 3 / 6: exact up to one rounding
    }
    CHECK(mesh.node_at(6).s == 3.0);  // the end is set exactly

    const auto d = mesh.divide(2);
    CHECK(d.action == mesh_action::divide);
    CHECK(d.element == 2);
    CHECK(d.node_index == 3);
    CHECK(d.node_id == 7);
    CHECK(d.x0 == 1.0);
    CHECK(d.x1 == 1.5);
    CHECK(d.old_node_count == 7);
    CHECK(d.new_node_count == 8);
    CHECK(d.topology_version == 1);
    CHECK(mesh.topology_version() == 1);
    CHECK(mesh.node_at(3).id == 7);
    CHECK(mesh.node_at(3).s == 1.25);
    CHECK(*d.new_index_of_old_node(2) == 2);
    CHECK(*d.new_index_of_old_node(3) == 4);

    const auto m = mesh.merge(2);  // deletes the node just created
    CHECK(m.action == mesh_action::merge);
    CHECK(m.node_index == 3);
    CHECK(m.node_id == 7);
    CHECK(m.x0 == 1.0);
    CHECK(m.x1 == 1.5);
    CHECK(m.old_node_count == 8);
    CHECK(m.new_node_count == 7);
    CHECK(mesh.topology_version() == 2);
    CHECK_FALSE(m.new_index_of_old_node(3).has_value());
    CHECK(*m.new_index_of_old_node(4) == 3);
    CHECK_FALSE(mesh.index_of(7).has_value());

    // id 7 is gone and is not handed out again
    CHECK(mesh.divide(0).node_id == 8);
}

TEST_CASE("line_mesh: ids stay stable and are never reused over random divides and merges", "[mesh]") {
    std::mt19937 rng(20240611);
    line_mesh<double> mesh(3.0, 6);
    std::set<std::size_t> issued;
    std::vector<std::pair<std::size_t, double>> alive;  // (id, s) of every node that exists
    for (const auto& n : mesh.nodes()) {
        issued.insert(n.id);
        alive.push_back({n.id, n.s});
    }
    for (int step = 0; step < 200; ++step) {
        const std::size_t version = mesh.topology_version();
        const bool divide = mesh.element_count() < 3 || (mesh.element_count() < 30 && rng() % 2 == 0);
        if (divide) {
            const std::size_t i = rng() % mesh.element_count();
            const auto c = mesh.divide(i);
            REQUIRE(issued.count(c.node_id) == 0);  // a fresh id
            issued.insert(c.node_id);
            alive.push_back({c.node_id, mesh.node_at(c.node_index).s});
        } else {
            const std::size_t i = rng() % (mesh.element_count() - 1);
            const auto c = mesh.merge(i);
            const auto it = std::find_if(alive.begin(), alive.end(), [&](const auto& a) { return a.first == c.node_id; });
            REQUIRE(it != alive.end());
            alive.erase(it);
        }
        REQUIRE(mesh.topology_version() == version + 1);
        REQUIRE(mesh.node_count() == alive.size());
        // every node that still exists has its id and its coordinate; the order is along the cable
        for (const auto& [id, s] : alive) {
            const auto j = mesh.index_of(id);
            REQUIRE(j.has_value());
            REQUIRE(mesh.node_at(*j).s == s);
        }
        for (std::size_t j = 1; j < mesh.node_count(); ++j) REQUIRE(mesh.node_at(j).s > mesh.node_at(j - 1).s);
        REQUIRE(mesh.node_at(0).id == 0);  // the ends cannot be merged away
        REQUIRE(mesh.node_at(mesh.node_count() - 1).id == 6);
    }
}

TEST_CASE("line_mesh: invalid arguments throw and change nothing", "[mesh]") {
    CHECK_THROWS_AS(line_mesh<double>(0.0, 3), std::invalid_argument);
    CHECK_THROWS_AS(line_mesh<double>(-1.0, 3), std::invalid_argument);
    CHECK_THROWS_AS(line_mesh<double>(std::numeric_limits<double>::quiet_NaN(), 3), std::invalid_argument);
    CHECK_THROWS_WITH(line_mesh<double>(3.0, 0), Catch::Contains("elements"));
    CHECK_THROWS_AS(line_mesh<double>(3.0, 0), std::invalid_argument);
    CHECK_THROWS_AS(line_mesh<double>(std::vector<double>{0.0}), std::invalid_argument);
    CHECK_THROWS_AS(line_mesh<double>(std::vector<double>{0.0, 1.0, 1.0}), std::invalid_argument);

    line_mesh<double> mesh(3.0, 3);
    CHECK_THROWS_AS(mesh.merge(2), std::out_of_range);  // the last element has no right neighbour
    CHECK_THROWS_AS(mesh.merge(3), std::out_of_range);
    CHECK_THROWS_AS(mesh.divide(3), std::out_of_range);
    CHECK(mesh.topology_version() == 0);
    CHECK(mesh.node_count() == 4);
    line_mesh<double> single(1.0, 1);
    CHECK_THROWS_AS(single.merge(0), std::out_of_range);
}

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

TEST_CASE("line_mesh::graded: the asked ratio of consecutive lengths and the whole length", "[mesh][graded]") {
    for (double ratio : {1.1, 0.8, 1.0, 2.0}) {
        const auto mesh = line_mesh<double>::graded(3.0, 14, ratio);
        REQUIRE(mesh.element_count() == 14);
        CHECK(mesh.node_at(0).s == 0);
        CHECK(mesh.node_at(14).s == 3.0);
        // consecutive ratios: differences of node coordinates of O(1), relative round-off ~1e-15 per length
        for (std::size_t i = 0; i + 1 < 14; ++i)
            CHECK(mesh.element_length(i + 1) / mesh.element_length(i) == Approx(ratio).epsilon(1e-12));
        // the first element is length (ratio - 1) / (ratio^n - 1) (or length / n)
        const double first = ratio == 1.0 ? 3.0 / 14 : 3.0 * (ratio - 1) / (std::pow(ratio, 14) - 1);
        CHECK(mesh.element_length(0) == Approx(first).epsilon(1e-12));
    }
    // ratio 1 is the uniform mesh to the bit
    const auto uniform = line_mesh<double>(3.0, 6), graded = line_mesh<double>::graded(3.0, 6, 1.0);
    for (std::size_t j = 0; j < 7; ++j) CHECK(graded.node_at(j).s == Approx(uniform.node_at(j).s).margin(1e-15));
    CHECK_THROWS_WITH(line_mesh<double>::graded(3.0, 14, 0.0), Catch::Contains("ratio"));
    CHECK_THROWS_WITH(line_mesh<double>::graded(3.0, 14, -1.0), Catch::Contains("ratio"));
    CHECK_THROWS_WITH(line_mesh<double>::graded(-3.0, 14, 1.1), Catch::Contains("length"));
    CHECK_THROWS_WITH(line_mesh<double>::graded(3.0, 0, 1.1), Catch::Contains("elements"));
    CHECK_THROWS_WITH(line_mesh<double>::graded(3.0, 2000, 1e10), Catch::Contains("ratio"));  // underflow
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
    const default_problem original(line_mesh<double>(std::vector<double>{0, 0.3, 0.7, 1.2, 1.5}),
                                   paper_properties(), {}, paper_gravity);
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
            for (Eigen::Index j = 0; j < qd.size() / 4; ++j) max_speed = std::max(max_speed, qd.segment<2>(4 * j).norm());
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
            REQUIRE(std::abs(slope_moment() - moment_before - rhoA * 2 / 420 * (L * L * L - L1 * L1 * L1 - L2 * L2 * L2)) <=
                    1e-13 * moment_before);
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

// ------------------------------------------------------------------------------------------------------
// The bending-angle refinement policy (paper sect. 7.2) on constructed shapes
// ------------------------------------------------------------------------------------------------------

namespace {
// The marks of the paper's AANCF (paper_adaptive_driver: bending-angle estimator, threshold marker, shared
// rules) for a state at rest at q.
template <class Problem, class MergeRule = aancf::plain_merge>
aancf::adaptation_marks paper_marks(const Problem& problem, const vec& q,
                                    const aancf::bending_angle_parameters<double>& p = {},
                                    MergeRule merge_rule = MergeRule{}) {
    const vec zero = vec::Zero(q.size());
    const aancf::adaptation_context<Problem> ctx{0.0, 0.0, 1, problem, q, zero, zero};
    auto driver = aancf::paper_adaptive_driver(p, merge_rule);
    return driver.mark(ctx);
}
template <class Problem>
aancf::adaptation_marks mark_plain(const Problem& problem, const vec& q,
                                   const aancf::bending_angle_parameters<double>& p = {}) {
    return paper_marks(problem, q, p);
}
using index_list = std::vector<std::size_t>;
}  // namespace

TEST_CASE("policy: the arc shapes have the bending angles they are built with", "[policy]") {
    const default_problem cable(line_mesh<double>(std::vector<double>{0, 0.3, 0.7, 1.2}),
                                paper_properties(), {}, paper_gravity);
    const std::vector<double> angles{0.61, -0.2, 1.3};
    const auto phi = aancf::bending_angles(cable, arc_state(cable.mesh(), angles));
    for (std::size_t i = 0; i < 3; ++i) CHECK(phi[i] == Approx(angles[i]).margin(1e-14));  // atan2 of unit vectors
}

TEST_CASE("policy: divide when |phi| > phi_max, subject to min_length and max_elements", "[policy][divide]") {
    const default_problem cable(line_mesh<double>(3.0, 6),
                                paper_properties(), {}, paper_gravity);  // L = 0.5: no merge (1.0 > 0.9)
    const vec q = arc_state(cable.mesh(), {0.6 + 1e-6, 0.6 - 1e-6, -0.6 - 1e-6, -0.6 + 1e-6, 0.7, 0.65});
    CHECK(mark_plain(cable, q).divide == index_list{0, 2, 4, 5});
    CHECK(mark_plain(cable, q).merge.empty());

    aancf::bending_angle_parameters<double> p;
    p.min_length = 0.25;  // L/2 = 0.25 >= 0.25: still divided
    CHECK(mark_plain(cable, q, p).divide == index_list{0, 2, 4, 5});
    p.min_length = 0.2500001;  // halves would be too short
    CHECK(mark_plain(cable, q, p).divide.empty());

    p = {};
    p.max_elements = 8;  // room for two: the largest |phi| win (0.7 and 0.65), reported in index order
    CHECK(mark_plain(cable, q, p).divide == index_list{4, 5});
    p.max_elements = 6;  // no room
    CHECK(mark_plain(cable, q, p).divide.empty());
}

TEST_CASE("policy: merge pairs bending the same way with a small total angle, greedily left to right",
          "[policy][merge]") {
    // five elements of 0.4 m: every pair is 0.8 <= 0.9 m
    const default_problem cable(line_mesh<double>(2.0, 5), paper_properties(), {}, paper_gravity);
    const auto merges = [&](std::vector<double> angles, aancf::bending_angle_parameters<double> p = {}) {
        return mark_plain(cable, arc_state(cable.mesh(), angles), p).merge;
    };
    CHECK(merges({0.1, 0.12, 0.3, 0.3, 0.3}) == index_list{0});         // 0.22 < 0.25
    CHECK(merges({-0.1, -0.12, 0.3, 0.3, 0.3}) == index_list{0});       // the other way round
    CHECK(merges({0.13, 0.13, 0.3, 0.3, 0.3}).empty());                 // 0.26 >= 0.25
    CHECK(merges({0.1, -0.1, 0.3, -0.3, 0.3}).empty());                 // opposite ways: sums 0, 0.2, 0, 0
    CHECK(merges({1e-3, -1e-3, 1e-3, -1e-3, 1e-3}).empty());            // |sum| tiny but opposite
    CHECK(merges({0.1, 0.1, 0.1, 0.3, 0.3}) == index_list{0});          // (0,1) taken, (1,2) would overlap
    CHECK(merges({0, 0, 0, 0, 0}) == index_list{0, 2});                 // straight: non-overlapping pairs
    // an exactly straight element has no direction: it merges with a neighbour bending either way
    CHECK(merges({0, 0.2, 0.3, 0.3, 0.3}) == index_list{0});
    CHECK(merges({0.3, 0.3, 0.3, -0.2, 0}) == index_list{3});
    // round-off-sized opposite angles block a merge unless straight_angle says they are straight
    aancf::bending_angle_parameters<double> p;
    CHECK(merges({0.2, -1e-12, 0.3, 0.3, 0.3}, p).empty());
    p.straight_angle = 1e-10;
    CHECK(merges({0.2, -1e-12, 0.3, 0.3, 0.3}, p) == index_list{0});
    // an element marked for division is never merged
    CHECK(merges({0.7, 0.0, 0.0, 0.3, 0.3}) == index_list{1});
}

TEST_CASE("policy: the length limit blocks L_i + L_{i+1} > l_max and allows exactly l_max", "[policy][merge]") {
    const auto merges_of = [](std::vector<double> coordinates) {
        const default_problem cable(line_mesh<double>(coordinates), paper_properties(), {}, paper_gravity);
        return mark_plain(cable, cable.straight_configuration({0, 0}, {1, 0})).merge;
    };
    CHECK(merges_of({0, 0.5, 1.0}).empty());                 // 1.0 > 0.9
    CHECK(merges_of({0, 0.45, 0.9}) == index_list{0});       // exactly 0.9
    CHECK(merges_of({0.7, 1.15, 1.6}) == index_list{0});     // 1.6 - 0.7 = 0.9000000000000001: the slack
    CHECK(merges_of({0, 0.45, 0.9000001}).empty());          // 1e-7 relative over: far beyond the slack
    CHECK(merges_of({0, 0.5, 1.0, 1.45, 1.9}) == index_list{2});  // 1.0, 0.95 blocked; 0.9 allowed
}

TEST_CASE("policy: a node with an attachment is never deleted", "[policy][merge]") {
    // four straight elements of 0.3 m: without attachments the pairs (0,1) and (2,3) merge
    default_problem cable(line_mesh<double>(1.2, 4), paper_properties(), {}, paper_gravity);
    const vec q = cable.straight_configuration({0, 0}, {1, 0});
    CHECK(mark_plain(cable, q).merge == index_list{0, 2});
    cable.add_constraint(aancf::pinned_node<double>(1, {0.3, 0}));  // node id 1, between elements 0 and 1
    CHECK(mark_plain(cable, q).merge == index_list{1});
    cable.add_point_mass({2, 0.1});                                 // node id 2
    CHECK(mark_plain(cable, q).merge == index_list{2});
    // apply_marks refuses to delete an attached node and changes nothing
    vec q1 = q, qd = vec::Zero(q.size()), qdd = vec::Zero(q.size());
    aancf::adaptation_marks bad;
    bad.merge = {0};
    CHECK_THROWS_WITH(aancf::apply_marks(cable, q1, qd, qdd, bad), Catch::Contains("attachment"));
    CHECK(cable.topology_version() == 0);
    CHECK(q1.size() == q.size());
}

TEST_CASE("policy: continuity_merge bounds the jumps of the deleted node", "[policy][merge]") {
    // A pair [0, 0.3], [0.3, 0.7] whose outer nodes turn the tangent by 0.2 rad. The middle node is placed
    // at (r_new(L1), r_new,x(L1)) minus chosen jumps, so predict_merge_jumps returns them; the slope jump
    // (<= 0.0101) turns the middle tangent by ~0.01 rad, so both elements keep bending the same way.
    const double L1 = 0.3, L2 = 0.4, delta0 = 1e-3, delta1 = 1e-2;
    const default_problem cable(line_mesh<double>(std::vector<double>{0, L1, L1 + L2}),
                                paper_properties(), {}, paper_gravity);
    Eigen::Matrix<double, 8, 1> outer;
    outer << 0, 0, 1, 0, 0.69, 0.05, std::cos(0.2), std::sin(0.2);
    const default_element merged(L1 + L2, paper_properties());
    const auto state_with_jumps = [&](double f0, double f1) {
        const v2 dq0 = f0 * delta0 * v2(0.6, 0.8), dq1 = f1 * delta1 * v2(-0.8, 0.6);
        vec q(12);
        q << outer.head<4>(), merged.position(outer, L1) - dq0, merged.slope(outer, L1) - dq1, outer.tail<4>();
        return q;
    };
    const aancf::continuity_merge<double> continuity(delta0, delta1);
    for (const auto& [f0, f1, allowed] : std::vector<std::tuple<double, double, bool>>{
             {0.99, 0.99, true}, {1.01, 0.5, false}, {0.5, 1.01, false}, {1.01, 1.01, false}}) {
        const vec q = state_with_jumps(f0, f1);
        const auto jumps = aancf::predict_merge_jumps(L1, L2, Eigen::Matrix<double, 12, 1>(q));
        // the construction is what it says: jumps as chosen up to round-off (1e-15 of O(1) coordinates)
        REQUIRE(jumps.position_norm() == Approx(f0 * delta0).margin(1e-15));
        REQUIRE(jumps.slope_norm() == Approx(f1 * delta1).margin(1e-15));
        const auto phi = aancf::bending_angles(cable, q);
        REQUIRE(phi[0] > 0);
        REQUIRE(phi[1] > 0);
        CHECK(continuity.allows(jumps) == allowed);
        CHECK(paper_marks(cable, q, {}, continuity).merge == (allowed ? index_list{0} : index_list{}));
        CHECK(paper_marks(cable, q).merge == index_list{0});  // the paper's AANCF merges
    }
}

TEST_CASE("policy: parameter validation names the parameter", "[policy]") {
    using params = aancf::bending_angle_parameters<double>;
    const auto refinement = [](params p) { return aancf::paper_adaptive_driver(p, aancf::plain_merge{}); };
    const auto rejects = [&](params p, const char* name) {
        CHECK_THROWS_AS(refinement(p), std::invalid_argument);
        CHECK_THROWS_WITH(refinement(p), Catch::Contains(name));
    };
    params p;
    CHECK_NOTHROW(refinement(p));
    p.phi_min = 0.6;  // == phi_max
    rejects(p, "phi_min");
    p = {};
    p.phi_min = 0.7;
    rejects(p, "phi_min");
    p = {};
    p.phi_min = 0;
    rejects(p, "phi_min");
    p = {};
    p.phi_max = std::numeric_limits<double>::infinity();
    rejects(p, "phi_max");
    p = {};
    p.phi_max = std::numeric_limits<double>::quiet_NaN();
    rejects(p, "phi_max");
    p = {};
    p.l_max = 0;
    rejects(p, "l_max");
    p = {};
    p.min_length = -1e-3;
    rejects(p, "min_length");
    p = {};
    p.max_elements = 0;
    rejects(p, "max_elements");
    p = {};
    p.check_every = 0;
    rejects(p, "check_every");
    p = {};
    p.straight_angle = 0.3;  // >= phi_min
    rejects(p, "straight_angle");

    CHECK_THROWS_WITH(aancf::continuity_merge<double>(0.0, 1e-2), Catch::Contains("delta0"));
    CHECK_THROWS_WITH(aancf::continuity_merge<double>(1e-3, -1.0), Catch::Contains("delta1"));
    CHECK_THROWS_AS(aancf::continuity_merge<double>(std::numeric_limits<double>::quiet_NaN(), 1e-2),
                    std::invalid_argument);

    p = {};
    p.check_every = 3;
    const auto every_third = refinement(p).rules();
    const double never = -std::numeric_limits<double>::infinity();
    CHECK_FALSE(every_third.check_due(1, 0.1, never));
    CHECK_FALSE(every_third.check_due(2, 0.2, never));
    CHECK(every_third.check_due(3, 0.3, never));
    CHECK(every_third.check_due(6, 0.6, 0.3));
}

// ------------------------------------------------------------------------------------------------------
// apply_marks
// ------------------------------------------------------------------------------------------------------

TEST_CASE("apply_marks: several divides and merges in one pass keep indices valid", "[policy][apply]") {
    std::mt19937 rng(17);
    const default_problem original(line_mesh<double>(3.0, 8), paper_properties(), {}, paper_gravity);  // L = 0.375
    const smooth_field shape(rng, 1.0, 0.2), velocity(rng, 0.0, 1.0), acceleration(rng, 0.0, 3.0);
    const vec q0 = nodal_vector(original.mesh(), shape), qd0 = nodal_vector(original.mesh(), velocity),
              qdd0 = nodal_vector(original.mesh(), acceleration);

    aancf::adaptation_marks marks;
    marks.divide = {0, 5};
    marks.merge = {2, 6};  // (2,3) deletes node id 3, (6,7) deletes node id 7
    auto problem = original;
    vec q = q0, qd = qd0, qdd = qdd0;
    const auto events = aancf::apply_marks(problem, q, qd, qdd, marks);

    REQUIRE(problem.mesh().node_count() == 9 + 2 - 2);
    REQUIRE(q.size() == problem.dofs());
    REQUIRE(qd.size() == problem.dofs());
    REQUIRE(qdd.size() == problem.dofs());
    // executed from the highest index down: merge 6, divide 5 (new id 9), merge 2, divide 0 (new id 10)
    REQUIRE(events.size() == 4);
    CHECK(events[0].change.action == mesh_action::merge);
    CHECK(events[0].change.element == 6);
    CHECK(events[1].change.action == mesh_action::divide);
    CHECK(events[1].change.element == 5);
    CHECK(events[2].change.element == 2);
    CHECK(events[3].change.element == 0);
    const std::vector<std::size_t> ids{0, 10, 1, 2, 4, 5, 9, 6, 8};
    const std::vector<double> coordinates{0, 0.1875, 0.375, 0.75, 1.5, 1.875, 2.0625, 2.25, 3.0};
    for (std::size_t j = 0; j < ids.size(); ++j) {
        CHECK(problem.mesh().node_at(j).id == ids[j]);
        CHECK(problem.mesh().node_at(j).s == Approx(coordinates[j]).margin(1e-15));  // binary fractions of 3
    }
    // events: lengths on both sides of the node, jumps of merges as the policy predicted, zero for divides
    CHECK(events[1].left_length == Approx(0.1875).margin(1e-15));
    CHECK(events[1].right_length == Approx(0.1875).margin(1e-15));
    CHECK(events[0].left_length == Approx(0.375).margin(1e-15));
    CHECK(events[1].jumps.position_norm() == 0);
    CHECK(events[1].jumps.slope_norm() == 0);
    for (std::size_t k : {0u, 2u}) {
        const std::size_t i = events[k].change.element;
        const auto predicted = aancf::predict_merge_jumps(0.375, 0.375, Eigen::Matrix<double, 12, 1>(q0.segment<12>(4 * i)));
        CHECK((events[k].jumps.position - predicted.position).norm() <= 1e-15);  // same formula, O(1) inputs
        CHECK((events[k].jumps.slope - predicted.slope).norm() <= 1e-14);
        CHECK(events[k].jumps.position_norm() > 1e-6);  // general pairs: not exact
    }
    // surviving nodes keep their coordinates exactly
    for (std::size_t j = 0; j < original.mesh().node_count(); ++j) {
        const auto k = problem.mesh().index_of(original.mesh().node_at(j).id);
        if (!k) continue;
        CHECK((q.segment<4>(4 * *k) == q0.segment<4>(4 * j)));
        CHECK((qd.segment<4>(4 * *k) == qd0.segment<4>(4 * j)));
        CHECK((qdd.segment<4>(4 * *k) == qdd0.segment<4>(4 * j)));
    }
    // where only divides happened ([0, 0.75] and [1.5, 2.25]) the fields are reproduced exactly:
    // 1e-12 of each field's largest value (as in the divide tests above)
    const auto points = sample_points(original.mesh(), 50);
    const auto scale = field_scales(original, q0, qd0, qdd0, points);
    int compared = 0;
    for (double s : points) {
        if (!(s < 0.75 || (s > 1.5 && s < 2.25))) continue;
        const auto before = sample(original, q0, qd0, qdd0, s), after = sample(problem, q, qd, qdd, s);
        REQUIRE((after.r - before.r).norm() <= 1e-12 * scale.r);
        REQUIRE((after.r_dot - before.r_dot).norm() <= 1e-12 * scale.r_dot);
        REQUIRE((after.r_dd - before.r_dd).norm() <= 1e-12 * scale.r_dd);
        REQUIRE(std::abs(after.curvature - before.curvature) <= 1e-12 * scale.curvature);
        ++compared;
    }
    CHECK(compared == 200);
}

TEST_CASE("apply_marks: invalid marks throw before anything changes", "[policy][apply]") {
    default_problem cable(line_mesh<double>(3.0, 8), paper_properties(), {}, paper_gravity);
    const vec q0 = cable.straight_configuration({0, 0}, {1, 0});
    const auto rejects = [&](index_list divide, index_list merge, const char* what) {
        aancf::adaptation_marks marks;
        marks.divide = divide;
        marks.merge = merge;
        vec q = q0, qd = vec::Zero(q0.size()), qdd = vec::Zero(q0.size());
        CHECK_THROWS_WITH(aancf::apply_marks(cable, q, qd, qdd, marks), Catch::Contains(what));
        CHECK(cable.topology_version() == 0);
        CHECK(q.size() == q0.size());
    };
    rejects({8}, {}, "out of range");
    rejects({}, {7}, "no right neighbour");
    rejects({1, 1}, {}, "twice");
    rejects({2}, {2}, "overlaps");
    rejects({3}, {2}, "overlaps");
    rejects({}, {2, 3}, "overlaps");
    vec q = q0, qd = q0, qdd(3);
    CHECK_THROWS_WITH(aancf::apply_marks(cable, q, qd, qdd, aancf::adaptation_marks{}), Catch::Contains("size"));
}

TEST_CASE("apply_marks: marking then applying on an arc shape", "[policy][apply]") {
    // 8 elements of 0.375 m: element 1 bends 0.8 rad (divide), pairs (4,5) and (6,7) bend 0.05 + 0.1 rad
    // (merge, 0.75 m <= 0.9 m); (2,3) bend 0.3 rad each (kept).
    default_problem cable(line_mesh<double>(3.0, 8), paper_properties(), {}, paper_gravity);
    const std::vector<double> angles{0.3, 0.8, 0.3, 0.3, 0.05, 0.1, 0.05, 0.1};
    vec q = arc_state(cable.mesh(), angles), qd = vec::Zero(q.size()), qdd = vec::Zero(q.size());
    const auto marks = mark_plain(cable, q);
    REQUIRE(marks.divide == index_list{1});
    REQUIRE(marks.merge == index_list{4, 6});
    aancf::apply_marks(cable, q, qd, qdd, marks);
    REQUIRE(cable.mesh().element_count() == 7);
    const auto phi = aancf::bending_angles(cable, q);
    // the merged elements keep the outer slopes: their angle is the sum (atan2 of unit vectors, 1e-14)
    CHECK(phi[5] == Approx(0.15).margin(1e-14));
    CHECK(phi[6] == Approx(0.15).margin(1e-14));
    // the divided element's halves: the arc and its Hermite cubic are symmetric about the centre, so the
    // new node's slope bisects the end tangents and each half bends 0.4 rad (round-off of r_x,m: 1e-14)
    CHECK(phi[1] == Approx(0.4).margin(1e-14));
    CHECK(phi[2] == Approx(0.4).margin(1e-14));
    // nothing more to do at the next check
    const auto next = mark_plain(cable, q);
    CHECK(next.divide.empty());
    CHECK(next.merge.empty());
}

TEST_CASE("apply_marks: events record the lengths on both sides of the node and the jumps", "[policy][apply]") {
    std::mt19937 rng(23);
    default_problem cable(line_mesh<double>(std::vector<double>{0, 0.3, 0.7, 1.2}),
                          paper_properties(), {}, paper_gravity);
    const vec q0 = nodal_vector(cable.mesh(), smooth_field(rng, 1.0, 0.2));
    vec q = q0, qd = vec::Zero(q0.size()), qdd = vec::Zero(q0.size());
    aancf::adaptation_marks marks;
    marks.divide = {2};
    marks.merge = {0};
    const auto events = aancf::apply_marks(cable, q, qd, qdd, marks);
    REQUIRE(events.size() == 2);
    // divide of [0.7, 1.2] first: halves of 0.25 (binary fractions: exact)
    CHECK(events[0].change.action == mesh_action::divide);
    CHECK(events[0].left_length == 0.25);
    CHECK(events[0].right_length == 0.25);
    // merge of [0, 0.3] and [0.3, 0.7]: L1 = 0.3 on the left, L2 = 0.4 on the right (1 ulp of rounding)
    CHECK(events[1].change.action == mesh_action::merge);
    CHECK(events[1].left_length == Approx(0.3).margin(1e-15));
    CHECK(events[1].right_length == Approx(0.4).margin(1e-15));
    const auto expected = aancf::predict_merge_jumps(0.3, 0.4, Eigen::Matrix<double, 12, 1>(q0.head<12>()));
    CHECK((events[1].jumps.position - expected.position).norm() <= 1e-15);  // O(1) coordinates, same formula
    CHECK((events[1].jumps.slope - expected.slope).norm() <= 1e-14);
    CHECK(cable.mesh().element_count() == 3);
}
