// Tests of the planar ANCF cable element (include/aancf/element/, THEORY.md section 1): Gauss rules,
// mass and gravity, rigid motion, exact tangents against finite differences, energies and powers,
// exact strain states (uniform stretch, circular arc) and parameter validation. Every element test
// runs for the four combinations of axial strain and curvature policy.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/element/ancf_cable.hpp"

namespace {

using vec2 = Eigen::Vector2d;
using vec8 = Eigen::Matrix<double, 8, 1>;
using mat8 = Eigen::Matrix<double, 8, 8>;
using mat28 = Eigen::Matrix<double, 2, 8>;

template <class Axial, class Bending>
using element = aancf::ancf_cable_element<double, Axial, Bending>;
using green_geometric = element<aancf::green_lagrange_strain, aancf::geometric_curvature>;
using green_material = element<aancf::green_lagrange_strain, aancf::material_curvature>;
using engineering_geometric = element<aancf::engineering_strain, aancf::geometric_curvature>;
using engineering_material = element<aancf::engineering_strain, aancf::material_curvature>;

template <class Element>
constexpr bool uses_green = std::is_same<typename Element::axial_strain, aancf::green_lagrange_strain>::value;
template <class Element>
constexpr bool uses_material = std::is_same<typename Element::curvature_measure, aancf::material_curvature>::value;

// A steel cable of the paper's benchmark (d = 1 cm, C = 0.1 s): EA = 1.6e5 N >> EI/L^2 = 3.9 N.
aancf::cable_properties<double> steel_cable() {
    return aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
}

// A section with EA = EI/L^2 for L = 0.5 m, so that the bending terms are not hidden behind the axial
// ones in the max-norm comparisons below; separate Kelvin-Voigt times (0.05 s axial, 0.2 s bending), so that
// a time used for the wrong term shows.
aancf::cable_properties<double> balanced_section() {
    return aancf::cable_properties<double>::section(1e6, 1200, 1e-2, 1e-2 * 0.25).with_damping(0.05, 0.2);
}

// The steel cable without bending stiffness (EI = 0, a pure cable: the bending term drops).
aancf::cable_properties<double> pure_cable() {
    const auto steel = steel_cable();
    return aancf::cable_properties<double>::resultants(steel.EA, 0.0, steel.rhoA, 0.1);
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// max |a - b| / max |b|: the relative error measure of all matrix and vector comparisons here.
double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return max_abs(a - b) / max_abs(b); }

// The cubic Hermite shape matrix S (2 x 8) of THEORY.md section 1.1, written independently of the library.
mat28 reference_shape_matrix(double xi, double L) {
    const double s[4] = {1 - 3 * xi * xi + 2 * xi * xi * xi, L * (xi - 2 * xi * xi + xi * xi * xi),
                         3 * xi * xi - 2 * xi * xi * xi, L * (xi * xi * xi - xi * xi)};
    mat28 S = mat28::Zero();
    for (int k = 0; k < 4; ++k) S(0, 2 * k) = S(1, 2 * k + 1) = s[k];
    return S;
}

vec2 direction(double angle) { return vec2(std::cos(angle), std::sin(angle)); }

// Nodal data of a straight element from p0 along angle, stretched uniformly by lambda (r_x = lambda t).
vec8 straight(const vec2& p0, double angle, double L, double lambda = 1) {
    const vec2 slope = lambda * direction(angle);
    vec8 e;
    e << p0, slope, p0 + L * slope, slope;
    return e;
}

// The same 2-vector rotation (and optional translation of the positions) applied to all four nodal vectors.
vec8 rotate(const vec8& e, double angle, const vec2& shift = vec2::Zero()) {
    Eigen::Matrix2d R;
    R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    vec8 out;
    for (int k = 0; k < 4; ++k) out.segment<2>(2 * k) = R * e.segment<2>(2 * k) + (k % 2 == 0 ? shift : vec2::Zero());
    return out;
}

// J e: every nodal 2-vector turned by +90 degrees, the infinitesimal rotation about the origin.
vec8 quarter_turn(const vec8& e) {
    vec8 out;
    for (int k = 0; k < 4; ++k) out.segment<2>(2 * k) = vec2(-e(2 * k + 1), e(2 * k));
    return out;
}

// The unit translation along axis (0 = x, 1 = y): 1 on both nodal positions, 0 on the slopes.
vec8 translation(int axis) {
    vec8 u = vec8::Zero();
    u(axis) = u(4 + axis) = 1;
    return u;
}

// A straight element of length L perturbed by ~10 %: positions by up to 0.1 L, slopes by up to 0.1.
vec8 deformed_state(std::mt19937& rng, double L) {
    std::uniform_real_distribution<double> u(-1, 1);
    vec8 e = straight(vec2(u(rng), u(rng)), 3 * u(rng), L);
    for (int i = 0; i < 8; ++i) e(i) += 0.1 * u(rng) * ((i / 2) % 2 == 0 ? L : 1.0);
    return e;
}

// Random nodal velocities: up to 1 m/s on positions and 2 1/s on slopes (strain rates ~ 1/s).
vec8 random_velocity(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    vec8 v;
    for (int i = 0; i < 8; ++i) v(i) = u(rng) * ((i / 2) % 2 == 0 ? 1.0 : 2.0);
    return v;
}

template <class Element>
vec8 forces(const Element& element, const vec8& e, const vec8& e_dot) {
    vec8 Q;
    element.internal_forces(e, e_dot, Q);
    return Q;
}

// Central difference Jacobian of a vector function of 8 variables, step h in each coordinate.
template <class F>
mat8 central_jacobian(F&& f, const vec8& x, double h) {
    mat8 J;
    for (int j = 0; j < 8; ++j) {
        vec8 plus = x, minus = x;
        plus(j) += h;
        minus(j) -= h;
        J.col(j) = (f(plus) - f(minus)) / (2 * h);
    }
    return J;
}

// Calls check(element, e, e_dot) on `trials` random deformed, moving states (deformed_state,
// random_velocity) of an element of 0.5 m, for each of the three sections in turn (steel, balanced with
// split damping, pure cable).
template <class Element, class Check>
void for_random_states(unsigned seed, int trials, aancf::quadrature_orders orders, Check&& check) {
    const double L = 0.5;
    std::mt19937 rng(seed);
    for (const auto& props : {steel_cable(), balanced_section(), pure_cable()}) {
        const Element element(L, props, orders);
        for (int trial = 0; trial < trials; ++trial) {
            CAPTURE(props.EI, props.damping_axial, props.damping_bending, seed, trial);
            const vec8 e = deformed_state(rng, L);
            const vec8 e_dot = random_velocity(rng);
            check(element, e, e_dot);
        }
    }
}

// Finite-difference step: the coordinates are O(0.1..1) (m, or - for slopes), so h = 1e-6 balances the
// truncation error h^2 |Q'''| ~ 1e-12 |K| against the rounding error eps |Q| / h ~ 1e-10 |K|; both are far
// below the 1e-6 tolerance, which is the brief's bound and still catches any wrong term (O(1) error).
constexpr double fd_step = 1e-6;
constexpr double fd_tolerance = 1e-6;

}  // namespace

