#pragma once
/// @file adaptive_driver.hpp
/// The adaptive loop (THEORY.md section 4.6; the paper's Fig. 2; deal.II's estimate, mark, refine):
/// after a converged step, when a check is due (adaptation_rules::check_due), the estimator gives one
/// indicator per element (and per merged pair), the marker proposes divisions and merges, the shared rules
/// (adaptation_rules.hpp) and the merge rule decide, and the marks are executed on the problem and its state
/// one change at a time; each change is logged with the mechanical energy before and after it, and the
/// simulation restarts its stepper on the new mesh. The driver is the hook simulation::run_to calls.
///
///     // the paper's AANCF: bending angle, thresholds phi_max / phi_min, plain merge
///     auto paper = aancf::paper_adaptive_driver(aancf::bending_angle_parameters<double>{}, aancf::plain_merge{});
///     // any combination of policies:
///     aancf::adaptation_rules rules;
///     rules.min_dwell = 0.02;
///     aancf::adaptive_driver driver(aancf::curvature_jump_estimator{}, aancf::tolerance_marker(1e-3),
///                                   aancf::continuity_merge<double>(), rules);
///     sim.run_to(3.0, 2.5e-4, driver);
///     for (const auto& e : driver.events()) ...   // e.t, e.action, e.x0, e.x1, e.dq_d0, e.energy_before, ...
///
/// Policies may keep state (the estimator and the marker are held by value and called non-const). The
/// driver's own state (step count, last check, how each element was made) is adaptive_driver_state; with the
/// policies' states (policy_state.hpp) it is what a checkpoint saves (save_state, load_state).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/adaptivity/adaptation_context.hpp"
#include "aancf/adaptivity/adaptation_rules.hpp"
#include "aancf/adaptivity/bending_angle_estimator.hpp"
#include "aancf/adaptivity/estimator.hpp"
#include "aancf/adaptivity/look_ahead.hpp"
#include "aancf/adaptivity/marks.hpp"
#include "aancf/adaptivity/markers.hpp"
#include "aancf/adaptivity/merge_rules.hpp"
#include "aancf/adaptivity/policy_state.hpp"
#include "aancf/adaptivity/recovery_estimator.hpp"
#include "aancf/mesh/mesh_change.hpp"

namespace aancf {

/// One logged mesh change. Energies are T + U + V [J] of the whole system just before and after it.
struct adaptation_log_entry {
    double t;             ///< [s]
    mesh_action action;   ///< divide or merge
    std::size_t element;  ///< index of the element divided, or of the first of the merged pair (before the change)
    double x0, x1;        ///< material coordinates spanned by the element(s) concerned [m]
    double length;        ///< reference length of the divided element, or of the merged one [m]
    double dq_d0, dq_d1;  ///< |jump| of the deleted node's position [m] and slope [-] (0 for a divide)
    double energy_before, energy_after;
    double s_node;  ///< material coordinate of the new or deleted node [m]
};

/// What the driver remembers between checks (everything that decides its future, for a restart).
struct adaptive_driver_state {
    std::size_t steps = 0;                                        ///< converged steps seen
    double last_time = std::numeric_limits<double>::quiet_NaN();  ///< time of the last step seen [s]
    /// [s]; 0 before the first check, so that an interval schedule checks at DT, 2 DT, ... of a run from
    /// t = 0 (a run that starts later checks after its first step)
    double last_check_time = 0;
    std::size_t checks = 0;               ///< checks made
    std::vector<element_origin> origins;  ///< one per element
};

template <class Estimator, class Marker, class MergeRule = plain_merge>
class adaptive_driver {
public:
    /// Throws std::invalid_argument if a rule is out of range (adaptation_rules::validate).
    adaptive_driver(Estimator estimator, Marker marker, MergeRule merge_rule = MergeRule{},
                    adaptation_rules rules = adaptation_rules{})
        : estimator_(std::move(estimator)),
          marker_(std::move(marker)),
          merge_rule_(std::move(merge_rule)),
          rules_(rules) {
        static_assert((check_merge_rule<MergeRule>(), true));
        static_assert((check_policy_state<Estimator>(), true));
        static_assert((check_policy_state<Marker>(), true));
        rules_.validate();
    }

