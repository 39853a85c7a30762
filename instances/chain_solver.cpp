// The chain solvers' compiled instances: the planar (4 x 4) and the spatial (6 x 6) node blocks, symmetric and not,
// compiled once here instead of in every test and program that uses them (AANCF_COMPILED_INSTANCES in chain.hpp).
#include <aancf/linear_solver/chain.hpp>

namespace aancf {
template class block_chain_solver<4>;
template class block_chain_solver<6>;
template class block_chain_solver<4, false>;
template class block_chain_solver<6, false>;
}  // namespace aancf
