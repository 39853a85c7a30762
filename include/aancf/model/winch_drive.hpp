#pragma once
/// @file winch_drive.hpp
/// The drive of a constant-tension winch (THEORY.md section 11.6): the paid-out length p(t) is not prescribed but
/// follows from the condition that the exit's reaction holds the set tension, T(t_n+1) = T_set(t_n+1), while the
/// winch's speed stays within max_rate (beyond it the winch runs at max_rate and the tension is what the cable
/// makes). Over the step from t_n the rate is linear, u(t) = u_n + a (t - t_n), so p(t) = p_n + u_n tau + a tau^2 / 2
/// (tau = t - t_n) and u' = a; the step finds a (its end rate u_n+1 = u_n + a h) by the secant method on the
/// tension's residual, one Newton solve of the step per guess (hht_index3: a problem's step condition,
/// integrator/dae_problem.hpp). The winch then enters the element at it (model/winch.hpp) as a prescribed one does:
/// s_w(t) from p(t), its rate u and u'.
///
///     aancf::tension_drive drive(aancf::time_function<>::constant(5e3), 1.0, 1e-6);   // N, m/s, relative
///     drive.begin_step(t, h, p_floor);                       // at each attempt: commits the step that ended at t
///     auto verdict = drive.settle(t + h, h, T, false, -1e4);  // after Newton converged: met, or a new guess
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "aancf/integrator/dae_problem.hpp"
#include "aancf/io/state_stream.hpp"
#include "aancf/model/time_function.hpp"

namespace aancf {

/// The drive of a winch that holds a tension (file comment); the paid-out length counts from start_time.
class tension_drive {
public:
    tension_drive() = default;
    /// tension [N] (a time function), max_rate [m/s] > 0, tolerance: the relative tension error a step may end with.
    tension_drive(time_function<double> tension, double max_rate, double tolerance, double start_time = 0)
        : tension_(std::move(tension)), max_rate_(max_rate), tolerance_(tolerance), t_(start_time) {
        require_parameter(max_rate > 0 && std::isfinite(max_rate), "tension_drive", "max_rate", "positive and finite",
                          max_rate, "m/s");
        require_parameter(tolerance > 0 && tolerance < 1, "tension_drive", "tension_tolerance", "in (0, 1)", tolerance);
        require_parameter(std::isfinite(start_time), "tension_drive", "start_time", "finite", start_time, "s");
    }

    /// T_set(t) [N].
    double target(double t) const { return tension_(t).value; }
    double max_rate() const { return max_rate_; }
    /// p(t) [m]: paid out since start_time, on the current step's segment.
    double paid_out(double t) const {
        const double tau = t - t_;
        return p_ + u_ * tau + a_ * tau * tau / 2;
    }
    /// u(t) [m/s] on the current step's segment.
    double rate(double t) const { return u_ + a_ * (t - t_); }
    /// u'(t) [m/s^2] where the forces need it: not the segment's own a, the mean of u' over the step (at its middle
    /// to second order), but the line through it and the last step's mean, at t. A step's forces at its end
    /// would otherwise lag half a step behind, a first-order error in time (THEORY.md section 11.6).
    double rate_change(double t) const {
        if (!(step_ > 0)) return a_;
        const double middle = t_ + step_ / 2, spacing = (step_ + last_step_) / 2;
        return a_ + (a_ - last_a_) * (t - middle) / spacing;
    }

    /// At the start of an attempt from t_n of size h. A t_n past the segment's start means the step to t_n was
    /// accepted: its end becomes the segment's start (p_n, u_n), held at p_floor (the least paid-out length,
    /// min_length's; there the winch has stopped and does not reel in). The first guess of a is the line through
    /// the last two steps' a at this step's middle, within max_rate at t_n + h. Throws std::logic_error for a t_n before the segment (a state the drive has
    /// not been through).
    void begin_step(double t_n, double h, double p_floor) {
        if (t_n < t_)
            throw std::logic_error("tension_drive: a step from t = " + std::to_string(t_n) +
                                   " s, before the drive's last step (" + std::to_string(t_) + " s)");
        const bool accepted = t_n > t_;
        if (accepted) {
            p_ = paid_out(t_n);
            u_ = rate(t_n);
            older_a_ = last_a_;
            older_step_ = last_step_;
            last_a_ = a_;
            last_step_ = t_n - t_;
            t_ = t_n;
        }
        step_ = h;
        if (!(last_step_ > 0)) last_step_ = h;  // the first step: the winch was at rest before it (last_a 0)
        // the first guess: the line through the last two steps' means at this step's middle (a retried attempt
        // keeps the guess it had)
        if (accepted && older_step_ > 0)
            a_ = last_a_ + (last_a_ - older_a_) * (last_step_ + h) / (older_step_ + last_step_);
        if (p_ <= p_floor) {
            p_ = p_floor;
            u_ = std::max(u_, 0.0);
            a_ = std::max(a_, 0.0);
            last_a_ = std::max(last_a_, 0.0);
            older_a_ = std::max(older_a_, 0.0);
        }
        a_ = (std::clamp(u_ + a_ * h, -max_rate_, max_rate_) - u_) / h;
        has_round_ = false;
    }

