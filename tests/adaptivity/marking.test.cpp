// Tests of the bending-angle refinement policy and the merge rules on constructed shapes (markers.hpp,
// merge_rules.hpp), and of applying the marks of one pass (marks.hpp, adaptation_rules.hpp) (THEORY.md
// section 4; the paper, sections 7.2 and 7.3).
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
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
#include "cable_fixtures.hpp"

// (a namespace of its own: test_estimators compiles its files as one unit, CMake UNITY_BUILD)
namespace marking_test {

using namespace cable_fixtures;  // the paper's cable and the smooth fields, shared with state_transfer.test.cpp

namespace {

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

}  // namespace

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
    const default_problem cable(line_mesh<double>(std::vector<double>{0, 0.3, 0.7, 1.2}), paper_properties(), {},
                                paper_gravity);
    const std::vector<double> angles{0.61, -0.2, 1.3};
    const auto phi = aancf::bending_angles(cable, arc_state(cable.mesh(), angles));
    for (std::size_t i = 0; i < 3; ++i) CHECK(phi[i] == Approx(angles[i]).margin(1e-14));  // atan2 of unit vectors
}

TEST_CASE("policy: divide when |phi| > phi_max, subject to min_length and max_elements", "[policy][divide]") {
    const default_problem cable(line_mesh<double>(3.0, 6), paper_properties(), {},
                                paper_gravity);  // L = 0.5: no merge (1.0 > 0.9)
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
    CHECK(merges({0.1, 0.12, 0.3, 0.3, 0.3}) == index_list{0});    // 0.22 < 0.25
    CHECK(merges({-0.1, -0.12, 0.3, 0.3, 0.3}) == index_list{0});  // the other way round
    CHECK(merges({0.13, 0.13, 0.3, 0.3, 0.3}).empty());            // 0.26 >= 0.25
    CHECK(merges({0.1, -0.1, 0.3, -0.3, 0.3}).empty());            // opposite ways: sums 0, 0.2, 0, 0
    CHECK(merges({1e-3, -1e-3, 1e-3, -1e-3, 1e-3}).empty());       // |sum| tiny but opposite
    CHECK(merges({0.1, 0.1, 0.1, 0.3, 0.3}) == index_list{0});     // (0,1) taken, (1,2) would overlap
    CHECK(merges({0, 0, 0, 0, 0}) == index_list{0, 2});            // straight: non-overlapping pairs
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
    CHECK(merges_of({0, 0.5, 1.0}).empty());                      // 1.0 > 0.9
    CHECK(merges_of({0, 0.45, 0.9}) == index_list{0});            // exactly 0.9
    CHECK(merges_of({0.7, 1.15, 1.6}) == index_list{0});          // 1.6 - 0.7 = 0.9000000000000001: the slack
    CHECK(merges_of({0, 0.45, 0.9000001}).empty());               // 1e-7 relative over: far beyond the slack
    CHECK(merges_of({0, 0.5, 1.0, 1.45, 1.9}) == index_list{2});  // 1.0, 0.95 blocked; 0.9 allowed
}

