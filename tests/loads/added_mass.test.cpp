// Tests of the added mass of the water (include/aancf/loads/added_mass.hpp; THEORY.md section 10.6): the mass
// density against its formula, its symmetry and definiteness, its power against differences of the kinetic
// energy; the element's added mass against a direct quadrature and through the problem (M(q) v, M(q), the
// iteration matrix, the kinetic energy; nothing changes without it); a taut string's transverse and axial
// frequencies in water; a horizontal cable sinking with drag and added mass; the energy balance with M(q).
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "aancf/analysis/modal.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/assembly/observables.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/linear_solver/chain.hpp"
#include "aancf/loads/added_mass.hpp"
#include "aancf/loads/buoyancy.hpp"
#include "aancf/loads/morison_drag.hpp"
#include "aancf/loads/water.hpp"

// (a namespace of its own: test_loads compiles its files as one unit, CMake UNITY_BUILD)
namespace added_mass_test {

namespace {
using vec2 = Eigen::Vector2d;
using vec3 = Eigen::Vector3d;

// rho_w = 1025 kg/m^3 and d_h = 5 cm: rho_w A_h = 2.01 kg/m; C_an = 1 (a cylinder's potential-flow value),
// C_at = 0.3 (not MoorDyn's usual 0, so that the axial part is exercised and differs from the normal one).
constexpr double rho_w = 1025, d_h = 0.05, C_an = 1.0, C_at = 0.3, C_dn = 1.2;
const double displaced = rho_w * M_PI * d_h * d_h / 4;

template <int D>
Eigen::Matrix<double, D, 1> down() {
    Eigen::Matrix<double, D, 1> g = Eigen::Matrix<double, D, 1>::Zero();
    g(1) = -9.81;
    return g;
}

template <int D>
using element = aancf::ancf_cable_element<double, aancf::green_lagrange_strain, aancf::geometric_curvature, D>;
template <int D>
using problem = aancf::cable_problem<element<D>>;

/// The Hermite shapes of THEORY.md section 1.1 written out again (the direct quadrature does not use the
/// library's).
Eigen::Vector4d shapes(double x, double L) {
    const double xi = x / L;
    return {1 - 3 * xi * xi + 2 * xi * xi * xi, L * (xi - 2 * xi * xi + xi * xi * xi), 3 * xi * xi - 2 * xi * xi * xi,
            L * (xi * xi * xi - xi * xi)};
}
Eigen::Vector4d shape_slopes(double x, double L) {
    const double xi = x / L;
    return {(-6 * xi + 6 * xi * xi) / L, 1 - 4 * xi + 3 * xi * xi, (6 * xi - 6 * xi * xi) / L, 3 * xi * xi - 2 * xi};
}

/// M_e = Int S^T Ma S ds by composite Simpson's rule on n intervals, Ma from its formula.
template <int D>
Eigen::MatrixXd direct_element_mass(const Eigen::Matrix<double, 4 * D, 1>& e, double L, double surface, int n) {
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(4 * D, 4 * D);
    for (int i = 0; i <= n; ++i) {
        const double x = L * i / n, w = L / (3 * n) * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
        const Eigen::Vector4d S = shapes(x, L), Sx = shape_slopes(x, L);
        Eigen::Matrix<double, D, 1> r = Eigen::Matrix<double, D, 1>::Zero(), r_x = r;
        for (int k = 0; k < 4; ++k)
            r += S(k) * e.template segment<D>(D * k), r_x += Sx(k) * e.template segment<D>(D * k);
        if (!(r(1) < surface)) continue;
        const Eigen::Matrix<double, D, 1> t = r_x.normalized();
        const Eigen::Matrix<double, D, D> Ma =
            displaced *
            (C_an * (Eigen::Matrix<double, D, D>::Identity() - t * t.transpose()) + C_at * t * t.transpose());
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) M.block<D, D>(D * a, D * b) += w * S(a) * S(b) * Ma;
    }
    return M;
}

/// The library's element added mass (5 Gauss points) of the element e of length L starting at s = 0.
template <int D>
Eigen::Matrix<double, 4 * D, 4 * D> library_element_mass(const aancf::added_mass<double, D>& load,
                                                         const Eigen::Matrix<double, 4 * D, 1>& e, double L) {
    Eigen::Matrix<double, 4 * D, 4 * D> M = Eigen::Matrix<double, 4 * D, 4 * D>::Zero();
    aancf::line_load_mass_terms<double, D> terms;
    terms.matrix = &M;
    aancf::integrate_line_load_mass(load, aancf::gauss_legendre_unit<double>(aancf::line_load_quadrature_points(load)),
                                    0.0, L, e, terms);
    return M;
}
}  // namespace

