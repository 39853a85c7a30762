// Tests of the model layer (include/aancf/model/, the model side of assembly/cable_problem.hpp): gravity as a
// settable vector, time functions, every support type, distributed and follower loads, the configuration
// helpers, and model validation before a run.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include "aancf/assembly/cable_problem.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/model/time_function.hpp"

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

// --- time functions -------------------------------------------------------------------------------------

namespace {
using tf = aancf::time_function<double>;

// Central differences of f and f' with step h: truncation ~h^2 |f'''| and rounding ~eps |f| / h; with h = 1e-5 s
// and the O(1) functions and O(1 s) time scales below both are below 1e-8, so 1e-6 (absolute, on values of O(1-100))
// catches any wrong derivative (an O(1) error) with room to spare.
void check_derivatives(const tf& f, const std::vector<double>& times, double tolerance = 1e-6) {
    const double h = 1e-5;
    for (double t : times) {
        CAPTURE(f.name(), t);
        const auto s = f(t);
        CHECK(std::abs(s.rate - (f(t + h).value - f(t - h).value) / (2 * h)) <= tolerance * (1 + std::abs(s.rate)));
        CHECK(std::abs(s.acceleration - (f(t + h).rate - f(t - h).rate) / (2 * h)) <=
              tolerance * (1 + std::abs(s.acceleration)) * 10);  // f'' from differences of f': one digit less
    }
}
}  // namespace

TEST_CASE("Time functions: values and derivatives against finite differences", "[model][time]") {
    // constant
    CHECK(tf()(3.0).value == 1.0);
    CHECK(tf::constant(2.5)(-1.0).value == 2.5);
    check_derivatives(tf::constant(2.5), {-1, 0.3, 7});

    // ramp from 1 to 3 over [0.5, 1.5]: linear in between, held outside
    const tf ramp = tf::ramp(0.5, 1.5, 1, 3);
    CHECK(ramp(0.0).value == 1.0);
    CHECK(ramp(1.0).value == Approx(2.0).epsilon(1e-15));
    CHECK(ramp(2.0).value == 3.0);
    CHECK(ramp(1.0).rate == Approx(2.0).epsilon(1e-15));
    CHECK(ramp(2.0).rate == 0.0);
    check_derivatives(ramp, {0.2, 0.7, 1.2, 1.9});  // away from the kinks at 0.5 and 1.5

    // step at 0.3
    const tf step = tf::step(0.3, -1, 4);
    CHECK(step(0.2999).value == -1.0);
    CHECK(step(0.3).value == 4.0);
    check_derivatives(step, {0.1, 0.5});

    // smooth step: the quintic, with f' and f'' continuous and zero at both ends
    const tf smooth = tf::smooth_step(1.0, 3.0, 2, 6);
    CHECK(smooth(2.0).value == Approx(4.0).epsilon(1e-15));               // symmetric about the middle
    CHECK(smooth(2.0).rate == Approx(30.0 / 16 * 4 / 2).epsilon(1e-14));  // 30 x^2 (1-x)^2 jump/span at x = 1/2
    for (double t : {1.0, 3.0}) {
        CHECK(std::abs(smooth(t).rate) <= 1e-14);
        CHECK(std::abs(smooth(t).acceleration) <= 1e-14);
    }
    check_derivatives(smooth, {0.5, 1.1, 1.7, 2.5, 2.95, 3.5});

    // sine: offset + amplitude sin(2 pi (t - start)/period + phase) on [start, until], held outside
    const double pi = 3.14159265358979323846;
    const tf sine = tf::sine(0.05, 0.04, 0.3, 0.01, 0.05, 0.2);
    CHECK(sine(0.02).value == Approx(0.2 + 0.05 * std::sin(2 * pi * 0.01 / 0.04 + 0.3)).epsilon(1e-14));
    CHECK(sine(0.0).value == Approx(sine(0.01).value).epsilon(1e-15));
    CHECK(sine(0.06).value == Approx(sine(0.05).value).epsilon(1e-15));
    CHECK(sine(0.06).rate == 0.0);
    check_derivatives(sine, {0.015, 0.023, 0.031, 0.044}, 1e-5);  // |f''| ~ 1e3: relative bound
    check_derivatives(tf::sine(1.5, 2.0), {0.1, 0.77, 1.3, 5.2});

    // table: piecewise linear through the points, held beyond them
    const tf table = tf::table({0, 1, 3}, {0, 2, 1});
    CHECK(table(-1).value == 0.0);
    CHECK(table(0.5).value == Approx(1.0).epsilon(1e-15));
    CHECK(table(2.0).value == Approx(1.5).epsilon(1e-15));
    CHECK(table(2.0).rate == Approx(-0.5).epsilon(1e-15));
    CHECK(table(1.0).rate == Approx(-0.5).epsilon(1e-15));  // right-sided at a point
    CHECK(table(4.0).value == 1.0);
    check_derivatives(table, {-0.5, 0.3, 0.9, 1.5, 2.7, 3.5});
    CHECK(tf::table({2}, {7})(0).value == 7.0);

    // custom: exactly the functions given
    const tf custom = tf::custom([](double t) { return t * t * t; }, [](double t) { return 3 * t * t; },
                                 [](double t) { return 6 * t; });
    CHECK(custom(2.0).value == 8.0);
    check_derivatives(custom, {0.5, 1.5});
}

