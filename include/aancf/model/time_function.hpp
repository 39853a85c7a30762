#pragma once
/// @file time_function.hpp
/// Scalar functions of time f(t) with their first and second derivatives, for loads (a load is its vector
/// times f(t)) and prescribed motion (a coordinate moves by f(t) from its reference value; its constraint
/// needs f'' for the acceleration equation, THEORY.md sections 2 and 3).
///
///     auto f = aancf::time_function<>::sine(0.05, 0.04, 0.0, 0.0, 0.02);   // amplitude, period, phase, start, until
///     auto v = f(0.01);                                                      // v.value, v.rate, v.acceleration
///     auto g = aancf::time_function<>::table({0, 1, 2}, {0, 1, 0.5});        // piecewise linear
///
/// The kinds and their parameters (the keys of a scenario file's `{ type = "...", ... }`):
///   constant     value                         f = value
///   ramp         start, end, from, to          from before start, linear to `to` at end, `to` after
///   step         at, from, to                  from before `at`, to from `at` on (a jump: f' and f'' are 0)
///   smooth_step  start, end, from, to          the quintic 10x^3 - 15x^4 + 6x^5 from `from` to `to`
///                                              (f, f', f'' continuous: the one for prescribed motion)
///   sine         amplitude, period, phase,     offset + amplitude sin(2 pi (t - start)/period + phase) on
///                start, until, offset          [start, until]; before and after, held at its end values
///   table        times, values                 piecewise linear through the points, held beyond them
///   custom       f, f', f''                    three user functions (none may be empty)
/// Where f' jumps (the ends of a ramp, the points of a table), the derivatives are those of the piece that
/// starts at t (right-sided); f'' there is a Dirac impulse and is not represented: use smooth_step or sine
/// for prescribed motion that must be smooth. Invalid parameters throw std::invalid_argument naming them.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "aancf/validation.hpp"

namespace aancf {

template <class Scalar = double>
class time_function {
public:
    /// f(t), f'(t) [1/s] and f''(t) [1/s^2].
    struct sample {
        Scalar value = 0, rate = 0, acceleration = 0;
    };
    enum class kind { constant, ramp, step, smooth_step, sine, table, custom };

    /// f = 1 (the default: a load applied as given).
    time_function() = default;

    static time_function constant(Scalar value = 1) {
        require_finite(value, "constant", "value");
        time_function f(kind::constant);
        f.from_ = value;
        return f;
    }
    /// `from` until start, linear to `to` at end (end > start), `to` after.
    static time_function ramp(Scalar start, Scalar end, Scalar from = 0, Scalar to = 1) {
        return transition(kind::ramp, "ramp", start, end, from, to);
    }
    /// `from` before `at`, `to` from `at` on.
    static time_function step(Scalar at, Scalar from = 0, Scalar to = 1) {
        require_finite(at, "step", "at");
        require_finite(from, "step", "from");
        require_finite(to, "step", "to");
        time_function f(kind::step);
        f.start_ = at;
        f.from_ = from;
        f.to_ = to;
        return f;
    }
    /// From `from` at start to `to` at end by 10x^3 - 15x^4 + 6x^5, x = (t - start)/(end - start).
    static time_function smooth_step(Scalar start, Scalar end, Scalar from = 0, Scalar to = 1) {
        return transition(kind::smooth_step, "smooth_step", start, end, from, to);
    }
    /// offset + amplitude sin(2 pi (t - start)/period + phase) for start <= t <= until, held at its value
    /// at start before and at until after (until may be infinite).
    static time_function sine(Scalar amplitude, Scalar period, Scalar phase = 0, Scalar start = 0,
                              Scalar until = std::numeric_limits<Scalar>::infinity(), Scalar offset = 0) {
        require_finite(amplitude, "sine", "amplitude");
        require_positive(period, "time_function::sine", "period", "s");
        require_finite(phase, "sine", "phase");
        require_finite(start, "sine", "start");
        require_parameter(!(until < start) && !std::isnan(until), "time_function::sine", "until", ">= start", until,
                          "s");
        require_finite(offset, "sine", "offset");
        time_function f(kind::sine);
        f.amplitude_ = amplitude;
        f.period_ = period;
        f.phase_ = phase;
        f.start_ = start;
        f.end_ = until;
        f.from_ = offset;
        return f;
    }
    /// Piecewise linear through (times[i], values[i]); times strictly increasing, at least one point.
    static time_function table(std::vector<Scalar> times, std::vector<Scalar> values) {
        require_parameter(!times.empty(), "time_function::table", "number of points", ">= 1", times.size());
        require_parameter(times.size() == values.size(), "time_function::table", "number of values",
                          "equal to the number of times", values.size());
        for (std::size_t i = 0; i < times.size(); ++i) {
            require_finite(times[i], "table", "times");
            require_finite(values[i], "table", "values");
            if (i > 0)
                require_parameter(times[i] > times[i - 1], "time_function::table", "times", "strictly increasing",
                                  times[i], "s");
        }
        time_function f(kind::table);
        f.times_ = std::move(times);
        f.values_ = std::move(values);
        return f;
    }
    /// f, f' and f'' given as functions; an empty one is refused.
    static time_function custom(std::function<Scalar(Scalar)> value, std::function<Scalar(Scalar)> rate,
                                std::function<Scalar(Scalar)> acceleration) {
        if (!value || !rate || !acceleration)
            throw std::invalid_argument(std::string("time_function::custom: the ") +
                                        (!value  ? "value"
                                         : !rate ? "rate"
                                                 : "acceleration") +
                                        " function is empty");
        time_function f(kind::custom);
        f.custom_value_ = std::move(value);
        f.custom_rate_ = std::move(rate);
        f.custom_acceleration_ = std::move(acceleration);
        return f;
    }

