// Tests of the contact with a rigid circle or cylinder (include/aancf/loads/obstacle_contact.hpp, THEORY.md section
// 11.1): the generic line-load check (line_load_checks.hpp) of the spring and the resistance, planar and spatial,
// fixed, moving and turning, across the contact's edge, the clip and both branches of the friction; the friction
// of a known slip and the surface velocity of a turning obstacle; the skip of elements that clear a fixed obstacle;
// a cable wrapped over a frictionless circle under an end tension T (the pressure T/rho, the resultant 2 T sin
// (theta/2), the wrap angle); a helix of 1.5 turns (the wrap angle 3 pi); the energy balance of a wire dropped on
// a fixed, turning and moving circle; the constructor's messages.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "aancf/analysis/static_solver.hpp"
#include "aancf/assembly/observables.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/linear_solver/chain.hpp"
#include "aancf/loads/obstacle_contact.hpp"
#include "line_load_checks.hpp"

// (a namespace of its own: test_loads compiles its files as one unit, CMake UNITY_BUILD)
namespace obstacle_contact_test {

namespace {
using vec3 = Eigen::Vector3d;
using tf = aancf::time_function<double>;

template <int D>
using obstacle = aancf::rigid_obstacle<double, D>;

// The sample states of line_load_checks.hpp: points in [-2, 2]^D, elements from x = s0 to s0 + 0.7 within 0.1 of
// the x axis. The obstacle's centre (0.75, -1.2) with R + d_h/2 = 1.25 puts about a third of the sample points in
// contact and every sample element across the contact's edge (its middle 1.2 +- 0.1 from the centre, its ends
// 1.25 +- 0.1). k d_h = 25 N/m^2, c d_h = 20 N s/m^2, as the seabed's test: forces of O(1-30) N/m, the clip at
// small penetrations opening fast; v_s = 0.3 m/s splits the sample slips (<= 1.4 m/s, with the spin <= 4 m/s)
// between the friction's branches. In space the axis is inclined (not a coordinate axis), so that the
// projections across it are exercised in general.
constexpr double radius = 1.0, d_h = 0.5, k = 50, c = 40, mu = 0.6, v_s = 0.3;
const vec3 inclined_axis(0.3, 0.2, 1.0);

/// The obstacle; `moving`: its centre on sines (rates of O(0.5 m/s) at the samples' t = 0.3); `omega`: its spin.
template <int D>
obstacle<D> make_obstacle(bool moving, double omega, double friction = mu) {
    std::array<tf, D> centre;
    const double at[3] = {0.75, -1.2, 0.1};
    for (int i = 0; i < D; ++i)
        centre[i] = moving ? tf::sine(0.2 + 0.05 * i, 1.7 + 0.3 * i, 0.4 * i, 0.0, 10.0, at[i]) : tf::constant(at[i]);
    Eigen::Matrix<double, D, 1> axis = Eigen::Matrix<double, D, 1>::Unit(D - 1);
    if constexpr (D == 3) axis = inclined_axis;
    return obstacle<D>(centre, radius, k, c, friction, v_s, tf::constant(omega), axis);
}

/// The resistance without its dissipated power: on a moving obstacle the power is not -f . r_dot (it books the
/// obstacle's work on the spring, THEORY.md section 11.1), which check_point would compare with; it is checked
/// on its own below.
template <int D>
struct resistance_tangents {
    aancf::obstacle_resistance<double, D> load;
    void force(const point<D>& p, force<D>& f) const { load.force(p, f); }
    void stiffness(const point<D>& p, tangent<D>& K) const { load.stiffness(p, K); }
    void damping(const point<D>& p, tangent<D>& Dm) const { load.damping(p, Dm); }
    int quadrature_points() const { return load.quadrature_points(); }
};

template <int D>
void check_all(bool moving, double omega) {
    const obstacle<D> o = make_obstacle<D>(moving, omega);
    check_line_load<aancf::obstacle_spring<double, D>, D>({o, d_h}, 0.4, 8);
    if (moving)
        check_line_load<resistance_tangents<D>, D>({{o, d_h}}, 0.4, 8);
    else  // a turning obstacle drives the cable: -f . r_dot has no sign
        check_line_load<aancf::obstacle_resistance<double, D>, D>({o, d_h}, 0.4, 8, omega == 0);
}

/// The fixed obstacle turning at 2 rad/s, its spring and resistance, and the spring of the obstacle moving.
template <int D>
struct sample_contact {
    obstacle<D> o = make_obstacle<D>(false, 2.0);
    aancf::obstacle_spring<double, D> spring{o, d_h};
    aancf::obstacle_resistance<double, D> resistance{o, d_h};
    aancf::obstacle_spring<double, D> moving{make_obstacle<D>(true, 2.0), d_h};
};

/// A random element of length L near the obstacle o: its first node (distance + spread u) x (a vector in the unit
/// box) from the centre, u in [-1, 1], its second one L further along a random direction; nodal slopes along it,
/// each bent by `bend` times a vector in the unit box; rates in the unit box.
template <int D>
std::pair<element_vector<D>, element_vector<D>> random_element(std::mt19937& random, const obstacle<D>& o,
                                                               double distance, double spread, double L, double bend) {
    using v = Eigen::Matrix<double, D, 1>;
    std::uniform_real_distribution<double> u(-1, 1);
    element_vector<D> e, e_dot;
    const v start = o.centre(0) + (distance + spread * u(random)) * v::NullaryExpr([&] { return u(random); });
    const v along = v::NullaryExpr([&] { return u(random); }).normalized();
    for (int n = 0; n < 2; ++n) {
        e.template segment<D>(2 * D * n) = start + n * L * along;
        e.template segment<D>(2 * D * n + D) = along + bend * v::NullaryExpr([&] { return u(random); });
        e_dot.template segment<D>(2 * D * n) = v::NullaryExpr([&] { return u(random); });
        e_dot.template segment<D>(2 * D * n + D) = v::NullaryExpr([&] { return u(random); });
    }
    return {e, e_dot};
}
}  // namespace

TEST_CASE("Bad obstacle parameters are refused with their name", "[loads][obstacle][input]") {
    const std::array<tf, 2> centre{tf::constant(0.0), tf::constant(0.0)};
    const auto message = [&](auto&& make) {
        try {
            make();
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no exception");
    };
    using o2 = obstacle<2>;
    CHECK_THAT(message([&] { o2(centre, 0.0, k); }), Catch::Contains("radius"));
    CHECK_THAT(message([&] { o2(centre, -1.0, k); }), Catch::Contains("radius"));
    CHECK_THAT(message([&] { o2(centre, std::numeric_limits<double>::quiet_NaN(), k); }), Catch::Contains("radius"));
    CHECK_THAT(message([&] { o2(centre, 1.0, 0.0); }), Catch::Contains("stiffness"));
    CHECK_THAT(message([&] { o2(centre, 1.0, k, -1.0); }), Catch::Contains("damping"));
    CHECK_THAT(message([&] { o2(centre, 1.0, k, c, -0.1); }), Catch::Contains("friction"));
    CHECK_THAT(message([&] { o2(centre, 1.0, k, c, mu, 0.0); }), Catch::Contains("friction_velocity"));
    const std::array<tf, 3> centre3{tf::constant(0.0), tf::constant(0.0), tf::constant(0.0)};
    CHECK_THAT(message([&] { obstacle<3>(centre3, 1.0, k, c, mu, v_s, tf::constant(0), vec3::Zero()); }),
               Catch::Contains("axis"));
    CHECK(message([&] { obstacle<3>(centre3, 1.0, k, c, mu, v_s, tf::constant(0), vec3(0, 2, 0)); }) == "no exception");
    const o2 fine(centre, 1.0, k);
    CHECK_THAT(message([&] { aancf::obstacle_spring<double, 2>(fine, 0.0); }),
               Catch::Contains("hydrodynamic diameter"));
    CHECK_THAT(message([&] { aancf::obstacle_resistance<double, 2>(fine, d_h, 3); }),
               Catch::Contains("quadrature points"));
}

TEST_CASE("The obstacle's spring and resistance: tangents, potential and power agree with their forces",
          "[loads][obstacle][tangent]") {
    SECTION("fixed, planar and spatial") {
        check_all<2>(false, 0.0);
        check_all<3>(false, 0.0);
    }
    SECTION("turning (a driven sheave), planar and spatial") {
        check_all<2>(false, 2.0);
        check_all<3>(false, -2.0);
    }
    SECTION("moving and turning, planar and spatial") {
        check_all<2>(true, 1.5);
        check_all<3>(true, 1.5);
    }
}

TEST_CASE("The obstacle's forces at known states: the normal law, the clip, the friction against a turning surface",
          "[loads][obstacle][force]") {
    // A fixed circle of R = 1 about the origin, d_h = 0.5 (contact at rho < 1.25); the point at rho = 1.2 on the
    // direction (0.6, 0.8): delta = 5 cm, F_n = k d_h delta = 1.25 N/m at rest
    const double omega = 2.0;
    const obstacle<2> o({tf::constant(0.0), tf::constant(0.0)}, radius, k, c, mu, v_s, tf::constant(omega));
    const aancf::obstacle_spring<double, 2> spring(o, d_h);
    const aancf::obstacle_resistance<double, 2> resistance(o, d_h);
    const vec2 n(0.6, 0.8), t(-0.8, 0.6), r = 1.2 * n;  // t = a x n: the sense of the turning
    const double Fn = k * d_h * 0.05;
    CHECK(o.penetration(r, 0.3, d_h) == Approx(0.05).epsilon(1e-14));
    force<2> fs, fr;
    // co-rotating with the sheave at the centre line's radius: no slip, no friction, only the spring
    resistance.force(make_point<2>(r, t, omega * 1.2 * t), fr);
    spring.force(make_point<2>(r, t, omega * 1.2 * t), fs);
    CHECK((fs.position - Fn * n).norm() <= 1e-14);  // round-off of O(1) values
    CHECK(fr.position.norm() <= 1e-15);
    // at rest on the turning sheave (slip -omega rho t = -2.4 m/s, above v_s): the full mu F_n along the turning
    resistance.force(make_point<2>(r, t, vec2::Zero()), fr);
    CHECK((fr.position - mu * Fn * t).norm() <= 1e-15);
    // slipping slowly backwards (0.1 m/s below the sheave's speed, below v_s): mu F_n 0.1 / v_s; and the normal
    // rate 0.01 m/s inwards adds c d_h 0.01 to F_n
    resistance.force(make_point<2>(r, t, (omega * 1.2 - 0.1) * t - 0.01 * n), fr);
    const double Fn_damped = Fn + c * d_h * 0.01;
    CHECK((fr.position - (c * d_h * 0.01 * n + mu * Fn_damped * (0.1 / v_s) * t)).norm() <= 1e-14);
    // opening faster than k delta / c = 6.25 cm/s: F_n clipped to zero, the resistance cancels the spring
    resistance.force(make_point<2>(r, t, 0.1 * n), fr);
    CHECK((fr.position + Fn * n).norm() <= 1e-14);
    // outside (rho = 1.3): nothing
    resistance.force(make_point<2>(1.3 * n, t, vec2::Zero()), fr);
    spring.force(make_point<2>(1.3 * n, t, vec2::Zero()), fs);
    CHECK(fr.position.norm() == 0);
    CHECK(fs.position.norm() == 0);
    // in space the distance is from the axis: along the axis nothing changes
    const obstacle<3> cylinder({tf::constant(0.0), tf::constant(0.0), tf::constant(0.0)}, radius, k, c, mu, v_s,
                               tf::constant(omega), vec3(0, 0, 3));
    const aancf::obstacle_spring<double, 3> spring3(cylinder, d_h);
    const aancf::obstacle_resistance<double, 3> resistance3(cylinder, d_h);
    force<3> f3;
    spring3.force(make_point<3>(vec3(0.72, 0.96, 5.0), vec3(0, 0, 1), vec3::Zero()), f3);
    CHECK((f3.position - Fn * vec3(0.6, 0.8, 0)).norm() <= 1e-14);
    // a slip along the axis above v_s: friction mu F_n against it, plus the turning's across it: the sum of the
    // two is along the unit slip (-2.4 t + 0.5 z) of the cable relative to the surface
    resistance3.force(make_point<3>(vec3(0.72, 0.96, 5.0), vec3(0, 0, 1), vec3(0, 0, 0.5)), f3);
    const vec3 slip = vec3(0, 0, 0.5) - omega * 1.2 * vec3(-0.8, 0.6, 0);
    CHECK((f3.position + mu * Fn * slip.normalized()).norm() <= 1e-14);
}

TEST_CASE("A moving obstacle's power books its work on the spring's potential", "[loads][obstacle][energy]") {
    // The spring's V = k d_h delta^2 / 2 depends on t through c(t): along a path r(t) = r + (t - t0) r_dot,
    // dV/dt = -f_s . r_dot + f_s . c_dot, so that d(T + U + V)/dt = (f_s + f_r) . r_dot + dV/dt = -P with P the
    // resistance's dissipated_power (THEORY.md section 11.1). Checked against a central difference of V along the
    // path (h = 1e-6 s: truncation ~1e-12 of V''' and round-off ~1e-10 of |V| / h on these O(1) values).
    std::mt19937 random(11);
    int in_contact = 0;
    const obstacle<2> moving = make_obstacle<2>(true, 1.5);
    const obstacle<3> moving3 = make_obstacle<3>(true, 1.5);
    const auto check = [&](const auto& o, auto dimension) {
        constexpr int D = decltype(dimension)::value;
        const aancf::obstacle_spring<double, D> spring(o, d_h);
        const aancf::obstacle_resistance<double, D> resistance(o, d_h);
        for (int sample = 0; sample < 40; ++sample) {
            const point<D> p = sample_point<D>(random, 0.5);
            const auto V = [&](double h) {
                point<D> q = p;
                q.t += h;
                q.r += h * p.r_dot;
                return spring.potential(q);
            };
            const double h = 1e-6, dV = (V(h) - V(-h)) / (2 * h);
            force<D> fs, fr;
            spring.force(p, fs);
            resistance.force(p, fr);
            const double P = resistance.dissipated_power(p);
            in_contact += fs.position.norm() > 0;
            CHECK(dV == Approx(-(fs.position + fr.position).dot(p.r_dot) - P).margin(1e-8));
        }
    };
    check(moving, std::integral_constant<int, 2>());
    check(moving3, std::integral_constant<int, 3>());
    CHECK(in_contact >= 8);  // the check did meet the contact (13 of the 80 samples; the disc is a sixth of the box)
}

TEST_CASE("An element clear of a fixed obstacle is skipped only where its contact is exactly zero",
          "[loads][obstacle][skip]") {
    // Random elements of length 1 about 1-3 m from the centre of an obstacle of reach R + d_h/2 = 1.25 m:
    // where vanishes_on() says so, every part of both loads is exactly zero at each Gauss point (the skip changes
    // no bit); it must happen on some of them, not all; a moving obstacle is never skipped.
    const auto check = [](auto dimension) {
        constexpr int D = decltype(dimension)::value;
        const auto& [o, spring, resistance, moving] = sample_contact<D>();
        std::mt19937 random(4711);
        const auto rule = aancf::gauss_legendre_unit<double>(8);
        int skipped = 0, samples = 400;
        for (int k = 0; k < samples; ++k) {
            const auto [e, e_dot] = random_element<D>(random, o, 1.3, 0.6, 1.0, 0.5);
            const auto hull = aancf::make_element_hull<double, D>(e, e_dot, 1.0);
            const bool skip = spring.vanishes_on(hull);
            CHECK(skip == resistance.vanishes_on(hull));
            CHECK(!moving.vanishes_on(hull));
            if (!skip) continue;
            ++skipped;
            for (std::size_t g = 0; g < rule.size(); ++g) {
                const auto shape = aancf::hermite_shape<double>(rule.points[g], 1.0);
                point<D> p;
                p.t = 0.3;
                p.r = aancf::interpolate(shape.value, e);
                p.r_x = aancf::interpolate(shape.dx, e);
                p.r_dot = aancf::interpolate(shape.value, e_dot);
                p.r_x_dot = aancf::interpolate(shape.dx, e_dot);
                tangent<D> K, C, Ks;
                force<D> fs, fr;
                spring.force(p, fs);
                resistance.force(p, fr);
                spring.stiffness(p, Ks);
                resistance.stiffness(p, K);
                resistance.damping(p, C);
                CHECK((fs.position.isZero(0) && fs.slope.isZero(0) && fr.position.isZero(0) && fr.slope.isZero(0)));
                CHECK((K.isZero(0) && C.isZero(0) && Ks.isZero(0)));
                CHECK(spring.potential(p) == 0);
                CHECK(resistance.dissipated_power(p) == 0);
            }
        }
        INFO("[skip] D = " << D << ": skipped " << skipped << " of " << samples);
        CHECK(skipped >= samples / 8);  // measured: 89 (plane) and 83 (space) of 400
        CHECK(skipped <= 7 * samples / 8);
    };
    check(std::integral_constant<int, 2>());
    check(std::integral_constant<int, 3>());
    // the margin: a straight element tangent to the circle at a clearance h
    const obstacle<2> o({tf::constant(0.0), tf::constant(0.0)}, radius, k);
    const aancf::obstacle_spring<double, 2> spring(o, d_h);
    const auto skipped_at = [&](double h) {
        element_vector<2> e, e_dot = element_vector<2>::Zero();
        const double y = radius + d_h / 2 + h;
        e << -0.5, y, 1, 0, 0.5, y, 1, 0;
        return spring.vanishes_on(aancf::make_element_hull<double, 2>(e, e_dot, 1.0));
    };
    CHECK(skipped_at(1e-6));
    CHECK(!skipped_at(1e-13));  // within the margin, 1e-12 of the hull's scale (4.5 m) and the reach
    CHECK(!skipped_at(-1e-6));
}

TEST_CASE("An element the obstacle touches whole takes the smooth rule, only where its contact has no edge",
          "[loads][obstacle][smooth]") {
    // Random elements of length 0.3 about 0.8-1.4 m from the centre of an obstacle of reach R + d_h/2 = 1.25 m:
    // where smooth_on() says so, the penetration is positive at every one of 64 points along the element (no edge:
    // the claim that lets 4 Gauss points do), and the element is integrated with the 4-point rule, else with the
    // 8-point one, to the bit; it must happen on some of the elements, not all; never on a moving obstacle.
    const auto check = [](auto dimension) {
        constexpr int D = decltype(dimension)::value;
        using v = Eigen::Matrix<double, D, 1>;
        const auto& [o, spring, resistance, moving] = sample_contact<D>();
        const auto rules = aancf::make_line_load_rules<aancf::obstacle_spring<double, D>, double, D>(spring);
        REQUIRE(rules.full.size() == 8);
        REQUIRE(rules.smooth.size() == aancf::obstacle_smooth_points);
        std::mt19937 random(815);
        const double L = 0.3;
        int touched = 0, samples = 400;
        for (int k = 0; k < samples; ++k) {
            // not a structured binding: the lambdas below capture e and e_dot, which C++17 allows only for variables
            const auto element = random_element<D>(random, o, 1.1, 0.3, L, 0.3);  // a std::pair
            const element_vector<D>& e = element.first;
            const element_vector<D>& e_dot = element.second;
            const auto hull = aancf::make_element_hull<double, D>(e, e_dot, L);
            const bool whole = spring.smooth_on(hull);
            CHECK(whole == resistance.smooth_on(hull));
            CHECK(!moving.smooth_on(hull));
            if (whole) {
                ++touched;
                for (int j = 0; j <= 63; ++j) {
                    const v r = aancf::interpolate(aancf::hermite_shape<double>(L * j / 63.0, L).value, e);
                    CHECK(o.penetration(r, 0.3, d_h) > 0);
                }
            }
            // the rules' integration is the chosen rule's: the force and c_K K + c_D D
            using terms_type = std::pair<element_vector<D>, element_matrix<D>>;
            const auto terms_into = [](terms_type& out) {
                out = {element_vector<D>::Zero(), element_matrix<D>::Zero()};
                aancf::line_load_element_terms<double, D> terms;
                terms.force = &out.first;
                terms.tangent = &out.second;
                terms.c_K = 1.3;
                terms.c_D = 0.7;
                return terms;
            };
            const auto integrate = [&](const auto& load, const aancf::quadrature_rule<double>& rule) {
                terms_type out;
                aancf::integrate_line_load(load, rule, 0.2, L, 0.3, e, e_dot, terms_into(out));
                return out;
            };
            const auto with_rules = [&](const auto& load) {
                terms_type out;
                aancf::line_load_shapes<double> shapes, smooth_shapes;
                aancf::integrate_line_load(load, rules, 0.2, L, 0.3, e, e_dot, terms_into(out), shapes, smooth_shapes);
                return out;
            };
            const auto& chosen = whole ? rules.smooth : rules.full;
            CHECK(with_rules(spring) == integrate(spring, chosen));
            CHECK(with_rules(resistance) == integrate(resistance, chosen));
        }
        INFO("[smooth] D = " << D << ": touched whole " << touched << " of " << samples);
        CHECK(touched >= samples / 10);  // measured: 313 (plane) and 326 (space) of 400
        CHECK(touched <= 9 * samples / 10);
    };
    check(std::integral_constant<int, 2>());
    check(std::integral_constant<int, 3>());
    // the margin: a straight element along a radius, its farthest point rho from the centre
    const obstacle<2> o({tf::constant(0.0), tf::constant(0.0)}, radius, k);
    const aancf::obstacle_spring<double, 2> spring(o, d_h);
    const auto touched_at = [&](double rho) {
        element_vector<2> e, e_dot = element_vector<2>::Zero();
        e << rho - 0.2, 0, 1, 0, rho, 0, 1, 0;
        return spring.smooth_on(aancf::make_element_hull<double, 2>(e, e_dot, 0.2));
    };
    const double reach = radius + d_h / 2;
    CHECK(touched_at(reach - 1e-6));
    CHECK(!touched_at(reach - 1e-13));  // within the margin, 1e-12 of the hull's scale and the reach
    CHECK(!touched_at(reach + 1e-6));
}

// --- through the problem: a cable wrapped over a frictionless circle ---------------------------------------

namespace {
template <int D>
using wire_problem = aancf::cable_problem<
    aancf::ancf_cable_element<double, aancf::green_lagrange_strain, aancf::geometric_curvature, D>>;

/// The string's path over the circle of radius rho about the origin in the plane of (x, y): up the line x = -rho
/// from (-rho, -a) to the tangent point, clockwise over the arc of angle theta, then straight along t(theta) =
/// (sin theta, cos theta) for b; position and unit tangent at arc length s.
std::pair<vec2, vec2> wrapped_path(double s, double rho, double theta, double a) {
    if (s <= a) return {vec2(-rho, s - a), vec2(0, 1)};
    if (s <= a + rho * theta) {
        const double phi = M_PI - (s - a) / rho;  // the polar angle, from pi down to pi - theta
        return {rho * vec2(std::cos(phi), std::sin(phi)), vec2(std::sin(M_PI - phi), std::cos(M_PI - phi))};
    }
    const double phi = M_PI - theta;
    const vec2 along(std::sin(theta), std::cos(theta));
    return {rho * vec2(std::cos(phi), std::sin(phi)) + (s - a - rho * theta) * along, along};
}

struct wrap_result {
    double wrap_angle, contact_force, pressure_error;  ///< summary; max |F_n - T/rho| / (T/rho) in the arc's middle
    Eigen::VectorXd resultant, expected;
    int iterations;
};

/// A wire (EA = 1e8 N, EI = 1e-3 N m^2: the bending length sqrt(EI/T) is 1 mm) pinned at the foot of the straight
/// part a = 0.5 m below the tangent point, over a frictionless circle of R = 0.5 m (d_h = 2 cm), pulled by the dead
/// force T = 1 kN along t(theta) at its free end, 0.5 m beyond the arc; `elements` elements; in space the whole
/// set-up rotated by `rotation` (the circle a cylinder of axis rotation e_z). Solved by the static solver from the
/// string's path (at rho = R + d_h/2 - T/(k d_h rho), with the stretch 1 + T/EA), k d_h = kd.
template <int D>
wrap_result wrapped_statics(double theta, int elements, const Eigen::Matrix3d& rotation, double kd) {
    using v = Eigen::Matrix<double, D, 1>;
    const double R = 0.5, d = 0.02, T = 1e3, EA = 1e8, EI = 1e-3, a = 0.5, b = 0.5;
    const double reach = R + d / 2, rho = reach - T / (kd * reach), stretch = 1 + T / EA;
    const double path_length = a + rho * theta + b;  // stretched; the reference length is path_length / stretch
    const auto embed = [&](const vec2& x) {
        v out;
        if constexpr (D == 2)
            out = x;
        else
            out = rotation * vec3(x(0), x(1), 0);
        return out;
    };
    std::array<tf, D> centre;
    for (int i = 0; i < D; ++i) centre[i] = tf::constant(0.0);
    v axis = v::Unit(D - 1);
    if constexpr (D == 3) axis = rotation.col(2);
    const obstacle<D> circle(centre, R, kd / d, 0.0, 0.0, 1e-3, tf::constant(0), axis);
    wire_problem<D> cable(aancf::line_mesh<double>(path_length / stretch, elements),
                          aancf::cable_properties<double>::resultants(EA, EI, 1.0));
    aancf::add_obstacle_contact(cable, circle, d);
    Eigen::VectorXd q(2 * D * (elements + 1));
    for (int j = 0; j <= elements; ++j) {
        const auto [r, t] = wrapped_path(path_length * j / elements, rho, theta, a);
        q.template segment<D>(2 * D * j) = embed(r);
        q.template segment<D>(2 * D * j + D) = stretch * embed(t);
    }
    cable.add_constraint(aancf::pinned_node<double, D>(cable.start_node_id(), embed(vec2(-rho, -a))));
    const v pull = T * embed(vec2(std::sin(theta), std::cos(theta)));
    cable.add_point_force(aancf::dead_force<double, D>(cable.mesh().nodes().back().id, pull));
    aancf::static_options options;
    options.tolerance = 1e-12;
    const aancf::static_result result = aancf::static_solver<>(options).solve(cable, q);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
    const auto summary = aancf::obstacle_contact(cable, circle, d, 0.0, result.q, zero);
    // the pressure at the Gauss points within the arc's middle (15 degrees clear of its ends)
    const aancf::obstacle_spring<double, D> spring(circle, d);
    const auto rule = aancf::gauss_legendre_unit<double>(8);
    double worst = 0;
    for (std::size_t i = 0; i < cable.mesh().element_count(); ++i)
        for (std::size_t g = 0; g < rule.size(); ++g) {
            const double L_e = cable.mesh().element_length(i), x = rule.points[g] * L_e;
            const auto shape = aancf::hermite_shape<double>(x, L_e);
            point<D> p;
            p.t = 0;
            p.r = aancf::interpolate(shape.value, result.q.template segment<4 * D>(2 * D * i));
            p.r_x = aancf::interpolate(shape.dx, result.q.template segment<4 * D>(2 * D * i));
            vec2 in_plane;  // the point in the set-up's plane
            if constexpr (D == 2)
                in_plane = p.r;
            else
                in_plane = (rotation.transpose() * p.r).template head<2>();
            const double turned = M_PI - std::atan2(in_plane(1), in_plane(0));  // from the first tangent point
            if (turned < 15 * M_PI / 180 || turned > theta - 15 * M_PI / 180) continue;
            force<D> f;
            spring.force(p, f);
            worst = std::max(worst, std::abs(f.position.norm() - T / rho) / (T / rho));
        }
    wrap_result out;
    out.wrap_angle = summary.wrap_angle;
    out.contact_force = summary.contact_force;
    out.pressure_error = worst;
    out.resultant = summary.resultant;
    out.expected = T * embed(vec2(0, 1)) - pull;  // the pin's reaction -T e_y and the pull balance it
    out.iterations = result.iterations;
    return out;
}
}  // namespace

TEST_CASE("A cable wrapped over a frictionless circle: pressure T/rho, resultant 2 T sin(theta/2), the wrap angle",
          "[loads][obstacle][static]") {
    // The string's equilibrium over a frictionless circle: the tension T is constant, the pressure per unit length
    // is T/rho (times the stretch 1 + 1e-5), and the contact's resultant on the cable balances the pin's reaction
    // -T e_y and the pull T t(theta): T (e_y - t(theta)), of size 2 T sin(theta/2). k d_h = 1e8 N/m^2 makes the
    // penetration T/(k d_h rho) = 20 um (4e-5 of R). 120 elements of 15-22 mm (48 to 70 over the arc), plane and
    // space (the set-up rotated out of the coordinate planes: the cylinder's axis inclined).
    //   pressure: within the arc's middle (15 degrees clear of its ends) the Gauss points' F_n meet T/rho to 1e-3.
    //     What they miss is the cubic's misfit of the arc, O(R (L_e/rho)^4 / 384) ~ 1e-9 m, against the 20 um
    //     penetration, and the stretch (1e-5): measured <= 1.1e-4 (60 elements: 9e-3, the misfit 16 times larger).
    //   resultant: 1e-4 of 2 T sin(theta/2) (measured <= 1.5e-5): the pin's reaction is along the straight part,
    //     vertical to within the penetration over its length (4e-5) and the bending (EI/T over 0.5 m).
    //   wrap angle: the turning of the cable over its contact is theta to half an element's angle L_e/rho: the
    //     cubic element that holds a tangent point has a linear curvature and turns partly outside the contact
    //     (measured <= 0.05 L_e/rho here, 0.46 on 60 elements).
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(0.4, vec3(1, 0, 0)) * Eigen::AngleAxisd(-0.7, vec3(0, 1, 0))).toRotationMatrix();
    const int elements = 120;
    const double T = 1e3, rho = 0.51;
    for (const double theta : {M_PI / 2, 2 * M_PI / 3, M_PI}) {
        const wrap_result plane = wrapped_statics<2>(theta, elements, rotation, 1e8);
        const wrap_result space = wrapped_statics<3>(theta, elements, rotation, 1e8);
        const double element_angle = (1.0 + rho * theta) / elements / rho;
        for (const wrap_result* w : {&plane, &space}) {
            INFO("[wrap] theta = " << theta << ": wrap angle " << w->wrap_angle << " (error " << w->wrap_angle - theta
                                   << " = " << (w->wrap_angle - theta) / element_angle << " L_e/rho), |resultant| "
                                   << w->contact_force << " against 2 T sin(theta/2) = " << 2 * T * std::sin(theta / 2)
                                   << " (vector error " << (w->resultant - w->expected).norm()
                                   << "), max pressure error " << w->pressure_error << ", " << w->iterations
                                   << " Newton iterations");
            CHECK(w->pressure_error <= 1e-3);
            CHECK((w->resultant - w->expected).norm() <= 1e-4 * 2 * T * std::sin(theta / 2));
            CHECK(w->contact_force == Approx(w->resultant.norm()).epsilon(1e-15));
            CHECK(std::abs(w->wrap_angle - theta) <= element_angle / 2);
        }
    }
}

TEST_CASE("The wrap angle of a helix of one and a half turns round a cylinder is 3 pi", "[loads][obstacle][wrap]") {
    // A cable laid on a helix of radius rho = R + d_h/2 - 1 mm (1 mm deep in the contact all along) and pitch
    // 0.3 m round the cylinder of axis e_z, rotated out of the coordinate axes, its nodal positions and slopes
    // those of the helix: every Gauss point is in contact (the cubic's misfit of the helix, ~rho (L/rho)^4 / 384 =
    // 1.3e-7 m with 96 elements, is far below the 1 mm), so the contact is one stretch, and the turning of the
    // tangent across the axis from the first node to the last is the angle swept, 3 pi, whatever the Gauss points
    // between (the sum of the turnings telescopes): to round-off, 1e-12.
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(0.3, vec3(0, 1, 0)) * Eigen::AngleAxisd(1.1, vec3(1, 0, 0))).toRotationMatrix();
    const double R = 0.5, d = 0.02, rho = R + d / 2 - 1e-3, pitch = 0.3, turns = 1.5;
    const double climb = pitch / (2 * M_PI), speed = std::hypot(rho, climb);  // |dr/dphi|
    const int elements = 96;
    const double length = 2 * M_PI * turns * speed;
    const vec3 centre(0.2, -0.1, 0.4);
    const obstacle<3> cylinder({tf::constant(centre(0)), tf::constant(centre(1)), tf::constant(centre(2))}, R, 1e8, 0.0,
                               0.0, 1e-3, tf::constant(0), rotation.col(2));
    wire_problem<3> cable(aancf::line_mesh<double>(length, elements),
                          aancf::cable_properties<double>::resultants(1e6, 1.0, 1.0));
    Eigen::VectorXd q(6 * (elements + 1));
    for (int j = 0; j <= elements; ++j) {
        const double phi = 2 * M_PI * turns * j / elements;
        q.segment<3>(6 * j) = centre + rotation * vec3(rho * std::cos(phi), rho * std::sin(phi), climb * phi);
        q.segment<3>(6 * j + 3) = rotation * vec3(-rho * std::sin(phi), rho * std::cos(phi), climb) / speed;
    }
    const auto summary = aancf::obstacle_contact(cable, cylinder, d, 0.0, q, Eigen::VectorXd::Zero(q.size()));
    INFO("[helix] wrap angle " << summary.wrap_angle << " against 3 pi, error " << summary.wrap_angle - 3 * M_PI);
    CHECK(std::abs(summary.wrap_angle - 3 * M_PI) <= 1e-12);
    // the resultant of the uniform F_n = k d_h 1 mm: whole turns add nothing, the half turn left |Int F_n n ds| =
    // F_n |dr/dphi| |Int_0^pi n dphi| = 2 F_n |dr/dphi|; the misfit changes F_n by 1.3e-4 of it (measured 6e-5),
    // checked to 1e-3 (48 elements, the misfit 16 times larger: 3e-3)
    const double Fn = 1e8 * d * 1e-3;
    INFO("[helix] |resultant| " << summary.contact_force << " against 2 F_n |dr/dphi| = " << 2 * Fn * speed);
    CHECK(summary.contact_force == Approx(2 * Fn * speed).epsilon(1e-3));
}

