#pragma once
/// @file recovery_estimator.hpp
/// The recovered-curvature (Zienkiewicz-Zhu type) estimator (THEORY.md section 6.2, Eq. 6.2). For the cubic
/// Hermite interpolant of a smooth curve the error e = r - r_h is f''''/24 x^2 (h - x)^2 to leading order, and
/// its second derivative f''''/2 (x^2 - h x + h^2/6) vanishes at the two Gauss points of the element: there
/// the element's curvature kappa_h is superconvergent. On the patch of element e and its neighbours a smooth
/// curvature is fitted through those samples,
///
///     kappa*_e(s) = least-squares quadratic through kappa_h at the patch's Gauss points,             (6.2a)
///
/// (a line for a one-element mesh), and kappa* - kappa_h estimates the curvature error. In the energy norm
///
///     eta_e^2 = EI Int_e (kappa*_e - kappa_h)^2 ds                          [J]                    (6.2b)
///
/// and in the slope and displacement norms, from the same leading-order error (6.0, estimator.hpp),
///
///     eta_e^2 = h_e^2 / 42 Int_e (kappa*_e - kappa_h)^2 ds / L   [rad^2]
///     eta_e^2 = h_e^4 / 504 Int_e (kappa*_e - kappa_h)^2 ds / L  [m^2]                               (6.2c)
///
/// with L the cable's length, so that (sum eta_e^2)^(1/2) estimates the root-mean-square slope or
/// displacement error of the cable. Under uniform refinement of a smooth shape the estimates converge like
/// the true error (O(h^2), O(h^3), O(h^4)) and their ratio to it tends to 1. The integrals evaluate kappa_h
/// itself at their 3 Gauss points, so an element costs five curvature evaluations (two samples, three for the
/// integral). Where the tangent turns by a finite angle kappa_h is not linear along the element and its
/// quadratic part is the error: a line through the two sample values, which an earlier version integrated,
/// misses it (on a circular arc its estimate was 1e-10 of the true error, on a helix 0.35 of it; measured in
/// tests/adaptivity/estimators.test.cpp, where the ratio is now checked on both).
///
/// On the spatial cable (Problem::dim == 3) kappa_h is the curvature vector r_x x r_xx / |r_x|^p
/// (docs/SPATIAL.md) and the recovery is a vector one: the weights of (6.2a) depend only on the mesh, so the
/// same least-squares fit is applied to each component of the samples and kappa*_e is a 3-vector; the squares
/// in (6.2b, c) are |kappa*_e - kappa_h|^2. The indicators are then invariant under a rotation of the cable,
/// converge at the planar orders, and equal the planar ones for a cable lying in a plane.
///
/// merged_indicator() bounds the error the merged element would make by the change the merge makes plus the
/// pair's present error (6.2d, below). split_fraction() divides where |kappa*_e - kappa_h|^2 is split evenly.
///
///     aancf::recovery_estimator estimator;                                     // energy norm [J^(1/2)]
///     aancf::recovery_estimator displacement(aancf::estimate_norm::displacement);   // [m]
///     estimator.indicators(ctx, eta);
///     Eigen::Vector3d k = estimator.recovered_curvature<3>(i, s);   // after a call on a spatial cable
///
/// The estimator keeps the fits of its last indicators() call and the least-squares weights of the mesh's
/// topology (a cache rebuilt identically from the mesh, so a restart needs no state of it: policy_state.hpp).
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/adaptivity/estimator.hpp"

namespace aancf {

class recovery_estimator {
public:
    /// merged_indicator() >= max(eta_i, eta_{i+1}) (6.2d; so is its floating-point value: sqrt(a * a) == a)
    bool merged_at_least_pair() const { return true; }

    explicit recovery_estimator(estimate_norm norm = estimate_norm::energy) : norm_(norm) {}
    estimate_norm norm() const { return norm_; }

