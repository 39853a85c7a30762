#pragma once
/// @file chain_assembler.hpp
/// The assembly of a chain of cable elements into the iteration matrix: its sparsity pattern, the scatter of
/// element blocks into it, and the mass blocks that elements of equal length share.
///
/// Node j's coordinates [r_j; r_x,j] are q(n j .. n j + n - 1), n = node_dofs = 2 Dim, nodes ordered along the
/// cable, so element i reads the contiguous q(n i .. n i + 2n - 1) and the iteration matrix is block
/// tridiagonal in n x n node blocks. Its pattern is that chain (all of it, or its upper triangle for symmetric
/// solvers): column col (of node J = col / n) holds the rows of nodes J - 1, J (and J + 1 in the whole
/// pattern), ascending; in the upper triangle only those up to col. The scatter of an element's block is
/// computed from the column starts (no map is stored), and each Newton iteration refills values in place.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace aancf {

template <class Scalar, int Dim>
class chain_assembler {
public:
    static constexpr int node_dofs = 2 * Dim;
    static constexpr int element_dofs = 4 * Dim;
    using sparse_matrix = Eigen::SparseMatrix<Scalar>;
    using storage_index = typename sparse_matrix::StorageIndex;
    using vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
    using mass_block = Eigen::Matrix<Scalar, 4, 4>;

    // --- the chain pattern ---------------------------------------------------------------------------
    static Eigen::Index column_first_row(Eigen::Index col) {
        return node_dofs * std::max<Eigen::Index>(col / node_dofs - 1, 0);
    }
    static Eigen::Index full_nonzeros(Eigen::Index nodes) { return node_dofs * node_dofs * (3 * nodes - 2); }
    static Eigen::Index upper_nonzeros(Eigen::Index nodes) {
        return node_dofs * node_dofs * (nodes - 1) + node_dofs * (node_dofs + 1) / 2 * nodes;
    }
    /// The value index of (row, col) in a chain pattern with the column starts `outer`.
    static Eigen::Index chain_slot(const storage_index* outer, Eigen::Index row, Eigen::Index col) {
        return outer[col] + (row - column_first_row(col));
    }
    /// The value index of (row, col) in any compressed matrix; throws std::logic_error if it is not stored.
    static Eigen::Index slot_of(const sparse_matrix& m, Eigen::Index row, Eigen::Index col) {
        const auto* begin = m.innerIndexPtr() + m.outerIndexPtr()[col];
        const auto* end = m.innerIndexPtr() + m.outerIndexPtr()[col + 1];
        const auto* found = std::lower_bound(begin, end, static_cast<storage_index>(row));
        if (found == end || *found != row) throw std::logic_error("cable_problem: entry outside the pattern");
        return static_cast<Eigen::Index>(found - m.innerIndexPtr());
    }

    /// The chain pattern of `nodes` nodes, whole or (upper_triangle_only) its upper triangle, values zero.
    static sparse_matrix pattern(Eigen::Index nodes, bool upper_triangle_only) {
        const Eigen::Index n = node_dofs * nodes;
        sparse_matrix pattern(n, n);
        pattern.reserve(upper_triangle_only ? upper_nonzeros(nodes) : full_nonzeros(nodes));
        // column by column: the rows of the previous, own and (full only) next node, ascending
        std::vector<storage_index> outer(static_cast<std::size_t>(n + 1), 0);
        for (Eigen::Index col = 0; col < n; ++col) {
            const Eigen::Index first = column_first_row(col);
            const Eigen::Index last =
                upper_triangle_only ? col : std::min(n - 1, node_dofs * (col / node_dofs) + 2 * node_dofs - 1);
            outer[static_cast<std::size_t>(col + 1)] =
                outer[static_cast<std::size_t>(col)] + static_cast<storage_index>(last - first + 1);
        }
        pattern.resizeNonZeros(outer.back());
        std::copy(outer.begin(), outer.end(), pattern.outerIndexPtr());
        for (Eigen::Index col = 0; col < n; ++col)
            for (auto k = outer[static_cast<std::size_t>(col)]; k < outer[static_cast<std::size_t>(col + 1)]; ++k) {
                pattern.innerIndexPtr()[k] =
                    static_cast<storage_index>(column_first_row(col) + (k - outer[static_cast<std::size_t>(col)]));
                pattern.valuePtr()[k] = Scalar(0);
            }
        return pattern;
    }

