#pragma once
/// @file scenario_runner.hpp
/// What aancf-run does with a scenario it has read, compiled once (the static library aancf_scenario_runner) for
/// the program (aancf_run.cpp) and the Python package (python/src/aancf_module.cpp), so that both write the same
/// files from the same code.
///
///     const auto s = aancf::scenarios::read_scenario_file(file);
///     const auto p = aancf_runner::prepare_run(s, file, out, quiet, overwrite);  // throws: exit status 2
///     const int status = aancf_runner::run_analysis(s, p, file, out, quiet, overwrite, true);
#include <aancf/scenario/scenario.hpp>

#include <string>

#include "program_options.hpp"

namespace aancf_runner {

/// The program layer's parameters of a run of `s` into the folder `out`, after aancf-run's checks of everything
/// that can be checked before a file is written: the parameters (named by their scenario keys), the run's size, the
/// model (supports that contradict each other or the initial configuration, a slack pure cable in statics) and
/// the folder (another run's). Throws std::invalid_argument (aancf_program::usage_error) saying which; `file`
/// names the scenario in messages; an empty `out` is a run that writes no folder (scenario_simulation.hpp).
aancf_program::program_parameters prepare_run(const aancf::scenarios::scenario& s, const std::string& file,
                                              const std::string& out, bool quiet, bool overwrite);

/// Runs the analysis of `s` with the parameters of prepare_run() into `out` and writes run.json and result.json
/// there (docs/SCENARIOS.md). Returns aancf-run's exit status: 0 completed, 1 failed (result.json says why), 2 the
/// folder is another run's, 3 stopped by a health monitor, 128 + n interrupted by signal n. console: print aancf-run's
/// messages (its progress unless quiet, its errors) to the standard streams; false: only the files say it.
int run_analysis(const aancf::scenarios::scenario& s, const aancf_program::program_parameters& p,
                 const std::string& file, const std::string& out, bool quiet, bool overwrite, bool console);

}  // namespace aancf_runner