    template <class Problem>
    void indicators(const adaptation_context<Problem>& ctx, std::vector<double>& eta) {
        using element_type = typename Problem::element_type;
        auto& r = records_.of<Problem::dim>();
        const auto& mesh = ctx.mesh();
        const std::size_t n = ctx.element_count();
        r.samples.resize(2 * n);
        r.integrand.resize(3 * n);
        sample_s_.resize(2 * n);
        for (std::size_t i = 0; i < n; ++i) {
            const double L = mesh.element_length(i), s0 = mesh.element_start(i);
            const auto e = ctx.element_coordinates(i);
            for (int k = 0; k < 2; ++k) {
                r.samples[2 * i + k] = curvature_of_cubic<element_type>(e, gauss_[k] * L, L);
                sample_s_[2 * i + k] = s0 + gauss_[k] * L;
            }
            for (int g = 0; g < 3; ++g) r.integrand[3 * i + g] = curvature_of_cubic<element_type>(e, points_[g] * L, L);
        }
        if (fit_topology_ != ctx.problem.topology_version() || fit_weights_.size() != n) plan_fits(ctx);
        r.fits.resize(n);
        eta.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const double L = mesh.element_length(i), s0 = mesh.element_start(i);
            auto& fit = r.fits[i];
            fit.centre = s0 + L / 2;
            fit.scale = L;
            fit_patch(fit_weights_[i], r.samples, fit.coefficients);
            eta[i] = scaled(ctx, i, L, squared_difference(fit, s0, L, &r.integrand[3 * i]));
        }
    }

    /// The error of the element made by merging i and i + 1 (the cubic c_m through nodes i and i + 2): the
    /// change the merge makes, |c_m - r_h|, combined with the pair's present error |r_h - r| as
    ///     eta_m = (|c_m - r_h|^2 + eta_i^2 + eta_{i+1}^2)^(1/2)                                    (6.2d)
    /// (the two are nearly orthogonal where the mesh resolves the shape; their sum bounds eta_m). The change
    /// is exact: (EI Int |kappa_m - kappa_h|^2)^(1/2) in the energy norm, (Int |r_m,x - r_h,x|^2 / L)^(1/2)
    /// and (Int |r_m - r_h|^2 / L)^(1/2) in the slope and displacement norms, over both halves with 3 Gauss
    /// points each, so the prediction does not fall below the merged element's error where the mesh does not
    /// resolve the shape (where kappa* is poor).
    template <class Problem>
    double merged_indicator(const adaptation_context<Problem>& ctx, std::size_t i,
                            const std::vector<double>& eta) const {
        using element_type = typename Problem::element_type;
        constexpr int node = Problem::node_dofs;
        const auto& points = points_;
        const auto& weights = weights_;
        const auto& mesh = ctx.mesh();
        const double s0 = mesh.element_start(i);
        const double L = mesh.element_length(i) + mesh.element_length(i + 1);
        Eigen::Matrix<double, 2 * node, 1> merged;
        merged << ctx.q.template segment<node>(static_cast<Eigen::Index>(node * i)),
            ctx.q.template segment<node>(static_cast<Eigen::Index>(node * (i + 2)));
        double change = 0;
        for (std::size_t k = i; k <= i + 1; ++k) {
            const double Lk = mesh.element_length(k), sk = mesh.element_start(k);
            const auto e = ctx.element_coordinates(k);
            for (int g = 0; g < 3; ++g) {
                const double x = points[g] * Lk, xm = sk + x - s0;
                double d2;
                if (norm_ == estimate_norm::energy) {
                    const curvature_value_t<Problem::dim> d =
                        curvature_of_cubic<element_type>(merged, xm, L) - curvature_of_cubic<element_type>(e, x, Lk);
                    d2 = squared(d);
                } else if (norm_ == estimate_norm::slope) {
                    d2 = (interpolate(hermite_dx(xm, L), merged) - interpolate(hermite_dx(x, Lk), e)).squaredNorm();
                } else {
                    d2 = (interpolate(hermite_value(xm, L), merged) - interpolate(hermite_value(x, Lk), e))
                             .squaredNorm();
                }
                change += weights[g] * Lk * d2;
            }
        }
        change = norm_ == estimate_norm::energy
                     ? std::sqrt(ctx.problem.element(i).properties().bending_stiffness() * change)
                     : std::sqrt(change / mesh.length());
        return std::sqrt(change * change + eta[i] * eta[i] + eta[i + 1] * eta[i + 1]);
    }