namespace {
/// A free wire of 2 m (8 elements, EA = 1e5 N, EI = 1 N m^2, 8 kg/m) dropped across a circle of R = 0.3 m (k = 1e6
/// Pa/m, c = 2e3 Pa s/m, mu = 0.5, v_s = 5 cm/s, d_h = 5 cm) from 1 cm above it with 0.5 m/s along itself, under
/// gravity: it lands, bounces on the damped contact and slides off, for 0.4 s in steps of 0.2 ms with the
/// trapezoidal rule. Returns max |E + W - E0| / W and W, with E = T + U + V_g + Int V ds and W the time integral
/// of the loads' dissipated power (trapezoidal over the steps).
template <int D>
std::pair<double, double> obstacle_energy_error(bool moving, double omega) {
    using v = Eigen::Matrix<double, D, 1>;
    wire_problem<D> cable(aancf::line_mesh<double>(2.0, 8), aancf::cable_properties<double>::resultants(1e5, 1.0, 8.0));
    v g = v::Zero();
    g(1) = -9.81;
    cable.set_gravity(g);
    std::array<tf, D> centre;
    for (int i = 0; i < D; ++i) centre[i] = tf::constant(i == 0 ? 1.0 : 0.0);
    if (moving) centre[1] = tf::sine(0.02, 0.15);  // up and down by 2 cm, 13 m/s^2 at most
    const obstacle<D> circle(centre, 0.3, 1e6, 2e3, 0.5, 0.05, tf::constant(omega));
    aancf::add_obstacle_contact(cable, circle, 0.05);
    aancf::hht_options o;
    o.alpha = 0;
    o.update = aancf::jacobian_update::every_iteration;
    aancf::hht_index3<aancf::block_chain_solver<2 * D>> stepper(o);
    aancf::dynamic_state<double> state;
    v start = v::Zero(), along = v::Zero();
    start(1) = 0.3 + 0.025 + 0.01;
    along(0) = 1;
    state.q = cable.straight_configuration(start, along);
    state.q_dot.setZero(state.q.size());
    for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) state.q_dot(2 * D * j) = 0.5;
    stepper.initialize(cable, state);
    const auto mechanical = [&](const aancf::dynamic_state<double>& s) {
        return aancf::kinetic_energy(cable, s.q_dot) + aancf::strain_energy(cable, s.q) +
               aancf::gravity_potential(cable, s.q) + aancf::line_load_potential(cable, s.t, s.q);
    };
    const auto power = [&](const aancf::dynamic_state<double>& s) {
        return aancf::line_load_dissipated_power(cable, s.t, s.q, s.q_dot) + aancf::damping_power(cable, s.q, s.q_dot);
    };
    const double E0 = mechanical(state), h = 2e-4;
    double dissipated = 0, last_power = power(state), worst = 0, total = 0;
    for (int k = 1; k <= 2000; ++k) {
        stepper.advance(cable, state, k * h - state.t);
        const double P = power(state);
        dissipated += h * (last_power + P) / 2;
        total += h * std::abs(last_power + P) / 2;
        last_power = P;
        worst = std::max(worst, std::abs(mechanical(state) + dissipated - E0));
    }
    return {worst / total, total};
}
}  // namespace