TEST_CASE("policy: a node with an attachment is never deleted", "[policy][merge]") {
    // four straight elements of 0.3 m: without attachments the pairs (0,1) and (2,3) merge
    default_problem cable(line_mesh<double>(1.2, 4), paper_properties(), {}, paper_gravity);
    const vec q = cable.straight_configuration({0, 0}, {1, 0});
    CHECK(mark_plain(cable, q).merge == index_list{0, 2});
    cable.add_constraint(aancf::pinned_node<double>(1, {0.3, 0}));  // node id 1, between elements 0 and 1
    CHECK(mark_plain(cable, q).merge == index_list{1});
    cable.add_point_mass({2, 0.1});  // node id 2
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
    const default_problem cable(line_mesh<double>(std::vector<double>{0, L1, L1 + L2}), paper_properties(), {},
                                paper_gravity);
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

namespace {
// A merge rule that allows every pair and records the candidates it was asked about.
struct recording_merge {
    std::vector<aancf::merge_candidate<double>>* asked;
    bool allows(const aancf::merge_candidate<double>& c) const {
        asked->push_back(c);
        return true;
    }
};
}  // namespace

TEST_CASE("policy: a merge rule reads each candidate's lengths L_i, L_{i+1} and L_i + L_{i+1}", "[policy][merge]") {
    // a straight cable on a graded mesh (no two neighbours of the same length): every pair bends by 0 < phi_min
    // and is under l_max = 0.9 m, so the rule is asked about the pairs the greedy pass reaches
    const default_problem cable(line_mesh<double>(std::vector<double>{0, 0.1, 0.25, 0.45, 0.7, 0.85}),
                                paper_properties(), {}, paper_gravity);
    std::vector<aancf::merge_candidate<double>> asked;
    const auto marks = paper_marks(cable, cable.straight_configuration({0, 0}, {1, 0}), {}, recording_merge{&asked});
    REQUIRE(asked.size() >= 2);
    CHECK(marks.merge.size() == asked.size());  // all allowed
    for (const auto& c : asked) {
        CAPTURE(c.first);
        const double L1 = cable.mesh().element_length(c.first), L2 = cable.mesh().element_length(c.first + 1);
        // the same differences of node coordinates as line_mesh::element_length: equal to the bit
        CHECK(c.length_left() == L1);
        CHECK(c.length_right() == L2);
        // s_right - s_left against L1 + L2: one rounding of a coordinate below 1 m apart (ulp 1.1e-16)
        CHECK(c.merged_length() == Approx(L1 + L2).margin(1e-15));
    }
}

TEST_CASE("policy: the driver and its policies give back the parameters they were made with, defaults filled in",
          "[policy]") {
    aancf::bending_angle_parameters<double> p;
    p.phi_max = 0.5;
    p.phi_min = 0.2;
    p.straight_angle = 1e-3;
    const auto driver = aancf::paper_adaptive_driver(p, aancf::continuity_merge<double>(2e-4, 3e-2));
    CHECK(driver.estimator().straight_angle() == 1e-3);
    CHECK(driver.marker().divide_above() == 0.5);  // phi_max
    CHECK(driver.marker().merge_below() == 0.2);   // phi_min
    CHECK(driver.merge_rule().delta0() == 2e-4);
    CHECK(driver.merge_rule().delta1() == 3e-2);
    // the documented defaults
    CHECK(aancf::bending_angle_estimator().straight_angle() == 0);
    CHECK(aancf::continuity_merge<double>().delta0() == 1e-4);
    CHECK(aancf::continuity_merge<double>().delta1() == 1e-2);
    const aancf::tolerance_marker tolerance(1e-3);
    CHECK(tolerance.tolerance() == 1e-3);
    CHECK(tolerance.coarsening_margin() == 4);
    CHECK(aancf::tolerance_marker(1e-3, 2.5).coarsening_margin() == 2.5);
    const aancf::fraction_marker fraction(0.3);
    CHECK(fraction.theta() == 0.3);
    CHECK(fraction.coarsen_fraction() == 0.01);
    CHECK(fraction.tolerance() == 0);
    const aancf::fraction_marker given(1.0, 0.05, 1e-4);
    CHECK(given.theta() == 1.0);
    CHECK(given.coarsen_fraction() == 0.05);
    CHECK(given.tolerance() == 1e-4);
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
        const auto predicted =
            aancf::predict_merge_jumps(0.375, 0.375, Eigen::Matrix<double, 12, 1>(q0.segment<12>(4 * i)));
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
    default_problem cable(line_mesh<double>(std::vector<double>{0, 0.3, 0.7, 1.2}), paper_properties(), {},
                          paper_gravity);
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

}  // namespace marking_test
