// Tests of the loads of a cable in water and on the seabed (include/aancf/loads/water.hpp, buoyancy.hpp,
// morison_drag.hpp, seabed_contact.hpp; THEORY.md section 10): the generic line-load check of every load
// (line_load_checks.hpp), planar and spatial, above and below the free surface, in still water and in a
// current, across the seabed's edge, the clip of its normal force and the friction's regularisation; the
// current's profile; the constructors' messages.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "aancf/analysis/static_solver.hpp"
#include "aancf/assembly/observables.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/linear_solver/chain.hpp"
#include "aancf/loads/buoyancy.hpp"
#include "aancf/loads/morison_drag.hpp"
#include "aancf/loads/seabed_contact.hpp"
#include "aancf/loads/water.hpp"
#include "line_load_checks.hpp"

// (a namespace of its own: test_loads compiles its files as one unit, CMake UNITY_BUILD)
namespace water_ground_test {

namespace {
using vec3 = Eigen::Vector3d;

// The sample states of line_load_checks.hpp have positions in [-2, 2]^D (points) and elements along x within
// 0.1 of the axis: with "up" along y and the free surface or the bed at height 0, about half the sample points
// are submerged or in contact, and every sample element crosses the surface or the bed's edge. In space gravity
// is inclined (up is not a coordinate axis), so that the projections on the bed are exercised in general.
const vec2 planar_gravity(0.0, -9.81);
const vec3 spatial_gravity(0.3, -9.81, 1.2);

// d_h = 5 cm, C_dn = 1.2, C_dt = 0.05 (the mooring line's coefficients), rho_w = 1025 kg/m^3: the drag's
// factors are 30.8 and 4.0 kg/m^2, so its forces at the sample speeds (<= 2 m/s relative) are O(1-100) N/m.
constexpr double rho_w = 1025, d_h = 0.05, C_dn = 1.2, C_dt = 0.05;

template <int D>
aancf::water_current<double, D> sheared_current() {
    // rows across the sample heights [-2, 2], with a shear in each component (and one held beyond them)
    using v = Eigen::Matrix<double, D, 1>;
    std::vector<typename aancf::water_current<double, D>::row> rows;
    rows.push_back({-1.5, v::Constant(0.2)});
    rows.push_back({-0.3, v::LinSpaced(0.6, -0.4)});
    rows.push_back({1.1, v::Constant(-0.3)});
    return aancf::water_current<double, D>::piecewise_linear(rows);
}

}  // namespace

TEST_CASE("The current is uniform or piecewise linear in the height and held beyond its rows", "[loads][water]") {
    const auto current = aancf::water_current<double, 2>::piecewise_linear({{-10.0, vec2(1, 0)}, {0.0, vec2(2, 0.5)}});
    // exact arithmetic on these values: to round-off
    CHECK((current.at(-20.0) - vec2(1, 0)).norm() == 0);
    CHECK((current.at(-5.0) - vec2(1.5, 0.25)).norm() <= 1e-15);
    CHECK((current.at(5.0) - vec2(2, 0.5)).norm() == 0);
    CHECK((current.gradient(-5.0) - vec2(0.1, 0.05)).norm() <= 1e-15);
    CHECK(current.gradient(-20.0).norm() == 0);
    CHECK(current.gradient(5.0).norm() == 0);
    const auto uniform = aancf::water_current<double, 2>::uniform(vec2(0.5, 0));
    CHECK(uniform.is_uniform());
    CHECK((uniform.at(-100.0) - vec2(0.5, 0)).norm() == 0);
    CHECK(uniform.gradient(3.0).norm() == 0);
    const aancf::water<double, 2> sea(rho_w, planar_gravity, 1.5);
    CHECK((sea.up() - vec2(0, 1)).norm() == 0);
    CHECK(sea.height(vec2(3, -2)) == -2);
    CHECK(sea.submerged(vec2(0, 1.4)));
    CHECK_FALSE(sea.submerged(vec2(0, 1.6)));
}

TEST_CASE("Bad water, drag and seabed parameters are refused with their name and value", "[loads][water][input]") {
    using Catch::Contains;
    CHECK_THROWS_WITH((aancf::water<double, 2>(-1.0, planar_gravity)), Contains("density") && Contains("-1"));
    CHECK_THROWS_WITH((aancf::water<double, 2>(rho_w, vec2::Zero())), Contains("gravity"));
    using current = aancf::water_current<double, 2>;
    const std::vector<current::row> descending{{0.0, vec2(1, 0)}, {-1.0, vec2(2, 0)}};
    CHECK_THROWS_WITH(current::piecewise_linear(descending), Contains("height of row 1") && Contains("ascending"));
    CHECK_THROWS_AS(current::piecewise_linear(std::vector<current::row>()), std::invalid_argument);
    const aancf::water<double, 2> sea(rho_w, planar_gravity);
    CHECK_THROWS_WITH((aancf::buoyancy<double, 2>(sea, 0.0)), Contains("hydrodynamic diameter"));
    CHECK_THROWS_WITH((aancf::morison_drag<double, 2>(sea, d_h, -1.2, C_dt)), Contains("C_dn") && Contains("-1.2"));
    CHECK_THROWS_WITH((aancf::morison_drag<double, 2>(sea, d_h, C_dn, -0.5)), Contains("C_dt"));
    CHECK_THROWS_WITH((aancf::seabed<double, 2>(planar_gravity, -200.0, -3e6)), Contains("stiffness"));
    CHECK_THROWS_WITH((aancf::seabed<double, 2>(planar_gravity, -200.0, 3e6, -1.0)), Contains("damping"));
    CHECK_THROWS_WITH((aancf::seabed<double, 2>(planar_gravity, -200.0, 3e6, 0.0, -0.1)), Contains("friction_axial"));
    CHECK_THROWS_WITH((aancf::seabed<double, 2>(planar_gravity, -200.0, 3e6, 0.0, 0.1, -0.2)),
                      Contains("friction_lateral"));
    CHECK_THROWS_WITH((aancf::seabed<double, 2>(planar_gravity, -200.0, 3e6, 0.0, 0.1, 0.1, 0.0)),
                      Contains("friction_velocity"));
    const aancf::seabed<double, 2> bed(planar_gravity, -200.0, 3e6);
    CHECK_THROWS_WITH((aancf::seabed_spring<double, 2>(bed, d_h, 2)), Contains("quadrature points"));
    CHECK_NOTHROW(aancf::check_seabed_in_water(bed, sea));
    CHECK_THROWS_WITH(aancf::check_seabed_in_water(aancf::seabed<double, 2>(planar_gravity, 1.0, 3e6), sea),
                      Contains("height") && Contains("surface"));
    CHECK_THROWS_WITH(aancf::check_seabed_in_water(aancf::seabed<double, 2>(vec2(1, -9.81), -200.0, 3e6), sea),
                      Contains("gravity"));
}

TEST_CASE("Buoyancy's potential and tangents agree with its force, above and below the surface",
          "[loads][water][tangent]") {
    SECTION("planar, the surface at 0 and at 0.05 (the sample element crosses both)") {
        for (const double surface : {0.0, 0.05})
            check_line_load<aancf::buoyancy<double, 2>, 2>(
                {aancf::water<double, 2>(rho_w, planar_gravity, surface), d_h});
    }
    SECTION("spatial, inclined gravity") {
        check_line_load<aancf::buoyancy<double, 3>, 3>({aancf::water<double, 3>(rho_w, spatial_gravity), d_h});
    }
    SECTION("the force where submerged is rho_w |g| A_h along up, zero above") {
        const aancf::buoyancy<double, 2> lift(aancf::water<double, 2>(rho_w, planar_gravity), d_h);
        force<2> below, above;
        lift.force(make_point<2>(vec2(0, -1), vec2(1, 0), vec2::Zero()), below);
        lift.force(make_point<2>(vec2(0, 1), vec2(1, 0), vec2::Zero()), above);
        const double expected = rho_w * 9.81 * M_PI * d_h * d_h / 4;  // 19.74 N/m
        CHECK(below.position(1) == Approx(expected).epsilon(1e-15));
        CHECK(below.position(0) == 0);
        CHECK(above.position.norm() == 0);
    }
}

TEST_CASE("Morison drag's tangents and power agree with its force, in still water and in a current",
          "[loads][water][tangent]") {
    SECTION("still water, the surface at 0.5 (the points above it feel nothing)") {
        check_line_load<aancf::morison_drag<double, 2>, 2>(
            {aancf::water<double, 2>(rho_w, planar_gravity, 0.5), d_h, C_dn, C_dt});
        check_line_load<aancf::morison_drag<double, 3>, 3>(
            {aancf::water<double, 3>(rho_w, spatial_gravity, 0.5), d_h, C_dn, C_dt});
    }
    SECTION("a uniform current: the current can drive the cable, so the power has no sign") {
        const aancf::water<double, 2> planar(rho_w, planar_gravity, 3.0,
                                             aancf::water_current<double, 2>::uniform(vec2(0.5, -0.2)));
        check_line_load<aancf::morison_drag<double, 2>, 2>({planar, d_h, C_dn, C_dt}, 0.4, 5, false);
        const aancf::water<double, 3> spatial(rho_w, spatial_gravity, 3.0,
                                              aancf::water_current<double, 3>::uniform(vec3(0.5, 0.1, -0.4)));
        check_line_load<aancf::morison_drag<double, 3>, 3>({spatial, d_h, C_dn, C_dt}, 0.4, 5, false);
    }
    SECTION("a sheared (piecewise linear) current: the stiffness on the position through dU/dh") {
        const aancf::water<double, 2> planar(rho_w, planar_gravity, 3.0, sheared_current<2>());
        check_line_load<aancf::morison_drag<double, 2>, 2>({planar, d_h, C_dn, C_dt}, 0.4, 8, false);
        const aancf::water<double, 3> spatial(rho_w, spatial_gravity, 3.0, sheared_current<3>());
        check_line_load<aancf::morison_drag<double, 3>, 3>({spatial, d_h, C_dn, C_dt}, 0.4, 8, false);
    }
    SECTION("the normal and axial parts of a known relative velocity") {
        // t = x, v_r = (0.5, -2) - 0: f = c_n |v_rn| v_rn + c_t |v_rt| v_rt = (c_t 0.25, -c_n 4)
        const aancf::water<double, 2> sea(rho_w, planar_gravity, 0.0,
                                          aancf::water_current<double, 2>::uniform(vec2(0.5, -2)));
        const aancf::morison_drag<double, 2> drag(sea, d_h, C_dn, C_dt);
        force<2> f;
        const point<2> p = make_point<2>(vec2(0, -1), vec2(1.1, 0), vec2::Zero());
        drag.force(p, f);
        CHECK(f.position(0) == Approx(0.5 * rho_w * M_PI * d_h * C_dt * 0.25).epsilon(1e-14));
        CHECK(f.position(1) == Approx(-0.5 * rho_w * d_h * C_dn * 4).epsilon(1e-14));
        // at rest in the current the drag does no work on the cable, and the fluid dissipates f . v_r
        CHECK(drag.dissipated_power(p) == 0);
        CHECK(drag.fluid_dissipation(p) == Approx(f.position.dot(vec2(0.5, -2))).epsilon(1e-14));
    }
}

TEST_CASE("The seabed's spring and resistance: tangents, potential and power agree with their forces",
          "[loads][seabed][tangent]") {
    // k d_h = 25 N/m^2 and c d_h = 20 N s/m^2 (on d_h = 0.5 m): the sample points' penetrations (<= 2 m) and
    // rates (<= 1 m/s) give forces of O(1-50) N/m, and the clip (k delta < c dh/dt) happens at small
    // penetrations rising fast. v_s = 0.3 m/s splits the sample slip speeds (<= 1.4 m/s) between the linear
    // and the saturated branch.
    const double k = 50, c = 40, d = 0.5, mu_a = 0.6, mu_l = 0.9, v_s = 0.3;
    const aancf::seabed<double, 2> planar(planar_gravity, 0.0, k, c, mu_a, mu_l, v_s);
    const aancf::seabed<double, 3> spatial(spatial_gravity, 0.0, k, c, mu_a, mu_l, v_s);
    SECTION("the spring, planar and spatial") {
        check_line_load<aancf::seabed_spring<double, 2>, 2>({planar, d});
        check_line_load<aancf::seabed_spring<double, 3>, 3>({spatial, d});
    }
    SECTION("the resistance (damping, clip, friction), planar and spatial") {
        check_line_load<aancf::seabed_resistance<double, 2>, 2>({planar, d}, 0.4, 8);
        check_line_load<aancf::seabed_resistance<double, 3>, 3>({spatial, d}, 0.4, 8);
    }
    SECTION("points at the edge, on both sides of the slip speed and in the clip") {
        const aancf::seabed_spring<double, 2> spring(planar, d);
        const aancf::seabed_resistance<double, 2> resistance(planar, d);
        // 1 mm in the bed (the central differences' step is 1e-6: they stay on one side of every kink)
        for (const double slip : {0.05, 0.29, 0.31, 1.0}) {
            CAPTURE(slip);
            const point<2> p = make_point<2>(vec2(0.3, -1e-3), vec2(1.02, 0.05), vec2(slip, -0.01));
            check_point(spring, p);
            check_point(resistance, p);
        }
        // rising at 0.5 m/s from 1 mm: k delta - c dh/dt < 0, the normal force is clipped to zero
        const point<2> rising = make_point<2>(vec2(0.3, -1e-3), vec2(1.02, 0.05), vec2(0.2, 0.5));
        CHECK(aancf::seabed_normal_force(planar, d, rising.r, rising.r_dot) == 0);
        check_point(resistance, rising);
        // just above the bed: nothing
        const point<2> above = make_point<2>(vec2(0.3, 1e-3), vec2(1.02, 0.05), vec2(0.2, -0.5));
        force<2> f;
        resistance.force(above, f);
        CHECK(f.position.norm() == 0);
        spring.force(above, f);
        CHECK(f.position.norm() == 0);
        // in space: the axial slip below v_s, the lateral one above
        const aancf::seabed_resistance<double, 3> resistance3(spatial, d);
        const vec3 r = 1e-3 * spatial_gravity.normalized();  // delta = -up . r = 1 mm
        check_point(resistance3, make_point<3>(r, vec3(1.0, 0.1, 0.2), vec3(0.25, 0.0, 0.4)));
    }
    SECTION("the friction of a known slip: full above v_s, linear below, split along the projected tangent") {
        // resting on the bed at delta = 2 mm (F_n = k d delta = 0.05 N/m), the tangent along x (rotated up by
        // 0.1: its projection on the bed is still x), slipping at (0.6, 0) and (0.15, 0) m/s along the axis
        const aancf::seabed_resistance<double, 2> resistance(planar, d);
        const double Fn = k * d * 2e-3;
        force<2> f;
        resistance.force(make_point<2>(vec2(0, -2e-3), vec2(1, 0.1), vec2(0.6, 0)), f);
        CHECK(f.position(0) == Approx(-mu_a * Fn).epsilon(1e-14));
        CHECK(f.position(1) == Approx(0).margin(1e-17));  // F_n - k d delta = -c d dh/dt = 0
        resistance.force(make_point<2>(vec2(0, -2e-3), vec2(1, 0.1), vec2(0.15, 0)), f);
        CHECK(f.position(0) == Approx(-mu_a * Fn * 0.15 / v_s).epsilon(1e-14));
        // in space, a slip across the cable takes mu_l
        const aancf::seabed<double, 3> level(vec3(0, 0, -9.81), 0.0, k, c, mu_a, mu_l, v_s);
        const aancf::seabed_resistance<double, 3> across(level, d);
        force<3> f3;
        across.force(make_point<3>(vec3(0, 0, -2e-3), vec3(1, 0, 0.1), vec3(0, 0.6, 0)), f3);
        CHECK(f3.position(1) == Approx(-mu_l * Fn).epsilon(1e-14));
        CHECK(f3.position(0) == Approx(0).margin(1e-17));
    }
}

// --- through the problem: the HHT stepper and the static solver -------------------------------------------

namespace {
// A cable of rho A = 8 kg/m with d_h = 5 cm (rho_w A_h = 2.01 kg/m): submerged weight w_s = 58.7 N/m. EA and EI
// are those of a stiff wire; the motions below are rigid translations (no strain) or close to them. Gravity is
// along -y in the plane and in space (in space the motions also leave the plane).
constexpr double line_mass = 8, wire_EA = 1e5, wire_EI = 1.0;
double submerged_weight() { return (line_mass - rho_w * M_PI * d_h * d_h / 4) * 9.81; }

template <int D>
using wire_problem = aancf::cable_problem<
    aancf::ancf_cable_element<double, aancf::green_lagrange_strain, aancf::geometric_curvature, D>>;
template <int D>
using space_vector = Eigen::Matrix<double, D, 1>;

template <int D>
space_vector<D> vertical_gravity() {
    space_vector<D> g = space_vector<D>::Zero();
    g(1) = -9.81;
    return g;
}

/// A free straight wire of 4 m with `elements` elements and gravity along -y.
template <int D>
wire_problem<D> free_wire(int elements) {
    wire_problem<D> cable(aancf::line_mesh<double>(4.0, elements),
                          aancf::cable_properties<double>::resultants(wire_EA, wire_EI, line_mass));
    cable.set_gravity(vertical_gravity<D>());
    return cable;
}

/// Straight along x from (0, y0), at rest.
template <int D>
aancf::dynamic_state<double> straight_at_rest(const wire_problem<D>& cable, double y0) {
    space_vector<D> start = space_vector<D>::Zero(), along = space_vector<D>::Zero();
    start(1) = y0;
    along(0) = 1;
    aancf::dynamic_state<double> state;
    state.q = cable.straight_configuration(start, along);
    state.q_dot.setZero(state.q.size());
    return state;
}

template <int D>
aancf::hht_index3<aancf::block_chain_solver<2 * D>> trapezoidal_stepper() {
    aancf::hht_options o;
    o.alpha = 0;  // no numerical dissipation: the trapezoidal rule, second order
    o.update = aancf::jacobian_update::every_iteration;
    return aancf::hht_index3<aancf::block_chain_solver<2 * D>>(o);
}

template <int D>
void check_sinking() {
    wire_problem<D> cable = free_wire<D>(4);
    const aancf::water<double, D> sea(rho_w, vertical_gravity<D>(), 100.0);  // the surface far above
    cable.add_line_load(aancf::buoyancy<double, D>(sea, d_h));
    cable.add_line_load(aancf::morison_drag<double, D>(sea, d_h, C_dn, 0.0));
    const double w_s = submerged_weight(), c_n = rho_w * d_h * C_dn / 2;
    const double v_T = std::sqrt(w_s / c_n), tau = line_mass * v_T / w_s;
    auto stepper = trapezoidal_stepper<D>();
    aancf::dynamic_state<double> state = straight_at_rest<D>(cable, 0.0);
    stepper.initialize(cable, state);
    const double h = 1e-3;
    double worst_v = 0, worst_y = 0;
    for (int k = 1; k <= 1000; ++k) {
        stepper.advance(cable, state, k * h - state.t);
        const double t = state.t, v = v_T * std::tanh(t / tau), y = -v_T * tau * std::log(std::cosh(t / tau));
        for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) {
            worst_v = std::max(worst_v, std::abs(-state.q_dot(2 * D * j + 1) - v));
            worst_y = std::max(worst_y, std::abs(state.q(2 * D * j + 1) - y));
        }
    }
    INFO("[sinking] D = " << D << ", v_T = " << v_T << " m/s, tau = " << tau
                          << " s: max |v - v_T tanh| / v_T = " << worst_v / v_T << ", max |y - y_exact| = " << worst_y
                          << " m, v(1 s) = " << -state.q_dot(1) << " m/s");
    CHECK(worst_v <= 1e-4 * v_T);
    CHECK(worst_y <= 1e-4 * v_T * tau);
    CHECK(-state.q_dot(1) > 0.99 * v_T);  // it did reach the terminal velocity
}

template <int D>
void check_energy_balance(const space_vector<D>& throw_velocity) {
    wire_problem<D> cable = free_wire<D>(8);
    const aancf::water<double, D> sea(rho_w, vertical_gravity<D>());
    cable.add_line_load(aancf::buoyancy<double, D>(sea, d_h));
    cable.add_line_load(aancf::morison_drag<double, D>(sea, d_h, C_dn, C_dt));
    aancf::add_seabed_contact(cable, aancf::seabed<double, D>(vertical_gravity<D>(), -1.0, 1e5, 2e3, 0.5, 0.7, 0.05),
                              d_h);
    auto stepper = trapezoidal_stepper<D>();
    aancf::dynamic_state<double> state = straight_at_rest<D>(cable, -0.99);
    for (std::size_t j = 0; j < cable.mesh().node_count(); ++j)
        state.q_dot.template segment<D>(2 * D * j) = throw_velocity;
    stepper.initialize(cable, state);
    const auto mechanical = [&](const aancf::dynamic_state<double>& s) {
        return aancf::kinetic_energy(cable, s.q_dot) + aancf::strain_energy(cable, s.q) +
               aancf::gravity_potential(cable, s.q) + aancf::line_load_potential(cable, s.t, s.q);
    };
    const auto power = [&](const aancf::dynamic_state<double>& s) {
        return aancf::line_load_dissipated_power(cable, s.t, s.q, s.q_dot) + aancf::damping_power(cable, s.q, s.q_dot);
    };
    const double E0 = mechanical(state), h = 2e-4;
    double dissipated = 0, last_power = power(state), worst = 0;
    for (int k = 1; k <= 3000; ++k) {
        stepper.advance(cable, state, k * h - state.t);
        const double P = power(state);
        dissipated += h * (last_power + P) / 2;
        last_power = P;
        worst = std::max(worst, std::abs(mechanical(state) + dissipated - E0));
    }
    const double kinetic0 = line_mass * 4.0 * throw_velocity.squaredNorm() / 2;
    INFO("[energy] D = " << D << ": initial kinetic " << kinetic0 << " J, dissipated " << dissipated
                         << " J, max |E + W - E0| " << worst << " J = " << worst / dissipated << " of it, final speed "
                         << state.q_dot.template segment<D>(0).norm() << " m/s");
    CHECK(dissipated > 0.5 * kinetic0);  // the loads did take most of it out
    CHECK(worst <= 2e-5 * dissipated);
}
}  // namespace

