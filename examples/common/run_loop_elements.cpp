// The run loop (run_loop_impl.hpp) for every element type of with_element_type() (run_loop.hpp): the
// strain measures green | engineering and the curvatures geometric | material. Compiled once for all
// programs (one translation unit: the four share most of their code, so splitting them costs more).
#include "run_loop_impl.hpp"

namespace aancf_program {

template run_summary run_with(const model_interface<element_green_geometric>&, const program_parameters&,
                              const run_folder&, nlohmann::json);
template run_summary run_with(const model_interface<element_green_material>&, const program_parameters&,
                              const run_folder&, nlohmann::json);
template run_summary run_with(const model_interface<element_engineering_geometric>&, const program_parameters&,
                              const run_folder&, nlohmann::json);
template run_summary run_with(const model_interface<element_engineering_material>&, const program_parameters&,
                              const run_folder&, nlohmann::json);

}  // namespace aancf_program