// ---------------------------------------------------------------------------------------------------

TEST_CASE("Gauss-Legendre rules on [0, 1] are exact exactly up to degree 2n-1", "[element][quadrature]") {
    for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 16, 20, 32, 64}) {
        CAPTURE(n);
        const auto rule = aancf::gauss_legendre_unit<double>(n);
        REQUIRE(rule.size() == static_cast<std::size_t>(n));
        REQUIRE(rule.weights.size() == static_cast<std::size_t>(n));
        double weight_sum = 0;
        for (int i = 0; i < n; ++i) {
            CHECK(rule.points[i] > 0);
            CHECK(rule.points[i] < 1);
            CHECK(rule.weights[i] > 0);
            if (i > 0) CHECK(rule.points[i] > rule.points[i - 1]);
            // points symmetric about 1/2: the long-double roots are exact to far below double precision
            CHECK(std::abs(rule.points[i] + rule.points[n - 1 - i] - 1) <= 2e-16);
            weight_sum += rule.weights[i];
        }
        // n rounded weights summed: at most ~n ulp of 1
        CHECK(std::abs(weight_sum - 1) <= n * 1.2e-16);

        for (int k = 0; k <= 2 * n; ++k) {
            double integral = 0;
            for (int i = 0; i < n; ++i) integral += rule.weights[i] * std::pow(rule.points[i], k);
            const double exact = 1.0 / (k + 1);
            CAPTURE(k, integral, exact);
            if (k <= 2 * n - 1) {
                // exact up to rounding: n products and sums of positive terms, ~n ulp
                CHECK(std::abs(integral - exact) <= n * 2e-16 * exact);
            } else if (n <= 8) {
                // degree 2n is not exact: the Gauss remainder for x^(2n) on [0,1] is exactly
                // (n!)^4 / ((2n+1) ((2n)!)^2) (f^(2n) = (2n)! is constant). It is >= 3.5e-10 for n <= 8,
                // so the 1e-4 relative tolerance on it is far above the ~1e-16 rounding.
                double n_factorial = 1, two_n_factorial = 1;
                for (int j = 1; j <= n; ++j) n_factorial *= j;
                for (int j = 1; j <= 2 * n; ++j) two_n_factorial *= j;
                const double remainder = std::pow(n_factorial, 4) / ((2 * n + 1) * two_n_factorial * two_n_factorial);
                CHECK(exact - integral == Approx(remainder).epsilon(1e-4));
            } else if (n <= 12) {
                // the remainder (>= 5e-15 for n <= 12) still exceeds the rounding bound of the exact case
                CHECK(exact - integral > n * 2e-16 * exact);
            }
        }
    }
    REQUIRE_THROWS_AS(aancf::gauss_legendre_unit<double>(0), std::invalid_argument);
    REQUIRE_THROWS_AS(aancf::gauss_legendre_unit<double>(-3), std::invalid_argument);
    REQUIRE_THROWS_AS(aancf::gauss_legendre_unit<double>(65), std::invalid_argument);
    REQUIRE_THROWS_WITH(aancf::gauss_legendre_unit<double>(65), Catch::Contains("number of points"));
}

TEST_CASE("hermite_value and hermite_dx are hermite_shape's value and slope weights, bit for bit", "[element][shape]") {
    // the estimators evaluate only the part they need; a different rounding would move their thresholds' decisions
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> unit(0, 1);
    for (int k = 0; k < 200; ++k) {
        const double L = std::pow(10.0, -4 + 5 * unit(rng)), x = unit(rng) * L;
        const auto s = aancf::hermite_shape(x, L);
        CHECK(aancf::hermite_value(x, L) == s.value);
        CHECK(aancf::hermite_dx(x, L) == s.dx);
    }
}

TEST_CASE("An element's Gauss points are the shape derivatives at the rule's points, shared by equal lengths",
          "[element][quadrature]") {
    for (const double L : {0.5, 3.0 / 36, 3e-5}) {
        CAPTURE(L);
        const auto rule = aancf::gauss_legendre_unit<double>(5);
        const auto table = aancf::detail::gauss_points<double>(5, L);
        REQUIRE(table->size() == 5);
        for (std::size_t i = 0; i < 5; ++i) {
            const auto s = aancf::hermite_shape<double>(rule.points[i] * L, L);
            // the unit derivatives scaled by 1/L (or 1/L^2): a few roundings apart from evaluating at x = xi L
            CHECK((*table)[i].weight == Approx(rule.weights[i] * L).epsilon(1e-15));
            CHECK(((*table)[i].dx - s.dx).lpNorm<Eigen::Infinity>() <= 1e-14 * s.dx.lpNorm<Eigen::Infinity>());
            CHECK(((*table)[i].dxx - s.dxx).lpNorm<Eigen::Infinity>() <= 1e-14 * s.dxx.lpNorm<Eigen::Infinity>());
        }
        // one table per (order, length) while an element holds it; another length or order has its own
        CHECK(aancf::detail::gauss_points<double>(5, L) == table);
        CHECK(aancf::detail::gauss_points<double>(5, L * (1 + 1e-15)) != table);
        CHECK(aancf::detail::gauss_points<double>(3, L) != table);
    }
    // elements of one length read the same points: the same forces, bit for bit, as an element made alone
    const auto props = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
    std::mt19937 rng(5);
    const vec8 e = deformed_state(rng, 0.25), e_dot = deformed_state(rng, 0.25);
    vec8 first, second;
    {
        const aancf::ancf_cable_element<double> alone(0.25, props);
        alone.internal_forces(e, e_dot, first);
    }  // its table is released here and made anew below
    const aancf::ancf_cable_element<double> a(0.25, props), b(0.25, props);
    b.internal_forces(e, e_dot, second);
    CHECK(first == second);
    a.internal_forces(e, e_dot, second);
    CHECK(first == second);

    // elements made and dropped on four threads at once, 4 x 300 lengths (the table cache is pruned several
    // times): every element's forces are those of an element made alone, bit for bit (a table shared by a wrong
    // length, or freed while in use, would change them or fail under the sanitizers)
    const std::vector<double> lengths = [] {
        std::vector<double> out;
        for (int k = 0; k < 300; ++k) out.push_back(0.1 + 0.001 * k);
        return out;
    }();
    std::vector<vec8> expected;
    for (double L : lengths) {
        vec8 Q;
        aancf::ancf_cable_element<double>(L, props).internal_forces(e, e_dot, Q);
        expected.push_back(Q);
    }
    std::vector<int> mismatches(4, 0);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (std::size_t k = 0; k < lengths.size(); ++k) {
                const std::size_t i = (k * 7 + 61 * static_cast<std::size_t>(t)) % lengths.size();
                vec8 Q;
                aancf::ancf_cable_element<double>(lengths[i], props).internal_forces(e, e_dot, Q);
                if (Q != expected[i]) ++mismatches[static_cast<std::size_t>(t)];
            }
        });
    for (auto& thread : threads) thread.join();
    CHECK(mismatches == std::vector<int>(4, 0));
}