TEST_CASE("A horizontal cable sinking in still water reaches its terminal velocity as v_T tanh",
          "[loads][water][dynamics]") {
    // Normal drag only, no added mass (THEORY.md section 10.3): m v' = w_s - c_n v^2, v = v_T tanh(t/tau),
    // y = -v_T tau ln cosh(t/tau), v_T = sqrt(w_s/c_n) = 1.38 m/s, tau = m v_T/w_s = 0.19 s. The straight
    // horizontal cable translates rigidly (the drag is uniform along it; the consistent mass and loads of the
    // cubic reproduce a rigid translation exactly), so what remains is the trapezoidal rule's error, about
    // (h/tau)^2/12 max|v'''| tau^3 t_end/tau ~ 5e-6 v_T for h = 1 ms over 5 tau (measured: 1.4e-6): the
    // required 1e-4 v_T leaves a margin of 20, and a wrong drag factor (C_dn on pi d_h, or without the 1/2) fails
    // it by 10^4. Planar and spatial.
    check_sinking<2>();
    check_sinking<3>();
}

TEST_CASE("A cable lying on the seabed sinks into it by w_s / (k d_h)", "[loads][seabed][static]") {
    // MoorDyn's bed (k = 3e6 Pa/m, c = 3e5 Pa s/m) with friction, at h_b = -1 m: the laid cable penetrates
    // delta = w_s/(k d_h) = 0.39 mm everywhere (THEORY.md section 10.4), an exact solution of the discrete
    // equations (uniform penetration; 8 Gauss points integrate the spring's consistent force exactly). A slider
    // holds x at s = 0 (the bed resists no horizontal motion at rest); the cable starts 0.1 mm in the bed, where
    // the spring acts from the first iterate. The solver's tolerance 1e-13 relative to |q| ~ 4 m leaves an error of
    // ~1e-12 m, far below the 1e-9 m checked (2.6e-6 of delta); a bed twice as stiff or without d_h fails by delta/2.
    aancf::cable_problem<> cable(aancf::line_mesh<double>(4.0, 4),
                                 aancf::cable_properties<double>::resultants(wire_EA, wire_EI, line_mass));
    cable.set_gravity(planar_gravity);
    const double bed_height = -1.0, k = 3e6;
    const aancf::water<double, 2> sea(rho_w, planar_gravity);
    cable.add_line_load(aancf::buoyancy<double, 2>(sea, d_h));
    aancf::add_seabed_contact(cable, aancf::seabed<double, 2>(planar_gravity, bed_height, k, 3e5, 0.5, 0.5), d_h);
    cable.add_constraint(aancf::slider_node<double>(cable.start_node_id(), aancf::node_coordinate::x, 0.0));
    aancf::static_options options;
    options.tolerance = 1e-13;
    const aancf::static_result result =
        aancf::static_solver<>(options).solve(cable, cable.straight_configuration({0, bed_height - 1e-4}, {1, 0}));
    const double delta = submerged_weight() / (k * d_h);
    double worst = 0, worst_slope = 0;
    for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) {
        worst = std::max(worst, std::abs(result.q(4 * j + 1) - (bed_height - delta)));
        worst_slope = std::max(worst_slope, std::abs(result.q(4 * j + 3)));
    }
    INFO("[laid] delta = " << delta << " m: max |y - (h_b - delta)| = " << worst << " m, max |r_x,y| " << worst_slope);
    CHECK(worst <= 1e-9);
    CHECK(worst_slope <= 1e-9);
}

