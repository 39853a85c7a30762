#pragma once
/// @file cholmod.hpp
/// The CHOLMOD backend (opt-in: link aancf::cholmod). Schur complement over CHOLMOD's LL^T of the
/// (1,1) block of the HHT iteration matrix, through Eigen's CholmodSupport (THEORY.md section 3).
///
///     aancf::hht_index3<aancf::cholmod_schur_solver> stepper(options);
///
/// Eigen's wrapper allocates CHOLMOD's solution and workspace on every solve; at cable sizes (a few
/// hundred unknowns) that costs as much as the triangular solves, so the solvers here keep them
/// (cholmod_solve2 with reused X, Y, E handles). Measured with Debian 12's CHOLMOD 3.0.14, its simplicial
/// solve still reallocates the 4 x n workspace Y on every call (two small allocations per solve, inside
/// CHOLMOD; bench/stepper_bench counts them); nothing else in a step allocates.
#include <Eigen/CholmodSupport>

#include "aancf/linear_solver/saddle_point.hpp"

namespace aancf {

/// An Eigen CHOLMOD solver (CholmodSimplicialLLT, CholmodSupernodalLLT, ...) whose solve_into() reuses
/// CHOLMOD's dense workspaces between calls.
template <class CholmodSolver>
class cholmod_reusing_solver : public CholmodSolver {
public:
    /// CHOLMOD prints its warnings (e.g. "not positive definite") itself; here the caller decides what to
    /// say, so CHOLMOD is kept quiet (print level 0; every status is checked through info()).
    cholmod_reusing_solver() { this->cholmod().print = 0; }
    cholmod_reusing_solver(const cholmod_reusing_solver&) = delete;
    cholmod_reusing_solver& operator=(const cholmod_reusing_solver&) = delete;
    ~cholmod_reusing_solver() {
        for (workspace& w : workspaces_)
            for (cholmod_dense** handle : {&w.x, &w.y, &w.e})
                if (*handle) cholmod_free_dense(handle, &this->cholmod());
    }

    /// x = A^-1 b for a dense, column-major b (vector or matrix).
    template <class Rhs, class Dest>
    void solve_into(const Rhs& b, Dest& x) {
        eigen_assert(this->m_factorizationIsOk && "cholmod_reusing_solver: factorize() first");
        cholmod_dense b_view{};
        b_view.nrow = static_cast<std::size_t>(b.rows());
        b_view.ncol = static_cast<std::size_t>(b.cols());
        b_view.nzmax = b_view.nrow * b_view.ncol;
        b_view.d = b_view.nrow;
        b_view.x = const_cast<double*>(b.data());
        b_view.z = nullptr;
        b_view.xtype = CHOLMOD_REAL;
        b_view.dtype = CHOLMOD_DOUBLE;
        // CHOLMOD reallocates a workspace whose shape differs, so single and multiple right-hand sides
        // (the Newton solve and the Schur columns) keep a workspace each
        workspace& w = workspaces_[b.cols() == 1 ? 0 : 1];
        if (!cholmod_solve2(CHOLMOD_A, this->m_cholmodFactor, &b_view, nullptr, &w.x, nullptr, &w.y, &w.e,
                            &this->cholmod()))
            throw std::runtime_error("cholmod_solve2 failed (status " + std::to_string(this->cholmod().status) + ")");
        x = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(w.x->x), b.rows(), b.cols());
    }

private:
    struct workspace {
        cholmod_dense *x = nullptr, *y = nullptr, *e = nullptr;
    };
    workspace workspaces_[2];
};

using cholmod_supernodal_schur_solver = schur_complement_solver<
    cholmod_reusing_solver<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper>>>;
using cholmod_simplicial_schur_solver = schur_complement_solver<
    cholmod_reusing_solver<Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Upper>>>;
/// The CHOLMOD policies are given the upper triangle of A (stype = 1 in CHOLMOD's terms, which Eigen's
/// CholmodSupport sets for Eigen::Upper): CHOLMOD's simplicial factorisation reads a symmetric matrix
/// stored by upper columns directly, where a lower one is transposed on every factorisation.
/// The default CHOLMOD solver: simplicial LL^T, which bench/stepper_bench measures faster than the
/// supernodal one at cable sizes (a banded matrix has no dense supernodes to exploit).
using cholmod_schur_solver = cholmod_simplicial_schur_solver;

}  // namespace aancf
