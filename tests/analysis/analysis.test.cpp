// Tests of the analyses (include/aancf/analysis/) against analytic references computed here: the extensible
// elastica (shooting with RK4), beam theory under self-weight and distributed loads, the elastic catenary
// (Irvine's closed form), Euler-Bernoulli frequencies; cross-checks between the static solver and a damped HHT
// run to rest, KINSOL and Newton, the dense and Spectra eigensolvers. The errors and rates go with the checks
// (INFO): a failing check shows them, a passing run prints nothing.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "aancf/analysis/modal.hpp"
#include "aancf/analysis/modal_spectra.hpp"
#include "aancf/analysis/static_kinsol.hpp"
#include "aancf/analysis/static_solver.hpp"
#include "aancf/assembly/reactions.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/linear_solver/cholmod.hpp"

namespace {
using vec2 = Eigen::Vector2d;
using props = aancf::cable_properties<double>;
// the element whose continuum model is the extensible elastica: N = EA (|r'| - 1), M = EI theta'
using elastica_element = aancf::ancf_cable_element<double, aancf::engineering_strain, aancf::material_curvature>;
using elastica_problem = aancf::cable_problem<elastica_element>;
using default_problem = aancf::cable_problem<>;
const double pi = 3.14159265358979323846;

// Observed order of convergence between successive refinements by 2.
double order(double coarse_error, double fine_error) { return std::log2(coarse_error / fine_error); }

// --- the extensible elastica, by shooting -----------------------------------------------------------------
// A cantilever clamped at s = 0 along +x, loaded at s = L by a force P (constant along the cable): with theta
// the tangent angle and kappa = theta',
//   x' = (1 + eps) cos theta, y' = (1 + eps) sin theta, theta' = kappa,
//   EI kappa' = -(1 + eps) (P_y cos theta - P_x sin theta),   eps = (P_x cos theta + P_y sin theta) / EA,
// theta(0) = 0, kappa(L) = 0 (no moment at the free end). RK4 with 4000 steps: its error ~ (L/4000)^4 |y^(5)| is
// ~1e-13 m for the loads here, far below the FE errors measured (>= 1e-9 m).
struct elastica_state {
    double x, y, theta, kappa;
};
elastica_state integrate_elastica(double kappa0, const vec2& P, double L, double EA, double EI) {
    auto rhs = [&](const elastica_state& u) {
        const double c = std::cos(u.theta), s = std::sin(u.theta), eps = (P(0) * c + P(1) * s) / EA;
        return elastica_state{(1 + eps) * c, (1 + eps) * s, u.kappa, -(1 + eps) * (P(1) * c - P(0) * s) / EI};
    };
    auto axpy = [](const elastica_state& u, double h, const elastica_state& k) {
        return elastica_state{u.x + h * k.x, u.y + h * k.y, u.theta + h * k.theta, u.kappa + h * k.kappa};
    };
    const int steps = 4000;
    const double h = L / steps;
    elastica_state u{0, 0, 0, kappa0};
    for (int i = 0; i < steps; ++i) {
        const auto k1 = rhs(u), k2 = rhs(axpy(u, h / 2, k1)), k3 = rhs(axpy(u, h / 2, k2)), k4 = rhs(axpy(u, h, k3));
        u = elastica_state{u.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
                           u.y + h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
                           u.theta + h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta),
                           u.kappa + h / 6 * (k1.kappa + 2 * k2.kappa + 2 * k3.kappa + k4.kappa)};
    }
    return u;
}

// The tip of the dead-loaded elastica: kappa0 by Newton (central-difference slope) on kappa(L) = 0.
elastica_state elastica_tip(const vec2& P, double L, double EA, double EI) {
    double kappa0 = P(1) * L / EI;  // linear theory
    for (int iteration = 0; iteration < 50; ++iteration) {
        const double residual = integrate_elastica(kappa0, P, L, EA, EI).kappa, dk = 1e-7 * (1 + std::abs(kappa0));
        const double slope = (integrate_elastica(kappa0 + dk, P, L, EA, EI).kappa -
                              integrate_elastica(kappa0 - dk, P, L, EA, EI).kappa) /
                             (2 * dk);
        const double step = residual / slope;
        kappa0 -= step;
        if (std::abs(step) < 1e-15 * (1 + std::abs(kappa0))) break;
    }
    return integrate_elastica(kappa0, P, L, EA, EI);
}

