// Tests of the adaptivity policies on constructed shapes (no integration): the estimators against the exact
// curvature error of the interpolated shape (THEORY.md section 6; docs/ADAPTIVITY.md), their convergence
// under uniform refinement, the markers, the shared rules (dwell, hysteresis, the merge candidate), and a
// user-defined estimator and merge rule plugged into the driver.
//
// A shape is a curve r(s) given with its exact slope, second derivative and curvature; the nodal vector
// interpolates it (q = [r(s_j); r'(s_j)]), so the element's field is the cubic Hermite interpolant and the
// exact error of element e is E_e^2 = EI Int_e (kappa_h - kappa)^2 ds (energy) or Int_e |r_h - r|^2 ds / L
// (displacement, squared RMS share), computed with a 24-point Gauss rule per element (far below the
// tolerances: the integrands are smooth on each element).
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <vector>

#include "aancf/adaptivity/adaptive_driver.hpp"
#include "aancf/adaptivity/any_policy.hpp"
#include "aancf/adaptivity/bending_angle_estimator.hpp"
#include "aancf/adaptivity/curvature_jump_estimator.hpp"
#include "aancf/adaptivity/look_ahead.hpp"
#include "aancf/adaptivity/markers.hpp"
#include "aancf/adaptivity/recovery_estimator.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/element/quadrature.hpp"

// (a namespace of its own: test_estimators compiles its files as one unit, CMake UNITY_BUILD)
namespace estimators_test {

namespace {

using problem_type = aancf::cable_problem<>;
using vec = Eigen::VectorXd;
using v2 = Eigen::Vector2d;
using context = aancf::adaptation_context<problem_type>;

aancf::cable_properties<double> steel() { return aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1); }

/// A plane curve with its derivatives in the material coordinate s.
struct shape {
    std::function<v2(double)> r, r_s, r_ss;
    double curvature(double s) const {  // geometric curvature, as the default element
        const v2 a = r_s(s), b = r_ss(s);
        return (a(0) * b(1) - a(1) * b(0)) / std::pow(a.norm(), 3);
    }
};

/// A circular arc of radius R from the origin along +x (|r_s| = 1, kappa = 1/R).
shape arc(double R) {
    return {[R](double s) { return v2(R * std::sin(s / R), R * (1 - std::cos(s / R))); },
            [R](double s) { return v2(std::cos(s / R), std::sin(s / R)); },
            [R](double s) { return v2(-std::sin(s / R) / R, std::cos(s / R) / R); }};
}

/// A cubic curve r = (s, c s^3): the Hermite interpolant reproduces it exactly.
shape cubic(double c) {
    return {[c](double s) { return v2(s, c * s * s * s); }, [c](double s) { return v2(1, 3 * c * s * s); },
            [c](double s) { return v2(0, 6 * c * s); }};
}

/// A graph r = (s, w(s)) with w a sum of a Gaussian bump a exp(-((s - s0)/w)^2) (a localised feature).
shape bump(double a, double s0, double width) {
    auto w = [=](double s, int d) {
        const double x = (s - s0) / width, g = a * std::exp(-x * x);
        if (d == 0) return g;
        if (d == 1) return g * (-2 * x) / width;
        return g * (4 * x * x - 2) / (width * width);
    };
    return {[w](double s) { return v2(s, w(s, 0)); }, [w](double s) { return v2(1, w(s, 1)); },
            [w](double s) { return v2(0, w(s, 2)); }};
}

/// The small deflection of a cantilever of length L under a uniform load (clamped at s = 0, free at L):
/// w = q s^2 (6 L^2 - 4 L s + s^2) / (24 EI), scaled to a tip deflection `tip`.
shape cantilever(double L, double tip) {
    const double k = tip / (3 * L * L * L * L);  // w(L) = k 3 L^4
    return {[=](double s) { return v2(s, k * s * s * (6 * L * L - 4 * L * s + s * s)); },
            [=](double s) { return v2(1, k * (12 * L * L * s - 12 * L * s * s + 4 * s * s * s)); },
            [=](double s) { return v2(0, k * (12 * L * L - 24 * L * s + 12 * s * s)); }};
}

/// q = [r(s_j); r'(s_j)] at every node (planar or spatial problem and shape).
template <class Problem, class Shape>
vec interpolate_shape(const Problem& problem, const Shape& f) {
    constexpr int dim = Problem::dim, node = Problem::node_dofs;
    vec q(problem.dofs());
    for (std::size_t j = 0; j < problem.mesh().node_count(); ++j) {
        q.segment<dim>(node * j) = f.r(problem.mesh().node_at(j).s);
        q.segment<dim>(node * j + dim) = f.r_s(problem.mesh().node_at(j).s);
    }
    return q;
}

/// The exact error of every element of the interpolant (energy: EI Int (kappa_h - kappa)^2, displacement:
/// Int |r_h - r|^2 / L), square-rooted; in space (kappa_h - kappa)^2 is |kappa_h - kappa|^2.
template <class Problem, class Shape>
std::vector<double> exact_errors(const Problem& problem, const vec& q, const Shape& f, aancf::estimate_norm norm) {
    constexpr int node = Problem::node_dofs;
    const auto rule = aancf::gauss_legendre_unit<double>(24);
    std::vector<double> out;
    for (std::size_t i = 0; i < problem.mesh().element_count(); ++i) {
        const auto& element = problem.element(i);
        const double L = element.length(), s0 = problem.mesh().element_start(i);
        const Eigen::Matrix<double, 2 * node, 1> e = q.segment<2 * node>(node * i);
        double sum = 0;
        for (std::size_t g = 0; g < rule.size(); ++g) {
            const double x = rule.points[g] * L;
            const double d2 = norm == aancf::estimate_norm::energy
                                  ? aancf::squared(element.curvature(e, x) - f.curvature(s0 + x))
                                  : (element.position(e, x) - f.r(s0 + x)).squaredNorm();
            sum += rule.weights[g] * L * d2;
        }
        out.push_back(norm == aancf::estimate_norm::energy ? std::sqrt(steel().bending_stiffness() * sum)
                                                           : std::sqrt(sum / problem.mesh().length()));
    }
    return out;
}

template <class Estimator, class Problem>
std::vector<double> indicators(Estimator& estimator, const Problem& problem, const vec& q) {
    const vec zero = vec::Zero(q.size());
    const aancf::adaptation_context<Problem> ctx{0.0, 0.0, 1, problem, q, zero, zero};
    std::vector<double> eta;
    estimator.indicators(ctx, eta);
    return eta;
}

double global(const std::vector<double>& eta) {
    return std::sqrt(std::inner_product(eta.begin(), eta.end(), eta.begin(), 0.0));
}

/// Spearman's rank correlation of two lists (no ties in the data used here).
double rank_correlation(const std::vector<double>& a, const std::vector<double>& b) {
    const auto ranks = [](const std::vector<double>& v) {
        std::vector<std::size_t> order(v.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return v[x] < v[y]; });
        std::vector<double> r(v.size());
        for (std::size_t k = 0; k < order.size(); ++k) r[order[k]] = double(k);
        return r;
    };
    const auto ra = ranks(a), rb = ranks(b);
    double d2 = 0;
    for (std::size_t k = 0; k < a.size(); ++k) d2 += (ra[k] - rb[k]) * (ra[k] - rb[k]);
    const double n = double(a.size());
    return 1 - 6 * d2 / (n * (n * n - 1));
}

