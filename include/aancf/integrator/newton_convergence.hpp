#pragma once
/// @file newton_convergence.hpp
/// When the HHT-I3 stepper's Newton iteration stops (THEORY.md section 3): the acceptance tests of an iterate
/// (increment, scaled residual, the error estimated from the contraction rate, round-off), the divergence
/// test, and the rule that refreshes a kept iteration matrix (modified Newton). The convergence test is
/// hht_index3's template parameter Convergence; newton_convergence, below, is the default.
///
/// One step attempt calls, in this order, for iteration k = 0, 1, ...: refresh_each_iteration() (whether the
/// matrix is to be made at this iterate even if one is kept), accepts_residual(k, ...) on the residual of the
/// iterate, exhausted(k), and after the Newton correction judge(k, ...). Requirements on a convergence-test
/// type C, for `o` the stepper's hht_options, k an int, `scaled_residual`, `q_scale` (||q||_inf of the iterate
/// [m]), `violation` (||Phi||_inf), `increment` (the correction's norm [m]) doubles, `fresh_matrix` a bool
/// (the correction was made with a matrix made at its iterate), `contraction` a double& (the rate kept in
/// hht_history::newton_contraction) and v a newton_verdict:
///   C(o)                                              REQUIRED. Made by the stepper from its options.
///   c.begin_step()                                    REQUIRED. At the start of a step attempt.
///   c.refresh_each_iteration()                        REQUIRED. -> bool: make the matrix at every iterate.
///   c.accepts_residual(k, scaled_residual, q_scale, violation)
///                                                     REQUIRED. -> bool: the iterate is converged as it is.
///   c.exhausted(k)                                    REQUIRED. -> bool: give up before correcting again.
///   c.judge(k, increment, q_scale, fresh_matrix, contraction)
///                                                     REQUIRED. -> newton_verdict for the corrected iterate.
///   c.reason(v)                                       REQUIRED. -> std::string: why a step failed (exhausted,
///                                                     not_finite, diverges), for step_result::reason.
/// The rate it measures goes into `contraction`, which the stepper keeps in its history (a checkpoint saves
/// it); any other state is the step attempt's own (begin_step() resets it).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "aancf/integrator/hht_options.hpp"

namespace aancf {

/// What judge() found for a corrected iterate.
enum class newton_verdict {
    iterate,     ///< go on with the kept matrix
    refresh,     ///< go on, with a matrix made at the next iterate
    retract,     ///< undo the correction (it grew by more than divergence_growth, made with a matrix not made at
                 ///< its iterate) and go on with a matrix made at the iterate before it
    converged,   ///< accept the corrected iterate
    exhausted,   ///< (exhausted(k)) no convergence within the allowed iterations
    not_finite,  ///< the correction is not finite
    diverges,    ///< the iteration diverges
};

/// The default convergence test, with the tolerances of hht_options (see there for each one and its
/// default): an iterate is accepted when its scaled residual and the correction that produced it are both
/// below their tolerances, or when the error left after its correction, estimated from the contraction rate
/// theta as theta / (1 - theta) ||d_k|| (the tail of a geometric series; Hairer & Wanner, Solving ODEs II,
/// sect. IV.8), is, or when the correction has reached round-off. With jacobian_update::when_slow a kept
/// matrix is refreshed when the correction contracts by less than contraction_limit (measured between two
/// corrections made with the same matrix) or after 3 iterations, and a correction of a matrix made at an earlier
/// iterate that grew by more than divergence_growth is undone first (retract);
/// the attempt is abandoned when the correction grows by more than divergence_growth twice in a row, each
/// from a fresh matrix.
class newton_convergence {
public:
    /// ||beta h^2 dq_dd|| <= this factor times ||q||_inf: the correction has reached round-off.
    static constexpr double round_off_factor = 64 * std::numeric_limits<double>::epsilon();

    explicit newton_convergence(const hht_options& options) : options_(options) {}

    void begin_step() {
        increment_small_ = false;
        previous_increment_ = 0;
        fresh_growth_ = false;
    }

    /// Full Newton makes the matrix at every iterate, until a correction passes the increment test.
    bool refresh_each_iteration() const {
        return options_.update == jacobian_update::every_iteration && !increment_small_;
    }

    /// The residual test of the iterate of iteration k (the increment test of the correction that made it
    /// must have passed too). Also sets the increment tolerance judge() uses, from this iterate's q_scale.
    bool accepts_residual(int iteration, double scaled_residual, double q_scale, double constraint_violation) {
        tolerance_ = options_.increment_abs + options_.increment_rel * q_scale;
        constraint_small_ = constraint_violation <= options_.constraint_tolerance;
        residual_small_ =
            scaled_residual <= options_.residual_abs + options_.residual_rel * q_scale && constraint_small_;
        return iteration > 0 && increment_small_ && residual_small_;
    }

    bool exhausted(int iteration) const { return iteration == options_.max_iterations; }

