#pragma once
/// @file curvature_jump_estimator.hpp
/// The curvature-jump (Kelly-type) estimator (THEORY.md section 6.1, Eq. 6.1). The cubic Hermite interpolation
/// is C1, not C2, so the element curvatures differ at a node j:
///
///     [kappa]_j = kappa_{e+1}(0) - kappa_e(L_e),                                            (6.1a)
///
/// and for the cubic element [kappa] = O(h^2 |r''''|), the order of the element's own curvature error. The
/// indicator of element e, with its two end nodes,
///
///     eta_e^2 = (EI h_e / 2) ([kappa]_left^2 + [kappa]_right^2)            [J]              (6.1b)
///
/// is a computable proxy of its bending energy error (eta in J^(1/2)). In the slope and displacement norms
/// the same quantity, (h_e / 2) ([kappa]_left^2 + [kappa]_right^2), stands for |e''|^2_L2(e) in (6.0)
/// (estimator.hpp):
///
///     eta_e^2 = h_e^2 / 42 (h_e / 2) (...) / L   [rad^2],    eta_e^2 = h_e^4 / 504 (h_e / 2) (...) / L   [m^2]
///                                                                                                  (6.1c)
/// (L the cable's length), so that (sum eta_e^2)^(1/2) is a root-mean-square slope or displacement error.
/// At an end of the cable the jump is replaced by the boundary defect: the curvature itself where the end
/// carries no moment
/// (free, pinned, prescribed position: the exact curvature vanishes there); a clamp (slope_is_held())
/// prescribes no curvature, and there the element's other jump stands for the missing one.
///
/// What the jump sees: for the Hermite interpolant of a smooth curve the leading-order curvature errors at
/// both ends of an element are equal, f^(4) h^2/12, so on a uniform mesh the jump is of higher order,
/// O(h^3 f^(5)), and it is O(h^2 f^(4)) where neighbours differ in length. It measures how fast the
/// fourth derivative changes against the mesh: it finds boundary layers, kinks and fronts, and it
/// under-estimates a smooth error on a uniform mesh (the recovery estimator does not).
///
/// On the spatial cable (Problem::dim == 3) the curvature is the vector kappa = r_x x r_xx / |r_x|^p
/// (docs/SPATIAL.md; p = 3 geometric, 2 material), the jump (6.1a) the vector difference, and the squares in
/// (6.1b, c) are |[kappa]|^2: a rotation of the cable leaves every indicator unchanged, and a cable lying in a
/// plane gives the planar indicators (kappa = kappa e_z there).
///
/// The merged pair (i, i + 1) is one cubic through the outer nodes; merged_indicator() evaluates (6.1b) for
/// it against its neighbours as they are, which is what the estimator would give right after the merge.
/// split_fraction() weights the element by the squared end jumps interpolated linearly along it.
///
///     aancf::curvature_jump_estimator estimator;                                   // energy norm [J^(1/2)]
///     aancf::curvature_jump_estimator displacement(aancf::estimate_norm::displacement);   // [m]
///     estimator.indicators(ctx, eta);
///     const auto& j3 = estimator.jumps<3>();   // after a call on a spatial cable: the jump vectors
///
/// The estimator keeps the end curvatures and jumps of its last indicators() call (no other state).
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/adaptivity/estimator.hpp"

namespace aancf {

class curvature_jump_estimator {
public:
    explicit curvature_jump_estimator(estimate_norm norm = estimate_norm::energy) : norm_(norm) {}
    estimate_norm norm() const { return norm_; }
    template <class Problem>
    void indicators(const adaptation_context<Problem>& ctx, std::vector<double>& eta) {
        using element_type = typename Problem::element_type;
        auto& r = records_.of<Problem::dim>();
        const std::size_t n = ctx.element_count();
        r.left_curvature.resize(n);
        r.right_curvature.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const double L = ctx.mesh().element_length(i);
            const auto e = ctx.element_coordinates(i);
            r.left_curvature[i] = curvature_of_cubic<element_type>(e, 0.0, L);
            r.right_curvature[i] = curvature_of_cubic<element_type>(e, L, L);
        }
        start_held_ = slope_is_held(ctx.problem, ctx.t, ctx.q, 0);
        end_held_ = slope_is_held(ctx.problem, ctx.t, ctx.q, n);
        // jump[j] at node j = 0 .. n
        const auto none = zero<Problem::dim>();
        r.jump.resize(n + 1);
        for (std::size_t j = 1; j < n; ++j) r.jump[j] = r.left_curvature[j] - r.right_curvature[j - 1];
        r.jump[0] = boundary_jump(start_held_, r.left_curvature[0], n > 1 ? r.jump[1] : none);
        r.jump[n] = boundary_jump(end_held_, r.right_curvature[n - 1], n > 1 ? r.jump[n - 1] : none);
        eta.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            eta[i] = element_indicator(ctx, i, ctx.mesh().element_length(i), r.jump[i], r.jump[i + 1]);
    }