TEST_CASE("set_length gives the element made anew with that length, bit for bit, and leaves its copies alone",
          "[element][quadrature]") {
    const auto props = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
    std::mt19937 rng(7);
    const vec8 e = deformed_state(rng, 0.3), e_dot = deformed_state(rng, 0.3);
    const auto forces_and_energy = [&](const aancf::ancf_cable_element<double>& element) {
        vec8 Q;
        element.internal_forces(e, e_dot, Q);
        return std::make_pair(Q, element.strain_energy(e));
    };
    aancf::ancf_cable_element<double> grown(0.25, props);
    const aancf::ancf_cable_element<double> kept = grown;  // shares grown's tables until grown changes its length
    const auto before = forces_and_energy(kept);
    // lengths that change at every call, as at a winch: the first call makes the element's own tables, the next
    // ones scale them in place; each time the forces and energy are those of a new element of that length
    for (const double L : {0.3, 0.3 + 1e-13, 0.2, 0.7, 0.25}) {
        CAPTURE(L);
        grown.set_length(L);
        CHECK(grown.length() == L);
        CHECK(forces_and_energy(grown) == forces_and_energy(aancf::ancf_cable_element<double>(L, props)));
        CHECK(grown.mass_matrix() == aancf::ancf_cable_element<double>(L, props).mass_matrix());
    }
    // a copy made between two calls keeps its length's tables when the original is rescaled again
    const aancf::ancf_cable_element<double> copy = grown;
    grown.set_length(0.4);
    CHECK(forces_and_energy(copy) == forces_and_energy(aancf::ancf_cable_element<double>(0.25, props)));
    CHECK(forces_and_energy(kept) == before);
    CHECK_THROWS_WITH(grown.set_length(-1.0), Catch::Contains("length"));
}

TEMPLATE_TEST_CASE("Mass matrix, gravity and kinetic energy are the integrals of rho A S^T S and rho A S^T g",
                   "[element][mass]", green_geometric, green_material, engineering_geometric, engineering_material) {
    const double L = 0.37;
    const auto props = steel_cable();
    const TestType element(L, props);
    const double rhoA = props.mass_per_length();

    // reference: 10-point Gauss (exact to degree 19; S^T S is of degree 6), independent shape functions
    const auto rule = aancf::gauss_legendre_unit<double>(10);
    mat8 M_ref = mat8::Zero();
    vec8 Qg_ref = vec8::Zero();
    const vec2 g(0.3, -9.81);
    for (std::size_t i = 0; i < rule.size(); ++i) {
        const mat28 S = reference_shape_matrix(rule.points[i], L);
        M_ref += rule.weights[i] * L * rhoA * S.transpose() * S;
        Qg_ref += rule.weights[i] * L * rhoA * S.transpose() * g;
    }
    const mat8 M = element.mass_matrix();
    // exact closed form vs a 10-term sum: both are within a few ulp of the true integral
    CHECK(relative_difference(M, M_ref) <= 1e-14);
    CHECK(relative_difference(element.gravity_force(g), Qg_ref) <= 1e-14);
    CHECK(max_abs(M - M.transpose()) == 0.0);  // assembled symmetrically, entry by entry

    const double mass = rhoA * L;
    for (int axis = 0; axis < 2; ++axis) {
        const vec8 u = translation(axis);
        // u^T M u = Int rho A (S1 + S3)^2 dx = rho A L, since S1 + S3 = 1 (a few ulp of rounding)
        CHECK(u.dot(M * u) == Approx(mass).epsilon(1e-14));
        // and the gravity force on the translations is the weight: rho A L g
        CHECK(u.dot(element.gravity_force(g)) == Approx(mass * g(axis)).epsilon(1e-14));
    }

    // kinetic energy 1/2 e_dot^T M e_dot for a random velocity, and 1/2 m |v|^2 for a translation
    std::mt19937 rng(7);
    for (int trial = 0; trial < 3; ++trial) {
        const vec8 e_dot = random_velocity(rng);
        // one quadratic form against another: a few ulp
        CHECK(element.kinetic_energy(e_dot) == Approx(0.5 * e_dot.dot(M_ref * e_dot)).epsilon(1e-14));
    }
    const vec2 v(1.5, -0.8);
    vec8 e_dot;
    e_dot << v, 0, 0, v, 0, 0;
    CHECK(element.kinetic_energy(e_dot) == Approx(0.5 * mass * v.squaredNorm()).epsilon(1e-14));
}

