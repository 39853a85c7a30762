#pragma once
/// @file scenario_simulation.hpp
/// The dynamic analysis of a scenario as an object that its caller steps (the Python package's Simulation),
/// compiled in the static library aancf_scenario_runner: the program layer's stepped_run (run_loop.hpp: the cable,
/// the stepper and the mesh hook of aancf-run's run loop, compiled with it) on the scenario's mesh, fixed or
/// adaptive, with its error-controlled step where [analysis] time_tolerance asks for it, started as aancf-run
/// starts (scenario_start.hpp). It writes nothing: the caller reads the state.
///
///     auto sim = aancf_runner::scenario_simulation::make(s, aancf_runner::prepare_run(s, file, out, true, false));
///     sim->advance_to(0.1);                // [s]
///     Eigen::MatrixXd r = sim->nodes();    // node count x dim [m]
#include <aancf/scenario/scenario.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>

#include "program_options.hpp"

namespace aancf_runner {

/// The stepper's counters of a run so far (aancf::hht_counters).
struct simulation_counters {
    std::size_t steps = 0, rejected_steps = 0, newton_iterations = 0, factorizations = 0;
};

class scenario_simulation {
public:
    /// The dynamic analysis of s (analysis.type = "dynamic") with the parameters of prepare_run(), at its initial
    /// state (the static equilibrium where analysis.start_from_static says so), its initial mesh adapted where the
    /// mesh is adaptive; a winch's element divides and merges as the run loop's does. Throws std::invalid_argument
    /// for another analysis (run it whole: run_analysis), aancf::static_failure where the static start fails.
    static std::unique_ptr<scenario_simulation> make(const aancf::scenarios::scenario& s,
                                                     const aancf_program::program_parameters& p);
    virtual ~scenario_simulation() = default;

    /// Integrates to time t [s] in the analysis' steps (analysis.dt, or the controller's), the mesh adapting after
    /// each; the last step ends on t exactly. Throws aancf::step_failure where a step cannot be completed.
    virtual void advance_to(double t) = 0;
    virtual double time() const = 0;  ///< [s]
    virtual int dim() const = 0;      ///< 2 or 3
    virtual std::size_t element_count() const = 0;
    virtual Eigen::VectorXd q() const = 0;       ///< the nodal coordinates (r, r_x per node) [m, -]
    virtual Eigen::VectorXd q_dot() const = 0;   ///< their rates [m/s, 1/s]
    virtual Eigen::MatrixXd nodes() const = 0;   ///< node positions, one row per node [m]
    virtual Eigen::VectorXd node_s() const = 0;  ///< the nodes' arc lengths s in the reference configuration [m]
    virtual Eigen::VectorXd tip() const = 0;     ///< the last node of the initial mesh [m]
    virtual simulation_counters counters() const = 0;
};

}  // namespace aancf_runner