TEST_CASE("The energy the water and the seabed take out is the mechanical energy lost", "[loads][seabed][energy]") {
    // A free cable thrown from 1 cm above a bed (k = 1e5 Pa/m, c = 2e3 Pa s/m, mu_a = 0.5, mu_l = 0.7, v_s =
    // 5 cm/s) in water with drag (C_dn, C_dt) and buoyancy: it lands, bounces on the damped bed and slides to
    // rest by friction and drag within 0.6 s (in the plane along its axis; in space also across it, where mu_l
    // acts). E = T + U + V_g + Int V ds (buoyancy, bed spring) must lose what Int Int P ds dt (the loads'
    // dissipated power, trapezoidal over the steps) says. The trapezoidal rule (alpha = 0) conserves the energy
    // of a linear system exactly; here the error is its O(h^2) error on the nonlinear loads and the kinks
    // (landing, the slip speed): 1.9e-6 (plane) and 3.6e-6 (space) of the dissipated energy with h = 0.2 ms. 2e-5
    // leaves a margin of five; leaving out a load's power (the friction's or the bed damping's, O(1 J) here) or
    // its potential fails it by orders.
    check_energy_balance<2>(vec2(0.5, -0.3));
    check_energy_balance<3>(vec3(0.5, -0.3, 0.4));
}

