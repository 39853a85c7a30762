#pragma once
/// @file run_outputs.hpp
/// The output writers of the run loop (run_loop_impl.hpp), one small type per file of program.hpp: each is
/// an observer of the output times that writes its rows of one, the same code in the plane and in space
/// (a position is written as its dim coordinates). `run_outputs` holds them all: it opens the files (after a
/// restart with the rows up to the checkpoint copied from its folder), passes each output time to them,
/// records what a checkpoint needs of them, and closes them.
///
///     aancf_program::run_outputs<Problem> outputs(p, tip_id);
///     outputs.open(folder, p.restart_from.get(), source_folder);
///     outputs.write_events(hook.events());
///     outputs.write({cable, state, energies, snapshot});     // history, probes, snapshots, curvature, shape, VTK
///     outputs.close();
#include <aancf/aancf.hpp>
#include <aancf/io/vtk.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "checked_output.hpp"
#include "checkpoint.hpp"
#include "program_options.hpp"

namespace aancf_program {

/// One output time as the writers see it: the cable on its current mesh, its state and energies, and
/// whether it is a snapshot time.
template <class Problem>
struct output_point {
    const Problem& cable;
    const aancf::dynamic_state<double>& state;
    const aancf::energy_sample& energies;
    bool snapshot;
};

/// Appends a position's coordinates (x,y or x,y,z) to the row being written.
template <class Point>
void write_position(row_file& file, const Point& r) {
    for (Eigen::Index d = 0; d < r.size(); ++d) file.cells(r(d));
}

/// More columns of history.csv, a program's own: their names (",a,b") and the writer of their cells.
template <class Problem>
struct history_extension {
    std::string columns;
    std::function<void(const Problem&, const aancf::dynamic_state<double>&, row_file&)> cells;
};

/// history.csv: the tip (the last node of the initial mesh) and the energies at every output time; with loads
/// added as types their potential (load_potential, in total), then the program's own columns.
template <class Problem>
struct history_writer {
    static constexpr int dim = Problem::dim, node_dofs = Problem::node_dofs;
    std::size_t tip_id;
    bool load_potential = false;
    history_extension<Problem> extension;
    void write(row_file& file, const output_point<Problem>& at) const {
        const auto& q = at.state.q;
        const auto tip = static_cast<Eigen::Index>(node_dofs * *at.cable.mesh().index_of(tip_id));
        const auto& e = at.energies;
        file.cells(at.state.t, double(at.cable.mesh().element_count()));
        write_position(file, q.template segment<dim>(tip));
        write_position(file, at.state.q_dot.template segment<dim>(tip));
        file.cells(e.kinetic, e.strain, e.gravity, e.dissipated, e.total);
        if (load_potential) file.cells(e.loads);
        if (extension.cells) extension.cells(at.cable, at.state, file);
        file.end_row();
    }
    /// The header's columns after `total`.
    std::string more_columns() const { return (load_potential ? ",load_potential" : "") + extension.columns; }
};

/// probes.csv: the material points of --probes at every output time.
template <class Problem>
struct probe_writer {
    static constexpr int node_dofs = Problem::node_dofs, element_dofs = Problem::element_dofs;
    const std::vector<double>& probes;
    void write(row_file& file, const output_point<Problem>& at) const {
        const auto& mesh = at.cable.mesh();
        for (double s : probes) {
            const std::size_t i = mesh.element_containing(s);
            const auto& element = at.cable.element(i);
            const double x = std::clamp(s - mesh.element_start(i), 0.0, element.length());
            file.cells(at.state.t, s);
            write_position(file, element.position(at.state.q.template segment<element_dofs>(node_dofs * i), x));
            file.end_row();
        }
    }
};

/// snapshots.csv: every node at a snapshot time.
template <class Problem>
struct snapshot_writer {
    static constexpr int dim = Problem::dim, node_dofs = Problem::node_dofs;
    void write(row_file& file, const output_point<Problem>& at) const {
        const auto& mesh = at.cable.mesh();
        for (std::size_t j = 0; j < mesh.node_count(); ++j) {
            file.cells(at.state.t, double(j), mesh.node_at(j).s);
            write_position(file, at.state.q.template segment<dim>(static_cast<Eigen::Index>(node_dofs * j)));
            file.end_row();
        }
    }
};

/// curvature.csv and shape.csv at a snapshot time: `samples` points per element (shape: the element's end
/// only on the last element, the others' ends are the next ones' starts).
template <class Problem>
struct curvature_and_shape_writer {
    static constexpr int node_dofs = Problem::node_dofs, element_dofs = Problem::element_dofs;
    int samples;
    void write(row_file& curvature, row_file& shape, const output_point<Problem>& at) const {
        const auto& mesh = at.cable.mesh();
        for (std::size_t i = 0; i < mesh.element_count(); ++i) {
            const auto& element = at.cable.element(i);
            const auto qe = at.state.q.template segment<element_dofs>(node_dofs * i);
            for (int k = 0; k < samples; ++k) {
                const double x = element.length() * k / (samples - 1);
                curvature.row(at.state.t, mesh.element_start(i) + x, aancf::curvature_scalar(element.curvature(qe, x)));
                if (k + 1 < samples || i + 1 == mesh.element_count()) {
                    shape.cells(at.state.t, mesh.element_start(i) + x);
                    write_position(shape, element.position(qe, x));
                    shape.end_row();
                }
            }
        }
    }
};

/// vtk/: a ParaView frame of the centre line at the first output time at or after every multiple of
/// --vtk-every.
class vtk_writer {
public:
    vtk_writer(double every, int samples, double time_tolerance)
        : every_(every), samples_(samples), tolerance_(time_tolerance) {}

