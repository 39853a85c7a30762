#pragma once
/// @file state_transfer.hpp
/// Moving a state vector (q, q_dot or q_dd) from one mesh to the next after a divide or a merge
/// (THEORY.md sections 4.2-4.5; the paper, sections 7.2 and 7.3).
///
/// Vectors hold 2 Dim coordinates per node, [r_j; r_x,j] at (2Dim j .. 2Dim j + 2Dim - 1), nodes ordered along
/// the cable (cable_problem's layout; Dim = 2 in the plane, the default, 3 in space: transfer_state<3>(...)). The mesh
/// and its caches are changed by cable_problem::divide / merge, which
/// return a mesh_change; the functions here read that record and the old vector:
///
///     auto change = cable.divide(2);
///     aancf::transfer_state(change, q, q_dot, q_dd);          // exact: the field is unchanged
///
///     const double L1 = cable.mesh().element_length(3);         // read before the merge
///     auto merged = cable.merge(3);
///     auto jumps = aancf::merge_jumps_of(merged, q, L1);        // dq_d0, dq_d1 of the deleted node
///     aancf::transfer_state(merged, q, q_dot, q_dd);            // the outer nodes keep their values
///
/// Every transfer is linear in the vector, so one formula serves positions, velocities and accelerations.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "aancf/element/shape_functions.hpp"
#include "aancf/mesh/mesh_change.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// The jumps of the deleted node d of a merge (THEORY.md section 4.3; paper sect. 7.3.2, Eq. 25):
///     position = dq_d0 = r_new(L1) - r_d,   slope = dq_d1 = r_new,x(L1) - r_x,d,
/// where r_new is the merged element of length L1 + L2 built from the two outer nodes and r_d, r_x,d are
/// the deleted node's old coordinates. Both zero means the merge leaves the displacement field unchanged.
/// For a divide the jumps are zero.
template <class Scalar = double>
struct merge_jumps {
    /// A 2- or 3-vector (the dimension of the cable; empty for a divide, whose jumps are zero).
    using space_vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 3, 1>;
    space_vector position;  ///< dq_d0 [m] (or [m/s], [m/s^2] for velocity / acceleration vectors)
    space_vector slope;     ///< dq_d1 [-] (or [1/s], [1/s^2])

    Scalar position_norm() const { return position.norm(); }  ///< |dq_d0|
    Scalar slope_norm() const { return slope.norm(); }        ///< |dq_d1|
};

/// The jumps a merge of two elements of lengths L1, L2 would cause, from the 6 Dim coordinates (12 in the
/// plane, 18 in space) of the left, middle (to be deleted) and right nodes [r_a; r_x,a; r_d; r_x,d; r_b; r_x,b].
/// Used by merge policies before any merge (THEORY.md section 4.4). Throws std::invalid_argument unless L1, L2 > 0
/// and finite.
template <class Scalar, int Size>
merge_jumps<Scalar> predict_merge_jumps(Scalar L1, Scalar L2, const Eigen::Matrix<Scalar, Size, 1>& three_nodes) {
    static_assert(Size == 12 || Size == 18,
                  "predict_merge_jumps: three nodes of 4 (planar) or 6 (spatial) coordinates");
    constexpr int Dim = Size / 6, node = 2 * Dim;
    require_positive(L1, "predict_merge_jumps", "L1", "m");
    require_positive(L2, "predict_merge_jumps", "L2", "m");
    Eigen::Matrix<Scalar, 2 * node, 1> merged;
    merged << three_nodes.template head<node>(), three_nodes.template tail<node>();
    const auto shape = hermite_shape(L1, L1 + L2);
    merge_jumps<Scalar> jumps;
    jumps.position = interpolate(shape.value, merged) - three_nodes.template segment<Dim>(node);
    jumps.slope = interpolate(shape.dx, merged) - three_nodes.template segment<Dim>(node + Dim);
    return jumps;
}