TEST_CASE("The added mass density is rho_w A_h (C_an P + C_at t t^T), symmetric and positive definite",
          "[loads][water][added_mass]") {
    const aancf::water<double, 3> sea(rho_w, down<3>(), 0.5);
    const aancf::added_mass<double, 3> load(sea, d_h, C_an, C_at);
    aancf::cable_point<double, 3> p;
    p.r = vec3(0.3, -1.0, 0.2);
    p.r_x = vec3(1.05, 0.2, -0.3);  // stretched: t is r_x normalised
    p.r_dot = vec3(0.4, -0.7, 0.5);
    p.r_x_dot = vec3(0.1, 0.3, -0.2);
    aancf::line_mass<double, 3> Ma;
    load.mass(p, Ma);
    const vec3 t = p.r_x.normalized();
    const Eigen::Matrix3d expected =
        displaced * (C_an * (Eigen::Matrix3d::Identity() - t * t.transpose()) + C_at * t * t.transpose());
    // a sum of a few terms of size 2 kg/m: to round-off (1e-15 relative)
    CHECK((Ma - expected).cwiseAbs().maxCoeff() <= 1e-15 * displaced);
    CHECK((Ma - Ma.transpose()).cwiseAbs().maxCoeff() == 0);
    // eigenvalues m_t (along t) and m_n twice (across): positive definite for C_an, C_at > 0
    const Eigen::Vector3d eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Ma).eigenvalues();
    CHECK(eigenvalues(0) == Approx(displaced * C_at).epsilon(1e-14));
    CHECK(eigenvalues(1) == Approx(displaced * C_an).epsilon(1e-14));
    CHECK(eigenvalues(2) == Approx(displaced * C_an).epsilon(1e-14));
    CHECK((Ma * t - displaced * C_at * t).norm() <= 1e-15 * displaced);
    // above the surface: nothing
    aancf::cable_point<double, 3> dry = p;
    dry.r(1) = 0.6;
    load.mass(dry, Ma);
    CHECK(Ma.norm() == 0);
    CHECK(load.mass_power(dry) == 0);
    // the power: -d/dtau of 1/2 v^T Ma(r_x + tau r_x_dot) v at fixed v, by central differences (step 1e-6:
    // truncation ~1e-12, round-off ~1e-16/1e-6 of a 1 J/m energy; checked to 1e-8 of the power's scale)
    const auto kinetic = [&](double tau) {
        aancf::cable_point<double, 3> q = p;
        q.r_x = p.r_x + tau * p.r_x_dot;
        aancf::line_mass<double, 3> M;
        load.mass(q, M);
        return p.r_dot.dot(M * p.r_dot) / 2;
    };
    const double h = 1e-6, difference = -(kinetic(h) - kinetic(-h)) / (2 * h);
    INFO("mass power " << load.mass_power(p) << " W/m, differences " << difference);
    CHECK(std::abs(load.mass_power(p) - difference) <= 1e-8 * displaced);
    CHECK(std::abs(load.mass_power(p)) > 1e-2);  // not trivially zero at this state
    // an isotropic added mass (C_an = C_at) is constant: no power
    CHECK(aancf::added_mass<double, 3>(sea, d_h, 0.7, 0.7).mass_power(p) == 0);
}