/// A problem on `mesh` clamped at both ends along the shape's end tangents (a clamp has no curvature
/// defect, so only interior errors count), or clamped at s = 0 only (the cantilever).
template <class Problem = problem_type, class Shape>
Problem clamped(aancf::line_mesh<double> mesh, const Shape& f, bool both_ends = true) {
    constexpr int dim = Problem::dim;
    Problem p(std::move(mesh), steel());
    const double L = p.mesh().length();
    p.add_constraint(aancf::clamped_node<double, dim>(p.mesh().node_at(0).id, f.r(0), f.r_s(0)));
    if (both_ends)
        p.add_constraint(
            aancf::clamped_node<double, dim>(p.mesh().node_at(p.mesh().node_count() - 1).id, f.r(L), f.r_s(L)));
    return p;
}

std::size_t argmax(const std::vector<double>& v) {
    return static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
}

}  // namespace

TEST_CASE("estimators: a cubic is interpolated exactly: the jump estimator says so, the recovery nearly",
          "[adaptivity][estimator]") {
    const shape f = cubic(0.05);
    const problem_type p = clamped(aancf::line_mesh<double>(std::vector<double>{0, 0.3, 0.7, 1.2, 1.5, 2.0}), f);
    const vec q = interpolate_shape(p, f);
    // the exact error is zero (a cubic in s is a cubic); the interpolant's curvature is the exact one, up
    // to the round-off of r_xx from O(1) nodal values (6/L^2 ulp ~ 1e-14 1/m) against kappa ~ 0.6 1/m
    for (double e : exact_errors(p, q, f, aancf::estimate_norm::energy)) CHECK(e <= 1e-12);
    aancf::curvature_jump_estimator jump;
    const double scale = std::sqrt(steel().bending_stiffness() * 2.0) * 0.6;  // (EI Int kappa^2)^(1/2) scale
    for (double e : indicators(jump, p, q)) CHECK(e <= 1e-12 * scale);
    // the recovery fits a quadratic to kappa(s) = 6cs / (1 + 9c^2 s^4)^(3/2), which is not one: what it
    // reports is that fit's error, O(c^3), far below the curvature itself
    aancf::recovery_estimator recovery;
    CHECK(global(indicators(recovery, p, q)) <= 1e-2 * scale);
}

TEST_CASE("estimators: on a graded mesh over a circular arc they rank the elements as the exact error does",
          "[adaptivity][estimator]") {
    // the arc's error is the same function of h everywhere (kappa constant), E_e ~ h_e^(5/2): the ranking
    // is that of the lengths, and each estimator must give it exactly
    const shape f = arc(1.0);
    const problem_type p = clamped(aancf::line_mesh<double>::graded(2.0, 8, 1.3), f);
    const vec q = interpolate_shape(p, f);
    for (auto norm : {aancf::estimate_norm::energy, aancf::estimate_norm::displacement}) {
        const auto exact = exact_errors(p, q, f, norm);
        REQUIRE(std::is_sorted(exact.begin(), exact.end()));  // growing with the element length
        aancf::curvature_jump_estimator jump(norm);
        aancf::recovery_estimator recovery(norm);
        CHECK(rank_correlation(indicators(jump, p, q), exact) == 1.0);
        CHECK(rank_correlation(indicators(recovery, p, q), exact) == 1.0);
    }
    // On the arc the tangent turns through a finite angle in every element, so kappa_h is not linear along it
    // and its quadratic part is the error: the recovery estimate must see it (an estimate that integrated
    // the line through the two Gauss-point values gave 1e-10 of the true error here). On a uniform mesh of
    // 96 elements the ratio to the exact error is 1 to within the 5 % of the convergence test.
    for (auto norm : {aancf::estimate_norm::energy, aancf::estimate_norm::displacement}) {
        const problem_type uniform = clamped(aancf::line_mesh<double>(2.0, 96), f);
        const vec qu = interpolate_shape(uniform, f);
        aancf::recovery_estimator recovery(norm);
        INFO("norm " << aancf::to_string(norm));
        CHECK(global(indicators(recovery, uniform, qu)) / global(exact_errors(uniform, qu, f, norm)) ==
              Approx(1.0).margin(0.05));
    }
    aancf::bending_angle_estimator angle;  // phi_e = h_e / R exactly: the same order
    const auto phi = indicators(angle, p, q);
    for (std::size_t i = 0; i < phi.size(); ++i) CHECK(phi[i] == Approx(p.mesh().element_length(i)).epsilon(1e-12));
}

TEST_CASE("estimators: a localised bump is found where the exact error is", "[adaptivity][estimator]") {
    // a Gaussian bump (amplitude 0.05 m, width 0.15 m) at s = 1.3 on a uniform mesh of 20 elements: the
    // exact error is concentrated in a few elements around the bump
    const shape f = bump(0.05, 1.3, 0.15);
    const problem_type p = clamped(aancf::line_mesh<double>(3.0, 20), f);
    const vec q = interpolate_shape(p, f);
    for (auto norm : {aancf::estimate_norm::energy, aancf::estimate_norm::displacement}) {
        const auto exact = exact_errors(p, q, f, norm);
        aancf::curvature_jump_estimator jump(norm);
        aancf::recovery_estimator recovery(norm);
        const auto eta_jump = indicators(jump, p, q), eta_recovery = indicators(recovery, p, q);
        // the worst element, or its neighbour (the two can be close on a symmetric bump)
        CHECK(std::abs(double(argmax(eta_recovery)) - double(argmax(exact))) <= 1);
        CHECK(std::abs(double(argmax(eta_jump)) - double(argmax(exact))) <= 1);
        // measured rank correlations: recovery 0.99, jump 0.93 (energy); away from the bump both the error
        // and the indicators are at the 1e-6 level and their order there is noise-like, hence the margin
        CHECK(rank_correlation(eta_recovery, exact) >= 0.9);
        CHECK(rank_correlation(eta_jump, exact) >= 0.8);
    }
}

