#pragma once
/// @file acceleration_predictor.hpp
/// The Newton start of the HHT-I3 stepper (THEORY.md section 3): the guess of q_dd,n+1 and lambda_n+1 from
/// which a step's Newton iteration starts. A good start saves iterations and, with a kept factorisation,
/// refreshes of the iteration matrix; it does not change what a step converges to (the convergence test,
/// integrator/newton_convergence.hpp, decides that). The predictor is hht_index3's template parameter
/// Predictor; best_guess_predictor, below, is the default.
///
/// Requirements on a predictor type A, for `o` the stepper's hht_options, `beta` its HHT beta, `history` its
/// hht_history, `state` the dynamic_state<double> at t_n, `h` the step [s], `n` the number of coordinates and
/// q_dd, lambda Eigen::VectorXd:
///   A(o, beta)                                 REQUIRED. Made by the stepper from its options.
///   a.restart(history, n)                      REQUIRED. At a (re)start, where nothing has been learnt: sets
///                                              its part of the history (e.g. history.predictor to n entries).
///   a.predict(history, state, h, q_dd, lambda) REQUIRED. Writes the Newton start q_dd,n+1 and lambda_n+1
///                                              (sized as state.q_ddot and state.lambda).
///   a.learn(history, state, h, q_dd)           REQUIRED. After a converged step, q_dd its converged q_dd,n+1,
///                                              state and history still at t_n: learns from it, into history.
/// What a predictor learns is kept in the stepper's hht_history (predictor, fitted_weights), which a
/// checkpoint saves with it; the predictor object keeps only its options, so a restart from a checkpoint
/// continues bit for bit.
///
///     struct hold_predictor {   // q_dd,n+1 = q_dd,n, lambda_n+1 = lambda_n, nothing learnt
///         hold_predictor(const aancf::hht_options&, double) {}
///         void restart(aancf::hht_history& h, Eigen::Index n) const {
///             h.predictor.assign(static_cast<std::size_t>(n), aancf::acceleration_predictor::hold);
///         }
///         void predict(const aancf::hht_history&, const aancf::dynamic_state<double>& s, double,
///                      Eigen::VectorXd& q_dd, Eigen::VectorXd& lambda) const {
///             q_dd = s.q_ddot;
///             lambda = s.lambda;
///         }
///         void learn(aancf::hht_history&, const aancf::dynamic_state<double>&, double,
///                    const Eigen::VectorXd&) const {}
///     };
///     aancf::hht_index3<aancf::eigen_schur_solver, hold_predictor> stepper;
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <utility>

#include "aancf/integrator/dae_problem.hpp"
#include "aancf/integrator/hht_options.hpp"

