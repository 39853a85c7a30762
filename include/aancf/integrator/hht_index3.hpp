#pragma once
/// @file hht_index3.hpp
/// The HHT-alpha method for index-3 DAEs of Negrut et al. 2007 (THEORY.md section 3):
///
///     q_{n+1}   = q_n + h q_d,n + h^2/2 [(1 - 2 beta) q_dd,n + 2 beta q_dd,n+1]
///     q_d,n+1   = q_d,n + h [(1 - gamma) q_dd,n + gamma q_dd,n+1]
///     (1/(1+alpha)) M q_dd,n+1 + (Phi_q^T lambda - Q)_{n+1} - (alpha/(1+alpha)) (Phi_q^T lambda - Q)_n = 0
///     (1/(beta h^2)) Phi(q_{n+1}, t_{n+1}) = 0
///
/// alpha in [-1/3, 0], gamma = (1 - 2 alpha)/2, beta = (1 - alpha)^2/4. Newton on (q_dd, lambda) with the
/// iteration matrix [M/(1+alpha) + gamma h D + beta h^2 K, Phi_q^T; Phi_q, 0] solved by a saddle-point
/// solver policy (linear_solver/saddle_point.hpp). A step that does not converge is rejected (the state is
/// left as it was); advance() retries it with halved steps down to a minimum and otherwise throws
/// step_failure naming the time, the step, the residual and the iterations.
///
/// The stepper knows only the DAE problem interface of integrator/dae_problem.hpp (cable_problem meets it;
/// a type that does not stops the compiler with a message naming the missing member).
///
///     aancf::hht_index3<aancf::eigen_schur_solver> stepper({-0.1});
///     aancf::dynamic_state<double> state{0, q0, v0};
///     stepper.initialize(problem, state);              // consistent q_dd, lambda (index-1 system)
///     while (state.t < 3) stepper.advance(problem, state, 2.5e-4);
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/integrator/acceleration_predictor.hpp"
#include "aancf/integrator/dae_problem.hpp"
#include "aancf/integrator/hht_options.hpp"
#include "aancf/integrator/newton_convergence.hpp"
#include "aancf/linear_solver/saddle_point.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// The stepper (see the file comment). LinearSolver: a saddle-point solver policy of
/// linear_solver/saddle_point.hpp; Predictor: the Newton start, an acceleration predictor of
/// integrator/acceleration_predictor.hpp; Convergence: when Newton stops, a convergence test of
/// integrator/newton_convergence.hpp. The defaults are the library's choices, documented there.
template <class LinearSolver = eigen_schur_solver, class Predictor = best_guess_predictor,
          class Convergence = newton_convergence>
class hht_index3 {
    static_assert((check_acceleration_predictor<Predictor>(), check_newton_convergence<Convergence>(), true));

public:
    using sparse_matrix = Eigen::SparseMatrix<double>;
    using vector = Eigen::VectorXd;

    explicit hht_index3(hht_options options = {})
        : options_(validated(options)),
          gamma_((1 - 2 * options_.alpha) / 2),
          beta_((1 - options_.alpha) * (1 - options_.alpha) / 4),
          predictor_(options_, beta_),
          convergence_(options_),
          increment_abs_(options_.increment_abs),
          residual_abs_(options_.residual_abs) {}

    const hht_options& options() const { return options_; }
    /// The Newton tolerances of the next attempts, the increment's and the scaled residual's (both metres of the
    /// cable's position): hht_options::increment_abs and residual_abs, or `floor` [m] where that is larger. The
    /// error-controlled step sets it to a fraction of the error it allows a step (step_control.hpp:
    /// step_control_options::newton_fraction), so that Newton does not iterate far below the step's own error. (With
    /// the increment's raised alone, an iterate whose corrections were within it but whose residual was not could
    /// only pass the contraction test: a kept matrix contracting at 0.9 went on for all 12 iterations, since a
    /// correction within the tolerance does not ask for a fresh matrix.)
    void set_increment_floor(double floor) {
        require_non_negative(floor, "hht_index3::set_increment_floor", "floor", "m");
        const double increment = std::max(increment_abs_, floor), residual = std::max(residual_abs_, floor);
        if (increment == options_.increment_abs && residual == options_.residual_abs) return;
        options_.increment_abs = increment;
        options_.residual_abs = residual;
        convergence_ = Convergence(options_);
    }
    const hht_counters& counters() const { return counters_; }
    /// The linear solver (e.g. to read a Schur solver's fallbacks()).
    const LinearSolver& linear_solver() const { return solver_; }
    /// The Kelvin-Voigt power -q_dot^T Q_d [W] of the last accepted step, from its last force evaluation (the
    /// converged iterate before its final correction, which is below the increment tolerance): what
    /// simulation integrates for the dissipated energy without an extra pass over the elements. Where that
    /// correction changed the velocities by more than 1e-6 of their largest, the power is evaluated at the
    /// converged state (a problem with damping_power(q, q_dot)).
    double damping_power() const { return damping_power_; }
    /// The HHT history and predictor data (hht_history).
    const hht_history& history() const { return history_; }

    /// The stepper's checkpoint, in the state protocol of aancf/adaptivity/policy_state.hpp: save_state() writes
    /// everything that decides its later steps (hht_stepper_state, in the order of docs/CHECKPOINT.md);
    /// load_state() reads it back and keeps it; restart_from_checkpoint(problem, state) then binds the stepper
    /// to the restored problem and state with it. Restoring needs the problem (its patterns and symbolic
    /// analysis, the kept factorisation refactorised), so it is that separate step after load_state():
    ///
    ///     stepper.save_state(out);                               // at the checkpoint
    ///     stepper.load_state(in);                                // at the restart: reads and keeps
    ///     stepper.restart_from_checkpoint(problem, sim.state()); // then bit for bit as if it had not stopped
    void save_state(state_writer& out) const { checkpoint_state().save_state(out); }
    /// Reads what save_state() wrote (throws state_stream_error) and keeps it for restart_from_checkpoint().
    void load_state(state_reader& in) {
        hht_stepper_state loaded;
        loaded.load_state(in);
        loaded_ = std::move(loaded);
        have_loaded_ = true;
    }

