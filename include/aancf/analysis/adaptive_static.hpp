#pragma once
/// @file adaptive_static.hpp
/// Adaptive statics (the adaptive-FEM loop of the paper's introduction, THEORY.md section 8.3):
///
///     solve -> estimate -> stop if the global estimate <= tolerance -> mark, refine / coarsen -> solve again
///
/// with the library's mesh policies: an adaptive_driver (adaptivity/adaptive_driver.hpp) holding an estimator
/// (recovery_estimator, curvature_jump_estimator, ... in the norm of its choice), a marker (tolerance_marker
/// equidistributes the estimate to the tolerance) and a merge rule. The first solve steps the load as the
/// static_solver's options say; every later one starts from the previous equilibrium transferred to the new mesh
/// (state_transfer.hpp) and takes the whole load in one increment (it is already near the solution; the
/// increments still adapt should it fail).
///
///     auto driver = aancf::adaptive_driver(aancf::recovery_estimator(aancf::estimate_norm::displacement),
///                                          aancf::tolerance_marker(1e-6, 6));
///     aancf::adaptive_static_result r = aancf::solve_adaptive_static(cable, q0, driver, {}, {1e-6, 12});
///     r.converged;            // estimate <= 1e-6 m (RMS displacement error) on the final mesh
///     r.cycles.back();        // elements, estimate, Newton iterations of the last solve
///
/// Throws static_failure (static_solver.hpp) if a solve fails; the mesh is then the one it failed on.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/analysis/static_solver.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// Options of the adaptive loop.
struct adaptive_static_options {
    double tolerance = 1e-6;  ///< stop when the driver's global estimate is at most this (the estimator's unit)
    int max_cycles = 10;      ///< most solves (>= 1)

    void validate() const {
        require_positive(tolerance, "adaptive_static_options", "tolerance");
        require_parameter(max_cycles >= 1, "adaptive_static_options", "max_cycles", ">= 1", max_cycles);
    }
};

/// One solve of the loop and the estimate on its mesh.
struct adaptive_static_cycle {
    std::size_t elements = 0;
    double estimate = 0;  ///< the global estimate on this mesh's equilibrium
    int load_steps = 0, iterations = 0;
};

struct adaptive_static_result {
    static_result last;  ///< the final solve (its q on the final mesh)
    std::vector<adaptive_static_cycle> cycles;
    bool converged = false;  ///< the last estimate is at most the tolerance
    std::string reason;      ///< why not: the cycles ran out, or the policies changed nothing
};

namespace detail {
/// What adaptive_driver needs of a simulation (problem(), state(), mutable_state()), for a static state: t,
/// and zero velocities and accelerations (the estimators read q).
template <class Problem>
struct static_adaptation_view {
    Problem& cable;
    dynamic_state<double> current;
    Problem& problem() { return cable; }
    const Problem& problem() const { return cable; }
    const dynamic_state<double>& state() const { return current; }
    dynamic_state<double>& mutable_state() { return current; }
};
}  // namespace detail

/// The adaptive loop of the file comment on `problem` (whose mesh it changes) from q_start.
template <class Corrector = newton_line_search<>, class Problem, class Driver>
adaptive_static_result solve_adaptive_static(Problem& problem, const Eigen::VectorXd& q_start, Driver& driver,
                                             static_options options = {}, adaptive_static_options adaptive = {}) {
    adaptive.validate();
    adaptive_static_result result;
    Eigen::VectorXd q = q_start;
    for (int cycle = 0; cycle < adaptive.max_cycles; ++cycle) {
        if (cycle > 0) options.load_steps = 1;
        static_solver<Corrector> solver(options);
        result.last = solver.solve(problem, q);
        detail::static_adaptation_view<Problem> view{problem, {}};
        view.current.t = options.time;
        view.current.q = result.last.q;
        view.current.q_dot = Eigen::VectorXd::Zero(result.last.q.size());
        view.current.q_ddot = view.current.q_dot;
        view.current.lambda = result.last.multipliers;
        const adaptation_context<Problem> ctx{options.time,       0.0, 0, problem, view.current.q, view.current.q_dot,
                                              view.current.q_ddot};
        driver.mark(ctx);  // the estimate on this mesh (marks not executed)
        adaptive_static_cycle record;
        record.elements = problem.mesh().element_count();
        record.estimate = driver.last_global_estimate();
        record.load_steps = result.last.load_steps;
        record.iterations = result.last.iterations;
        result.cycles.push_back(record);
        if (record.estimate <= adaptive.tolerance) {
            result.converged = true;
            return result;
        }
        if (cycle + 1 == adaptive.max_cycles) break;
        if (!driver.adapt_now(view)) {
            result.reason = "the mesh policies change nothing more (min_length, max_elements?) with the estimate " +
                            std::to_string(record.estimate) + " above the tolerance";
            return result;
        }
        q = view.current.q;  // the equilibrium transferred to the new mesh
    }
    result.reason =
        "the estimate is still above the tolerance after " + std::to_string(adaptive.max_cycles) + " solves";
    return result;
}

}  // namespace aancf