TEST_CASE("The element's added mass is the direct quadrature of S^T Ma S, and the problem's M(q) has it",
          "[loads][water][added_mass]") {
    const double L = 0.7;
    SECTION("planar: a straight element is integrated exactly, a bent one to the fourth power of its turn") {
        const aancf::added_mass<double, 2> load(aancf::water<double, 2>(rho_w, down<2>(), 10.0), d_h, C_an, C_at);
        Eigen::Matrix<double, 8, 1> straight;
        const vec2 t0 = vec2(1.0, 0.3).normalized();
        straight << 0.1, -1.0, 1.03 * t0, 0.1 + 1.03 * L * t0(0), -1.0 + 1.03 * L * t0(1), 1.03 * t0;
        // Simpson's rule on 2000 intervals: error ~ L^5/n^4 |f''''| ~ 1e-14 for these smooth integrands
        const Eigen::MatrixXd straight_direct = direct_element_mass<2>(straight, L, 10.0, 2000);
        const double scale = straight_direct.cwiseAbs().maxCoeff();
        CHECK((library_element_mass<2>(load, straight, L) - straight_direct).cwiseAbs().maxCoeff() <= 1e-12 * scale);
        // bent: nodal slopes turned by -+0.2 rad (the tangent turns 0.4 rad along the element)
        for (const double turn : {0.1, 0.2}) {
            Eigen::Matrix<double, 8, 1> bent;
            bent << 0, -1, std::cos(turn), -std::sin(turn), L, -1, std::cos(turn), std::sin(turn);
            const Eigen::MatrixXd direct = direct_element_mass<2>(bent, L, 10.0, 2000);
            const double error = (library_element_mass<2>(load, bent, L) - direct).cwiseAbs().maxCoeff();
            Eigen::Matrix<double, 8, 8> four = Eigen::Matrix<double, 8, 8>::Zero();
            aancf::line_load_mass_terms<double, 2> terms;
            terms.matrix = &four;
            aancf::integrate_line_load_mass(load, aancf::gauss_legendre_unit<double>(4), 0.0, L, bent, terms);
            const double error4 = (four - direct).cwiseAbs().maxCoeff();
            INFO("[element] turn " << 2 * turn << " rad: 5-point error " << error / scale << ", 4-point "
                                   << error4 / scale << " of max |M_e|");
            // measured 9.3e-9 (0.2 rad) and 1.6e-7 (0.4 rad): the ratio 16.8 of a fourth-order error; bounded by
            // 2e-5 turn^4 (margin 1.6 to 1.7), which a 4-point rule (measured 7.1e-6 and 2.6e-5, second order) or a
            // wrong Ma exceeds by orders
            CHECK(error <= 2e-5 * std::pow(2 * turn, 4) * scale);
        }
    }
    SECTION("spatial, through the problem: M(q) v, M(q), c_M M(q) in the iteration matrix, T(q, q_dot)") {
        problem<3> cable(aancf::line_mesh<double>(2.1, 3), aancf::cable_properties<double>::resultants(1e5, 1.0, 8.0));
        // the surface at y = -0.1 cuts the cable, which dips from y = 0 to y = -0.3 and back
        const aancf::water<double, 3> sea(rho_w, down<3>(), -0.1);
        Eigen::VectorXd q = cable.straight_configuration(vec3::Zero(), vec3(1, 0, 0));
        for (int j = 0; j < 4; ++j) {
            q(6 * j + 1) = -0.3 * std::sin(M_PI * j / 3);
            q(6 * j + 2) = 0.05 * j;
            q(6 * j + 4) = -0.3 * M_PI / 2.1 * std::cos(M_PI * j / 3);
        }
        Eigen::VectorXd v(q.size());
        for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = std::sin(1.7 * i + 0.3);
        // without added mass the new members are the old ones, bit for bit
        Eigen::VectorXd plain, with_q;
        cable.mass_times(v, plain);
        cable.mass_times(q, v, with_q);
        CHECK_FALSE(cable.has_configuration_mass());
        CHECK((plain - with_q).cwiseAbs().maxCoeff() == 0);
        CHECK(cable.kinetic_energy(q, v) == cable.kinetic_energy(v));
        CHECK(Eigen::MatrixXd(cable.mass_matrix(q) - cable.mass_matrix()).cwiseAbs().maxCoeff() == 0);
        const Eigen::MatrixXd cable_mass = cable.mass_matrix();

        const aancf::added_mass<double, 3> load(sea, d_h, C_an, C_at);
        cable.add_line_load(load);
        REQUIRE(cable.has_configuration_mass());
        const Eigen::MatrixXd M = cable.mass_matrix(q);
        const double scale = M.cwiseAbs().maxCoeff();
        // symmetric to the bit, and M(q) v, T and the iteration matrix consistent with M(q) to round-off (1e-14 of
        // its scale: sums of a few dozen terms)
        CHECK((M - M.transpose()).cwiseAbs().maxCoeff() == 0);
        cable.mass_times(q, v, with_q);
        CHECK((with_q - M * v).cwiseAbs().maxCoeff() <= 1e-14 * scale);  // |v| <= 1
        CHECK(cable.kinetic_energy(q, v) == Approx(v.dot(M * v) / 2).epsilon(1e-13));
        CHECK(cable.kinetic_energy(q, v) > cable.kinetic_energy(v));
        Eigen::SparseMatrix<double> A = cable.iteration_matrix_pattern();
        Eigen::VectorXd Q;
        cable.forces_and_iteration_matrix(0.0, q, v, 2.5, 0.0, 0.0, false, Q, A);
        CHECK((Eigen::MatrixXd(A) - 2.5 * M).cwiseAbs().maxCoeff() <= 1e-14 * 2.5 * scale);
        // against the direct quadrature, assembled, with the whole cable under water (where the surface cuts an
        // element the library integrates the Gauss points below it, which a direct quadrature cannot match): the
        // elements turn by up to 0.45 rad, and the bound 2e-5 turn^4 of the planar section is 8e-7
        problem<3> deep(aancf::line_mesh<double>(2.1, 3), aancf::cable_properties<double>::resultants(1e5, 1.0, 8.0));
        deep.add_line_load(
            aancf::added_mass<double, 3>(aancf::water<double, 3>(rho_w, down<3>(), 10.0), d_h, C_an, C_at));
        Eigen::MatrixXd expected = cable_mass;
        for (int i = 0; i < 3; ++i)
            expected.block<12, 12>(6 * i, 6 * i) += direct_element_mass<3>(q.segment<12>(6 * i), 0.7, 10.0, 2000);
        const double deep_error = (Eigen::MatrixXd(deep.mass_matrix(q)) - expected).cwiseAbs().maxCoeff();
        INFO("[problem] assembled M(q) against the direct quadrature: " << deep_error / scale << " of max |M|");
        CHECK(deep_error <= 8e-7 * scale);
        // where the surface cuts the cable only the Gauss points below it count: the cut cable's M(q) is the deep
        // one's less a positive semi-definite part (eigenvalues >= -1e-14 of the scale, round-off; measured -8e-17
        // to 0.42 kg)
        const Eigen::VectorXd lost =
            Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(deep.mass_matrix(q)) - M).eigenvalues();
        INFO("[problem] eigenvalues of M_deep - M_cut from " << lost.minCoeff() << " to " << lost.maxCoeff());
        CHECK(lost.minCoeff() >= -1e-14 * scale);
        CHECK(lost.maxCoeff() >= 0.1 * displaced * 0.7);  // not nothing: at least a tenth of an element's
        // the added mass is not part of the cable's own mass matrix or momentum
        CHECK(Eigen::MatrixXd(cable.mass_matrix()).isApprox(cable_mass, 0));
    }
}