TEST_CASE("A cable clamped in a current along it stretches under its axial drag", "[loads][water][static]") {
    // Statics in a current (drag on U, r_dot = 0): a wire clamped at s = 0 along x, in the uniform current U = 1 m/s
    // along x, weightless (no gravity, no buoyancy). It stays straight; the axial drag f = c_t U^2 along x
    // (c_t = 1/2 rho_w pi d_h C_dt = 4.03 kg/m^2) is carried by the axial force. With the Green-Lagrange strain
    // eps = (lambda^2 - 1)/2 and the axial force EA eps lambda, equilibrium from the free end gives
    //     (lambda^2 - 1) lambda / 2 = c_t U^2 (L - s) / EA,   x(L) = Int_0^L lambda ds,
    // solved here by Newton at each s and Simpson's rule (2000 intervals: error ~ 1e-13 m on this smooth lambda).
    // L = 10 m, EA = 1e3 N: lambda(0) - 1 = 0.039, the tip moves 0.194 m. The 8 cubic elements meet the closed
    // form at the tip to 1e-14 m (measured; nodal values of this one-dimensional problem are exact, and the
    // solver's tolerance, 1e-13 of |q| ~ 10 m, allows 1e-12 m): checked to 1e-9 m. C_dt on d_h instead of pi d_h,
    // or a drag on the normal factor, misses by 0.13 m.
    const double L = 10, EA = 1e3, U = 1;
    aancf::cable_problem<> cable(aancf::line_mesh<double>(L, 8),
                                 aancf::cable_properties<double>::resultants(EA, wire_EI, line_mass));
    const aancf::water<double, 2> sea(rho_w, planar_gravity, 100.0,
                                      aancf::water_current<double, 2>::uniform(vec2(U, 0)));
    cable.add_line_load(aancf::morison_drag<double, 2>(sea, d_h, C_dn, C_dt));
    cable.add_constraint(aancf::clamped_node<double>(cable.start_node_id(), {0, 0}, {1, 0}));
    aancf::static_options options;
    options.tolerance = 1e-13;
    const aancf::static_result result =
        aancf::static_solver<>(options).solve(cable, cable.straight_configuration({0, 0}, {1, 0}));
    const double c_t = rho_w * M_PI * d_h * C_dt / 2;
    const auto stretch = [&](double s) {
        const double n = c_t * U * U * (L - s) / EA;
        double lambda = 1 + n;
        for (int k = 0; k < 50; ++k)
            lambda -= ((lambda * lambda - 1) * lambda / 2 - n) / ((3 * lambda * lambda - 1) / 2);
        return lambda;
    };
    const int intervals = 2000;
    double tip = 0;
    for (int i = 0; i <= intervals; ++i)
        tip += (i == 0 || i == intervals ? 1 : (i % 2 == 1 ? 4 : 2)) * stretch(L * i / intervals) * L / (3 * intervals);
    const Eigen::Index last = static_cast<Eigen::Index>(4 * (cable.mesh().node_count() - 1));
    INFO("[axial current] tip x = " << std::setprecision(12) << result.q(last) << " m, closed form " << tip
                                    << " m (displacement " << tip - L << " m), difference " << result.q(last) - tip
                                    << " m, y = " << result.q(last + 1) << " m, " << result.iterations
                                    << " Newton iterations");
    CHECK(std::abs(result.q(last) - tip) <= 1e-9);
    CHECK(std::abs(result.q(last + 1)) <= 1e-12);
}

