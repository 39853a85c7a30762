// Tests of the loads as types (include/aancf/loads/): one generic check that every line load passes (its
// stiffness and damping against central differences of its force, its potential's gradient against its
// force, its integral over an element against the element's tangent, and a dead load's exact consistent
// force against the Gauss integral of its point values; in line_load_checks.hpp, which the tests of the water's
// and the seabed's loads share), one that every point load passes, both run on the
// library's loads and on loads defined in this file only; and a beam on a Winkler foundation, a load added as
// a type with no library file changed, against Hetenyi's solution for a point load.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "aancf/analysis/static_solver.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/loads/distributed_load.hpp"
#include "aancf/loads/gravity.hpp"
#include "aancf/loads/line_load.hpp"
#include "aancf/loads/point_load.hpp"

#include "line_load_checks.hpp"

// (a namespace of its own: test_loads compiles its files as one unit, CMake UNITY_BUILD)
namespace line_loads_test {

namespace {

// --- loads of this test only ---------------------------------------------------------------------------

/// A Winkler elastic foundation: a bed of springs k [N/m^2] that pulls the cable's centre line back to the
/// straight line through `origin` along the unit `direction`, f = -k (I - d d^T)(r - origin).
struct winkler_foundation {
    double k;
    vec2 origin = vec2::Zero();
    vec2 direction = vec2::UnitX();