// A clamped cantilever along +x with a tip point force and N elements.
template <class Problem>
Problem cantilever(int elements, const props& section, double L) {
    Problem cable(aancf::line_mesh<double>(L, elements), section);
    cable.add_constraint(aancf::clamped_node<double>(cable.start_node_id(), {0, 0}, {1, 0}));
    return cable;
}
}  // namespace

TEST_CASE("Large-deflection cantilever under a dead tip force: the extensible elastica, converging as h^4",
          "[analysis][static][elastica]") {
    // L = 1 m, EI = 1 N m^2, EA = 1e4 N (extension ~1e-4 shows), P L^2 / EI = 3 downward: tip angle ~70 degrees.
    const double L = 1, EI = 1, EA = 1e4, P = 3;
    const props section = props::resultants(EA, EI, 1.0);
    const elastica_state exact = elastica_tip({0, -P}, L, EA, EI);
    std::vector<double> errors;
    std::ostringstream report;
    for (int elements : {4, 8, 16, 32}) {
        auto cable = cantilever<elastica_problem>(elements, section, L);
        cable.add_point_force(aancf::dead_force<double>(cable.end_node_id(), {0, -P}));
        aancf::static_solver<> solver;
        const auto result = solver.solve(cable, cable.straight_configuration({0, 0}, {1, 0}));
        REQUIRE(result.load_factor == 1.0);
        const vec2 tip = cable.tip_position(result.q);
        errors.push_back((tip - vec2(exact.x, exact.y)).norm());
        report << elements << " elements: tip error " << errors.back() << " m, " << result.iterations << " iterations, "
               << result.load_steps << " load steps\n";
    }
    INFO("elastica, exact tip (" << exact.x << ", " << exact.y << ") m\n" << report.str());
    // the tip is a node: the cubic Hermite element's nodal error is O(h^4) (its strain error O(h^2), squared by
    // the energy); 3.5 allows for the pre-asymptotic first refinement and the reduced bending quadrature
    for (std::size_t k = 1; k < errors.size(); ++k) CHECK(order(errors[k - 1], errors[k]) >= 3.5);
    CHECK(errors.back() <= 1e-6);  // 32 elements: ~1e-7 m, independent of the rate check
}

TEST_CASE("The hardest cantilever in one load step: adaptive increments and their count", "[analysis][static]") {
    // P L^2 / EI = 10 (tip angle ~ 80 degrees) given as a single increment: the increment control must find its
    // way without help, and the result matches the elastica (nearly inextensible: EA = 1e7).
    const double L = 1, EI = 1, EA = 1e7, P = 10;
    auto cable = cantilever<elastica_problem>(32, props::resultants(EA, EI, 1.0), L);
    cable.add_point_force(aancf::dead_force<double>(cable.end_node_id(), {0, -P}));
    aancf::static_solver<> solver;  // load_steps = 1
    const auto result = solver.solve(cable, cable.straight_configuration({0, 0}, {1, 0}));
    const elastica_state exact = elastica_tip({0, -P}, L, EA, EI);
    const double error = (cable.tip_position(result.q) - vec2(exact.x, exact.y)).norm();
    INFO("P L^2/EI = 10, 32 elements: " << result.iterations << " Newton iterations, " << result.load_steps
                                        << " load steps (" << result.rejected_steps << " rejected), "
                                        << result.backtracks << " backtracks, tip error " << error << " m");
    // the curvature is ~3x that of the test above, and the nodal error grows with its 4th-5th power: ~1e-5 m at
    // 32 elements, where P L^2 / EI = 3 had 3e-8 m; 1e-4 m is the bound
    CHECK(error <= 1e-4);
    CHECK(result.iterations <= 60);
}