namespace aancf {

namespace detail {
/// The coefficients of the extrapolated guesses of q_dd,n+1 = q_dd(t_n + h) from the accelerations of the
/// last steps (best_guess_predictor::predict, acceleration_predictor), h_1 = h_n-1 and h_2 = h_n-2 the two steps
/// before:
/// linear, q_dd,n + ratio (q_dd,n - q_dd,n-1) with ratio = h / h_1; quadratic, the parabola through q_dd,n-2,
/// q_dd,n-1 and q_dd,n in Newton's divided differences, q_dd,n + c1 (q_dd,n - q_dd,n-1) + c2 (q_dd,n-1 -
/// q_dd,n-2) with s = h (h + h_1) / (h_1 + h_2), c1 = ratio + s / h_1, c2 = -s / h_2 (equal steps: 3 q_dd,n -
/// 3 q_dd,n-1 + q_dd,n-2). Exact for accelerations linear, and quadratic, in time.
struct extrapolation_coefficients {
    double ratio = 0, c1 = 0, c2 = 0;
};
/// h > 0 and h_1 > 0; h_2 = 0: the linear coefficient only (c1 = c2 = 0).
inline extrapolation_coefficients extrapolation_coefficients_for(double h, double h_1, double h_2) {
    extrapolation_coefficients c;
    c.ratio = h / h_1;
    if (h_2 > 0) {
        const double s = h * (h + h_1) / (h_1 + h_2);
        c.c1 = c.ratio + s / h_1;
        c.c2 = -s / h_2;
    }
    return c;
}

/// The weights w of the `fitted` guess (acceleration_predictor::fitted): the least-squares fit of `target`
/// (the converged q_dd,n+1) by w_0 a + w_1 (a - p) + w_2 (p - o) over all coordinates, a = q_dd,n, p = q_dd,n-1,
/// o = q_dd,n-2. The differences keep the three columns apart where the motion is smooth (a, p and o are then
/// nearly equal); the 3 x 3 normal equations, summed in one pass over the four vectors, are scaled to a unit
/// diagonal and solved by LDL^T with pivoting, and a column that is zero gets the weight 0. `valid` is false
/// if the weights are not finite.
struct extrapolation_fit {
    std::array<double, 3> weights{};
    bool valid = false;
};
inline extrapolation_fit fit_extrapolation_weights(const Eigen::VectorXd& target, const Eigen::VectorXd& a,
                                                   const Eigen::VectorXd& p, const Eigen::VectorXd& o) {
    double g00 = 0, g01 = 0, g02 = 0, g11 = 0, g12 = 0, g22 = 0, r0 = 0, r1 = 0, r2 = 0;
    for (Eigen::Index i = 0; i < target.size(); ++i) {
        const double u0 = a(i), u1 = a(i) - p(i), u2 = p(i) - o(i), t = target(i);
        g00 += u0 * u0, g01 += u0 * u1, g02 += u0 * u2, g11 += u1 * u1, g12 += u1 * u2, g22 += u2 * u2;
        r0 += t * u0, r1 += t * u1, r2 += t * u2;
    }
    Eigen::Matrix3d gram;
    gram << g00, g01, g02, g01, g11, g12, g02, g12, g22;
    Eigen::Vector3d scale;
    for (int j = 0; j < 3; ++j) scale(j) = gram(j, j) > 0 ? 1 / std::sqrt(gram(j, j)) : 0.0;
    Eigen::Matrix3d scaled = scale.asDiagonal() * gram * scale.asDiagonal();
    for (int j = 0; j < 3; ++j)
        if (scale(j) == 0) scaled(j, j) = 1;  // a zero column: its weight is 0
    const Eigen::Vector3d w =
        scale.asDiagonal() * scaled.ldlt().solve(scale.asDiagonal() * Eigen::Vector3d(r0, r1, r2));
    extrapolation_fit fit;
    fit.valid = w.allFinite();
    if (fit.valid) fit.weights = {w(0), w(1), w(2)};
    return fit;
}

/// Whether two steps are equal for the `fitted` guess, whose weights belong to a step size (steps that land on
/// output times differ from dt in their last bits).
inline bool equal_steps(double h, double other) { return std::abs(h - other) <= 1e-9 * h; }
}  // namespace detail

/// The default Newton start (see the file comment for the requirements it meets): of the guesses hold,
/// extrapolate, stiff, quadratic and fitted (acceleration_predictor) the one that was closest to the last
/// step's converged accelerations, chosen with hht_options::predictor, quadratic_predictor and
/// fitted_predictor.
class best_guess_predictor {
public:
    using vector = Eigen::VectorXd;

    best_guess_predictor(const hht_options& options, double beta)
        : choice_(options.predictor),
          quadratic_(options.quadratic_predictor),
          fitted_(options.fitted_predictor),
          beta_(beta) {}

    /// After a (re)start nothing has been learnt: every coordinate starts from `stiff` (see predict()).
    void restart(hht_history& history, Eigen::Index n) const {
        history.predictor.assign(static_cast<std::size_t>(n), acceleration_predictor::stiff);
    }

    /// The Newton start q_dd,n+1 (into q_ddot) and lambda_n+1 (into lambda). No single guess suits every
    /// coordinate: on smooth motion the extrapolations from the last two and three steps are second- and
    /// third-order accurate (the parabola is the better start for most of a run:
    /// hht_options::quadratic_predictor), but a stiff, heavily damped mode (the boundary layer of the index-1
    /// accelerations at a clamp, the new node after a divide) has HHT accelerations that alternate in sign
    /// from step to step and decay only by the spectral radius, and there the extrapolation is several times
    /// worse than holding q_dd; on such modes the converged step barely moves, which the `stiff` guess
    /// predicts. So the guess that was closest to the converged q_dd in the last step is taken
    /// (learn(); for all coordinates at once or for each by itself, hht_options::predictor),
    /// starting from `stiff` after a (re)start, where nothing has been learnt: a smooth coordinate's error is
    /// then linear in the Newton correction, a stiff one's is not (on a 3 m cable of 3e4 elements, holding
    /// the index-1 accelerations predicts slope changes that make the first iteration matrix indefinite).
    /// lambda is extrapolated linearly (held after a (re)start).
    void predict(const hht_history& history, const dynamic_state<double>& state, double h, vector& q_ddot,
                 vector& lambda) const {
        q_ddot = state.q_ddot;
        lambda = state.lambda;
        const extrapolation_guesses e = extrapolation(history, h, q_ddot.size());
        const detail::extrapolation_coefficients& c = e.coefficients;
        const double stiff = -(1 - 2 * beta_) / (2 * beta_);
        // the fit's weights belong to the step they were learnt from (without q_dd,n-2 or q_dd,n-1 at that
        // step, the weights of the terms that need them are 0)
        const bool fitted = e.linear && detail::equal_steps(h, history.previous_step);
        const std::array<double, 3>& w = history.fitted_weights;
        const auto n = static_cast<std::size_t>(q_ddot.size());
        for (std::size_t i = 0; i < n; ++i) {
            const auto k = static_cast<Eigen::Index>(i);
            switch (history.predictor[i]) {
                case acceleration_predictor::hold:
                    break;
                case acceleration_predictor::extrapolate:
                    if (e.linear) q_ddot(k) += c.ratio * (state.q_ddot(k) - history.previous_q_ddot(k));
                    break;
                case acceleration_predictor::stiff:
                    q_ddot(k) *= stiff;
                    break;
                case acceleration_predictor::fitted:
                    if (fitted) {
                        const double p = history.previous_q_ddot(k);
                        const double o = e.older ? history.older_q_ddot(k) : p;
                        q_ddot(k) = w[0] * q_ddot(k) + w[1] * (q_ddot(k) - p) + w[2] * (p - o);
                        break;
                    }
                    // the step changed: the parabola, which follows it (with or without
                    // hht_options::quadratic_predictor, which only offers it to the choice), or the line
                    if (!e.older) {
                        if (e.linear) q_ddot(k) += c.ratio * (state.q_ddot(k) - history.previous_q_ddot(k));
                        break;
                    }
                    [[fallthrough]];
                case acceleration_predictor::quadratic:
                    if (e.older)
                        q_ddot(k) += c.c1 * (state.q_ddot(k) - history.previous_q_ddot(k)) +
                                     c.c2 * (history.previous_q_ddot(k) - history.older_q_ddot(k));
                    break;
            }
        }
        if (e.linear && history.previous_lambda.size() == lambda.size())
            lambda += c.ratio * (state.lambda - history.previous_lambda);
    }

