#pragma once
/// @file saddle_point.hpp
/// Solvers for the HHT iteration system (THEORY.md section 3)
///
///     [ A   G^T ] [ x ]   [ f ]
///     [ G   0   ] [ y ] = [ g ],      A = M/(1+alpha) + gamma h D + beta h^2 K,  G = Phi_q,
///
/// as policies with Eigen's interface (analyzePattern, factorize, info, solve):
///
///   schur_complement_solver<SpdSolver>  factorises A with an SPD solver (CHOLMOD, Eigen's Simplicial
///       LLT/LDLT) and treats the few constraint rows with the dense m x m Schur matrix S = G A^-1 G^T.
///       If A is not positive definite it falls back to SparseLU on A, and says so once through the
///       diagnostics sink (diagnostics.hpp).
///   full_saddle_point_solver<Solver>    assembles the whole (n+m) square matrix and factorises it
///       (Eigen SparseLU, or SimplicialLDLT with the constraint rows ordered last).
///
///     aancf::schur_complement_solver<Eigen::SimplicialLLT<Eigen::SparseMatrix<double>>> solver;
///     solver.analyzePattern(A, G); solver.factorize(A, G); solver.solve(f, g, x, y);
#include <Eigen/Dense>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <utility>
#include <string>
#include <vector>

#include "aancf/diagnostics.hpp"

// Code linked to aancf_instances (this project's tests and programs, AANCF_COMPILED_INSTANCES) uses Eigen's
// SparseLU (the saddle-point solvers' LU, and the Schur complement's fallback) compiled once there
// (instances/sparse_lu.cpp) instead of in every file that solves with it: measured at -O2, a file that runs the
// static solver compiles in 7 s instead of 11 s. A header-only user defines nothing and instantiates it as before.
#ifdef AANCF_COMPILED_INSTANCES
extern template class Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;
extern template class Eigen::internal::SparseLUImpl<double, int>;
#endif

namespace aancf {

namespace detail {
/// Solves with `solver` into x: through solver.solve_into(b, x) where the solver has it (a backend that
/// reuses its workspace, e.g. cholmod.hpp), else x = solver.solve(b).
template <class Solver, class Rhs, class Dest>
auto solve_into(Solver& solver, const Rhs& b, Dest& x, int) -> decltype(solver.solve_into(b, x), void()) {
    solver.solve_into(b, x);
}
template <class Solver, class Rhs, class Dest>
void solve_into(Solver& solver, const Rhs& b, Dest& x, long) {
    x = solver.solve(b);
}
}  // namespace detail

/// Whether a solver policy uses only the upper triangle of a symmetric A (true for Cholesky/LDLT).
template <class Solver>
struct requires_symmetric_matrix : std::true_type {};
template <class M, class O>
struct requires_symmetric_matrix<Eigen::SparseLU<M, O>> : std::false_type {};

template <class SpdSolver>
class schur_complement_solver {
public:
    using sparse_matrix = Eigen::SparseMatrix<double>;
    using vector = Eigen::VectorXd;
    static constexpr bool symmetric = true;
    static constexpr const char* name = "schur";

    void analyzePattern(const sparse_matrix& A, const sparse_matrix& G) {
        plan_augmentation(A, G);
        spd_.analyzePattern(A);
        lu_analyzed_ = false;
        using_fallback_ = false;
        constraint_transpose_.setZero(A.rows(), G.rows());
        a_inverse_g_transpose_.setZero(A.rows(), G.rows());
        info_ = Eigen::Success;
    }

    /// Factorises A (and the Schur matrix). Once A has been found indefinite, SparseLU is used for the rest
    /// of this pattern's life (until analyzePattern), rather than failing a Cholesky attempt every time.
    void factorize(const sparse_matrix& A_in, const sparse_matrix& G) {
        const sparse_matrix& A = augment(A_in, G);
        if (!using_fallback_) spd_.factorize(A);
        if (using_fallback_ || spd_.info() != Eigen::Success) {
            if (!warned_ && !using_fallback_) {
                report_diagnostic(diagnostic_level::warning, "schur_complement_solver",
                                  "the iteration matrix is not positive definite; falling back to SparseLU for "
                                  "such matrices (said once)");
                warned_ = true;
            }
            if (!using_fallback_) ++fallbacks_;
            // the SPD solvers read the upper triangle; LU needs the whole symmetric matrix
            symmetric_matrix_ = A.template selfadjointView<Eigen::Upper>();
            if (!lu_analyzed_) {
                lu_.analyzePattern(symmetric_matrix_);
                lu_analyzed_ = true;
            }
            lu_.factorize(symmetric_matrix_);
            using_fallback_ = true;
            info_ = lu_.info();
            if (info_ != Eigen::Success) return;
        }
        // X = A^-1 G^T (n x m, dense), S = G X (m x m)
        constraint_transpose_.setZero();
        for (int k = 0; k < G.outerSize(); ++k)
            for (sparse_matrix::InnerIterator it(G, k); it; ++it)
                constraint_transpose_(it.col(), it.row()) = it.value();
        if (G.rows() > 0) {
            if (using_fallback_)
                a_inverse_g_transpose_ = lu_.solve(constraint_transpose_);
            else
                detail::solve_into(spd_, constraint_transpose_, a_inverse_g_transpose_, 0);
            schur_.compute(G * a_inverse_g_transpose_);
            if (schur_.rcond() < 1e-14) {
                info_ = Eigen::NumericalIssue;  // redundant or inconsistent constraints
                return;
            }
        }
        info_ = Eigen::Success;
    }

