#pragma once
/// @file checkpoint.hpp
/// The checkpoint of a program's run: everything that decides the rest of the run, so that a
/// restart (--restart FILE) continues it bit for bit. The format is docs/CHECKPOINT.md, version 4:
///
///     bytes 0-7     magic "AANCFCKP"
///     bytes 8-11    format version, uint32 little-endian (checkpoint_format_version)
///     bytes 12-19   payload length in bytes, uint64 little-endian
///     bytes 20-23   CRC-32 of the payload (zlib's crc32, the IEEE 802.3 polynomial), uint32 little-endian
///     bytes 24-     the payload: the fields of run_checkpoint in the order of encode_checkpoint(), written
///                   by aancf::state_writer (numbers little-endian, doubles bitwise, sizes uint64); the
///                   model's parts (stepper, simulation, monitors, mesh hook) each write their own state
///                   by the state protocol (save_state / load_state, aancf/adaptivity/policy_state.hpp)
///
/// A file that is truncated, corrupt (checksum), of another format version, or whose payload does not decode
/// into consistent parts is refused by read_checkpoint_file() with a checkpoint_error naming the file and
/// the reason; programs exit with status 2 (a bad --restart option) before they write anything.
///
///     aancf_program::write_checkpoint_file(folder.file("checkpoint.bin"), checkpoint);   // atomically
///     aancf_program::run_checkpoint c = aancf_program::read_checkpoint_file("out/a/checkpoint.bin");
#include <aancf/adaptivity/policy_state.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/io/state_stream.hpp>
#include <aancf/mesh/line_mesh.hpp>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "checked_output.hpp"