TEST_CASE("The energy the obstacle takes out (or puts in) is the mechanical energy lost", "[loads][obstacle][energy]") {
    // The balance E + W = E0 (THEORY.md section 11.1): on a fixed circle W is the damping's and the friction's
    // dissipation; on a turning one the friction also drives the cable; on a moving one the power books the
    // obstacle's work on the spring's potential, f_s . c_dot (without it the balance misses by 0.7-1.3 of Int |P|
    // dt). What is left is the trapezoidal rule's O(h^2) error at the landing, the clip and the friction's kinks:
    // measured 4.1e-5 (fixed), 1.3e-5 (turning), 3.8e-5 (moving), 5.2e-5 (moving and turning) of Int |P| dt, in
    // the plane and in space alike (the motion stays in the plane of the circle); checked to 2e-4.
    for (const auto& [moving, omega] : {std::pair{false, 0.0}, {false, 3.0}, {true, 0.0}, {true, -3.0}}) {
        const auto [plane, W2] = obstacle_energy_error<2>(moving, omega);
        const auto [space, W3] = obstacle_energy_error<3>(moving, omega);
        INFO("[energy] moving " << moving << ", omega " << omega << ": max |E + W - E0| / Int |P| dt = " << plane
                                << " (plane, of " << W2 << " J), " << space << " (space, of " << W3 << " J)");
        CHECK(plane <= 2e-4);
        CHECK(space <= 2e-4);
        CHECK(W2 > 1.0);  // the contact did work (the wire's kinetic energy is 2 J, its drop 1.6 J)
    }
}

}  // namespace obstacle_contact_test
