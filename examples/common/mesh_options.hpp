#pragma once
/// @file mesh_options.hpp
/// The mesh and adaptivity options of every program (falling_cable, taut_pulse, later aancf-run), in one
/// place: the options, their defaults (the paper's values, THEORY.md sections 4-5), their validation,
/// their run.json keys, and the mesh hook they select. A new mesh option or policy is added here once.
///
///     aancf_program::mesh_options mesh;                 // uniform, 6 elements
///     aancf_program::add_mesh_options(app, mesh);       // --mesh, --elements, --merge, --phi-max, ...
///     mesh.validate();                                  // throws std::invalid_argument naming the option
///     aancf_program::with_mesh_hook(mesh, [&](auto hook) { return run(..., std::move(hook)); });
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <aancf/adaptivity/adaptive_driver.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace aancf_program {

/// Throws std::invalid_argument "--<option> must be <condition>, got <value>".
[[noreturn]] inline void reject_option(const std::string& option, const std::string& condition,
                                       const std::string& value) {
    throw std::invalid_argument("--" + option + " must be " + condition + ", got " + value);
}

/// A number as the messages print it: the fewest significant digits (up to 17) that read back as v.
inline std::string format_number(double v) {
    std::string text;
    for (int digits = 6; digits <= 17; ++digits) {
        std::ostringstream s;
        s << std::setprecision(digits) << v;
        text = s.str();
        std::istringstream back(text);
        double read = 0;
        if ((back >> read) && read == v) break;
    }
    return text;
}

/// Throws unless v is positive and finite.
inline void require_positive_option(const char* option, double v) {
    if (!(std::isfinite(v) && v > 0)) reject_option(option, "positive and finite", format_number(v));
}

/// The mesh: uniform, or adaptive with the paper's bending-angle policy and a merge rule.
struct mesh_options {
    std::string mesh = "uniform";        ///< uniform | adaptive
    int elements = 6;                    ///< elements of the (initial) mesh
    // adaptive mesh (the paper's sect. 7-8; THEORY.md section 4)
    std::string merge = "plain";         ///< plain | continuity
    double phi_max = 0.6;                ///< divide when |phi| > phi_max [rad]
    double phi_min = 0.25;               ///< merge when |phi_i + phi_i+1| < phi_min [rad]
    double l_max = 0.9;                  ///< longest merged element [m]
    double delta0 = 1e-4;                ///< continuity merge: bound on |dq_d0| [m]
    double delta1 = 1e-2;                ///< continuity merge: bound on |dq_d1| [-]
    double min_length = 1e-3;            ///< shortest element a divide may make [m]
    int max_elements = 10000;            ///< most elements a divide may make
    int check_every = 1;                 ///< run the refinement policy after every check_every-th step

    bool adaptive() const { return mesh == "adaptive"; }

    /// The most elements the run can have (for the memory estimate of run_size.hpp).
    double largest_element_count() const {
        return adaptive() ? std::max(double(elements), double(max_elements)) : double(elements);
    }

    /// The options whose values bound the element count, for messages: "--elements" (and "--max-elements").
    std::string element_count_options() const {
        return adaptive() ? "--elements " + std::to_string(elements) + " / --max-elements " +
                                std::to_string(max_elements)
                          : "--elements " + std::to_string(elements);
    }

    /// Throws std::invalid_argument naming the option and its value.
    void validate() const {
        if (mesh != "uniform" && mesh != "adaptive") reject_option("mesh", "uniform or adaptive", mesh);
        if (elements < 1) reject_option("elements", ">= 1", std::to_string(elements));
        if (merge != "plain" && merge != "continuity") reject_option("merge", "plain or continuity", merge);
        require_positive_option("phi-max", phi_max);
        require_positive_option("phi-min", phi_min);
        if (!(phi_min < phi_max))
            reject_option("phi-min", "less than --phi-max (" + format_number(phi_max) + ")", format_number(phi_min));
        require_positive_option("l-max", l_max);
        require_positive_option("delta0", delta0);
        require_positive_option("delta1", delta1);
        require_positive_option("min-length", min_length);
        if (max_elements < 1) reject_option("max-elements", ">= 1", std::to_string(max_elements));
        if (check_every < 1) reject_option("check-every", ">= 1", std::to_string(check_every));
    }

    /// Adds the run.json keys of these options to `parameters`.
    void to_json(nlohmann::json& parameters) const {
        parameters["mesh"] = mesh;
        parameters["elements"] = elements;
        parameters["merge"] = merge;
        parameters["phi_max"] = phi_max;
        parameters["phi_min"] = phi_min;
        parameters["l_max"] = l_max;
        parameters["delta0"] = delta0;
        parameters["delta1"] = delta1;
        parameters["min_length"] = min_length;
        parameters["max_elements"] = max_elements;
        parameters["check_every"] = check_every;
    }
};

/// Registers the mesh options: --mesh and --elements, then the adaptive ones.
inline void add_mesh_options(CLI::App& app, mesh_options& m) {
    app.add_option("--mesh", m.mesh, "uniform | adaptive")->capture_default_str();
    app.add_option("--elements", m.elements, "number of (initial) elements")->capture_default_str();
    app.add_option("--merge", m.merge, "adaptive mesh: plain | continuity (continuity-optimised merge)")
        ->capture_default_str();
    app.add_option("--phi-max", m.phi_max, "adaptive: divide when |bending angle| > phi-max [rad]")
        ->capture_default_str();
    app.add_option("--phi-min", m.phi_min, "adaptive: merge when |phi_i + phi_i+1| < phi-min [rad]")
        ->capture_default_str();
    app.add_option("--l-max", m.l_max, "adaptive: longest merged element [m]")->capture_default_str();
    app.add_option("--delta0", m.delta0, "continuity merge: bound on the position jump |dq_d0| [m]")
        ->capture_default_str();
    app.add_option("--delta1", m.delta1, "continuity merge: bound on the slope jump |dq_d1| [-]")
        ->capture_default_str();
    app.add_option("--min-length", m.min_length, "adaptive: shortest element a divide may make [m]")
        ->capture_default_str();
    app.add_option("--max-elements", m.max_elements, "adaptive: most elements a divide may make")
        ->capture_default_str();
    app.add_option("--check-every", m.check_every, "adaptive: run the policy after every N-th step")
        ->capture_default_str();
}

/// The hook of a uniform mesh: never changes anything, logs nothing.
struct fixed_mesh {
    std::vector<aancf::adaptation_log_entry> none;
    template <class Simulation>
    bool operator()(Simulation&) { return false; }
    const std::vector<aancf::adaptation_log_entry>& events() const { return none; }
};

/// The adaptive driver of the paper's bending-angle policy with the given merge rule.
template <class MergeRule>
auto make_adaptive_driver(const mesh_options& m, MergeRule merge) {
    aancf::bending_angle_parameters<double> p;
    p.phi_max = m.phi_max;
    p.phi_min = m.phi_min;
    p.l_max = m.l_max;
    p.min_length = m.min_length;
    p.max_elements = static_cast<std::size_t>(m.max_elements);
    p.check_every = static_cast<std::size_t>(m.check_every);
    return aancf::paper_adaptive_driver(p, std::move(merge));
}

/// Calls run(hook) with the mesh hook the options select (a hook is what simulation::run_to calls after
/// every step; it has events(), the logged mesh changes) and returns its result.
template <class Run>
decltype(auto) with_mesh_hook(const mesh_options& m, Run&& run) {
    if (!m.adaptive()) return run(fixed_mesh{});
    if (m.merge == "plain") return run(make_adaptive_driver(m, aancf::plain_merge{}));
    return run(make_adaptive_driver(m, aancf::continuity_merge<double>(m.delta0, m.delta1)));
}

}  // namespace aancf_program