TEST_CASE("A taut string in water: the transverse frequencies carry the normal added mass, the axial ones do not",
          "[loads][water][added_mass][modal]") {
    // A string of L = 10 m, rho A = 8 kg/m, EA = 1e5 N, pinned at both ends 0.2 % longer than its length, in water
    // with C_an = 1, C_at = 0 (MoorDyn's): stretch lambda = 1.002, Green-Lagrange strain e = (lambda^2 - 1)/2. The
    // linearised equations per unit reference length are m_T y_tt = EA e y_xx across (m_T = rho A + rho_w A_h C_an)
    // and rho A u_tt = EA (lambda^2 + e) u_xx along (no added mass along: C_at = 0), so
    //     omega_n = n pi/L sqrt(EA e/m_T),   omega_n,axial = n pi/L sqrt(EA (lambda^2 + e)/(rho A))
    // (EA e = 200 N; EI = 1e-6 N m^2 shifts the modes by EI (n pi/L)^2/(2 EA e) < 1e-9). The 40 cubic elements'
    // frequencies of the first three modes each way are measured within 5e-9 (transverse) and 3e-9 (axial) of
    // these: checked to 1e-6 (a margin of 200 for the discretisation). Leaving the added mass out of the transverse
    // modes shifts them by 11 %, putting C_an on the axial ones by 11 % too.
    const double L = 10, rhoA = 8, EA = 1e5, lambda = 1.002, strain = (lambda * lambda - 1) / 2;
    problem<2> string(aancf::line_mesh<double>(L, 40), aancf::cable_properties<double>::resultants(EA, 1e-6, rhoA));
    const aancf::water<double, 2> sea(rho_w, down<2>(), 100.0);
    string.add_line_load(aancf::added_mass<double, 2>(sea, d_h, C_an, 0.0));
    Eigen::VectorXd stretched = string.straight_configuration(vec2::Zero(), vec2(1, 0));
    for (std::size_t j = 0; j < string.mesh().node_count(); ++j) {
        stretched(4 * j) *= lambda;
        stretched(4 * j + 2) = lambda;
    }
    string.add_constraint(aancf::pinned_node<double>(string.start_node_id(), {0, 0}));
    string.add_constraint(aancf::pinned_node<double>(string.end_node_id(), {lambda * L, 0}));
    aancf::modal_options options;
    options.count = 200;  // all (the dense solver finds every mode of the 160 reduced coordinates)
    const aancf::modal_result modes = aancf::modal_analysis(string, stretched, options);
    std::vector<double> transverse, axial;
    for (std::size_t k = 0; k < modes.frequencies.size(); ++k) {
        double across = 0, along = 0;  // the mode's position components
        for (std::size_t j = 0; j < string.mesh().node_count(); ++j) {
            along += std::pow(modes.shapes(4 * j, static_cast<Eigen::Index>(k)), 2);
            across += std::pow(modes.shapes(4 * j + 1, static_cast<Eigen::Index>(k)), 2);
        }
        (across > along ? transverse : axial).push_back(modes.frequencies[k]);
    }
    REQUIRE(transverse.size() >= 3);
    REQUIRE(axial.size() >= 3);
    const double m_T = rhoA + displaced * C_an;
    double worst_transverse = 0, worst_axial = 0;
    for (int n = 1; n <= 3; ++n) {
        const double exact = n * M_PI / L * std::sqrt(EA * strain / m_T);
        const double exact_axial = n * M_PI / L * std::sqrt(EA * (lambda * lambda + strain) / rhoA);
        worst_transverse = std::max(worst_transverse, std::abs(transverse[n - 1] / exact - 1));
        worst_axial = std::max(worst_axial, std::abs(axial[n - 1] / exact_axial - 1));
        INFO("[string] n = " << n << ": transverse " << transverse[n - 1] << " rad/s (exact " << exact << "), axial "
                             << axial[n - 1] << " (exact " << exact_axial << ")");
        CHECK(std::abs(transverse[n - 1] / exact - 1) <= 1e-6);
        CHECK(std::abs(axial[n - 1] / exact_axial - 1) <= 1e-6);
    }
    INFO("[string] worst relative error: transverse " << worst_transverse << ", axial " << worst_axial);
    CHECK(worst_transverse <= 1e-6);
}

