#pragma once
// The generic check that every line load passes (tests/loads/*.test.cpp): its stiffness and damping against
// central differences of its force, its potential's gradient against its force, its dissipated power against
// its force, its integral over an element against the element's tangent, and a dead load's exact consistent
// force against the Gauss integral of its point values.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>

#include "aancf/assembly/cable_problem.hpp"
#include "aancf/element/quadrature.hpp"
#include "aancf/loads/line_load.hpp"

namespace {
using vec2 = Eigen::Vector2d;
template <int D>
using point = aancf::cable_point<double, D>;
template <int D>
using force = aancf::line_force<double, D>;
template <int D>
using tangent = aancf::line_tangent<double, D>;

template <int D>
using element_vector = Eigen::Matrix<double, 4 * D, 1>;
template <int D>
using element_matrix = Eigen::Matrix<double, 4 * D, 4 * D>;

/// A state near a straight, slightly stretched cable along x, moving: deterministic from `seed`.
template <int D>
point<D> sample_point(std::mt19937& random, double s) {
    std::uniform_real_distribution<double> u(-1, 1);
    point<D> p;
    p.s = s;
    p.t = 0.3;
    for (int d = 0; d < D; ++d) {
        p.r(d) = 2 * u(random);
        p.r_x(d) = (d == 0 ? 1.05 : 0.0) + 0.2 * u(random);
        p.r_dot(d) = u(random);
        p.r_x_dot(d) = 0.5 * u(random);
    }
    return p;
}

/// A point at (r, r_x, r_dot) with s = 0.5, t = 0.3 and r_x_dot = 0.1 in each component: a state to check a load's
/// force at.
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

/// (position; slope) of the force at p.
template <class L, int D>
Eigen::Matrix<double, 2 * D, 1> stacked_force(const L& load, const point<D>& p) {
    force<D> f;
    load.force(p, f);
    Eigen::Matrix<double, 2 * D, 1> out;
    out << f.position, f.slope;
    return out;
}

/// Central differences of x -> F(x) (a 2 D- or 4 D-vector function) in each entry of x, step h max(1, |x_i|):
/// -dF/dx.
template <class Function, class X>
Eigen::MatrixXd minus_central_differences(Function&& F, const X& x, double h) {
    const Eigen::VectorXd F0 = F(x);
    Eigen::MatrixXd J(F0.size(), x.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) {
        const double step = h * std::max(1.0, std::abs(x(i)));
        X plus = x, minus = x;
        plus(i) += step;
        minus(i) -= step;
        J.col(i) = -(F(plus) - F(minus)) / (2 * step);
    }
    return J;
}

// The tolerance of every comparison with central differences: relative 1e-6 of the larger of the compared
// matrix's entries and 1. The step is h = 1e-6 (times max(1, |x|)), so the truncation error h^2 |F'''| / 6 is
// ~1e-13 for these smooth loads (zero for the linear ones) and the round-off eps |F| / h ~ 1e-10 |F| (|F| = O(1-10)
// here); a wrong sign, a missing term or a transposed block gives an error of O(1).
constexpr double fd_step = 1e-6, fd_tolerance = 1e-6;

template <class A, class B>
void check_close(const A& exact, const B& approximate, const char* what) {
    const double scale = std::max(1.0, Eigen::MatrixXd(exact).cwiseAbs().maxCoeff());
    const double error = (Eigen::MatrixXd(exact) - Eigen::MatrixXd(approximate)).cwiseAbs().maxCoeff();
    INFO(what << ": max error " << error << ", scale " << scale);
    CHECK(error <= fd_tolerance * scale);
}

/// The point-level checks of L at p: stiffness, damping, potential, dissipated power (and its sign unless the
/// load is not `passive`: a drag in a current can drive the cable, -f . r_dot < 0).
template <class L, int D>
void check_point(const L& load, const point<D>& p, bool passive = true) {
    using state = Eigen::Matrix<double, 2 * D, 1>;
    state x, v;
    x << p.r, p.r_x;
    v << p.r_dot, p.r_x_dot;
    const auto with_position = [&](const state& y) {
        point<D> q = p;
        q.r = y.template head<D>();
        q.r_x = y.template tail<D>();
        return Eigen::VectorXd(stacked_force(load, q));
    };
    const auto with_rate = [&](const state& y) {
        point<D> q = p;
        q.r_dot = y.template head<D>();
        q.r_x_dot = y.template tail<D>();
        return Eigen::VectorXd(stacked_force(load, q));
    };
    tangent<D> K = tangent<D>::Zero(), Dm = tangent<D>::Zero();
    if constexpr (aancf::line_load_has_stiffness_v<L, double, D>) load.stiffness(p, K);
    if constexpr (aancf::line_load_has_damping_v<L, double, D>) load.damping(p, Dm);
    // absent parts must be zero: the derivative of the force is then zero too
    check_close(K, minus_central_differences(with_position, x, fd_step), "stiffness");
    check_close(Dm, minus_central_differences(with_rate, v, fd_step), "damping");
    if constexpr (aancf::line_load_has_potential_v<L, double, D>) {
        const auto V = [&](const state& y) {
            point<D> q = p;
            q.r = y.template head<D>();
            q.r_x = y.template tail<D>();
            return Eigen::VectorXd::Constant(1, load.potential(q));
        };
        // f = -dV/d(r, r_x): the differences of V are -f^T
        check_close(stacked_force(load, p).transpose(), minus_central_differences(V, x, fd_step), "potential gradient");
    }
    if constexpr (aancf::line_load_has_dissipation_v<L, double, D>) {
        // the power the load takes out is -f . (r_dot, r_x_dot)
        const double power = load.dissipated_power(p);
        if (passive) CHECK(power >= 0);
        CHECK(power == Approx(-stacked_force(load, p).dot(v)).epsilon(1e-12));
    }
}

/// The element-level checks of L on an element of length 0.7 starting at s0, at `samples` random states
/// (`passive` as for check_point).
template <class L, int D>
void check_line_load(const L& load, double s0 = 0.4, int samples = 5, bool passive = true) {
    aancf::check_line_load<L, double, D>();
    std::mt19937 random(20261223);
    for (int k = 0; k < samples; ++k) check_point(load, sample_point<D>(random, s0 + 0.1 * k), passive);

    const double length = 0.7;
    const auto rule = aancf::gauss_legendre_unit<double>(aancf::line_load_quadrature_points(load));
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < samples; ++k) {
        element_vector<D> e, e_dot;
        for (int n = 0; n < 2; ++n)
            for (int d = 0; d < D; ++d) {
                e(2 * D * n + d) = (d == 0 ? s0 + n * length : 0.0) + 0.1 * u(random);
                e(2 * D * n + D + d) = (d == 0 ? 1.02 : 0.0) + 0.1 * u(random);
                e_dot(2 * D * n + d) = u(random);
                e_dot(2 * D * n + D + d) = 0.3 * u(random);
            }
        const double t = 0.3;
        const auto Q = [&](const element_vector<D>& x, const element_vector<D>& x_dot) {
            element_vector<D> out = element_vector<D>::Zero();
            aancf::line_load_element_terms<double, D> terms;
            terms.force = &out;
            aancf::integrate_line_load(load, rule, s0, length, t, x, x_dot, terms);
            return out;
        };
        const auto A = [&](double c_K, double c_D) {
            element_matrix<D> out = element_matrix<D>::Zero();
            aancf::line_load_element_terms<double, D> terms;
            terms.tangent = &out;
            terms.c_K = c_K;
            terms.c_D = c_D;
            aancf::integrate_line_load(load, rule, s0, length, t, e, e_dot, terms);
            return out;
        };
        check_close(A(1, 0),
                    minus_central_differences([&](const element_vector<D>& x) { return Eigen::VectorXd(Q(x, e_dot)); },
                                              e, fd_step),
                    "element stiffness");
        check_close(A(0, 1),
                    minus_central_differences([&](const element_vector<D>& x) { return Eigen::VectorXd(Q(e, x)); },
                                              e_dot, fd_step),
                    "element damping");
        if constexpr (aancf::line_load_has_potential_v<L, double, D>) {
            const auto V = [&](const element_vector<D>& x) {
                double sum = 0;
                aancf::line_load_element_terms<double, D> terms;
                terms.potential = &sum;
                aancf::integrate_line_load(load, rule, s0, length, t, x, e_dot, terms);
                return Eigen::VectorXd::Constant(1, sum);
            };
            check_close(Q(e, e_dot).transpose(), minus_central_differences(V, e, fd_step),
                        "element potential gradient");
        }
        using element = aancf::ancf_cable_element<double, aancf::green_lagrange_strain, aancf::geometric_curvature, D>;
        if constexpr (aancf::line_load_has_reference_force_v<L, element>) {
            // the exact consistent force (once per mesh), times its time factor, is the Gauss integral of the
            // point values (both exact for these dead loads: to round-off, relative 1e-14)
            const element cable_element(length, aancf::cable_properties<double>::resultants(1e6, 1.0, 2.5), {});
            element_vector<D> reference = element_vector<D>::Zero();
            load.add_reference_force(cable_element, s0, length, reference);
            double factor = 1;
            if constexpr (aancf::line_load_has_time_factor_v<L, double>) factor = load.time_factor(t);
            const element_vector<D> integrated = Q(e, e_dot);
            INFO("reference " << (factor * reference).transpose() << "\nintegrated " << integrated.transpose());
            CHECK((factor * reference - integrated).cwiseAbs().maxCoeff() <= 1e-14 * integrated.cwiseAbs().maxCoeff());
        }
    }
}
}  // namespace
