#pragma once
/// @file line_mesh.hpp
/// A line mesh of cable elements with stable node identities (THEORY.md section 4.1).
///
/// Nodes are ordered along the cable by their material (reference arc-length) coordinate s; element i
/// joins nodes i and i + 1 and has reference length s_{i+1} - s_i. Each node keeps its id for life,
/// ids are never reused, and topology_version() grows with every change, so any cache built on the
/// mesh can tell that it is stale (as MFEM's Mesh::GetSequence).
///
///     aancf::line_mesh<double> mesh(3.0, 6);          // 6 equal elements on [0, 3] m
///     auto change = mesh.divide(0);                    // 7 elements, new node id 7 at s = 0.25
///     auto merged = mesh.merge(0);                     // back to 6 (node id 7 deleted)
///     mesh.divide(2, 0.25);                            // a node a quarter of the way along element 2
///     auto graded = aancf::line_mesh<double>::graded(3.0, 14, 1.1);  // each element 1.1 x the one before
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aancf/mesh/mesh_change.hpp"
#include "aancf/validation.hpp"

namespace aancf {

template <class Scalar = double>
class line_mesh {
public:
    struct node {
        std::size_t id;  ///< stable identity
        Scalar s;        ///< material coordinate [m]
    };

    /// `elements` equal elements on [0, length]. Throws std::invalid_argument for length <= 0 or elements < 1.
    line_mesh(Scalar length, int elements) {
        require_positive(length, "line_mesh", "length", "m");
        require_parameter(elements >= 1, "line_mesh", "elements", ">= 1", elements);
        for (int j = 0; j <= elements; ++j) nodes_.push_back({next_id_++, length * Scalar(j) / Scalar(elements)});
        nodes_.back().s = length;
    }

    /// Nodes at the given material coordinates (strictly increasing, at least two).
    explicit line_mesh(const std::vector<Scalar>& coordinates) {
        require_parameter(coordinates.size() >= 2, "line_mesh", "number of node coordinates", ">= 2",
                          coordinates.size());
        for (std::size_t j = 0; j < coordinates.size(); ++j) {
            using std::isfinite;
            require_parameter(isfinite(coordinates[j]), "line_mesh", "node coordinate", "finite", coordinates[j], "m");
            if (j > 0)
                require_parameter(coordinates[j] > coordinates[j - 1], "line_mesh", "node coordinates",
                                  "strictly increasing", coordinates[j], "m");
            nodes_.push_back({next_id_++, coordinates[j]});
        }
    }

    /// `elements` elements on [0, length] in geometric progression: element i + 1 is `ratio` times as long as
    /// element i (ratio > 1 grows away from the first node, ratio < 1 shrinks; ratio = 1 is uniform), so
    /// L_i = length ratio^i (ratio - 1) / (ratio^elements - 1). Throws std::invalid_argument for length <= 0,
    /// elements < 1 or a ratio that is not positive and finite.
    static line_mesh graded(Scalar length, int elements, Scalar ratio) {
        require_positive(length, "line_mesh::graded", "length", "m");
        require_parameter(elements >= 1, "line_mesh::graded", "elements", ">= 1", elements);
        require_positive(ratio, "line_mesh::graded", "ratio");
        using std::pow;
        std::vector<Scalar> s(static_cast<std::size_t>(elements) + 1, Scalar(0));
        // partial sums of ratio^i, normalised by the whole sum; for ratio = 1 this is j / elements exactly
        Scalar total = 0, term = 1;
        std::vector<Scalar> partial(static_cast<std::size_t>(elements) + 1, Scalar(0));
        for (int i = 0; i < elements; ++i) {
            total += term;
            partial[static_cast<std::size_t>(i) + 1] = total;
            term *= ratio;
        }
        for (int j = 1; j < elements; ++j)
            s[static_cast<std::size_t>(j)] = length * (partial[static_cast<std::size_t>(j)] / total);
        s.back() = length;
        for (int j = 1; j <= elements; ++j)
            require_parameter(s[static_cast<std::size_t>(j)] > s[static_cast<std::size_t>(j) - 1], "line_mesh::graded",
                              "ratio", "moderate enough that every element keeps a positive length", ratio);
        return line_mesh(s);
    }

    /// A mesh as it was saved (a checkpoint, docs/CHECKPOINT.md): its nodes with their ids, the next id to give and its
    /// topology version, so that ids and versions continue as they would have. Throws std::invalid_argument
    /// unless there are at least two nodes, their coordinates are finite and strictly increasing, and their
    /// ids are distinct and below next_id.
    static line_mesh restore(std::vector<node> nodes, std::size_t next_id, std::size_t topology_version) {
        require_parameter(nodes.size() >= 2, "line_mesh::restore", "number of nodes", ">= 2", nodes.size());
        std::vector<std::size_t> ids;
        for (std::size_t j = 0; j < nodes.size(); ++j) {
            using std::isfinite;
            require_parameter(isfinite(nodes[j].s), "line_mesh::restore", "node coordinate", "finite", nodes[j].s, "m");
            if (j > 0)
                require_parameter(nodes[j].s > nodes[j - 1].s, "line_mesh::restore", "node coordinates",
                                  "strictly increasing", nodes[j].s, "m");
            require_parameter(nodes[j].id < next_id, "line_mesh::restore", "node id", "below the next id", nodes[j].id);
            ids.push_back(nodes[j].id);
        }
        std::sort(ids.begin(), ids.end());
        require_parameter(std::adjacent_find(ids.begin(), ids.end()) == ids.end(), "line_mesh::restore", "node ids",
                          "distinct", nodes.size());
        line_mesh mesh;
        mesh.nodes_ = std::move(nodes);
        mesh.next_id_ = next_id;
        mesh.topology_version_ = topology_version;
        return mesh;
    }