TEST_CASE("Time functions refuse bad parameters and empty functions by name", "[model][time][validation]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_WITH(tf::ramp(1, 1), Catch::Contains("end") && Catch::Contains("greater than start"));
    REQUIRE_THROWS_WITH(tf::smooth_step(0, nan), Catch::Contains("end"));
    REQUIRE_THROWS_WITH(tf::sine(1, 0), Catch::Contains("period"));
    REQUIRE_THROWS_WITH(tf::sine(1, 1, 0, 2, 1), Catch::Contains("until"));
    REQUIRE_THROWS_WITH(tf::table({}, {}), Catch::Contains("number of points"));
    REQUIRE_THROWS_WITH(tf::table({0, 1}, {0}), Catch::Contains("number of values"));
    REQUIRE_THROWS_WITH(tf::table({0, 0}, {0, 1}), Catch::Contains("strictly increasing"));
    REQUIRE_THROWS_WITH(tf::constant(nan), Catch::Contains("value"));
    REQUIRE_THROWS_WITH(tf::custom(
                            {}, [](double) { return 0.0; }, [](double) { return 0.0; }),
                        Catch::Contains("value function is empty"));
    REQUIRE_THROWS_WITH(tf::custom([](double) { return 0.0; }, [](double) { return 0.0; }, {}),
                        Catch::Contains("acceleration function is empty"));
}

// --- supports --------------------------------------------------------------------------------------------

namespace {
using constraint = aancf::node_constraint<double>;

// A 1 m steel cable (d = 1 cm) of 6 elements along +x under gravity, for the support tests.
problem_type hanging_cable(int elements = 6) {
    return problem_type(aancf::line_mesh<double>(1.0, elements), steel(), {}, vec2(0, -9.81));
}

// Phi_x against central differences of phi (exact for these linear supports up to rounding), and gamma against
// -Phi_tt by central second differences in t (x fixed; the supports have constant Phi_x, so gamma = -Phi_tt).
void check_constraint_derivatives(const constraint& c, double t) {
    CAPTURE(c.name, t);
    Eigen::VectorXd x(4), phi, phi_plus, phi_minus, gamma;
    x << 0.3, -0.1, 0.9, 0.2;
    constraint::matrix J, J_unused;
    c.evaluate(t, x, phi, J);
    REQUIRE(phi.size() == c.rows);
    REQUIRE(J.rows() == c.rows);
    REQUIRE(J.cols() == 4);
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
        Eigen::VectorXd plus = x, minus = x;
        plus(j) += h;
        minus(j) -= h;
        c.evaluate(t, plus, phi_plus, J_unused);
        c.evaluate(t, minus, phi_minus, J_unused);
        // linear in x: only rounding, ~eps |x| / h = 1e-10
        CHECK(((phi_plus - phi_minus) / (2 * h) - J.col(j)).lpNorm<Eigen::Infinity>() <= 1e-8);
    }
    const double ht = 1e-4;
    c.evaluate(t + ht, x, phi_plus, J_unused);
    c.evaluate(t - ht, x, phi_minus, J_unused);
    c.acceleration_rhs(t, x, Eigen::VectorXd::Zero(4), gamma);
    REQUIRE(gamma.size() == c.rows);
    const Eigen::VectorXd phi_tt = (phi_plus - 2 * phi + phi_minus) / (ht * ht);
    // truncation ht^2 f''''/12 (~1e-5 relative for the 0.1 s sine below), rounding eps |phi| / ht^2 ~ 1e-10
    CHECK((gamma + phi_tt).lpNorm<Eigen::Infinity>() <= 1e-4 * (1 + gamma.lpNorm<Eigen::Infinity>()));
}
}  // namespace