TEMPLATE_TEST_CASE("A rigidly moved element has no strain, force or damping force", "[element][rigid]", green_geometric,
                   green_material, engineering_geometric, engineering_material) {
    const double L = 0.5;
    const auto props = steel_cable();  // C = 0.1 s
    const TestType element(L, props);
    const double EA = props.axial_stiffness();

    // straight, unstretched (|r_x| = 1), then a finite rotation by 0.7 rad and a translation
    const vec8 e0 = straight(vec2::Zero(), 0.0, L);
    const vec2 shift(0.8, -1.3);
    const vec8 e = rotate(e0, 0.7, shift);
    REQUIRE(e.segment<2>(2).norm() == Approx(1.0).epsilon(1e-15));

    // rounding of |r_x| = 1 and r_xx = 0 is ~1e-15 (relative to |r|/L^2 for r_xx): 1e-10 EA is ample
    const vec8 Q0 = forces(element, e, vec8::Zero());
    CHECK(max_abs(Q0) <= 1e-10 * EA);
    // strains ~1e-15 give an energy ~EA L 1e-30: 1e-20 (EA L + EI/L) is a bound with ten orders to spare
    CHECK(element.strain_energy(e) <= 1e-20 * (EA * L + props.bending_stiffness() / L));
    CHECK(std::abs(element.bending_angle(e)) <= 1e-15);
    for (double x : {0.0, 0.2 * L, 0.5 * L, L}) {
        CHECK(std::abs(element.axial_strain_at(e, x)) <= 1e-14);
        CHECK(std::abs(element.curvature(e, x)) * L <= 1e-12);
    }

    // rigid velocity: v = v0 + omega x (r - c) on positions, omega x r_x on slopes. Both strain rates vanish
    // exactly (r_x . (omega x r_x) = 0 and (w x a) x b + a x (w x b) = 0 in 2D), so Q_d = 0, not only to
    // first order.
    const double omega = 1.7;
    const vec2 v0(0.4, 2.0);
    const vec8 relative = rotate(e, 0.0, -shift);  // positions relative to c = r_a, slopes unchanged
    const vec8 e_dot = omega * quarter_turn(relative) + v0(0) * translation(0) + v0(1) * translation(1);
    const vec8 Q = forces(element, e, e_dot);
    CHECK(max_abs(Q) <= 1e-10 * EA);
    // power = Int C EA eps_dot^2 dx with eps_dot ~1e-16 omega instead of ~omega: far below 1e-20 of that scale
    CHECK(std::abs(element.damping_power(e, e_dot)) <= 1e-20 * EA * props.damping_axial * L * omega * omega);

    // the same on deformed states: a rigid velocity adds no damping force to the elastic one
    std::mt19937 rng(11);
    for (int trial = 0; trial < 4; ++trial) {
        const vec8 ed = deformed_state(rng, L);
        const vec8 rigid = -0.9 * quarter_turn(ed) + 0.3 * translation(0) - 1.1 * translation(1);
        const vec8 Q_static = forces(element, ed, vec8::Zero());
        // eps_dot is a sum of terms ~|g8||v| cancelling to ~1e-16 of that: Q_d ~ EA C 1e-15, far below 1e-12
        CHECK(relative_difference(forces(element, ed, rigid), Q_static) <= 1e-12);
    }
}

TEMPLATE_TEST_CASE("Tangents K and D match central finite differences of the forces", "[element][tangent]",
                   green_geometric, green_material, engineering_geometric, engineering_material) {
    for (const aancf::quadrature_orders orders : {aancf::quadrature_orders{}, aancf::quadrature_orders{3, 2}}) {
        CAPTURE(orders.axial, orders.bending);
        for_random_states<TestType>(
            2024 + orders.axial, 4, orders, [](const TestType& element, const vec8& e, const vec8& e_dot) {
                vec8 Q;
                mat8 K, D;
                element.internal_forces_and_tangents(e, e_dot, Q, K, D);

                // the two entry points run the same sums: identical to rounding
                CHECK(relative_difference(Q, forces(element, e, e_dot)) <= 1e-15);

                const mat8 K_fd =
                    -central_jacobian([&](const vec8& x) { return forces(element, x, e_dot); }, e, fd_step);
                const mat8 D_fd =
                    -central_jacobian([&](const vec8& x) { return forces(element, e, x); }, e_dot, fd_step);
                CHECK(relative_difference(K, K_fd) <= fd_tolerance);
                CHECK(relative_difference(D, D_fd) <= fd_tolerance);

                // Kelvin-Voigt D = Int EA C g g^T + EI C g g^T: symmetric and positive semi-definite
                CHECK(max_abs(D - D.transpose()) <= 1e-14 * max_abs(D));  // products in another order
                CHECK(Eigen::SelfAdjointEigenSolver<mat8>(D).eigenvalues().minCoeff() >= -1e-12 * max_abs(D));

                // invariance: the strains do not change under a translation (K u = 0, D u = 0, the forces
                // balance) nor under a rotation (every force term is along deps/de, orthogonal to J e).
                // B u = 0 holds exactly (dS1/dx = -dS3/dx bit for bit), so only the final sums round.
                for (int axis = 0; axis < 2; ++axis) {
                    const vec8 u = translation(axis);
                    CHECK(max_abs(K * u) <= 1e-12 * max_abs(K));
                    CHECK(max_abs(D * u) <= 1e-12 * max_abs(D));
                    CHECK(std::abs(Q.dot(u)) <= 1e-12 * max_abs(Q));
                }
                // Q . J e sums terms ~|Q||e| that cancel: 1e-12 leaves ~1e3 ulp
                CHECK(std::abs(Q.dot(quarter_turn(e))) <= 1e-12 * Q.norm() * e.norm());
            });
    }
}

TEMPLATE_TEST_CASE("The combined tangent is c_D D + c_K K with the same forces", "[element][tangent]", green_geometric,
                   green_material, engineering_geometric, engineering_material) {
    for_random_states<TestType>(31, 3, {}, [](const TestType& element, const vec8& e, const vec8& e_dot) {
        vec8 Q, Q_combined;
        mat8 K, D, A;
        element.internal_forces_and_tangents(e, e_dot, Q, K, D);
        // an HHT-like pair (gamma h, beta h^2 for h = 1e-3) and a pair that weighs D and K alike
        for (const auto& c : {std::pair<double, double>{0.6e-3, 0.3e-6}, std::pair<double, double>{1.0, 1.0}}) {
            element.internal_forces_and_combined_tangent(e, e_dot, c.first, c.second, Q_combined, A);
            const mat8 expected = c.first * D + c.second * K;
            // the same point terms summed in another grouping: a few ulp of the largest entry
            CHECK(relative_difference(A, expected) <= 1e-14);
            CHECK(relative_difference(Q_combined, Q) <= 1e-15);
        }
    });
}

