#pragma once
/// @file mesh_options.hpp
/// The mesh and adaptivity options of every program (falling_cable, taut_pulse, later aancf-run), in one
/// place: the options, their defaults (the paper's values, THEORY.md sections 4-5), their validation,
/// their run.json keys, and the mesh hook they select. A new mesh option or policy is added here once.
///
///     aancf_program::mesh_options mesh;                 // uniform, 6 elements
///     aancf_program::add_mesh_options(app, mesh);       // --mesh, --elements, --merge, --phi-max, ...
///     mesh.validate();                                  // throws std::invalid_argument naming the option
///     aancf_program::with_mesh_hook<problem_type>(mesh, [&](auto hook) { return run(..., std::move(hook)); });
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <aancf/adaptivity/adaptive_driver.hpp>
#include <aancf/adaptivity/any_policy.hpp>
#include <aancf/adaptivity/curvature_jump_estimator.hpp>
#include <aancf/adaptivity/look_ahead.hpp>
#include <aancf/adaptivity/recovery_estimator.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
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

/// The mesh: uniform, graded, or adaptive with the policies of include/aancf/adaptivity (docs/ADAPTIVITY.md).
/// The defaults are the paper's AANCF (bending angle, thresholds phi_max / phi_min, bisection, l_max 0.9 m).
struct mesh_options {
    std::string mesh = "uniform";        ///< uniform | graded | adaptive
    int elements = 6;                    ///< elements of the (initial) mesh
    double grading = 1;                  ///< ratio of consecutive initial element lengths away from s = 0 [-]
    std::string preset;                  ///< "" or "recommended" (aancf::recommended_adaptivity)
    // adaptive mesh (the paper's sect. 7-8; THEORY.md section 4; docs/ADAPTIVITY.md)
    std::string estimator = "bending-angle";  ///< bending-angle | curvature-jump | recovery
    std::string norm = "slope";          ///< curvature-jump and recovery: energy | slope | displacement
    std::string marker = "threshold";    ///< threshold | fraction | tolerance
    double tolerance = 1e-3;             ///< tolerance and fraction markers: TOL in the norm's unit
    double fraction = 0.5;               ///< fraction marker: the share theta of sum eta^2 divided
    double coarsen_fraction = 0.01;      ///< fraction marker: the share of sum eta^2 merges may add
    double coarsening_margin = 6;        ///< tolerance marker: merge below TOL / (margin sqrt(N))
    double divide_above = 0;             ///< threshold marker with another estimator: 0 = --tolerance
    double merge_below = 0;              ///< threshold marker with another estimator: 0 = divide-above / margin
    double look_ahead = 0;               ///< estimate also on the state this far ahead [s]
    std::string merge = "plain";         ///< plain | continuity
    double phi_max = 0.6;                ///< bending angle with the threshold marker: divide above [rad]
    double phi_min = 0.25;               ///< bending angle with the threshold marker: merge below [rad]
    double l_max = 0.9;                  ///< longest merged element [m]
    double delta0 = 1e-4;                ///< continuity merge: bound on |dq_d0| [m]
    double delta1 = 1e-2;                ///< continuity merge: bound on |dq_d1| [-]
    double min_length = 1e-3;            ///< shortest element a divide may make [m]
    int max_elements = 10000;            ///< most elements a divide may make
    int check_every = 1;                 ///< run the policies after every check_every-th step
    double check_interval = 0;           ///< > 0: run them every check_interval of simulated time instead [s]
    double min_dwell = 0;                ///< no merge within this of an element's making, no divide within it
                                         ///< of the merge that made it [s]
    double hysteresis = 1;               ///< a merge needs merged eta x hysteresis <= the divide threshold
    std::string divide_at = "midpoint";  ///< midpoint | equidistribute
    int initial_passes = 0;              ///< adaptations of the initial mesh before the first step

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
        if (mesh != "uniform" && mesh != "graded" && mesh != "adaptive")
            reject_option("mesh", "uniform, graded or adaptive", mesh);
        if (elements < 1) reject_option("elements", ">= 1", std::to_string(elements));
        if (!(std::isfinite(grading) && grading > 0)) reject_option("grading", "positive and finite", format_number(grading));
        if (!preset.empty() && preset != "recommended") reject_option("preset", "recommended", preset);
        if (estimator != "bending-angle" && estimator != "curvature-jump" && estimator != "recovery")
            reject_option("estimator", "bending-angle, curvature-jump or recovery", estimator);
        if (norm != "energy" && norm != "slope" && norm != "displacement")
            reject_option("norm", "energy, slope or displacement", norm);
        if (marker != "threshold" && marker != "fraction" && marker != "tolerance")
            reject_option("marker", "threshold, fraction or tolerance", marker);
        require_positive_option("tolerance", tolerance);
        if (!(std::isfinite(fraction) && fraction > 0 && fraction <= 1))
            reject_option("fraction", "in (0, 1]", format_number(fraction));
        if (!(std::isfinite(coarsen_fraction) && coarsen_fraction >= 0 && coarsen_fraction < 1))
            reject_option("coarsen-fraction", "in [0, 1)", format_number(coarsen_fraction));
        if (!(std::isfinite(coarsening_margin) && coarsening_margin >= 1))
            reject_option("coarsening-margin", ">= 1 and finite", format_number(coarsening_margin));
        if (!(std::isfinite(divide_above) && divide_above >= 0))
            reject_option("divide-above", "non-negative and finite (0: --tolerance)", format_number(divide_above));
        if (!(std::isfinite(merge_below) && merge_below >= 0))
            reject_option("merge-below", "non-negative and finite (0: --divide-above / --coarsening-margin)",
                          format_number(merge_below));
        if (marker == "threshold" && estimator != "bending-angle" && !(threshold_merge_below() < threshold_divide_above()))
            reject_option("merge-below", "less than --divide-above (" + format_number(threshold_divide_above()) + ")",
                          format_number(threshold_merge_below()));
        if (!(std::isfinite(look_ahead) && look_ahead >= 0))
            reject_option("look-ahead", "non-negative and finite", format_number(look_ahead));
        if (merge != "plain" && merge != "continuity") reject_option("merge", "plain or continuity", merge);
        require_positive_option("phi-max", phi_max);
        require_positive_option("phi-min", phi_min);
        if (!(phi_min < phi_max))
            reject_option("phi-min", "less than --phi-max (" + format_number(phi_max) + ")", format_number(phi_min));
        if (!(l_max > 0)) reject_option("l-max", "positive", format_number(l_max));
        require_positive_option("delta0", delta0);
        require_positive_option("delta1", delta1);
        require_positive_option("min-length", min_length);
        if (max_elements < 1) reject_option("max-elements", ">= 1", std::to_string(max_elements));
        if (check_every < 1) reject_option("check-every", ">= 1", std::to_string(check_every));
        if (!(std::isfinite(check_interval) && check_interval >= 0))
            reject_option("check-interval", "non-negative and finite (0: every --check-every steps)",
                          format_number(check_interval));
        if (!(std::isfinite(min_dwell) && min_dwell >= 0))
            reject_option("min-dwell", "non-negative and finite", format_number(min_dwell));
        if (!(std::isfinite(hysteresis) && hysteresis >= 1))
            reject_option("hysteresis", ">= 1 and finite", format_number(hysteresis));
        if (divide_at != "midpoint" && divide_at != "equidistribute")
            reject_option("divide-at", "midpoint or equidistribute", divide_at);
        if (initial_passes < 0 || initial_passes > 100)
            reject_option("initial-passes", "in [0, 100]", std::to_string(initial_passes));
    }

    /// The threshold marker's bounds for an estimator other than the bending angle.
    double threshold_divide_above() const { return divide_above > 0 ? divide_above : tolerance; }
    double threshold_merge_below() const {
        return merge_below > 0 ? merge_below : threshold_divide_above() / coarsening_margin;
    }

    /// Adds the run.json keys of these options to `parameters`.
    void to_json(nlohmann::json& parameters) const {
        parameters["mesh"] = mesh;
        parameters["elements"] = elements;
        parameters["grading"] = grading;
        parameters["preset"] = preset;
        parameters["estimator"] = estimator;
        parameters["norm"] = norm;
        parameters["marker"] = marker;
        parameters["tolerance"] = tolerance;
        parameters["fraction"] = fraction;
        parameters["coarsen_fraction"] = coarsen_fraction;
        parameters["coarsening_margin"] = coarsening_margin;
        parameters["divide_above"] = divide_above;
        parameters["merge_below"] = merge_below;
        parameters["look_ahead"] = look_ahead;
        parameters["merge"] = merge;
        parameters["phi_max"] = phi_max;
        parameters["phi_min"] = phi_min;
        parameters["l_max"] = std::isfinite(l_max) ? nlohmann::json(l_max) : nlohmann::json("inf");
        parameters["delta0"] = delta0;
        parameters["delta1"] = delta1;
        parameters["min_length"] = min_length;
        parameters["max_elements"] = max_elements;
        parameters["check_every"] = check_every;
        parameters["check_interval"] = check_interval;
        parameters["min_dwell"] = min_dwell;
        parameters["hysteresis"] = hysteresis;
        parameters["divide_at"] = divide_at;
        parameters["initial_passes"] = initial_passes;
    }

    /// The shared rules these options set (adaptation_rules.hpp).
    aancf::adaptation_rules rules() const {
        aancf::adaptation_rules r;
        r.min_length = min_length;
        r.max_elements = static_cast<std::size_t>(max_elements);
        r.l_max = l_max;
        r.min_dwell = min_dwell;
        r.hysteresis = hysteresis;
        r.check_every_steps = static_cast<std::size_t>(check_every);
        r.check_interval = check_interval;
        r.divide_at = divide_at == "equidistribute" ? aancf::divide_point::equidistribute : aancf::divide_point::midpoint;
        return r;
    }
};