    /// The corrected iterate of iteration k: converged, diverging, or to go on (with a refreshed matrix or
    /// not). `contraction` is the last measured rate ||d_k|| / ||d_k-1||, updated here (at the first
    /// iteration of a step the last step's rate is used).
    newton_verdict judge(int iteration, double increment, double q_scale, bool fresh_matrix, double& contraction) {
        if (!std::isfinite(increment)) return newton_verdict::not_finite;
        increment_small_ = increment <= tolerance_;
        if (iteration > 0 && previous_increment_ > 0) contraction = std::min(1.0, increment / previous_increment_);
        const double theta = contraction;
        const bool error_small =
            iteration > 0 && theta < 1 && theta / (1 - theta) * increment <= tolerance_ && constraint_small_;
        // Accept the corrected iterate when its estimated error is below the tolerance, or its correction
        // was small and the residual that produced it was small (the new residual is smaller still), or
        // the correction reached round-off.
        const bool at_round_off = iteration > 0 && increment <= round_off_factor * q_scale;
        if (error_small || (increment_small_ && residual_small_) || at_round_off) return newton_verdict::converged;
        // Divergence: the correction grew more than divergence_growth-fold twice in a row, each time from a
        // matrix made at the iterate itself (a kept one is refreshed first); Newton will not recover (the
        // iterate runs off to overflow), so the attempt stops here instead of using up max_iterations. A
        // growth from a kept matrix does not count: the fresh matrix's first correction then also undoes
        // the kept one's bad correction and may be larger than it (the 3 m cable on 1e5 elements, 93
        // steps after the release: 5.9e-11, 1.6e-9 kept, 7.7e-9 fresh, 5.7e-9, 8.1e-11 m, converged).
        const bool grew = iteration > 0 && increment > options_.divergence_growth * previous_increment_;
        if (grew && fresh_matrix && fresh_growth_) return newton_verdict::diverges;
        fresh_growth_ = grew && fresh_matrix;
        // contracting too slowly: refresh at the next iterate (not once the correction is below the tolerance,
        // where only the residual test is left and the rate may be a ratio of round-off). A rate is a matrix's own
        // only between two corrections made with it: the first correction of a matrix made at its iterate also undoes
        // what the kept one's last correction did wrong, so it is not judged against that one (refreshing it there
        // threw away a good matrix: the falling cable's long controlled steps took a second fresh matrix per step),
        // unless it grew by more than divergence_growth: then the next iterate gets a fresh matrix too, so that the
        // divergence test above can see a second growth from a fresh matrix
        const bool slow = options_.update == jacobian_update::when_slow && iteration > 0 && !increment_small_ &&
                          (!fresh_matrix || grew) &&
                          (increment > options_.contraction_limit * previous_increment_ || iteration >= 3);
        // a correction of a matrix made at an earlier iterate that grew by more than divergence_growth has taken the
        // iterate away from the solution: it is undone, and the fresh matrix made where it started (THEORY.md section
        // 3.2). Made at the worse iterate instead, the objective damping's fast events in space (S2 on 144 elements)
        // alternated a fresh correction and a growing one until the step was halved.
        if (slow && !fresh_matrix && grew) return newton_verdict::retract;
        previous_increment_ = increment;
        return slow ? newton_verdict::refresh : newton_verdict::iterate;
    }

    std::string reason(newton_verdict verdict) const {
        switch (verdict) {
            case newton_verdict::exhausted:
                return "no convergence in " + std::to_string(options_.max_iterations) + " iterations";
            case newton_verdict::not_finite:
                return "the Newton increment is not finite";
            case newton_verdict::diverges:
                return "the Newton iteration diverges (its correction grew by more than divergence_growth "
                       "in two iterations in a row, each from a fresh matrix)";
            default:
                return "";
        }
    }

private:
    hht_options options_;
    double tolerance_ = 0;           ///< the increment tolerance at the current iterate [m]
    double previous_increment_ = 0;  ///< the last correction's norm in this attempt [m] (0: none yet)
    bool increment_small_ = false, residual_small_ = false, constraint_small_ = false;
    bool fresh_growth_ = false;  ///< the last correction grew by more than divergence_growth from a fresh matrix
};

namespace detail {
template <class C, class = void>
struct is_newton_convergence_impl : std::false_type {};
template <class C>
struct is_newton_convergence_impl<
    C, std::void_t<decltype(std::declval<C&>().begin_step()),
                   decltype(bool(std::declval<const C&>().refresh_each_iteration())),
                   decltype(bool(std::declval<C&>().accepts_residual(0, 0.0, 0.0, 0.0))),
                   decltype(bool(std::declval<const C&>().exhausted(0))),
                   decltype(newton_verdict(std::declval<C&>().judge(0, 0.0, 0.0, true, std::declval<double&>()))),
                   decltype(std::string(std::declval<const C&>().reason(newton_verdict::exhausted)))>>
    : std::true_type {};
}  // namespace detail

/// True if C meets the convergence-test requirements (see the file comment).
template <class C>
inline constexpr bool is_newton_convergence_v =
    std::is_constructible_v<C, const hht_options&>&& detail::is_newton_convergence_impl<C>::value;

/// Compile-time check with a readable message; call it where C is known.
template <class C>
constexpr void check_newton_convergence() {
    static_assert(is_newton_convergence_v<C>,
                  "aancf: this Convergence type does not meet the convergence-test requirements: it needs a "
                  "constructor C(const aancf::hht_options&) and begin_step(), refresh_each_iteration(), "
                  "accepts_residual(k, scaled_residual, q_scale, violation), exhausted(k), "
                  "judge(k, increment, q_scale, fresh_matrix, contraction) and reason(verdict) "
                  "(see aancf/integrator/newton_convergence.hpp)");
}

}  // namespace aancf
