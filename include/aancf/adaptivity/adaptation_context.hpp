#pragma once
/// @file adaptation_context.hpp
/// What every adaptivity policy sees at a check (THEORY.md section 4.6): the time, the last step, the
/// problem (its mesh, elements, supports) and the state. Estimators, markers and merge rules read it; none
/// of them changes anything (marking only sets flags, apply_marks executes them).
///
///     aancf::adaptation_context<aancf::cable_problem<>> ctx{t, h, steps, cable, q, q_dot, q_ddot};
///     const auto e = ctx.element_coordinates(3);      // the 8 (in space 12) coordinates of element 3
#include <Eigen/Core>
#include <cstddef>

namespace aancf {

/// The state of a run at an adaptivity check. All references stay valid only during the check.
template <class Problem>
struct adaptation_context {
    using problem_type = Problem;
    using vector = typename Problem::vector;

    double t;           ///< time of the state [s]
    double h;           ///< the step that led to it [s] (0 before the first step)
    std::size_t steps;  ///< converged steps so far
    const Problem& problem;
    const vector& q;       ///< coordinates, Problem::node_dofs per node [r; r_x] [m, -]
    const vector& q_dot;   ///< velocities [m/s, 1/s]
    const vector& q_ddot;  ///< accelerations [m/s^2, 1/s^2]

    const auto& mesh() const { return problem.mesh(); }
    std::size_t element_count() const { return problem.mesh().element_count(); }

    /// The element vector e = [r_a; r_x,a; r_b; r_x,b] of element i in v (q, q_dot or q_ddot): 8 coordinates in
    /// the plane, 12 in space.
    static auto element_coordinates(const vector& v, std::size_t i) {
        return v.template segment<2 * Problem::node_dofs>(static_cast<Eigen::Index>(Problem::node_dofs * i));
    }
    auto element_coordinates(std::size_t i) const { return element_coordinates(q, i); }
};

}  // namespace aancf