/// --preset recommended: the values of aancf::recommended_adaptivity for every mesh option the command line
/// did not give (`given(name)` tells, e.g. CLI::App::count), at the run's time step dt [s]; --tolerance stays
/// the one accuracy knob (RMS slope error, rad). Throws std::invalid_argument if --mesh names another mesh.
template <class Given>
void apply_preset(mesh_options& m, double dt, Given&& given) {
    if (m.preset != "recommended") return;
    if (given("--mesh") && m.mesh != "adaptive")
        reject_option("mesh", "adaptive with --preset recommended", m.mesh);
    const aancf::recommended_adaptivity r{m.tolerance, dt};
    const auto set = [&](const char* option, auto& field, auto value) {
        if (!given(option)) field = value;
    };
    set("--mesh", m.mesh, std::string("adaptive"));
    set("--estimator", m.estimator, std::string("recovery"));
    set("--norm", m.norm, std::string(aancf::to_string(r.norm)));
    set("--marker", m.marker, std::string("tolerance"));
    set("--coarsening-margin", m.coarsening_margin, r.coarsening_margin);
    set("--check-every", m.check_every, static_cast<int>(r.check_every_steps));
    set("--look-ahead", m.look_ahead, r.look_ahead_steps * dt);
    set("--min-dwell", m.min_dwell, r.dwell_steps * dt);
    set("--initial-passes", m.initial_passes, r.initial_passes);
    set("--l-max", m.l_max, std::numeric_limits<double>::infinity());
    set("--merge", m.merge, std::string("plain"));
}

