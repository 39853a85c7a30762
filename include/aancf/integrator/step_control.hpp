#pragma once
/// @file step_control.hpp
/// The error-controlled step of the HHT-I3 stepper (THEORY.md section 3.7): the options, the step-size
/// controller and its checkpointed state. The stepper (hht_index3::local_error_ratio) measures the local error of a
/// converged step by Zienkiewicz and Xie's estimate from the change of acceleration,
///
///     e_i = (|beta - 1/6| + |gamma - 1/2|) h^2 |q_dd,n+1 - q_dd,n|_i w_i,
///
/// the displacement's and the velocity's (times h) leading local error terms of the Newmark family, w_i the
/// coordinate's position scale (1 for a position, the element length's (4/27) for a slope), so e is metres of the
/// cable's position field; the multipliers are left out, as index-3 codes do. The ratio
///
///     r = max_i e_i / (tol + rtol |w_i q_i|)         (per step), or  r T_ref / h  (per unit step)
///
/// (with an allowed error of at least error_floor, below which the estimate measures Newton's stopping point)
///
/// is what step_controller judges: a step with r <= 1 is accepted. Per unit step (reference_time T_ref > 0, the
/// programs' default with the run's end time) the local errors of a run add up to at most tol over T_ref, so tol is
/// the position error the run may accumulate [m], and ten times smaller a tolerance gives about ten times smaller an
/// error (the per-step form gives tol^(2/3)).
///
/// The controller is Gustafsson's PI controller (Hairer and Wanner, Solving ODEs II, IV.2):
///
///     h_new = h * safety * r_n^(-0.7/k) * r_n-1^(0.4/k)     k = 3 per step, 2 per unit step (r ~ h^k)
///
/// limited to [max_shrink, max_growth] h, to [dt_min, dt_max], and held where it lies within [0.9, hold_band] of
/// the step it has: the kept factorisation of a modified Newton iteration is made for one h (hht_index3 refactorises
/// beyond 1 %), so a step that changes by a few per cent costs more than it saves. Newton's ceiling: a step whose
/// iteration needed more than newton_ceiling iterations or a refreshed matrix (a second factorisation; the first may
/// be the new step's) does not grow, as it is near Newton's reach; one that did not converge is retried at a
/// quarter. A rejected step is retried with h r^(-1/k) safety; below dt_min the run fails.
///
///     aancf::step_control_options o;
///     o.tolerance = 1e-4;                       // m
///     o.reference_time = 3.0;                   // s: the run's length, so that 1e-4 m is the whole run's error
///     sim.set_step_control(o, 1e-3);            // 1e-3 s: the first step
///     sim.run_to(3.0, 1e-3);                    // steps of the controller's choosing, landing on 3 s exactly
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>

#include "aancf/integrator/dae_problem.hpp"
#include "aancf/io/state_stream.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// What the error-controlled step aims at and how it moves (see the file comment).
struct step_control_options {
    double tolerance = 1e-4;        ///< tol [m] of the cable's position; > 0
    double relative_tolerance = 0;  ///< rtol [-], of each coordinate's |w_i q_i|
    double reference_time = 0;      ///< T_ref [s]: > 0 controls the error per unit step, 0 the error per step
    double dt_min = 1e-10;          ///< [s] the smallest step; a rejected step below it fails the run
    double dt_max = std::numeric_limits<double>::infinity();  ///< [s] the largest step
    double safety = 0.9;                                      ///< of the step the estimate asks for
    double max_growth = 2;                                    ///< the most a step grows from one step to the next
    double max_shrink = 0.2;                                  ///< the least factor of a step (after a rejection too)
    double hold_band = 1.3;  ///< a new step within [0.9, hold_band] of the one it has keeps it
    int newton_ceiling = 6;  ///< a step that needed more Newton iterations does not grow
    /// [m] the local error no step is rejected for: a thousand times the Newton iteration's default increment
    /// tolerance (hht_options::increment_abs), below which the estimate measures where Newton stopped, not the
    /// step (per unit step, the allowed error tol h / T_ref would otherwise fall below it on short steps)
    double error_floor = 1e-10;
    /// Newton's increment tolerance is this fraction of the error allowed per step, allowed_error(h) (never below
    /// hht_options::increment_abs; 0: that alone). A Newton error e left in a step is carried on by the later
    /// steps through the velocity it implies, about 2 e / h (THEORY.md section 3.7), which over a second is
    /// 2 e / h against the error tol the control allows a second: 1e-2 would keep it at 2 % of that, but the
    /// errors of successive steps' iterations with a kept matrix share their sign and add up: measured on the falling
    /// cable's preset (bench/time_accuracy) with 1e-2, the tip's error at TOL 3e-5 was 1.4e-4 m against the 6.3e-5 m
    /// Newton converged to 1e-3 of the allowed error gives; with 3e-3, 6.9e-5 m (at TOL 1e-3 4.7 mm, 3.68 mm, against
    /// 3.69 mm), at 10-15 % more iterations and no more factorisations. At the fixed-step increment_abs of 1e-12 m
    /// Newton iterated far below a long step's error (the falling cable at TOL 1e-3: 7e-6 m a step): 5.4
    /// iterations and 2.6 factorisations a step.
    double newton_fraction = 3e-3;