TEST_CASE("Support Jacobians and acceleration terms against finite differences", "[model][supports]") {
    const tf shake = tf::sine(0.02, 0.1);
    for (const constraint& c :
         {aancf::pinned_node<double>(0, {0.1, 0.2}), aancf::clamped_node<double>(0, {0, 0}, {1, 2}),
          aancf::fixed_node<double>(0, {0, 0}, {0.6, 0.8}),
          aancf::slider_node<double>(0, aancf::node_coordinate::y, 0.5),
          aancf::prescribed_coordinate<double>(0, aancf::node_coordinate::x, 0.1, shake),
          aancf::prescribed_coordinate<double>(0, aancf::node_coordinate::slope_y, 0.0, shake),
          aancf::prescribed_position<double>(0, {0, 0}, {0.1, -0.3}, shake)})
        for (double t : {0.013, 0.07}) check_constraint_derivatives(c, t);
    CHECK(aancf::node_coordinate_from_string("slope_x") == aancf::node_coordinate::slope_x);
    REQUIRE_THROWS_WITH(aancf::node_coordinate_from_string("z"), Catch::Contains("x, y, slope_x, slope_y"));
}

TEST_CASE("Each support holds its coordinates through an HHT run and leaves the others free", "[model][supports]") {
    // 0.1 s of the hanging cable (400 steps of 2.5e-4 s). The stepper enforces Phi to its constraint tolerance
    // 1e-11 at every step, so a held coordinate may differ from its value by that; 1e-10 is the bound checked.
    // A free coordinate moves by far more: the slopes turn by O(1e-2) and the sliding end moves by the sag's
    // square over the length, ~1e-5 m already at t = 0.025 s; 1e-6 separates held from free by four orders.
    struct case_ {
        const char* name;
        std::vector<constraint> supports;
        // (node index, coordinate, value at t or NaN if it must move, ...)
        std::function<void(const problem_type&, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q0)> check;
    };
    const tf shake = tf::smooth_step(0.0, 0.05, 0.0, 0.01);  // prescribed motion starting at rest
    const auto free_moves = [](double now, double before) { CHECK(std::abs(now - before) > 1e-6); };
    std::vector<case_> cases = {
        {"pinned",
         {aancf::pinned_node<double>(0, {0, 0})},
         [&](const problem_type&, double, const Eigen::VectorXd& q, const Eigen::VectorXd& q0) {
             CHECK(q.head<2>().lpNorm<Eigen::Infinity>() <= 1e-10);
             free_moves(q(3), q0(3));  // the slope turns
         }},
        {"clamped",
         {aancf::clamped_node<double>(0, {0, 0}, {1, 0})},
         [&](const problem_type&, double, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
             CHECK(q.head<2>().lpNorm<Eigen::Infinity>() <= 1e-10);
             CHECK(std::abs(q(3)) <= 1e-10);  // direction (1, 0): r_x,y = 0
         }},
        {"fixed",
         {aancf::fixed_node<double>(0, {0, 0}, {1, 0})},
         [&](const problem_type&, double, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
             CHECK((q.head<4>() - Eigen::Vector4d(0, 0, 1, 0)).lpNorm<Eigen::Infinity>() <= 1e-10);
         }},
        {"slider",
         {aancf::pinned_node<double>(0, {0, 0}), aancf::slider_node<double>(6, aancf::node_coordinate::y, 0.0)},
         [&](const problem_type&, double, const Eigen::VectorXd& q, const Eigen::VectorXd& q0) {
             CHECK(std::abs(q(4 * 6 + 1)) <= 1e-10);
             free_moves(q(4 * 6), q0(4 * 6));  // the end slides along x as the cable sags
         }},
        {"prescribed coordinate",
         {aancf::slider_node<double>(0, aancf::node_coordinate::x, 0.0),
          aancf::prescribed_coordinate<double>(0, aancf::node_coordinate::y, 0.0, shake)},
         [&](const problem_type&, double t, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
             CHECK(std::abs(q(0)) <= 1e-10);
             CHECK(std::abs(q(1) - shake(t).value) <= 1e-10);
         }},
        {"prescribed position",
         {aancf::prescribed_position<double>(0, {0, 0}, {0.02, 0.01}, shake)},
         [&](const problem_type&, double t, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
             CHECK((q.head<2>() - shake(t).value * vec2(0.02, 0.01)).lpNorm<Eigen::Infinity>() <= 1e-10);
         }},
    };
    for (auto& c : cases) {
        CAPTURE(c.name);
        problem_type cable = hanging_cable();
        for (auto& s : c.supports) cable.add_constraint(s);
        aancf::hht_index3<> stepper;
        aancf::dynamic_state<double> state;
        state.q = cable.straight_configuration({0, 0}, {1, 0});
        state.q_dot.setZero(cable.dofs());
        stepper.initialize(cable, state);
        const Eigen::VectorXd q0 = state.q;
        for (int step = 0; step < 400; ++step) {
            stepper.advance(cable, state, 2.5e-4);
            if (step % 100 == 99) c.check(cable, state.t, state.q, q0);
        }
    }
}