TEST_CASE("Cantilever under self-weight and distributed loads: beam theory", "[analysis][static][loads]") {
    // Small deflection, w/L ~ 1e-5: the cubic Hermite element with consistent loads has exact nodal deflections
    // in linear beam theory, and what the geometrically exact element adds is O(theta^2 EA L^2 / EI) relative
    // (the axial shortening u' = -w'^2/2 that cubic axial fields cannot follow: membrane locking, ~1e-6 here;
    // at w/L = 1e-3 and EA L^2/EI = 5e6 it was 5e-4 on 2 elements). The static tolerance is tightened to 1e-13
    // so that Newton's error (bounded by it, in m) is 1e-8 of w.
    const double L = 1, EI = 2.0, EA = 1e4, rhoA = 0.5, g = 9.81 * 3.3e-5;  // q L^4 / (8 EI) ~ 1e-5 m
    const props section = props::resultants(EA, EI, rhoA);
    aancf::static_options tight;
    tight.tolerance = 1e-13;
    for (int elements : {2, 8}) {
        CAPTURE(elements);
        auto weighed = cantilever<default_problem>(elements, section, L);
        weighed.set_gravity({0, -g});
        aancf::static_solver<> solver(tight);
        const Eigen::VectorXd q0 = weighed.straight_configuration({0, 0}, {1, 0});
        const auto weight = solver.solve(weighed, q0);
        const double q_load = rhoA * g, expected = q_load * std::pow(L, 4) / (8 * EI);
        CHECK(-weighed.tip_position(weight.q)(1) == Approx(expected).epsilon(1e-6));

        // the same load as a distributed load: the same consistent vector, so the same equilibrium
        auto loaded = cantilever<default_problem>(elements, section, L);
        loaded.add_distributed_load({vec2(0, -q_load)});
        const auto distributed = solver.solve(loaded, q0);
        CHECK((distributed.q - weight.q).lpNorm<Eigen::Infinity>() <= 1e-14);  // both to Newton's round-off

        // on the root half only: tip deflection w a^3 (4L - a) / (24 EI), a = L/2
        auto half = cantilever<default_problem>(elements, section, L);
        half.add_distributed_load({vec2(0, -q_load), 0.0, L / 2});
        const auto partial = solver.solve(half, q0);
        const double a = L / 2, expected_half = q_load * a * a * a * (4 * L - a) / (24 * EI);
        CHECK(-half.tip_position(partial.q)(1) == Approx(expected_half).epsilon(1e-6));
    }
}

namespace {
// The elastic catenary (Irvine): unstretched length L0, weight per unstretched length w, axial stiffness EA,
// supports at (0, 0) and (D, 0). With H the horizontal force and V = w L0 / 2,
//   D = H L0 / EA + (2 H / w) asinh(w L0 / (2 H)),
//   y(L0/2) = -(V L0/2 - w L0^2/8) / EA - (sqrt(H^2 + V^2) - H) / w   (the midspan sag, downwards).
struct catenary {
    double H, sag;
};
catenary elastic_catenary(double L0, double D, double w, double EA) {
    // the span grows monotonically with H: bisection on [1e-6, 1e6] w L0 to the last bit
    auto span = [&](double H) { return H * L0 / EA + 2 * H / w * std::asinh(w * L0 / (2 * H)); };
    double low = 1e-6 * w * L0, high = 1e6 * w * L0;
    for (int iteration = 0; iteration < 200 && high - low > 1e-15 * high; ++iteration) {
        const double middle = (low + high) / 2;
        (span(middle) < D ? low : high) = middle;
    }
    const double H = (low + high) / 2;
    const double V = w * L0 / 2;
    return {H, (V * L0 / 2 - w * L0 * L0 / 8) / EA + (std::sqrt(H * H + V * V) - H) / w};
}

// A circular arc of chord D below the x axis, of length stretch * L0, parametrised by s in [0, L0] with uniform
// stretch: every element is in tension, as a pure cable's static start must be.
Eigen::VectorXd stretched_arc(const elastica_problem& cable, double L0, double D, double stretch) {
    const double S = stretch * L0;
    double half = 1.0;  // half-angle: sin(half)/half = D/S
    for (int i = 0; i < 100; ++i)
        half -= (std::sin(half) / half - D / S) / ((half * std::cos(half) - std::sin(half)) / (half * half));
    const double R = S / (2 * half);
    const vec2 centre(D / 2, R * std::cos(half));
    Eigen::VectorXd q(cable.dofs());
    for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) {
        const double phi = -pi / 2 - half + stretch * cable.mesh().node_at(j).s / R;
        q.segment<2>(4 * j) = centre + R * vec2(std::cos(phi), std::sin(phi));
        q.segment<2>(4 * j + 2) = stretch * vec2(-std::sin(phi), std::cos(phi));
    }
    q.segment<2>(0) = vec2(0, 0);  // exact at the supports
    q.segment<2>(4 * (cable.mesh().node_count() - 1)) = vec2(D, 0);
    return q;
}
}  // namespace