TEST_CASE("A landing element's contact force grows without a jump", "[loads][seabed][landing]") {
    // An element of L = 2 m sagging 5 cm (nodal slopes -+0.1: the parabola y0 - 0.2 xi (1 - xi)) lowered onto a bed at
    // h = 0 in steps of 10 um, from clear of it to 2 cm in (THEORY.md section 10.4): each quadrature point's force
    // k d_h delta_+ starts from zero, so the element's consistent force is continuous in its position, Lipschitz
    // with constant k d_h L on the nodes' position entries (|S| <= 1, weights summing to L): 3 N per step here. A
    // force that switched on with a finite value would show as a larger step. The first force comes once the
    // lowest point is 0.2 (g/2)^2 in the bed, g the gap between the two central points: 5.8 mm with 4 points
    // (g = 0.34), 1.7 mm with 8 (g = 0.18), as measured.
    const double k = 3e6, L = 2, step = 1e-5;
    const aancf::seabed<double, 2> bed(planar_gravity, 0.0, k);
    const auto first_touch_and_largest_change = [&](int points) {
        const aancf::seabed_spring<double, 2> spring(bed, d_h, points);
        const auto rule = aancf::gauss_legendre_unit<double>(points);
        Eigen::Matrix<double, 8, 1> e, e_dot = Eigen::Matrix<double, 8, 1>::Zero(), previous;
        double largest = 0, lowest_at_touch = 1;
        for (int i = 0; i <= 7000; ++i) {
            const double y0 = 0.05 - i * step;  // node height; the lowest point of the element is y0 - 0.05
            e << 0, y0, 1, -0.1, L, y0, 1, 0.1;
            Eigen::Matrix<double, 8, 1> Q = Eigen::Matrix<double, 8, 1>::Zero();
            aancf::line_load_element_terms<double, 2> terms;
            terms.force = &Q;
            aancf::integrate_line_load(spring, rule, 0.0, L, 0.0, e, e_dot, terms);
            if (i > 0) {
                largest = std::max({largest, std::abs(Q(1) - previous(1)), std::abs(Q(5) - previous(5))});
                if (Q(1) > 0 && previous(1) == 0) lowest_at_touch = y0 - 0.05;
            }
            previous = Q;
        }
        return std::make_pair(lowest_at_touch, largest);
    };
    const auto [touch4, change4] = first_touch_and_largest_change(4);
    const auto [touch8, change8] = first_touch_and_largest_change(8);
    const double bound = k * d_h * L * step;
    INFO("[landing] first force with the lowest point at "
         << touch4 << " m (4 points), " << touch8 << " m (8 points); largest change per step " << change4 << " N, "
         << change8 << " N; bound " << bound << " N");
    CHECK(change4 <= bound);
    CHECK(change8 <= bound);
    CHECK(touch8 > touch4);  // 8 points feel the bed at a shallower penetration
    CHECK(touch8 < 0);       // and both only once the curve is in it
}