    /// Throws std::invalid_argument naming the first option out of range.
    void validate() const {
        const char* who = "step_control_options";
        require_positive(tolerance, who, "tolerance", "m");
        require_non_negative(relative_tolerance, who, "relative_tolerance");
        require_non_negative(reference_time, who, "reference_time", "s");
        require_positive(dt_min, who, "dt_min", "s");
        require_parameter(dt_max > 0 && !std::isnan(dt_max), who, "dt_max", "> 0", dt_max, "s");
        require_parameter(dt_min <= dt_max, who, "dt_min", ("<= dt_max (" + std::to_string(dt_max) + " s)").c_str(),
                          dt_min, "s");
        require_parameter(safety > 0 && safety <= 1, who, "safety", "in (0, 1]", safety);
        require_parameter(max_growth > 1 && std::isfinite(max_growth), who, "max_growth", "> 1 and finite", max_growth);
        require_parameter(max_shrink > 0 && max_shrink < 1, who, "max_shrink", "in (0, 1)", max_shrink);
        require_parameter(hold_band >= 1 && hold_band <= max_growth, who, "hold_band", "in [1, max_growth]", hold_band);
        require_parameter(newton_ceiling >= 1, who, "newton_ceiling", ">= 1", newton_ceiling);
        require_non_negative(error_floor, who, "error_floor", "m");
        require_parameter(newton_fraction >= 0 && newton_fraction <= 1, who, "newton_fraction", "in [0, 1]",
                          newton_fraction);
    }
    /// The power k of h in the ratio r (r ~ h^k): 3 per step, 2 per unit step.
    double ratio_order() const { return reference_time > 0 ? 2.0 : 3.0; }
};

/// What the controller counts over a run (run.json's "step_control").
struct step_control_counters {
    std::size_t accepted = 0;                                   ///< steps taken
    std::size_t rejected_error = 0;                             ///< converged steps rejected for their local error
    std::size_t rejected_newton = 0;                            ///< steps whose Newton iteration did not converge
    double smallest = std::numeric_limits<double>::infinity();  ///< [s] the smallest step taken
    double largest = 0;                                         ///< [s] the largest step taken
};

/// Everything the controller carries from step to step (a checkpoint's part, docs/CHECKPOINT.md).
struct step_controller_state {
    double next_step = 0;       ///< [s] the step it will take where no output time is closer
    double previous_ratio = 0;  ///< r of the last accepted step (0: none since the start or a mesh change)
    bool after_rejection = false;
    step_control_counters counters;

    void save_state(state_writer& out) const {
        out.write_double(next_step);
        out.write_double(previous_ratio);
        out.write_bool(after_rejection);
        out.write_size(counters.accepted);
        out.write_size(counters.rejected_error);
        out.write_size(counters.rejected_newton);
        out.write_double(counters.smallest);
        out.write_double(counters.largest);
    }
    void load_state(state_reader& in) {
        next_step = in.read_double("step control next_step");
        previous_ratio = in.read_double("step control previous_ratio");
        after_rejection = in.read_bool("step control after_rejection");
        counters.accepted = in.read_size("step control accepted");
        counters.rejected_error = in.read_size("step control rejected_error");
        counters.rejected_newton = in.read_size("step control rejected_newton");
        counters.smallest = in.read_double("step control smallest");
        counters.largest = in.read_double("step control largest");
        if (!(next_step > 0) || !std::isfinite(next_step) || !(previous_ratio >= 0))
            in.fail("step control state out of range (next_step " + std::to_string(next_step) + " s)");
    }
};

/// The step-size controller (see the file comment). It chooses each step, judges each converged attempt and
/// learns from it; it never touches the state.
class step_controller {
public:
    step_controller() = default;
    /// Throws std::invalid_argument for options out of range or a first step that is not positive.
    step_controller(const step_control_options& options, double first_step) : options_(options) {
        options_.validate();
        require_positive(first_step, "step_controller", "first step (dt)", "s");
        state_.next_step = std::clamp(first_step, options_.dt_min, options_.dt_max);
    }