    /// Binds the stepper to `problem` with `state` (whose q_dd and lambda are kept, not recomputed) and the
    /// stepper state load_state() read: the patterns and symbolic analysis of the problem's topology, and the
    /// kept factorisation refactorised from its saved values. Throws std::logic_error if nothing was loaded,
    /// std::invalid_argument if a size does not fit the problem, step_failure if the saved matrix does not
    /// factorise.
    template <class Problem>
    void restart_from_checkpoint(const Problem& problem, const dynamic_state<double>& state) {
        if (!have_loaded_)
            throw std::logic_error("hht_index3::restart_from_checkpoint: no state was loaded (load_state)");
        restore(problem, state, loaded_);
        start_pending_ = false;
        loaded_ = hht_stepper_state();
        have_loaded_ = false;
    }
    double gamma() const { return gamma_; }
    double beta() const { return beta_; }

private:
    hht_stepper_state checkpoint_state() const {
        hht_stepper_state s;
        s.history = history_;
        s.counters = counters_;
        s.damping_power = damping_power_;
        s.factorization_valid = factorization_valid_;
        s.factorized_step = factorized_step_;
        if (factorization_valid_) {
            s.factorized_matrix = Eigen::Map<const vector>(iteration_matrix_.valuePtr(), iteration_matrix_.nonZeros());
            s.factorized_constraints = factorized_constraints_;
            s.residual_scale = residual_scale_;
            s.factorized_q = factorized_q_;
            s.factorized_at_step = factorized_at_step_;
        }
        return s;
    }

    template <class Problem>
    void restore(const Problem& problem, const dynamic_state<double>& state, const hht_stepper_state& saved) {
        static_assert((check_dae_problem<Problem>(), true));
        const Eigen::Index n = problem.dofs();
        const auto m = static_cast<Eigen::Index>(problem.constraint_count());
        check_vector(state.q, n, "q");
        check_vector(state.q_dot, n, "q_dot");
        check_vector(state.q_ddot, n, "q_ddot");
        check_vector(state.lambda, m, "lambda");
        const hht_history& h = saved.history;
        check_vector(h.force_history, n, "force_history");
        if (h.previous_q_ddot.size() != 0) check_vector(h.previous_q_ddot, n, "previous_q_ddot");
        if (h.older_q_ddot.size() != 0) check_vector(h.older_q_ddot, n, "older_q_ddot");
        if (h.previous_lambda.size() != 0) check_vector(h.previous_lambda, m, "previous_lambda");
        if (h.predictor.size() != static_cast<std::size_t>(n))
            throw std::invalid_argument("hht_index3::restore: the predictor has " + std::to_string(h.predictor.size()) +
                                        " entries, expected " + std::to_string(n));
        require_parameter(std::isfinite(h.previous_step) && h.previous_step >= 0, "hht_index3::restore",
                          "previous_step", "non-negative and finite", h.previous_step, "s");
        require_parameter(std::isfinite(h.older_step) && h.older_step >= 0, "hht_index3::restore", "older_step",
                          "non-negative and finite", h.older_step, "s");
        for (double w : h.fitted_weights)
            require_parameter(std::isfinite(w), "hht_index3::restore", "fitted_weights", "finite", w);
        require_parameter(
            h.kept_matrix_failures >= 0 && h.kept_matrix_failures <= hht_history::max_kept_matrix_failures,
            "hht_index3::restore", "kept_matrix_failures", "in [0, max_kept_matrix_failures]", h.kept_matrix_failures);
        require_parameter(
            h.fresh_start_steps >= 0 && h.fresh_start_steps < (1 << hht_history::max_kept_matrix_failures),
            "hht_index3::restore", "fresh_start_steps", "in [0, 2^max_kept_matrix_failures)", h.fresh_start_steps);
        require_parameter(std::isfinite(saved.damping_power), "hht_index3::restore", "damping_power", "finite",
                          saved.damping_power, "W");
        iteration_matrix_ = problem.iteration_matrix_pattern(LinearSolver::symmetric);
        constraint_jacobian_ = problem.constraint_jacobian_pattern();
        solver_.analyzePattern(iteration_matrix_, constraint_jacobian_);
        set_position_scales(problem);
        topology_version_ = problem.topology_version();
        problem_ = static_cast<const void*>(&problem);
        history_ = h;
        damping_power_ = saved.damping_power;
        factorization_valid_ = false;
        factorized_step_ = saved.factorized_step;
        if (saved.factorization_valid) {
            require_positive(saved.factorized_step, "hht_index3::restore", "factorized_step", "s");
            check_vector(saved.factorized_matrix, iteration_matrix_.nonZeros(), "factorized_matrix");
            check_vector(saved.factorized_constraints, constraint_jacobian_.nonZeros(), "factorized_constraints");
            check_vector(saved.residual_scale, n, "residual_scale");
            check_vector(saved.factorized_q, n, "factorized_q");
            Eigen::Map<vector>(iteration_matrix_.valuePtr(), iteration_matrix_.nonZeros()) = saved.factorized_matrix;
            Eigen::Map<vector>(constraint_jacobian_.valuePtr(), constraint_jacobian_.nonZeros()) =
                saved.factorized_constraints;
            solver_.factorize(iteration_matrix_, constraint_jacobian_);
            if (solver_.info() != Eigen::Success)
                throw step_failure("hht_index3::restore: the saved iteration matrix does not factorise");
            factorized_constraints_ = saved.factorized_constraints;
            residual_scale_ = saved.residual_scale;
            factorized_q_ = saved.factorized_q;
            factorized_at_step_ = saved.factorized_at_step;
            factorization_valid_ = true;
        }
        counters_ = saved.counters;
    }

public:
    /// Builds the patterns and symbolic analysis for the problem's topology, and makes the state
    /// consistent: q_dd and lambda from [M Phi_q^T; Phi_q 0][q_dd; lambda] = [Q; gamma] (THEORY.md
    /// section 3). Call it at the start. A problem that offers check_model(t, q) (cable_problem does) is
    /// validated first: contradictory or redundant supports, a start that violates them, bad constraint
    /// shapes. Throws std::invalid_argument for those and for a state of the wrong size or with NaN/inf,
    /// step_failure if the index-1 system is singular.
    template <class Problem>
    void initialize(const Problem& problem, dynamic_state<double>& state) {
        static_assert((check_dae_problem<Problem>(), true));
        if constexpr (detail::has_check_model<Problem>::value) {
            check_vector(state.q, problem.dofs(), "q");
            problem.check_model(state.t, state.q);
        }
        start(problem, state, false);
        start_pending_ = true;
    }

