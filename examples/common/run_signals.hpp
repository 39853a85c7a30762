#pragma once
/// @file run_signals.hpp
/// Interruption by SIGINT, SIGTERM or SIGHUP: while an `interrupt_guard` lives, the first such
/// signal only sets a flag, which the run loop reads after every step: it finishes the step, flushes every
/// file, writes run.json with status "interrupted" and exits with 128 + the signal number. A second signal
/// ends the process at once (the default action), for a user who does not want to wait.
/// The guard also ignores SIGXFSZ, so that a file that outgrows `ulimit -f` fails its write() with EFBIG
/// (reported by checked_output.hpp) instead of killing the process without a word.
///
///     aancf_program::interrupt_guard guard;
///     while (...) { step(); if (int s = aancf_program::interrupt_guard::pending()) stop(s); }
#include <csignal>

namespace aancf_program {

class interrupt_guard {
public:
    interrupt_guard() {
        pending_signal() = 0;
        struct sigaction action {};
        action.sa_handler = &interrupt_guard::handle;
        sigemptyset(&action.sa_mask);
        action.sa_flags = SA_RESTART;
        for (int k = 0; k < 3; ++k) sigaction(signals[k], &action, &previous_[k]);
        struct sigaction ignore {};
        ignore.sa_handler = SIG_IGN;
        sigemptyset(&ignore.sa_mask);
        sigaction(SIGXFSZ, &ignore, &previous_file_size_);
    }
    interrupt_guard(const interrupt_guard&) = delete;
    interrupt_guard& operator=(const interrupt_guard&) = delete;
    ~interrupt_guard() {
        for (int k = 0; k < 3; ++k) sigaction(signals[k], &previous_[k], nullptr);
        sigaction(SIGXFSZ, &previous_file_size_, nullptr);
    }

    /// The signal received (SIGINT, SIGTERM or SIGHUP), or 0.
    static int pending() { return pending_signal(); }

private:
    static constexpr int signals[3] = {SIGINT, SIGTERM, SIGHUP};

    static volatile std::sig_atomic_t& pending_signal() {
        static volatile std::sig_atomic_t value = 0;
        return value;
    }
    static void handle(int signal) {
        if (pending_signal() != 0) {  // the second one: stop now
            std::signal(signal, SIG_DFL);
            std::raise(signal);
            return;
        }
        pending_signal() = signal;
    }

    struct sigaction previous_[3]{};
    struct sigaction previous_file_size_ {};
};

}  // namespace aancf_program