    /// The symmetric part of element i's block into A (its upper triangle only if `upper`, else whole).
    template <class Block>
    static void scatter_symmetric(std::size_t i, const Block& Ae, bool upper, sparse_matrix& A) {
        const auto* outer = A.outerIndexPtr();
        Scalar* values = A.valuePtr();
        const Eigen::Index base = static_cast<Eigen::Index>(node_dofs * i);
        for (int c = 0; c < element_dofs; ++c) {
            Scalar* column = values + chain_slot(outer, base, base + c);
            for (int r = 0; r <= c; ++r) column[r] += (Ae(r, c) + Ae(c, r)) / 2;
            if (!upper)
                for (int r = c + 1; r < element_dofs; ++r) column[r] += (Ae(r, c) + Ae(c, r)) / 2;
        }
    }
    /// Element i's block into A: its upper triangle (as the element's symmetric kernel fills it) into the
    /// upper pattern, or the whole block into the whole pattern.
    template <class Block>
    static void scatter(std::size_t i, const Block& Ae, sparse_matrix& A, bool upper = false) {
        const auto* outer = A.outerIndexPtr();
        Scalar* values = A.valuePtr();
        const Eigen::Index base = static_cast<Eigen::Index>(node_dofs * i);
        for (int c = 0; c < element_dofs; ++c) {
            Scalar* column = values + chain_slot(outer, base, base + c);
            for (int r = 0; r < (upper ? c + 1 : element_dofs); ++r) column[r] += Ae(r, c);
        }
    }

    /// A node's block K (node_dofs x node_dofs, times `scale`) into node j's diagonal block of A: its symmetric
    /// part if `symmetric`, its upper triangle only if `upper`.
    template <class Block>
    static void scatter_node_block(std::size_t j, const Block& K, Scalar scale, bool symmetric, bool upper,
                                   sparse_matrix& A) {
        const auto* outer = A.outerIndexPtr();
        Scalar* values = A.valuePtr();
        const Eigen::Index base = static_cast<Eigen::Index>(node_dofs * j);
        for (int c = 0; c < node_dofs; ++c) {
            Scalar* column = values + chain_slot(outer, base, base + c);
            for (int r = 0; r < (upper ? c + 1 : node_dofs); ++r)
                column[r] += scale * (symmetric ? (K(r, c) + K(c, r)) / 2 : K(r, c));
        }
    }