    /// The restart after a mesh change (the old HHT history has no meaning on the new mesh; THEORY.md
    /// sections 3-4): patterns and symbolic analysis are rebuilt, lambda is the index-1 multiplier of the
    /// new mesh, and q_dd depends on options().restart:
    ///  - restart_accelerations::transferred (default): the transferred q_dd, made consistent with the
    ///    acceleration-level constraints by the M-orthogonal projection
    ///    [M Phi_q^T; Phi_q 0][q_dd; mu] = [M q_dd,transferred; gamma];
    ///  - restart_accelerations::index1: q_dd from the index-1 system, as initialize().
    /// Why the default: a divide leaves the field exact, but on the new mesh the stiff, heavily damped axial
    /// and slope modes at the new node are slightly out of balance, and with their tiny masses the index-1
    /// accelerations there reach 1e3-1e7 m/s^2; HHT's displacement update uses q_dd,n explicitly, so the
    /// first step then starts centimetres off and Newton fails (the step is rejected and halved). The
    /// transferred accelerations carry the motion on, and the first step relaxes those modes.
    template <class Problem>
    void restart(const Problem& problem, dynamic_state<double>& state) {
        static_assert((check_dae_problem<Problem>(), true));
        start(problem, state, options_.restart == restart_accelerations::transferred);
    }

    /// One HHT step of size h from state (which must have been initialised on this topology). On
    /// convergence the state moves to t + h; otherwise it is left unchanged and the result says why.
    /// Newton's method from the Predictor's start: the residual at each iterate (with the iteration matrix
    /// where one is made there), the Convergence test's verdict on it and on each correction.
    template <class Problem>
    step_result try_step(const Problem& problem, dynamic_state<double>& state, double h) {
        return try_step(problem, state, h, [](const step_result&) { return true; });
    }

    /// try_step() that asks accept(result) after Newton converged, with the attempt still pending (local_error()
    /// measures it): if accept returns false, the attempt is rejected as a failed one is (the state is left as it
    /// was, result.converged is false and result.reason says so). The error-controlled step (step_control.hpp).
    template <class Problem, class Accept>
    step_result try_step(const Problem& problem, dynamic_state<double>& state, double h, Accept&& accept) {
        static_assert((check_dae_problem<Problem>(), true));
        check_binding(problem);
        require_positive(h, "hht_index3::try_step", "h", "s");
        const step_coefficients c = begin_step(state, h);
        if constexpr (detail::has_step_condition<Problem>::value) problem.begin_step_condition(state.t, h);
        step_result result;
        const std::size_t factorizations_before = counters_.factorizations;
        using_kept_matrix_ = factorization_valid_ && !convergence_.refresh_each_iteration();
        kept_matrix_failed_ = false;
        const bool began_with_kept_matrix = using_kept_matrix_;
        // Newton, and again from its converged iterate while the problem's step condition adjusts its parameter
        for (int round = 1;; ++round) {
            iterate_newton(problem, state, c, h, result);
            if constexpr (detail::has_step_condition<Problem>::value) {
                if (!result.converged) break;
                const step_condition_verdict condition = problem.step_condition(c.t_next, h, q_, q_dot_, lambda_);
                if (condition == step_condition_verdict::met) break;
                result.converged = false;
                if (condition == step_condition_verdict::failed || round == max_condition_rounds) {
                    result.reason =
                        "the problem's step condition (e.g. a constant-tension winch's tension) was not met "
                        "in " +
                        std::to_string(round) + " Newton solves";
                    break;
                }
            } else {
                break;
            }
        }
        result.factorizations = static_cast<int>(counters_.factorizations - factorizations_before);
        if (began_with_kept_matrix) learn_from_kept_matrix(kept_matrix_failed_);
        if (!result.converged) {
            factorization_valid_ = false;
            return result;
        }
        if (!accept(static_cast<const step_result&>(result))) {
            result.converged = false;
            result.reason = "the step controller rejected it";
            return result;
        }
        accept_step(state, h, c);
        return result;
    }

    /// The most Newton solves of one attempt under a problem's step condition (dae_problem.hpp).
    static constexpr int max_condition_rounds = 12;

