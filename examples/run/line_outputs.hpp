#pragma once
/// @file line_outputs.hpp
/// aancf-run's files about the forces along the cable and at its supports (docs/SCENARIOS.md, "Outputs"):
///   reactions.csv  t,node,s,fx,fy[,fz]: the force each supported node's supports apply to the cable
///                  (aancf/assembly/reactions.hpp), at every output time of a dynamic run;
///   sensors.csv    t,s,x,y[,z],axial_force,bending_moment,seabed_force at [output] sensors, at every output
///                  time (dynamic) or once (static, t = 0);
///   envelope.csv   s,axial_force_min,axial_force_max,bending_moment_max,seabed_force_max at [output] envelope
///                  points uniformly spaced along s, over all output times (written at the end of the run);
/// and, with a seabed, the contact's extent: history.csv's contact_length,touchdown_s and result.json's
/// contact_length, touchdown_s, touchdown (contact_extent).
/// The bending moment is its size in space and signed in the plane (the envelope takes its largest size);
/// seabed_force is the bed's normal force per unit length there (THEORY.md section 10.4), 0 without a bed.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <aancf/assembly/reactions.hpp>
#include <aancf/loads/seabed_contact.hpp>
#include <aancf/scenario/scenario.hpp>
#include <aancf/scenario/scenario_problem.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "checked_output.hpp"
#include "run_folder.hpp"

namespace aancf_run_outputs {

/// Where the cable touches the bed: the material length in contact (penetration > 0) [m] and the end of the
/// first contact interval counted from s = 0 with its position, if the cable touches the bed at s = 0
/// (penetration >= 0 there: an anchor at the bed's height counts).
template <int Dim>
struct seabed_contact_extent {
    double length = 0;
    std::optional<double> touchdown_s;
    Eigen::Matrix<double, Dim, 1> touchdown = Eigen::Matrix<double, Dim, 1>::Zero();
};

/// The contact extent of configuration q on `bed`, from the penetration at `samples` intervals per element with
/// the crossings interpolated linearly (the cubic's penetration between them: 1/(8 samples^2) of its second
/// difference, far below the bed's penetration itself at 32).
template <class Problem, class Bed>
seabed_contact_extent<Problem::dim> contact_extent(const Problem& cable, const Eigen::VectorXd& q, const Bed& bed,
                                                   int samples = 32) {
    constexpr int node_dofs = Problem::node_dofs, element_dofs = Problem::element_dofs;
    seabed_contact_extent<Problem::dim> out;
    const auto& mesh = cable.mesh();
    bool in_first = false, first_done = false;
    for (std::size_t i = 0; i < mesh.element_count(); ++i) {
        const auto& element = cable.element(i);
        const auto e = q.template segment<element_dofs>(node_dofs * static_cast<Eigen::Index>(i));
        const double s0 = mesh.element_start(i), h = element.length();
        double x_prev = 0, d_prev = bed.penetration(element.position(e, 0.0));
        if (i == 0) in_first = d_prev >= 0;  // on the bed, or touching it (an anchor at the bed's height)
        for (int k = 1; k <= samples; ++k) {
            const double x = h * k / samples, d = bed.penetration(element.position(e, x));
            const bool a = d_prev > 0, b = d > 0;
            const double cross = a != b ? x_prev + (x - x_prev) * d_prev / (d_prev - d) : x;
            if (a && b) out.length += x - x_prev;
            if (a != b) out.length += a ? cross - x_prev : x - cross;
            if (in_first && !first_done && a && !b) {
                out.touchdown_s = s0 + cross;
                out.touchdown = element.position(e, cross);
                first_done = true;
            }
            x_prev = x;
            d_prev = d;
        }
    }
    if (in_first && !first_done) {  // the whole cable lies on the bed
        out.touchdown_s = mesh.length();
        out.touchdown = cable.tip_position(q);
    }
    return out;
}

/// The section forces and the bed's force at material point s of configuration (q, q_dot).
struct line_sample {
    double axial_force = 0, bending_moment = 0, seabed_force = 0;
};

template <class Problem>
class line_outputs {
public:
    static constexpr int dim = Problem::dim, node_dofs = Problem::node_dofs, element_dofs = Problem::element_dofs;
    using space_vector = Eigen::Matrix<double, dim, 1>;