TEMPLATE_TEST_CASE("The elastic force is -dU/de and its tangent is symmetric", "[element][energy]", green_geometric,
                   green_material, engineering_geometric, engineering_material) {
    for_random_states<TestType>(99, 4, {}, [](const TestType& element, const vec8& e, const vec8& e_dot) {
        const TestType undamped(element.length(), element.properties().with_damping(0));

        // Q_e = -grad U, central differences of U with the step of the tangent test
        vec8 grad_fd;
        for (int j = 0; j < 8; ++j) {
            vec8 plus = e, minus = e;
            plus(j) += fd_step;
            minus(j) -= fd_step;
            grad_fd(j) = (element.strain_energy(plus) - element.strain_energy(minus)) / (2 * fd_step);
        }
        const vec8 Q_e = forces(element, e, vec8::Zero());
        // rounding of U (~1e-16 U / h) is ~1e-10 |Q|; truncation ~h^2: 1e-6 as for K
        CHECK(relative_difference(Q_e, -grad_fd) <= fd_tolerance);
        // without damping, the velocity changes nothing
        CHECK(relative_difference(forces(undamped, e, e_dot), Q_e) <= 1e-15);

        vec8 Q;
        mat8 K, D;
        // K of the conservative part is the Hessian of U: symmetric up to the rounding of its sums
        element.internal_forces_and_tangents(e, vec8::Zero(), Q, K, D);
        CHECK(max_abs(K - K.transpose()) <= 1e-12 * max_abs(K));
        const mat8 K_static = K;
        undamped.internal_forces_and_tangents(e, e_dot, Q, K, D);
        CHECK(max_abs(K - K.transpose()) <= 1e-12 * max_abs(K));
        CHECK(relative_difference(K, K_static) <= 1e-15);  // same terms, C = 0 removes the rest
        CHECK(max_abs(D) == 0.0);                          // D = C (...) with C = 0
    });
}

namespace {
/// dU/dL at fixed e by Richardson-extrapolated central differences of elements made anew with L +- h, L +- h/2,
/// h = 1e-3 L: truncation h^4 U^(5) ~ 1e-12 and rounding 1e-16 U / h ~ 1e-13 of U/L.
template <class Element, class E>
double length_derivative_by_differences(const Element& element, const E& e) {
    const double L = element.length();
    const auto central = [&](double h) {
        return (Element(L + h, element.properties(), element.orders()).strain_energy(e) -
                Element(L - h, element.properties(), element.orders()).strain_energy(e)) /
               (2 * h);
    };
    const double h = 1e-3 * L;
    return (4 * central(h / 2) - central(h)) / 3;
}

/// The geometric curvature without its linear_in_b flag: the element then takes differences for dU/dL.
struct unflagged_curvature {
    static constexpr int arity = 4;
    template <class Scalar, bool WithHessian = true>
    static aancf::strain_evaluation<Scalar, 4> evaluate(const Eigen::Matrix<Scalar, 2, 1>& a,
                                                        const Eigen::Matrix<Scalar, 2, 1>& b) {
        return aancf::geometric_curvature::evaluate<Scalar, WithHessian>(a, b);
    }
    template <class Scalar, bool WithHessian = true>
    static aancf::vector_strain_evaluation<Scalar, 3, 6> evaluate(const Eigen::Matrix<Scalar, 3, 1>& a,
                                                                  const Eigen::Matrix<Scalar, 3, 1>& b) {
        return aancf::geometric_curvature::evaluate<Scalar, WithHessian>(a, b);
    }
};
}  // namespace

TEMPLATE_TEST_CASE("The strain energy's derivative with the element's length is that of the Gauss sums",
                   "[element][energy][winch]", green_geometric, green_material, engineering_geometric,
                   engineering_material, (element<aancf::green_lagrange_strain, unflagged_curvature>)) {
    // the closed form (U + Q_r . e_r - 2 U_b) / L of a curvature linear in r_xx, or the element's own differences,
    // against differences of elements made anew, within 1e-9 of the larger of |dU/dL| and U/L: the differences'
    // error is some 1e-7 whatever U is (measured on these samples, against |dU/dL| of 4e2 to 3e4), so a state of
    // small strain energy whose derivative is ten times U/L failed a bound relative to U/L alone (3.5e-10 of its
    // |dU/dL|; the samples depend on the compiler's order of evaluation of the random draws)
    for_random_states<TestType>(17, 4, {}, [](const TestType& element, const vec8& e, const vec8&) {
        const double exact = element.strain_energy_length_derivative(e);
        const double by_differences = length_derivative_by_differences(element, e);
        const double scale = std::max(element.strain_energy(e) / element.length(), std::abs(exact));
        CAPTURE(exact, by_differences, scale);
        CHECK(std::abs(exact - by_differences) <= 1e-9 * scale);
    });
    // in space, on a deformed spatial element
    const aancf::spatial_cable_element<double> spatial(0.5, balanced_section());
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::Matrix<double, 12, 1> e;
    for (int i = 0; i < 12; ++i) e(i) = 0.1 * u(rng);
    e.segment<3>(3) += Eigen::Vector3d::UnitX(), e.segment<3>(9) += Eigen::Vector3d::UnitX();
    e.segment<3>(6) += 0.5 * Eigen::Vector3d::UnitX();
    CHECK(std::abs(spatial.strain_energy_length_derivative(e) - length_derivative_by_differences(spatial, e)) <=
          1e-9 * spatial.strain_energy(e) / 0.5);
}

TEMPLATE_TEST_CASE("Damping power equals -e_dot . Q_d and is non-negative", "[element][damping]", green_geometric,
                   green_material, engineering_geometric, engineering_material) {
    for_random_states<TestType>(5, 6, {}, [](const TestType& element, const vec8& e, const vec8& e_dot) {
        const vec8 Q_d = forces(element, e, e_dot) - forces(element, e, vec8::Zero());
        const double power = element.damping_power(e, e_dot);
        // C eps_dot ~ eps here, so the difference Q_d loses at most a few digits of 16
        CHECK(power == Approx(-e_dot.dot(Q_d)).epsilon(1e-12));
        CHECK(power > 0);
        // D e_dot is the damping force (Q_d is linear in e_dot): power = e_dot^T D e_dot
        vec8 Q;
        mat8 K, D;
        element.internal_forces_and_tangents(e, e_dot, Q, K, D);
        CHECK(power == Approx(e_dot.dot(D * e_dot)).epsilon(1e-12));
    });
}