namespace {
// A free wire of 4 m, rho A = 8 kg/m, EA = 1e5 N, EI = 1 N m^2 on `elements` elements, as in the water tests of
// water_ground.test.cpp: submerged weight w_s = (rho A - rho_w A_h) g = 58.7 N/m.
constexpr double line_mass = 8;
double submerged_weight() { return (line_mass - displaced) * 9.81; }

/// The free wire deep in still water with buoyancy, drag (C_dn, C_dt) and, if C_a_axial >= 0, the added mass
/// (C_an, C_a_axial).
template <int D>
problem<D> wire_in_water(int elements, double C_dt, double C_a_axial) {
    problem<D> cable(aancf::line_mesh<double>(4.0, elements),
                     aancf::cable_properties<double>::resultants(1e5, 1.0, line_mass));
    cable.set_gravity(down<D>());
    const aancf::water<double, D> sea(rho_w, down<D>(), 100.0);
    cable.add_line_load(aancf::buoyancy<double, D>(sea, d_h));
    cable.add_line_load(aancf::morison_drag<double, D>(sea, d_h, C_dn, C_dt));
    if (C_a_axial >= 0) cable.add_line_load(aancf::added_mass<double, D>(sea, d_h, C_an, C_a_axial));
    return cable;
}

/// Straight along x from the origin, at rest.
template <int D>
aancf::dynamic_state<double> at_rest_along_x(const problem<D>& cable) {
    Eigen::Matrix<double, D, 1> along = Eigen::Matrix<double, D, 1>::Zero();
    along(0) = 1;
    aancf::dynamic_state<double> state;
    state.q = cable.straight_configuration(Eigen::Matrix<double, D, 1>::Zero(), along);
    state.q_dot.setZero(state.q.size());
    return state;
}

template <int D>
aancf::hht_index3<aancf::block_chain_solver<2 * D>> trapezoidal_stepper(
    aancf::jacobian_update update = aancf::jacobian_update::every_iteration) {
    aancf::hht_options o;
    o.alpha = 0;  // the trapezoidal rule: no numerical dissipation, second order
    o.update = update;
    return aancf::hht_index3<aancf::block_chain_solver<2 * D>>(o);
}

/// The sinking of check_sinking (water_ground.test.cpp) with or without the normal added mass; returns the Newton
/// iterations per step, and checks v(t) against v_T tanh(t/tau), tau = m_tot v_T / w_s.
template <int D>
double check_sinking(bool with_added_mass) {
    const problem<D> cable = wire_in_water<D>(4, 0.0, with_added_mass ? C_at : -1);
    const double w_s = submerged_weight(), c_n = rho_w * d_h * C_dn / 2,
                 m_tot = line_mass + (with_added_mass ? displaced * C_an : 0);
    const double v_T = std::sqrt(w_s / c_n), tau = m_tot * v_T / w_s;
    auto stepper = trapezoidal_stepper<D>();
    aancf::dynamic_state<double> state = at_rest_along_x(cable);
    stepper.initialize(cable, state);
    const double initial_acceleration = -state.q_ddot(1);
    const double h = 1e-3;
    double worst_v = 0;
    for (int k = 1; k <= 1000; ++k) {
        stepper.advance(cable, state, k * h - state.t);
        const double v = v_T * std::tanh(state.t / tau);
        for (std::size_t j = 0; j < cable.mesh().node_count(); ++j)
            worst_v = std::max(worst_v, std::abs(-state.q_dot(2 * D * j + 1) - v));
    }
    const double iterations = double(stepper.counters().newton_iterations) / double(stepper.counters().steps);
    INFO("[sinking] D = " << D << (with_added_mass ? ", with" : ", without") << " added mass: v_T = " << v_T
                          << " m/s, tau = " << tau << " s, max |v - v_T tanh| / v_T = " << worst_v / v_T
                          << ", initial acceleration " << initial_acceleration << " m/s^2 (w_s/m_tot " << w_s / m_tot
                          << "), Newton iterations per step " << iterations);
    // the consistent start solves M(q) q_dd = Q: w_s/m_tot to round-off
    CHECK(initial_acceleration == Approx(w_s / m_tot).epsilon(1e-12));
    CHECK(worst_v <= 1e-4 * v_T);
    CHECK(-state.q_dot(1) > 0.99 * v_T);
    return iterations;
}
}  // namespace