    /// The local error of the attempt of size h from `state` that Newton has just converged (call it from try_step's
    /// accept): Zienkiewicz and Xie's estimate (THEORY.md section 3.7, step_control.hpp),
    /// max_i c h^2 |q_dd,n+1 - q_dd,n|_i w_i / (tol + rtol |w_i q_i,n+1|), c = |beta - 1/6| + |gamma - 1/2|, w the
    /// problem's coordinate_position_scales() (1 where it has none); the multipliers are left out, and so are the
    /// coordinates a constraint prescribes alone (a support's row with one entry): their position is the
    /// constraint's, exact, and their q_dd, set by it through 1/(beta h^2), carries the velocity's error divided by
    /// h, which no step shortens (index-3 codes treat their algebraic variables so). Dimensionless: 1 is an error of
    /// the tolerance.
    double local_error(const dynamic_state<double>& state, double h, double tol, double rtol) const {
        const double c = (std::abs(beta_ - 1.0 / 6) + std::abs(gamma_ - 0.5)) * h * h;
        const Eigen::Index n = q_ddot_.size();
        const double* w = error_scales_.size() == n ? error_scales_.data() : nullptr;
        const bool masked = prescribed_.size() == static_cast<std::size_t>(n);
        double largest = 0, poison = 0;
        for (Eigen::Index i = 0; i < n; ++i) {
            if (masked && prescribed_[static_cast<std::size_t>(i)]) continue;
            const double wi = w ? w[i] : 1.0;
            const double e = c * std::abs(q_ddot_(i) - state.q_ddot(i)) * wi / (tol + rtol * std::abs(wi * q_(i)));
            poison += e * 0.0;
            largest = std::max(largest, e);
        }
        return largest + poison;
    }

    /// Advances by h, retrying a rejected step as two halves (recursively, at most max_halvings deep).
    /// Throws step_failure naming time, step size, residual and iterations if even that fails.
    /// The first step after initialize() is the ramp of hht_options::start_ramp.
    template <class Problem>
    void advance(const Problem& problem, dynamic_state<double>& state, double h) {
        if (start_pending_ && options_.start_ramp > 0) {
            start_pending_ = false;
            const double t_end = state.t + h;
            advance_impl(problem, state, std::ldexp(h, -options_.start_ramp), 0);
            for (int k = options_.start_ramp; k >= 2; --k) advance_impl(problem, state, std::ldexp(h, -k), 0);
            advance_impl(problem, state, t_end - state.t, 0);  // h/2, landing on t + h
            return;
        }
        start_pending_ = false;
        advance_impl(problem, state, h, 0);
    }

private:
    template <class Problem>
    void check_binding(const Problem& problem) const {
        if (static_cast<const void*>(&problem) != problem_)
            throw std::logic_error(
                "hht_index3::try_step: the stepper was initialised on another problem (its history, "
                "patterns and factorisation belong to that one); call initialize() with this one");
        if (problem.topology_version() != topology_version_)
            throw std::logic_error(
                "hht_index3::try_step: the problem's topology changed; call initialize() or restart() first");
    }

    /// The coefficients of a step: alpha, t_n+1 [s] and those of M, D and K in the iteration matrix.
    struct step_coefficients {
        double alpha, t_next, mass, damping, stiffness;
    };
    /// The start of a step of size h: a kept factorisation that no longer fits h is dropped, and the first
    /// iterate is the Predictor's q_dd,n+1 and lambda_n+1 with the HHT update of q and q_dot.
    step_coefficients begin_step(const dynamic_state<double>& state, double h) {
        const double alpha = options_.alpha, t_next = state.t + h;
        const double c_mass = 1 / (1 + alpha), c_damping = gamma_ * h, c_stiffness = beta_ * h * h;
        // the iteration matrix depends on h; a kept factorisation stays good for a step within 1 % of the
        // one it was made for (equal steps that land on output times differ in their last bits)
        if (factorization_valid_ && std::abs(h - factorized_step_) > 0.01 * factorized_step_)
            factorization_valid_ = false;
        // a kept matrix serves at most max_kept_steps steps (hht_options: its rate grows with its age)
        if (factorization_valid_ && options_.max_kept_steps > 0 &&
            counters_.steps - factorized_at_step_ >= static_cast<std::size_t>(options_.max_kept_steps))
            factorization_valid_ = false;
        if (history_.fresh_start_steps > 0) {  // backing off from kept matrices (learn_from_kept_matrix)
            --history_.fresh_start_steps;
            factorization_valid_ = false;
        }

        predictor_.predict(history_, state, h, q_ddot_, lambda_);
        base_q_ = state.q + h * state.q_dot + (h * h / 2 * (1 - 2 * beta_)) * state.q_ddot;
        base_q_dot_ = state.q_dot + (h * (1 - gamma_)) * state.q_ddot;
        convergence_.begin_step();
        q_ = base_q_ + c_stiffness * q_ddot_;
        q_dot_ = base_q_dot_ + c_damping * q_ddot_;
        return {alpha, t_next, c_mass, c_damping, c_stiffness};
    }