TEST_CASE("A pure cable pinned at both ends under gravity: the elastic catenary", "[analysis][static][catenary]") {
    // L0 = 10 m between supports 8 m apart, EA = 1e5 N, rho A = 1 kg/m, g = 9.81: H ~ 100 N, strain ~1e-3.
    const double L0 = 10, D = 8, EA = 1e5, rhoA = 1, g = 9.81;
    const catenary exact = elastic_catenary(L0, D, rhoA * g, EA);
    std::vector<double> sag_errors, force_errors;
    std::ostringstream report;
    for (int elements : {4, 8, 16, 32}) {
        elastica_problem cable(aancf::line_mesh<double>(L0, elements), props::resultants(EA, 0.0, rhoA));
        cable.set_gravity({0, -g});
        cable.add_constraint(aancf::pinned_node<double>(cable.start_node_id(), {0, 0}));
        cable.add_constraint(aancf::pinned_node<double>(cable.end_node_id(), {D, 0}));
        if (elements == 4) {
            // the straight start between the supports is compressed (D < L0): refused, naming the reason
            Eigen::VectorXd straight = cable.straight_configuration({0, 0}, {1, 0});
            for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) straight.segment<4>(4 * j) *= 1;
            straight.segment<2>(4 * elements) = vec2(D, 0);
            aancf::static_solver<> solver;
            REQUIRE_THROWS_WITH(solver.solve(cable, straight),
                                Catch::Contains("pure cable") && Catch::Contains("EI > 0"));
        }
        aancf::static_solver<> solver;
        const auto result = solver.solve(cable, stretched_arc(cable, L0, D, 1.01));
        const double sag = -cable.position(result.q, L0 / 2)(1);
        // the left pin's reaction on the cable is -mu (Phi_q^T mu = Q): its horizontal part is -H
        const double H = std::abs(result.multipliers(0));
        sag_errors.push_back(std::abs(sag - exact.sag));
        force_errors.push_back(std::abs(H - exact.H) / exact.H);
        // the reactions (-Phi_q^T mu on the pinned nodes' positions): the left pin pulls the cable to the left
        // and up, (-H, V), the right one (H, V); together they carry the weight rhoA g L0, which the solver's
        // equilibrium gives to its tolerance (1e-10 relative here: 1e-9 leaves margin), and V = rhoA g L0 / 2
        // by symmetry
        const auto reactions = aancf::support_reactions(cable, 0.0, result.q, result.multipliers);
        REQUIRE(reactions.size() == 2);
        CHECK(reactions[0].s == 0.0);
        CHECK(reactions[1].s == L0);
        const double weight = rhoA * g * L0;
        CHECK(std::abs(reactions[0].force(0) + H) <= 1e-9 * H);
        CHECK(std::abs(reactions[1].force(0) - H) <= 1e-9 * H);
        CHECK(std::abs(reactions[0].force(1) + reactions[1].force(1) - weight) <= 1e-9 * weight);
        CHECK(std::abs(reactions[0].force(1) - weight / 2) <= 1e-9 * weight);
        report << elements << " elements: sag error " << sag_errors.back() << " m, H error " << force_errors.back()
               << " (relative), " << result.iterations << " iterations\n";
    }
    INFO("catenary: H = " << exact.H << " N, sag = " << exact.sag << " m\n" << report.str());
    // the midspan is a node: O(h^4) as for the elastica; 3.5 allows the first, coarse refinement to be short
    for (std::size_t k = 2; k < sag_errors.size(); ++k) CHECK(order(sag_errors[k - 1], sag_errors[k]) >= 3.5);
    CHECK(sag_errors.back() <= 1e-6 * exact.sag);
    CHECK(force_errors.back() <= 1e-6);
}

