#pragma once
/// @file mesh_change.hpp
/// The record of one topology change of a line mesh (THEORY.md section 4.1): what every state transfer,
/// cache and event log reads. Old and new node indices are positions along the cable (x = 0 first).
#include <cstddef>
#include <optional>

namespace aancf {

enum class mesh_action { divide, merge };

inline const char* to_string(mesh_action action) { return action == mesh_action::divide ? "divide" : "merge"; }

/// One divide or merge. For a divide of element i, the new node is inserted at index i + 1 of the new
/// mesh; for a merge of elements i, i + 1, the node at old index i + 1 is deleted.
template <class Scalar>
struct mesh_change {
    mesh_action action;
    std::size_t element;     ///< divide: the element divided; merge: the first element of the pair (old indices)
    std::size_t node_index;  ///< divide: index of the new node (new mesh); merge: index of the deleted node (old mesh)
    std::size_t node_id;     ///< the stable id of the new or deleted node
    Scalar x0;               ///< material coordinate where the element(s) concerned start [m]
    Scalar x1;               ///< material coordinate where they end [m]
    std::size_t old_node_count;
    std::size_t new_node_count;
    std::size_t topology_version;  ///< the mesh's topology_version() after the change
    Scalar s_node;                 ///< material coordinate of the new or deleted node [m]

    /// Where the node lies along the element(s) concerned, (s_node - x0) / (x1 - x0): the ratio of a divide
    /// (0.5 at the centre), or L1 / (L1 + L2) of a merged pair.
    Scalar node_fraction() const { return (s_node - x0) / (x1 - x0); }

    /// Where old node j is in the new mesh; empty for the deleted node of a merge.
    std::optional<std::size_t> new_index_of_old_node(std::size_t j) const {
        if (j < node_index) return j;
        if (action == mesh_action::divide) return j + 1;
        if (j == node_index) return std::nullopt;
        return j - 1;
    }
};

}  // namespace aancf