TEST_CASE("estimators: convergence under uniform refinement at the theoretical rates", "[adaptivity][estimator]") {
    // the bump on 24, 48, 96, 192 elements: the exact error and the recovery estimate fall as h^2 (energy)
    // and h^4 (displacement), the jump estimate one order faster (on a uniform mesh the leading-order
    // curvature errors at both ends of an element are equal, so the jump is O(h^3 f^(5)), THEORY.md section 6.1)
    const shape f = bump(0.05, 1.3, 0.3);
    for (auto norm : {aancf::estimate_norm::energy, aancf::estimate_norm::displacement}) {
        const double p_exact = norm == aancf::estimate_norm::energy ? 2 : 4;
        std::vector<double> exact, recovery, jump;
        for (int n : {24, 48, 96, 192}) {
            const problem_type p = clamped(aancf::line_mesh<double>(3.0, n), f);
            const vec q = interpolate_shape(p, f);
            exact.push_back(global(exact_errors(p, q, f, norm)));
            aancf::recovery_estimator r(norm);
            aancf::curvature_jump_estimator j(norm);
            recovery.push_back(global(indicators(r, p, q)));
            jump.push_back(global(indicators(j, p, q)));
        }
        const auto order = [](const std::vector<double>& v) { return std::log2(v[2] / v[3]); };
        INFO("norm " << aancf::to_string(norm) << ": exact " << order(exact) << ", recovery " << order(recovery)
                     << ", jump " << order(jump));
        // observed orders over the last doubling; the margin 0.15 covers the pre-asymptotic part
        CHECK(order(exact) == Approx(p_exact).margin(0.15));
        CHECK(order(recovery) == Approx(p_exact).margin(0.15));
        CHECK(order(jump) == Approx(p_exact + 1).margin(0.15));
        // the recovery estimate is asymptotically exact: its ratio to the true error tends to 1
        CHECK(recovery.back() / exact.back() == Approx(1.0).margin(0.05));
    }
}

TEST_CASE("estimators: a cantilever's free end carries its curvature defect, a clamp none", "[adaptivity][estimator]") {
    // the uniform-load cantilever is a quartic: w'''' is constant, so on a uniform mesh every interior jump
    // vanishes to leading order and the jump estimator sees only the free end, where the interpolant's
    // curvature is -w'''' h^2/12 instead of 0; the exact error is the same in every element
    const shape f = cantilever(2.0, 0.01);
    const problem_type p = clamped(aancf::line_mesh<double>(2.0, 8), f, false);
    const vec q = interpolate_shape(p, f);
    aancf::curvature_jump_estimator jump;
    const auto eta = indicators(jump, p, q);
    const double w4 = 24 * 0.01 / (3 * 16.0);  // w'''' = 24 k, k = tip / (3 L^4)
    const double h = 0.25;
    // interior jumps: O(h^3 w^(5)) = 0 for a quartic, round-off of ~1e-15 against |jump| ~ 1e-3
    for (std::size_t j = 1; j < 8; ++j) CHECK(std::abs(jump.jumps()[j]) <= 1e-12);
    CHECK(std::abs(jump.jumps()[0]) <= 1e-12);  // the clamp mirrors the first interior jump
    // the free end's defect; the relative 1e-3 covers the geometric terms w'^2 ~ (4 tip / L)^2 = 4e-4 that the
    // beam formula neglects
    CHECK(jump.jumps()[8] == Approx(-w4 * h * h / 12).epsilon(1e-3));
    CHECK(argmax(eta) == 7);
    // the recovery estimator sees the uniform error everywhere: all elements within 25 % of each other away
    // from the two ends, whose patches are one-sided
    aancf::recovery_estimator recovery;
    const auto eta_r = indicators(recovery, p, q);
    const auto exact = exact_errors(p, q, f, aancf::estimate_norm::energy);
    for (std::size_t i = 1; i + 1 < 8; ++i) CHECK(eta_r[i] == Approx(exact[i]).epsilon(0.25));
}

TEST_CASE("estimators: the merged indicator bounds the merged element's error", "[adaptivity][estimator]") {
    // on a bump that 24 elements barely resolve and on one they resolve well (48): the recovery estimate of
    // the merged pair combines the change the merge makes with the pair's present error,
    // (change^2 + eta_i^2 + eta_i+1^2)^(1/2), and is compared with the exact error of the merged element
    // (the cubic through the outer nodes, as apply_marks leaves it). Measured: 0.9 .. 1.95 times it (the
    // largest where the merged cubic happens to fit better than the pair did); the bounds 0.8 and 2.5 fail
    // for a prediction from the parts alone (0.4 x at the under-resolved bump) or from the h^(5/2) scaling
    // law (3 x).
    for (int n : {24, 48}) {
        for (auto norm : {aancf::estimate_norm::energy, aancf::estimate_norm::displacement}) {
            const shape f = bump(0.05, 1.3, 0.15);
            const problem_type p = clamped(aancf::line_mesh<double>(3.0, n), f);
            const vec q = interpolate_shape(p, f), zero = vec::Zero(q.size());
            const context ctx{0.0, 0.0, 1, p, q, zero, zero};
            aancf::recovery_estimator recovery(norm);
            std::vector<double> eta;
            recovery.indicators(ctx, eta);
            const auto exact = exact_errors(p, q, f, norm);
            // the pairs at the bump (far from it both errors are at round-off, 1e-12 of the bump's)
            for (std::size_t pair : {argmax(exact) - 1, argmax(exact), argmax(exact) + 1}) {
                const double merged = recovery.merged_indicator(ctx, pair, eta);
                problem_type coarse = p;
                vec qc = q, vc = zero, ac = zero;
                aancf::adaptation_marks marks;
                marks.merge = {pair};
                aancf::apply_marks(coarse, qc, vc, ac, marks);
                const double exact_merged = exact_errors(coarse, qc, f, norm)[pair];
                INFO(n << " elements, " << aancf::to_string(norm) << " norm, pair " << pair << ": estimate " << merged
                       << ", exact " << exact_merged);
                CHECK(merged >= 0.8 * exact_merged);
                CHECK(merged <= 2.5 * exact_merged);
            }
        }
    }
}

