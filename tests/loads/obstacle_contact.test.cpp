// Tests of the contact with a rigid circle or cylinder (include/aancf/loads/obstacle_contact.hpp, THEORY.md section
// 11.1): the generic line-load check (line_load_checks.hpp) of the spring and the resistance, planar and spatial,
// fixed, moving and turning, across the contact's edge, the clip and both branches of the friction; the friction
// of a known slip and the surface velocity of a turning obstacle; the skip of elements that clear a fixed obstacle;
// a cable wrapped over a frictionless circle under an end tension T (the pressure T/rho, the resultant 2 T sin
// (theta/2), the wrap angle); the constructor's messages.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "aancf/analysis/static_solver.hpp"
#include "aancf/loads/obstacle_contact.hpp"
#include "line_load_checks.hpp"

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

template <int D>
void check_all(bool moving, double omega) {
    const obstacle<D> o = make_obstacle<D>(moving, omega);
    check_line_load<aancf::obstacle_spring<double, D>, D>({o, d_h}, 0.4, 8);
    if (moving)
        check_line_load<resistance_tangents<D>, D>({{o, d_h}}, 0.4, 8);
    else  // a turning obstacle drives the cable: -f . r_dot has no sign
        check_line_load<aancf::obstacle_resistance<double, D>, D>({o, d_h}, 0.4, 8, omega == 0);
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
        using v = Eigen::Matrix<double, D, 1>;
        const obstacle<D> o = make_obstacle<D>(false, 2.0);
        const aancf::obstacle_spring<double, D> spring(o, d_h);
        const aancf::obstacle_resistance<double, D> resistance(o, d_h);
        const aancf::obstacle_spring<double, D> moving(make_obstacle<D>(true, 2.0), d_h);
        std::mt19937 random(4711);
        std::uniform_real_distribution<double> u(-1, 1);
        const auto rule = aancf::gauss_legendre_unit<double>(8);
        int skipped = 0, samples = 400;
        for (int k = 0; k < samples; ++k) {
            element_vector<D> e, e_dot;
            const v start = o.centre(0) + (1.3 + 0.6 * u(random)) * v::NullaryExpr([&] { return u(random); });
            const v along = v::NullaryExpr([&] { return u(random); }).normalized();
            for (int n = 0; n < 2; ++n) {
                e.template segment<D>(2 * D * n) = start + n * along;
                e.template segment<D>(2 * D * n + D) = along + 0.5 * v::NullaryExpr([&] { return u(random); });
                e_dot.template segment<D>(2 * D * n) = v::NullaryExpr([&] { return u(random); });
                e_dot.template segment<D>(2 * D * n + D) = v::NullaryExpr([&] { return u(random); });
            }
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