TEST_CASE("A load the cable cannot carry: static_failure keeps the last converged state", "[analysis][static]") {
    // A free cable (no support) under a net force has no static equilibrium at all: its tangent is singular
    // (rigid-body motions cost nothing) and no increment can converge.
    auto cable = default_problem(aancf::line_mesh<double>(1.0, 4), props::circular(2e9, 7800, 0.01));
    cable.add_point_force(aancf::dead_force<double>(cable.end_node_id(), {0, 1.0}));
    const Eigen::VectorXd q0 = cable.straight_configuration({0, 0}, {1, 0});
    aancf::static_solver<> solver;
    try {
        solver.solve(cable, q0);
        FAIL("no exception");
    } catch (const aancf::static_failure& failure) {
        CHECK(failure.load_factor == 0.0);
        CHECK((failure.q - q0).lpNorm<Eigen::Infinity>() == 0.0);
        CHECK(std::string(failure.what()).find("cannot be followed beyond load factor 0") != std::string::npos);
    }
    CHECK(cable.load_factor() == 1.0);  // put back
}

TEST_CASE("Static equilibrium equals a long, damped HHT run to rest", "[analysis][static][hht]") {
    // L = 0.5 m steel cantilever (d = 1 cm), tip force 2 N down (P L^2 / EI = 0.5), C = 0.1 s. The slowest
    // decay is the overdamped modes' e^(-t/C): after 4 s their amplitude is e^-40 of the start, so the HHT state is
    // the static one to the stepper's Newton tolerances (1e-12 m); 1e-9 m is the bound.
    const double L = 0.5, P = 2;
    auto cable = cantilever<default_problem>(8, props::circular(2e9, 7800, 0.01, 0.1), L);
    cable.add_point_force(aancf::dead_force<double>(cable.end_node_id(), {0, -P}));
    const Eigen::VectorXd q0 = cable.straight_configuration({0, 0}, {1, 0});
    aancf::static_solver<> solver;
    const auto result = solver.solve(cable, q0);

    aancf::hht_options options;
    options.alpha = -0.3;
    aancf::hht_index3<aancf::cholmod_schur_solver> stepper(options);
    aancf::dynamic_state<double> state;
    state.q = q0;
    state.q_dot.setZero(cable.dofs());
    stepper.initialize(cable, state);
    for (int step = 0; step < 4000; ++step) stepper.advance(cable, state, 1e-3);
    const double difference = (state.q - result.q).lpNorm<Eigen::Infinity>();
    INFO("static vs HHT at rest: max |dq| = " << difference << " (tip deflection " << -cable.tip_position(result.q)(1)
                                              << " m)");
    CHECK(difference <= 1e-9);
    CHECK(state.q_dot.lpNorm<Eigen::Infinity>() <= 1e-9);
}