    const Estimator& estimator() const { return estimator_; }
    const Marker& marker() const { return marker_; }
    const MergeRule& merge_rule() const { return merge_rule_; }
    const adaptation_rules& rules() const { return rules_; }
    const std::vector<adaptation_log_entry>& events() const { return events_; }
    const adaptive_driver_state& state() const { return state_; }
    /// For a checkpoint (policy_state.hpp): the driver's state and the estimator's and the marker's, those
    /// that have one; the event log is not part of it (a program writes it out as it goes).
    void save_state(state_writer& out) const {
        out.write_size(state_.steps);
        out.write_double(state_.last_time);
        out.write_double(state_.last_check_time);
        out.write_size(state_.checks);
        out.write_size(state_.origins.size());
        for (const auto& o : state_.origins) {
            out.write_double(o.born);
            out.write_bool(o.by_merge);
        }
        save_policy_state(estimator_, out);
        save_policy_state(marker_, out);
    }
    /// Throws state_stream_error for a truncated or inconsistent stream.
    void load_state(state_reader& in) {
        adaptive_driver_state s;
        s.steps = in.read_size("driver steps", ~std::uint64_t(0));
        s.last_time = in.read_double("driver last_time");
        s.last_check_time = in.read_double("driver last_check_time");
        s.checks = in.read_size("driver checks", ~std::uint64_t(0));
        s.origins.resize(in.read_count("element origins", 9));
        for (auto& o : s.origins) {
            o.born = in.read_double("element origin born");
            o.by_merge = in.read_bool("element origin by_merge");
        }
        load_policy_state(estimator_, in);
        load_policy_state(marker_, in);
        state_ = std::move(s);
    }
    /// Wall time spent in the checks (estimate, mark, rules; not the execution of the changes) [s].
    double check_seconds() const { return check_seconds_; }

    /// Estimate, propose and apply the rules for ctx: the marks, nothing changed (for tests and tools).
    template <class Problem>
    adaptation_marks mark(const adaptation_context<Problem>& ctx) {
        static_assert((check_estimator<Estimator, Problem>(), true));
        static_assert((check_marker<Marker, Problem>(), true));
        const std::size_t n = ctx.element_count();
        if (state_.origins.size() != n) state_.origins.assign(n, element_origin{});
        estimator_.indicators(ctx, eta_);
        if (eta_.size() != n)
            throw std::logic_error("adaptive_driver: the estimator gave " + std::to_string(eta_.size()) +
                                   " indicators for " + std::to_string(n) + " elements");
        merged_.clear();
        if constexpr (estimator_predicts_merges_v<Estimator, Problem>) {
            merged_.resize(n > 0 ? n - 1 : 0);
            // a pair whose indicators already reach the marker's merge ceiling cannot merge: its merged indicator,
            // at least theirs, is not predicted (the marks are those of predicting it)
            const double ceiling = merged_at_least_pair_of(estimator_) ? merge_ceiling_of(marker_, n)
                                                                       : std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i + 1 < n; ++i) {
                const double pair = std::max(eta_[i], eta_[i + 1]);
                merged_[i] = pair >= ceiling ? pair : estimator_.merged_indicator(ctx, i, eta_);
            }
        }
        const indicator_set indicators{eta_, merged_, global_estimate_of(estimator_, eta_)};
        last_global_estimate_ = indicators.global;
        const mark_proposal proposal = marker_.propose(ctx, indicators);
        fractions_.clear();
        if constexpr (estimator_splits_v<Estimator, Problem>) {
            if (rules_.divide_at == divide_point::equidistribute && !proposal.divide.empty()) {
                fractions_.assign(n, 0.5);
                const double lowest = rules_.min_split_fraction;
                for (std::size_t i : proposal.divide)
                    fractions_[i] = std::clamp(estimator_.split_fraction(ctx, i), lowest, 1 - lowest);
            }
        }
        return apply_rules(rules_, ctx, proposal, eta_, merged_, fractions_, state_.origins, merge_rule_);
    }

    /// The hook: after a converged step, checks when due and executes the marks; returns true if the mesh
    /// changed (the simulation then restarts its stepper on the new mesh).
    template <class Simulation>
    bool operator()(Simulation& sim) {
        const auto& state = sim.state();
        ++state_.steps;
        const double h = std::isnan(state_.last_time) ? 0.0 : state.t - state_.last_time;
        state_.last_time = state.t;
        if (!rules_.check_due(state_.steps, state.t, state_.last_check_time)) return false;
        return check(sim, h);
    }

    /// A check now, whatever the schedule (e.g. on the initial state, see adapt_initial_mesh); returns true
    /// if the mesh changed, and then the caller must restart the stepper (simulation::on_topology_change).
    template <class Simulation>
    bool adapt_now(Simulation& sim) {
        return check(sim, 0.0);
    }