namespace {
/// L without its vanishes_on(): every element integrated point by point, as without the skip.
template <class L, int D>
struct integrated_everywhere {
    L load;
    template <class F, class LL = L>
    auto force(const point<D>& p, F& f) const -> decltype(std::declval<const LL&>().force(p, f)) {
        load.force(p, f);
    }
    template <class T, class LL = L>
    auto stiffness(const point<D>& p, T& K) const -> decltype(std::declval<const LL&>().stiffness(p, K)) {
        load.stiffness(p, K);
    }
    template <class T, class LL = L>
    auto damping(const point<D>& p, T& C) const -> decltype(std::declval<const LL&>().damping(p, C)) {
        load.damping(p, C);
    }
    template <class LL = L>
    auto potential(const point<D>& p) const -> decltype(std::declval<const LL&>().potential(p)) {
        return load.potential(p);
    }
    template <class LL = L>
    auto dissipated_power(const point<D>& p) const -> decltype(std::declval<const LL&>().dissipated_power(p)) {
        return load.dissipated_power(p);
    }
    int quadrature_points() const { return load.quadrature_points(); }
};

/// Every term integrate_line_load gives on one element (force, c_K K + c_D D, potential, power).
template <int D>
struct element_terms {
    element_vector<D> Q = element_vector<D>::Zero();
    element_matrix<D> A = element_matrix<D>::Zero();
    double V = 0, P = 0;
    bool operator==(const element_terms& o) const {
        return (Q.array() == o.Q.array()).all() && (A.array() == o.A.array()).all() && V == o.V && P == o.P;
    }
};
/// The terms that fill `out` (with c_K = 1.3, c_D = 0.7; the potential and the power if L has them).
template <class L, int D>
aancf::line_load_element_terms<double, D> terms_into(element_terms<D>& out) {
    aancf::line_load_element_terms<double, D> terms;
    terms.force = &out.Q;
    terms.tangent = &out.A;
    terms.c_K = 1.3;
    terms.c_D = 0.7;
    if constexpr (aancf::line_load_has_potential_v<L, double, D>) terms.potential = &out.V;
    if constexpr (aancf::line_load_has_dissipation_v<L, double, D>) terms.dissipated_power = &out.P;
    return terms;
}
template <class L, int D>
element_terms<D> integrate_all(const L& load, double L_e, const element_vector<D>& e, const element_vector<D>& e_dot) {
    element_terms<D> out;
    const auto rule = aancf::gauss_legendre_unit<double>(aancf::line_load_quadrature_points(load));
    aancf::integrate_line_load(load, rule, 0.2, L_e, 0.3, e, e_dot, terms_into<L, D>(out));
    return out;
}

/// Random elements of length 1 near a bed at height 0 (nodes from 5 cm in it to 30 cm above, slopes that make
/// some sag into it between clear nodes): the spring and the resistance give the same bits with and without
/// their skip, which must take place on some of them; returns how many were skipped.
template <class L, int D>
int check_skip_is_exact(const L& load, const aancf::seabed<double, D>& bed, int samples) {
    using v = Eigen::Matrix<double, D, 1>;
    std::mt19937 random(4711);
    std::uniform_real_distribution<double> u(-1, 1);
    const v up = bed.up();
    v along = v::Zero();
    along(0) = 1;
    along = (along - along.dot(up) * up).normalized();  // a direction on the bed
    int skipped = 0;
    for (int k = 0; k < samples; ++k) {
        element_vector<D> e, e_dot;
        for (int n = 0; n < 2; ++n) {
            const double height = 0.125 + 0.175 * u(random);  // [-0.05, 0.3] m
            const v offset = 0.02 * v::NullaryExpr([&] { return u(random); });
            e.template segment<D>(2 * D * n) = n * along + height * up + offset;
            e.template segment<D>(2 * D * n + D) = along + 0.4 * u(random) * up;
            e_dot.template segment<D>(2 * D * n) = v::NullaryExpr([&] { return u(random); });
            e_dot.template segment<D>(2 * D * n + D) = 0.3 * v::NullaryExpr([&] { return u(random); });
        }
        const bool skip = load.vanishes_on(aancf::make_element_hull<double, D>(e, e_dot, 1.0));
        skipped += skip;
        const element_terms<D> with_skip = integrate_all<L, D>(load, 1.0, e, e_dot);
        const element_terms<D> without = integrate_all<integrated_everywhere<L, D>, D>({load}, 1.0, e, e_dot);
        INFO("sample " << k << (skip ? " (skipped)" : ""));
        CHECK(with_skip == without);
        if (skip) CHECK(without.Q.isZero(0));
    }
    return skipped;
}
}  // namespace