TEST_CASE("estimators: the recovery's kept fit weights and unpredicted merges change no indicator or mark",
          "[adaptivity][estimator]") {
    // A recovery estimator that planned its fits on a mesh and then sees the mesh after a divide and a merge keeps
    // the weights of the patches that did not move: its indicators equal a fresh estimator's to the bit. Its merged
    // indicator is at least the larger of its pair's (6.2d), also under look_ahead, which is what lets the driver
    // leave out the pairs that the tolerance marker's merge ceiling excludes: the marks equal those of a driver
    // whose marker does not declare the ceiling (all pairs predicted), on a mesh where both divide and merge.
    const shape f = bump(0.05, 1.3, 0.15);
    problem_type p = clamped(aancf::line_mesh<double>(3.0, 24), f);
    vec q = interpolate_shape(p, f), v = 0.3 * interpolate_shape(p, arc(2.0)), a = vec::Zero(q.size());
    for (auto norm : {aancf::estimate_norm::energy, aancf::estimate_norm::slope, aancf::estimate_norm::displacement}) {
        CAPTURE(aancf::to_string(norm));
        problem_type changed = p;
        vec qc = q, vc = v, ac = a;
        aancf::recovery_estimator kept(norm);
        std::vector<double> eta, fresh_eta;
        kept.indicators(context{0.0, 0.0, 1, changed, qc, vc, ac}, eta);
        aancf::adaptation_marks marks;
        marks.divide = {10};
        marks.merge = {2};
        aancf::apply_marks(changed, qc, vc, ac, marks);
        qc = interpolate_shape(changed, f);
        const context after{0.0, 0.0, 1, changed, qc, vc, ac};
        kept.indicators(after, eta);
        aancf::recovery_estimator(norm).indicators(after, fresh_eta);
        CHECK(eta == fresh_eta);
        for (std::size_t i = 0; i + 1 < eta.size(); ++i)
            CHECK(kept.merged_indicator(after, i, eta) >= std::max(eta[i], eta[i + 1]));
    }
    // the driver: look_ahead over a moving state, the preset's slope norm and a tolerance at which the bump's
    // elements divide and the flat ends merge
    struct no_ceiling {  // the tolerance marker without its merge_ceiling
        aancf::tolerance_marker marker;
        aancf::mark_proposal propose(const context& ctx, const aancf::indicator_set& eta) const {
            return marker.propose(ctx, eta);
        }
    };
    CHECK(std::isinf(aancf::merge_ceiling_of(no_ceiling{aancf::tolerance_marker(1.0)}, 4)));
    CHECK(aancf::merged_at_least_pair_of(aancf::look_ahead<aancf::recovery_estimator>()));
    CHECK_FALSE(aancf::merged_at_least_pair_of(aancf::curvature_jump_estimator()));
    // type-erased, as the programs run them: what the wrapped policies declare
    CHECK(aancf::any_estimator<problem_type>(aancf::look_ahead<aancf::recovery_estimator>()).merged_at_least_pair());
    CHECK_FALSE(aancf::any_estimator<problem_type>(aancf::curvature_jump_estimator()).merged_at_least_pair());
    CHECK(aancf::any_marker<problem_type>(aancf::tolerance_marker(1.0, 4)).merge_ceiling(4) == 1.0 / 2 / 4);
    CHECK(std::isinf(aancf::any_marker<problem_type>(no_ceiling{aancf::tolerance_marker(1.0)}).merge_ceiling(4)));
    const double tolerance = 2e-3;  // rad
    const auto estimator = [] {
        return aancf::look_ahead<aancf::recovery_estimator>(aancf::recovery_estimator(aancf::estimate_norm::slope),
                                                            0.05);
    };
    auto skipping = aancf::adaptive_driver(estimator(), aancf::tolerance_marker(tolerance, 6), aancf::plain_merge{});
    auto predicting =
        aancf::adaptive_driver(estimator(), no_ceiling{aancf::tolerance_marker(tolerance, 6)}, aancf::plain_merge{});
    auto erased = aancf::adaptive_driver(aancf::any_estimator<problem_type>(estimator()),  // as the programs run it
                                         aancf::any_marker<problem_type>(aancf::tolerance_marker(tolerance, 6)),
                                         aancf::any_merge_rule{});
    auto look = estimator();  // another copy, checked alike: its indicators are the drivers'
    std::size_t skipped = 0, merges = 0, divides = 0;
    for (int check = 0; check < 3; ++check) {  // the look-ahead predicts from the second check on
        const double t = 0.01 * check;
        const vec qt = q + t * v;
        const context ctx{t, 0.01, std::size_t(check + 1), p, qt, v, a};
        const auto with_skip = skipping.mark(ctx), without = predicting.mark(ctx), erased_marks = erased.mark(ctx);
        CHECK(with_skip.divide == without.divide);
        CHECK(with_skip.merge == without.merge);
        CHECK(erased_marks.divide == without.divide);
        CHECK(erased_marks.merge == without.merge);
        merges += without.merge.size();
        divides += without.divide.size();
        std::vector<double> eta;
        look.indicators(ctx, eta);
        const double ceiling = aancf::tolerance_marker(tolerance, 6).merge_ceiling(eta.size());
        for (std::size_t i = 0; i + 1 < eta.size(); ++i) skipped += std::max(eta[i], eta[i + 1]) >= ceiling;
    }
    INFO(divides << " divides, " << merges << " merges, " << skipped << " pairs not predicted");
    CHECK(divides > 0);
    CHECK(merges > 0);
    CHECK(skipped > 0);
}