    /// The global estimate of the last check (the estimator's global_estimate, e.g. (sum eta^2)^(1/2)).
    double last_global_estimate() const { return last_global_estimate_; }

private:
    template <class Simulation>
    bool check(Simulation& sim, double h) {
        auto& problem = sim.problem();
        auto& state = sim.mutable_state();
        state_.last_check_time = state.t;
        ++state_.checks;
        const auto started = std::chrono::steady_clock::now();
        const adaptation_context<std::remove_reference_t<decltype(problem)>> ctx{
            state.t, h, state_.steps, problem, state.q, state.q_dot, state.q_ddot};
        const adaptation_marks marks = mark(ctx);
        check_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        if (marks.empty()) return false;
        double before = mechanical_energy(problem, state);
        apply_marks(problem, state.q, state.q_dot, state.q_ddot, marks, [&](const auto& event) {
            const double after = mechanical_energy(problem, state);
            const auto& c = event.change;
            record_origin(state_.origins, c.action, c.element, state.t);
            events_.push_back({state.t, c.action, c.element, c.x0, c.x1, c.x1 - c.x0, event.jumps.position_norm(),
                               event.jumps.slope_norm(), before, after, c.s_node});
            before = after;
        });
        return true;
    }

    template <class Problem, class State>
    static double mechanical_energy(const Problem& problem, const State& state) {
        return problem.kinetic_energy(state.q_dot) + problem.strain_energy(state.q) +
               problem.gravity_potential(state.q);
    }

    Estimator estimator_;
    Marker marker_;
    MergeRule merge_rule_;
    adaptation_rules rules_;
    adaptive_driver_state state_;
    std::vector<adaptation_log_entry> events_;
    std::vector<double> eta_, merged_, fractions_;
    double check_seconds_ = 0;
    double last_global_estimate_ = 0;
};

/// Adapts the mesh to the initial state before the first step (the initial refinement of adaptive FEM): the
/// driver checks the simulation's state and restarts the stepper after every change, up to `passes` times
/// or until nothing changes. With a look-ahead estimator (look_ahead.hpp) the check sees the motion the
/// initial accelerations start (a cable at rest has no curvature yet). Returns the number of passes that
/// changed the mesh.
template <class Driver, class Simulation>
int adapt_initial_mesh(Driver& driver, Simulation& sim, int passes = 8) {
    int changed = 0;
    for (int pass = 0; pass < passes; ++pass) {
        if (!driver.adapt_now(sim)) break;
        sim.on_topology_change();
        ++changed;
    }
    return changed;
}

/// Parameters of the paper's AANCF (sect. 7-8); the defaults are the paper's benchmark.
template <class Scalar = double>
struct bending_angle_parameters {
    Scalar phi_max = Scalar(0.6);      ///< divide when |phi_i| > phi_max [rad]
    Scalar phi_min = Scalar(0.25);     ///< merge only when |phi_i + phi_{i+1}| < phi_min [rad]
    Scalar l_max = Scalar(0.9);        ///< merge only when L_i + L_{i+1} <= l_max [m]
    Scalar min_length = Scalar(1e-3);  ///< divide only when L_i / 2 >= min_length [m] (never binds in the benchmark)
    std::size_t max_elements = 10000;  ///< divide only while the element count (before merges) stays <= this
    std::size_t check_every = 1;       ///< mark after every check_every-th converged step
    /// |phi| <= straight_angle counts as straight, with no bending direction (it may merge with a neighbour
    /// bending either way). The default 0 treats only exact zeros (+0 and -0) so; a tiny positive value
    /// keeps round-off noise of a straight cable from blocking merges by its random sign. [rad]
    Scalar straight_angle = Scalar(0);

    /// Throws std::invalid_argument naming the parameter and its value unless 0 < phi_min < phi_max (finite),
    /// 0 <= straight_angle < phi_min, l_max > 0, min_length > 0, max_elements >= 1 and check_every >= 1.
    void validate() const {
        const char* who = "bending_angle_parameters";
        require_positive(phi_min, who, "phi_min", "rad");
        require_positive(phi_max, who, "phi_max", "rad");
        require_parameter(phi_min < phi_max, who, "phi_min", "less than phi_max", phi_min, "rad");
        require_non_negative(straight_angle, who, "straight_angle", "rad");
        require_parameter(straight_angle < phi_min, who, "straight_angle", "less than phi_min", straight_angle, "rad");
        require_positive(l_max, who, "l_max", "m");
        require_positive(min_length, who, "min_length", "m");
        require_parameter(max_elements >= 1, who, "max_elements", ">= 1", max_elements);
        require_parameter(check_every >= 1, who, "check_every", ">= 1", check_every);
    }