TEST_CASE("An element above the seabed is skipped only where its contact is exactly zero", "[loads][seabed][skip]") {
    // The element lies in the hull of its Bezier control points r_a, r_a + L/3 r_x,a, r_b - L/3 r_x,b, r_b; the
    // skip (seabed_clears) requires all four above the bed by 1e-12 of the hull's scale, so that it happens only
    // where the contact at every Gauss point is zero, to the bit, as the point-by-point integration shows.
    const double k = 50, c = 40, d = 0.5, mu_a = 0.6, mu_l = 0.9, v_s = 0.3;
    const aancf::seabed<double, 2> planar(planar_gravity, 0.0, k, c, mu_a, mu_l, v_s);
    const aancf::seabed<double, 3> spatial(spatial_gravity, 0.0, k, c, mu_a, mu_l, v_s);
    SECTION("random elements near the bed, planar and spatial: the same bits with and without the skip") {
        const int samples = 400;
        const int spring2 = check_skip_is_exact(aancf::seabed_spring<double, 2>(planar, d), planar, samples);
        const int resistance2 = check_skip_is_exact(aancf::seabed_resistance<double, 2>(planar, d), planar, samples);
        const int spring3 = check_skip_is_exact(aancf::seabed_spring<double, 3>(spatial, d), spatial, samples);
        const int resistance3 = check_skip_is_exact(aancf::seabed_resistance<double, 3>(spatial, d), spatial, samples);
        INFO("[skip] skipped " << spring2 << ", " << resistance2 << " (planar), " << spring3 << ", " << resistance3
                               << " (spatial) of " << samples);
        // the same elements are skipped by both parts, and a fair share of the samples in either way
        CHECK(spring2 == resistance2);
        CHECK(spring3 == resistance3);
        CHECK(spring2 >= samples / 4);
        CHECK(spring2 <= 3 * samples / 4);
        CHECK(spring3 >= samples / 4);
        CHECK(spring3 <= 3 * samples / 4);
    }
    SECTION("the margin: straight elements along the bed at a clearance h") {
        const aancf::seabed_spring<double, 2> spring(planar, d);
        const auto skipped_at = [&](double h, double slope_y) {
            element_vector<2> e, e_dot = element_vector<2>::Zero();
            e << 0, h, 1, slope_y, 1, h, 1, -slope_y;
            return spring.vanishes_on(aancf::make_element_hull<double, 2>(e, e_dot, 1.0));
        };
        CHECK(skipped_at(1e-6, 0));    // clear by 1 um: skipped
        CHECK(!skipped_at(1e-13, 0));  // within the margin (1e-12 of the hull's scale, 3 m): integrated
        CHECK(!skipped_at(-1e-6, 0));  // in the bed
        // nodes 1 cm above with slopes -+a sag by a/4 (the curve h - a xi (1 - xi)), their inner control points
        // are a/3 lower: with a = 0.035 the curve clears the bed by 1.25 mm, its hull does not (-1.7 mm)
        CHECK(!skipped_at(0.01, -0.035));
        CHECK(skipped_at(0.01, -0.02));  // a = 0.02: the hull 3.3 mm above the bed: skipped
        // a state that is not finite is never skipped
        element_vector<2> e, e_dot = element_vector<2>::Zero();
        e << 0, 1, 1, 0, 1, 1, 1, 0;
        e_dot(3) = std::numeric_limits<double>::quiet_NaN();
        CHECK(!spring.vanishes_on(aancf::make_element_hull<double, 2>(e, e_dot, 1.0)));
    }
}