    /// Opens vtk/ in `folder`; after a restart, with the frames up to the checkpoint copied from `source`.
    void open(const std::filesystem::path& folder, const run_checkpoint* restart, const std::filesystem::path& source) {
        if (restart) next_time_ = restart->next_vtk_time;  // kept as it was when no frames are written now
        if (!(every_ > 0)) return;
        collection_ = std::make_unique<aancf::vtk_collection>(folder / "vtk", "cable");
        if (!restart || restart->vtk_times.empty()) return;
        std::vector<aancf::vtk_collection::entry> frames;
        for (std::size_t k = 0; k < restart->vtk_times.size(); ++k) {
            const std::string name = vtk_frame_name(k);
            std::error_code error;
            std::filesystem::copy_file(source / "vtk" / name, folder / "vtk" / name,
                                       std::filesystem::copy_options::overwrite_existing, error);
            if (error)
                throw output_error("copying " + (source / "vtk" / name).string() + " failed: " + error.message());
            frames.push_back({restart->vtk_times[k], name});
        }
        collection_->resume(std::move(frames));
    }

    template <class Problem>
    void write(const output_point<Problem>& at) {
        const double t = at.state.t;
        if (!collection_ || t < next_time_ - tolerance_) return;
        collection_->write(t, aancf::sample_centre_line(at.cable, at.state.q, samples_));
        next_time_ = (std::floor((t + tolerance_) / every_) + 1) * every_;
    }

    /// The checkpoint's next frame time and the frames written so far.
    void save(run_checkpoint& c) const {
        c.next_vtk_time = next_time_;
        if (collection_)
            for (const auto& frame : collection_->entries()) c.vtk_times.push_back(frame.t);
    }

private:
    double every_;
    int samples_;
    double tolerance_;
    double next_time_ = 0;
    std::unique_ptr<aancf::vtk_collection> collection_;
};

/// All output files of a run (program.hpp lists them with their headers).
template <class Problem>
class run_outputs {
public:
    static constexpr bool spatial = Problem::dim == 3;

    /// load_potential: the problem has loads added as types (history.csv's load_potential column).
    run_outputs(const program_parameters& p, std::size_t tip_id, double time_tolerance, bool load_potential = false,
                history_extension<Problem> extension = {})
        : history_writer_{tip_id, load_potential, std::move(extension)},
          probe_writer_{p.output.probes},
          shape_writer_{p.output.curvature_samples},
          vtk_(p.output.vtk_every, p.output.curvature_samples, time_tolerance),
          probes_wanted_(!p.output.probes.empty()) {}