/// The coordinates [r_m; r_x,m] of the node that divides an element [r_a; r_x,a; r_b; r_x,b] of length L at
/// its centre, exact because the cubic is evaluated there (THEORY.md section 4.2; paper sect. 7.2.1):
///     r_m = (r_a + r_b)/2 + L/8 (r_x,a - r_x,b),   r_x,m = 3/(2L) (r_b - r_a) - (r_x,a + r_x,b)/4.
/// (e of 4 Dim coordinates, the node of 2 Dim).
template <class Scalar, class ElementVector>
Eigen::Matrix<Scalar, ElementVector::SizeAtCompileTime / 2, 1> midpoint_node(const ElementVector& e, Scalar L) {
    constexpr int Dim = ElementVector::SizeAtCompileTime / 4;
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    const space_vector r_a = e.template segment<Dim>(0), s_a = e.template segment<Dim>(Dim),
                       r_b = e.template segment<Dim>(2 * Dim), s_b = e.template segment<Dim>(3 * Dim);
    Eigen::Matrix<Scalar, 2 * Dim, 1> node;
    node.template head<Dim>() = (r_a + r_b) / 2 + L / 8 * (s_a - s_b);
    node.template tail<Dim>() = Scalar(3) / (2 * L) * (r_b - r_a) - (s_a + s_b) / 4;
    return node;
}

/// The coordinates [r(x); r_x(x)] of a node placed at x = xi L inside an element e of length L: the cubic and
/// its slope evaluated there (THEORY.md section 6.4). Exact for any xi in (0, 1): the cubic restricted to
/// [0, x] and [x, L] is two cubics with these nodal values, so the field is unchanged. At xi = 1/2 it equals
/// midpoint_node() (which is what divide-at-the-centre uses, to the bit).
template <class Scalar, class ElementVector>
Eigen::Matrix<Scalar, ElementVector::SizeAtCompileTime / 2, 1> split_node(const ElementVector& e, Scalar L, Scalar xi) {
    constexpr int Dim = ElementVector::SizeAtCompileTime / 4;
    const auto shape = hermite_shape(xi * L, L);
    Eigen::Matrix<Scalar, 2 * Dim, 1> node;
    node.template head<Dim>() = interpolate(shape.value, e);
    node.template tail<Dim>() = interpolate(shape.dx, e);
    return node;
}

namespace detail {
template <int NodeDofs, class Scalar>
void check_transfer(const mesh_change<Scalar>& change, mesh_action expected, Eigen::Index size, const char* who) {
    if (change.action != expected)
        throw std::invalid_argument(std::string(who) + ": the change is a " + to_string(change.action) +
                                    ", expected a " + to_string(expected));
    if (size != static_cast<Eigen::Index>(NodeDofs * change.old_node_count))
        throw std::invalid_argument(std::string(who) + ": vector has size " + std::to_string(size) + ", expected " +
                                    std::to_string(NodeDofs * change.old_node_count) + " (" + std::to_string(NodeDofs) +
                                    " x " + std::to_string(change.old_node_count) + " nodes of the old mesh)");
    // divide: the new node sits between old nodes node_index - 1 and node_index; merge: the deleted
    // node is interior. Either way 1 <= node_index <= old_node_count - (divide ? 1 : 2).
    const std::size_t last = change.old_node_count - (expected == mesh_action::divide ? 1 : 2);
    if (change.old_node_count < 2 || change.node_index < 1 || change.node_index > last)
        throw std::invalid_argument(std::string(who) + ": node index " + std::to_string(change.node_index) +
                                    " is not valid for a mesh of " + std::to_string(change.old_node_count) + " nodes");
    using std::isfinite;
    if (!(isfinite(change.x1 - change.x0) && change.x1 > change.x0))
        throw std::invalid_argument(std::string(who) + ": the change spans no positive length");
}
}  // namespace detail