// --- loads --------------------------------------------------------------------------------------------

TEST_CASE("A distributed load's nodal forces do the exact virtual work of w on any cubic-exact field",
          "[model][loads]") {
    // On a non-uniform mesh, w on [0.3, 1.1] m (crossing nodes and ending inside elements). For a virtual
    // displacement that the elements represent exactly, dr(s) = c + s d (a translation plus a linear field:
    // nodal values c + s_j d, slopes d), the nodal forces' work is Int_0.3^1.1 w . (c + s d) ds exactly.
    problem_type cable(aancf::line_mesh<double>(std::vector<double>{0, 0.25, 0.7, 0.8, 1.3, 1.5}), steel());
    const vec2 w(2.0, -5.0), c(0.4, -1.3), d(0.7, 0.2);
    cable.add_distributed_load({w, 0.3, 1.1});
    Eigen::VectorXd virtual_field(cable.dofs());
    for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) {
        virtual_field.segment<2>(4 * j) = c + cable.mesh().node_at(j).s * d;
        virtual_field.segment<2>(4 * j + 2) = d;
    }
    const Eigen::VectorXd q = cable.straight_configuration({0, 0}, {1, 0}), zero = Eigen::VectorXd::Zero(cable.dofs());
    Eigen::VectorXd Q, Q_unloaded;
    cable.forces(0, q, zero, Q);
    problem_type unloaded(aancf::line_mesh<double>(std::vector<double>{0, 0.25, 0.7, 0.8, 1.3, 1.5}), steel());
    unloaded.forces(0, q, zero, Q_unloaded);
    const Eigen::VectorXd nodal = Q - Q_unloaded;
    const double a = 0.3, b = 1.1;
    const double exact = w.dot(c) * (b - a) + w.dot(d) * (b * b - a * a) / 2;
    // sums of a few dozen O(1) terms: ~1e-15 absolute
    CHECK(std::abs(virtual_field.dot(nodal) - exact) <= 1e-13);
    CHECK((translational_resultant(nodal) - (b - a) * w).norm() <= 1e-13);
    // the time function scales it, and so does the load factor
    problem_type ramped(aancf::line_mesh<double>(2.0, 4), steel());
    ramped.add_distributed_load({w, 0.0, 10.0, tf::ramp(0, 1)});  // end clipped to 2 m
    Eigen::VectorXd Q_half;
    const Eigen::VectorXd q2 = ramped.straight_configuration({0, 0}, {1, 0});
    ramped.set_load_factor(0.5);
    ramped.forces(0.5, q2, Eigen::VectorXd::Zero(ramped.dofs()), Q_half);
    problem_type reference(aancf::line_mesh<double>(2.0, 4), steel());
    Eigen::VectorXd Q_zero;
    reference.forces(0.5, q2, Eigen::VectorXd::Zero(ramped.dofs()), Q_zero);
    CHECK((translational_resultant(Q_half - Q_zero) - 0.25 * 2.0 * w).norm() <= 1e-13);
    REQUIRE_THROWS_WITH(ramped.add_distributed_load({w, 2.0, 3.0}), Catch::Contains("start"));
    REQUIRE_THROWS_WITH(ramped.add_distributed_load({w, 1.0, 0.5}), Catch::Contains("end"));
}