    Eigen::Matrix2d across() const { return Eigen::Matrix2d::Identity() - direction * direction.transpose(); }
    void force(const point<2>& p, aancf::line_force<double, 2>& f) const {
        f.position = -k * (across() * (p.r - origin));
        f.slope.setZero();
    }
    void stiffness(const point<2>&, tangent<2>& K) const {
        K.setZero();
        K.topLeftCorner<2, 2>() = k * across();
    }
    double potential(const point<2>& p) const { return k / 2 * (across() * (p.r - origin)).squaredNorm(); }
};

/// Quadratic drag in still fluid, f = -c |r_dot| r_dot (c [N s^2/m^3]): a damping that depends on the state.
template <int D>
struct quadratic_drag {
    double c;
    void force(const point<D>& p, force<D>& f) const {
        f.position = -c * p.r_dot.norm() * p.r_dot;
        f.slope.setZero();
    }
    void damping(const point<D>& p, tangent<D>& Dm) const {
        const double speed = p.r_dot.norm();
        Dm.setZero();
        Dm.template topLeftCorner<D, D>() =
            c * (speed * Eigen::Matrix<double, D, D>::Identity() + p.r_dot * p.r_dot.transpose() / speed);
    }
    double dissipated_power(const point<D>& p) const { return c * std::pow(p.r_dot.norm(), 3); }
    int quadrature_points() const { return 5; }
};

/// A pressure p [N/m^2 times the cable's width, N/m per unit stretch] normal to the planar cable, f = p J r_x
/// (J the +90 degree turn): a follower load whose stiffness is not symmetric.
struct normal_pressure {
    double p;
    void force(const point<2>& x, force<2>& f) const {
        f.position = p * vec2(-x.r_x(1), x.r_x(0));
        f.slope.setZero();
    }
    void stiffness(const point<2>&, tangent<2>& K) const {
        K.setZero();
        K.topRightCorner<2, 2>() << 0, p, -p, 0;  // -d(p J r_x)/dr_x = -p J
    }
};

/// A mooring of one node: a linear spring k [N/m] to the fixed point p0 and a spring c [N] that holds the
/// node's slope to d0, a point load.
struct anchor_spring {
    std::size_t node_id;
    double k, c;
    vec2 p0, d0;
    void nodal_force(double, const aancf::nodal_state<double, 2>& x, aancf::nodal_state<double, 2>& F) const {
        F << -k * (x.head<2>() - p0), -c * (x.tail<2>() - d0);
    }
    void nodal_stiffness(double, const aancf::nodal_state<double, 2>&, tangent<2>& K) const {
        K.setZero();
        K.topLeftCorner<2, 2>().diagonal().setConstant(k);
        K.bottomRightCorner<2, 2>().diagonal().setConstant(c);
    }
    double nodal_potential(double, const aancf::nodal_state<double, 2>& x) const {
        return k / 2 * (x.head<2>() - p0).squaredNorm() + c / 2 * (x.tail<2>() - d0).squaredNorm();
    }
};

/// The point-load checks of P at random nodal states: stiffness and potential against its force.
template <class P, int D>
void check_point_load(const P& load) {
    aancf::check_point_load<P, double, D>();
    std::mt19937 random(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 5; ++k) {
        aancf::nodal_state<double, D> x;
        for (int d = 0; d < D; ++d) x(d) = 2 * u(random), x(D + d) = (d == 0 ? 1.0 : 0.0) + 0.2 * u(random);
        const double t = 0.3;
        const auto F = [&](const aancf::nodal_state<double, D>& y) {
            aancf::nodal_state<double, D> out;
            load.nodal_force(t, y, out);
            return Eigen::VectorXd(out);
        };
        tangent<D> K = tangent<D>::Zero();
        if constexpr (aancf::point_load_has_stiffness_v<P, double, D>) load.nodal_stiffness(t, x, K);
        check_close(K, minus_central_differences(F, x, fd_step), "point-load stiffness");
        if constexpr (aancf::point_load_has_potential_v<P, double, D>) {
            const auto V = [&](const aancf::nodal_state<double, D>& y) {
                return Eigen::VectorXd::Constant(1, load.nodal_potential(t, y));
            };
            check_close(F(x).transpose(), minus_central_differences(V, x, fd_step), "point-load potential gradient");
        }
    }
}
}  // namespace

TEST_CASE("Every point load's stiffness and potential agree with its force", "[loads][point][tangent]") {
    check_point_load<anchor_spring, 2>({0, 30.0, 2.0, vec2(2.1, 0.2), vec2(1, 0)});
    check_point_load<aancf::point_force<double, 2>, 2>(
        aancf::dead_force<double>(0, vec2(3, -30), aancf::time_function<double>::ramp(0, 1)));
    check_point_load<aancf::point_force<double, 3>, 3>(aancf::dead_force<double, 3>(0, Eigen::Vector3d(3, -30, 5)));
    check_point_load<aancf::point_force<double, 2>, 2>(aancf::follower_force<double>(0, vec2(4, -30)));
}

TEST_CASE("Every line load's tangents, potential and exact force agree with its point values", "[loads][tangent]") {
    SECTION("gravity, planar and spatial") {
        check_line_load<aancf::gravity_load<double, 2>, 2>({vec2(0.3, -9.81), 2.5});
        check_line_load<aancf::gravity_load<double, 3>, 3>({Eigen::Vector3d(0.3, -9.81, 1.2), 2.5});
    }
    SECTION("a distributed load over part of the element, with a time function") {
        aancf::distributed_load<double, 2> load{vec2(3, -50), 0.55, 0.9, aancf::time_function<double>::ramp(0, 1)};
        check_line_load<decltype(load), 2>(load);  // the element is [0.4, 1.1]: the load covers [0.55, 0.9]
        aancf::distributed_load<double, 3> spatial{Eigen::Vector3d(3, -50, 7)};
        check_line_load<decltype(spatial), 3>(spatial);
    }
    SECTION("loads of this test: a Winkler foundation, quadratic drag, a normal pressure") {
        check_line_load<winkler_foundation, 2>({250.0, vec2(0, 0.1), vec2(1, 1).normalized()});
        check_line_load<quadratic_drag<2>, 2>({1.3});
        check_line_load<quadratic_drag<3>, 3>({1.3});
        check_line_load<normal_pressure, 2>({40.0});
    }
}

TEST_CASE("A line load added as a type enters the problem's forces, tangent and energy", "[loads][problem]") {
    // the iteration matrix with the foundation and the drag against central differences of forces()
    aancf::cable_problem<> cable(aancf::line_mesh<double>(2.0, 4),
                                 aancf::cable_properties<double>::resultants(1e3, 2.0, 1.5, 0.01));
    cable.set_gravity({0, -9.81});
    cable.add_line_load(winkler_foundation{80.0});
    cable.add_line_load(quadratic_drag<2>{0.7});
    cable.add_line_load(normal_pressure{5.0});
    cable.add_point_load(anchor_spring{cable.mesh().node_at(2).id, 30.0, 2.0, vec2(1.1, 0.2), vec2(1, 0.1)});
    cable.add_point_force(aancf::follower_force<double>(cable.end_node_id(), vec2(4, -30)));
    REQUIRE(cable.line_loads().size() == 3);
    REQUIRE(cable.point_loads().size() == 1);
    CHECK(cable.line_loads()[0].target<winkler_foundation>() != nullptr);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd q = cable.straight_configuration({0, 0}, {1, 0}), v(cable.dofs());
    for (Eigen::Index i = 0; i < q.size(); ++i) q(i) += 0.05 * u(random), v(i) = u(random);
    for (const double load_factor : {1.0, 0.4}) {
        cable.set_load_factor(load_factor);
        const auto A = [&](double c_K, double c_D) {
            auto matrix = cable.iteration_matrix_pattern();
            Eigen::VectorXd Q;
            cable.forces_and_iteration_matrix(0.2, q, v, 0, c_D, c_K, false, Q, matrix);
            return Eigen::MatrixXd(matrix);
        };
        const auto forces = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& x_dot) {
            Eigen::VectorXd Q;
            cable.forces(0.2, x, x_dot, Q);
            return Q;
        };
        // tolerance as above; the element's elastic forces (EA = 1e3) set the scale
        check_close(A(1, 0),
                    minus_central_differences([&](const Eigen::VectorXd& x) { return forces(x, v); }, q, fd_step),
                    "problem stiffness");
        check_close(A(0, 1),
                    minus_central_differences([&](const Eigen::VectorXd& x) { return forces(q, x); }, v, fd_step),
                    "problem damping");
    }
    cable.set_load_factor(1);
    // the foundation's energy: k/2 Int y^2 ds, here from the problem's Gauss integration against a fine
    // trapezoidal sum of the interpolated y (4 Gauss points integrate the degree-6 y^2 exactly; the sum's error
    // with 4000 intervals is ~ h^2/12 (y^2)'' ~ 1e-8 of it: relative 1e-6 leaves a margin)
    double trapezoid = 0;
    const int intervals = 4000;
    for (int k = 0; k <= intervals; ++k) {
        const double s = 2.0 * k / intervals, y = cable.position(q, s)(1);
        trapezoid += (k == 0 || k == intervals ? 0.5 : 1.0) * y * y * 2.0 / intervals;
    }
    CHECK(aancf::line_load_potential(cable, 0.2, q) == Approx(80.0 / 2 * trapezoid).epsilon(1e-6));
    CHECK(aancf::line_load_dissipated_power(cable, 0.2, q, v) > 0);
    const vec2 r2 = q.segment<2>(8), a2 = q.segment<2>(10);
    CHECK(aancf::point_load_potential(cable, 0.2, q) ==
          Approx(15.0 * (r2 - vec2(1.1, 0.2)).squaredNorm() + 1.0 * (a2 - vec2(1, 0.1)).squaredNorm()).epsilon(1e-14));
    // the node of a point load cannot be merged away
    CHECK_THROWS_AS(cable.merge(1), std::logic_error);
    // a divide keeps the loads (they are rebuilt for the new mesh)
    cable.divide(1);
    CHECK(cable.line_loads().size() == 3);
}

