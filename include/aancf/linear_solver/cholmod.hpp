#pragma once
/// @file cholmod.hpp
/// The CHOLMOD backend (opt-in: link aancf::cholmod). Schur complement over CHOLMOD's LL^T of the
/// (1,1) block of the HHT iteration matrix, through Eigen's CholmodSupport (THEORY.md section 3).
///
///     aancf::hht_index3<aancf::cholmod_schur_solver> stepper(options);
#include <Eigen/CholmodSupport>

#include "aancf/linear_solver/saddle_point.hpp"

namespace aancf {

using cholmod_supernodal_schur_solver =
    schur_complement_solver<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>>;
using cholmod_simplicial_schur_solver =
    schur_complement_solver<Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower>>;
/// The default CHOLMOD solver (see bench/stepper_bench for the choice).
using cholmod_schur_solver = cholmod_simplicial_schur_solver;

}  // namespace aancf