namespace {
/// f = -c r_dot: a line load with a damping, which says (or not) that its tangent is symmetric.
struct viscous_line_load {
    double c = 0.5;
    void force(const aancf::cable_point<double, 2>& p, aancf::line_force<double, 2>& f) const {
        f.position = -c * p.r_dot;
        f.slope.setZero();
    }
    void damping(const aancf::cable_point<double, 2>&, aancf::line_tangent<double, 2>& D) const {
        D.setZero();
        D.topLeftCorner<2, 2>().diagonal().setConstant(c);
    }
};
struct declared_symmetric : viscous_line_load {
    bool symmetric_tangent() const { return true; }
};
struct weight_only {  // no tangent at all
    void force(const aancf::cable_point<double, 2>&, aancf::line_force<double, 2>& f) const {
        f.position = vec2(0, -1);
        f.slope.setZero();
    }
};
}  // namespace

TEST_CASE("A line load added as a type counts as non-symmetric unless it says its tangent is symmetric",
          "[model][loads]") {
    problem_type cable(aancf::line_mesh<double>(1.0, 2), steel());
    CHECK_FALSE(cable.has_follower_loads());
    cable.add_line_load(weight_only{});
    CHECK_FALSE(cable.has_follower_loads());  // no tangent: nothing to be non-symmetric
    cable.add_line_load(declared_symmetric{});
    CHECK_FALSE(cable.has_follower_loads());
    cable.add_line_load(viscous_line_load{});
    CHECK(cable.has_follower_loads());  // a damping that does not say it is symmetric
}

TEST_CASE("A follower force turns with the tangent, and its load stiffness is -dQ/dq", "[model][loads]") {
    // One element, tip slope turned by theta and stretched by 1.2: the follower force (f_t, f_n) acts along
    // the rotated frame; K_load = -dQ/dq against central differences of Q (only the force depends on the slope).
    for (bool symmetric : {false, true}) {
        CAPTURE(symmetric);
        problem_type cable(aancf::line_mesh<double>(1.0, 1), steel());
        const problem_type bare(aancf::line_mesh<double>(1.0, 1), steel());
        const vec2 local(3.0, -7.0);
        cable.add_point_force(aancf::follower_force<double>(1, local, tf::constant(2.0)));
        CHECK(cable.has_follower_loads());
        const double theta = 0.7;
        Eigen::VectorXd q = cable.straight_configuration({0, 0}, {1, 0});
        q.segment<2>(6) = 1.2 * vec2(std::cos(theta), std::sin(theta));
        const Eigen::VectorXd zero = Eigen::VectorXd::Zero(cable.dofs());
        Eigen::VectorXd Q, Q_bare;
        cable.forces(0, q, zero, Q);
        bare.forces(0, q, zero, Q_bare);
        const vec2 tangent(std::cos(theta), std::sin(theta)), normal(-std::sin(theta), std::cos(theta));
        CHECK(((Q - Q_bare).segment<2>(4) - 2.0 * (local(0) * tangent + local(1) * normal)).norm() <= 1e-12);
        // the load stiffness is the difference of the two iteration matrices (c_K = 1, no mass, no damping)
        auto A = cable.iteration_matrix_pattern(), A_bare = bare.iteration_matrix_pattern();
        cable.forces_and_iteration_matrix(0, q, zero, 0, 0, 1, symmetric, Q, A);
        bare.forces_and_iteration_matrix(0, q, zero, 0, 0, 1, symmetric, Q_bare, A_bare);
        const Eigen::MatrixXd K_load = Eigen::MatrixXd(A) - Eigen::MatrixXd(A_bare);
        Eigen::MatrixXd K_fd(8, 8);
        const double h = 1e-6;
        for (int j = 0; j < 8; ++j) {
            Eigen::VectorXd plus = q, minus = q, Qp, Qm, Qbp, Qbm;
            plus(j) += h;
            minus(j) -= h;
            cable.forces(0, plus, zero, Qp);
            cable.forces(0, minus, zero, Qm);
            bare.forces(0, plus, zero, Qbp);
            bare.forces(0, minus, zero, Qbm);
            K_fd.col(j) = -((Qp - Qbp) - (Qm - Qbm)) / (2 * h);
        }
        // differences of O(10 N) forces with h = 1e-6: rounding ~1e-16 EA / h... the elastic parts cancel in
        // (Q - Q_bare) exactly (same arithmetic), so only the force's truncation h^2 ~1e-11 remains
        const Eigen::MatrixXd expected = symmetric ? Eigen::MatrixXd((K_fd + K_fd.transpose()) / 2) : K_fd;
        CHECK((K_load - expected).lpNorm<Eigen::Infinity>() <= 1e-7 * K_fd.lpNorm<Eigen::Infinity>());
        CHECK(K_fd.lpNorm<Eigen::Infinity>() > 1.0);  // not trivially zero: |f| / |r_x| ~ 10 N
        // the upper-triangle pattern (what symmetric solvers read) holds the upper half of the symmetric part
        auto U = cable.iteration_matrix_pattern(true), U_bare = bare.iteration_matrix_pattern(true);
        cable.forces_and_iteration_matrix(0, q, zero, 0, 0, 1, true, Q, U);
        bare.forces_and_iteration_matrix(0, q, zero, 0, 0, 1, true, Q_bare, U_bare);
        const Eigen::MatrixXd upper_load = Eigen::MatrixXd(U) - Eigen::MatrixXd(U_bare);
        const Eigen::MatrixXd symmetric_fd = (K_fd + K_fd.transpose()) / 2;
        CHECK((upper_load - Eigen::MatrixXd(symmetric_fd.triangularView<Eigen::Upper>())).lpNorm<Eigen::Infinity>() <=
              1e-7 * K_fd.lpNorm<Eigen::Infinity>());
    }
}