    /// The kind's name as in a scenario file ("constant", "ramp", ...).
    const char* name() const {
        static const char* const names[] = {"constant", "ramp", "step", "smooth_step", "sine", "table", "custom"};
        return names[static_cast<int>(kind_)];
    }

    /// f, f', f'' at t [s].
    sample operator()(Scalar t) const {
        using std::cos;
        using std::sin;
        sample out;
        switch (kind_) {
            case kind::constant:
                out.value = from_;
                break;
            case kind::ramp:
                if (t < start_) {
                    out.value = from_;
                } else if (t < end_) {
                    out.rate = (to_ - from_) / (end_ - start_);
                    out.value = from_ + out.rate * (t - start_);
                } else {
                    out.value = to_;
                }
                break;
            case kind::step:
                out.value = t < start_ ? from_ : to_;
                break;
            case kind::smooth_step: {
                if (t <= start_) {
                    out.value = from_;
                } else if (t >= end_) {
                    out.value = to_;
                } else {
                    const Scalar span = end_ - start_, x = (t - start_) / span, jump = to_ - from_;
                    out.value = from_ + jump * x * x * x * (10 + x * (-15 + 6 * x));
                    out.rate = jump / span * 30 * x * x * (1 - x) * (1 - x);
                    out.acceleration = jump / (span * span) * 60 * x * (1 - x) * (1 - 2 * x);
                }
                break;
            }
            case kind::sine: {
                const Scalar omega = 2 * Scalar(3.14159265358979323846264338327950288L) / period_;
                const Scalar clamped = t < start_ ? start_ : (t > end_ ? end_ : t);
                const Scalar angle = omega * (clamped - start_) + phase_;
                out.value = from_ + amplitude_ * sin(angle);
                if (t >= start_ && t <= end_) {
                    out.rate = amplitude_ * omega * cos(angle);
                    out.acceleration = -amplitude_ * omega * omega * sin(angle);
                }
                break;
            }
            case kind::table: {
                if (t <= times_.front() || times_.size() == 1) {
                    out.value = values_.front();
                    if (times_.size() > 1 && t == times_.front())
                        out.rate = (values_[1] - values_[0]) / (times_[1] - times_[0]);
                } else if (t >= times_.back()) {
                    out.value = values_.back();
                } else {
                    std::size_t i = 0;  // the piece [times_[i], times_[i+1]) that holds t
                    std::size_t lo = 0, hi = times_.size() - 1;
                    while (hi - lo > 1) {
                        const std::size_t mid = (lo + hi) / 2;
                        (times_[mid] <= t ? lo : hi) = mid;
                    }
                    i = lo;
                    out.rate = (values_[i + 1] - values_[i]) / (times_[i + 1] - times_[i]);
                    out.value = values_[i] + out.rate * (t - times_[i]);
                }
                break;
            }
            case kind::custom:
                out.value = custom_value_(t);
                out.rate = custom_rate_(t);
                out.acceleration = custom_acceleration_(t);
                break;
        }
        return out;
    }

