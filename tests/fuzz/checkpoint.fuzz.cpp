// Fuzz target: checkpoint files (examples/common/checkpoint.hpp, docs/CHECKPOINT.md), as a restart reads them:
// the header and checksum, the payload's decoding and consistency checks, and the restore of every part
// that decodes into a small cable (falling_cable's, 6 elements, clamped at node 0): the mesh, the stepper
// with its kept factorisation, and the state of an adaptive driver whose look-ahead estimator keeps one
// (policy_state.hpp). (The health monitors' and support work's streams are read by the same state_reader.)
//
// Input: the first byte picks the mode; the rest is a whole checkpoint file (even first byte) or a payload
// (odd first byte), given the header it needs (its length and a correct CRC-32), so that the fuzzer reaches
// the decoder past the checksum. A finding is any exception other than the documented refusals
// (checkpoint_error, state_stream_error, std::invalid_argument, step_failure), a sanitizer report, or a
// restored state that is not what was decoded.
// Built with libFuzzer by scripts/fuzz.sh checkpoint (clang); replayed over tests/fuzz/corpus/checkpoint by
// fuzz_replay.cpp with the normal compiler (ctest fuzz.checkpoint.replay).
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/adaptivity/adaptive_driver.hpp>
#include <aancf/adaptivity/policy_state.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/linear_solver/chain.hpp>
#include <aancf/model/constraints.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "checkpoint.hpp"

namespace {

void require(bool condition, const char* what) {
    if (condition) return;
    std::fprintf(stderr, "checkpoint fuzz: invariant broken: %s\n", what);
    std::abort();
}

using problem_type = aancf::cable_problem<aancf::ancf_cable_element<double>>;

problem_type make_cable() {
    problem_type cable(aancf::line_mesh<double>(3.0, 6),
                       aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1), {}, {0.0, -9.81});
    cable.add_constraint(aancf::clamped_node<double>(0, {0, 0}, {1, 0}));
    return cable;
}

/// Restores every part of `c` that fits the cable; refusals are the documented exceptions.
void restore(const aancf_program::run_checkpoint& c) {
    auto cable = make_cable();
    aancf::hht_index3<aancf::chain_solver> stepper;
    try {
        cable.restore_mesh(aancf::line_mesh<double>::restore(c.nodes, static_cast<std::size_t>(c.next_node_id),
                                                             static_cast<std::size_t>(c.topology_version)));
        require(cable.mesh().node_count() == c.nodes.size() && cable.topology_version() == c.topology_version,
                "the restored mesh is the checkpoint's");
        aancf::hht_stepper_state saved;
        aancf::state_reader saved_in(c.stepper, "stepper");
        saved.load_state(saved_in);
        aancf::load_state_bytes(stepper, c.stepper, "stepper");
        stepper.restart_from_checkpoint(cable, c.state);
        require(stepper.counters().steps == saved.counters.steps, "the restored counters are the checkpoint's");
        require(stepper.history().force_history == saved.history.force_history,
                "the restored history is the checkpoint's");
        require(aancf::state_bytes(stepper).size() == c.stepper.size() || !saved.factorization_valid,
                "a restarted stepper saves a state of the checkpoint's size");
    } catch (const std::invalid_argument&) {
    } catch (const aancf::step_failure&) {}
    // the mesh hook's state: an adaptive driver whose look-ahead estimator keeps one (policy_state.hpp)
    aancf::adaptive_driver driver(aancf::look_ahead(aancf::bending_angle_estimator{}, 0.025),
                                  aancf::threshold_marker(0.6, 0.25));
    try {
        aancf::load_state_bytes(driver, c.mesh_hook, "mesh hook");
        require(aancf::state_bytes(driver) == c.mesh_hook, "a loaded driver state saves to the same bytes");
    } catch (const aancf::state_stream_error&) {}
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    if (data[0] % 2 == 1) {  // a payload: give it the header it needs
        aancf::state_writer header;
        header.write_u32(aancf_program::checkpoint_format_version);
        header.write_u64(bytes.size());
        header.write_u32(aancf_program::crc32_of(bytes));
        bytes = std::string(aancf_program::checkpoint_magic, 8) + header.bytes() + bytes;
    }
    aancf_program::run_checkpoint c;
    try {
        c = aancf_program::parse_checkpoint_bytes(bytes, "fuzz input");
    } catch (const aancf_program::checkpoint_error& e) {
        require(std::string(e.what()).rfind("fuzz input: ", 0) == 0, "a refusal names the file");
        return 0;
    }
    // what decodes encodes back to the same bytes (every field is read and written in the same order)
    require(aancf_program::checkpoint_file_bytes(c) == bytes, "a decoded checkpoint encodes to its own bytes");
    restore(c);
    return 0;
}
