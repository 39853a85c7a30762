// Tests of the loads of a cable in water and on the seabed (include/aancf/loads/water.hpp, buoyancy.hpp,
// morison_drag.hpp, seabed_contact.hpp; THEORY.md section 10): the generic line-load check of every load
// (line_load_checks.hpp), planar and spatial, above and below the free surface, in still water and in a
// current, across the seabed's edge, the clip of its normal force and the friction's regularisation; the
// current's profile; the constructors' messages.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "aancf/loads/buoyancy.hpp"
#include "aancf/loads/morison_drag.hpp"
#include "aancf/loads/seabed_contact.hpp"
#include "aancf/loads/water.hpp"
#include "line_load_checks.hpp"

namespace {
using vec3 = Eigen::Vector3d;

// The sample states of line_load_checks.hpp have positions in [-2, 2]^D (points) and elements along x within
// 0.1 of the axis: with "up" along y and the free surface or the bed at height 0, about half the sample points
// are submerged or in contact, and every sample element crosses the surface or the bed's edge. In space gravity
// is inclined (up is not a coordinate axis), so that the projections on the bed are exercised in general.
const vec2 planar_gravity(0.0, -9.81);
const vec3 spatial_gravity(0.3, -9.81, 1.2);

template <int D>
Eigen::Matrix<double, D, 1> gravity();
template <>
Eigen::Matrix<double, 2, 1> gravity<2>() {
    return planar_gravity;
}
template <>
Eigen::Matrix<double, 3, 1> gravity<3>() {
    return spatial_gravity;
}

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

template <int D>
point<D> make_point(const Eigen::Matrix<double, D, 1>& r, const Eigen::Matrix<double, D, 1>& r_x,
                    const Eigen::Matrix<double, D, 1>& r_dot) {
    point<D> p;
    p.s = 0.5;
    p.t = 0.3;
    p.r = r;
    p.r_x = r_x;
    p.r_dot = r_dot;
    p.r_x_dot = Eigen::Matrix<double, D, 1>::Constant(0.1);
    return p;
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