TEMPLATE_TEST_CASE("A uniform stretch gives the exact axial strain of each policy", "[element][stretch]",
                   green_geometric, green_material, engineering_geometric, engineering_material) {
    const double L = 0.5;
    const auto props = balanced_section();
    const TestType element(L, props);
    const double EA = props.axial_stiffness();
    const auto points = aancf::gauss_legendre_unit<double>(7).points;
    for (double lambda : {0.8, 0.999, 1.05, 1.3}) {
        CAPTURE(lambda);
        const double angle = -2.2;
        const vec8 e = straight(vec2(0.3, -0.2), angle, L, lambda);
        const double eps = uses_green<TestType> ? (lambda * lambda - 1) / 2 : lambda - 1;
        const double deps_dlambda = uses_green<TestType> ? lambda : 1.0;

        std::vector<double> xs = {0.0, 0.5 * L, L};
        for (double p : points) xs.push_back(p * L);
        for (double x : xs) {
            CAPTURE(x);
            // r_x interpolated from O(1) nodal data with weights ~6/L: a few ulp, ~1e-15 absolute
            CHECK(std::abs(element.axial_strain_at(e, x) - eps) <= 1e-14);
            // r_xx cancels to ~1e-16 |r|/L^2: |kappa| L ~ 1e-15
            CHECK(std::abs(element.curvature(e, x)) * L <= 1e-12);
        }
        // U = 1/2 EA eps^2 L exactly (eps constant, 5 points); the bending part is ~EI 1e-30 / L
        CHECK(element.strain_energy(e) == Approx(0.5 * EA * eps * eps * L).epsilon(1e-12));

        // the end forces: Q_a = EA eps deps/dlambda t = -Q_b, and no force on the slopes, since
        // Int dS1/dx dx = -1, Int dS3/dx dx = 1, Int dS2/dx dx = Int dS4/dx dx = 0 (exact by quadrature)
        const vec2 t = direction(angle);
        vec8 expected;
        expected << EA * eps * deps_dlambda * t, 0, 0, -EA * eps * deps_dlambda * t, 0, 0;
        // 1e-12 of EA |eps|: the rounding of the quadrature sums and of the ~1e-15 curvature force
        CHECK(max_abs(forces(element, e, vec8::Zero()) - expected) <= 1e-12 * EA * std::abs(eps));
    }
}

namespace {
// Nodal data of a circular arc of radius R and length L (arc length = element length, so |r_x| = 1 at
// the nodes), starting at the origin with tangent (1, 0) and turning left (side = +1) or right (-1), then
// rotated by `turn` and shifted.
vec8 circular_arc(double R, double L, double side, double turn = 0, const vec2& shift = vec2::Zero()) {
    const double th = L / R;
    vec8 e;
    e << 0, 0, 1, 0, R * std::sin(th), side * R * (1 - std::cos(th)), std::cos(th), side * std::sin(th);
    return rotate(e, turn, shift);
}

// max over x in [0, L] of |kappa(x) R - 1|, sampled at 401 points (the maximum is at the ends).
template <class Element>
double max_relative_curvature_error(const Element& element, const vec8& e, double R) {
    double worst = 0;
    for (int i = 0; i <= 400; ++i) {
        const double x = element.length() * i / 400.0;
        worst = std::max(worst, std::abs(element.curvature(e, x) * R - 1));
    }
    return worst;
}
}  // namespace

TEMPLATE_TEST_CASE("A circular arc: exact bending angle, its sign, and curvature converging as h^2", "[element][arc]",
                   green_geometric, green_material, engineering_geometric, engineering_material) {
    const double R = 1.6;
    const auto props = steel_cable();

    SECTION("bending angle and sign") {
        for (double ratio : {0.05, 0.4, 1.0, 2.5}) {
            CAPTURE(ratio);
            const double L = ratio * R;
            const TestType element(L, props);
            // turned by 2.9 rad so that the tangent angle passes through +-pi on the arc: an angle taken as
            // a difference of two atan2 values would jump by 2 pi here
            const vec8 left = circular_arc(R, L, +1, 2.9, vec2(0.4, 0.1));
            const vec8 right = circular_arc(R, L, -1, 2.9, vec2(0.4, 0.1));
            // atan2 of end tangents that are exact to a few ulp: 1e-12 rad
            CHECK(element.bending_angle(left) == Approx(ratio).margin(1e-12));
            CHECK(element.bending_angle(right) == Approx(-ratio).margin(1e-12));
            CHECK(element.curvature(left, L / 2) > 0);
            CHECK(element.curvature(right, L / 2) < 0);
            CHECK(element.curvature(right, L / 2) == Approx(-element.curvature(left, L / 2)).epsilon(1e-12));
            if (uses_material<TestType>) {
                // K = d(theta)/dx of the interpolant, so Int_0^L K dx = phi exactly (THEORY.md section 1.6);
                // 20 Gauss points on a smooth integrand leave far less than 1e-12
                const auto rule = aancf::gauss_legendre_unit<double>(20);
                double integral = 0;
                for (std::size_t i = 0; i < rule.size(); ++i)
                    integral += rule.weights[i] * L * element.curvature(left, rule.points[i] * L);
                CHECK(integral == Approx(element.bending_angle(left)).margin(1e-12));
            }
        }
    }

    SECTION("curvature at the midpoint and the Gauss points, and its order of convergence") {
        // Theory: the Hermite interpolant p of the arc has the error r - p = r''''/24 s^2 (s - L)^2 + ...,
        // so (r - p)'' = r''''/24 (12 s^2 - 12 s L + 2 L^2): largest at the ends, L^2/12 |r''''|, and
        // -L^2/24 |r''''| at the midpoint, with |r''''| = 1/R^3 along the normal. The slope error is along
        // the normal too, so |r_x| changes only at O(h^6) and both curvature measures agree to leading
        // order: kappa R - 1 = (L/R)^2/12 at the ends, -(L/R)^2/24 at the midpoint, order 2.
        // Found (the same for all four policies, as the maximum is at the ends where |r_x| = 1): max error
        // / (L/R)^2 = 0.0820, 0.0830, 0.0833 -> 1/12 for L/R = 0.4, 0.2, 0.1; observed orders 1.983 and 1.996,
        // the deviation from 2 falling by 4 per halving as an O(h^2) correction to the leading term should.
        std::vector<double> errors;
        for (double ratio : {0.4, 0.2, 0.1}) {
            CAPTURE(ratio);
            const double L = ratio * R;
            const TestType element(L, props);
            const vec8 e = circular_arc(R, L, +1, 0.6);
            const double error = max_relative_curvature_error(element, e, R);
            errors.push_back(error);
            // the leading term (L/R)^2/12 with a relative O((L/R)^2) correction, 1.6 % at L/R = 0.4: 3 % band
            CHECK(error == Approx(ratio * ratio / 12).epsilon(0.03));
            // midpoint: -(L/R)^2/24 to leading order (0.6 % off at L/R = 0.4): 3 % band
            CHECK(element.curvature(e, L / 2) * R - 1 == Approx(-ratio * ratio / 24).epsilon(0.03));
            // every Gauss point (3 and 5) lies within the maximum error of 1/R
            for (int n : {3, 5})
                for (double p : aancf::gauss_legendre_unit<double>(n).points)
                    CHECK(std::abs(element.curvature(e, p * L) * R - 1) <= error);
        }
        const double order_coarse = std::log2(errors[0] / errors[1]), order_fine = std::log2(errors[1] / errors[2]);
        CAPTURE(order_coarse, order_fine);
        // order 2 - c (L/R)^2 with c ~ 0.1 (found 1.983, 1.996): a band of [1.95, 2.02] around 2 allows about
        // three times the observed deviation below 2; above 2 the correction has the wrong sign, so 2.02
        // already rejects it (an order well above 2 would mean the h^2 term vanished, i.e. a different scheme)
        CHECK(order_coarse >= 1.95);
        CHECK(order_coarse <= 2.02);
        CHECK(order_fine >= 1.95);
        CHECK(order_fine <= 2.02);
        // and the asymptotic regime: the finer pair is the closer to 2
        CHECK(std::abs(order_fine - 2) < std::abs(order_coarse - 2));
    }
}

