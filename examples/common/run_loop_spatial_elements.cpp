// The run loop (run_loop_impl.hpp) for the spatial element types of with_element_type() (run_loop.hpp,
// --dim 3, docs/SPATIAL.md), in a translation unit of its own so that the planar and the spatial ones
// compile side by side.
#include "run_loop_impl.hpp"

namespace aancf_program {
AANCF_PROGRAM_RUN_LOOPS(3)
}  // namespace aancf_program