TEST_CASE("KINSOL and the built-in Newton find the same equilibrium", "[analysis][static][kinsol]") {
    // Both solve F = 0 to the relative tolerance 1e-10 on coordinates of O(1 m); they share only the residual, so
    // their results agree to a few times that.
    const double L = 1, P = 2;
    auto cable = cantilever<elastica_problem>(8, props::resultants(1e4, 1.0, 1.0), L);
    cable.add_point_force(aancf::dead_force<double>(cable.end_node_id(), {0, -P}));
    const Eigen::VectorXd q0 = cable.straight_configuration({0, 0}, {1, 0});
    aancf::static_options options;
    options.load_steps = 4;
    aancf::static_solver<> newton(options);
    aancf::static_solver<aancf::kinsol_corrector> kinsol(options);
    const auto a = newton.solve(cable, q0);
    const auto b = kinsol.solve(cable, q0);
    INFO("Newton: " << a.iterations << " iterations, " << a.load_steps << " steps; KINSOL: " << b.iterations
                    << " iterations, " << b.load_steps
                    << " steps; max |dq| = " << (a.q - b.q).lpNorm<Eigen::Infinity>());
    CHECK((a.q - b.q).lpNorm<Eigen::Infinity>() <= 1e-9);
    CHECK((a.multipliers - b.multipliers).lpNorm<Eigen::Infinity>() <= 1e-8 * a.multipliers.lpNorm<Eigen::Infinity>());
}

namespace {
// The follower-loaded elastica: the tip force turns with the tip tangent, P = f_n n(theta_L) with
// n = (-sin, cos). Two unknowns (kappa0, theta_L) by Newton on (kappa(L), theta(L) - theta_L).
elastica_state follower_elastica_tip(double normal_force, double L, double EA, double EI) {
    Eigen::Vector2d x(normal_force * L / EI, normal_force * L * L / (2 * EI));  // linear theory
    auto residual = [&](const Eigen::Vector2d& u) {
        const vec2 P = normal_force * vec2(-std::sin(u(1)), std::cos(u(1)));
        const auto end = integrate_elastica(u(0), P, L, EA, EI);
        return Eigen::Vector2d(end.kappa, end.theta - u(1));
    };
    for (int iteration = 0; iteration < 50; ++iteration) {
        const Eigen::Vector2d r = residual(x);
        Eigen::Matrix2d J;
        for (int j = 0; j < 2; ++j) {
            Eigen::Vector2d plus = x, minus = x;
            const double h = 1e-7 * (1 + std::abs(x(j)));
            plus(j) += h;
            minus(j) -= h;
            J.col(j) = (residual(plus) - residual(minus)) / (2 * h);
        }
        const Eigen::Vector2d step = J.partialPivLu().solve(r);
        x -= step;
        if (step.lpNorm<Eigen::Infinity>() < 1e-15) break;
    }
    return integrate_elastica(x(0), normal_force * vec2(-std::sin(x(1)), std::cos(x(1))), L, EA, EI);
}
}  // namespace

TEST_CASE("A follower tip force: the follower elastica, and Newton stays quadratic with its load stiffness",
          "[analysis][static][follower]") {
    // A force normal to the tip tangent, f_n = -2 N (P L^2 / EI = 2): it turns with the tip.
    const double L = 1, EI = 1, EA = 1e4, f_n = -2;
    const elastica_state exact = follower_elastica_tip(f_n, L, EA, EI);
    auto make = [&] {
        auto cable = cantilever<elastica_problem>(32, props::resultants(EA, EI, 1.0), L);
        cable.add_point_force(aancf::follower_force<double>(cable.end_node_id(), {0, f_n}));
        return cable;
    };
    auto cable = make();
    const Eigen::VectorXd q0 = cable.straight_configuration({0, 0}, {1, 0});
    aancf::static_solver<> exact_tangent;  // SparseLU on the full, non-symmetric matrix
    const auto result = exact_tangent.solve(cable, q0);
    const double error = (cable.tip_position(result.q) - vec2(exact.x, exact.y)).norm();
    const double theta_tip = std::atan2(cable.node_slope(result.q, cable.end_node_id())(1),
                                        cable.node_slope(result.q, cable.end_node_id())(0));
    INFO("follower elastica: tip error " << error << " m (exact (" << exact.x << ", " << exact.y << "), tip angle "
                                         << theta_tip << " rad), " << result.iterations << " iterations");
    CHECK(error <= 1e-6);  // 32 elements: as the dead-load test, ~3e-8 m
    CHECK(std::abs(theta_tip - exact.theta) <= 1e-6);

    // quadratic convergence of the last increment: where the residual is well above round-off, each
    // iteration squares it up to a constant, so log(r_k+1)/log(r_k) -> 2; the symmetric part of the tangent
    // (a Cholesky-type solver) converges only linearly and needs more iterations
    const auto& history = result.last_increment.residual_history;
    double best_order = 0;
    for (std::size_t k = 1; k + 1 < history.size(); ++k)
        if (history[k] < 1e-3 && history[k + 1] > 1e-13)
            best_order = std::max(best_order, std::log(history[k + 1]) / std::log(history[k]));
    CHECK(best_order >= 1.8);
    auto symmetric_cable = make();
    aancf::static_solver<aancf::newton_line_search<aancf::eigen_schur_solver>> symmetric_tangent;
    const auto symmetric = symmetric_tangent.solve(symmetric_cable, q0);
    CHECK((symmetric.q - result.q).lpNorm<Eigen::Infinity>() <= 1e-8);
    CHECK(symmetric.iterations > result.iterations);
}

