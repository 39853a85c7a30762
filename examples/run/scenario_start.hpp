#pragma once
/// @file scenario_start.hpp
/// Where a scenario's dynamic analysis starts, for aancf-run's runner (scenario_runner.cpp) and the stepped
/// simulation (scenario_simulation.cpp) alike: the adaptive statics whose mesh the run starts on, and the initial
/// state. dynamic_start is compiled once, in scenario_runner.cpp, for the element types the programs run.
#include <aancf/analysis/adaptive_static.hpp>
#include <aancf/analysis/static_solver.hpp>
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/dae_problem.hpp>
#include <aancf/scenario/scenario.hpp>
#include <aancf/scenario/scenario_problem.hpp>

#include <optional>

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

/// The start of a scenario's dynamic analysis, as the two functions of a model_interface (run_loop.hpp) that
/// depend on it: the cable, on the mesh of its adaptive statics where the run starts there
/// (starts_from_adaptive_static), and the initial state: the adaptive statics' equilibrium, the static
/// equilibrium from the initial configuration (analysis.start_from_static), or the initial configuration and
/// velocity. Both throw aancf::static_failure where the statics fail. Refers to `s`, which must outlive it.
template <class Element>
class dynamic_start {
public:
    using problem_type = aancf::cable_problem<Element>;

    explicit dynamic_start(const aancf::scenarios::scenario& s) : s_(s) {}

    /// The cable (model_interface::make_problem).
    problem_type make_problem();
    /// The initial state on `cable` (model_interface::initial_state).
    aancf::dynamic_state<double> initial_state(const problem_type& cable);

    /// The adaptive statics, where the run starts from them.
    const std::optional<aancf::adaptive_static_result>& adapted() const { return adapted_; }
    /// The static state the run starts from (the adaptive statics' last equilibrium, or the static one), if any.
    const std::optional<aancf::static_result>& equilibrium() const { return equilibrium_; }
    /// [s] wall time of the statics (adaptive or not), a failed solve's too.
    double static_wall_time() const { return static_wall_; }

private:
    const aancf::scenarios::scenario& s_;
    std::optional<aancf::adaptive_static_result> adapted_;
    std::optional<aancf::static_result> equilibrium_;
    double static_wall_ = 0;
};

}  // namespace aancf_runner