    /// Newton's iteration from the current iterate to convergence or failure (result.converged, result.reason);
    /// adds its iterations to result's.
    template <class Problem>
    void iterate_newton(const Problem& problem, const dynamic_state<double>& state, const step_coefficients& c,
                        double h, step_result& result) {
        result.reason.clear();
        double q_scale = q_.lpNorm<Eigen::Infinity>();  // of the current iterate (the corrections update it)
        for (int iteration = 0;; ++iteration) {
            const bool need_matrix = !factorization_valid_ || convergence_.refresh_each_iteration();
            if (need_matrix) using_kept_matrix_ = false;
            evaluate(problem, c, need_matrix);
            const bool turned = !need_matrix && turns_kept_matrix(problem);
            // with a kept matrix the scaled residual's norm is taken in the same pass (turned: of T^T r_1 below)
            const residual_norms norms = evaluate_residual(c.alpha, c.mass, !need_matrix && !turned);
            result.residual = norms.residual;
            const double constraint_violation = phi_.size() ? phi_.lpNorm<Eigen::Infinity>() : 0.0;
            if (!std::isfinite(result.residual) || !std::isfinite(constraint_violation)) {
                result.reason = "the residual is not finite";
                break;
            }
            if (need_matrix && !factorize_at_iterate(problem, state, c, h)) {
                result.reason = "the iteration matrix could not be factorised";
                break;
            }
            if (turned) {
                // the kept matrix's diagonal scales the residual in the frame it was made in (a residual along the
                // direction that was stiff then and is soft now would otherwise pass for a small position change)
                turn_residual(problem);
                result.scaled_residual = transported_residual_.cwiseProduct(residual_scale_).lpNorm<Eigen::Infinity>();
            } else {
                result.scaled_residual = norms.has_scaled && !need_matrix
                                             ? norms.scaled_residual
                                             : residual_.cwiseProduct(residual_scale_).lpNorm<Eigen::Infinity>();
            }
            if (convergence_.accepts_residual(iteration, result.scaled_residual, q_scale, constraint_violation)) {
                result.converged = true;
                break;
            }
            if (convergence_.exhausted(iteration)) {
                result.reason = convergence_.reason(newton_verdict::exhausted);
                break;
            }
            double next_q_scale = 0;  // ||q||_inf of the corrected iterate (the tests use the current one's)
            result.increment = c.stiffness * newton_correction(problem, c, turned, next_q_scale);
            ++result.iterations;
            const newton_verdict verdict =
                convergence_.judge(iteration, result.increment, q_scale, need_matrix, history_.newton_contraction);
            if (verdict == newton_verdict::converged) {  // (q_, q_dot_ corrected)
                mass_times(problem, q_, q_ddot_, mass_acceleration_);
                // the damping power of the last evaluation is the corrected iterate's unless the correction moved
                // the velocities: a stiff, heavily damped mode (short elements, the start) turns a correction
                // within the position tolerance into a large change of its power (THEORY.md section 3.2)
                if constexpr (detail::has_damping_power<Problem>::value)
                    if (velocity_correction_ > 1e-6) evaluated_damping_power_ = problem.damping_power(q_, q_dot_);
                result.converged = true;
                break;
            }
            if (verdict != newton_verdict::iterate && verdict != newton_verdict::refresh &&
                verdict != newton_verdict::retract) {
                result.reason = convergence_.reason(verdict);
                break;
            }
            if (verdict != newton_verdict::iterate) {
                if (using_kept_matrix_) kept_matrix_failed_ = true;
                factorization_valid_ = false;
            }
            if (verdict == newton_verdict::retract) next_q_scale = undo_correction(c.stiffness, c.damping);
            q_scale = next_q_scale;
        }
    }

    /// Modified Newton's back-off from matrices kept across steps (THEORY.md section 3.2): after a step whose matrix,
    /// kept from an earlier step, had to be refreshed at its first use (`failed`), the f-th such step in a row, the
    /// next 2^(f-1) - 1 steps (f <= 5: at most 15) start with a fresh matrix; a kept matrix that serves its step
    /// ends the run of failures. Where the iteration matrix changes faster than a step (the falling cable's long
    /// controlled steps: a matrix one step old diverged, two kept corrections wasted per step) this stops paying
    /// for the failed attempts; where kept matrices mostly serve, a single failure changes nothing.
    void learn_from_kept_matrix(bool failed) {
        auto& h = history_;
        if (!failed) {
            h.kept_matrix_failures = 0;
            return;
        }
        h.kept_matrix_failures = std::min(h.kept_matrix_failures + 1, hht_history::max_kept_matrix_failures);
        h.fresh_start_steps = (1 << (h.kept_matrix_failures - 1)) - 1;
    }

    /// Q, Phi, Phi_q and M q_dd at the iterate, and the iteration matrix there if `with_matrix`.
    template <class Problem>
    void evaluate(const Problem& problem, const step_coefficients& c, bool with_matrix) {
        if (with_matrix) {
            problem.forces_and_iteration_matrix(c.t_next, q_, q_dot_, c.mass, c.damping, c.stiffness,
                                                LinearSolver::symmetric, forces_, iteration_matrix_,
                                                &evaluated_damping_power_);
            ++counters_.jacobian_evaluations;
        } else {
            problem.forces(c.t_next, q_, q_dot_, forces_, &evaluated_damping_power_);
        }
        ++counters_.force_evaluations;
        problem.constraints(c.t_next, q_, phi_, constraint_jacobian_);
        mass_times(problem, q_, q_ddot_, mass_acceleration_);
    }

    /// out = M v, or M(q) v for a problem whose mass depends on the configuration (dae_problem.hpp).
    template <class Problem>
    static void mass_times(const Problem& problem, const vector& q, const vector& v, vector& out) {
        if constexpr (detail::has_configuration_mass_times<Problem>::value)
            problem.mass_times(q, v, out);
        else
            problem.mass_times(v, out);
    }

    /// Factorises the iteration matrix made at the iterate (or, if that one is not positive definite, the
    /// one at the step's start state) and keeps it; false if neither factorises.
    template <class Problem>
    bool factorize_at_iterate(const Problem& problem, const dynamic_state<double>& state, const step_coefficients& c,
                              double h) {
        solver_.factorize(iteration_matrix_, constraint_jacobian_);
        ++counters_.factorizations;
        const vector* made_at = &q_;
        if (solver_.info() != Eigen::Success) {
            made_at = &state.q;
            // The matrix at this iterate is not positive definite (far from the solution, e.g. the
            // first step after a start, whose predictor carries the index-1 accelerations of the
            // clamp's boundary layer): use the one at the step's start state, which is.
            problem.forces_and_iteration_matrix(state.t, state.q, state.q_dot, c.mass, c.damping, c.stiffness,
                                                LinearSolver::symmetric, forces_, iteration_matrix_);
            ++counters_.jacobian_evaluations;
            solver_.factorize(iteration_matrix_, constraint_jacobian_);
            ++counters_.factorizations;
        }
        if (solver_.info() != Eigen::Success) {
            factorization_valid_ = false;
            return false;
        }
        factorization_valid_ = true;
        factorized_step_ = h;
        factorized_q_ = *made_at;
        factorized_at_step_ = counters_.steps;
        // the constraint Jacobian the factors were made with (a checkpoint saves it, hht_stepper_state)
        factorized_constraints_ =
            Eigen::Map<const vector>(constraint_jacobian_.valuePtr(), constraint_jacobian_.nonZeros());
        // position change per unit residual, DOF by DOF: beta h^2 / A_ii, times the norm's weight
        residual_scale_ = c.stiffness * iteration_matrix_.diagonal().cwiseAbs().cwiseMax(1e-300).cwiseInverse();
        if (position_scales_.size()) residual_scale_.array() *= position_scales_.array();
        return true;
    }