    /// After Newton converged the attempt to t_next = t_n + h with the exit's tension T [N]: met if T is within the
    /// tolerance of T_set(t_next), or if the winch runs at max_rate (or has stopped at min_length, `stopped`) in the
    /// direction the residual asks for; otherwise adjusted, with a new a by the secant through this attempt's
    /// previous guess (or the slope dT/du_n+1 kept from the last step, or `slope_estimate` [N s/m] at the first).
    step_condition_verdict settle(double t_next, double h, double T, bool stopped, double slope_estimate) {
        ++checks_;
        const double T_set = target(t_next), residual = T - T_set;
        const double u_end = rate(t_next);
        if (!std::isfinite(residual)) return step_condition_verdict::failed;
        if (std::abs(residual) <= tolerance_ * std::max(std::abs(T_set), std::abs(T)))
            return step_condition_verdict::met;
        if ((residual > 0 && u_end >= max_rate_) || (residual < 0 && (u_end <= -max_rate_ || stopped)))
            return step_condition_verdict::met;
        if (has_round_ && u_end != last_rate_) {
            const double secant = (residual - last_residual_) / (u_end - last_rate_);
            if (secant < 0 && std::isfinite(secant)) slope_ = secant;
        }
        const double slope = slope_ < 0 ? slope_ : slope_estimate;
        if (!(slope < 0) || !std::isfinite(slope)) return step_condition_verdict::failed;
        const double next = std::clamp(u_end - residual / slope, -max_rate_, max_rate_);
        if (next == u_end) return step_condition_verdict::met;  // at max_rate
        has_round_ = true;
        last_rate_ = u_end;
        last_residual_ = residual;
        a_ = (next - u_) / h;
        ++corrections_;
        return step_condition_verdict::adjusted;
    }

    /// How often settle() was asked (one per converged Newton solve of an attempt), and how often it corrected the
    /// rate (each a further Newton solve).
    std::uint64_t checks() const { return checks_; }
    std::uint64_t corrections() const { return corrections_; }

    /// The state that decides the drive's future (the state protocol of adaptivity/policy_state.hpp): the segment
    /// (t_n, p_n, u_n, a, h), the last two steps' (a, h), the kept slope and the counters.
    void save_state(state_writer& out) const {
        for (const double* v : state_fields(*this)) out.write_double(*v);
        out.write_u64(checks_);
        out.write_u64(corrections_);
    }
    /// Reads what save_state wrote; throws state_stream_error if it is truncated, std::invalid_argument for
    /// values that are not finite or a rate beyond max_rate.
    void load_state(state_reader& in) {
        std::array<double, 10> values;
        for (double& v : values) {
            v = in.read_double("winch drive state");
            require_parameter(std::isfinite(v), "tension_drive::load_state", "state", "finite", v);
        }
        require_parameter(std::abs(values[2]) <= max_rate_, "tension_drive::load_state", "u", "within max_rate",
                          values[2], "m/s");
        const std::uint64_t checks = in.read_u64("winch drive checks"),
                            corrections = in.read_u64("winch drive corrections");
        const auto fields = state_fields(*this);
        for (std::size_t k = 0; k < fields.size(); ++k) *fields[k] = values[k];
        checks_ = checks;
        corrections_ = corrections;
        has_round_ = false;
    }

private:
    /// The values save_state writes, in its order (u third), of a drive or a const one.
    template <class Drive>
    static std::array<std::conditional_t<std::is_const_v<Drive>, const double*, double*>, 10> state_fields(Drive& d) {
        return {&d.t_,      &d.p_,         &d.u_,       &d.a_,          &d.step_,
                &d.last_a_, &d.last_step_, &d.older_a_, &d.older_step_, &d.slope_};
    }

    time_function<double> tension_ = time_function<double>::constant(0);
    double max_rate_ = std::numeric_limits<double>::infinity();
    double tolerance_ = 1e-6;
    double t_ = 0, p_ = 0, u_ = 0, a_ = 0;  ///< the segment: from t_n [s], p_n [m], u_n [m/s], a [m/s^2]
    double step_ = 0;                       ///< the attempt's h [s] (0: none begun yet)
    double last_a_ = 0, last_step_ = 0;     ///< the last accepted step's a [m/s^2] and h [s]
    double older_a_ = 0, older_step_ = 0;   ///< the step's before it
    double slope_ = 0;                      ///< dT/du_n+1 [N s/m] of the last secant (0: none yet)
    std::uint64_t checks_ = 0, corrections_ = 0;
    // the attempt's previous guess (the secant's other point)
    bool has_round_ = false;
    double last_rate_ = 0, last_residual_ = 0;
};

}  // namespace aancf
