#pragma once
/// @file mesh_options.hpp
/// The mesh and adaptivity options of every program (falling_cable, taut_pulse, aancf-run) and of a
/// scenario's [adaptivity] table, in one place: the options, their defaults (the paper's values, THEORY.md
/// sections 4-5), their validation, their run.json keys, and the mesh hook they select (a fixed mesh, or the
/// adaptive driver with the named estimator, marker and merge rule). A new mesh option or policy is added
/// here once.
///
///     aancf::options::mesh_options mesh;                // uniform, 6 elements
///     mesh_options::table().add_to(app, mesh);          // --mesh, --elements, --merge, --phi-max, ...
///     mesh.validate();                                  // throws option_error naming the option
///     aancf::options::with_mesh_hook<problem_type>(mesh, [&](auto hook) { return run(..., std::move(hook)); });
#include "aancf/adaptivity/adaptive_driver.hpp"
#include "aancf/adaptivity/any_policy.hpp"
#include "aancf/adaptivity/curvature_jump_estimator.hpp"
#include "aancf/adaptivity/look_ahead.hpp"
#include "aancf/adaptivity/recovery_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <iomanip>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aancf/options/option_table.hpp"

namespace aancf::options {

/// The mesh: uniform, graded, or adaptive with the policies of include/aancf/adaptivity (docs/ADAPTIVITY.md).
/// The defaults are the paper's AANCF (bending angle, thresholds phi_max / phi_min, bisection, l_max 0.9 m).
struct mesh_options {
    std::string mesh = "uniform";  ///< uniform | graded | adaptive
    int elements = 6;              ///< elements of the (initial) mesh
    double grading = 1;            ///< ratio of consecutive initial element lengths away from s = 0 [-]
    std::string preset;            ///< "" or "recommended" (aancf::recommended_adaptivity)
    // adaptive mesh (the paper's sect. 7-8; THEORY.md section 4; docs/ADAPTIVITY.md)
    std::string estimator = "bending-angle";  ///< bending-angle | curvature-jump | recovery
    std::string norm = "slope";               ///< curvature-jump and recovery: energy | slope | displacement
    std::string marker = "threshold";         ///< threshold | fraction | tolerance
    double tolerance = 1e-3;                  ///< tolerance and fraction markers: TOL in the norm's unit
    double fraction = 0.5;                    ///< fraction marker: the share theta of sum eta^2 divided
    double coarsen_fraction = 0.01;           ///< fraction marker: the share of sum eta^2 merges may add
    double coarsening_margin = 6;             ///< tolerance marker: merge below TOL / (margin sqrt(N))
    double divide_above = 0;                  ///< threshold marker with another estimator: 0 = --tolerance
    double merge_below = 0;                   ///< threshold marker with another estimator: 0 = divide-above / margin
    double look_ahead = 0;                    ///< estimate also on the state this far ahead [s]
    std::string merge = "plain";              ///< plain | continuity
    double phi_max = 0.6;                     ///< bending angle with the threshold marker: divide above [rad]
    double phi_min = 0.25;                    ///< bending angle with the threshold marker: merge below [rad]
    double l_max = 0.9;                       ///< longest merged element [m]
    double delta0 = 1e-4;                     ///< continuity merge: bound on |dq_d0| [m]
    double delta1 = 1e-2;                     ///< continuity merge: bound on |dq_d1| [-]
    double min_length = 1e-3;                 ///< shortest element a divide may make [m]
    int max_elements = 10000;                 ///< most elements a divide may make
    int check_every = 1;                      ///< run the policies after every check_every-th step
    double check_interval = 0;                ///< > 0: run them every check_interval of simulated time instead [s]
    double min_dwell = 0;                     ///< no merge within this of an element's making, no divide within it
                                              ///< of the merge that made it [s]
    double hysteresis = 1;                    ///< a merge needs merged eta x hysteresis <= the divide threshold
    std::string divide_at = "midpoint";       ///< midpoint | equidistribute
    int initial_passes = 0;                   ///< adaptations of the initial mesh before the first step

    bool adaptive() const { return mesh == "adaptive"; }

    /// The most elements the run can have (for the memory estimate of run_size, program_options.hpp).
    double largest_element_count() const {
        return adaptive() ? std::max(double(elements), double(max_elements)) : double(elements);
    }

    /// The options whose values bound the element count, for messages: "--elements" (and "--max-elements").
    std::string element_count_options() const {
        return adaptive()
                   ? "--elements " + std::to_string(elements) + " / --max-elements " + std::to_string(max_elements)
                   : "--elements " + std::to_string(elements);
    }