TEST_CASE("A horizontal cable sinking with drag and added mass follows v_T tanh(t w_s/(v_T m_tot))",
          "[loads][water][added_mass][dynamics]") {
    // m_tot v' = w_s - c_n v^2 with m_tot = rho A + rho_w A_h C_an = 10.0 kg/m (the velocity is across the cable, so
    // C_at = 0.3 does not enter): v_T = 1.38 m/s, tau = m_tot v_T/w_s = 0.24 s. The cable translates rigidly; the
    // trapezoidal rule's error is ~ (h/tau)^2/12 of v_T over 4 tau (measured 9.1e-7 v_T in the plane and in space;
    // 1.4e-6 v_T without added mass): checked to 1e-4 v_T, a margin of 100; the mass of the cable alone (tau 20 %
    // short) misses the curve by 0.10 v_T. The consistent start gives q_dd = w_s/m_tot (M(q) in the index-1 solve).
    const double with2 = check_sinking<2>(true), without2 = check_sinking<2>(false);
    const double with3 = check_sinking<3>(true), without3 = check_sinking<3>(false);
    // the iteration matrix keeps c_M M(q) and leaves out d(M(q) q_dd)/dq: in this rigid translation t does not turn,
    // and Newton (a fresh matrix each iteration) takes 1.34 iterations per step with, 1.31 without in the plane,
    // 1.39 and 1.34 in space (the motion differs: tau is 25 % longer); checked to at most half an iteration more
    INFO("[sinking] Newton iterations per step, plane: " << with2 << " with, " << without2 << " without; space: "
                                                         << with3 << " with, " << without3 << " without");
    CHECK(with2 <= without2 + 0.5);
    CHECK(with3 <= without3 + 0.5);
}