    /// Divides where |kappa*_e - kappa_h|^2 is split evenly along the element.
    template <class Problem>
    double split_fraction(const adaptation_context<Problem>& ctx, std::size_t i) const {
        using element_type = typename Problem::element_type;
        using value = curvature_value_t<Problem::dim>;
        const auto& r = records_.of<Problem::dim>();
        const double L = ctx.mesh().element_length(i), s0 = ctx.mesh().element_start(i);
        const auto e = ctx.element_coordinates(i);
        return equidistributing_fraction([&](double xi) {
            const value d = r.fits[i](s0 + xi * L) - curvature_of_cubic<element_type>(e, xi * L, L);
            return squared(d);
        });
    }

    /// The recovered curvature kappa*_e at material coordinate s, from the last indicators() call [1/m]: a
    /// double on a planar cable, recovered_curvature<3>() the curvature vector on a spatial one.
    template <int Dim = 2>
    curvature_value_t<Dim> recovered_curvature(std::size_t element, double s) const {
        return records_.of<Dim>().fits.at(element)(s);
    }

private:
    /// kappa*(s) = c0 + c1 u + c2 u^2, u = (s - centre) / scale; row k of `coefficients` is c_k (a scalar, or
    /// in space a row of the 3 curvature components).
    template <int Components>
    struct polynomial {
        double centre = 0, scale = 1;
        Eigen::Matrix<double, 3, Components> coefficients = Eigen::Matrix<double, 3, Components>::Zero();
        curvature_value_t<Components == 1 ? 2 : 3> operator()(double s) const {
            const double u = (s - centre) / scale;
            if constexpr (Components == 1)
                return coefficients(0) + u * (coefficients(1) + u * coefficients(2));
            else
                return (coefficients.row(0) + u * (coefficients.row(1) + u * coefficients.row(2))).transpose();
        }
    };

    /// The samples and fits of the last indicators() call on a cable of dimension Dim.
    template <int Dim>
    struct fit_record {
        std::vector<curvature_value_t<Dim>> samples;    ///< kappa_h at the two Gauss points of every element
        std::vector<curvature_value_t<Dim>> integrand;  ///< kappa_h at the 3 points of the integrals (6.2b, c)
        std::vector<polynomial<Dim == 2 ? 1 : 3>> fits;
    };
    /// The least-squares fit (6.2a) is linear in the samples, c = W kappa_patch, with W depending only on the
    /// mesh: W = (V^T V)^-1 V^T for the patch's Vandermonde matrix V in u = (s - centre) / L_e, built once per
    /// topology. Degree 2, or 1 with only two samples (a one-element mesh). In space the same W fits each
    /// component of the curvature vector (the patch's samples a count x 3 matrix): kappa* is the vector
    /// recovery, and it turns with the cable.
    struct fit_plan {
        Eigen::Index first = 0, count = 0;  ///< the patch's samples [first, first + count)
        Eigen::Matrix<double, 3, 6> weights = Eigen::Matrix<double, 3, 6>::Zero();
        std::array<double, 4> nodes{};  ///< the s of the patch's count / 2 + 1 nodes, which alone W depends on
        std::size_t own = 0;            ///< the element's place in its patch (0, or 1 after a left neighbour)
        std::size_t node_count() const { return static_cast<std::size_t>(count / 2 + 1); }
        bool same_patch(const fit_plan& other) const {
            return count == other.count && own == other.own &&
                   std::equal(nodes.begin(), nodes.begin() + node_count(), other.nodes.begin());
        }
    };

    static void fit_patch(const fit_plan& plan, const std::vector<double>& samples, Eigen::Vector3d& coefficients) {
        coefficients = plan.weights.leftCols(plan.count) *
                       Eigen::Map<const Eigen::VectorXd>(samples.data() + plan.first, plan.count);
    }
    static void fit_patch(const fit_plan& plan, const std::vector<Eigen::Vector3d>& samples,
                          Eigen::Matrix3d& coefficients) {
        // std::vector<Vector3d> is contiguous, 3 doubles a sample: the patch is a row-major count x 3 matrix
        using sample_rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
        coefficients =
            plan.weights.leftCols(plan.count) *
            Eigen::Map<const sample_rows>(samples[static_cast<std::size_t>(plan.first)].data(), plan.count, 3);
    }