TEST_CASE("estimators: the split point leans where the error density grows", "[adaptivity][estimator]") {
    // w = a exp(+-s/l): the fourth derivative, and with it the interpolation error, grows (or falls) by
    // e^(h/l) = e^(1/2) across each 0.5 m element (slowly enough for the patch's quadratic to follow the
    // curvature), so the point that splits the estimated error evenly lies right (or left) of the centre
    for (double sign : {1.0, -1.0}) {
        const double a = 1e-3, l = 1.0;
        const shape f{[=](double s) { return v2(s, a * std::exp(sign * s / l)); },
                      [=](double s) { return v2(1, sign * a / l * std::exp(sign * s / l)); },
                      [=](double s) { return v2(0, a / (l * l) * std::exp(sign * s / l)); }};
        const problem_type p = clamped(aancf::line_mesh<double>(3.0, 6), f);
        const vec q = interpolate_shape(p, f), zero = vec::Zero(q.size());
        const context ctx{0.0, 0.0, 1, p, q, zero, zero};
        aancf::recovery_estimator recovery;
        aancf::curvature_jump_estimator jump;
        std::vector<double> eta;
        recovery.indicators(ctx, eta);
        jump.indicators(ctx, eta);
        for (std::size_t i : {2u, 3u}) {  // interior elements (whole patches)
            INFO("sign " << sign << ", element " << i);
            INFO("recovery " << recovery.split_fraction(ctx, i) << ", jump " << jump.split_fraction(ctx, i));
            CHECK((recovery.split_fraction(ctx, i) - 0.5) * sign > 0.02);
            CHECK((jump.split_fraction(ctx, i) - 0.5) * sign > 0.02);
        }
    }
}

namespace {
// An estimator that records the coordinates it is shown (both copies inside look_ahead share the record).
struct recording_state {
    std::shared_ptr<std::vector<vec>> seen = std::make_shared<std::vector<vec>>();
    template <class Problem>
    void indicators(const aancf::adaptation_context<Problem>& ctx, std::vector<double>& eta) {
        seen->push_back(ctx.q);
        eta.assign(ctx.element_count(), 0.0);
    }
};
}  // namespace

TEST_CASE("look_ahead: the prediction from the rates averaged since the last check, carried across a divide",
          "[adaptivity][estimator][look_ahead]") {
    // A field moving uniformly, q(t) = q0 + t w (w a smooth nodal field), with q_dot = w and a q_dd of
    // noise: the averaged velocity is w exactly and the averaged acceleration zero, so the predicted state is
    // q + tau w whatever the instantaneous q_dd says; across a divide (the last check's field evaluated at
    // the new nodes, exact for a cubic) the same holds on the new mesh. At rest (q_dot = 0) the prediction
    // is q + tau^2/2 q_dd. Round-off: O(1) coordinates differenced over a 0.01 s interval, 1e-12.
    const shape f = bump(0.05, 1.3, 0.3), g = arc(2.0);
    problem_type p(aancf::line_mesh<double>(3.0, 6), steel());
    const double tau = 0.05, dt = 0.01;
    recording_state record;
    aancf::look_ahead<recording_state> estimator(record, tau);
    std::vector<double> eta;
    const auto field = [](const problem_type& problem, const shape& s) { return interpolate_shape(problem, s); };

    // at rest
    vec q = field(p, f), w = field(p, g), noise = vec::Random(q.size()) * 1e3, zero = vec::Zero(q.size());
    estimator.indicators(context{0.0, 0.0, 1, p, q, zero, noise}, eta);
    REQUIRE(record.seen->size() == 2);  // the present state and the prediction
    CHECK(((*record.seen)[1] - (q + tau * tau / 2 * noise)).norm() <= 1e-12 * q.norm());

    // moving: the first check after rest has the average of [0, dt]
    vec q1 = q + dt * w;
    estimator.indicators(context{dt, dt, 2, p, q1, w, noise}, eta);
    REQUIRE(record.seen->size() == 4);
    // the average acceleration over [0, dt] is (w - 0) / dt: the start was at rest
    CHECK(((*record.seen)[3] - (q1 + tau * w + tau * tau / 2 * (w / dt))).norm() <= 1e-9 * q1.norm());
    vec q2 = q + 2 * dt * w;
    estimator.indicators(context{2 * dt, dt, 3, p, q2, w, noise}, eta);
    CHECK(((*record.seen)[5] - (q2 + tau * w)).norm() <= 1e-12 * q2.norm());

    // a divide, then the next check: the last check's field is carried to the new mesh
    vec v = w, a = noise;
    aancf::adaptation_marks marks;
    marks.divide = {2};
    marks.divide_at = {0.3};
    aancf::apply_marks(p, q2, v, a, marks);
    const vec q3 = q2 + dt * v;  // v is w on the new mesh (the divide is exact)
    estimator.indicators(context{3 * dt, dt, 4, p, q3, v, a}, eta);
    REQUIRE(record.seen->size() == 8);
    CHECK(((*record.seen)[7] - (q3 + tau * v)).norm() <= 1e-11 * q3.norm());
}

TEST_CASE("estimators give back their norm and look-ahead time, any_estimator what it wraps",
          "[adaptivity][estimator]") {
    // the documented defaults (the energy norm, tau = 0) and given values
    CHECK(aancf::recovery_estimator().norm() == aancf::estimate_norm::energy);
    CHECK(aancf::curvature_jump_estimator().norm() == aancf::estimate_norm::energy);
    CHECK(aancf::recovery_estimator(aancf::estimate_norm::slope).norm() == aancf::estimate_norm::slope);
    CHECK(aancf::look_ahead<aancf::recovery_estimator>().tau() == 0);
    const auto ahead = aancf::look_ahead(aancf::curvature_jump_estimator(aancf::estimate_norm::displacement), 0.02);
    CHECK(ahead.tau() == 0.02);
    CHECK(ahead.estimator().norm() == aancf::estimate_norm::displacement);
    // a program holds its estimator type-erased; target<E>() is the wrapped one only if it is an E
    const aancf::any_estimator<problem_type> any = ahead;
    const auto* wrapped = any.target<aancf::look_ahead<aancf::curvature_jump_estimator>>();
    REQUIRE(wrapped != nullptr);
    CHECK(wrapped->tau() == 0.02);
    CHECK(wrapped->estimator().norm() == aancf::estimate_norm::displacement);
    CHECK(any.target<aancf::curvature_jump_estimator>() == nullptr);
    CHECK(any.target<aancf::look_ahead<aancf::recovery_estimator>>() == nullptr);
}

// --- The curvature estimators on the spatial cable (THEORY.md section 7): kappa the curvature vector ---------

