// Tests of the line mesh (line_mesh.hpp): construction, divide and merge records, stable ids, invalid
// arguments and the graded mesh. The state transfer and the marking policies across mesh changes are tested
// beside their code, in tests/adaptivity/state_transfer.test.cpp and marking.test.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "aancf/mesh/line_mesh.hpp"

namespace {

using aancf::line_mesh;
using aancf::mesh_action;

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
        CHECK(mesh.node_at(j).s ==
              Approx(0.5 * static_cast<double>(j)).margin(1e-15));  // j * 3 / 6: exact up to one rounding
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
            const auto it =
                std::find_if(alive.begin(), alive.end(), [&](const auto& a) { return a.first == c.node_id; });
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