/// After a divide: `old` with the new node's 2 Dim coordinates inserted at change.node_index: midpoint_node of
/// the divided element (L = change.x1 - change.x0) for a division at its centre, split_node at
/// xi = change.node_fraction() otherwise. Exact: the field the new mesh interpolates is the old one. Throws
/// std::invalid_argument if the change is not a divide or the size is not 2 Dim x old_node_count.
template <int Dim = 2, class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> transfer_divide(const mesh_change<Scalar>& change,
                                                         const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& old) {
    constexpr int node = 2 * Dim;
    detail::check_transfer<node>(change, mesh_action::divide, old.size(), "transfer_divide");
    const Eigen::Index at = static_cast<Eigen::Index>(node * change.node_index);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> out(old.size() + node);
    out.head(at) = old.head(at);
    const Scalar L = change.x1 - change.x0;
    const Eigen::Matrix<Scalar, 2 * node, 1> element = old.template segment<2 * node>(at - node);
    if (change.s_node == (change.x0 + change.x1) / 2)
        out.template segment<node>(at) = midpoint_node(element, L);
    else
        out.template segment<node>(at) = split_node(element, L, change.node_fraction());
    out.tail(old.size() - at) = old.tail(old.size() - at);
    return out;
}

/// After a merge: `old` without the deleted node's 2 Dim coordinates (old index change.node_index); the outer
/// nodes keep theirs (paper sect. 7.3.2). Not exact: the field changes by what merge_jumps_of() gives.
/// Throws std::invalid_argument if the change is not a merge or the size is not 2 Dim x old_node_count.
template <int Dim = 2, class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> transfer_merge(const mesh_change<Scalar>& change,
                                                        const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& old) {
    constexpr int node = 2 * Dim;
    detail::check_transfer<node>(change, mesh_action::merge, old.size(), "transfer_merge");
    const Eigen::Index at = static_cast<Eigen::Index>(node * change.node_index);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> out(old.size() - node);
    out.head(at) = old.head(at);
    out.tail(old.size() - at - node) = old.tail(old.size() - at - node);
    return out;
}

/// The jumps of a merge that has happened, from the old vector (q, or q_dot for the velocity jumps) and
/// the length L1 = s_d - x0 of the first element of the pair (change.s_node - change.x0). The merged
/// element has the length the mesh gives it, change.x1 - change.x0. Throws std::invalid_argument on a
/// wrong change, size, or L1 outside (0, x1 - x0).
template <int Dim = 2, class Scalar>
merge_jumps<Scalar> merge_jumps_of(const mesh_change<Scalar>& change,
                                   const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& old, Scalar L1) {
    constexpr int node = 2 * Dim;
    detail::check_transfer<node>(change, mesh_action::merge, old.size(), "merge_jumps_of");
    const Scalar L = change.x1 - change.x0;
    require_parameter(L1 > 0 && L1 < L, "merge_jumps_of", "L1", "in (0, x1 - x0)", L1, "m");
    const Eigen::Matrix<Scalar, 3 * node, 1> three =
        old.template segment<3 * node>(static_cast<Eigen::Index>(node * change.node_index) - node);
    return predict_merge_jumps(L1, L - L1, three);
}

/// The jumps of a merge that has happened, with L1 = change.s_node - change.x0 from the record.
template <int Dim = 2, class Scalar>
merge_jumps<Scalar> merge_jumps_of(const mesh_change<Scalar>& change,
                                   const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& old) {
    return merge_jumps_of<Dim>(change, old, change.s_node - change.x0);
}

/// Applies the transfer the change calls for (transfer_divide or transfer_merge) to q, q_dot and q_dd
/// in place. All three are checked before any is changed. The stepper's restart then makes q_dd and lambda
/// consistent on the new mesh (THEORY.md section 3.4); the transfer itself is exact for a divide.
template <int Dim = 2, class Scalar>
void transfer_state(const mesh_change<Scalar>& change, Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& q,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& q_dot, Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& q_dd) {
    const char* who = "transfer_state";
    detail::check_transfer<2 * Dim>(change, change.action, q.size(), who);
    detail::check_transfer<2 * Dim>(change, change.action, q_dot.size(), who);
    detail::check_transfer<2 * Dim>(change, change.action, q_dd.size(), who);
    if (change.action == mesh_action::divide) {
        q = transfer_divide<Dim>(change, q);
        q_dot = transfer_divide<Dim>(change, q_dot);
        q_dd = transfer_divide<Dim>(change, q_dd);
    } else {
        q = transfer_merge<Dim>(change, q);
        q_dot = transfer_merge<Dim>(change, q_dot);
        q_dd = transfer_merge<Dim>(change, q_dd);
    }
}

}  // namespace aancf