    /// Whether this iterate's correction uses the matrix kept from an earlier step turned with the problem's nodes
    /// (hht_options::rotate_kept_matrix, where the problem offers node_rotations).
    template <class Problem>
    bool turns_kept_matrix(const Problem&) const {
        if constexpr (detail::has_node_rotation<Problem>::value)
            return using_kept_matrix_ && options_.rotate_kept_matrix && factorized_q_.size() == q_.size();
        else
            return false;
    }
    /// transported_residual_ = T^T r_1, T the turn of the problem from the kept matrix's configuration to the iterate
    /// (node_rotations_, which newton_correction() turns the correction with).
    template <class Problem>
    void turn_residual(const Problem& problem) {
        transported_residual_ = residual_;
        if constexpr (detail::has_node_rotation<Problem>::value) {
            problem.node_rotations(factorized_q_, q_, node_rotations_);
            problem.rotate_as_nodes(node_rotations_, transported_residual_, true);
        }
    }

    /// Solves for the Newton correction and applies it (lambda, then q_dd, q and q_dot by correct_iterate());
    /// returns the correction's norm and sets q_scale to ||q||_inf of the corrected iterate.
    /// With `turned` (turns_kept_matrix()), the kept matrix S is used as T^-T S T^-1 (THEORY.md section 3.2): the
    /// correction T S^-1 T^T r_1, from transported_residual_ = T^T r_1 (turn_residual()).
    template <class Problem>
    double newton_correction(const Problem& problem, const step_coefficients& c, bool turned, double& q_scale) {
        constraint_residual_ = phi_ / c.stiffness;
        solver_.solve(constraint_jacobian_, turned ? transported_residual_ : residual_, constraint_residual_,
                      delta_q_ddot_, delta_lambda_);
        if constexpr (detail::has_node_rotation<Problem>::value)
            if (turned) problem.rotate_as_nodes(node_rotations_, delta_q_ddot_, false);
        lambda_ -= delta_lambda_;
        ++counters_.newton_iterations;
        return correct_iterate(c.stiffness, c.damping, q_scale);
    }

    /// After convergence: the Predictor learns from the step, the history moves on and the state to t_n+1.
    void accept_step(dynamic_state<double>& state, double h, const step_coefficients& c) {
        damping_power_ = evaluated_damping_power_;
        predictor_.learn(history_, state, h, q_ddot_);
        history_.older_q_ddot.swap(history_.previous_q_ddot);  // q_dd,n-1 becomes q_dd,n-2 (no copy)
        history_.older_step = history_.previous_step;
        history_.previous_q_ddot = state.q_ddot;
        history_.previous_lambda = state.lambda;
        history_.previous_step = h;
        state.t = c.t_next;
        state.q = q_;
        state.q_dot = q_dot_;
        state.q_ddot = q_ddot_;
        state.lambda = lambda_;
        // (Phi_q^T lambda - Q)_{n+1} from the converged equation r_1 = 0 (exact to the residual tolerance,
        // and needs no force evaluation at the final iterate)
        history_.force_history = (c.alpha * c.mass) * history_.force_history - c.mass * mass_acceleration_;
        ++counters_.steps;
        start_pending_ = false;
    }

    /// options if they are in range; throws std::invalid_argument naming the first that is not.
    static const hht_options& validated(const hht_options& options) {
        require_parameter(std::isfinite(options.alpha) && options.alpha >= -1.0 / 3 && options.alpha <= 0, "hht_index3",
                          "alpha", "in [-1/3, 0]", options.alpha);
        require_parameter(options.max_iterations >= 1, "hht_index3", "max_iterations", ">= 1", options.max_iterations);
        require_parameter(options.max_kept_steps >= 0, "hht_index3", "max_kept_steps", ">= 0 (0: no limit)",
                          options.max_kept_steps);
        require_non_negative(options.increment_abs, "hht_index3", "increment_abs", "m");
        require_non_negative(options.increment_rel, "hht_index3", "increment_rel");
        require_non_negative(options.residual_abs, "hht_index3", "residual_abs", "m");
        require_non_negative(options.residual_rel, "hht_index3", "residual_rel");
        require_positive(options.constraint_tolerance, "hht_index3", "constraint_tolerance");
        require_parameter(options.divergence_growth > 1, "hht_index3", "divergence_growth", "> 1",
                          options.divergence_growth);
        require_parameter(options.max_halvings >= 0, "hht_index3", "max_halvings", ">= 0", options.max_halvings);
        require_parameter(options.start_ramp >= 0 && options.start_ramp <= 60, "hht_index3", "start_ramp", "in [0, 60]",
                          options.start_ramp);
        return options;
    }