    /// A patch's Vandermonde matrix (at most 6 samples, 3 terms) and identity, on the stack.
    using patch_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 3>;
    using patch_identity = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;

    /// The weights W of every element's patch for the mesh. A mesh change moves few patches: the weights of a patch
    /// whose nodes are those of a patch of the mesh before are kept (the same nodes give the same W to the bit), so
    /// a check after a divide or a merge makes a few QRs instead of one per element, twice under look_ahead.
    template <class Problem>
    void plan_fits(const adaptation_context<Problem>& ctx) {
        const auto& mesh = ctx.mesh();
        const std::size_t n = ctx.element_count();
        const std::vector<fit_plan> previous = std::move(fit_weights_);
        fit_weights_.assign(n, fit_plan{});
        std::size_t j = 0;  // the first previous plan whose element does not start before element i
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t first = i > 0 ? i - 1 : 0, last = i + 1 < n ? i + 1 : i;
            fit_plan& plan = fit_weights_[i];
            plan.first = static_cast<Eigen::Index>(2 * first);
            plan.count = static_cast<Eigen::Index>(2 * (last + 1 - first));
            plan.own = i - first;
            for (std::size_t k = 0; k < plan.node_count(); ++k) plan.nodes[k] = mesh.node_at(first + k).s;
            const double start = plan.nodes[plan.own];
            while (j < previous.size() && previous[j].nodes[previous[j].own] < start) ++j;
            if (j < previous.size() && previous[j].same_patch(plan)) {
                plan.weights = previous[j].weights;
                continue;
            }
            const double L = mesh.element_length(i), centre = mesh.element_start(i) + L / 2;
            const Eigen::Index terms = plan.count >= 3 ? 3 : 2;
            patch_matrix V(plan.count, terms);
            for (Eigen::Index r = 0; r < plan.count; ++r) {
                const double u = (sample_s_[static_cast<std::size_t>(plan.first + r)] - centre) / L;
                double power = 1;
                for (Eigen::Index c = 0; c < terms; ++c, power *= u) V(r, c) = power;
            }
            // (V^T V)^-1 V^T by a QR solve (the scaled u keeps V well conditioned)
            plan.weights.topLeftCorner(terms, plan.count) =
                V.colPivHouseholderQr().solve(patch_identity::Identity(plan.count, plan.count));
        }
        fit_topology_ = ctx.problem.topology_version();
    }

    /// Int over [s0, s0 + L] of |p - kappa_h|^2 by the 3-point Gauss rule, kappa_h given at its points.
    template <int Components, class Value>
    double squared_difference(const polynomial<Components>& p, double s0, double L, const Value* kappa_h) const {
        double sum = 0;
        for (int g = 0; g < 3; ++g) sum += weights_[g] * squared(Value(p(s0 + points_[g] * L) - kappa_h[g]));
        return sum * L;
    }

    /// eta from Int |kappa* - kappa_h|^2 over an element (or pair) of length h: (6.2b) or (6.2c).
    template <class Problem>
    double scaled(const adaptation_context<Problem>& ctx, std::size_t i, double h, double integral) const {
        return indicator_in_norm(norm_, ctx.problem.element(i).properties().bending_stiffness(), h, ctx.mesh().length(),
                                 integral);
    }

    static constexpr double gauss_[2] = {0.21132486540518713, 0.78867513459481287};  ///< 1/2 -+ 1/(2 sqrt 3)
    /// the 3-point Gauss rule on [0, 1] of the integrals
    static constexpr double points_[3] = {0.11270166537925831, 0.5, 0.88729833462074169};
    static constexpr double weights_[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
    estimate_norm norm_;
    std::vector<double> sample_s_;
    per_dimension<fit_record> records_;
    std::vector<fit_plan> fit_weights_;
    std::size_t fit_topology_ = static_cast<std::size_t>(-1);
};

}  // namespace aancf