/// Registers the mesh options: --mesh and --elements, then the adaptive ones.
inline void add_mesh_options(CLI::App& app, mesh_options& m) {
    app.add_option("--mesh", m.mesh, "uniform | graded | adaptive")->capture_default_str();
    app.add_option("--elements", m.elements, "number of (initial) elements")->capture_default_str();
    app.add_option("--grading", m.grading, "ratio of consecutive initial element lengths away from s = 0")
        ->capture_default_str();
    app.add_option("--preset", m.preset,
                   "recommended: the adaptive configuration of docs/RESULTS.md, --tolerance TOL [rad] the knob");
    app.add_option("--estimator", m.estimator, "adaptive: bending-angle | curvature-jump | recovery")
        ->capture_default_str();
    app.add_option("--norm", m.norm, "curvature-jump, recovery: energy [J^1/2] | slope [rad] | displacement [m]")
        ->capture_default_str();
    app.add_option("--marker", m.marker, "adaptive: threshold | fraction | tolerance")->capture_default_str();
    app.add_option("--tolerance", m.tolerance, "tolerance, fraction markers: TOL on the estimate, in the norm's unit")
        ->capture_default_str();
    app.add_option("--fraction", m.fraction, "fraction marker: divide the elements holding this share of the error")
        ->capture_default_str();
    app.add_option("--coarsen-fraction", m.coarsen_fraction, "fraction marker: share of the error merges may add")
        ->capture_default_str();
    app.add_option("--coarsening-margin", m.coarsening_margin, "tolerance marker: merge below TOL / (margin sqrt N)")
        ->capture_default_str();
    app.add_option("--divide-above", m.divide_above, "threshold marker, other estimators: divide above (0: TOL)")
        ->capture_default_str();
    app.add_option("--merge-below", m.merge_below, "threshold marker, other estimators: merge below (0: above / margin)")
        ->capture_default_str();
    app.add_option("--look-ahead", m.look_ahead, "adaptive: estimate also on the state predicted this far ahead [s]")
        ->capture_default_str();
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
    app.add_option("--check-every,--check-every-steps", m.check_every, "adaptive: run the policies every N-th step")
        ->capture_default_str();
    app.add_option("--check-interval", m.check_interval, "adaptive: run them every DT of simulated time instead [s]")
        ->capture_default_str();
    app.add_option("--min-dwell", m.min_dwell, "adaptive: no merge (divide) within DT of a divide (merge) [s]")
        ->capture_default_str();
    app.add_option("--hysteresis", m.hysteresis, "adaptive: merged error x this must stay below the divide threshold")
        ->capture_default_str();
    app.add_option("--divide-at", m.divide_at, "adaptive: midpoint | equidistribute")->capture_default_str();
    app.add_option("--initial-passes", m.initial_passes, "adaptive: adaptations of the initial mesh at t = 0")
        ->capture_default_str();
}

