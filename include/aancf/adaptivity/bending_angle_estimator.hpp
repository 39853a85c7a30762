#pragma once
/// @file bending_angle_estimator.hpp
/// The paper's error criterion (sect. 7.1; THEORY.md sections 1.6 and 4.4) as an estimator: eta_i = |phi_i|, the
/// magnitude of the signed angle between element i's end tangents [rad].
///
///     aancf::bending_angle_estimator estimator;                    // straight_angle = 0
///     std::vector<double> eta;
///     estimator.indicators(ctx, eta);                              // eta[i] = |phi_i|
///
/// The merged pair (i, i + 1) keeps the outer slopes, so its bending angle is phi_i + phi_{i+1} exactly;
/// merged_indicator() returns |phi_i + phi_{i+1}| when both bend the same way and +infinity when they bend
/// opposite ways (the paper's sign rule: then |phi_i + phi_{i+1}| would not bound each angle). An angle with
/// |phi| <= straight_angle counts as straight, with no bending direction. The estimator has no state.
///
/// On the spatial cable (docs/SPATIAL.md section 3) phi_i is the angle between the end tangents and the element's
/// bending vector phi_i n_i (n_i the normal of its bending plane, oriented by the turn) replaces the sign: eta_i =
/// phi_i; two elements bend the same way when their bending planes' normals make an angle below 90 degrees,
/// n_i . n_{i+1} >= 0 (in a plane n = +-e_z, and that is the paper's sign rule); the merged indicator is
/// |phi_i n_i + phi_{i+1} n_{i+1}|, in a plane |phi_i + phi_{i+1}| exactly, in space the first-order turn of the
/// merged element.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/adaptivity/estimator.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// The bending angle phi_i of every element at state q (THEORY.md section 1.6). Throws std::invalid_argument
/// if q does not have problem.dofs() entries.
template <class Problem>
std::vector<typename Problem::scalar> bending_angles(const Problem& problem, const typename Problem::vector& q) {
    if (q.size() != problem.dofs())
        throw std::invalid_argument("bending_angles: q has size " + std::to_string(q.size()) + ", expected " +
                                    std::to_string(problem.dofs()));
    const std::size_t n = problem.mesh().element_count();
    std::vector<typename Problem::scalar> phi(n);
    for (std::size_t i = 0; i < n; ++i)
        phi[i] = problem.element(i).bending_angle(
            q.template segment<Problem::element_dofs>(static_cast<Eigen::Index>(Problem::node_dofs * i)));
    return phi;
}

class bending_angle_estimator {
public:
    /// Throws std::invalid_argument unless straight_angle is non-negative and finite [rad].
    explicit bending_angle_estimator(double straight_angle = 0) : straight_angle_(straight_angle) {
        require_non_negative(straight_angle, "bending_angle_estimator", "straight_angle", "rad");
    }
    double straight_angle() const { return straight_angle_; }

    /// eta_i = |phi_i| [rad] (the angles themselves: aancf::bending_angles()).
    template <class Problem>
    void indicators(const adaptation_context<Problem>& ctx, std::vector<double>& eta) {
        const std::size_t n = ctx.element_count();
        phi_.resize(n);
        eta.resize(n);
        if constexpr (Problem::dim == 2) {
            for (std::size_t i = 0; i < n; ++i) {
                phi_[i] = ctx.problem.element(i).bending_angle(ctx.element_coordinates(i));
                eta[i] = std::abs(phi_[i]);
            }
        } else {
            bending_vectors_.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                bending_vectors_[i] = ctx.problem.element(i).bending_vector(ctx.element_coordinates(i));
                phi_[i] = eta[i] = bending_vectors_[i].norm();
            }
        }
    }

    /// |phi_i + phi_{i+1}| for a pair bending the same way (or with a straight member), +infinity otherwise.
    /// In space: |phi_i n_i + phi_{i+1} n_{i+1}| when n_i . n_{i+1} >= 0 or one is straight, +infinity otherwise.
    template <class Problem>
    double merged_indicator(const adaptation_context<Problem>&, std::size_t i, const std::vector<double>&) const {
        if constexpr (Problem::dim == 2) {
            if (direction(phi_[i]) * direction(phi_[i + 1]) < 0) return std::numeric_limits<double>::infinity();
            return std::abs(phi_[i] + phi_[i + 1]);
        } else {
            const bool both_bent = direction(phi_[i]) != 0 && direction(phi_[i + 1]) != 0;
            if (both_bent && bending_vectors_[i].dot(bending_vectors_[i + 1]) < 0)
                return std::numeric_limits<double>::infinity();
            return (bending_vectors_[i] + bending_vectors_[i + 1]).norm();
        }
    }

    /// The fraction at which half of the element's turning angle, the integral of |theta'(x)| (theta the
    /// tangent's angle), is reached.
    template <class Problem>
    double split_fraction(const adaptation_context<Problem>& ctx, std::size_t i) const {
        const auto& element = ctx.problem.element(i);
        const auto e = ctx.element_coordinates(i);
        const double L = element.length();
        return equidistributing_fraction([&](double xi) {
            const auto a = element.slope(e, xi * L);
            const auto b = element.second_derivative(e, xi * L);
            if constexpr (Problem::dim == 2)
                return std::abs(a(0) * b(1) - a(1) * b(0)) / a.squaredNorm();
            else
                return a.cross(b).norm() / a.squaredNorm();
        });
    }

    /// The largest |phi_i| (the criterion is a maximum, not a sum).
    double global_estimate(const std::vector<double>& eta) const {
        double largest = 0;
        for (double e : eta) largest = std::max(largest, e);
        return largest;
    }

private:
    /// +1, -1, or 0 for a straight element (|phi| <= straight_angle, including -0).
    int direction(double phi) const {
        if (!(std::abs(phi) > straight_angle_)) return 0;
        return phi > 0 ? 1 : -1;
    }

    double straight_angle_;
    std::vector<double> phi_;
    std::vector<Eigen::Vector3d> bending_vectors_;  ///< in space: phi_i n_i of the last indicators() call
};

}  // namespace aancf
