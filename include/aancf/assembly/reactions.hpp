#pragma once
/// @file reactions.hpp
/// The forces the supports apply to the cable, from the multipliers of (2.1): the constraint force on the
/// coordinates is R = -Phi_q^T lambda (THEORY.md section 2.5), and a supported node's reaction is the part of R
/// on its position r_j [N] (a clamp's part on the slope, the generalised force that holds the direction, is
/// not a force and is left out). In statics lambda is the solver's; in dynamics the stepper's, at the same t.
///
///     for (const auto& r : aancf::support_reactions(cable, t, q, lambda)) std::cout << r.s << ' ' << r.force;
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace aancf {

/// The reaction at one supported node: its id, its material coordinate [m] and the force on the cable [N].
template <class Scalar, int Dim>
struct support_reaction {
    std::size_t node_id = 0;
    Scalar s = 0;
    Eigen::Matrix<Scalar, Dim, 1> force = Eigen::Matrix<Scalar, Dim, 1>::Zero();
};

/// The reactions at the nodes that carry a constraint, in the order of the mesh (one entry per node, the
/// constraints at a node summed), at (t, q) with the multipliers lambda (one per constraint row).
template <class Problem>
std::vector<support_reaction<typename Problem::scalar, Problem::dim>> support_reactions(
    const Problem& problem, typename Problem::scalar t, const typename Problem::vector& q,
    const typename Problem::vector& lambda) {
    using scalar = typename Problem::scalar;
    constexpr int dim = Problem::dim, node_dofs = Problem::node_dofs;
    if (lambda.size() != problem.constraint_count())
        throw std::invalid_argument("support_reactions: lambda has " + std::to_string(lambda.size()) +
                                    " entries, the problem " + std::to_string(problem.constraint_count()) +
                                    " constraint rows");
    typename Problem::vector phi;
    auto jacobian = problem.constraint_jacobian_pattern();
    problem.constraints(t, q, phi, jacobian);
    const typename Problem::vector R = -(jacobian.transpose() * lambda);
    std::vector<std::size_t> ids;
    for (const auto& c : problem.constraint_list())
        for (std::size_t id : c.node_ids) ids.push_back(id);
    std::vector<support_reaction<scalar, dim>> out;
    for (std::size_t j = 0; j < problem.mesh().node_count(); ++j) {
        const auto& node = problem.mesh().node_at(j);
        if (std::find(ids.begin(), ids.end(), node.id) == ids.end()) continue;
        support_reaction<scalar, dim> r;
        r.node_id = node.id;
        r.s = node.s;
        r.force = R.template segment<dim>(static_cast<Eigen::Index>(node_dofs * j));
        out.push_back(r);
    }
    return out;
}

}  // namespace aancf