TEST_CASE("The section forms give the same resultants, and C sets both damping times", "[element][properties]") {
    using props = aancf::cable_properties<double>;
    const double pi = 3.14159265358979323846, E = 2e9, rho = 7800, d = 0.01, C = 0.1;
    const double A = pi * d * d / 4, I = pi * d * d * d * d / 64;
    const props circular = props::circular(E, rho, d, C);
    // the circular section is (E, A, I) with A and I computed as above: the same roundings, bit for bit
    const props general = props::section(E, rho, A, I, C);
    const props direct = props::resultants(E * A, E * I, rho * A, C);
    for (const props& p : {general, direct}) {
        CHECK(p.axial_stiffness() == circular.axial_stiffness());
        CHECK(p.bending_stiffness() == circular.bending_stiffness());
        CHECK(p.mass_per_length() == circular.mass_per_length());
        CHECK(p.damping_axial == C);
        CHECK(p.damping_bending == C);
    }
    // independent values: EA = 1.5708e5 N, EI = 0.98175 N m^2, rho A = 0.61261 kg/m (to the 5 digits shown)
    CHECK(circular.axial_stiffness() == Approx(1.5707963e5).epsilon(1e-7));
    CHECK(circular.bending_stiffness() == Approx(0.98174770).epsilon(1e-7));
    CHECK(circular.mass_per_length() == Approx(0.61261057).epsilon(1e-7));
    const props split = circular.with_damping(0.05, 0.2);
    CHECK(split.damping_axial == 0.05);
    CHECK(split.damping_bending == 0.2);
    CHECK(!circular.pure_cable());
    CHECK(props::resultants(1e5, 0, 1).pure_cable());
}

TEMPLATE_TEST_CASE("Separate axial and bending damping times: each term is damped by its own time",
                   "[element][damping]", green_geometric, green_material, engineering_geometric, engineering_material) {
    // The axial term alone is the element of a pure cable (EI = 0), so with (C_a, C_b) the forces must be
    //   Q(C_a, C_b) = Q_pure(C_a) + [Q(C_b, C_b) - Q_pure(C_b)],
    // and the tangents likewise; a time applied to the wrong term changes Q_d by O(1).
    using props = aancf::cable_properties<double>;
    const double L = 0.5, C_a = 0.05, C_b = 0.3;
    const props base = balanced_section();
    const props pure = props::resultants(base.EA, 0.0, base.rhoA);
    const TestType split(L, base.with_damping(C_a, C_b)), bending_time(L, base.with_damping(C_b)),
        axial_only(L, pure.with_damping(C_a)), axial_bending_time(L, pure.with_damping(C_b));
    std::mt19937 rng(23);
    for (int trial = 0; trial < 4; ++trial) {
        CAPTURE(trial);
        const vec8 e = deformed_state(rng, L), e_dot = random_velocity(rng);
        vec8 Q[4];
        mat8 K[4], D[4];
        split.internal_forces_and_tangents(e, e_dot, Q[0], K[0], D[0]);
        axial_only.internal_forces_and_tangents(e, e_dot, Q[1], K[1], D[1]);
        bending_time.internal_forces_and_tangents(e, e_dot, Q[2], K[2], D[2]);
        axial_bending_time.internal_forces_and_tangents(e, e_dot, Q[3], K[3], D[3]);
        // sums of the same point terms in another order: a few ulp of the largest term
        CHECK(relative_difference(Q[0], Q[1] + Q[2] - Q[3]) <= 1e-13);
        CHECK(relative_difference(K[0], K[1] + K[2] - K[3]) <= 1e-13);
        CHECK(relative_difference(D[0], D[1] + D[2] - D[3]) <= 1e-13);
        // the power splits the same way, and is the D-form of each part
        const double power = split.damping_power(e, e_dot);
        CHECK(power == Approx(axial_only.damping_power(e, e_dot) + bending_time.damping_power(e, e_dot) -
                              axial_bending_time.damping_power(e, e_dot))
                           .epsilon(1e-12));
        CHECK(power == Approx(e_dot.dot(D[0] * e_dot)).epsilon(1e-12));
    }
}