    /// The norms of r_1 that evaluate_residual() takes in its pass (scaled_residual only if asked for).
    struct residual_norms {
        double residual = 0, scaled_residual = 0;
        bool has_scaled = false;
    };
    /// residual_ := r_1 = M q_dd/(1+alpha) + Phi_q^T lambda - Q - alpha/(1+alpha) (Phi_q^T lambda - Q)_n, with
    /// mass_acceleration_ = M q_dd and forces_ = Q of the iterate, in one pass that also takes its norm and,
    /// with `scaled`, ||residual_scale_ . r_1||_inf (a norm is not finite if an entry is not). Phi_q^T lambda
    /// is summed column by column of Phi_q where it has entries, as the sparse product would, so r_1 is the
    /// very sum the whole-vector expression gave.
    residual_norms evaluate_residual(double alpha, double c_mass, bool scaled) {
        const Eigen::Index n = forces_.size();
        residual_.resize(n);
        scaled = scaled && residual_scale_.size() == n;
        const double c_history = alpha * c_mass;
        const double *mass = mass_acceleration_.data(), *force = forces_.data(),
                     *history = history_.force_history.data(), *scale = residual_scale_.data();
        double* const out = residual_.data();
        double largest = 0, largest_scaled = 0, poison = 0;  // poison: 0 unless an entry is NaN or infinite
        for (Eigen::Index i = 0; i < n; ++i) {
            double constraint_force = 0;
            for (sparse_matrix::InnerIterator it(constraint_jacobian_, i); it; ++it)
                constraint_force += it.value() * lambda_(it.row());
            const double r = c_mass * mass[i] + constraint_force - force[i] - c_history * history[i];
            out[i] = r;
            poison += r * 0.0;
            largest = std::max(largest, std::abs(r));
            if (scaled) largest_scaled = std::max(largest_scaled, std::abs(r * scale[i]));
        }
        return {largest + poison, largest_scaled + poison, scaled};
    }
    /// Takes back the last correction (newton_verdict::retract): the iterate it started from, to round-off.
    /// Returns its ||q||_inf.
    double undo_correction(double c_stiffness, double c_damping) {
        q_ddot_ += delta_q_ddot_;
        lambda_ += delta_lambda_;
        q_ = base_q_ + c_stiffness * q_ddot_;
        q_dot_ = base_q_dot_ + c_damping * q_ddot_;
        return q_.lpNorm<Eigen::Infinity>();
    }

    /// q_dd -= the Newton correction, and q, q_dot of the corrected iterate (the HHT update), in one pass.
    /// Returns the correction's norm in hht_options::correction (not finite if an entry is not) and sets
    /// q_scale to ||q||_inf of the corrected iterate.
    double correct_iterate(double c_stiffness, double c_damping, double& q_scale) {
        const Eigen::Index n = q_ddot_.size();
        const double *delta = delta_q_ddot_.data(), *base = base_q_.data(), *base_dot = base_q_dot_.data(),
                     *weight = position_scales_.size() ? position_scales_.data() : nullptr;
        double *q_ddot = q_ddot_.data(), *q = q_.data(), *q_dot = q_dot_.data();
        double largest = 0, largest_q = 0, poison = 0, largest_dv = 0, largest_v = 0;
        for (Eigen::Index i = 0; i < n; ++i) {
            const double d = delta[i], a = q_ddot[i] - d;
            q_ddot[i] = a;
            q[i] = base[i] + c_stiffness * a;
            q_dot[i] = base_dot[i] + c_damping * a;
            largest_q = std::max(largest_q, std::abs(q[i]));
            largest_dv = std::max(largest_dv, std::abs(d));
            largest_v = std::max(largest_v, std::abs(q_dot[i]));
            const double c = weight ? d * weight[i] : d;
            poison += c * 0.0;
            largest = std::max(largest, std::abs(c));
        }
        q_scale = largest_q;
        velocity_correction_ = c_damping * largest_dv / std::max(largest_v, 1e-300);
        return largest + poison;
    }

    /// The weights of the correction norm (hht_options::correction) for the problem's current topology.
    /// prescribed_: the coordinates that a constraint row with a single entry fixes (of the constraint Jacobian's
    /// pattern, which a topology keeps).
    void find_prescribed_coordinates() {
        std::vector<int> entries(static_cast<std::size_t>(constraint_jacobian_.rows()), 0);
        for (Eigen::Index i = 0; i < constraint_jacobian_.outerSize(); ++i)
            for (sparse_matrix::InnerIterator it(constraint_jacobian_, i); it; ++it)
                ++entries[static_cast<std::size_t>(it.row())];
        prescribed_.assign(static_cast<std::size_t>(constraint_jacobian_.cols()), false);
        for (Eigen::Index i = 0; i < constraint_jacobian_.outerSize(); ++i)
            for (sparse_matrix::InnerIterator it(constraint_jacobian_, i); it; ++it)
                if (entries[static_cast<std::size_t>(it.row())] == 1) prescribed_[static_cast<std::size_t>(i)] = true;
    }

    template <class Problem>
    void set_position_scales(const Problem& problem) {
        find_prescribed_coordinates();
        position_scales_.resize(0);
        error_scales_.resize(0);
        if constexpr (detail::has_position_scales<Problem>::value) {
            error_scales_ = problem.coordinate_position_scales();
            check_vector(error_scales_, problem.dofs(), "coordinate_position_scales()");
            if (options_.correction == correction_norm::position) position_scales_ = error_scales_;
        }
    }

