// The run loop (run_loop_impl.hpp) for the planar element types of with_element_type() (run_loop.hpp): the
// strain measures green | engineering and the curvatures geometric | material. Compiled once for all
// programs (one translation unit: the four share most of their code, so splitting them costs more).
#include "run_loop_impl.hpp"

namespace aancf_program {
AANCF_PROGRAM_RUN_LOOPS(2)
}  // namespace aancf_program