    // --- the mass blocks -----------------------------------------------------------------------------
    /// The distinct scalar 4 x 4 factors of the elements' M_e = m_e (x) I_Dim, and which is each element's:
    /// elements of equal length and section share one (a uniform mesh has one, a mesh made by division a
    /// few), so that mass_times(), which runs in every Newton iteration, reads 4 B per element where a block
    /// per element took 128.
    void clear_masses() {
        mass_blocks_.clear();
        element_mass_block_index_.clear();
        own_block_ = no_block;
    }
    /// Appends the next element's mass matrix M_e (4 Dim x 4 Dim).
    template <class Matrix>
    void add_element_mass_matrix(const Matrix& Me) {
        mass_block block;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) block(r, c) = Me(Dim * r, Dim * c);
        element_mass_block_index_.push_back(mass_block_index(block));
    }
    /// Gives element i (already added) a mass block of its own with M_e, shared with no other element, which later
    /// calls for the same element overwrite in place: the element at a winch, whose length changes with time
    /// (model/winch.hpp). One element at a time has one; clear_masses() drops it.
    template <class Matrix>
    void set_own_element_mass_matrix(std::size_t i, const Matrix& Me) {
        mass_block block;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) block(r, c) = Me(Dim * r, Dim * c);
        if (own_block_ == no_block || own_block_element_ != i) {
            mass_blocks_.push_back(block);
            own_block_ = static_cast<std::uint32_t>(mass_blocks_.size() - 1);
            own_block_element_ = i;
            element_mass_block_index_.at(i) = own_block_;
        } else {
            mass_blocks_[own_block_] = block;
        }
    }
    const mass_block& element_mass_block(std::size_t i) const { return mass_blocks_[element_mass_block_index_[i]]; }
    std::size_t distinct_mass_blocks() const { return mass_blocks_.size(); }

    /// Ae += c_M M_e (M_e = m_e (x) I_dim, THEORY.md section 1).
    template <class Block>
    void add_element_mass(std::size_t i, Scalar c_M, Block& Ae) const {
        const auto& m = element_mass_block(i);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) {
                const Scalar v = c_M * m(r, c);
                for (int d = 0; d < Dim; ++d) Ae(Dim * r + d, Dim * c + d) += v;
            }
    }
    /// out += M_elements v, element by element (a 4 x 4 block per direction), which is several times cheaper
    /// than a general sparse product.
    void add_element_mass_times(const vector& v, vector& out) const {
        for (std::size_t i = 0; i < element_mass_block_index_.size(); ++i) {
            const Eigen::Map<const Eigen::Matrix<Scalar, Dim, 4>> nodal(v.data() + node_dofs * i);
            Eigen::Map<Eigen::Matrix<Scalar, Dim, 4>> result(out.data() + node_dofs * i);
            result.noalias() += nodal * element_mass_block(i);  // (M_e (x) I2) e = E m_e (m_e symmetric)
        }
    }
    /// A += c_M M_elements in a chain pattern (whole or upper), with `Block` the elements' matrix type.
    template <class Block>
    void add_element_masses(Scalar c_M, bool upper, sparse_matrix& A) const {
        Block Me;
        for (std::size_t i = 0; i < element_mass_block_index_.size(); ++i) {
            Me.setZero();
            add_element_mass(i, c_M, Me);
            scatter_symmetric(i, Me, upper, A);
        }
    }
    /// A(node j's position rows) += c_M m on the diagonal (a point mass m on node index j).
    static void add_point_mass(std::size_t j, Scalar c_M, Scalar m, sparse_matrix& A) {
        const Eigen::Index base = static_cast<Eigen::Index>(node_dofs * j);
        for (Eigen::Index d = 0; d < Dim; ++d)
            A.valuePtr()[chain_slot(A.outerIndexPtr(), base + d, base + d)] += c_M * m;
    }

private:
    /// The index of `block` in mass_blocks_, which it joins if it is not there: looked for among the first
    /// 64 distinct blocks and the last one (a mesh with more distinct lengths, a graded one, shares less).
    std::uint32_t mass_block_index(const mass_block& block) {
        const std::size_t searched = std::min<std::size_t>(mass_blocks_.size(), 64);
        for (std::size_t k = 0; k < searched; ++k)
            if (mass_blocks_[k] == block) return static_cast<std::uint32_t>(k);
        if (mass_blocks_.size() > searched && mass_blocks_.back() == block)
            return static_cast<std::uint32_t>(mass_blocks_.size() - 1);
        mass_blocks_.push_back(block);
        return static_cast<std::uint32_t>(mass_blocks_.size() - 1);
    }

    std::vector<mass_block> mass_blocks_;
    std::vector<std::uint32_t> element_mass_block_index_;
    static constexpr std::uint32_t no_block = static_cast<std::uint32_t>(-1);
    std::uint32_t own_block_ = no_block;  ///< the block of set_own_element_mass_matrix, if any
    std::size_t own_block_element_ = 0;
};

}  // namespace aancf