    template <class Problem>
    void start(const Problem& problem, dynamic_state<double>& state, bool keep_accelerations) {
        const Eigen::Index n = problem.dofs();
        check_vector(state.q, n, "q");
        check_vector(state.q_dot, n, "q_dot");
        if (keep_accelerations) check_vector(state.q_ddot, n, "q_ddot");
        require_parameter(std::isfinite(state.t), "hht_index3", "t", "finite", state.t, "s");
        iteration_matrix_ =
            problem.iteration_matrix_pattern(LinearSolver::symmetric);  // upper triangle for symmetric solvers
        constraint_jacobian_ = problem.constraint_jacobian_pattern();
        solver_.analyzePattern(iteration_matrix_, constraint_jacobian_);
        ++counters_.symbolic_analyses;
        set_position_scales(problem);
        topology_version_ = problem.topology_version();
        problem_ = static_cast<const void*>(&problem);
        factorization_valid_ = false;
        history_.previous_step = 0;  // no extrapolation across a (re)start
        history_.previous_q_ddot.resize(0);
        history_.previous_lambda.resize(0);
        history_.older_step = 0;
        history_.older_q_ddot.resize(0);
        predictor_.restart(history_, n);
        history_.newton_contraction = 1;

        problem.forces_and_iteration_matrix(state.t, state.q, state.q_dot, 1.0, 0.0, 0.0, LinearSolver::symmetric,
                                            forces_, iteration_matrix_, &damping_power_);
        ++counters_.jacobian_evaluations;
        problem.constraints(state.t, state.q, phi_, constraint_jacobian_);
        problem.constraint_acceleration_rhs(state.t, state.q, state.q_dot, gamma_rhs_);
        solver_.factorize(iteration_matrix_, constraint_jacobian_);
        ++counters_.factorizations;
        if (solver_.info() != Eigen::Success)
            throw step_failure("hht_index3: the index-1 system [M Phi_q^T; Phi_q 0] is singular at t = " +
                               std::to_string(state.t) + " s (redundant constraints?)");
        solver_.solve(constraint_jacobian_, forces_, gamma_rhs_, delta_q_ddot_, state.lambda);
        if (keep_accelerations) {
            mass_times(problem, state.q, state.q_ddot, mass_acceleration_);
            solver_.solve(constraint_jacobian_, mass_acceleration_, gamma_rhs_, q_ddot_, delta_lambda_);
            state.q_ddot = q_ddot_;
        } else {
            state.q_ddot = delta_q_ddot_;
        }
        if (!state.q_ddot.allFinite() || !state.lambda.allFinite())
            throw step_failure("hht_index3: consistent accelerations are not finite at t = " + std::to_string(state.t) +
                               " s");
        // (Phi_q^T lambda - Q)_n such that the equation of motion holds with the state's q_dd:
        // -M q_dd (for the index-1 start, exactly Phi_q^T lambda - Q)
        mass_times(problem, state.q, state.q_ddot, mass_acceleration_);
        history_.force_history = -mass_acceleration_;
    }

    template <class Problem>
    void advance_impl(const Problem& problem, dynamic_state<double>& state, double h, int depth) {
        const step_result result = try_step(problem, state, h);
        if (result.converged) return;
        ++counters_.rejected_steps;
        if (depth >= options_.max_halvings) {
            std::ostringstream message;
            message.precision(10);
            message << "hht_index3: step rejected at t = " << state.t << " s with h = " << h << " s (" << result.reason
                    << "; residual " << result.residual << " N, last increment " << result.increment << " m, "
                    << result.iterations << " iterations) after " << depth << " halvings";
            throw step_failure(message.str());
        }
        const double t_end = state.t + h;
        advance_impl(problem, state, h / 2, depth + 1);
        advance_impl(problem, state, t_end - state.t, depth + 1);
    }

    static void check_vector(const vector& v, Eigen::Index n, const char* name) {
        if (v.size() != n)
            throw std::invalid_argument(std::string("hht_index3: state.") + name + " has size " +
                                        std::to_string(v.size()) + ", expected " + std::to_string(n));
        if (!v.allFinite())
            throw std::invalid_argument(std::string("hht_index3: state.") + name + " contains NaN or infinity");
    }

    hht_options options_;
    double gamma_, beta_;
    Predictor predictor_;
    Convergence convergence_;
    double increment_abs_;  ///< hht_options::increment_abs as given (set_increment_floor() raises the one in use)
    double residual_abs_;   ///< hht_options::residual_abs as given (likewise)
    hht_counters counters_;
    LinearSolver solver_;
    std::size_t topology_version_ = static_cast<std::size_t>(-1);
    const void* problem_ = nullptr;  ///< the problem initialize() or restart() bound the stepper to
    double evaluated_damping_power_ = 0, damping_power_ = 0;
    double velocity_correction_ = 0;  ///< ||dq_dot||_inf / ||q_dot||_inf of the last Newton correction
    vector position_scales_;          ///< the correction norm's weights (empty: the coordinates' norm)
    vector error_scales_;             ///< the local error's weights, the problem's position scales (empty: none)
    std::vector<bool> prescribed_;    ///< the coordinates a constraint fixes alone (left out of the local error)
    bool factorization_valid_ = false;
    bool using_kept_matrix_ = false;   ///< this attempt's corrections so far used a matrix kept from an earlier step
    bool kept_matrix_failed_ = false;  ///< ... and it was refreshed (learn_from_kept_matrix)
    double factorized_step_ = 0;
    hht_history history_;
    sparse_matrix iteration_matrix_, constraint_jacobian_;
    vector factorized_constraints_;       ///< constraint_jacobian_'s values at the last factorisation
    vector factorized_q_;                 ///< the configuration the kept iteration matrix was made at
    std::size_t factorized_at_step_ = 0;  ///< counters_.steps when it was made (hht_options::max_kept_steps)
    vector transported_residual_;         ///< T^T r_1 (newton_correction)
    vector node_rotations_;               ///< T at the iterate, as the problem's node_rotations() gives it
    vector forces_, phi_, gamma_rhs_, q_, q_dot_, q_ddot_, lambda_, base_q_, base_q_dot_, residual_,
        constraint_residual_, mass_acceleration_, delta_q_ddot_, delta_lambda_, residual_scale_;
    bool start_pending_ = false;  ///< initialize() ran and no step was taken since (advance()'s start ramp)
    hht_stepper_state loaded_;    ///< what load_state() read, until restart_from_checkpoint()
    bool have_loaded_ = false;
};

}  // namespace aancf
