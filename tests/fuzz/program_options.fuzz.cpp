// Fuzz target: the command line of the example programs, parsed and validated by the shared program layer
// (examples/common/program_options.hpp), as falling_cable and taut_pulse do before they write anything.
//
// Input: the first byte picks the program (even: falling_cable, odd: taut_pulse); the rest is the argument
// list, one argument per line. Nothing is run and nothing is written. A finding is any exception other
// than the documented refusals, a sanitizer report, or a broken invariant of accepted parameters:
//   - a refusal has exit status 2 and a message that starts with the program's name; --help has status 0;
//   - accepted parameters are finite and in their documented ranges (docs/PARAMETERS.md), the size of the
//     run is within --max-steps and --max-memory, the output times are sorted from 0 to t-end, and
//     run.json's parameters serialise.
// Built with libFuzzer by scripts/fuzz.sh (clang); replayed over the corpus in tests/fuzz/corpus by
// fuzz_replay.cpp with the normal compiler (ctest fuzz.program_options.replay).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "falling_cable_model.hpp"
#include "program_options.hpp"
#include "taut_pulse_model.hpp"

namespace {

void require(bool condition, const char* what) {
    if (condition) return;
    std::fprintf(stderr, "program_options fuzz: invariant broken: %s\n", what);
    std::abort();
}

bool in(double v, double low, double high) { return std::isfinite(v) && v >= low && v <= high; }

template <class Model>
void check(const std::vector<std::string>& args) {
    Model model;
    aancf_program::program_parameters p;
    const auto outcome = aancf_program::parse_and_validate(model, p, args);
    if (!outcome.proceed) {
        require(outcome.exit_status == 0 || outcome.exit_status == 2, "a refusal exits with 0 (--help) or 2");
        require(!outcome.message.empty(), "a refusal says why");
        if (outcome.exit_status == 2)
            require(outcome.message.rfind(Model::name, 0) == 0, "a refusal's message starts with the program");
        return;
    }
    const auto& i = p.integrator;
    const auto& o = p.output;
    require(in(i.t_end, 1e-300, 1e300) && in(i.dt, 1e-300, 1e300), "t-end and dt positive and finite");
    require(in(i.alpha, -1.0 / 3, 0), "alpha in [-1/3, 0]");
    require(in(o.output_every, 1e-300, 1e300) && in(o.vtk_every, 0, 1e300), "output intervals");
    require(p.mesh.elements >= 1 && p.mesh.max_elements >= 1 && p.mesh.check_every >= 1, "mesh counts");
    require(p.cable.length > 0 && std::isfinite(p.cable.length), "length");
    for (double s : o.snapshots) require(in(s, 0, i.t_end), "snapshots in [0, t-end]");
    for (double s : o.probes) require(in(s, 0, p.cable.length), "probes in [0, length]");
    require(in(p.checkpoint.every, 0, 1e300), "checkpoint interval non-negative and finite");
    require(o.curvature_samples >= 2 && o.curvature_samples <= aancf_program::max_curvature_samples, "samples");
    const aancf_program::run_size size(p);
    require(size.steps >= 1 && size.steps <= p.limits.max_steps, "steps within --max-steps");
    require(size.steps + size.output_times <= p.limits.max_steps, "steps and output times within --max-steps");
    require(size.memory_mb <= p.limits.max_memory, "memory estimate within --max-memory");
    if (size.output_times <= 1e5) {  // larger lists are valid but slow to build here
        const auto times = aancf_program::output_times(p);
        require(!times.empty() && times.front() == 0 && times.back() == i.t_end, "output times from 0 to t-end");
        for (std::size_t k = 1; k < times.size(); ++k) require(times[k] > times[k - 1], "output times increase");
        require(double(times.size()) <= size.output_times, "the estimate bounds the output times");
    }
    require(!aancf_program::report_text(aancf_program::initial_report(model, p)).empty(),
            "run.json parameters serialise");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    std::vector<std::string> args;
    std::string current;
    for (std::size_t k = 1; k < size; ++k) {
        const char c = static_cast<char>(data[k]);
        if (c == '\n') {
            args.push_back(current);
            current.clear();
        } else {
            current += c;
        }
    }
    if (!current.empty()) args.push_back(current);
    if (data[0] % 2 == 0)
        check<falling_cable_model>(args);
    else
        check<taut_pulse_model>(args);
    return 0;
}