namespace {
/// Random elements of length 1 with nodes from 30 cm in the bed to 10 cm above it, moving at up to 1 m/s: where
/// load.smooth_on() says so, the penetration is positive at 64 points along the element, and the load's force,
/// tangent, potential and power with its 4 Gauss points are those with 8 to round-off (there they are polynomials
/// of degree 6 in x, which 4 points integrate exactly: the difference is the sums' roundings, about 1e-15 of the
/// terms' size); the rules' integration takes the 4-point rule there and the 8-point one elsewhere. Returns how
/// many elements took the 4 points.
template <class L, int D>
int check_smooth_rule(const L& load, const aancf::seabed<double, D>& bed, int samples) {
    using v = Eigen::Matrix<double, D, 1>;
    const auto rules = aancf::make_line_load_rules<L, double, D>(load);
    REQUIRE(rules.full.size() == 8);
    REQUIRE(rules.smooth.size() == aancf::seabed_smooth_points);
    std::mt19937 random(99);
    std::uniform_real_distribution<double> u(-1, 1);
    const v up = bed.up();
    v along = v::Zero();
    along(0) = 1;
    along = (along - along.dot(up) * up).normalized();
    int whole = 0;
    for (int k = 0; k < samples; ++k) {
        element_vector<D> e, e_dot;
        for (int n = 0; n < 2; ++n) {
            const double height = -0.1 + 0.2 * u(random);  // [-0.3, 0.1] m
            e.template segment<D>(2 * D * n) = n * along + height * up;
            e.template segment<D>(2 * D * n + D) = along + 0.3 * u(random) * up;
            e_dot.template segment<D>(2 * D * n) = 0.1 * v::NullaryExpr([&] { return u(random); });
            e_dot.template segment<D>(2 * D * n + D) = 0.1 * v::NullaryExpr([&] { return u(random); });
        }
        const bool smooth = load.smooth_on(aancf::make_element_hull<double, D>(e, e_dot, 1.0));
        const auto integrate = [&](const aancf::quadrature_rule<double>& rule) {
            element_terms<D> out;
            aancf::integrate_line_load(load, rule, 0.2, 1.0, 0.3, e, e_dot, terms_into<L, D>(out));
            return out;
        };
        element_terms<D> chosen;
        aancf::line_load_shapes<double> shapes, smooth_shapes;
        aancf::integrate_line_load(load, rules, 0.2, 1.0, 0.3, e, e_dot, terms_into<L, D>(chosen), shapes,
                                   smooth_shapes);
        INFO("sample " << k << (smooth ? " (4 points)" : ""));
        CHECK(chosen == integrate(smooth ? rules.smooth : rules.full));
        if (!smooth) continue;
        ++whole;
        for (int j = 0; j <= 63; ++j)
            CHECK(bed.penetration(aancf::interpolate(aancf::hermite_shape<double>(j / 63.0, 1.0).value, e)) > 0);
        const element_terms<D> four = integrate(rules.smooth), eight = integrate(rules.full);
        CHECK((four.Q - eight.Q).norm() <= 1e-13 * eight.Q.norm());
        CHECK((four.A - eight.A).norm() <= 1e-13 * eight.A.norm());
        CHECK(std::abs(four.V - eight.V) <= 1e-13 * std::abs(eight.V));
        CHECK(std::abs(four.P - eight.P) <= 1e-13 * std::abs(eight.P));
    }
    return whole;
}
}  // namespace

TEST_CASE("An element wholly in the seabed takes 4 points where they integrate its contact exactly",
          "[loads][seabed][smooth]") {
    // k d_h delta against c d_h v_n: with k = 50, c = 5 the clip opens where the element rises faster than 10 delta
    // per second, which some of the samples do
    const double d = 0.5;
    const auto check = [&](auto dimension, const auto& gravity) {
        constexpr int D = decltype(dimension)::value;
        const aancf::seabed<double, D> bed(gravity, 0.0, 50, 5, 0.0, 0.0, 0.3);
        const aancf::seabed<double, D> rough(gravity, 0.0, 50, 5, 0.6, 0.9, 0.3);
        const int samples = 300;
        const int spring = check_smooth_rule(aancf::seabed_spring<double, D>(bed, d), bed, samples);
        const int resistance = check_smooth_rule(aancf::seabed_resistance<double, D>(bed, d), bed, samples);
        // with friction the resistance keeps its 8 points (not exact with 4), the spring takes 4 as without
        const int rough_resistance = check_smooth_rule(aancf::seabed_resistance<double, D>(rough, d), rough, samples);
        const int rough_spring = check_smooth_rule(aancf::seabed_spring<double, D>(rough, d), rough, samples);
        INFO("[smooth] D = " << D << ": 4 points on " << spring << " (spring), " << resistance << " (resistance) of "
                             << samples);
        CHECK(spring >= samples / 10);
        CHECK(spring <= 9 * samples / 10);
        CHECK(resistance >= samples / 20);  // the elements wholly in the bed and not clipped
        CHECK(resistance < spring);
        CHECK(rough_resistance == 0);
        CHECK(rough_spring == spring);
    };
    check(std::integral_constant<int, 2>(), planar_gravity);
    check(std::integral_constant<int, 3>(), spatial_gravity);
}

}  // namespace water_ground_test