TEST_CASE("Point loads refuse empty functions and unknown nodes", "[model][loads][validation]") {
    problem_type cable(aancf::line_mesh<double>(1.0, 2), steel());
    REQUIRE_THROWS_WITH(cable.add_point_force({1, {}}), Catch::Contains("empty force function"));
    REQUIRE_THROWS_WITH(cable.add_point_force(aancf::dead_force<double>(9, {0, 1})), Catch::Contains("node id 9"));
    REQUIRE_THROWS_WITH(aancf::prescribed_node<double>(0, {}, [](double) { return vec2(0, 0); }),
                        Catch::Contains("position function is empty"));
    REQUIRE_THROWS_WITH(aancf::prescribed_node<double>(0, [](double) { return vec2(0, 0); }, {}),
                        Catch::Contains("acceleration function is empty"));
    REQUIRE_THROWS_WITH(cable.add_point_mass({1, -1.0}), Catch::Contains("mass"));
}

// --- the configuration at s, at a node, at the tip ----------------------------------------------------

TEST_CASE("Position, slope, curvature and strain at a material coordinate; node and tip positions",
          "[model][helpers]") {
    // A circular arc of radius R = 2 m, unit speed (nodes on the circle, slopes the unit tangents): the
    // interpolated curvature approximates 1/R with the element's O(h^2) error (THEORY.md section 1; h = 0.2 m
    // gives ~1e-3), the position lies on the circle to O(h^4) (~1e-5 m), the strain is O(h^2).
    const double R = 2.0, length = 2.0;
    problem_type cable(aancf::line_mesh<double>(length, 10), steel());
    Eigen::VectorXd q(cable.dofs());
    for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) {
        const double angle = cable.mesh().node_at(j).s / R;
        q.segment<2>(4 * j) = R * vec2(std::sin(angle), 1 - std::cos(angle));
        q.segment<2>(4 * j + 2) = vec2(std::cos(angle), std::sin(angle));
    }
    for (double s : {0.0, 0.37, 1.0, 1.55, 2.0}) {
        CAPTURE(s);
        const double angle = s / R;
        CHECK((cable.position(q, s) - R * vec2(std::sin(angle), 1 - std::cos(angle))).norm() <= 1e-5);
        CHECK((cable.slope(q, s) - vec2(std::cos(angle), std::sin(angle))).norm() <= 1e-4);
        CHECK(std::abs(cable.curvature(q, s) * R - 1) <= 1e-2);
        CHECK(std::abs(cable.axial_strain(q, s)) <= 1e-3);
        CHECK(cable.axial_force(q, s) == Approx(steel().EA * cable.axial_strain(q, s)).epsilon(1e-15));
        CHECK(cable.bending_moment(q, s) == Approx(steel().EI * cable.curvature(q, s)).epsilon(1e-15));
    }
    // at a node the interpolation is the nodal value exactly
    CHECK(cable.position(q, 0.6) == q.segment<2>(12));
    CHECK(cable.node_position(q, 3) == q.segment<2>(12));
    CHECK(cable.node_slope(q, 3) == q.segment<2>(14));
    CHECK(cable.tip_position(q) == q.segment<2>(40));
    CHECK(cable.start_node_id() == 0);
    CHECK(cable.end_node_id() == 10);
    CHECK(cable.node_id_at("start") == 0);
    CHECK(cable.node_id_at("end") == 10);
    CHECK(cable.node_id_at("4") == 4);
    for (const char* bad : {"11", "tip", "-1", ""})
        REQUIRE_THROWS_WITH(cable.node_id_at(bad), Catch::Contains("\"start\", \"end\" or a node index in [0, 10]"));
    REQUIRE_THROWS_WITH(cable.position(q, 2.5), Catch::Contains("outside the cable"));
    REQUIRE_THROWS_WITH(cable.node_position(q, 11), Catch::Contains("node id 11"));
    // the Element requirements are a detection trait (cable_problem static_asserts it)
    static_assert(aancf::detail::is_cable_element<aancf::ancf_cable_element<double>>::value, "the default element");
    static_assert(!aancf::detail::is_cable_element<int>::value, "not an element");
    static_assert(!aancf::detail::is_cable_element<aancf::cable_properties<double>>::value, "not an element");
    cable.divide(0);  // the new node (id 11) is index 1; the end keeps its id
    CHECK(cable.node_id_at("1") == 11);
    CHECK(cable.node_id_at("end") == 10);
}