    Eigen::ComputationInfo info() const { return info_; }
    bool using_fallback() const { return using_fallback_; }
    /// How many patterns (topologies) fell back to SparseLU.
    std::size_t fallbacks() const { return fallbacks_; }

    /// x = A^-1 (f - G^T y), y = S^-1 (G A^-1 f - g) (with A and f augmented, see augment()).
    void solve(const sparse_matrix& G, const vector& f, const vector& g, vector& x, vector& y) {
        const vector* rhs = &f;
        if (augmented_ && G.rows() > 0) {
            augmented_rhs_ = f;
            augmented_rhs_.noalias() += weight_ * (G.transpose() * g);
            rhs = &augmented_rhs_;
        }
        if (using_fallback_)
            x = lu_.solve(*rhs);
        else
            detail::solve_into(spd_, *rhs, x, 0);
        if (G.rows() == 0) {
            y.resize(0);
            return;
        }
        schur_rhs_.noalias() = G * x;
        schur_rhs_ -= g;
        y.resize(schur_rhs_.size());
        y.noalias() = schur_.solve(schur_rhs_);
        x.noalias() -= a_inverse_g_transpose_ * y;
    }

    /// True when A is augmented by w G^T G (see augment()).
    bool augmented() const { return augmented_; }

private:
    /// The constraints remove some directions from the problem (a clamped root's slope, say), and A need not
    /// be positive definite along them: there a slope DOF has a tiny mass and a negative geometric
    /// stiffness can win. Adding w G^T G to A and w G^T g to f changes nothing in the solution (G x = g)
    /// but makes A positive definite wherever it is so on the null space of G. It is done when G^T G fits
    /// in A's pattern (true for supports, which act within one node); w = max |A_ii|.
    void plan_augmentation(const sparse_matrix& A, const sparse_matrix& G) {
        augmentation_.clear();
        augmented_ = G.rows() > 0;
        std::vector<std::vector<std::pair<Eigen::Index, Eigen::Index>>> rows(static_cast<std::size_t>(G.rows()));
        for (int k = 0; k < G.outerSize(); ++k)
            for (sparse_matrix::InnerIterator it(G, k); it; ++it)
                rows[static_cast<std::size_t>(it.row())].push_back(
                    {it.col(), static_cast<Eigen::Index>(&it.value() - G.valuePtr())});
        for (const auto& row : rows)
            for (const auto& [column_a, value_a] : row)
                for (const auto& [column_b, value_b] : row) {
                    if (column_a > column_b) continue;  // the upper triangle is what the SPD solver reads
                    const Eigen::Index slot = find_slot(A, column_a, column_b);
                    if (slot < 0) {
                        augmented_ = false;
                        augmentation_.clear();
                        return;
                    }
                    augmentation_.push_back({slot, value_a, value_b});
                }
        diagonal_slots_.clear();
        for (Eigen::Index j = 0; j < A.rows(); ++j) diagonal_slots_.push_back(find_slot(A, j, j));
        augmented_matrix_ = A;
    }

    static Eigen::Index find_slot(const sparse_matrix& A, Eigen::Index row, Eigen::Index col) {
        const auto* begin = A.innerIndexPtr() + A.outerIndexPtr()[col];
        const auto* end = A.innerIndexPtr() + A.outerIndexPtr()[col + 1];
        const auto* found = std::lower_bound(begin, end, static_cast<int>(row));
        return found != end && *found == row ? static_cast<Eigen::Index>(found - A.innerIndexPtr()) : -1;
    }

    const sparse_matrix& augment(const sparse_matrix& A, const sparse_matrix& G) {
        if (!augmented_) return A;
        weight_ = 0;
        for (Eigen::Index slot : diagonal_slots_)
            if (slot >= 0) weight_ = std::max(weight_, std::abs(A.valuePtr()[slot]));
        std::copy(A.valuePtr(), A.valuePtr() + A.nonZeros(), augmented_matrix_.valuePtr());
        for (const auto& entry : augmentation_)
            augmented_matrix_.valuePtr()[entry.slot] +=
                weight_ * G.valuePtr()[entry.first_value] * G.valuePtr()[entry.second_value];
        return augmented_matrix_;
    }

    struct augmentation_entry {
        Eigen::Index slot, first_value, second_value;  ///< A slot += w G[first] G[second]
    };
    std::vector<augmentation_entry> augmentation_;
    std::vector<Eigen::Index> diagonal_slots_;
    sparse_matrix augmented_matrix_, symmetric_matrix_;
    vector augmented_rhs_;
    bool augmented_ = false;
    double weight_ = 0;

