#pragma once
/// @file scenario_start.hpp
/// Where a scenario's dynamic analysis starts, for aancf-run's runner (scenario_runner.cpp) and the stepped
/// simulation (scenario_simulation.cpp) alike: the adaptive statics whose mesh the run starts on.
#include <aancf/analysis/adaptive_static.hpp>
#include <aancf/scenario/scenario.hpp>
#include <aancf/scenario/scenario_problem.hpp>

#include "mesh_options.hpp"

namespace aancf_runner {

/// A dynamic run with start_from_static on an adaptive mesh whose estimator estimates an error (not the
/// bending angle, no preset) starts on the mesh of the adaptive statics (docs/SCENARIOS.md): on the initial
/// mesh the equilibrium can sit far from the adapted one (the mooring line's touchdown point 27 m off at 20
/// elements), and the run's first adaptations would then set off a transient.
inline bool starts_from_adaptive_static(const aancf::scenarios::scenario& s) {
    return s.analysis.type == "dynamic" && s.analysis.start_from_static && s.adaptive &&
           s.mesh.estimator != "bending-angle" && s.mesh.preset.empty();
}

/// Adaptive statics on `cable` from the scenario's initial configuration, its mesh adapted in place by `mesh`'s
/// driver (throws aancf::static_failure).
template <class Problem>
aancf::adaptive_static_result adaptive_equilibrium(const aancf::scenarios::scenario& s, Problem& cable,
                                                   aancf_program::adaptive_mesh<Problem>& mesh) {
    return aancf::solve_adaptive_static(cable, aancf::scenarios::initial_configuration(s, cable), mesh.driver(),
                                        s.analysis.statics, {s.mesh.tolerance, s.max_cycles});
}

}  // namespace aancf_runner