    /// After a converged step (q_ddot the converged q_dd,n+1; state and history still at t_n): the guess of
    /// predict() that would have been closest, for all coordinates or per coordinate (hht_options::predictor).
    void learn(hht_history& history, const dynamic_state<double>& state, double h, const vector& q_ddot) const {
        const extrapolation_guesses e = extrapolation(history, h, q_ddot.size());
        const detail::extrapolation_coefficients& c = e.coefficients;
        const double stiff = -(1 - 2 * beta_) / (2 * beta_), none = std::numeric_limits<double>::infinity();
        // the guess with the least error (extrapolate, hold, stiff, quadratic in this order of preference on ties)
        const auto best_of = [](const std::array<double, 4>& error) {  // of extrapolate, hold, stiff, quadratic
            acceleration_predictor best = acceleration_predictor::extrapolate;
            double best_error = error[0];
            if (error[1] < best_error) best = acceleration_predictor::hold, best_error = error[1];
            if (error[2] < best_error) best = acceleration_predictor::stiff, best_error = error[2];
            if (error[3] < best_error) best = acceleration_predictor::quadratic;
            return best;
        };
        const auto errors = [&](std::size_t i) {  // |target - guess| of each guess at coordinate i
            const auto k = static_cast<Eigen::Index>(i);
            const double a = state.q_ddot(k), target = q_ddot(k);
            const double p = e.linear ? history.previous_q_ddot(k) : 0.0;
            const double o = e.quadratic ? history.older_q_ddot(k) : 0.0;
            return std::array<double, 4>{e.linear ? std::abs(target - a - c.ratio * (a - p)) : none,
                                         std::abs(target - a), std::abs(target - stiff * a),
                                         e.quadratic ? std::abs(target - a - c.c1 * (a - p) - c.c2 * (p - o)) : none};
        };
        if (choice_ == predictor_choice::per_coordinate) {
            for (std::size_t i = 0; i < history.predictor.size(); ++i) history.predictor[i] = best_of(errors(i));
            return;
        }
        // the fitted guess, where it can be formed: the other guesses are combinations in its span, so on the
        // step it is learnt from it is at least as close as the best of them. In the first two steps after a
        // (re)start it has fewer terms (p := a or o := p makes a column zero, whose weight is 0): w_0 q_dd,n,
        // which is at least as close as hold and stiff, then w_0 q_dd,n + w_1 (q_dd,n - q_dd,n-1), which is
        // at least as close as the line too (docs/RESULTS.md, "The stepper's Newton iteration").
        const bool equal_last = e.linear && detail::equal_steps(h, history.previous_step);
        const bool equal_older = equal_last && e.older && detail::equal_steps(h, history.older_step);
        if (fitted_ && (!e.linear || (equal_last && !e.older) || equal_older)) {
            const vector& p = e.linear ? history.previous_q_ddot : state.q_ddot;
            const vector& o = e.older ? history.older_q_ddot : p;
            const detail::extrapolation_fit fit = detail::fit_extrapolation_weights(q_ddot, state.q_ddot, p, o);
            if (fit.valid) {
                history.fitted_weights = fit.weights;
                std::fill(history.predictor.begin(), history.predictor.end(), acceleration_predictor::fitted);
                return;
            }
        }
        // the sums of the squared errors over all coordinates (as errors(i), vectorised)
        const auto a = state.q_ddot.array();
        const auto target = q_ddot.array();
        const std::array<double, 4> squares{
            e.linear ? (target - a - c.ratio * (a - history.previous_q_ddot.array())).square().sum() : none,
            (target - a).square().sum(), (target - stiff * a).square().sum(),
            e.quadratic ? (target - a - c.c1 * (a - history.previous_q_ddot.array()) -
                           c.c2 * (history.previous_q_ddot.array() - history.older_q_ddot.array()))
                              .square()
                              .sum()
                        : none};
        std::fill(history.predictor.begin(), history.predictor.end(), best_of(squares));
    }

private:
    /// Which extrapolated guesses predict() and learn() can form for a step h on n coordinates
    /// (those whose accelerations are kept since the last (re)start), and their coefficients.
    struct extrapolation_guesses {
        bool linear = false;     ///< q_dd,n-1 is kept: the linear extrapolation
        bool older = false;      ///< q_dd,n-2 is kept too (the fitted guess needs it)
        bool quadratic = false;  ///< and the parabola is among the guesses (hht_options::quadratic_predictor)
        detail::extrapolation_coefficients coefficients;
    };
    extrapolation_guesses extrapolation(const hht_history& history, double h, Eigen::Index n) const {
        extrapolation_guesses e;
        const double h1 = history.previous_step, h2 = history.older_step;
        e.linear = h1 > 0 && history.previous_q_ddot.size() == n;
        e.older = e.linear && h2 > 0 && history.older_q_ddot.size() == n;
        e.quadratic = e.older && quadratic_;
        if (e.linear) e.coefficients = detail::extrapolation_coefficients_for(h, h1, e.older ? h2 : 0.0);
        return e;
    }