// --- modal analysis ----------------------------------------------------------------------------------

namespace {
// Euler-Bernoulli: omega_n = (beta_n L)^2 sqrt(EI / (rho A L^4)).
const double clamped_free_beta[] = {1.8751040687119611, 4.6940911329741746, 7.8547574382376126};
const double free_free_beta[] = {4.7300407448627040, 7.8532046240958376, 10.995607838001671};

default_problem steel_rod(int elements, const std::string& support) {
    default_problem cable(aancf::line_mesh<double>(1.0, elements), props::circular(2e9, 7800, 0.01));
    if (support == "clamped") cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
    if (support == "pinned") cable.add_constraint(aancf::pinned_node<double>(0, {0, 0}));
    return cable;
}
}  // namespace

TEST_CASE("Free-free and clamped-free frequencies converge to Euler-Bernoulli as h^4, rigid-body modes counted",
          "[analysis][modal]") {
    const props steel = props::circular(2e9, 7800, 0.01);
    const double scale = std::sqrt(steel.EI / steel.rhoA);  // L = 1 m
    for (const std::string support : {"clamped", "free"}) {
        CAPTURE(support);
        const double* beta = support == "clamped" ? clamped_free_beta : free_free_beta;
        std::vector<std::vector<double>> errors(3);
        std::ostringstream report;
        for (int elements : {4, 8, 16, 32}) {
            const default_problem rod = steel_rod(elements, support);
            const auto modes = aancf::modal_analysis(rod, rod.straight_configuration({0, 0}, {1, 0}), {3});
            CHECK(modes.rigid_body_modes == (support == "clamped" ? 0 : 3));
            REQUIRE(modes.frequencies.size() == 3);
            report << elements << " elements:";
            for (int k = 0; k < 3; ++k) {
                const double exact = beta[k] * beta[k] * scale;
                errors[k].push_back(std::abs(modes.frequencies[k] - exact) / exact);
                report << " " << errors[k].back();
            }
            report << "\n";
            // M-normalised shapes
            const Eigen::VectorXd v = modes.shapes.col(0);
            Eigen::VectorXd Mv;
            rod.mass_times(v, Mv);
            CHECK(v.dot(Mv) == Approx(1.0).epsilon(1e-10));
        }
        INFO(support << "-free relative frequency errors (modes 1-3):\n" << report.str());
        // O(h^4) for the cubic Hermite element's eigenvalues (2(p + 1 - m) = 4); the coarsest mesh is
        // pre-asymptotic for the higher modes, so the rate is checked from 8 elements on
        for (int k = 0; k < 3; ++k)
            for (std::size_t r = 2; r < errors[k].size(); ++r) {
                CAPTURE(k, r);
                CHECK(order(errors[k][r - 1], errors[k][r]) >= 3.5);
            }
        CHECK(errors[0].back() <= 1e-6);
    }
    // a pinned-free rod has one rigid-body mode, the rotation about the pin
    const default_problem pendulum = steel_rod(8, "pinned");
    CHECK(aancf::modal_analysis(pendulum, pendulum.straight_configuration({0, 0}, {1, 0}), {2}).rigid_body_modes == 1);
}