    std::size_t node_count() const { return nodes_.size(); }
    std::size_t element_count() const { return nodes_.size() - 1; }
    const node& node_at(std::size_t j) const { return nodes_.at(j); }
    const std::vector<node>& nodes() const { return nodes_; }
    Scalar element_start(std::size_t i) const { return nodes_.at(i).s; }
    Scalar element_length(std::size_t i) const { return nodes_.at(i + 1).s - nodes_.at(i).s; }
    Scalar length() const { return nodes_.back().s - nodes_.front().s; }
    std::size_t topology_version() const { return topology_version_; }
    /// The id the next new node gets (ids are never reused).
    std::size_t next_id() const { return next_id_; }

    /// Index of the node with this id, if it still exists.
    std::optional<std::size_t> index_of(std::size_t id) const {
        for (std::size_t j = 0; j < nodes_.size(); ++j)
            if (nodes_[j].id == id) return j;
        return std::nullopt;
    }

    /// Index of the element that contains material coordinate s (the left one at a node).
    std::size_t element_containing(Scalar s) const {
        for (std::size_t i = 0; i + 1 < nodes_.size(); ++i)
            if (s <= nodes_[i + 1].s) return i;
        return element_count() - 1;
    }

    /// Divides element i at the fraction xi of its length (default: its centre), a new node at index i + 1 and
    /// material coordinate s_i + xi L_i. Throws std::invalid_argument unless 0 < xi < 1 and the new node lies
    /// strictly between the element's nodes in floating point.
    mesh_change<Scalar> divide(std::size_t i, Scalar xi = Scalar(0.5)) {
        check_element(i, "divide");
        require_parameter(is_finite(xi) && xi > 0 && xi < 1, "line_mesh::divide", "xi", "in (0, 1)", xi);
        const Scalar x0 = nodes_[i].s, x1 = nodes_[i + 1].s;
        // the centre as (x0 + x1) / 2, as it always was, so that bisection meshes stay exactly dyadic
        const Scalar s_new = xi == Scalar(0.5) ? (x0 + x1) / 2 : x0 + xi * (x1 - x0);
        require_parameter(s_new > x0 && s_new < x1, "line_mesh::divide", "xi",
                          "far enough from 0 and 1 to give a new node strictly inside the element", xi);
        const std::size_t id = next_id_++;
        nodes_.insert(nodes_.begin() + static_cast<std::ptrdiff_t>(i + 1), node{id, s_new});
        ++topology_version_;
        return {mesh_action::divide, i, i + 1, id, x0, x1, nodes_.size() - 1, nodes_.size(), topology_version_, s_new};
    }

    /// Merges elements i and i + 1 by deleting their common node (old index i + 1); the outer nodes stay.
    mesh_change<Scalar> merge(std::size_t i) {
        check_element(i, "merge");
        if (i + 2 >= nodes_.size())
            throw std::out_of_range("line_mesh::merge: element " + std::to_string(i) + " has no right neighbour (" +
                                    std::to_string(element_count()) + " elements)");
        const Scalar x0 = nodes_[i].s, x1 = nodes_[i + 2].s, s_deleted = nodes_[i + 1].s;
        const std::size_t id = nodes_[i + 1].id;
        nodes_.erase(nodes_.begin() + static_cast<std::ptrdiff_t>(i + 1));
        ++topology_version_;
        return {mesh_action::merge, i,        i + 1, id, x0, x1, nodes_.size() + 1, nodes_.size(),
                topology_version_,  s_deleted};
    }

    /// Moves the first (at_start) or the last node to material coordinate s, which must lie strictly beyond its
    /// neighbour (and be finite): the end of a cable whose length changes at a winch (model/winch.hpp). Ids and
    /// the topology version stay (the pattern of the problem does not change). Throws std::invalid_argument
    /// naming s otherwise.
    void move_end(bool at_start, Scalar s) {
        const std::size_t end = at_start ? 0 : nodes_.size() - 1, neighbour = at_start ? 1 : nodes_.size() - 2;
        const bool beyond = at_start ? s < nodes_[neighbour].s : s > nodes_[neighbour].s;
        require_parameter(is_finite(s) && beyond, "line_mesh::move_end", "s",
                          "finite and strictly beyond the neighbouring node (an element of positive length)", s, "m");
        nodes_[end].s = s;
    }

private:
    line_mesh() = default;

    void check_element(std::size_t i, const char* what) const {
        if (i + 1 >= nodes_.size())
            throw std::out_of_range(std::string("line_mesh::") + what + ": element " + std::to_string(i) +
                                    " does not exist (" + std::to_string(element_count()) + " elements)");
    }

    std::vector<node> nodes_;
    std::size_t next_id_ = 0;
    std::size_t topology_version_ = 0;
};

}  // namespace aancf
