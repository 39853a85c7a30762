#pragma once
/// @file modal_spectra.hpp
/// Spectra's shift-and-invert Lanczos for modal_analysis (opt-in: link aancf::spectra, Debian's
/// libspectra-dev; the rest of the library never includes a Spectra header). See analysis/modal.hpp.
///
/// The lowest modes are the eigenvalues of K x = lambda M x nearest to a shift sigma < 0: Spectra iterates on
/// (K - sigma M)^-1 M (SymShiftInvert factorises K - sigma M with SparseLU once), sigma = modal_shift(K, M) (see
/// modal.hpp): below every eigenvalue, so K - sigma M is positive definite even with rigid-body modes (K
/// singular), and close enough to zero that the lowest modes converge first.
///
///     auto modes = aancf::modal_analysis<aancf::spectra_modal_eigensolver>(cable, q, {5});
///     auto best  = aancf::modal_analysis<aancf::automatic_modal_eigensolver>(cable, q, {5});  // dense when small
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "aancf/analysis/modal.hpp"

namespace aancf {

/// The `wanted` lowest eigenpairs by Spectra's shift-and-invert mode (ncv = max(2 wanted + 1, 20)).
struct spectra_modal_eigensolver {
    static constexpr const char* name = "spectra";
    int max_iterations = 1000;  ///< restarts of the Lanczos iteration
    double tolerance = 1e-12;   ///< Spectra's relative tolerance on the Ritz values

    /// (A template, as dense_modal_eigensolver::lowest(), so that it is compiled only where it is used.)
    template <class SparseMatrix = Eigen::SparseMatrix<double>>
    eigen_pairs lowest(const SparseMatrix& K, const SparseMatrix& M, Eigen::Index wanted, const modal_options&,
                       std::string& method) const {
        using scalar = typename SparseMatrix::Scalar;
        using dense_matrix = Eigen::Matrix<scalar, Eigen::Dynamic, Eigen::Dynamic>;
        using dense_vector = Eigen::Matrix<scalar, Eigen::Dynamic, 1>;
        method = name;
        const Eigen::Index n = K.rows();
        if (n < 3) return dense_modal_eigensolver{}.lowest(K, M, wanted, {}, method);
        wanted = std::clamp<Eigen::Index>(wanted, 1, n - 2);
        const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * wanted + 1, 20));
        const double sigma = modal_shift(K, M);
        using shift_invert = Spectra::SymShiftInvert<scalar, Eigen::Sparse, Eigen::Sparse>;
        using mass_product = Spectra::SparseSymMatProd<scalar>;
        shift_invert op(K, M);
        mass_product mass(M);
        Spectra::SymGEigsShiftSolver<shift_invert, mass_product, Spectra::GEigsMode::ShiftInvert> solver(
            op, mass, wanted, ncv, sigma);
        solver.init();
        solver.compute(Spectra::SortRule::LargestMagn, max_iterations, tolerance, Spectra::SortRule::SmallestAlge);
        if (solver.info() != Spectra::CompInfo::Successful)
            throw std::runtime_error(
                "modal_analysis (spectra): the shift-and-invert Lanczos iteration did not "
                "converge in " +
                std::to_string(max_iterations) + " restarts for " + std::to_string(wanted) + " modes");
        const dense_vector values = solver.eigenvalues();
        const dense_matrix vectors = solver.eigenvectors();
        std::vector<Eigen::Index> order(static_cast<std::size_t>(values.size()));
        std::iota(order.begin(), order.end(), Eigen::Index(0));
        std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return values(a) < values(b); });
        eigen_pairs out;
        out.values.resize(values.size());
        out.vectors.resize(n, values.size());
        for (std::size_t k = 0; k < order.size(); ++k) {
            out.values(static_cast<Eigen::Index>(k)) = values(order[k]);
            const dense_vector v = vectors.col(order[k]);
            out.vectors.col(static_cast<Eigen::Index>(k)) = v / std::sqrt(v.dot(M * v));  // M-normalised
        }
        return out;
    }
};

/// Dense up to options.dense_limit reduced DOFs (all modes, exact to round-off), Spectra above.
struct automatic_modal_eigensolver {
    static constexpr const char* name = "automatic";
    template <class SparseMatrix = Eigen::SparseMatrix<double>>
    eigen_pairs lowest(const SparseMatrix& K, const SparseMatrix& M, Eigen::Index wanted, const modal_options& options,
                       std::string& method) const {
        if (K.rows() <= options.dense_limit) return dense_modal_eigensolver{}.lowest(K, M, wanted, options, method);
        return spectra_modal_eigensolver{}.lowest(K, M, wanted, options, method);
    }
};

}  // namespace aancf
