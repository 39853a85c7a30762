#pragma once
/// @file modal.hpp
/// Natural frequencies and mode shapes of a constrained cable about a configuration q (the reference, a
/// static equilibrium or any state; THEORY.md section 8.2):
///
///     K v = omega^2 M v,   Phi_q v = 0,
///
/// with K = -dQ/dq at (q, q_dot = 0) (the elastic and geometric stiffness, so a pre-stress shows in the
/// frequencies; its symmetric part, should follower loads make it non-symmetric) and the consistent mass M (M(q)
/// with a fluid's added mass at q, where the problem has one: mass_matrix(q)).
/// The supports are eliminated with a null-space basis Z of Phi_q (v = Z y): the columns of the identity for
/// the coordinates no constraint touches, and an orthonormal basis of the null space of the constraint rows
/// on the coordinates they touch (a dense QR of that small block). The reduced pencil Z^T K Z, Z^T M Z is solved
/// by an eigensolver policy:
///   dense_modal_eigensolver     Eigen's GeneralizedSelfAdjointEigenSolver (all modes; small systems)
///   spectra_modal_eigensolver   Spectra's shift-and-invert Lanczos (analysis/modal_spectra.hpp, opt-in
///                               aancf::spectra), the lowest few modes of large systems
///   automatic_modal_eigensolver (modal_spectra.hpp) dense up to options.dense_limit reduced DOFs, Spectra above.
/// Modes with omega^2 <= options.rigid_body_tolerance * s, s = max_i (Kr_ii / Mr_ii) (an upper estimate of the
/// largest eigenvalue, the same for every policy), are rigid-body modes (or mechanisms, e.g. of a slack pure
/// cable): they are counted and returned apart, never as frequencies. The default 1e-12 lies four orders
/// above the round-off of a zero eigenvalue (~1e-16 s) and far below the lowest elastic mode of the cables
/// tested (~1e-7 s for a free-free 1 m steel cable on 32 elements).
///
///     auto modes = aancf::modal_analysis(cable, q, {3});          // the lowest 3 elastic modes
///     modes.frequencies;        // omega [rad/s], ascending, rigid-body modes excluded
///     modes.rigid_body_modes;   // their count (3 for a free planar cable)
///     modes.shapes.col(0);      // the first mode in full coordinates, M-normalised (v^T M v = 1)
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "aancf/integrator/dae_problem.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// Options of modal_analysis (a scenario's [analysis] table for type = "modes": count).
struct modal_options {
    int count = 3;                        ///< elastic modes wanted (>= 1); fewer are returned if the system has fewer
    double rigid_body_tolerance = 1e-12;  ///< relative, see the file comment (> 0)
    double time = 0;                      ///< t [s] at which K and Phi_q are evaluated
    Eigen::Index dense_limit = 800;       ///< automatic_modal_eigensolver: dense up to this many reduced DOFs

    void validate() const {
        require_parameter(count >= 1, "modal_options", "count", ">= 1", count);
        require_positive(rigid_body_tolerance, "modal_options", "rigid_body_tolerance");
        require_parameter(std::isfinite(time), "modal_options", "time", "finite", time, "s");
        require_parameter(dense_limit >= 1, "modal_options", "dense_limit", ">= 1", dense_limit);
    }
};

/// The modes found.
struct modal_result {
    std::vector<double> frequencies;    ///< omega [rad/s] of the elastic modes, ascending
    Eigen::MatrixXd shapes;             ///< dofs x frequencies.size(), M-normalised, in full coordinates
    int rigid_body_modes = 0;           ///< modes with omega ~ 0 (rigid-body motions, mechanisms)
    Eigen::MatrixXd rigid_body_shapes;  ///< their shapes (a basis, M-orthonormal)
    Eigen::Index reduced_dofs = 0;      ///< dofs - rank(Phi_q)
    double eigenvalue_scale = 0;        ///< s of the rigid-body test [1/s^2]
    std::string method;                 ///< "dense" or "spectra"
};

/// The lowest eigenpairs of K x = lambda M x (both symmetric, M positive definite), ascending.
struct eigen_pairs {
    Eigen::VectorXd values;
    Eigen::MatrixXd vectors;  ///< M-orthonormal columns
};

/// The shift below every eigenvalue used by both eigensolvers: sigma = -1e-8 s, s = max_i K_ii / M_ii (so
/// K - sigma M is positive definite even with rigid-body modes, and close to zero next to the lowest modes).
template <class SparseMatrix>
double modal_shift(const SparseMatrix& K, const SparseMatrix& M) {
    double scale = 0;
    for (Eigen::Index j = 0; j < K.rows(); ++j) scale = std::max(scale, std::abs(K.coeff(j, j)) / M.coeff(j, j));
    return -1e-8 * (scale > 0 ? scale : 1.0);
}