    const step_control_options& options() const { return options_; }
    const step_controller_state& state() const { return state_; }
    const step_control_counters& counters() const { return state_.counters; }
    double next_step() const { return state_.next_step; }
    void save_state(state_writer& out) const { state_.save_state(out); }
    void load_state(state_reader& in) { state_.load_state(in); }

    /// The step from t towards t_target: the rest of the interval in equal steps no longer than next_step(), so that
    /// an output time is met exactly and equal intervals are taken with equal steps (one factorisation).
    double step_toward(double t, double t_target) const {
        const double rest = t_target - t;
        const double steps = std::max(1.0, std::ceil(rest / state_.next_step * (1 - 1e-9)));
        return rest / steps;
    }

    /// The absolute error an attempt of size h may make [m]: tolerance h / T_ref (per unit step) or tolerance (per
    /// step), no less than error_floor.
    double allowed_error(double h) const {
        const double per_step =
            options_.reference_time > 0 ? options_.tolerance * h / options_.reference_time : options_.tolerance;
        return std::max(per_step, options_.error_floor);
    }

    /// The error ratio r of an attempt of size h whose largest scaled local error per step is `error_per_step` (in
    /// units of the tolerance), with the allowed error per step no less than error_floor.
    double ratio(double error_per_step, double h) const {
        return error_per_step * options_.tolerance / allowed_error(h);
    }

    /// Judges a converged attempt of size h with error ratio r whose Newton iteration needed `iterations` iterations
    /// and `factorizations` factorisations, at time t: true to accept it. Sets the next step either way; throws
    /// step_failure if a rejected step would fall below dt_min.
    bool judge(double t, double h, double r, int iterations, int factorizations = 0) {
        const double k = options_.ratio_order();
        if (!(r <= 1)) {  // NaN too
            ++state_.counters.rejected_error;
            const double factor = std::isfinite(r)
                                      ? std::max(options_.max_shrink, options_.safety * std::pow(r, -1 / k))
                                      : options_.max_shrink;
            shrink_to(t, h * factor, "its local error is " + format(r) + " times the tolerance");
            state_.after_rejection = true;
            return false;
        }
        double factor = options_.safety * std::pow(std::max(r, 1e-10), -0.7 / k);
        if (state_.previous_ratio > 0) factor *= std::pow(state_.previous_ratio, 0.4 / k);
        factor = std::clamp(factor, options_.max_shrink, options_.max_growth);
        if (state_.after_rejection) factor = std::min(factor, 1.0);
        // Newton's ceiling: a step that needed many iterations or a refreshed matrix (a second factorisation; the
        // first may be the new step's) was too long for the iteration, whatever its error
        if (iterations > options_.newton_ceiling || factorizations > 1) factor = std::min(factor, 1.0);
        const double current = state_.next_step, proposed = h * factor;
        const bool clipped = h < current * (1 - 1e-9);
        if (proposed >= options_.hold_band * current)
            state_.next_step = std::min(proposed, options_.max_growth * current);
        else if (proposed < 0.9 * current && !(clipped && factor >= 0.9))
            state_.next_step = proposed;
        state_.next_step = std::clamp(state_.next_step, options_.dt_min, options_.dt_max);
        state_.previous_ratio = std::max(r, 1e-10);
        state_.after_rejection = false;
        auto& c = state_.counters;
        ++c.accepted;
        c.smallest = std::min(c.smallest, h);
        c.largest = std::max(c.largest, h);
        return true;
    }

    /// After an attempt of size h whose Newton iteration did not converge (`why`): the next attempt at a quarter.
    void newton_failed(double t, double h, const std::string& why) {
        ++state_.counters.rejected_newton;
        shrink_to(t, h / 4, "Newton's iteration did not converge: " + why);
        state_.after_rejection = true;
    }

    /// After a mesh change: the step it had stays, the PI memory (an error of the old mesh) goes.
    void restart() { state_.previous_ratio = 0; }

private:
    void shrink_to(double t, double h, const std::string& why) {
        if (h < options_.dt_min) {
            std::ostringstream message;
            message.precision(6);
            message << "the error-controlled step failed at t = " << t << " s: the step would fall to " << h
                    << " s, below dt_min = " << options_.dt_min << " s (" << why << ")";
            throw step_failure(message.str());
        }
        state_.next_step = std::min(h, options_.dt_max);
    }
    static std::string format(double v) {
        std::ostringstream s;
        s.precision(3);
        s << v;
        return s.str();
    }

    step_control_options options_;
    step_controller_state state_;
};

}  // namespace aancf