    SpdSolver spd_;
    Eigen::SparseLU<sparse_matrix, Eigen::COLAMDOrdering<int>> lu_;
    bool lu_analyzed_ = false, using_fallback_ = false, warned_ = false;
    std::size_t fallbacks_ = 0;
    Eigen::MatrixXd constraint_transpose_, a_inverse_g_transpose_;
    vector schur_rhs_;
    Eigen::PartialPivLU<Eigen::MatrixXd> schur_;
    Eigen::ComputationInfo info_ = Eigen::InvalidInput;
};

/// The whole saddle-point matrix [A G^T; G 0] (constraint rows last), factorised by `Solver`.
/// With a symmetric solver (SimplicialLDLT with NaturalOrdering) only the upper triangle is filled (and
/// read of A); the chain's natural order is already banded and puts the zero block last, where LDLT meets
/// no zero pivot.
template <class Solver>
class full_saddle_point_solver {
public:
    using sparse_matrix = Eigen::SparseMatrix<double>;
    using vector = Eigen::VectorXd;
    static constexpr bool symmetric = requires_symmetric_matrix<Solver>::value;
    static constexpr const char* name = "full";

    void analyzePattern(const sparse_matrix& A, const sparse_matrix& G) {
        const Eigen::Index n = A.rows(), m = G.rows();
        std::vector<Eigen::Triplet<double>> entries;
        for (int k = 0; k < A.outerSize(); ++k)
            for (sparse_matrix::InnerIterator it(A, k); it; ++it)
                if (!symmetric || it.row() <= it.col()) entries.emplace_back(it.row(), it.col(), 0.0);
        for (int k = 0; k < G.outerSize(); ++k)
            for (sparse_matrix::InnerIterator it(G, k); it; ++it) {
                entries.emplace_back(it.col(), n + it.row(), 0.0);
                if (!symmetric) entries.emplace_back(n + it.row(), it.col(), 0.0);
            }
        for (Eigen::Index r = 0; r < m; ++r) entries.emplace_back(n + r, n + r, 0.0);
        kkt_.resize(n + m, n + m);
        kkt_.setFromTriplets(entries.begin(), entries.end());
        kkt_.makeCompressed();
        a_slots_.clear();
        for (int k = 0; k < A.outerSize(); ++k)
            for (sparse_matrix::InnerIterator it(A, k); it; ++it)
                a_slots_.push_back(!symmetric || it.row() <= it.col() ? slot(it.row(), it.col()) : -1);
        g_slots_.clear();
        g_transpose_slots_.clear();
        for (int k = 0; k < G.outerSize(); ++k)
            for (sparse_matrix::InnerIterator it(G, k); it; ++it) {
                g_transpose_slots_.push_back(slot(it.col(), n + it.row()));
                g_slots_.push_back(symmetric ? -1 : slot(n + it.row(), it.col()));
            }
        solver_.analyzePattern(kkt_);
        rhs_.resize(n + m);
        solution_.resize(n + m);
    }

    void factorize(const sparse_matrix& A, const sparse_matrix& G) {
        std::fill(kkt_.valuePtr(), kkt_.valuePtr() + kkt_.nonZeros(), 0.0);
        for (Eigen::Index k = 0; k < A.nonZeros(); ++k)
            if (a_slots_[k] >= 0) kkt_.valuePtr()[a_slots_[k]] = A.valuePtr()[k];
        for (Eigen::Index k = 0; k < G.nonZeros(); ++k) {
            kkt_.valuePtr()[g_transpose_slots_[k]] = G.valuePtr()[k];
            if (g_slots_[k] >= 0) kkt_.valuePtr()[g_slots_[k]] = G.valuePtr()[k];
        }
        solver_.factorize(kkt_);
    }

    Eigen::ComputationInfo info() const { return solver_.info(); }

    void solve(const sparse_matrix& G, const vector& f, const vector& g, vector& x, vector& y) {
        const Eigen::Index n = f.size(), m = G.rows();
        rhs_.head(n) = f;
        rhs_.tail(m) = g;
        solution_ = solver_.solve(rhs_);
        x = solution_.head(n);
        y = solution_.tail(m);
    }

private:
    Eigen::Index slot(Eigen::Index row, Eigen::Index col) const {
        const auto* begin = kkt_.innerIndexPtr() + kkt_.outerIndexPtr()[col];
        const auto* end = kkt_.innerIndexPtr() + kkt_.outerIndexPtr()[col + 1];
        return static_cast<Eigen::Index>(std::lower_bound(begin, end, static_cast<int>(row)) - kkt_.innerIndexPtr());
    }

    Solver solver_;
    sparse_matrix kkt_;
    std::vector<Eigen::Index> a_slots_, g_slots_, g_transpose_slots_;
    vector rhs_, solution_;
};

/// Eigen-only defaults (no CHOLMOD): Schur complement over Eigen's SimplicialLLT.
/// The symmetric policies read the upper triangle of A (the cable problem fills only that for them).
using eigen_schur_solver = schur_complement_solver<Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Upper>>;
using eigen_ldlt_saddle_solver = full_saddle_point_solver<
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>>>;
using eigen_lu_saddle_solver =
    full_saddle_point_solver<Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>>;

}  // namespace aancf