namespace {
/// A free wire thrown along its axis while it turns, in water with buoyancy, drag and added mass, for 0.5 s;
/// returns the largest |E(t) + W(t) - E(0)| and the work of the mass power, with E = T(q) + U + V_g + V_b.
struct balance_result {
    double worst = 0, dissipated = 0, mass_work = 0, iterations = 0;
};
template <int D>
balance_result run_balance(bool with_added_mass,
                           aancf::jacobian_update update = aancf::jacobian_update::every_iteration) {
    const problem<D> cable = wire_in_water<D>(8, 0.05, with_added_mass ? 0.0 : -1);
    aancf::dynamic_state<double> state = at_rest_along_x(cable);
    // velocity (1, -0.5) plus a turn of 1 rad/s about the middle: v = (1, -0.5 + (s - 2)), r_x_dot = (0, 1); in
    // space also 0.3 m/s along z
    for (std::size_t j = 0; j < cable.mesh().node_count(); ++j) {
        const double s = cable.mesh().node_at(j).s;
        state.q_dot(2 * D * j) = 1.0;
        state.q_dot(2 * D * j + 1) = -0.5 + (s - 2);
        state.q_dot(2 * D * j + D + 1) = 1.0;
        if (D == 3) state.q_dot(2 * D * j + 2) = 0.3;
    }
    auto stepper = trapezoidal_stepper<D>(update);
    stepper.initialize(cable, state);
    const auto mechanical = [&](const aancf::dynamic_state<double>& s) {
        return cable.kinetic_energy(s.q, s.q_dot) + aancf::strain_energy(cable, s.q) +
               aancf::gravity_potential(cable, s.q) + aancf::line_load_potential(cable, s.t, s.q);
    };
    const auto losses = [&](const aancf::dynamic_state<double>& s) {
        return aancf::line_load_dissipated_power(cable, s.t, s.q, s.q_dot) + aancf::damping_power(cable, s.q, s.q_dot);
    };
    const auto mass_power = [&](const aancf::dynamic_state<double>& s) {
        return aancf::line_load_mass_power(cable, s.q, s.q_dot);
    };
    const double E0 = mechanical(state), h = 2e-4;
    double last_loss = losses(state), last_mass = mass_power(state);
    balance_result result;
    for (int k = 1; k <= 2500; ++k) {
        stepper.advance(cable, state, k * h - state.t);
        const double P = losses(state), P_m = mass_power(state);
        result.dissipated += h * (last_loss + P) / 2;
        result.mass_work += h * (last_mass + P_m) / 2;
        last_loss = P, last_mass = P_m;
        result.worst = std::max(result.worst, std::abs(mechanical(state) + result.dissipated + result.mass_work - E0));
    }
    result.iterations = double(stepper.counters().newton_iterations) / double(stepper.counters().steps);
    return result;
}
}  // namespace