TEMPLATE_TEST_CASE("A pure cable (EI = 0) has no bending term, even where r_x = 0", "[element][pure_cable]",
                   green_geometric, green_material, engineering_geometric, engineering_material) {
    const TestType cable(0.5, pure_cable());
    // a bent element: the full steel element stores bending energy, the pure cable only the axial part
    std::mt19937 rng(3);
    const vec8 e = deformed_state(rng, 0.5);
    const TestType steel(0.5, steel_cable());
    const aancf::ancf_cable_element<double, typename TestType::axial_strain, typename TestType::curvature_measure>
        steel_pure(0.5, aancf::cable_properties<double>::resultants(steel_cable().EA, 0.0, steel_cable().rhoA));
    CHECK(cable.strain_energy(e) == steel_pure.strain_energy(e));
    CHECK(steel.strain_energy(e) > cable.strain_energy(e));
    // a collapsed element, r_x = 0 at both ends and r constant: the curvature is 0/0 there, but a pure
    // cable never evaluates it, so its forces stay finite (the Green-Lagrange strain is -1/2 there)
    vec8 collapsed;
    collapsed << 0.1, 0.2, 0, 0, 0.1, 0.2, 0, 0;
    vec8 Q;
    mat8 K, D;
    cable.internal_forces_and_tangents(collapsed, vec8::Zero(), Q, K, D);
    if (uses_green<TestType>) {
        CHECK(Q.allFinite());
        CHECK(K.allFinite());
        CHECK(std::isfinite(cable.strain_energy(collapsed)));
    }
}

TEMPLATE_TEST_CASE("Invalid parameters throw std::invalid_argument naming the parameter", "[element][validation]",
                   green_geometric, green_material, engineering_geometric, engineering_material) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const auto valid = steel_cable();
    auto make = [&](double length, const aancf::cable_properties<double>& props, aancf::quadrature_orders orders = {}) {
        return TestType(length, props, orders);
    };
    REQUIRE_NOTHROW(make(0.5, valid));
    REQUIRE_NOTHROW(make(0.5, valid, {1, 64}));
    REQUIRE_NOTHROW(make(0.5, valid, {64, 1}));

    for (double bad : {0.0, -0.5, nan, inf}) {
        CAPTURE(bad);
        REQUIRE_THROWS_AS(make(bad, valid), std::invalid_argument);
        REQUIRE_THROWS_WITH(make(bad, valid), Catch::Contains("length"));
    }

    // each field in turn: EA and rhoA must be positive, EI and the damping times non-negative; all finite
    using member = double aancf::cable_properties<double>::*;
    struct field {
        member pointer;
        const char* name;
        std::vector<double> bad_values;
    };
    const std::vector<field> fields = {
        {&aancf::cable_properties<double>::EA, "EA", {0.0, -2e9, nan, inf}},
        {&aancf::cable_properties<double>::EI, "EI", {-1e-9, nan, inf}},
        {&aancf::cable_properties<double>::rhoA, "rhoA", {0.0, -1.0, nan}},
        {&aancf::cable_properties<double>::damping_axial, "damping_axial", {-0.1, nan, inf}},
        {&aancf::cable_properties<double>::damping_bending, "damping_bending", {-0.1, nan, inf}},
    };
    for (const field& f : fields) {
        for (double bad : f.bad_values) {
            CAPTURE(f.name, bad);
            auto props = valid;
            props.*(f.pointer) = bad;
            REQUIRE_THROWS_AS(make(0.5, props), std::invalid_argument);
            REQUIRE_THROWS_WITH(make(0.5, props), Catch::Contains(f.name));
        }
    }
    REQUIRE_NOTHROW(make(0.5, valid.with_damping(0)));       // C = 0 is allowed: no damping
    REQUIRE_NOTHROW(make(0.5, valid.with_damping(0, 0.3)));  // damping on one term only
    REQUIRE_NOTHROW(make(0.5, pure_cable()));                // EI = 0: a pure cable
    REQUIRE_THROWS_WITH(valid.with_damping(0.1, -1), Catch::Contains("damping_bending"));

    // the factories name the parameter as the caller gave it
    using props = aancf::cable_properties<double>;
    REQUIRE_THROWS_WITH(props::circular(0, 7800, 0.01), Catch::Contains("youngs_modulus"));
    REQUIRE_THROWS_WITH(props::circular(2e9, -1, 0.01), Catch::Contains("density"));
    REQUIRE_THROWS_WITH(props::circular(2e9, 7800, 0.01, -0.1), Catch::Contains("damping_axial"));
    REQUIRE_THROWS_WITH(props::section(2e9, 7800, 0, 1e-9), Catch::Contains("area"));
    REQUIRE_THROWS_WITH(props::section(2e9, 7800, 1e-4, -1e-9), Catch::Contains("second_moment"));
    REQUIRE_NOTHROW(props::section(2e9, 7800, 1e-4, 0));  // I = 0: a pure cable
    REQUIRE_THROWS_WITH(props::resultants(0, 1, 1), Catch::Contains("EA"));
    REQUIRE_THROWS_WITH(props::resultants(1, -1, 1), Catch::Contains("EI"));
    REQUIRE_THROWS_WITH(props::resultants(1, 1, nan), Catch::Contains("rhoA"));

    for (int bad : {0, 65, -1}) {
        CAPTURE(bad);
        REQUIRE_THROWS_AS(make(0.5, valid, {bad, 3}), std::invalid_argument);
        REQUIRE_THROWS_WITH(make(0.5, valid, {bad, 3}), Catch::Contains("quadrature_orders.axial"));
        REQUIRE_THROWS_AS(make(0.5, valid, {5, bad}), std::invalid_argument);
        REQUIRE_THROWS_WITH(make(0.5, valid, {5, bad}), Catch::Contains("quadrature_orders.bending"));
    }
    REQUIRE_THROWS_AS(aancf::cable_properties<double>::circular(2e9, 7800, -0.01), std::invalid_argument);
    REQUIRE_THROWS_WITH(aancf::cable_properties<double>::circular(2e9, 7800, nan), Catch::Contains("diameter"));
}
