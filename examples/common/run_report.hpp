#pragma once
/// @file run_report.hpp
/// run.json, the report of a run (program.hpp lists its fields): written with status "running" when the run
/// starts (run_model), rewritten at every checkpoint (naming it) and at the end with the status, the error,
/// the counters, the health and the wall times. Every way a run ends rewrites it, a run that fails while it
/// starts up (the cable or its initial state cannot be made) too, so it never says "running" after the
/// program has stopped, nor "completed" for a run whose outputs failed.
///
///     aancf_program::run_report report(folder, initial_report);
///     report.checkpoint_written(t);                     // "checkpoint": "checkpoint.bin", "checkpoint_time": t
///     report.finish(summary, end);                      // status, error, counters, ...; written
#include <nlohmann/json.hpp>

#include <aancf/integrator/hht_index3.hpp>

#include <cstddef>
#include <string>
#include <utility>

#include "checkpoint.hpp"
#include "run_folder.hpp"
#include "run_loop.hpp"

namespace aancf_program {

/// What run.json says of a run's end besides its summary.
struct run_end {
    std::size_t mesh_changes = 0;
    std::size_t solver_fallbacks = 0;  ///< Cholesky factorisations that fell back to LU
    nlohmann::json health;             ///< health_monitor::to_json()
    std::size_t checkpoints = 0;       ///< written by this run
    double checkpoint_wall_time = 0;   ///< [s] spent writing them
    nlohmann::json step_control;       ///< the error-controlled step's counters (null: fixed steps)
};

class run_report {
public:
    run_report(const run_folder& folder, nlohmann::json report) : folder_(folder), report_(std::move(report)) {}

    /// The run.json "parameters", which a checkpoint records.
    const nlohmann::json& parameters() const { return report_["parameters"]; }

    /// A checkpoint was written at simulated time t: run.json names it.
    void checkpoint_written(double t) {
        report_["checkpoint"] = checkpoint_file_name;
        report_["checkpoint_time"] = t;
        folder_.write_report(report_);
    }

    /// The run was stopped by `signal`.
    void stopped_by(int signal) { report_["signal"] = signal; }

    /// The final run.json: the summary's status and error, the counters, the health and the wall times.
    /// A failed write of it turns the summary into "failed", naming the file; summary.report is the text.
    void finish(run_summary& summary, const run_end& end) {
        const auto& c = summary.counters;
        report_["status"] = summary.status;
        if (!summary.error.empty()) report_["error"] = summary.error;
        report_["final_time"] = summary.final_time;
        report_["final_elements"] = summary.final_elements;
        report_["mesh_changes"] = end.mesh_changes;
        report_["counters"] = {{"steps", c.steps},
                               {"rejected_steps", c.rejected_steps},
                               {"newton_iterations", c.newton_iterations},
                               {"factorizations", c.factorizations},
                               {"symbolic_analyses", c.symbolic_analyses},
                               {"force_evaluations", c.force_evaluations},
                               {"jacobian_evaluations", c.jacobian_evaluations},
                               {"cholesky_fallbacks_to_lu", end.solver_fallbacks}};
        if (!end.step_control.is_null()) report_["step_control"] = end.step_control;
        report_["health"] = end.health;
        report_["wall_time_integration_s"] = summary.wall_time;
        report_["microseconds_per_step"] = c.steps ? 1e6 * summary.wall_time / double(c.steps) : 0.0;
        if (end.checkpoints > 0)
            report_["checkpoints"] = {{"written", end.checkpoints}, {"wall_time_s", end.checkpoint_wall_time}};
        write_final(summary);
    }

    /// The final run.json of a run that failed before its first step (the cable, its initial state or its
    /// mesh could not be made): status "failed" with the error.
    void failed_at_start(run_summary& summary) {
        report_["status"] = summary.status;
        report_["error"] = summary.error;
        write_final(summary);
    }

private:
    void write_final(run_summary& summary) {
        try {
            folder_.write_report(report_);
        } catch (const output_error& error) {
            summary.error += (summary.error.empty() ? "" : "; ") + std::string(error.what());
            summary.status = "failed";
            summary.exit_status = 1;
        }
        summary.report = report_;
    }

    const run_folder& folder_;
    nlohmann::json report_;
};

}  // namespace aancf_program