TEST_CASE("Dense and Spectra eigensolvers agree, with and without rigid-body modes", "[analysis][modal][spectra]") {
    for (const std::string support : {"clamped", "free"}) {
        CAPTURE(support);
        const default_problem rod = steel_rod(64, support);
        const Eigen::VectorXd q = rod.straight_configuration({0, 0}, {1, 0});
        const auto dense = aancf::modal_analysis(rod, q, {6});
        const auto spectra = aancf::modal_analysis<aancf::spectra_modal_eigensolver>(rod, q, {6});
        aancf::modal_options small_limit;
        small_limit.count = 6;
        small_limit.dense_limit = 10;
        const auto automatic = aancf::modal_analysis<aancf::automatic_modal_eigensolver>(rod, q, small_limit);
        CHECK(dense.method == "dense");
        CHECK(spectra.method == "spectra");
        CHECK(automatic.method == "spectra");
        CHECK(spectra.rigid_body_modes == dense.rigid_body_modes);
        REQUIRE(spectra.frequencies.size() == dense.frequencies.size());
        for (std::size_t k = 0; k < dense.frequencies.size(); ++k) {
            // both converged to round-off of the same pencil: Spectra's tolerance is 1e-12 relative
            CHECK(spectra.frequencies[k] == Approx(dense.frequencies[k]).epsilon(1e-9));
            // the same shape up to sign: |v_d^T M v_s| = 1 for M-normalised, simple modes
            Eigen::VectorXd Mv;
            rod.mass_times(Eigen::VectorXd(spectra.shapes.col(static_cast<Eigen::Index>(k))), Mv);
            CHECK(std::abs(dense.shapes.col(static_cast<Eigen::Index>(k)).dot(Mv)) == Approx(1.0).epsilon(1e-7));
        }
    }
}

TEST_CASE("Modes about a pre-stressed equilibrium: a taut string's frequencies n pi / L sqrt(T / rho A)",
          "[analysis][modal][static]") {
    // A pure cable between two pins stretched by 1e-3 (T = EA 1e-3 = 100 N): its transverse modes are a string's
    // (the geometric stiffness of the static state), with the element's O(h^4) error, ~1e-5 at 32 elements.
    const double L = 2, EA = 1e5, rhoA = 0.5, stretch = 1e-3;
    elastica_problem cable(aancf::line_mesh<double>(L, 32), props::resultants(EA, 0.0, rhoA));
    cable.add_constraint(aancf::pinned_node<double>(cable.start_node_id(), {0, 0}));
    cable.add_constraint(aancf::pinned_node<double>(cable.end_node_id(), {L * (1 + stretch), 0}));
    Eigen::VectorXd q0 = cable.straight_configuration({0, 0}, {1, 0});
    for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) q0.segment<4>(4 * j) *= 1 + stretch;
    aancf::static_solver<> solver;
    const auto equilibrium = solver.solve(cable, q0);
    const auto modes = aancf::modal_analysis(cable, equilibrium.q, {3});
    const double T = EA * stretch;
    CHECK(modes.rigid_body_modes == 0);
    for (int n = 1; n <= 3; ++n) {
        // the stretched string: length L (1 + stretch), mass rho A L: omega_n = n pi / L sqrt(T / (rho A (1 + s)))
        // in reference coordinates, i.e. n pi sqrt(T / rhoA) / (L (1 + stretch)) * sqrt(1 + stretch)
        const double exact = n * pi / L * std::sqrt(T / rhoA) / std::sqrt(1 + stretch);
        CHECK(modes.frequencies[n - 1] == Approx(exact).epsilon(1e-4));
    }
}