    predictor_choice choice_;
    bool quadratic_, fitted_;
    double beta_;
};

namespace detail {
template <class A, class = void>
struct has_predict : std::false_type {};
template <class A>
struct has_predict<A, std::void_t<decltype(std::declval<A&>().predict(
                          std::declval<const hht_history&>(), std::declval<const dynamic_state<double>&>(), 0.0,
                          std::declval<Eigen::VectorXd&>(), std::declval<Eigen::VectorXd&>()))>> : std::true_type {};
template <class A, class = void>
struct has_learn : std::false_type {};
template <class A>
struct has_learn<A, std::void_t<decltype(std::declval<A&>().learn(
                        std::declval<hht_history&>(), std::declval<const dynamic_state<double>&>(), 0.0,
                        std::declval<const Eigen::VectorXd&>()))>> : std::true_type {};
template <class A, class = void>
struct has_predictor_restart : std::false_type {};
template <class A>
struct has_predictor_restart<
    A, std::void_t<decltype(std::declval<A&>().restart(std::declval<hht_history&>(), Eigen::Index{}))>>
    : std::true_type {};
}  // namespace detail

/// True if A meets the acceleration-predictor requirements (see the file comment).
template <class A>
inline constexpr bool is_acceleration_predictor_v = std::is_constructible_v<A, const hht_options&, double>&&
    detail::has_predict<A>::value&& detail::has_learn<A>::value&& detail::has_predictor_restart<A>::value;

/// Compile-time check with a readable message naming the first requirement A misses.
template <class A>
constexpr void check_acceleration_predictor() {
    static_assert(std::is_constructible_v<A, const hht_options&, double>,
                  "aancf: this Predictor type does not meet the acceleration-predictor requirements: it needs a "
                  "constructor A(const aancf::hht_options&, double beta) "
                  "(see aancf/integrator/acceleration_predictor.hpp)");
    static_assert(detail::has_predictor_restart<A>::value,
                  "aancf: this Predictor type does not meet the acceleration-predictor requirements: it needs "
                  "`void restart(aancf::hht_history&, Eigen::Index n)` "
                  "(see aancf/integrator/acceleration_predictor.hpp)");
    static_assert(detail::has_predict<A>::value,
                  "aancf: this Predictor type does not meet the acceleration-predictor requirements: it needs "
                  "`void predict(const aancf::hht_history&, const aancf::dynamic_state<double>&, double h, "
                  "Eigen::VectorXd& q_ddot, Eigen::VectorXd& lambda)` "
                  "(see aancf/integrator/acceleration_predictor.hpp)");
    static_assert(detail::has_learn<A>::value,
                  "aancf: this Predictor type does not meet the acceleration-predictor requirements: it needs "
                  "`void learn(aancf::hht_history&, const aancf::dynamic_state<double>&, double h, const "
                  "Eigen::VectorXd& q_ddot)` (see aancf/integrator/acceleration_predictor.hpp)");
}

}  // namespace aancf