/// The hook of a uniform or graded mesh: never changes anything, logs nothing, keeps no state.
struct fixed_mesh {
    std::vector<aancf::adaptation_log_entry> none;
    template <class Simulation>
    void prepare(Simulation&) {}
    template <class Simulation>
    bool operator()(Simulation&) { return false; }
    const std::vector<aancf::adaptation_log_entry>& events() const { return none; }
    std::string saved_state() const { return {}; }
    void restore(const std::string& bytes) {
        if (!bytes.empty()) throw aancf::state_stream_error("checkpoint mesh hook: a fixed mesh has no state");
    }
};

/// The hook of an adaptive mesh: the driver of the policies the options name, chosen at run time
/// (any_policy.hpp), so every combination is one instantiation. prepare() adapts the initial mesh.
template <class Problem>
class adaptive_mesh {
public:
    explicit adaptive_mesh(const mesh_options& m)
        : driver_(make_estimator(m), make_marker(m), make_merge_rule(m), m.rules()), initial_passes_(m.initial_passes) {}

    template <class Simulation>
    void prepare(Simulation& sim) {
        aancf::adapt_initial_mesh(driver_, sim, initial_passes_);
    }
    template <class Simulation>
    bool operator()(Simulation& sim) { return driver_(sim); }
    const std::vector<aancf::adaptation_log_entry>& events() const { return driver_.events(); }
    /// The driver itself (for adaptive statics, aancf/analysis/adaptive_static.hpp).
    auto& driver() { return driver_; }

    /// For a checkpoint (checkpoint.hpp): the driver's state and its policies' (adaptive_driver::save_state);
    /// the event log is the program's (events.csv).
    std::string saved_state() const {
        aancf::state_writer out;
        driver_.save_state(out);
        return out.bytes();
    }
    void restore(const std::string& bytes) {
        aancf::state_reader in(bytes, "checkpoint mesh hook");
        driver_.load_state(in);
        in.expect_end();
    }

private:
    static aancf::estimate_norm norm_of(const mesh_options& m) {
        if (m.norm == "energy") return aancf::estimate_norm::energy;
        if (m.norm == "displacement") return aancf::estimate_norm::displacement;
        return aancf::estimate_norm::slope;
    }
    static aancf::any_estimator<Problem> make_estimator(const mesh_options& m) {
        if (m.estimator == "curvature-jump")
            return aancf::look_ahead(aancf::curvature_jump_estimator(norm_of(m)), m.look_ahead);
        if (m.estimator == "recovery") return aancf::look_ahead(aancf::recovery_estimator(norm_of(m)), m.look_ahead);
        return aancf::look_ahead(aancf::bending_angle_estimator{}, m.look_ahead);
    }
    static aancf::any_marker<Problem> make_marker(const mesh_options& m) {
        if (m.marker == "tolerance") return aancf::tolerance_marker(m.tolerance, m.coarsening_margin);
        if (m.marker == "fraction") return aancf::fraction_marker(m.fraction, m.coarsen_fraction, m.tolerance);
        if (m.estimator == "bending-angle") return aancf::threshold_marker(m.phi_max, m.phi_min);
        return aancf::threshold_marker(m.threshold_divide_above(), m.threshold_merge_below());
    }
    static aancf::any_merge_rule make_merge_rule(const mesh_options& m) {
        if (m.merge == "continuity") return aancf::continuity_merge<double>(m.delta0, m.delta1);
        return aancf::plain_merge{};
    }

    aancf::adaptive_driver<aancf::any_estimator<Problem>, aancf::any_marker<Problem>, aancf::any_merge_rule> driver_;
    int initial_passes_;
};

/// Calls run(hook) with the mesh hook the options select for problems of type Problem (a hook is what
/// simulation::run_to calls after every step; it has prepare(sim), called once before the first step, and
/// events(), the logged mesh changes) and returns its result.
template <class Problem, class Run>
decltype(auto) with_mesh_hook(const mesh_options& m, Run&& run) {
    if (!m.adaptive()) return run(fixed_mesh{});
    return run(adaptive_mesh<Problem>(m));
}

}  // namespace aancf_program