    /// The table of these options (mesh_option_table below).
    static const option_table<mesh_options>& table();

    /// Throws option_error naming the first option out of range as `spell` spells it (the command line's
    /// "--phi-min" by default).
    void validate(const option_spelling& spell = command_line_spelling) const { table().validate(*this, spell); }

    /// The threshold marker's bounds for an estimator other than the bending angle.
    double threshold_divide_above() const { return divide_above > 0 ? divide_above : tolerance; }
    double threshold_merge_below() const {
        return merge_below > 0 ? merge_below : threshold_divide_above() / coarsening_margin;
    }

    /// Adds the run.json keys of these options to `parameters` (an nlohmann::json object).
    template <class Json>
    void to_json(Json& parameters) const {
        table().to_json(*this, parameters);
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
        r.divide_at =
            divide_at == "equidistribute" ? aancf::divide_point::equidistribute : aancf::divide_point::midpoint;
        return r;
    }
};

namespace detail {
/// The entries of mesh_options::table(), in two groups, in the order of --help and of the checks.
namespace mesh_entries {
using m = mesh_options;

/// The mesh, its start, the preset, and the estimator and marker of an adaptive one.
inline void add_mesh_estimator_and_marker(option_table<m>& t) {
    t.add("mesh", "mesh", &m::mesh, "-", "uniform | graded | adaptive")
        .one_of({"uniform", "graded", "adaptive"})
        .not_in_scenario();
    t.add("elements", "elements", &m::elements, "-", "number of (initial) elements")
        .range(1, std::numeric_limits<int>::max(), false, false, true, ">= 1")
        .not_in_scenario()
        .in_scenario_as("cable.elements");
    t.add("grading", "grading", &m::grading, "-", "ratio of consecutive initial element lengths away from s = 0")
        .positive()
        .not_in_scenario();
    t.add("preset", "preset", &m::preset, "-",
          "recommended: the adaptive configuration of docs/RESULTS.md, --tolerance TOL [rad] the knob")
        .one_of({"recommended"}, true)
        .no_default_shown();
    t.add("estimator", "estimator", &m::estimator, "-", "adaptive: bending-angle | curvature-jump | recovery")
        .one_of({"bending-angle", "curvature-jump", "recovery"});
    t.add("norm", "norm", &m::norm, "-", "curvature-jump, recovery: energy [J^1/2] | slope [rad] | displacement [m]")
        .one_of({"energy", "slope", "displacement"});
    t.add("marker", "marker", &m::marker, "-", "adaptive: threshold | fraction | tolerance")
        .one_of({"threshold", "fraction", "tolerance"});
    t.add("tolerance", "tolerance", &m::tolerance, "the norm's unit",
          "tolerance, fraction markers: TOL on the estimate, in the norm's unit")
        .positive();
    t.add("fraction", "fraction", &m::fraction, "-",
          "fraction marker: divide the elements holding this share of the error")
        .range(0, 1, true, false, true, "in (0, 1]");
    t.add("coarsen-fraction", "coarsen_fraction", &m::coarsen_fraction, "-",
          "fraction marker: share of the error merges may add")
        .range(0, 1, false, true, true, "in [0, 1)");
    t.add("coarsening-margin", "coarsening_margin", &m::coarsening_margin, "-",
          "tolerance marker: merge below TOL / (margin sqrt N)")
        .at_least(1, ">= 1 and finite");
    t.add("divide-above", "divide_above", &m::divide_above, "the norm's unit",
          "threshold marker, other estimators: divide above (0: TOL)")
        .non_negative(" (0: {tolerance})");
    t.add("merge-below", "merge_below", &m::merge_below, "the norm's unit",
          "threshold marker, other estimators: merge below (0: above / margin)")
        .non_negative(" (0: {divide-above} / {coarsening-margin})")
        .then([](const m& o, const option_spelling& spell) {
            if (o.marker == "threshold" && o.estimator != "bending-angle" &&
                !(o.threshold_merge_below() < o.threshold_divide_above()))
                refuse_option("merge-below",
                              "less than {divide-above} (" + format_number(o.threshold_divide_above()) + ")",
                              format_number(o.threshold_merge_below()), spell);
        });
    t.add("look-ahead", "look_ahead", &m::look_ahead, "s",
          "adaptive: estimate also on the state predicted this far ahead [s]")
        .non_negative();
}

/// The merge rule and the rules every adaptive mesh obeys (lengths, counts, checks, dwell, division point).
inline void add_merge_and_rules(option_table<m>& t) {
    t.add("merge", "merge", &m::merge, "-", "adaptive mesh: plain | continuity (continuity-optimised merge)")
        .one_of({"plain", "continuity"});
    t.add("phi-max", "phi_max", &m::phi_max, "rad", "adaptive: divide when |bending angle| > phi-max [rad]").positive();
    t.add("phi-min", "phi_min", &m::phi_min, "rad", "adaptive: merge when |phi_i + phi_i+1| < phi-min [rad]")
        .positive()
        .then([](const m& o, const option_spelling& spell) {
            if (!(o.phi_min < o.phi_max))
                refuse_option("phi-min", "less than {phi-max} (" + format_number(o.phi_max) + ")",
                              format_number(o.phi_min), spell);
        });
    // not finite: the preset's l_max is inf (run.json: "inf")
    t.add("l-max", "l_max", &m::l_max, "m", "adaptive: longest merged element [m]")
        .range(0, std::numeric_limits<double>::infinity(), true, false, false, "positive")
        .infinity_as_text();
    t.add("delta0", "delta0", &m::delta0, "m", "continuity merge: bound on the position jump |dq_d0| [m]").positive();
    t.add("delta1", "delta1", &m::delta1, "-", "continuity merge: bound on the slope jump |dq_d1| [-]").positive();
    t.add("min-length", "min_length", &m::min_length, "m", "adaptive: shortest element a divide may make [m]")
        .positive();
    t.add("max-elements", "max_elements", &m::max_elements, "-", "adaptive: most elements a divide may make")
        .range(1, std::numeric_limits<int>::max(), false, false, true, ">= 1");
    t.add("check-every", "check_every", &m::check_every, "steps", "adaptive: run the policies every N-th step")
        .alias("check-every-steps")
        .range(1, std::numeric_limits<int>::max(), false, false, true, ">= 1");
    t.add("check-interval", "check_interval", &m::check_interval, "s",
          "adaptive: run them every DT of simulated time instead [s]")
        .non_negative(" (0: every {check-every} steps)");
    t.add("min-dwell", "min_dwell", &m::min_dwell, "s", "adaptive: no merge (divide) within DT of a divide (merge) [s]")
        .non_negative();
    t.add("hysteresis", "hysteresis", &m::hysteresis, "-",
          "adaptive: merged error x this must stay below the divide threshold")
        .at_least(1, ">= 1 and finite");
    t.add("divide-at", "divide_at", &m::divide_at, "-", "adaptive: midpoint | equidistribute")
        .one_of({"midpoint", "equidistribute"});
    t.add("initial-passes", "initial_passes", &m::initial_passes, "-",
          "adaptive: adaptations of the initial mesh at t = 0")
        .range(0, 100, false, false, true, "in [0, 100]");
}
}  // namespace mesh_entries
}  // namespace detail

/// The mesh options, each declared once: --help, validation, run.json, the scenario's [adaptivity] keys
/// (all but mesh, elements and grading) and docs/PARAMETERS.md's mesh table (test_option_table checks it).
inline const option_table<mesh_options>& mesh_options::table() {
    static const option_table<mesh_options> t = [] {
        option_table<mesh_options> t;
        detail::mesh_entries::add_mesh_estimator_and_marker(t);
        detail::mesh_entries::add_merge_and_rules(t);
        return t;
    }();
    return t;
}

/// The time tolerance [m/s] of `--preset recommended --tolerance TOL` (docs/ADAPTIVITY.md, "One tolerance in space
/// and time"): TOL L per second, L the cable's length. The preset's space error at the tip is about 3 TOL L
/// (docs/RESULTS.md) and the time error of a run is about a tenth of the tolerance per second it lasts, so over
/// the benchmark's 3 s the time error is about a tenth of the space error: near the split of least cost, where
/// neither is wasted.
inline double recommended_time_tolerance(double tolerance, double length) { return tolerance * length; }

/// --preset recommended: the values of aancf::recommended_adaptivity for every mesh option the command line
/// did not give (`given(name)` tells, e.g. CLI::App::count), at the run's time step dt [s]; --tolerance stays
/// the one accuracy knob (RMS slope error, rad). With an error-controlled step (step_controlled; dt then the first
/// step) the policies run every check_every_steps dt of simulated time (--check-interval) rather than every
/// check_every_steps steps, whose length the controller chooses. Throws std::invalid_argument if --mesh names another
/// mesh.
template <class Given>
void apply_preset(mesh_options& m, double dt, Given&& given, bool step_controlled = false) {
    if (m.preset != "recommended") return;
    if (given("--mesh") && m.mesh != "adaptive") reject_option("mesh", "adaptive with --preset recommended", m.mesh);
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
    if (step_controlled) set("--check-interval", m.check_interval, double(r.check_every_steps) * dt);
    set("--look-ahead", m.look_ahead, r.look_ahead_steps * dt);
    set("--min-dwell", m.min_dwell, r.dwell_steps * dt);
    set("--initial-passes", m.initial_passes, r.initial_passes);
    set("--l-max", m.l_max, std::numeric_limits<double>::infinity());
    set("--merge", m.merge, std::string("plain"));
}

/// The hook of a uniform or graded mesh: never changes anything, logs nothing, keeps no state.
struct fixed_mesh {
    std::vector<aancf::adaptation_log_entry> none;
    template <class Simulation>
    void prepare(Simulation&) {}
    template <class Simulation>
    bool operator()(Simulation&) {
        return false;
    }
    const std::vector<aancf::adaptation_log_entry>& events() const { return none; }
    /// A fixed mesh has no state: it writes nothing and refuses a stream that holds anything.
    void save_state(aancf::state_writer&) const {}
    void load_state(aancf::state_reader& in) {
        if (in.remaining() != 0) throw aancf::state_stream_error("checkpoint mesh hook: a fixed mesh has no state");
    }
};

/// The hook of an adaptive mesh: the driver of the policies the options name, chosen at run time
/// (any_policy.hpp), so every combination is one instantiation. prepare() adapts the initial mesh.
template <class Problem>
class adaptive_mesh {
public:
    explicit adaptive_mesh(const mesh_options& m)
        : driver_(make_estimator(m), make_marker(m), make_merge_rule(m), m.rules()),
          initial_passes_(m.initial_passes) {}