    /// The shared rules these parameters set (everything else at its default).
    adaptation_rules rules() const {
        adaptation_rules r;
        r.min_length = min_length;
        r.max_elements = max_elements;
        r.l_max = l_max;
        r.check_every_steps = check_every;
        return r;
    }
};

/// The paper's AANCF (sect. 7.2; THEORY.md section 4.4): the bending-angle estimator, the threshold marker
/// (divide when |phi_i| > phi_max; merge a pair bending the same way with |phi_i + phi_{i+1}| < phi_min,
/// greedily from left to right), bisection, L_i + L_{i+1} <= l_max, and the merge rule given (plain_merge:
/// the paper's AANCF; continuity_merge: its sect. 8.1.2).
template <class MergeRule>
adaptive_driver<bending_angle_estimator, threshold_marker, MergeRule> paper_adaptive_driver(
    const bending_angle_parameters<double>& p, MergeRule merge_rule) {
    p.validate();
    return {bending_angle_estimator(p.straight_angle), threshold_marker(p.phi_max, p.phi_min), std::move(merge_rule),
            p.rules()};
}

/// The recommended adaptive configuration, chosen by bench/accuracy_per_cost on the paper's falling cable and
/// the taut-cable pulse (docs/RESULTS.md): the recovered-curvature estimator (6.2) in `norm`, looking ahead
/// `look_ahead_steps` time steps (6.3), the tolerance marker (equidistribution with a coarsening margin),
/// the paper's plain merge, bisection, a check every `check_every_steps` steps and a dwell of `dwell_steps`
/// steps. Times are in steps of the run because the user's dt already resolves the motion's time scale.
/// `tolerance` is the one accuracy knob: the estimated root-mean-square slope error of the cable [rad]
/// (displacement norm: [m]; energy norm: [J^(1/2)]); a smaller one gives a smaller error.
///
///     aancf::recommended_adaptivity preset{1e-3, 2.5e-4};   // TOL = 1e-3 rad, dt = 2.5e-4 s
///     auto driver = preset.driver();
///     aancf::adapt_initial_mesh(driver, sim, preset.initial_passes);
///     sim.run_to(3.0, 2.5e-4, driver);
struct recommended_adaptivity {
    double tolerance;  ///< TOL, in the unit of `norm`
    double dt;         ///< the run's time step [s]
    estimate_norm norm = estimate_norm::slope;
    double coarsening_margin = 6;        ///< merge below TOL / (margin sqrt(N))
    std::size_t check_every_steps = 40;  ///< (the check then costs about 1 % of a run)
    /// > 0: check every check_interval of simulated time instead [s]; with an error-controlled step, whose steps
    /// the controller chooses, check_every_steps dt (step_control.hpp)
    double check_interval = 0;
    double look_ahead_steps = 100;  ///< tau = look_ahead_steps dt
    double dwell_steps = 200;       ///< min_dwell = dwell_steps dt
    int initial_passes = 8;         ///< adapt_initial_mesh passes before the first step
    double min_length = 1e-3;       ///< [m]
    std::size_t max_elements = 10000;

    /// Throws std::invalid_argument naming a parameter out of range.
    void validate() const {
        const char* who = "recommended_adaptivity";
        require_positive(tolerance, who, "tolerance");
        require_positive(dt, who, "dt", "s");
        require_parameter(is_finite(coarsening_margin) && coarsening_margin >= 1, who, "coarsening_margin",
                          ">= 1 and finite", coarsening_margin);
        require_non_negative(look_ahead_steps, who, "look_ahead_steps");
        require_non_negative(dwell_steps, who, "dwell_steps");
        require_parameter(initial_passes >= 0, who, "initial_passes", ">= 0", initial_passes);
        rules().validate();
    }

    adaptation_rules rules() const {
        adaptation_rules r;
        r.min_length = min_length;
        r.max_elements = max_elements;
        r.min_dwell = dwell_steps * dt;
        r.check_every_steps = check_every_steps;
        r.check_interval = check_interval;
        return r;
    }

    auto driver() const {
        validate();
        return adaptive_driver(look_ahead(recovery_estimator(norm), look_ahead_steps * dt),
                               tolerance_marker(tolerance, coarsening_margin), plain_merge{}, rules());
    }
};

}  // namespace aancf
