#pragma once
/// @file constraint_rows.hpp
/// The rows of the constraints in Phi(q, t) and its Jacobian Phi_q: each constraint's first row, the nodes it
/// reads, and where each entry of its local Jacobian goes in the sparse Phi_q (its pattern is fixed per
/// topology), so that evaluation gathers the nodes' coordinates, calls the constraint and scatters its result.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "aancf/assembly/chain_assembler.hpp"
#include "aancf/assembly/model_check.hpp"
#include "aancf/model/constraints.hpp"

namespace aancf {

template <class Scalar, int NodeDofs>
class constraint_rows {
public:
    using vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
    using sparse_matrix = Eigen::SparseMatrix<Scalar>;

    /// The rows of `constraints` on a cable of `dofs` coordinates; node_index(id, name) is the index in the
    /// mesh of the node with that id (throwing, naming the constraint, if there is none).
    template <class NodeIndex>
    void rebuild(const std::vector<node_constraint<Scalar>>& constraints, Eigen::Index dofs, NodeIndex&& node_index) {
        blocks_.clear();
        std::vector<Eigen::Triplet<Scalar>> jacobian_entries;
        Eigen::Index row = 0;
        for (const auto& c : constraints) {
            block b{row, {}, {}};
            for (std::size_t id : c.node_ids) b.node_indices.push_back(node_index(id, c.name.c_str()));
            for (std::size_t k = 0; k < b.node_indices.size(); ++k)
                for (int d = 0; d < NodeDofs; ++d)
                    for (int r = 0; r < c.rows; ++r)
                        jacobian_entries.emplace_back(row + r, NodeDofs * b.node_indices[k] + d, Scalar(0));
            blocks_.push_back(std::move(b));
            row += c.rows;
        }
        rows_ = row;
        pattern_.resize(rows_, dofs);
        pattern_.setFromTriplets(jacobian_entries.begin(), jacobian_entries.end());
        pattern_.makeCompressed();
        for (std::size_t ci = 0; ci < constraints.size(); ++ci) {
            auto& b = blocks_[ci];
            for (std::size_t k = 0; k < b.node_indices.size(); ++k)
                for (int d = 0; d < NodeDofs; ++d)
                    for (int r = 0; r < constraints[ci].rows; ++r)
                        b.slots.push_back(chain_assembler<Scalar, NodeDofs / 2>::slot_of(
                            pattern_, b.row + r, NodeDofs * b.node_indices[k] + d));
        }
    }

    Eigen::Index rows() const { return rows_; }
    const sparse_matrix& pattern() const { return pattern_; }

    /// Phi(q, t) and Phi_q (refilled in a matrix with pattern()).
    void evaluate(const std::vector<node_constraint<Scalar>>& constraints, Scalar t, const vector& q, vector& phi,
                  sparse_matrix& jacobian) const {
        phi.resize(rows_);
        if (jacobian.nonZeros() != pattern_.nonZeros() || jacobian.cols() != pattern_.cols())
            throw std::invalid_argument("cable_problem: constraint Jacobian does not have the current pattern");
        Scalar* values = jacobian.valuePtr();
        for (std::size_t c = 0; c < constraints.size(); ++c) {
            const auto& b = blocks_[c];
            gather(b.node_indices, q, local_x_);
            constraints[c].evaluate(t, local_x_, local_phi_, local_jacobian_);
            check_constraint_shape(constraints[c], NodeDofs, local_phi_, &local_jacobian_, "evaluate");
            phi.segment(b.row, constraints[c].rows) = local_phi_;
            const Eigen::Index local_cols = local_jacobian_.cols();
            for (Eigen::Index lc = 0; lc < local_cols; ++lc)
                for (int lr = 0; lr < constraints[c].rows; ++lr)
                    values[b.slots[lc * constraints[c].rows + lr]] = local_jacobian_(lr, lc);
        }
    }

    /// gamma with Phi_q q_dd = gamma: -(Phi_q q_dot)_q q_dot - 2 Phi_qt q_dot - Phi_tt.
    void acceleration_rhs(const std::vector<node_constraint<Scalar>>& constraints, Scalar t, const vector& q,
                          const vector& q_dot, vector& gamma) const {
        gamma.resize(rows_);
        for (std::size_t c = 0; c < constraints.size(); ++c) {
            const auto& b = blocks_[c];
            gather(b.node_indices, q, local_x_);
            gather(b.node_indices, q_dot, local_x_dot_);
            constraints[c].acceleration_rhs(t, local_x_, local_x_dot_, local_phi_);
            check_constraint_shape(constraints[c], NodeDofs, local_phi_, nullptr, "acceleration_rhs");
            gamma.segment(b.row, constraints[c].rows) = local_phi_;
        }
    }

private:
    struct block {
        Eigen::Index row;
        std::vector<std::size_t> node_indices;
        std::vector<Eigen::Index> slots;  ///< local (row, col) column-major -> Jacobian value index
    };

    static void gather(const std::vector<std::size_t>& nodes, const vector& q, vector& x) {
        x.resize(static_cast<Eigen::Index>(NodeDofs * nodes.size()));
        for (std::size_t k = 0; k < nodes.size(); ++k)
            x.template segment<NodeDofs>(NodeDofs * k) = q.template segment<NodeDofs>(NodeDofs * nodes[k]);
    }

    std::vector<block> blocks_;
    Eigen::Index rows_ = 0;
    sparse_matrix pattern_;
    mutable vector local_x_, local_x_dot_, local_phi_;
    mutable typename node_constraint<Scalar>::matrix local_jacobian_;
};

}  // namespace aancf