TEST_CASE("A beam on a Winkler foundation under a point load matches Hetenyi's solution", "[loads][winkler]") {
    // w(x) = P beta / (2 k) e^(-beta |x|) (cos beta x + sin beta x), beta = (k / (4 EI))^(1/4), for an infinite
    // beam. Here EI = 1 N m^2, k = 100 N/m^2: beta = 5^(1/2) = 2.236 1/m. The beam spans x in [-10, 10] m
    // (22 / beta each side: the infinite beam's deflection there is e^-22 ~ 3e-10 of w(0), so pinned ends change
    // nothing measurable), 200 elements of 0.1 m (beta h = 0.22). P = 1e-3 N gives w(0) = 1.1e-5 m: slopes of
    // beta w ~ 2.5e-5, so the geometric nonlinearity of the element (relative ~ slope^2 ~ 1e-9) and the axial
    // stretch (EA = 1e6 N) are far below the comparison's tolerance.
    const double EI = 1.0, k = 100.0, P = 1e-3, half = 10.0;
    const double beta = std::pow(k / (4 * EI), 0.25);
    const int elements = 200;
    aancf::cable_problem<> beam(aancf::line_mesh<double>(2 * half, elements),
                                aancf::cable_properties<double>::resultants(1e6, EI, 1.0));
    beam.add_constraint(aancf::pinned_node<double>(beam.start_node_id(), vec2(-half, 0)));
    beam.add_constraint(aancf::pinned_node<double>(beam.end_node_id(), vec2(half, 0)));
    beam.add_point_force(aancf::dead_force<double>(beam.mesh().node_at(elements / 2).id, vec2(0, -P)));
    beam.add_line_load(winkler_foundation{k});  // the test's own type: no library file knows it
    aancf::static_options options;
    options.tolerance = 1e-13;  // relative to |q| ~ 10 m: 1e-12 m, far below w(0) = 1.1e-5 m
    const aancf::static_result result =
        aancf::static_solver<>(options).solve(beam, beam.straight_configuration({-half, 0}, {1, 0}));
    const double w0 = P * beta / (2 * k);
    // Cubic Hermite elements with the consistent foundation converge as (beta h)^4: (0.22)^4 = 2.5e-3, with the
    // small constant of the cubic's interpolation error (1/384 for the deflection of a beam element), ~1e-5 of
    // w(0); the tolerance 1e-4 w(0) leaves a margin of ten, and a wrong foundation (k twice as large: w(0) 16%
    // smaller) or a missing one fails it by orders of magnitude.
    for (const double x_beta : {0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0}) {
        const double x = x_beta / beta;
        const double exact = w0 * std::exp(-beta * x) * (std::cos(beta * x) + std::sin(beta * x));
        for (const double side : {-1.0, 1.0}) {
            const double w = -beam.position(result.q, half + side * x)(1);
            INFO("x = " << side * x << " m: w = " << w << " m, Hetenyi " << exact << " m");
            CHECK(std::abs(w - exact) <= 1e-4 * w0);
        }
    }
    // the bed carries the load: k Int w dx = P
    double bed = 0;
    const int intervals = 20000;
    for (int i = 0; i <= intervals; ++i) {
        const double s = 2 * half * i / intervals;
        bed += (i == 0 || i == intervals ? 0.5 : 1.0) * k * -beam.position(result.q, s)(1) * 2 * half / intervals;
    }
    // (trapezoidal sum with 1e-3 m intervals: relative error ~ (beta dx)^2 / 12 ~ 4e-7; the pinned ends carry
    // e^-22 of P)
    CHECK(bed == Approx(P).epsilon(1e-5));
}

}  // namespace line_loads_test
