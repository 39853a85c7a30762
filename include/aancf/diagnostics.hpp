#pragma once
/// @file diagnostics.hpp
/// Where the library's diagnostics go: one process-wide sink that a program may replace, instead of
/// unconditional prints. A diagnostic is something the user should know but that is not an error (an
/// error throws): a solver fallback, a health warning of a run, a step that had to be halved.
///
///     aancf::set_diagnostic_sink([](const aancf::diagnostic& d) { my_log(d.source, d.message); });
///     aancf::set_diagnostic_sink(aancf::silent_diagnostics);     // nothing at all
///     {
///         aancf::scoped_diagnostic_sink capture([&](const aancf::diagnostic& d) { seen.push_back(d); });
///         ...                                                     // the previous sink is back afterwards
///     }
///
/// The default sink writes "aancf: <source>: <message>" to std::cerr. Whoever reports decides how often
/// (e.g. once per run or per mesh topology); the sink writes every diagnostic it is given.
#include <functional>
#include <iostream>
#include <string>
#include <utility>

namespace aancf {

enum class diagnostic_level { info, warning };

inline const char* to_string(diagnostic_level level) { return level == diagnostic_level::info ? "info" : "warning"; }

/// One diagnostic: its level, the part of the library that reports it ("schur_complement_solver", ...)
/// and a message meant for a person.
struct diagnostic {
    diagnostic_level level;
    std::string source;
    std::string message;
};

using diagnostic_sink = std::function<void(const diagnostic&)>;

/// The default sink: "aancf: <source>: <message>" on std::cerr.
inline void stderr_diagnostics(const diagnostic& d) {
    std::cerr << "aancf: " << d.source << ": " << (d.level == diagnostic_level::warning ? "warning: " : "") << d.message
              << '\n';
}

/// A sink that drops everything.
inline void silent_diagnostics(const diagnostic&) {}

namespace detail {
inline diagnostic_sink& current_diagnostic_sink() {
    static diagnostic_sink sink = stderr_diagnostics;
    return sink;
}
}  // namespace detail

/// Replaces the process-wide sink (an empty function means silent_diagnostics); returns the previous one.
inline diagnostic_sink set_diagnostic_sink(diagnostic_sink sink) {
    if (!sink) sink = silent_diagnostics;
    return std::exchange(detail::current_diagnostic_sink(), std::move(sink));
}

/// Sends a diagnostic to the current sink.
inline void report_diagnostic(diagnostic_level level, std::string source, std::string message) {
    detail::current_diagnostic_sink()(diagnostic{level, std::move(source), std::move(message)});
}

/// Installs a sink for the lifetime of this object and restores the previous one afterwards.
class scoped_diagnostic_sink {
public:
    explicit scoped_diagnostic_sink(diagnostic_sink sink) : previous_(set_diagnostic_sink(std::move(sink))) {}
    scoped_diagnostic_sink(const scoped_diagnostic_sink&) = delete;
    scoped_diagnostic_sink& operator=(const scoped_diagnostic_sink&) = delete;
    ~scoped_diagnostic_sink() { set_diagnostic_sink(std::move(previous_)); }

private:
    diagnostic_sink previous_;
};

}  // namespace aancf
