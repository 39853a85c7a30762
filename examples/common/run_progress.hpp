#pragma once
/// @file run_progress.hpp
/// The progress display of a run, an observer of its steps shared by every program: one line on stderr,
/// rewritten in place with '\r' at most five times a second, with the simulated time, the steps per second,
/// the elements and the wall time left (extrapolated from the simulated time done so far). It shows only
/// when stderr is a terminal and --quiet is not given, so that files, pipes and logs never see it.
///
///     aancf_program::progress_display progress(progress_display::wanted(p.output.quiet), t_start, t_end);
///     progress.step(t, steps, elements);      // after every step: redraws when 0.2 s have passed
///     progress.finish();                      // clears the line
#include <chrono>
#include <cstddef>
#include <cstdio>

#include <unistd.h>

namespace aancf_program {

class progress_display {
public:
    using clock_type = std::chrono::steady_clock;
    /// The shortest wall time between two redraws [s].
    static constexpr double redraw_interval = 0.2;

    /// True if a display is wanted: not --quiet, and stderr is a terminal.
    static bool wanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

    /// A display of the run from simulated time t_start (0, or a restart's time) to t_end [s].
    progress_display(bool enabled, double t_start, double t_end)
        : enabled_(enabled), t_start_(t_start), t_end_(t_end) {}
    progress_display(const progress_display&) = delete;
    progress_display& operator=(const progress_display&) = delete;
    ~progress_display() { finish(); }

    /// After a step: simulated time t [s], steps taken in this run, elements of the current mesh.
    void step(double t, std::size_t steps, std::size_t elements) {
        if (!enabled_) return;
        if (!started_) first_steps_ = steps;  // steps per second of this run, not of the run it restarts
        started_ = true;
        const double wall = std::chrono::duration<double>(clock_type::now() - start_).count();
        if (wall - last_ < redraw_interval) return;
        last_ = wall;
        const double rate = wall > 0 ? double(steps - first_steps_) / wall : 0;
        const double done = t - t_start_;
        const double left = done > 0 ? wall * (t_end_ - t) / done : 0;
        std::fprintf(stderr, "\r  t = %.6g / %.6g s   %.0f steps/s   %zu elements   %.0f s left   ", t, t_end_, rate,
                     elements, left);
        std::fflush(stderr);
        shown_ = true;
    }

    /// Clears the line (before the program's own messages).
    void finish() {
        if (shown_) std::fprintf(stderr, "\r%*s\r", 90, "");
        shown_ = false;
    }

private:
    bool enabled_;
    double t_start_, t_end_;
    bool started_ = false, shown_ = false;
    clock_type::time_point start_ = clock_type::now();
    double last_ = 0;
    std::size_t first_steps_ = 0;
};

}  // namespace aancf_program