    template <class Simulation>
    void prepare(Simulation& sim) {
        aancf::adapt_initial_mesh(driver_, sim, initial_passes_);
    }
    template <class Simulation>
    bool operator()(Simulation& sim) {
        return driver_(sim);
    }
    const std::vector<aancf::adaptation_log_entry>& events() const { return driver_.events(); }
    /// The driver itself (for adaptive statics, aancf/analysis/adaptive_static.hpp).
    auto& driver() { return driver_; }

    /// For a checkpoint (checkpoint.hpp): the driver's state and its policies' (adaptive_driver::save_state);
    /// the event log is the program's (events.csv).
    void save_state(aancf::state_writer& out) const { driver_.save_state(out); }
    void load_state(aancf::state_reader& in) { driver_.load_state(in); }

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

/// The mesh hook the options select, in one type: the adaptive driver where the mesh is adaptive, else a fixed
/// mesh's (fixed_mesh). One type for both keeps a program's run loop one instantiation per element and solver
/// (measured on the programs' planar run loop: 8 % of its compile time), and its checkpoint bytes are those of the
/// hook it holds.
template <class Problem>
class mesh_hook {
public:
    explicit mesh_hook(const mesh_options& m) {
        if (m.adaptive()) adaptive_.emplace(m);
    }
    template <class Simulation>
    void prepare(Simulation& sim) {
        if (adaptive_) adaptive_->prepare(sim);
    }
    template <class Simulation>
    bool operator()(Simulation& sim) {
        return adaptive_ ? (*adaptive_)(sim) : false;
    }
    const std::vector<aancf::adaptation_log_entry>& events() const {
        return adaptive_ ? adaptive_->events() : fixed_.events();
    }
    void save_state(aancf::state_writer& out) const {
        if (adaptive_) adaptive_->save_state(out);
    }
    void load_state(aancf::state_reader& in) {
        if (adaptive_)
            adaptive_->load_state(in);
        else
            fixed_.load_state(in);
    }

private:
    std::optional<adaptive_mesh<Problem>> adaptive_;
    fixed_mesh fixed_;
};

/// Calls run(hook) with the mesh hook the options select for problems of type Problem (mesh_hook; a hook is what
/// simulation::run_to calls after every step; it has prepare(sim), called once before the first step, and
/// events(), the logged mesh changes) and returns its result.
template <class Problem, class Run>
decltype(auto) with_mesh_hook(const mesh_options& m, Run&& run) {
    return run(mesh_hook<Problem>(m));
}

}  // namespace aancf::options
