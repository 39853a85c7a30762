// Eigen's SparseLU on the cable's sparse matrices, compiled once here for the saddle-point solvers that use it
// (full_saddle_point_solver, the Schur complement's fallback: AANCF_COMPILED_INSTANCES in saddle_point.hpp).
#include <aancf/linear_solver/saddle_point.hpp>

template class Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;
template class Eigen::internal::SparseLUImpl<double, int>;