    /// Creates the files in `folder` with their headers; after a restart, with their rows up to the checkpoint
    /// copied from `source` (checked against their CRC-32 again).
    void open(const std::filesystem::path& folder, const run_checkpoint* restart, const std::filesystem::path& source) {
        if (restart) last_recorded_time_ = restart->last_recorded_time;
        for (const auto& slot : slots()) {
            if (!slot.wanted) continue;
            *slot.file = row_file(folder / slot.name);
            const output_file_mark* mark = nullptr;
            if (restart)
                for (const auto& m : restart->files)
                    if (m.name == slot.name) mark = &m;
            if (mark) {
                slot.file->text(output_prefix(source, *mark));
                slot.file->flush();
            } else {
                slot.file->text(slot.header);
            }
        }
        vtk_.open(folder, restart, source);
    }

    /// events.csv: the mesh changes logged since the last call.
    void write_events(const std::vector<aancf::adaptation_log_entry>& log) {
        for (; events_written_ < log.size(); ++events_written_) {
            const auto& e = log[events_written_];
            events_.row(e.t, aancf::to_string(e.action), e.element, e.x0, e.x1, e.length, e.dq_d0, e.dq_d1,
                        e.energy_before, e.energy_after);
        }
        events_.flush();
    }

    /// The rows of one output time: the VTK frame if one is due, history and probes, and at a snapshot time
    /// snapshots, curvature and shape.
    void write(const output_point<Problem>& at) {
        last_recorded_time_ = at.state.t;
        vtk_.write(at);
        history_writer_.write(history_, at);
        probe_writer_.write(probes_, at);
        history_.flush();
        probes_.flush();
        if (!at.snapshot) return;
        snapshot_writer<Problem>{}.write(snapshots_, at);
        shape_writer_.write(curvature_, shape_, at);
        snapshots_.flush();
        curvature_.flush();
        shape_.flush();
    }

    /// The last output time whose rows were written (-1: none).
    double last_recorded_time() const { return last_recorded_time_; }

    /// What a checkpoint records of the outputs: the files' lengths and CRC-32 (flushed first), the VTK frames.
    void save(run_checkpoint& c) {
        c.last_recorded_time = last_recorded_time_;
        vtk_.save(c);
        for (const auto& slot : slots()) {
            if (slot.file->path().empty()) continue;
            slot.file->flush();
            c.files.push_back({slot.name, slot.file->bytes_written(), slot.file->crc()});
        }
    }

    /// Flushes and closes every file; throws output_error.
    void close() {
        for (auto* file : {&history_, &events_, &snapshots_, &curvature_, &shape_, &probes_}) file->close();
    }

private:
    /// An output file: its name in the folder, its header, whether this run writes it.
    struct slot {
        const char* name;
        std::string header;
        bool wanted;
        row_file* file;
    };
    /// The headers of program.hpp; in space with z (and curvature.csv has |kappa|).
    std::vector<slot> slots() {
        return {
            {"history.csv",
             (spatial ? "t,elements,tip_x,tip_y,tip_z,tip_vx,tip_vy,tip_vz,kinetic,strain,gravity,dissipated,total"
                      : "t,elements,tip_x,tip_y,tip_vx,tip_vy,kinetic,strain,gravity,dissipated,total") +
                 history_writer_.more_columns() + "\n",
             true, &history_},
            {"events.csv", "t,action,element,x0,x1,length,dq_d0,dq_d1,energy_before,energy_after\n", true, &events_},
            {"snapshots.csv", spatial ? "t,node,s,x,y,z\n" : "t,node,s,x,y\n", true, &snapshots_},
            {"curvature.csv", "t,s,curvature\n", true, &curvature_},
            {"shape.csv", spatial ? "t,s,x,y,z\n" : "t,s,x,y\n", true, &shape_},
            {"probes.csv", spatial ? "t,s,x,y,z\n" : "t,s,x,y\n", probes_wanted_, &probes_}};
    }

    history_writer<Problem> history_writer_;
    probe_writer<Problem> probe_writer_;
    curvature_and_shape_writer<Problem> shape_writer_;
    vtk_writer vtk_;
    bool probes_wanted_;
    row_file history_, events_, snapshots_, curvature_, shape_, probes_;
    std::size_t events_written_ = 0;
    double last_recorded_time_ = -1;
};

}  // namespace aancf_program