    /// (6.1b) for the cubic through nodes i and i + 2, against the neighbours' end curvatures.
    template <class Problem>
    double merged_indicator(const adaptation_context<Problem>& ctx, std::size_t i, const std::vector<double>&) const {
        using element_type = typename Problem::element_type;
        constexpr int node = Problem::node_dofs;
        const auto& r = records_.of<Problem::dim>();
        const std::size_t n = ctx.element_count();
        const double L = ctx.mesh().element_length(i) + ctx.mesh().element_length(i + 1);
        Eigen::Matrix<double, 2 * node, 1> merged;
        merged << ctx.q.template segment<node>(static_cast<Eigen::Index>(node * i)),
            ctx.q.template segment<node>(static_cast<Eigen::Index>(node * (i + 2)));
        using value = curvature_value_t<Problem::dim>;
        const value k0 = curvature_of_cubic<element_type>(merged, 0.0, L);
        const value k1 = curvature_of_cubic<element_type>(merged, L, L);
        const value none = zero<Problem::dim>();
        const value inner_left = i > 0 ? value(k0 - r.right_curvature[i - 1]) : none;
        const value inner_right = i + 2 < n ? value(r.left_curvature[i + 2] - k1) : none;
        const value left = i == 0 ? boundary_jump(start_held_, k0, inner_right) : inner_left;
        const value right = i + 2 == n ? boundary_jump(end_held_, k1, inner_left) : inner_right;
        return element_indicator(ctx, i, L, left, right);
    }

    /// Divides where the squared end jumps, interpolated linearly along the element, are split evenly.
    template <class Problem>
    double split_fraction(const adaptation_context<Problem>&, std::size_t i) const {
        const auto& jump = records_.of<Problem::dim>().jump;
        const double a = squared(jump[i]), b = squared(jump[i + 1]);
        return equidistributing_fraction([&](double xi) { return (1 - xi) * a + xi * b; });
    }

    /// The jumps [kappa]_j of the last indicators() call at nodes 0 .. n (boundary defects at the ends) [1/m]:
    /// scalars on a planar cable, jumps<3>() the jump vectors on a spatial one.
    template <int Dim = 2>
    const std::vector<curvature_value_t<Dim>>& jumps() const {
        return records_.of<Dim>().jump;
    }

private:
    /// The end curvatures and jumps of the last indicators() call on a cable of dimension Dim.
    template <int Dim>
    struct curvature_record {
        std::vector<curvature_value_t<Dim>> left_curvature, right_curvature, jump;
    };
    template <int Dim>
    static curvature_value_t<Dim> zero() {
        if constexpr (Dim == 2)
            return 0.0;
        else
            return Eigen::Vector3d::Zero();
    }

    /// The jump at an end of the cable: the curvature where the end carries no moment; at a clamp, which
    /// prescribes no curvature, the element's other jump (a mirror image across the clamp), so that the end
    /// element is judged like its neighbours.
    template <class Value>
    static Value boundary_jump(bool held, const Value& end_curvature, const Value& inner_jump) {
        return held ? inner_jump : end_curvature;
    }

    /// (6.1b) in the energy norm, or (6.1c) in the displacement norm, for an element (or pair) of length h.
    template <class Problem, class Value>
    double element_indicator(const adaptation_context<Problem>& ctx, std::size_t i, double h, const Value& jump_left,
                             const Value& jump_right) const {
        const double jumps = h / 2 * (squared(jump_left) + squared(jump_right));
        return indicator_in_norm(norm_, ctx.problem.element(i).properties().bending_stiffness(), h, ctx.mesh().length(),
                                 jumps);
    }

    per_dimension<curvature_record> records_;
    bool start_held_ = false, end_held_ = false;
    estimate_norm norm_;
};

}  // namespace aancf