    /// Int_a^b f(t) dt [the value's unit times s]: exact for every kind but custom, whose integral is
    /// taken with 5-point Gauss-Legendre on 256 equal panels of [a, b] (exact for a polynomial of degree 9 per
    /// panel). What a rate integrates to: a winch's paid-out length from its rate (model/winch.hpp).
    Scalar integral(Scalar a, Scalar b) const {
        if (kind_ != kind::custom) return antiderivative(b) - antiderivative(a);
        static const Scalar nodes[5] = {Scalar(-0.906179845938663992797626878299392965L),
                                        Scalar(-0.538469310105683091036314420700208805L), Scalar(0),
                                        Scalar(0.538469310105683091036314420700208805L),
                                        Scalar(0.906179845938663992797626878299392965L)};
        static const Scalar weights[5] = {
            Scalar(0.236926885056189087514264040719917363L), Scalar(0.478628670499366468041291514835638192L),
            Scalar(0.568888888888888888888888888888888889L), Scalar(0.478628670499366468041291514835638192L),
            Scalar(0.236926885056189087514264040719917363L)};
        const int panels = 256;
        const Scalar width = (b - a) / panels;
        Scalar sum = 0;
        for (int k = 0; k < panels; ++k) {
            const Scalar centre = a + (Scalar(k) + Scalar(0.5)) * width;
            for (int g = 0; g < 5; ++g) sum += weights[g] * custom_value_(centre + nodes[g] * width / 2);
        }
        return sum * width / 2;
    }

private:
    explicit time_function(kind k) : kind_(k) {}

    static void require_finite(Scalar value, const char* which, const char* name) {
        const std::string owner = std::string("time_function::") + which;
        require_parameter(is_finite(value), owner.c_str(), name, "finite", value);
    }

    static time_function transition(kind k, const char* which, Scalar start, Scalar end, Scalar from, Scalar to) {
        require_finite(start, which, "start");
        require_finite(end, which, "end");
        require_finite(from, which, "from");
        require_finite(to, which, "to");
        const std::string owner = std::string("time_function::") + which;
        require_parameter(end > start, owner.c_str(), "end", "greater than start", end, "s");
        time_function f(k);
        f.start_ = start;
        f.end_ = end;
        f.from_ = from;
        f.to_ = to;
        return f;
    }

    /// An antiderivative F of f (F' = f) for every kind but custom, continuous in t.
    Scalar antiderivative(Scalar t) const {
        using std::cos;
        switch (kind_) {
            case kind::constant:
                return from_ * t;
            case kind::ramp: {
                if (t < start_) return from_ * t;
                const Scalar slope = (to_ - from_) / (end_ - start_);
                const Scalar inside = t < end_ ? t : end_;
                const Scalar x = inside - start_;
                const Scalar F = from_ * inside + slope * x * x / 2;
                return t < end_ ? F : F + to_ * (t - end_);
            }
            case kind::step:
                return t < start_ ? from_ * t : from_ * start_ + to_ * (t - start_);
            case kind::smooth_step: {
                if (t <= start_) return from_ * t;
                const Scalar span = end_ - start_, jump = to_ - from_;
                const Scalar inside = t < end_ ? t : end_, x = (inside - start_) / span;
                // Int (10x^3 - 15x^4 + 6x^5) = 5/2 x^4 - 3 x^5 + x^6 (times the span)
                const Scalar F = from_ * inside + jump * span * x * x * x * x * (Scalar(2.5) + x * (-3 + x));
                return t < end_ ? F : F + to_ * (t - end_);
            }
            case kind::sine: {
                const Scalar omega = 2 * Scalar(3.14159265358979323846264338327950288L) / period_;
                const Scalar before = from_ + amplitude_ * std::sin(phase_);
                if (t < start_) return before * t;
                const Scalar inside = t < end_ ? t : end_;
                const Scalar F = before * start_ + from_ * (inside - start_) +
                                 amplitude_ / omega * (cos(phase_) - cos(omega * (inside - start_) + phase_));
                if (t <= end_) return F;
                return F + (from_ + amplitude_ * std::sin(omega * (end_ - start_) + phase_)) * (t - end_);
            }
            case kind::table: {
                if (t <= times_.front() || times_.size() == 1) return values_.front() * t;
                Scalar F = values_.front() * times_.front();
                for (std::size_t i = 0; i + 1 < times_.size(); ++i) {
                    const Scalar t0 = times_[i], t1 = times_[i + 1];
                    if (t <= t0) break;
                    const Scalar upto = t < t1 ? t : t1;
                    const Scalar slope = (values_[i + 1] - values_[i]) / (t1 - t0);
                    F += (values_[i] + slope * (upto - t0) / 2) * (upto - t0);
                }
                if (t > times_.back()) F += values_.back() * (t - times_.back());
                return F;
            }
            case kind::custom:
                break;
        }
        return 0;
    }

    kind kind_ = kind::constant;
    Scalar from_ = 1, to_ = 1, start_ = 0, end_ = 0, amplitude_ = 0, period_ = 1, phase_ = 0;
    std::vector<Scalar> times_, values_;
    std::function<Scalar(Scalar)> custom_value_, custom_rate_, custom_acceleration_;
};

}  // namespace aancf