TEST_CASE("With added mass the energy balance closes with T = 1/2 q_dot^T M(q) q_dot and the mass power",
          "[loads][water][added_mass][energy]") {
    // A free wire thrown along its axis while it turns (so that v . t and v . t_dot are both non-zero), in still
    // water with buoyancy, drag and C_an = 1, C_at = 0, for 0.5 s (trapezoidal, h = 0.2 ms). E = T(q) + U + V_g + V_b
    // must lose the drag's dissipated energy plus the work of the mass power -1/2 q_dot^T M_dot q_dot (THEORY.md
    // section 10.6). The error is the trapezoidal rule's O(h^2) on the nonlinear drag and mass: measured 7.2e-8
    // (plane) and 7.5e-8 (space) of the dissipated energy (128 J), 8.7e-8 and 9.1e-8 without added mass; checked to
    // 1e-6 of it, a margin of 13. The mass power's work (-0.80 J) is checked to be at least 100 times that bound:
    // a balance without it, or with the cable's kinetic energy only (the added T is 6.4 J at the start), fails by
    // orders.
    for (const bool spatial : {false, true}) {
        const balance_result r = spatial ? run_balance<3>(true) : run_balance<2>(true);
        const balance_result plain = spatial ? run_balance<3>(false) : run_balance<2>(false);
        INFO("[energy] " << (spatial ? "space" : "plane") << ": dissipated " << r.dissipated << " J, mass-power work "
                         << r.mass_work << " J, max |E + W - E0| " << r.worst << " J = " << r.worst / r.dissipated
                         << " of the dissipated; without added mass " << plain.worst / plain.dissipated
                         << "; Newton iterations per step " << r.iterations << " with, " << plain.iterations
                         << " without added mass");
        CHECK(r.worst <= 1e-6 * r.dissipated);
        CHECK(std::abs(r.mass_work) >= 100 * 1e-6 * r.dissipated);
        // leaving out d(M(q) q_dd)/dq from the iteration matrix costs this turning cable nothing: 2 iterations per
        // step with and without added mass (measured); checked to at most half an iteration more
        CHECK(r.iterations <= plain.iterations + 0.5);
        // the same with the default modified Newton (a kept matrix, refreshed when the iteration is slow): measured
        // 2 per step with and without, plane and space
        const double kept = (spatial ? run_balance<3>(true, aancf::jacobian_update::when_slow)
                                     : run_balance<2>(true, aancf::jacobian_update::when_slow))
                                .iterations,
                     kept_plain = (spatial ? run_balance<3>(false, aancf::jacobian_update::when_slow)
                                           : run_balance<2>(false, aancf::jacobian_update::when_slow))
                                      .iterations;
        INFO("[energy] modified Newton: " << kept << " iterations per step with, " << kept_plain << " without");
        CHECK(kept <= kept_plain + 0.5);
    }
}

}  // namespace added_mass_test
