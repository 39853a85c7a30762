// Tests of the model layer (include/aancf/model/, the model side of assembly/cable_problem.hpp): gravity as a
// settable vector, the section forms inside a problem, the pure cable (EI = 0).
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "aancf/assembly/cable_problem.hpp"

namespace {
using vec2 = Eigen::Vector2d;
using problem_type = aancf::cable_problem<>;

aancf::cable_properties<double> steel() { return aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1); }

// The resultant of the translational components of a generalised force (x and y sums over all nodes).
vec2 translational_resultant(const Eigen::VectorXd& Q) {
    vec2 sum = vec2::Zero();
    for (Eigen::Index j = 0; j < Q.size() / 4; ++j) sum += Q.segment<2>(4 * j);
    return sum;
}
}  // namespace

TEST_CASE("Gravity is none by default and a settable vector", "[model][gravity]") {
    problem_type cable(aancf::line_mesh<double>(2.0, 5), steel());
    CHECK(cable.gravity() == vec2::Zero());
    CHECK(cable.gravity_force().lpNorm<Eigen::Infinity>() == 0.0);
    const Eigen::VectorXd q = cable.straight_configuration({0, 0}, {1, 0}), v = Eigen::VectorXd::Zero(cable.dofs());
    Eigen::VectorXd Q;
    cable.forces(0, q, v, Q);
    // the straight unstretched cable at rest and without gravity carries no force: only the round-off of
    // r_x interpolated from the nodes (~1e-16) times EA remains
    CHECK(Q.lpNorm<Eigen::Infinity>() <= 1e-14 * steel().axial_stiffness());

    // any direction: the resultant of Q_g on the translations is the weight m g, exactly (rho A L/2 per
    // element end, summed)
    const vec2 g(1.5, -9.81);
    cable.add_point_mass({cable.mesh().node_at(3).id, 0.25});
    cable.set_gravity(g);
    CHECK(cable.gravity() == g);
    const vec2 weight = translational_resultant(cable.gravity_force());
    const double mass = cable.total_mass();
    CHECK(mass == Approx(steel().mass_per_length() * 2.0 + 0.25).epsilon(1e-15));
    CHECK((weight - mass * g).norm() <= 1e-14 * mass * g.norm());
    // the potential is -Q_g . q, so lifting the whole cable by 1 m against g costs m |g_y|
    Eigen::VectorXd lifted = q;
    for (Eigen::Index j = 0; j < lifted.size() / 4; ++j) lifted(4 * j + 1) += 1;
    CHECK(cable.gravity_potential(lifted) - cable.gravity_potential(q) == Approx(-mass * g(1)).epsilon(1e-14));

    const double nan = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_AS(cable.set_gravity(vec2(nan, 0)), std::invalid_argument);
    REQUIRE_THROWS_WITH(cable.set_gravity(vec2(0, nan)), Catch::Contains("gravity y"));
    REQUIRE_THROWS_WITH(problem_type(aancf::line_mesh<double>(1.0, 2), steel(), {}, vec2(1 / 0.0, 0)),
                        Catch::Contains("gravity x"));
    CHECK(cable.gravity() == g);  // a refused value leaves the model as it was
}