namespace {

using spatial_problem = aancf::cable_problem<aancf::spatial_cable_element<>>;
using v3 = Eigen::Vector3d;
using m3 = Eigen::Matrix3d;

/// A space curve with its derivatives in the material coordinate s.
struct space_shape {
    std::function<v3(double)> r, r_s, r_ss;
    v3 curvature(double s) const {  // the geometric curvature vector, as the default element
        const v3 a = r_s(s), b = r_ss(s);
        return a.cross(b) / std::pow(a.norm(), 3);
    }
};

/// The plane curve f moved into space: R (f, 0) + offset (R = I: in the x-y plane, where kappa = kappa e_z).
space_shape lifted(const shape& f, const m3& R = m3::Identity(), const v3& offset = v3::Zero()) {
    const auto up = [](const v2& v) { return v3(v(0), v(1), 0); };
    return {[=](double s) { return v3(R * up(f.r(s)) + offset); }, [=](double s) { return v3(R * up(f.r_s(s))); },
            [=](double s) { return v3(R * up(f.r_ss(s))); }};
}

/// The space curve g rotated and moved: R g + offset.
space_shape rotated(const space_shape& g, const m3& R, const v3& offset) {
    return {[=](double s) { return v3(R * g.r(s) + offset); }, [=](double s) { return v3(R * g.r_s(s)); },
            [=](double s) { return v3(R * g.r_ss(s)); }};
}

/// A circular helix of radius R and pitch 2 pi b about z, by arc length (|r_s| = 1, |kappa| = R / (R^2 + b^2),
/// torsion b / (R^2 + b^2)), plus a Gaussian bump a exp(-((s - s0)/w)^2) d along a fixed unit direction d
/// (a = 0: none) -- a genuinely spatial curve with, for a > 0, a localised out-of-plane bend.
space_shape helix(double R, double b, double a = 0, double s0 = 0, double width = 1, v3 d = v3::UnitX()) {
    const double c = std::sqrt(R * R + b * b);
    d.normalize();
    auto bump = [=](double s, int k) {
        const double x = (s - s0) / width, g = a * std::exp(-x * x);
        if (k == 0) return g;
        if (k == 1) return g * (-2 * x) / width;
        return g * (4 * x * x - 2) / (width * width);
    };
    // (each returns a v3, not an Eigen expression of temporaries)
    return {
        [=](double s) -> v3 { return v3(R * std::cos(s / c), R * std::sin(s / c), b * s / c) + bump(s, 0) * d; },
        [=](double s) -> v3 { return v3(-R / c * std::sin(s / c), R / c * std::cos(s / c), b / c) + bump(s, 1) * d; },
        [=](double s) -> v3 {
            return v3(-R / (c * c) * std::cos(s / c), -R / (c * c) * std::sin(s / c), 0) + bump(s, 2) * d;
        }};
}

/// Everything an estimator says about a configuration: the indicators, the merged indicator of every pair and
/// the split fraction of every element.
struct estimator_output {
    std::vector<double> eta, merged, split;
};

template <class Estimator, class Problem>
estimator_output everything(Estimator estimator, const Problem& problem, const vec& q) {
    const vec zero = vec::Zero(q.size());
    const aancf::adaptation_context<Problem> ctx{0.0, 0.0, 1, problem, q, zero, zero};
    estimator_output out;
    estimator.indicators(ctx, out.eta);
    for (std::size_t i = 0; i + 1 < out.eta.size(); ++i)
        out.merged.push_back(estimator.merged_indicator(ctx, i, out.eta));
    for (std::size_t i = 0; i < out.eta.size(); ++i) out.split.push_back(estimator.split_fraction(ctx, i));
    return out;
}

/// The largest |a_k - b_k| relative to the largest |a_k|.
double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
    REQUIRE(a.size() == b.size());
    double difference = 0, scale = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        difference = std::max(difference, std::abs(a[k] - b[k]));
        scale = std::max(scale, std::abs(a[k]));
    }
    return scale > 0 ? difference / scale : difference;
}

/// Compares the two outputs: indicators and merged indicators relative to their largest value, split fractions
/// (in (0, 1)) absolutely, on the elements whose indicator is above `split_floor` of the largest: where an
/// element's error density is at round-off, its split point is a ratio of round-off and means nothing.
void check_same(const estimator_output& a, const estimator_output& b, double tolerance, double split_floor) {
    CHECK(relative_difference(a.eta, b.eta) <= tolerance);
    CHECK(relative_difference(a.merged, b.merged) <= tolerance);
    const double largest = *std::max_element(a.eta.begin(), a.eta.end());
    for (std::size_t i = 0; i < a.split.size(); ++i)
        if (a.eta[i] > split_floor * largest) CHECK(std::abs(a.split[i] - b.split[i]) <= tolerance);
}

const aancf::estimate_norm all_norms[] = {aancf::estimate_norm::energy, aancf::estimate_norm::slope,
                                          aancf::estimate_norm::displacement};

/// An arbitrary proper rotation (about a skew axis, by a non-special angle).
m3 some_rotation() { return Eigen::AngleAxisd(2.3, v3(0.3, -0.5, 0.8).normalized()).toRotationMatrix(); }

/// The planar configurations of the tests above: an arc on a graded mesh and a bump, clamped at both ends, and
/// the cantilever, clamped at s = 0 and free at its tip (a boundary defect).
struct planar_case {
    shape f;
    aancf::line_mesh<double> mesh;
    bool both_ends;
};
std::vector<planar_case> planar_cases() {
    return {{arc(1.0), aancf::line_mesh<double>::graded(2.0, 8, 1.3), true},
            {bump(0.05, 1.3, 0.15), aancf::line_mesh<double>(3.0, 20), true},
            {cantilever(2.0, 0.01), aancf::line_mesh<double>(2.0, 8), false}};
}

/// The driver as include/aancf/options/mesh_options.hpp builds it (adaptive_mesh<Problem>::make_estimator): type-erased
/// policies, the estimator look_ahead(curvature_jump_estimator or recovery_estimator, tau), here in the slope
/// norm with tau = 0.01 s, a fraction marker and the plain merge.
template <class P>
auto driver_as_programs_build(bool use_recovery, const aancf::adaptation_rules& rules) {
    const auto norm = aancf::estimate_norm::slope;
    const double tau = 0.01;
    aancf::any_estimator<P> estimator = aancf::look_ahead(aancf::curvature_jump_estimator(norm), tau);
    if (use_recovery) estimator = aancf::look_ahead(aancf::recovery_estimator(norm), tau);
    aancf::any_marker<P> marker = aancf::fraction_marker(0.5, 0.2);
    aancf::any_merge_rule rule = aancf::plain_merge{};
    return aancf::adaptive_driver<aancf::any_estimator<P>, aancf::any_marker<P>, aancf::any_merge_rule>(
        std::move(estimator), std::move(marker), std::move(rule), rules);
}

}  // namespace