/// Eigen's dense generalized solver on the inverted pencil M v = mu (K - sigma M) v, lambda = sigma + 1/mu: all
/// pairs. Inverted, as Spectra's shift-and-invert: the lowest modes are the largest mu and so keep their
/// relative accuracy. The direct pencil K v = lambda M v loses it: its round-off is eps times the largest
/// eigenvalue, the axial modes' ~EA / (rho A h^2), which for a slender cable is 1e-8 of the first bending
/// frequency (measured on 64 elements: 3e-8 relative on omega_1).
struct dense_modal_eigensolver {
    static constexpr const char* name = "dense";
    /// `wanted` is a lower bound of the pairs the caller needs; the dense solver gives them all.
    /// (A template, like the other eigensolvers' lowest(), only so that a translation unit which includes this
    /// header but runs no modal analysis does not compile the eigensolver: measured, that was 5 s per file.)
    template <class SparseMatrix = Eigen::SparseMatrix<double>>
    eigen_pairs lowest(const SparseMatrix& K, const SparseMatrix& M, Eigen::Index wanted, const modal_options&,
                       std::string& method) const {
        using dense_matrix = Eigen::Matrix<typename SparseMatrix::Scalar, Eigen::Dynamic, Eigen::Dynamic>;
        (void)wanted;
        method = name;
        const double sigma = modal_shift(K, M);
        const dense_matrix Md(M), shifted = dense_matrix(K) - sigma * Md;
        Eigen::GeneralizedSelfAdjointEigenSolver<dense_matrix> solver(Md, shifted,
                                                                      Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
        if (solver.info() != Eigen::Success)
            throw std::runtime_error(
                "modal_analysis (dense): the generalized eigensolver failed (K - sigma M is not "
                "positive definite: a negative stiffness, i.e. an unstable configuration?)");
        const Eigen::Index n = K.rows();
        eigen_pairs out;
        out.values.resize(n);
        out.vectors.resize(n, n);
        for (Eigen::Index k = 0; k < n; ++k) {  // mu ascending -> lambda descending: reverse
            const Eigen::Index source = n - 1 - k;
            out.values(k) = sigma + 1 / solver.eigenvalues()(source);
            const Eigen::VectorXd v = solver.eigenvectors().col(source);
            out.vectors.col(k) = v / std::sqrt(v.dot(Md * v));
        }
        return out;
    }
};

namespace detail {
/// An orthonormal basis Z of the null space of the constraint Jacobian G (m x n), sparse: identity columns for
/// the coordinates G does not touch, a dense null-space block on those it touches. Also gives rank(G).
/// (A template only so that it is compiled where it is used.)
template <class SparseMatrix>
SparseMatrix constraint_null_space(const SparseMatrix& G, double rank_tolerance, Eigen::Index& rank) {
    using dense_matrix = Eigen::Matrix<typename SparseMatrix::Scalar, Eigen::Dynamic, Eigen::Dynamic>;
    const Eigen::Index n = G.cols();
    std::vector<Eigen::Index> touched;
    for (Eigen::Index c = 0; c < G.outerSize(); ++c)
        for (typename SparseMatrix::InnerIterator it(G, c); it; ++it)
            if (it.value() != 0) {
                touched.push_back(c);
                break;
            }
    std::vector<Eigen::Triplet<double>> entries;
    std::vector<bool> is_touched(static_cast<std::size_t>(n), false);
    for (Eigen::Index c : touched) is_touched[static_cast<std::size_t>(c)] = true;
    Eigen::Index column = 0;
    for (Eigen::Index j = 0; j < n; ++j)
        if (!is_touched[static_cast<std::size_t>(j)]) entries.emplace_back(j, column++, 1.0);
    rank = 0;
    if (!touched.empty()) {
        const dense_matrix dense(G);
        dense_matrix block(G.rows(), static_cast<Eigen::Index>(touched.size()));
        for (std::size_t k = 0; k < touched.size(); ++k)
            block.col(static_cast<Eigen::Index>(k)) = dense.col(touched[k]);
        // full QR of block^T (t x m): its last t - rank columns of Q span null(block)
        Eigen::ColPivHouseholderQR<dense_matrix> qr(block.transpose());
        qr.setThreshold(rank_tolerance);
        rank = qr.rank();
        const dense_matrix Q = qr.householderQ();
        for (Eigen::Index k = rank; k < Q.cols(); ++k) {
            for (std::size_t r = 0; r < touched.size(); ++r) {
                const double value = Q(static_cast<Eigen::Index>(r), k);
                if (value != 0) entries.emplace_back(touched[r], column, value);
            }
            ++column;
        }
    }
    SparseMatrix Z(n, column);
    Z.setFromTriplets(entries.begin(), entries.end());
    Z.makeCompressed();
    return Z;
}
}  // namespace detail

/// The modes of `problem` about configuration q; see the file comment. Throws std::invalid_argument for a q of
/// the wrong size or not finite, std::runtime_error if the eigensolver fails.
template <class Eigensolver = dense_modal_eigensolver, class Problem>
modal_result modal_analysis(const Problem& problem, const Eigen::VectorXd& q, const modal_options& options = {},
                            const Eigensolver& eigensolver = {}) {
    options.validate();
    const Eigen::Index n = problem.dofs();
    if (q.size() != n)
        throw std::invalid_argument("modal_analysis: q has size " + std::to_string(q.size()) + ", expected " +
                                    std::to_string(n));
    if (!q.allFinite()) throw std::invalid_argument("modal_analysis: q contains NaN or infinity");
    using sparse_matrix = Eigen::SparseMatrix<double>;
    sparse_matrix K = problem.iteration_matrix_pattern(), G = problem.constraint_jacobian_pattern();
    Eigen::VectorXd forces, phi;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    problem.forces_and_iteration_matrix(options.time, q, zero, 0.0, 0.0, 1.0, true, forces, K);
    problem.constraints(options.time, q, phi, G);
    const sparse_matrix K_symmetric = (sparse_matrix(K.transpose()) + K) / 2;

    modal_result result;
    Eigen::Index rank = 0;
    const sparse_matrix Z = detail::constraint_null_space(G, 1e-10, rank);
    if (rank < G.rows())
        throw std::invalid_argument("modal_analysis: the constraint Jacobian has rank " + std::to_string(rank) + " < " +
                                    std::to_string(G.rows()) +
                                    " rows (redundant supports; cable_problem::check_model "
                                    "names them)");
    const sparse_matrix Zt = Z.transpose();
    sparse_matrix M;
    if constexpr (detail::has_configuration_mass_matrix<Problem>::value)
        M = problem.mass_matrix(q);  // with a fluid's added mass at q (THEORY.md section 10.6)
    else
        M = problem.mass_matrix();
    const sparse_matrix Kr = Zt * K_symmetric * Z, Mr = Zt * M * Z;
    result.reduced_dofs = Z.cols();
    double scale = 0;
    for (Eigen::Index j = 0; j < Kr.rows(); ++j) scale = std::max(scale, std::abs(Kr.coeff(j, j)) / Mr.coeff(j, j));
    result.eigenvalue_scale = scale;
    const double threshold = options.rigid_body_tolerance * scale;

    // ask for the wanted elastic modes plus the rigid ones (3 for a free planar body); more if needed
    Eigen::Index wanted = std::min<Eigen::Index>(options.count + 3, result.reduced_dofs);
    eigen_pairs pairs;
    for (;;) {
        pairs = eigensolver.lowest(Kr, Mr, wanted, options, result.method);
        Eigen::Index rigid = 0;
        for (Eigen::Index k = 0; k < pairs.values.size(); ++k)
            if (pairs.values(k) <= threshold) ++rigid;
        const bool all = pairs.values.size() >= result.reduced_dofs;
        if (all || pairs.values.size() - rigid >= options.count) break;
        wanted = std::min<Eigen::Index>(result.reduced_dofs, rigid + options.count + 3);
    }
    std::vector<Eigen::Index> elastic, rigid;
    for (Eigen::Index k = 0; k < pairs.values.size(); ++k)
        (pairs.values(k) <= threshold ? rigid : elastic).push_back(k);
    result.rigid_body_modes = static_cast<int>(rigid.size());
    const Eigen::Index kept = std::min<Eigen::Index>(options.count, static_cast<Eigen::Index>(elastic.size()));
    result.shapes.resize(n, kept);
    for (Eigen::Index k = 0; k < kept; ++k) {
        const Eigen::Index index = elastic[static_cast<std::size_t>(k)];
        result.frequencies.push_back(std::sqrt(pairs.values(index)));
        result.shapes.col(k) = Z * pairs.vectors.col(index);
    }
    result.rigid_body_shapes.resize(n, static_cast<Eigen::Index>(rigid.size()));
    for (std::size_t k = 0; k < rigid.size(); ++k)
        result.rigid_body_shapes.col(static_cast<Eigen::Index>(k)) = Z * pairs.vectors.col(rigid[k]);
    return result;
}

}  // namespace aancf