namespace aancf_program {

constexpr char checkpoint_magic[9] = "AANCFCKP";
/// 2: the stepper's history holds q_dd,n-2, h_n-2 and the fitted guess's weights (the quadratic and fitted
/// Newton starts); 1 had none of them.
constexpr std::uint32_t checkpoint_format_version = 4;
constexpr std::size_t checkpoint_header_bytes = 24;
/// The checkpoint's name in the output folder (rewritten atomically at every checkpoint; run.json names it).
constexpr const char* checkpoint_file_name = "checkpoint.bin";

/// A checkpoint that cannot be read: the message names the file and why.
class checkpoint_error : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

/// An output file at the checkpoint: its name in the folder, its length and the CRC-32 of those bytes.
struct output_file_mark {
    std::string name;
    std::uint64_t bytes = 0;
    std::uint32_t crc = 0;
};

/// Everything of a run at a checkpoint (docs/CHECKPOINT.md lists the fields in their order).
struct run_checkpoint {
    // --- what run it is
    std::string program;                                  ///< Model::name
    std::string aancf_version;                            ///< of the program that wrote it
    std::vector<std::vector<std::string>> command_lines;  ///< the run's, then each restart's overrides
    std::string parameters_json;                          ///< run.json "parameters" of the run that wrote it
    // --- where the outputs are
    double last_recorded_time = -1;  ///< the last output time whose rows were written [s] (-1: none)
    double next_vtk_time = 0;        ///< [s]
    std::vector<double> vtk_times;   ///< the frames written, in order (vtk/cable_NNNN.vtp)
    std::vector<output_file_mark> files;
    std::uint64_t mesh_changes = 0;  ///< logged (and written to events.csv) so far
    double integration_time = 0;     ///< wall time of the integration so far [s]
    // --- the model's state
    std::vector<aancf::line_mesh<double>::node> nodes;
    std::uint64_t next_node_id = 0, topology_version = 0;
    aancf::dynamic_state<double> state;
    // --- the states of the model's parts, each written by its owner's save_state (the state protocol of
    // aancf/adaptivity/policy_state.hpp) and loaded by its load_state: the stepper's (hht_index3, an
    // aancf::hht_stepper_state) and the simulation's (an aancf::simulation_state) follow the state in the
    // payload as they are (their readers know where they end); the others are strings in it.
    std::string stepper, simulation;
    std::string support_work, health, mesh_hook;  ///< run_health.hpp, mesh_options.hpp
    /// The error-controlled step's controller (aancf::step_controller_state); empty with fixed steps, and then not in
    /// the payload, which stays as it was.
    std::string step_control;
    /// A constant-tension winch's drive (aancf::tension_drive); empty without one, and then not in the payload.
    std::string winch_drive;
};

/// The payload (the fields in their documented order).
inline std::string encode_checkpoint(const run_checkpoint& c) {
    aancf::state_writer out;
    out.write_string(c.program);
    out.write_string(c.aancf_version);
    out.write_size(c.command_lines.size());
    for (const auto& line : c.command_lines) {
        out.write_size(line.size());
        for (const auto& arg : line) out.write_string(arg);
    }
    out.write_string(c.parameters_json);
    out.write_double(c.last_recorded_time);
    out.write_double(c.next_vtk_time);
    out.write_doubles(c.vtk_times);
    out.write_size(c.files.size());
    for (const auto& f : c.files) {
        out.write_string(f.name);
        out.write_u64(f.bytes);
        out.write_u32(f.crc);
    }
    out.write_u64(c.mesh_changes);
    out.write_double(c.integration_time);
    out.write_size(c.nodes.size());
    for (const auto& n : c.nodes) {
        out.write_size(n.id);
        out.write_double(n.s);
    }
    out.write_u64(c.next_node_id);
    out.write_u64(c.topology_version);
    out.write_double(c.state.t);
    out.write_vector(c.state.q);
    out.write_vector(c.state.q_dot);
    out.write_vector(c.state.q_ddot);
    out.write_vector(c.state.lambda);
    out.write_bytes(c.stepper);
    out.write_bytes(c.simulation);
    out.write_string(c.support_work);
    out.write_string(c.health);
    out.write_string(c.mesh_hook);
    // the optional parts: the step control's (kept, empty, before a winch drive's), the winch drive's
    if (!c.step_control.empty() || !c.winch_drive.empty()) out.write_string(c.step_control);
    if (!c.winch_drive.empty()) out.write_string(c.winch_drive);
    return out.bytes();
}

inline void check_consistency(const run_checkpoint& c, const aancf::simulation_state& simulation);

/// Decodes a payload and checks that its parts fit together (sizes, finite values, a valid mesh); throws
/// aancf::state_stream_error or checkpoint_error. It does not check it against a problem: restoring does.
inline run_checkpoint decode_checkpoint(const std::string& payload) {
    aancf::state_reader in(payload, "checkpoint payload");
    run_checkpoint c;
    c.program = in.read_string("program");
    c.aancf_version = in.read_string("aancf version");
    c.command_lines.resize(in.read_count("command lines", 8));
    for (auto& line : c.command_lines) {
        line.resize(in.read_count("command line", 8));
        for (auto& arg : line) arg = in.read_string("argument");
    }
    c.parameters_json = in.read_string("parameters");
    c.last_recorded_time = in.read_double("last recorded time");
    c.next_vtk_time = in.read_double("next vtk time");
    c.vtk_times = in.read_doubles("vtk times");
    c.files.resize(in.read_count("output files", 20));
    for (auto& f : c.files) {
        f.name = in.read_string("output file name");
        f.bytes = in.read_u64("output file length");
        f.crc = in.read_u32("output file crc");
    }
    c.mesh_changes = in.read_u64("mesh changes");
    c.integration_time = in.read_double("integration time");
    c.nodes.resize(in.read_count("nodes", 16));
    for (auto& n : c.nodes) {
        n.id = in.read_size("node id", ~std::uint64_t(0));
        n.s = in.read_double("node s");
    }
    c.next_node_id = in.read_u64("next node id");
    c.topology_version = in.read_u64("topology version");
    c.state.t = in.read_double("t");
    c.state.q = in.read_vector("q");
    c.state.q_dot = in.read_vector("q_dot");
    c.state.q_ddot = in.read_vector("q_ddot");
    c.state.lambda = in.read_vector("lambda");
    // the stepper's and the simulation's parts: read by their own formats, kept as the bytes they wrote
    const std::size_t stepper_from = in.position();
    aancf::hht_stepper_state stepper;
    stepper.load_state(in);
    const std::size_t simulation_from = in.position();
    aancf::simulation_state simulation;
    simulation.load_state(in);
    c.stepper = payload.substr(stepper_from, simulation_from - stepper_from);
    c.simulation = payload.substr(simulation_from, in.position() - simulation_from);
    c.support_work = in.read_string("support work");
    c.health = in.read_string("health");
    c.mesh_hook = in.read_string("mesh hook");
    if (in.remaining() != 0) {
        c.step_control = in.read_string("step control");
        if (!c.step_control.empty()) {
            aancf::state_reader controller(c.step_control, "checkpoint step control");
            aancf::step_controller_state().load_state(controller);
            controller.expect_end();
        }
    }
    if (in.remaining() != 0) {
        c.winch_drive = in.read_string("winch drive");
        if (c.winch_drive.empty()) throw checkpoint_error("inconsistent checkpoint: an empty winch drive");
    }
    in.expect_end();
    check_consistency(c, simulation);
    return c;
}

/// That a decoded checkpoint's parts fit together (a valid mesh, a state of its size, finite times and energies,
/// plain output file names); throws checkpoint_error naming what does not.
inline void check_consistency(const run_checkpoint& c, const aancf::simulation_state& simulation) {
    const auto fail = [](const std::string& what) { throw checkpoint_error("inconsistent checkpoint: " + what); };
    try {
        (void)aancf::line_mesh<double>::restore(c.nodes, static_cast<std::size_t>(c.next_node_id),
                                                static_cast<std::size_t>(c.topology_version));
    } catch (const std::invalid_argument& e) {
        fail(std::string("its mesh: ") + e.what());
    }
    // 4 coordinates per node in the plane, 6 in space (the run loop checks the dimension of its cable)
    const auto n = c.state.q.size();
    if (n != static_cast<Eigen::Index>(4 * c.nodes.size()) && n != static_cast<Eigen::Index>(6 * c.nodes.size()))
        fail("the state has " + std::to_string(n) + " coordinates for " + std::to_string(c.nodes.size()) + " nodes");
    for (const auto* v : {&c.state.q_dot, &c.state.q_ddot})
        if (v->size() != n)
            fail("the state has " + std::to_string(v->size()) + " coordinates for " + std::to_string(c.nodes.size()) +
                 " nodes");
    for (const auto* v : {&c.state.q, &c.state.q_dot, &c.state.q_ddot, &c.state.lambda})
        if (!v->allFinite()) fail("the state is not finite");
    if (!std::isfinite(c.state.t) || !(c.state.t >= 0)) fail("its time is not a finite time >= 0");
    for (double v : {simulation.dissipated, simulation.power, simulation.last_time, simulation.position.start,
                     c.integration_time, c.next_vtk_time, c.last_recorded_time})
        if (!std::isfinite(v)) fail("a time or energy is not finite");
    const double steps = simulation.position.steps;
    if (!(steps >= 0 && steps < 1e15 && steps == std::floor(steps))) fail("its run position is not a step count");
    if (simulation.position.start > c.state.t) fail("its run position starts after its time");
    if (c.last_recorded_time > c.state.t) fail("its outputs are ahead of its time");
    for (const auto& f : c.files)
        if (f.name.empty() || f.name.find('/') != std::string::npos || f.name.find('\0') != std::string::npos ||
            f.name == "." || f.name == "..")
            fail("an output file name is not a plain file name");
    // (a checkpoint without command lines, as aancf-run wrote at a signal before it stopped writing them, is
    // refused by the restart: as another program's, or for the missing command line)
}

/// The CRC-32 (zlib) of `bytes`.
inline std::uint32_t crc32_of(const std::string& bytes) {
    return static_cast<std::uint32_t>(
        ::crc32_z(0, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<z_size_t>(bytes.size())));
}

/// The whole file: header and payload.
inline std::string checkpoint_file_bytes(const run_checkpoint& c) {
    const std::string payload = encode_checkpoint(c);
    aancf::state_writer header;
    for (int k = 0; k < 8; ++k) header.write_bool(false);  // room for the magic, overwritten below
    header.write_u32(checkpoint_format_version);
    header.write_u64(payload.size());
    header.write_u32(crc32_of(payload));
    std::string bytes = header.bytes();
    bytes.replace(0, 8, checkpoint_magic, 8);
    return bytes + payload;
}

/// Checks the header and checksum of a checkpoint file's bytes and decodes its payload; throws
/// checkpoint_error "<what>: <reason>".
inline run_checkpoint parse_checkpoint_bytes(const std::string& bytes, const std::string& what) {
    const auto refuse = [&](const std::string& reason) -> run_checkpoint {
        throw checkpoint_error(what + ": " + reason);
    };
    if (bytes.size() < 8 || bytes.compare(0, 8, checkpoint_magic, 8) != 0)
        return refuse("not an aancf checkpoint (no \"AANCFCKP\" at its start)");
    if (bytes.size() < checkpoint_header_bytes)
        return refuse("truncated: " + std::to_string(bytes.size()) + " bytes, shorter than the header");
    const std::string rest = bytes.substr(8, checkpoint_header_bytes - 8);
    aancf::state_reader fields(rest, what);
    const std::uint32_t version = fields.read_u32("format version");
    const std::uint64_t length = fields.read_u64("payload length");
    const std::uint32_t crc = fields.read_u32("checksum");
    if (version != checkpoint_format_version)
        return refuse("format version " + std::to_string(version) + "; this program reads version " +
                      std::to_string(checkpoint_format_version));
    const std::uint64_t available = bytes.size() - checkpoint_header_bytes;
    if (length != available)
        return refuse(length > available
                          ? "truncated: the payload has " + std::to_string(available) + " of its " +
                                std::to_string(length) + " bytes"
                          : "corrupt: " + std::to_string(available - length) + " bytes follow the payload");
    const std::string payload = bytes.substr(checkpoint_header_bytes);
    if (crc32_of(payload) != crc) return refuse("corrupt: the checksum (CRC-32) of the payload does not match");
    try {
        return decode_checkpoint(payload);
    } catch (const aancf::state_stream_error& e) {
        return refuse(std::string("corrupt: ") + e.what());
    } catch (const checkpoint_error& e) {
        return refuse(e.what());
    }
}

/// The first `mark.bytes` bytes of `folder`/`mark.name` (the rows a run had written at its checkpoint, which
/// a restart copies), checked against the mark's CRC-32; throws checkpoint_error naming the file.
inline std::string output_prefix(const std::filesystem::path& folder, const output_file_mark& mark) {
    const std::filesystem::path source = folder / mark.name;
    std::ifstream in(source, std::ios::binary);
    if (!in) throw checkpoint_error(source.string() + ", the run's output up to the checkpoint, cannot be read");
    in.seekg(0, std::ios::end);
    const auto size = static_cast<std::uint64_t>(std::max<std::streamoff>(0, in.tellg()));
    if (size < mark.bytes)
        throw checkpoint_error(source.string() + " has " + std::to_string(size) + " bytes, fewer than the " +
                               std::to_string(mark.bytes) + " it had at the checkpoint");
    in.seekg(0);
    std::string prefix(static_cast<std::size_t>(mark.bytes), '\0');
    if (!in.read(prefix.data(), static_cast<std::streamsize>(prefix.size())))
        throw checkpoint_error("reading " + source.string() + " failed");
    if (crc32_of(prefix) != mark.crc)
        throw checkpoint_error(source.string() + " changed since the checkpoint (its first " +
                               std::to_string(mark.bytes) + " bytes have another CRC-32)");
    return prefix;
}

/// The name of VTK frame k (vtk/cable_NNNN.vtp, as aancf::vtk_collection numbers them).
inline std::string vtk_frame_name(std::size_t k) {
    std::string digits = std::to_string(k);
    if (digits.size() < 4) digits.insert(0, 4 - digits.size(), '0');
    return "cable_" + digits + ".vtp";
}

/// Writes the checkpoint to `path` atomically (`<path>.tmp`, then rename); throws output_error.
inline void write_checkpoint_file(const std::filesystem::path& path, const run_checkpoint& c) {
    write_file_atomically(path, checkpoint_file_bytes(c));
}

/// The largest checkpoint file read (about 550 bytes per element: 10,000 elements take 6 MB).
constexpr std::uint64_t max_checkpoint_bytes = std::uint64_t(1) << 30;

/// Reads and checks a checkpoint file; throws checkpoint_error naming the file and the reason.
inline run_checkpoint read_checkpoint_file(const std::filesystem::path& path) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error))
        throw checkpoint_error(path.string() + ": cannot be read (no such file, or not a regular file)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw checkpoint_error(path.string() + ": cannot be read (no permission)");
    std::string bytes;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
        bytes.append(chunk, static_cast<std::size_t>(in.gcount()));
        if (bytes.size() > max_checkpoint_bytes)
            throw checkpoint_error(path.string() + ": larger than " + std::to_string(max_checkpoint_bytes >> 20) +
                                   " MB, not a checkpoint");
    }
    if (in.bad()) throw checkpoint_error(path.string() + ": reading it failed");
    return parse_checkpoint_bytes(bytes, path.string());
}

}  // namespace aancf_program