TEST_CASE("estimators in space: a cable in the x-y plane gives the planar indicators, merges and splits",
          "[adaptivity][estimator][spatial]") {
    // the spatial curvature of a curve in the x-y plane is (0, 0, kappa) with kappa computed by the same
    // operations, so the jumps agree to the bit; the recovery fits the three components with a matrix product
    // (the planar one a matrix-vector product), which may sum in another order: round-off, ~1e-16 of the
    // samples. 1e-13 covers that with the squared norms' sums of exact zeros; split fractions are compared
    // where the element's indicator is above 1e-6 of the largest (the cantilever's interior jumps are 1e-15)
    for (const auto& c : planar_cases()) {
        const problem_type planar = clamped(c.mesh, c.f, c.both_ends);
        const spatial_problem spatial = clamped<spatial_problem>(c.mesh, lifted(c.f), c.both_ends);
        const vec q2 = interpolate_shape(planar, c.f), q3 = interpolate_shape(spatial, lifted(c.f));
        for (auto norm : all_norms) {
            INFO(aancf::to_string(norm) << " norm, " << planar.mesh().element_count() << " elements");
            check_same(everything(aancf::curvature_jump_estimator(norm), planar, q2),
                       everything(aancf::curvature_jump_estimator(norm), spatial, q3), 1e-13, 1e-6);
            check_same(everything(aancf::recovery_estimator(norm), planar, q2),
                       everything(aancf::recovery_estimator(norm), spatial, q3), 1e-13, 1e-6);
        }
        if (c.both_ends && c.mesh.element_count() == 20) {  // the bump: the material curvature a x b / |a|^2 too
            using material = aancf::green_lagrange_strain;
            using planar_material =
                aancf::cable_problem<aancf::ancf_cable_element<double, material, aancf::material_curvature, 2>>;
            using spatial_material =
                aancf::cable_problem<aancf::ancf_cable_element<double, material, aancf::material_curvature, 3>>;
            const auto pm = clamped<planar_material>(c.mesh, c.f);
            const auto sm = clamped<spatial_material>(c.mesh, lifted(c.f));
            for (auto norm : all_norms) {
                check_same(everything(aancf::curvature_jump_estimator(norm), pm, q2),
                           everything(aancf::curvature_jump_estimator(norm), sm, q3), 1e-13, 1e-6);
                check_same(everything(aancf::recovery_estimator(norm), pm, q2),
                           everything(aancf::recovery_estimator(norm), sm, q3), 1e-13, 1e-6);
            }
        }
        // the jump vectors are kappa e_z; the recovered curvature is (0, 0, kappa*)
        aancf::curvature_jump_estimator jump;
        aancf::recovery_estimator recovery;
        indicators(jump, planar, q2);
        indicators(recovery, planar, q2);
        aancf::curvature_jump_estimator jump3;
        aancf::recovery_estimator recovery3;
        indicators(jump3, spatial, q3);
        indicators(recovery3, spatial, q3);
        for (std::size_t j = 0; j < jump.jumps().size(); ++j)
            CHECK((jump3.jumps<3>()[j] - v3(0, 0, jump.jumps()[j])).norm() <= 1e-13 * (1 + std::abs(jump.jumps()[j])));
        for (std::size_t i = 0; i < planar.mesh().element_count(); ++i) {
            const double s = planar.mesh().element_start(i) + 0.3 * planar.mesh().element_length(i);
            const double k = recovery.recovered_curvature(i, s);
            CHECK((recovery3.recovered_curvature<3>(i, s) - v3(0, 0, k)).norm() <= 1e-13 * (1 + std::abs(k)));
        }
    }
}

TEST_CASE("estimators in space: a rotation of the cable leaves every indicator unchanged (objectivity)",
          "[adaptivity][estimator][spatial]") {
    // positions and slopes (and the clamps) turned by R and moved: |[kappa]| and |kappa* - kappa_h| are
    // invariant; an estimator that is not (one reading a single component, or the planar cross product)
    // differs at O(1). Round-off: the rotated coordinates are exact to ~1e-16 |r|, the curvature samples,
    // from r_xx ~ 6/h^2 times nodal values of O(1 m), to ~1e-13 1/m (h = 0.1 m), and the indicators are
    // differences of such samples that are 1e-3 (jumps) down to 1e-8 (the arc's recovery estimate) of the
    // curvature: measured, indicators and merged indicators agree to 2e-9 of the largest (tolerance 1e-8).
    // A split point is a ratio of the element's small differences: where its indicator is below 1e-2 of
    // the largest, its round-off reaches 4e-8; above, it is below 1e-10 (tolerance 1e-8, those elements).
    const m3 R = some_rotation();
    const v3 offset(0.7, -1.2, 2.5);
    std::vector<std::pair<space_shape, aancf::line_mesh<double>>> cases;
    for (const auto& c : planar_cases())
        if (c.both_ends) cases.emplace_back(lifted(c.f), c.mesh);
    cases.emplace_back(helix(0.4, 0.15, 0.02, 1.5, 0.15, v3(1, 1, 1)), aancf::line_mesh<double>(3.0, 20));
    for (const auto& [g, mesh] : cases) {
        const space_shape turned = rotated(g, R, offset);
        const spatial_problem p = clamped<spatial_problem>(mesh, g), pr = clamped<spatial_problem>(mesh, turned);
        const vec q = interpolate_shape(p, g), qr = interpolate_shape(pr, turned);
        for (auto norm : all_norms) {
            INFO(aancf::to_string(norm) << " norm, " << mesh.element_count() << " elements");
            check_same(everything(aancf::curvature_jump_estimator(norm), p, q),
                       everything(aancf::curvature_jump_estimator(norm), pr, qr), 1e-8, 1e-2);
            check_same(everything(aancf::recovery_estimator(norm), p, q),
                       everything(aancf::recovery_estimator(norm), pr, qr), 1e-8, 1e-2);
        }
    }
    {  // the cantilever, its free end's defect a vector: clamped at s = 0 only
        const space_shape g = lifted(cantilever(2.0, 0.01)), turned = rotated(g, R, offset);
        const aancf::line_mesh<double> mesh(2.0, 8);
        const spatial_problem p = clamped<spatial_problem>(mesh, g, false),
                              pr = clamped<spatial_problem>(mesh, turned, false);
        const vec q = interpolate_shape(p, g), qr = interpolate_shape(pr, turned);
        for (auto norm : all_norms) {
            check_same(everything(aancf::curvature_jump_estimator(norm), p, q),
                       everything(aancf::curvature_jump_estimator(norm), pr, qr), 1e-8, 1e-2);
            check_same(everything(aancf::recovery_estimator(norm), p, q),
                       everything(aancf::recovery_estimator(norm), pr, qr), 1e-8, 1e-2);
        }
    }
}