    /// Opens the files the scenario asks for in `folder` (reactions.csv only if `reactions`: dynamic runs).
    line_outputs(const aancf::scenarios::scenario& s, const aancf_program::run_folder& folder, bool reactions) : s_(s) {
        if (s.seabed.given) bed_.emplace(aancf::scenarios::scenario_seabed<dim>(s));
        if (reactions) {
            reactions_ = aancf_program::row_file(folder.file("reactions.csv"));
            reactions_.text(dim == 3 ? "t,node,s,fx,fy,fz\n" : "t,node,s,fx,fy\n");
        }
        if (!s.output.sensors.empty()) {
            sensors_ = aancf_program::row_file(folder.file("sensors.csv"));
            sensors_.text(dim == 3 ? "t,s,x,y,z,axial_force,bending_moment,seabed_force\n"
                                   : "t,s,x,y,axial_force,bending_moment,seabed_force\n");
        }
        if (s.output.envelope > 0) {
            envelope_path_ = folder.file("envelope.csv");
            const int n = s.output.envelope;
            for (int k = 0; k < n; ++k) envelope_.push_back({s.cable.length * k / (n - 1)});
        }
    }

    /// The rows of time t: reactions (with the multipliers lambda), sensors, and the envelope's update.
    void write(const Problem& cable, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot,
               const Eigen::VectorXd& lambda) {
        if (reactions_.is_open()) {
            for (const auto& r : aancf::support_reactions(cable, t, q, lambda)) {
                reactions_.cells(t, double(r.node_id), r.s);
                for (int d = 0; d < dim; ++d) reactions_.cells(r.force(d));
                reactions_.end_row();
            }
            reactions_.flush();
        }
        if (sensors_.is_open()) {
            for (double s : s_.output.sensors) {
                const auto [r, f] = sample(cable, q, q_dot, s);
                sensors_.cells(t, s);
                for (int d = 0; d < dim; ++d) sensors_.cells(r(d));
                sensors_.cells(f.axial_force, f.bending_moment, f.seabed_force);
                sensors_.end_row();
            }
            sensors_.flush();
        }
        for (auto& point : envelope_) {
            const line_sample f = sample(cable, q, q_dot, point.s).second;
            point.axial_min = std::min(point.axial_min, f.axial_force);
            point.axial_max = std::max(point.axial_max, f.axial_force);
            point.moment_max = std::max(point.moment_max, std::abs(f.bending_moment));
            point.seabed_max = std::max(point.seabed_max, f.seabed_force);
        }
    }

    /// Closes the files and writes envelope.csv (if asked for and at least one time was written); throws
    /// aancf_program::output_error if a write fails.
    void close() {
        if (reactions_.is_open()) reactions_.close();
        if (sensors_.is_open()) sensors_.close();
        if (envelope_.empty() || !(envelope_.front().axial_min <= envelope_.front().axial_max)) return;
        aancf_program::row_file file(envelope_path_);
        file.text("s,axial_force_min,axial_force_max,bending_moment_max,seabed_force_max\n");
        for (const auto& p : envelope_) file.row(p.s, p.axial_min, p.axial_max, p.moment_max, p.seabed_max);
        file.close();
    }

    /// The reactions as result.json lists them: [{node, s, force}].
    static nlohmann::json reactions_json(const Problem& cable, const Eigen::VectorXd& q, const Eigen::VectorXd& mu) {
        nlohmann::json out = nlohmann::json::array();
        for (const auto& r : aancf::support_reactions(cable, 0.0, q, mu)) {
            nlohmann::json force = nlohmann::json::array();
            for (int d = 0; d < dim; ++d) force.push_back(r.force(d));
            out.push_back({{"node", r.node_id}, {"s", r.s}, {"force", force}});
        }
        return out;
    }

private:
    struct envelope_point {
        double s = 0;
        double axial_min = std::numeric_limits<double>::infinity();
        double axial_max = -std::numeric_limits<double>::infinity();
        double moment_max = 0, seabed_max = 0;
    };

    /// The position and the section forces at s.
    std::pair<space_vector, line_sample> sample(const Problem& cable, const Eigen::VectorXd& q,
                                                const Eigen::VectorXd& q_dot, double s) const {
        const auto& mesh = cable.mesh();
        const std::size_t i = mesh.element_containing(s);
        const auto& element = cable.element(i);
        const double x = std::clamp(s - mesh.element_start(i), 0.0, element.length());
        const auto e = q.template segment<element_dofs>(node_dofs * static_cast<Eigen::Index>(i));
        const auto e_dot = q_dot.template segment<element_dofs>(node_dofs * static_cast<Eigen::Index>(i));
        line_sample f;
        f.axial_force = aancf::scenarios::axial_force(element, cable.properties(), e, x);
        f.bending_moment = aancf::scenarios::bending_moment(element, cable.properties(), e, x);
        const space_vector r = element.position(e, x);
        if (bed_)
            f.seabed_force =
                aancf::seabed_normal_force(*bed_, s_.cable.diameter_hydro, r, space_vector(element.position(e_dot, x)));
        return {r, f};
    }

    const aancf::scenarios::scenario& s_;
    std::optional<aancf::seabed<double, dim>> bed_;
    aancf_program::row_file reactions_, sensors_;
    std::filesystem::path envelope_path_;
    std::vector<envelope_point> envelope_;
};

}  // namespace aancf_run_outputs