// --- model validation at the start of a run --------------------------------------------------

TEST_CASE("check_model names contradictory and redundant supports, with their nodes", "[model][validation]") {
    const Eigen::VectorXd q = hanging_cable().straight_configuration({0, 0}, {1, 0});
    {  // clamped at (0, 0) and pinned at (0.1, 0) on node 0: no configuration satisfies both
        problem_type cable = hanging_cable();
        cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
        cable.add_constraint(aancf::pinned_node<double>(0, {0.1, 0}));
        REQUIRE_THROWS_AS(cable.check_model(0, q), std::invalid_argument);
        REQUIRE_THROWS_WITH(cable.check_model(0, q), Catch::Contains("'pinned node 0' repeats conditions of 'clamped "
                                                                     "node 0' on node 0") &&
                                                         Catch::Contains("contradictory"));
        // and the stepper refuses to start on it, with the same message (not "Newton increment is not finite")
        aancf::hht_index3<> stepper;
        aancf::dynamic_state<double> state{0, q, Eigen::VectorXd::Zero(cable.dofs()), {}, {}};
        REQUIRE_THROWS_WITH(stepper.initialize(cable, state), Catch::Contains("contradictory"));
    }
    {  // the same pin twice: consistent, but Phi_q is rank-deficient
        problem_type cable = hanging_cable();
        cable.add_constraint(aancf::pinned_node<double>(6, {1, 0}));
        cable.add_constraint(aancf::pinned_node<double>(6, {1, 0}));
        REQUIRE_THROWS_WITH(cable.check_model(0, q), Catch::Contains("redundant") && Catch::Contains("node 6"));
    }
    {  // two clamp directions on one node: their positions repeat each other, and the slopes disagree
        problem_type cable = hanging_cable();
        cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
        cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {0, 1}));
        REQUIRE_THROWS_WITH(cable.check_model(0, q), Catch::Contains("'clamped node 0' repeats conditions of "
                                                                     "'clamped node 0'"));
    }
    {  // supports on different nodes, or complementary ones on one node, are fine
        problem_type cable = hanging_cable();
        cable.add_constraint(aancf::pinned_node<double>(0, {0, 0}));
        cable.add_constraint(
            aancf::prescribed_coordinate<double>(0, aancf::node_coordinate::slope_y, 0.0, tf::constant(0)));
        cable.add_constraint(aancf::slider_node<double>(6, aancf::node_coordinate::y, 0.0));
        REQUIRE_NOTHROW(cable.check_model(0, q));
    }
}