TEST_CASE("estimators in space: on a helix the recovery converges at the planar orders, the jump finds a bend",
          "[adaptivity][estimator][spatial]") {
    // a helix of radius 0.4 m and pitch 2 pi 0.15 m (|kappa| = 2.2 1/m, torsion 0.82 1/m) over 3 m, clamped at
    // both ends, on 24 .. 192 elements: as the planar test, the exact error and the recovery estimate fall as
    // h^2 (energy) and h^4 (displacement), within the same 0.15 over the last doubling, and the estimate is
    // asymptotically exact as in the plane (ratio 1 within 5 %): kappa_h's own quadratic part carries the
    // error on a helix, and (6.2b) evaluates kappa_h at its integration points (the line through the two
    // Gauss-point values gave a fixed 0.35 of the true error here; recovery_estimator.hpp).
    const space_shape g = helix(0.4, 0.15);
    for (auto norm : {aancf::estimate_norm::energy, aancf::estimate_norm::displacement}) {
        const double p_exact = norm == aancf::estimate_norm::energy ? 2 : 4;
        std::vector<double> exact, recovery;
        for (int n : {24, 48, 96, 192}) {
            const spatial_problem p = clamped<spatial_problem>(aancf::line_mesh<double>(3.0, n), g);
            const vec q = interpolate_shape(p, g);
            exact.push_back(global(exact_errors(p, q, g, norm)));
            aancf::recovery_estimator r(norm);
            recovery.push_back(global(indicators(r, p, q)));
        }
        const auto order = [](const std::vector<double>& v) { return std::log2(v[2] / v[3]); };
        INFO("norm " << aancf::to_string(norm) << ": exact " << order(exact) << ", recovery " << order(recovery)
                     << ", ratio " << recovery.back() / exact.back());
        CHECK(order(exact) == Approx(p_exact).margin(0.15));
        CHECK(order(recovery) == Approx(p_exact).margin(0.15));
        CHECK(recovery.back() / exact.back() == Approx(1.0).margin(0.05));
    }
    // the same helix with a narrow bump (2 cm, width 0.15 m) along (1, 1, 1), out of every bending plane of
    // the helix, centred in element 10 of 20: that element has the largest exact error, and the jump
    // estimator ranks it highest (measured: so does the recovery; allowed its neighbour, as in 2D)
    const space_shape bent = helix(0.4, 0.15, 0.02, 1.575, 0.15, v3(1, 1, 1));
    const spatial_problem p = clamped<spatial_problem>(aancf::line_mesh<double>(3.0, 20), bent);
    const vec q = interpolate_shape(p, bent);
    for (auto norm : all_norms) {
        const auto exact = exact_errors(p, q, bent, norm);
        aancf::curvature_jump_estimator jump(norm);
        aancf::recovery_estimator recovery(norm);
        const auto eta_jump = indicators(jump, p, q), eta_recovery = indicators(recovery, p, q);
        INFO(aancf::to_string(norm) << " norm: exact " << argmax(exact) << ", jump " << argmax(eta_jump)
                                    << ", recovery " << argmax(eta_recovery));
        CHECK(argmax(exact) == 10);
        CHECK(argmax(eta_jump) == 10);
        CHECK(std::abs(double(argmax(eta_recovery)) - double(argmax(exact))) <= 1);
    }
}

TEST_CASE("estimators in space: the type-erased look-ahead estimators drive a spatial mesh as a planar one",
          "[adaptivity][estimator][spatial]") {
    // what the programs build (include/aancf/options/mesh_options.hpp, adaptive_mesh<Problem>::make_estimator):
    // any_estimator<cable_problem<spatial element>> of look_ahead(curvature_jump or recovery, tau), in an
    // adaptive_driver with a type-erased marker and merge rule. On the bump in the x-y plane, at rest with an
    // acceleration field (the look-ahead predicts from it), the spatial driver marks what the planar one does:
    // the same divisions, division points (to round-off) and merges
    const shape f = bump(0.05, 1.3, 0.15), a = arc(2.0);
    const aancf::line_mesh<double> mesh(3.0, 20);
    const problem_type planar = clamped(mesh, f);
    const spatial_problem spatial = clamped<spatial_problem>(mesh, lifted(f));
    const vec q2 = interpolate_shape(planar, f), q3 = interpolate_shape(spatial, lifted(f));
    const vec a2 = 0.1 * interpolate_shape(planar, a), a3 = 0.1 * interpolate_shape(spatial, lifted(a));
    const vec v2z = vec::Zero(q2.size()), v3z = vec::Zero(q3.size());
    aancf::adaptation_rules rules;
    rules.divide_at = aancf::divide_point::equidistribute;
    for (const bool use_recovery : {false, true}) {
        auto driver2 = driver_as_programs_build<problem_type>(use_recovery, rules);
        auto driver3 = driver_as_programs_build<spatial_problem>(use_recovery, rules);
        const auto marks2 = driver2.mark(aancf::adaptation_context<problem_type>{0.0, 0.0, 1, planar, q2, v2z, a2});
        const auto marks3 = driver3.mark(aancf::adaptation_context<spatial_problem>{0.0, 0.0, 1, spatial, q3, v3z, a3});
        INFO((use_recovery ? "recovery" : "curvature jump")
             << ": " << marks2.divide.size() << " divisions, " << marks2.merge.size() << " merges");
        REQUIRE(!marks2.divide.empty());
        REQUIRE(!marks2.merge.empty());
        CHECK(marks3.divide == marks2.divide);
        CHECK(marks3.merge == marks2.merge);
        REQUIRE(marks3.divide_at.size() == marks2.divide_at.size());
        // division points from split fractions that agree to 1e-13 (the test above)
        for (std::size_t k = 0; k < marks2.divide_at.size(); ++k)
            CHECK(marks3.divide_at[k] == Approx(marks2.divide_at[k]).margin(1e-12));
    }
}

}  // namespace estimators_test
