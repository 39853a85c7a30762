#pragma once
/// @file run_checkpointer.hpp
/// The checkpoints of a run (checkpoint.hpp, docs/CHECKPOINT.md), an observer of its output times: with
/// --checkpoint-every DT one is due at the first output time at or after every multiple of DT and at the
/// end of the run; the run loop also writes one when a signal stops it. It writes the file atomically and
/// keeps count of the checkpoints and their wall time for run.json.
///
///     aancf_program::run_checkpointer checkpoints(p.checkpoint.every, time_tolerance);
///     checkpoints.restarted_at(c.state.t);                        // after --restart: the next one due
///     if (checkpoints.due(t)) checkpoints.write(folder.file(checkpoint_file_name), gathered_checkpoint);
///     if (checkpoints.due_at_end(t)) ...
#include <cmath>
#include <cstddef>
#include <filesystem>

#include "checkpoint.hpp"

namespace aancf_program {

class run_checkpointer {
public:
    /// every: --checkpoint-every [s] (0: only when a signal stops the run).
    run_checkpointer(double every, double time_tolerance)
        : every_(every), tolerance_(time_tolerance), next_time_(every) {}

    /// After a restart from a checkpoint at simulated time t: the next one is due after the next multiple.
    void restarted_at(double t) {
        if (every_ > 0) next_time_ = following_multiple(t);
    }

    /// True at an output time t at or after the next multiple of --checkpoint-every.
    bool due(double t) const { return every_ > 0 && t >= next_time_ - tolerance_; }

    /// True at the end of a run with --checkpoint-every whose last checkpoint is not at its end time t.
    bool due_at_end(double t) const { return every_ > 0 && last_time_ != t; }

    /// Writes checkpoint `c` to `file` (atomically) and schedules the next one.
    void write(const std::filesystem::path& file, const run_checkpoint& c) {
        write_checkpoint_file(file, c);
        last_time_ = c.state.t;
        if (every_ > 0 && c.state.t >= next_time_ - tolerance_) next_time_ = following_multiple(c.state.t);
        ++written_;
    }

    /// Adds the wall time of gathering, writing and reporting a checkpoint [s].
    void add_wall_time(double seconds) { wall_time_ += seconds; }

    std::size_t written() const { return written_; }
    double wall_time() const { return wall_time_; }  ///< [s]

private:
    double following_multiple(double t) const { return (std::floor((t + tolerance_) / every_) + 1) * every_; }

    double every_, tolerance_;
    double next_time_;
    double last_time_ = -1;
    std::size_t written_ = 0;
    double wall_time_ = 0;
};

}  // namespace aancf_program