TEST_CASE("check_model refuses a start that violates a support, naming it and the violation", "[model][validation]") {
    problem_type cable = hanging_cable();
    cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
    cable.add_constraint(aancf::pinned_node<double>(6, {8, 0}));  // the cable's end is at (1, 0): 7 m off
    const Eigen::VectorXd q = cable.straight_configuration({0, 0}, {1, 0});
    REQUIRE_THROWS_WITH(cable.check_model(0, q), Catch::Contains("violates pinned node 6 by 7"));
    aancf::hht_index3<> stepper;
    aancf::dynamic_state<double> state{0, q, Eigen::VectorXd::Zero(cable.dofs()), {}, {}};
    REQUIRE_THROWS_WITH(stepper.initialize(cable, state), Catch::Contains("violates pinned node 6"));
    // within the documented tolerance (1e-9 in the constraint's units) it is accepted
    problem_type close = hanging_cable();
    close.add_constraint(aancf::pinned_node<double>(6, {1 + 5e-10, 0}));
    REQUIRE_NOTHROW(close.check_model(0, q));
    problem_type off = hanging_cable();
    off.add_constraint(aancf::pinned_node<double>(6, {1 + 2e-9, 0}));
    REQUIRE_THROWS_WITH(off.check_model(0, q), Catch::Contains("tolerance 1e-09"));
}

TEST_CASE("User constraints of the wrong shape are refused, never read out of bounds", "[model][validation]") {
    const Eigen::VectorXd q = hanging_cable().straight_configuration({0, 0}, {1, 0});
    auto user = [](int phi_length, int rows, int columns, int gamma_length) {
        constraint c;
        c.name = "user constraint";
        c.node_ids = {2, 3};  // 8 coordinates
        c.rows = rows;
        c.evaluate = [=](double, const constraint::vector& x, constraint::vector& phi, constraint::matrix& J) {
            phi = constraint::vector::Constant(phi_length, 0.0);
            phi(0) = x(0) - x(4) + 1.0 / 6;  // the two nodes' x are 1/6 m apart on the straight cable
            J.setZero(rows, columns);
            J(0, 0) = 1;
            if (columns > 4) J(0, 4) = -1;
        };
        c.acceleration_rhs = [=](double, const constraint::vector&, const constraint::vector&, constraint::vector& g) {
            g.setZero(gamma_length);
        };
        return c;
    };
    {
        problem_type cable = hanging_cable();
        cable.add_constraint(user(1, 1, 8, 1));  // well formed
        REQUIRE_NOTHROW(cable.check_model(0, q));
    }
    {
        problem_type cable = hanging_cable();
        cable.add_constraint(user(1, 1, 4, 1));  // 4 Jacobian columns for 2 nodes
        REQUIRE_THROWS_WITH(cable.check_model(0, q), Catch::Contains("'user constraint'") &&
                                                         Catch::Contains("1 x 4 Jacobian") &&
                                                         Catch::Contains("expected length 1 and 1 x 8"));
        auto G = cable.constraint_jacobian_pattern();
        Eigen::VectorXd phi;
        REQUIRE_THROWS_AS(cable.constraints(0, q, phi, G), std::invalid_argument);
    }
    {
        problem_type cable = hanging_cable();
        cable.add_constraint(user(3, 1, 8, 1));  // phi of length 3 for 1 row
        REQUIRE_THROWS_WITH(cable.check_model(0, q), Catch::Contains("phi of length 3"));
    }
    {
        problem_type cable = hanging_cable();
        cable.add_constraint(user(1, 1, 8, 2));  // gamma of length 2
        REQUIRE_THROWS_WITH(cable.check_model(0, q), Catch::Contains("gamma of length 2"));
        Eigen::VectorXd gamma;
        REQUIRE_THROWS_AS(cable.constraint_acceleration_rhs(0, q, Eigen::VectorXd::Zero(cable.dofs()), gamma),
                          std::invalid_argument);
    }
    {
        problem_type cable = hanging_cable();
        constraint empty = user(1, 1, 8, 1);
        empty.evaluate = nullptr;
        REQUIRE_THROWS_WITH(cable.add_constraint(empty), Catch::Contains("user constraint"));
    }
}
