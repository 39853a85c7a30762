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
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/integrator/dae_problem.hpp"
#include "aancf/linear_solver/saddle_point.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// When the iteration matrix is re-evaluated and refactorised.
enum class jacobian_update {
    every_iteration,  ///< full Newton
    when_slow,        ///< modified Newton: keep the factorisation across iterations and steps while the
                      ///< iteration contracts by at least `contraction_limit` per iteration
};

/// How restart() sets the accelerations after a mesh change.
enum class restart_accelerations {
    transferred,  ///< the transferred q_dd, projected onto the acceleration-level constraints
    index1,       ///< recomputed from the index-1 system on the new mesh
};

/// The norm in which Newton's corrections and residuals are measured (hht_options::correction).
enum class correction_norm {
    position,     ///< ||w . beta h^2 dq_dd||_inf, w = the problem's coordinate_position_scales() (1 where it has none):
                  ///< the largest change of the cable's position field [m]
    coordinates,  ///< ||beta h^2 dq_dd||_inf, slopes (dimensionless) and positions (m) alike
};

/// How the Newton start chooses among the acceleration guesses (acceleration_predictor) after a step.
enum class predictor_choice {
    global,          ///< one guess for every coordinate: the one with the least squared error over all of them
    per_coordinate,  ///< each coordinate the guess that was closest to its own converged q_dd
};

struct hht_options {
    double alpha = -0.1;            ///< HHT alpha in [-1/3, 0] (THEORY.md section 5: -0.1)
    int max_iterations = 12;        ///< Newton iterations per step attempt
    /// Increment test: ||beta h^2 dq_dd|| <= increment_abs + increment_rel ||q||_inf [m] in the norm `correction`
    /// (by default the largest change of the cable's position field), applied to the correction itself and to
    /// the error it leaves, estimated from the contraction rate theta measured in the step, theta / (1 - theta)
    /// ||beta h^2 dq_dd||. Why these values: the Newton error a step leaves is carried on by the later steps
    /// (through the velocity it implies, gamma / (beta h) times it) and adds up over the run, and it must stay
    /// well below the time-step error (5e-7 m at dt = 2.5e-4 s on the paper's benchmark), itself far below the
    /// mesh error (1e-3 m at 36 elements). Measured on the benchmark (36 elements, 1 s, 4000 steps), the largest
    /// position error against a run converged far below the tolerance (full Newton, 1e-15): 1.3e-8 m with these
    /// defaults (||q|| = 3 m, so 1.9e-12 m per step), 1/40 of the time-step error, with the linear start
    /// (1.5e-8 m with the quadratic one, quadratic_predictor); 6.6e-8 m with 6e-12 m per step. The relative
    /// part (1350 eps) keeps the test above the round-off of long cables' coordinates.
    double increment_abs = 1e-12;
    double increment_rel = 3e-13;
    /// Scaled residual test: ||w . beta h^2 r_1,i / A_ii||_inf <= residual_abs + residual_rel ||q||_inf [m], the
    /// residual of each equation expressed as the change of the position field that would remove it (A_ii the
    /// diagonal of the iteration matrix, w the weights of the norm `correction`). A force test in newtons would be
    /// meaningless across DOFs: along the stiff, damped axial direction of the paper's cable 1e-4 N moves the node
    /// by 1e-13 m, and the force round-off there (EA/L times the round-off of q) already exceeds a relative 1e-8.
    double residual_abs = 1e-12;
    double residual_rel = 1e-12;
    /// An iterate is also accepted when its correction has reached round-off, ||beta h^2 dq_dd|| <=
    /// 64 eps ||q|| (Newton cannot improve it further).
    /// Constraint test: ||Phi||_inf <= constraint_tolerance (in the constraints' units, m for supports).
    double constraint_tolerance = 1e-11;
    /// Modified Newton by default: on the benchmark (36 elements, 4000 steps) it needs 0.09 factorisations and
    /// 1.74 solves per step (341 and 6973), where full Newton needed 1.5 and 1.5 at 3x the time (bench/stepper_bench).
    jacobian_update update = jacobian_update::when_slow;
    /// With when_slow: refresh if ||dx_k|| > limit ||dx_{k-1}|| or after 3 iterations, unless dx_k already passes the
    /// increment test (then only the residual test is left, and the rate may be a ratio of round-off: a 2D run and
    /// the same run in space took different refreshes there).
    double contraction_limit = 0.25;
    /// The norm of Newton's correction dx_k and of the scaled residual: in the increment and residual tests, the
    /// error estimate, and the contraction rate theta = ||dx_k|| / ||dx_k-1|| (the refresh above and the
    /// divergence test). Position by default, where a slope's correction counts for the change of the position
    /// field it makes, at most (4/27) L times it; the tolerances are then what they say, metres of the cable's
    /// position. Why: in the coordinates' norm a dimensionless slope was held to a tolerance in metres, 1/((4/27) L)
    /// = 81 times tighter than a position on the benchmark's elements and 2e5 times on a 0.03 mm element; and a
    /// slope next to a short element is a soft, weakly coupled coordinate whose kept-matrix correction can
    /// overshoot and be undone in the next iteration while the positions contract, which in the coordinates'
    /// norm looked like a stall and cost a fresh matrix. Measured on the paper's benchmark (36 elements, 1 s) at
    /// these tolerances: 341 factorisations and 6973 Newton iterations, and 1.3e-8 m against a converged run
    /// (before, in the coordinates' norm at 3e-12 + 1e-12 ||q||: 862 and 7220, 2.1e-8 m); the 3 m cable on 1e5
    /// elements, the first 20 steps: 3 factorisations and 78 Newton iterations against 10 and 86 (bench/scaling).
    /// These with the linear start; with the quadratic one (quadratic_predictor) the benchmark needs 238
    /// factorisations and 6023 Newton iterations against 196 and 6409 in the coordinates' norm, which takes
    /// 1.17x the time per step.
    correction_norm correction = correction_norm::position;
    /// A step attempt is abandoned (and retried as two halves by advance()) once its Newton correction grows by
    /// more than this factor in two consecutive iterations, each with a matrix made at its iterate (a growth
    /// from a kept matrix only has the matrix refreshed).
    double divergence_growth = 2;
    int max_halvings = 12;            ///< advance(): a step may be halved this often before failing
    /// Global by default: on the 36- and 144-element benchmarks both choices need the same Newton iterations
    /// (7220 and 7229 in 4000 steps) and factorisations, but on a finely meshed cable the per-coordinate choice
    /// makes neighbouring coordinates disagree (one holds, its neighbour alternates), a jagged start that the
    /// stiff axial direction turns into huge residuals: on the 3 m cable of 1e5 elements it needs 5.7 Newton
    /// iterations and 3.2 factorisations per step with two rejected steps, the global choice 3.8 and 0.65 with
    /// none (bench/scaling, the first 20 steps after the release).
    predictor_choice predictor = predictor_choice::global;
    /// Whether the parabola through the last three steps' accelerations is among the guesses of the Newton
    /// start (acceleration_predictor::quadratic). Measured with and without it (bench/scaling, the 3 m cable,
    /// chain solver): on 36 elements over 1 s (4000 steps) 6022 Newton iterations and 236 factorisations
    /// against 6972 and 339; on 1e3 elements over 400 steps 566 against 642; on 1e4 over 100 steps 170 against
    /// 203; on 1e5 over 100 steps 249 and 16 against 252 and 15, where the clamp's stiff transient keeps the
    /// global choice on `stiff` for the first 17 steps.
    bool quadratic_predictor = true;
    /// Whether the global choice may take the `fitted` guess (acceleration_predictor::fitted): the combination
    /// of q_dd,n, q_dd,n - q_dd,n-1 and q_dd,n-1 - q_dd,n-2 whose weights fitted the last step's converged
    /// accelerations best in least squares, when its steps and the next are equal. Every other guess is such a
    /// combination, so the fit is at least as close as the best of them on the step it is learnt from, and it
    /// is taken whenever it can be formed. Where a stiff, alternating transient and smooth motion are
    /// superposed (the clamp's boundary layer after the release of a finely meshed cable), no single guess fits
    /// both and the fit does: on 1e5 elements its recurrence q_dd,n+1 = 1.28 q_dd,n + 0.35 q_dd,n-1 - 0.63
    /// q_dd,n-2 has the roots 1 (smooth motion), 0.95 and -0.67 (the stiff mode, whose ratio per step
    /// -(1 - 2 beta) / (2 beta) = -0.65 the `stiff` guess assumes). In the first two steps after a (re)start,
    /// before three accelerations are kept, the fit has one and then two terms (w_0 q_dd,n, then
    /// w_0 q_dd,n + w_1 (q_dd,n - q_dd,n-1)), which are still at least as close as hold, stiff and the line.
    /// Measured with and without it (bench/scaling, the 3 m cable, chain solver), in the first 20 steps after
    /// the release: on 1e5 elements 50 Newton iterations and 1 factorisation against 78 and 3, on 3e4 41 and 0
    /// against 46 and 2, on 1e4 40 against 43; over 100 steps on 1e5, 225 and 15 against 249 and 16; on 1e3
    /// over 400 steps 508 against 566; on 36 elements over 1 s (4000 steps) 5682 and 213 against 6022 and 236
    /// (these without the shorter fits of the first two steps, below, which make them 48 and 0 on 1e5 elements,
    /// 40 and 0 on 3e4, and 5668 and 211 on 36 elements over 1 s).
    /// The Newton error it leaves is about twice the other starts' at the same tolerance, as its start errs the
    /// same way from step to step: 2.6e-8 m against 1.4e-8 m at the end of that second on 36 elements, and
    /// 5.7e-8 against 3.9e-8 m at worst over it (increment_abs; without the shorter fits), 1/9 of the time-step
    /// error. Global choice only
    /// (hht_options::predictor).
    bool fitted_predictor = true;
    restart_accelerations restart = restart_accelerations::transferred;  ///< see hht_index3::restart()
};

/// Which guess of q_dd,n+1 the predictor takes for a coordinate (hht_history::predictor).
enum class acceleration_predictor : std::uint8_t {
    hold,         ///< q_dd,n
    extrapolate,  ///< q_dd,n + (h / h_prev) (q_dd,n - q_dd,n-1), second order on smooth motion
    stiff,        ///< -(1 - 2 beta)/(2 beta) q_dd,n: the displacement update's q_dd terms cancel
    quadratic,    ///< the parabola through q_dd,n-2, q_dd,n-1 and q_dd,n at t_n+1, third order on smooth motion
                  ///< (3 q_dd,n - 3 q_dd,n-1 + q_dd,n-2 for equal steps)
    fitted,       ///< w_0 q_dd,n + w_1 (q_dd,n - q_dd,n-1) + w_2 (q_dd,n-1 - q_dd,n-2) with the weights that fitted
                  ///< the last step best over all coordinates (hht_history::fitted_weights; equal steps only)
};

/// What the stepper carries from step to step beyond the state (t, q, q_dot, q_dd, lambda): the HHT
/// history vector and the predictor's data. A plain struct, so that it can be read and set as a whole
/// (hht_index3::history()). The kept factorisation of a modified Newton iteration is not part of it; a
/// checkpoint holds it in hht_stepper_state.
struct hht_history {
    Eigen::VectorXd force_history;    ///< (Phi_q^T lambda - Q)_n [N], the HHT alpha term
    Eigen::VectorXd previous_q_ddot;  ///< q_dd,n-1 (empty: none since the last (re)start)
    Eigen::VectorXd previous_lambda;  ///< lambda_n-1
    double previous_step = 0;         ///< h_n-1 [s] (0: no step since the last (re)start)
    Eigen::VectorXd older_q_ddot;     ///< q_dd,n-2 (empty: fewer than two steps since the last (re)start)
    double older_step = 0;            ///< h_n-2 [s] (0: fewer than two steps since the last (re)start)
    /// The weights of the `fitted` guess, learnt from the last step (detail::fit_extrapolation_weights).
    std::array<double, 3> fitted_weights{};
    /// Per coordinate, the guess that was closest to the converged q_dd in the last step (see try_step).
    std::vector<acceleration_predictor> predictor;
    /// The last measured contraction rate of the Newton iteration, ||d_k|| / ||d_k-1|| (1: none yet).
    double newton_contraction = 1;
};

/// Counters of a run, available after it.
struct hht_counters {
    std::size_t steps = 0, rejected_steps = 0, newton_iterations = 0, factorizations = 0, symbolic_analyses = 0,
                force_evaluations = 0, jacobian_evaluations = 0;
};

/// Everything the stepper carries between steps that decides a later step's floating-point result, for a
/// checkpoint and a bit-exact restart (hht_index3::saved_state() and restore()): the history and
/// predictor, the counters, the damping power of the last step, and the kept factorisation of a modified
/// Newton iteration as the values of the iteration matrix and of the constraint Jacobian it was made from
/// (in the problem's patterns), the step it was made for and its residual scaling. A restore refactorises
/// exactly those values, which gives the very same factors (the factorisation is a deterministic function
/// of them), so the run goes on as if it had never stopped.
struct hht_stepper_state {
    hht_history history;
    hht_counters counters;
    double damping_power = 0;           ///< [W]
    bool factorization_valid = false;
    double factorized_step = 0;         ///< [s]
    Eigen::VectorXd factorized_matrix;      ///< the iteration matrix's values (empty if none is kept)
    Eigen::VectorXd factorized_constraints; ///< the constraint Jacobian's values it was factorised with
    Eigen::VectorXd residual_scale;         ///< w beta h^2 / |A_ii| [m/N], w the weights of hht_options::correction
};

namespace detail {
/// The coefficients of the extrapolated guesses of q_dd,n+1 = q_dd(t_n + h) from the accelerations of the
/// last steps (hht_index3::predict, acceleration_predictor), h_1 = h_n-1 and h_2 = h_n-2 the two steps before:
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
    const Eigen::Vector3d w = scale.asDiagonal() * scaled.ldlt().solve(scale.asDiagonal() * Eigen::Vector3d(r0, r1, r2));
    extrapolation_fit fit;
    fit.valid = w.allFinite();
    if (fit.valid) fit.weights = {w(0), w(1), w(2)};
    return fit;
}

/// Whether two steps are equal for the `fitted` guess, whose weights belong to a step size (steps that land on
/// output times differ from dt in their last bits).
inline bool equal_steps(double h, double other) { return std::abs(h - other) <= 1e-9 * h; }
}  // namespace detail

template <class LinearSolver = eigen_schur_solver>
class hht_index3 {
public:
    using sparse_matrix = Eigen::SparseMatrix<double>;
    using vector = Eigen::VectorXd;

    explicit hht_index3(hht_options options = {}) : options_(options) {
        require_parameter(std::isfinite(options_.alpha) && options_.alpha >= -1.0 / 3 && options_.alpha <= 0,
                          "hht_index3", "alpha", "in [-1/3, 0]", options_.alpha);
        require_parameter(options_.max_iterations >= 1, "hht_index3", "max_iterations", ">= 1", options_.max_iterations);
        require_non_negative(options_.increment_abs, "hht_index3", "increment_abs", "m");
        require_non_negative(options_.increment_rel, "hht_index3", "increment_rel");
        require_non_negative(options_.residual_abs, "hht_index3", "residual_abs", "m");
        require_non_negative(options_.residual_rel, "hht_index3", "residual_rel");
        require_positive(options_.constraint_tolerance, "hht_index3", "constraint_tolerance");
        require_parameter(options_.divergence_growth > 1, "hht_index3", "divergence_growth", "> 1",
                          options_.divergence_growth);
        require_parameter(options_.max_halvings >= 0, "hht_index3", "max_halvings", ">= 0", options_.max_halvings);
        gamma_ = (1 - 2 * options_.alpha) / 2;
        beta_ = (1 - options_.alpha) * (1 - options_.alpha) / 4;
    }

    const hht_options& options() const { return options_; }
    const hht_counters& counters() const { return counters_; }
    /// The linear solver (e.g. to read a Schur solver's fallbacks()).
    const LinearSolver& linear_solver() const { return solver_; }
    /// The Kelvin-Voigt power -q_dot^T Q_d [W] of the last accepted step, from its last force evaluation (the
    /// converged iterate before its final correction, which is below the increment tolerance): what
    /// simulation integrates for the dissipated energy without an extra pass over the elements.
    double damping_power() const { return damping_power_; }
    /// The HHT history and predictor data (hht_history).
    const hht_history& history() const { return history_; }

    /// What a checkpoint saves of the stepper (hht_stepper_state).
    hht_stepper_state saved_state() const {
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
        }
        return s;
    }

    /// Binds the stepper to `problem` with `state` (whose q_dd and lambda are kept, not recomputed) and the
    /// saved stepper state: the patterns and symbolic analysis of the problem's topology, and the kept
    /// factorisation refactorised from its saved values. Throws std::invalid_argument if a size does not
    /// fit the problem, step_failure if the saved matrix does not factorise.
    template <class Problem>
    void restore(const Problem& problem, const dynamic_state<double>& state, const hht_stepper_state& saved) {
        check_dae_problem<Problem>();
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
            Eigen::Map<vector>(iteration_matrix_.valuePtr(), iteration_matrix_.nonZeros()) = saved.factorized_matrix;
            Eigen::Map<vector>(constraint_jacobian_.valuePtr(), constraint_jacobian_.nonZeros()) =
                saved.factorized_constraints;
            solver_.factorize(iteration_matrix_, constraint_jacobian_);
            if (solver_.info() != Eigen::Success)
                throw step_failure("hht_index3::restore: the saved iteration matrix does not factorise");
            factorized_constraints_ = saved.factorized_constraints;
            residual_scale_ = saved.residual_scale;
            factorization_valid_ = true;
        }
        counters_ = saved.counters;
    }
    double gamma() const { return gamma_; }
    double beta() const { return beta_; }

    /// Builds the patterns and symbolic analysis for the problem's topology, and makes the state
    /// consistent: q_dd and lambda from [M Phi_q^T; Phi_q 0][q_dd; lambda] = [Q; gamma] (THEORY.md
    /// section 3). Call it at the start. A problem that offers check_model(t, q) (cable_problem does) is
    /// validated first: contradictory or redundant supports, a start that violates them, bad constraint
    /// shapes. Throws std::invalid_argument for those and for a state of the wrong size or with NaN/inf,
    /// step_failure if the index-1 system is singular.
    template <class Problem>
    void initialize(const Problem& problem, dynamic_state<double>& state) {
        check_dae_problem<Problem>();
        if constexpr (detail::has_check_model<Problem>::value) {
            check_vector(state.q, problem.dofs(), "q");
            problem.check_model(state.t, state.q);
        }
        start(problem, state, false);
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
        check_dae_problem<Problem>();
        start(problem, state, options_.restart == restart_accelerations::transferred);
    }

    /// One HHT step of size h from state (which must have been initialised on this topology). On
    /// convergence the state moves to t + h; otherwise it is left unchanged and the result says why.
    template <class Problem>
    step_result try_step(const Problem& problem, dynamic_state<double>& state, double h) {
        check_dae_problem<Problem>();
        if (static_cast<const void*>(&problem) != problem_)
            throw std::logic_error("hht_index3::try_step: the stepper was initialised on another problem (its history, "
                                   "patterns and factorisation belong to that one); call initialize() with this one");
        if (problem.topology_version() != topology_version_)
            throw std::logic_error(
                "hht_index3::try_step: the problem's topology changed; call initialize() or restart() first");
        require_positive(h, "hht_index3::try_step", "h", "s");
        const double alpha = options_.alpha, t_next = state.t + h;
        const double c_mass = 1 / (1 + alpha), c_damping = gamma_ * h, c_stiffness = beta_ * h * h;
        // the iteration matrix depends on h; a kept factorisation stays good for a step within 1 % of the
        // one it was made for (equal steps that land on output times differ in their last bits)
        if (factorization_valid_ && std::abs(h - factorized_step_) > 0.01 * factorized_step_)
            factorization_valid_ = false;

        predict(state, h);
        base_q_ = state.q + h * state.q_dot + (h * h / 2 * (1 - 2 * beta_)) * state.q_ddot;
        base_q_dot_ = state.q_dot + (h * (1 - gamma_)) * state.q_ddot;

        step_result result;
        bool increment_small = false;
        double previous_increment = 0;
        bool fresh_growth = false;  // the last correction grew by more than divergence_growth from a fresh matrix
        q_ = base_q_ + c_stiffness * q_ddot_;
        q_dot_ = base_q_dot_ + c_damping * q_ddot_;
        double q_scale = q_.lpNorm<Eigen::Infinity>();  // of the current iterate (the corrections update it)
        for (int iteration = 0;; ++iteration) {
            const bool need_matrix = !factorization_valid_ ||
                                     (options_.update == jacobian_update::every_iteration && !increment_small);
            if (need_matrix) {
                problem.forces_and_iteration_matrix(t_next, q_, q_dot_, c_mass, c_damping, c_stiffness,
                                                    LinearSolver::symmetric, forces_, iteration_matrix_,
                                                    &evaluated_damping_power_);
                ++counters_.jacobian_evaluations;
            } else {
                problem.forces(t_next, q_, q_dot_, forces_, &evaluated_damping_power_);
            }
            ++counters_.force_evaluations;
            problem.constraints(t_next, q_, phi_, constraint_jacobian_);

            problem.mass_times(q_ddot_, mass_acceleration_);
            // with a kept matrix the scaled residual's norm is taken in the same pass
            const residual_norms norms = evaluate_residual(alpha, c_mass, !need_matrix);
            result.residual = norms.residual;
            const double constraint_violation = phi_.size() ? phi_.lpNorm<Eigen::Infinity>() : 0.0;
            if (!std::isfinite(result.residual) || !std::isfinite(constraint_violation)) {
                result.reason = "the residual is not finite";
                break;
            }
            if (need_matrix) {
                solver_.factorize(iteration_matrix_, constraint_jacobian_);
                ++counters_.factorizations;
                if (solver_.info() != Eigen::Success) {
                    // The matrix at this iterate is not positive definite (far from the solution, e.g. the
                    // first step after a start, whose predictor carries the index-1 accelerations of the
                    // clamp's boundary layer): use the one at the step's start state, which is.
                    problem.forces_and_iteration_matrix(state.t, state.q, state.q_dot, c_mass, c_damping,
                                                        c_stiffness, LinearSolver::symmetric, forces_,
                                                        iteration_matrix_);
                    ++counters_.jacobian_evaluations;
                    solver_.factorize(iteration_matrix_, constraint_jacobian_);
                    ++counters_.factorizations;
                }
                if (solver_.info() != Eigen::Success) {
                    factorization_valid_ = false;
                    result.reason = "the iteration matrix could not be factorised";
                    break;
                }
                factorization_valid_ = true;
                factorized_step_ = h;
                // the constraint Jacobian the factors were made with (a checkpoint saves it, hht_stepper_state)
                factorized_constraints_ = Eigen::Map<const vector>(constraint_jacobian_.valuePtr(),
                                                                   constraint_jacobian_.nonZeros());
                // position change per unit residual, DOF by DOF: beta h^2 / A_ii, times the norm's weight
                residual_scale_ = c_stiffness * iteration_matrix_.diagonal().cwiseAbs().cwiseMax(1e-300).cwiseInverse();
                if (position_scales_.size()) residual_scale_.array() *= position_scales_.array();
            }
            const double tolerance = options_.increment_abs + options_.increment_rel * q_scale;
            result.scaled_residual = norms.has_scaled && !need_matrix
                                         ? norms.scaled_residual
                                         : residual_.cwiseProduct(residual_scale_).lpNorm<Eigen::Infinity>();
            const bool residual_small =
                result.scaled_residual <= options_.residual_abs + options_.residual_rel * q_scale &&
                constraint_violation <= options_.constraint_tolerance;
            if (iteration > 0 && increment_small && residual_small) {
                result.converged = true;
                break;
            }
            if (iteration == options_.max_iterations) {
                result.reason = "no convergence in " + std::to_string(options_.max_iterations) + " iterations";
                break;
            }
            constraint_residual_ = phi_ / c_stiffness;
            solver_.solve(constraint_jacobian_, residual_, constraint_residual_, delta_q_ddot_, delta_lambda_);
            lambda_ -= delta_lambda_;
            ++result.iterations;
            ++counters_.newton_iterations;
            double next_q_scale = 0;  // ||q||_inf of the corrected iterate (the tests below use the current one's)
            const double correction = correct_iterate(c_stiffness, c_damping, next_q_scale);
            result.increment = c_stiffness * correction;
            if (!std::isfinite(result.increment)) {
                result.reason = "the Newton increment is not finite";
                break;
            }
            increment_small = result.increment <= tolerance;
            // The contraction rate theta = ||d_k|| / ||d_k-1|| of this iteration (or, at the first one, the
            // last rate measured), and the error left in the corrected iterate, theta / (1 - theta) ||d_k||
            // (the tail of a geometric series; Hairer & Wanner, Solving ODEs II, sect. IV.8).
            if (iteration > 0 && previous_increment > 0)
                history_.newton_contraction = std::min(1.0, result.increment / previous_increment);
            const double theta = history_.newton_contraction;
            const bool error_small = iteration > 0 && theta < 1 && theta / (1 - theta) * result.increment <= tolerance &&
                                     constraint_violation <= options_.constraint_tolerance;
            // Accept the corrected iterate when its estimated error is below the tolerance, or its correction
            // was small and the residual that produced it was small (the new residual is smaller still), or
            // the correction reached round-off.
            const bool at_round_off = iteration > 0 && result.increment <= round_off_factor * q_scale;
            if (error_small || (increment_small && residual_small) || at_round_off) {  // (q_, q_dot_ corrected)
                problem.mass_times(q_ddot_, mass_acceleration_);
                result.converged = true;
                break;
            }
            // Divergence: the correction grew more than divergence_growth-fold twice in a row, each time from a
            // matrix made at the iterate itself (a kept one is refreshed first); Newton will not recover (the
            // iterate runs off to overflow), so the attempt stops here instead of using up max_iterations. A
            // growth from a kept matrix does not count: the fresh matrix's first correction then also undoes
            // the kept one's bad correction and may be larger than it (the 3 m cable on 1e5 elements, 93
            // steps after the release: 5.9e-11, 1.6e-9 kept, 7.7e-9 fresh, 5.7e-9, 8.1e-11 m, converged).
            const bool grew = iteration > 0 && result.increment > options_.divergence_growth * previous_increment;
            if (grew && need_matrix && fresh_growth) {
                result.reason = "the Newton iteration diverges (its correction grew by more than divergence_growth "
                                "in two iterations in a row, each from a fresh matrix)";
                break;
            }
            fresh_growth = grew && need_matrix;
            // contracting too slowly: refresh at the next iterate (not once the correction is below the tolerance,
            // where only the residual test is left and the rate may be a ratio of round-off)
            if (options_.update == jacobian_update::when_slow && iteration > 0 && !increment_small &&
                (result.increment > options_.contraction_limit * previous_increment || iteration >= 3))
                factorization_valid_ = false;
            previous_increment = result.increment;
            q_scale = next_q_scale;
        }
        if (!result.converged) {
            factorization_valid_ = false;
            return result;
        }
        damping_power_ = evaluated_damping_power_;
        learn_predictor(state, h);
        history_.older_q_ddot.swap(history_.previous_q_ddot);  // q_dd,n-1 becomes q_dd,n-2 (no copy)
        history_.older_step = history_.previous_step;
        history_.previous_q_ddot = state.q_ddot;
        history_.previous_lambda = state.lambda;
        history_.previous_step = h;
        state.t = t_next;
        state.q = q_;
        state.q_dot = q_dot_;
        state.q_ddot = q_ddot_;
        state.lambda = lambda_;
        // (Phi_q^T lambda - Q)_{n+1} from the converged equation r_1 = 0 (exact to the residual tolerance,
        // and needs no force evaluation at the final iterate)
        history_.force_history = (alpha * c_mass) * history_.force_history - c_mass * mass_acceleration_;
        ++counters_.steps;
        return result;
    }

    /// Advances by h, retrying a rejected step as two halves (recursively, at most max_halvings deep).
    /// Throws step_failure naming time, step size, residual and iterations if even that fails.
    template <class Problem>
    void advance(const Problem& problem, dynamic_state<double>& state, double h) { advance_impl(problem, state, h, 0); }

private:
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
        const double *mass = mass_acceleration_.data(), *force = forces_.data(), *history = history_.force_history.data(),
                     *scale = residual_scale_.data();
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
    /// q_dd -= the Newton correction, and q, q_dot of the corrected iterate (the HHT update), in one pass.
    /// Returns the correction's norm in hht_options::correction (not finite if an entry is not) and sets
    /// q_scale to ||q||_inf of the corrected iterate.
    double correct_iterate(double c_stiffness, double c_damping, double& q_scale) {
        const Eigen::Index n = q_ddot_.size();
        const double *delta = delta_q_ddot_.data(), *base = base_q_.data(), *base_dot = base_q_dot_.data(),
                     *weight = position_scales_.size() ? position_scales_.data() : nullptr;
        double *q_ddot = q_ddot_.data(), *q = q_.data(), *q_dot = q_dot_.data();
        double largest = 0, largest_q = 0, poison = 0;
        for (Eigen::Index i = 0; i < n; ++i) {
            const double d = delta[i], a = q_ddot[i] - d;
            q_ddot[i] = a;
            q[i] = base[i] + c_stiffness * a;
            q_dot[i] = base_dot[i] + c_damping * a;
            largest_q = std::max(largest_q, std::abs(q[i]));
            const double c = weight ? d * weight[i] : d;
            poison += c * 0.0;
            largest = std::max(largest, std::abs(c));
        }
        q_scale = largest_q;
        return largest + poison;
    }

    /// The weights of the correction norm (hht_options::correction) for the problem's current topology.
    template <class Problem>
    void set_position_scales(const Problem& problem) {
        position_scales_.resize(0);
        if constexpr (detail::has_position_scales<Problem>::value) {
            if (options_.correction == correction_norm::position) {
                position_scales_ = problem.coordinate_position_scales();
                check_vector(position_scales_, problem.dofs(), "coordinate_position_scales()");
            }
        }
    }

    template <class Problem>
    void start(const Problem& problem, dynamic_state<double>& state, bool keep_accelerations) {
        const Eigen::Index n = problem.dofs();
        check_vector(state.q, n, "q");
        check_vector(state.q_dot, n, "q_dot");
        if (keep_accelerations) check_vector(state.q_ddot, n, "q_ddot");
        require_parameter(std::isfinite(state.t), "hht_index3", "t", "finite", state.t, "s");
        iteration_matrix_ = problem.iteration_matrix_pattern(LinearSolver::symmetric);  // upper triangle for symmetric solvers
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
        history_.predictor.assign(static_cast<std::size_t>(n), acceleration_predictor::stiff);
        history_.newton_contraction = 1;

        problem.forces_and_iteration_matrix(state.t, state.q, state.q_dot, 1.0, 0.0, 0.0, LinearSolver::symmetric, forces_,
                                            iteration_matrix_, &damping_power_);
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
            problem.mass_times(state.q_ddot, mass_acceleration_);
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
        problem.mass_times(state.q_ddot, mass_acceleration_);
        history_.force_history = -mass_acceleration_;
    }

    /// The Newton start q_dd,n+1 (into q_ddot_) and lambda_n+1 (into lambda_). No single guess suits every
    /// coordinate: on smooth motion the extrapolations from the last two and three steps are second- and
    /// third-order accurate (the parabola is the better start for most of a run:
    /// hht_options::quadratic_predictor), but a stiff, heavily damped mode (the boundary layer of the index-1
    /// accelerations at a clamp, the new node after a divide) has HHT accelerations that alternate in sign
    /// from step to step and decay only by the spectral radius, and there the extrapolation is several times
    /// worse than holding q_dd; on such modes the converged step barely moves, which the `stiff` guess
    /// predicts. So the guess that was closest to the converged q_dd in the last step is taken
    /// (learn_predictor(); for all coordinates at once or for each by itself, hht_options::predictor),
    /// starting from `stiff` after a (re)start, where nothing has been learnt: a smooth coordinate's error is
    /// then linear in the Newton correction, a stiff one's is not (on a 3 m cable of 3e4 elements, holding
    /// the index-1 accelerations predicts slope changes that make the first iteration matrix indefinite).
    /// lambda is extrapolated linearly (held after a (re)start).
    void predict(const dynamic_state<double>& state, double h) {
        q_ddot_ = state.q_ddot;
        lambda_ = state.lambda;
        const extrapolation_guesses e = extrapolation(h, q_ddot_.size());
        const detail::extrapolation_coefficients& c = e.coefficients;
        const double stiff = -(1 - 2 * beta_) / (2 * beta_);
        // the fit's weights belong to the step they were learnt from (without q_dd,n-2 or q_dd,n-1 at that
        // step, the weights of the terms that need them are 0)
        const bool fitted = e.linear && detail::equal_steps(h, history_.previous_step);
        const std::array<double, 3>& w = history_.fitted_weights;
        const auto n = static_cast<std::size_t>(q_ddot_.size());
        for (std::size_t i = 0; i < n; ++i) {
            const auto k = static_cast<Eigen::Index>(i);
            switch (history_.predictor[i]) {
                case acceleration_predictor::hold: break;
                case acceleration_predictor::extrapolate:
                    if (e.linear) q_ddot_(k) += c.ratio * (state.q_ddot(k) - history_.previous_q_ddot(k));
                    break;
                case acceleration_predictor::stiff: q_ddot_(k) *= stiff; break;
                case acceleration_predictor::fitted:
                    if (fitted) {
                        const double p = history_.previous_q_ddot(k);
                        const double o = e.older ? history_.older_q_ddot(k) : p;
                        q_ddot_(k) = w[0] * q_ddot_(k) + w[1] * (q_ddot_(k) - p) + w[2] * (p - o);
                        break;
                    }
                    // the step changed: the parabola, which follows it (with or without
                    // hht_options::quadratic_predictor, which only offers it to the choice), or the line
                    if (!e.older) {
                        if (e.linear) q_ddot_(k) += c.ratio * (state.q_ddot(k) - history_.previous_q_ddot(k));
                        break;
                    }
                    [[fallthrough]];
                case acceleration_predictor::quadratic:
                    if (e.older)
                        q_ddot_(k) += c.c1 * (state.q_ddot(k) - history_.previous_q_ddot(k)) +
                                      c.c2 * (history_.previous_q_ddot(k) - history_.older_q_ddot(k));
                    break;
            }
        }
        if (e.linear && history_.previous_lambda.size() == lambda_.size())
            lambda_ += c.ratio * (state.lambda - history_.previous_lambda);
    }

    /// Which extrapolated guesses predict() and learn_predictor() can form for a step h on n coordinates
    /// (those whose accelerations are kept since the last (re)start), and their coefficients.
    struct extrapolation_guesses {
        bool linear = false;     ///< q_dd,n-1 is kept: the linear extrapolation
        bool older = false;      ///< q_dd,n-2 is kept too (the fitted guess needs it)
        bool quadratic = false;  ///< and the parabola is among the guesses (hht_options::quadratic_predictor)
        detail::extrapolation_coefficients coefficients;
    };
    extrapolation_guesses extrapolation(double h, Eigen::Index n) const {
        extrapolation_guesses e;
        const double h1 = history_.previous_step, h2 = history_.older_step;
        e.linear = h1 > 0 && history_.previous_q_ddot.size() == n;
        e.older = e.linear && h2 > 0 && history_.older_q_ddot.size() == n;
        e.quadratic = e.older && options_.quadratic_predictor;
        if (e.linear) e.coefficients = detail::extrapolation_coefficients_for(h, h1, e.older ? h2 : 0.0);
        return e;
    }

    /// After a converged step (q_ddot_ converged, state still at t_n): per coordinate, the guess of
    /// predict() that would have been closest.
    void learn_predictor(const dynamic_state<double>& state, double h) {
        const extrapolation_guesses e = extrapolation(h, q_ddot_.size());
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
            const double a = state.q_ddot(k), target = q_ddot_(k);
            const double p = e.linear ? history_.previous_q_ddot(k) : 0.0;
            const double o = e.quadratic ? history_.older_q_ddot(k) : 0.0;
            return std::array<double, 4>{e.linear ? std::abs(target - a - c.ratio * (a - p)) : none,
                                         std::abs(target - a), std::abs(target - stiff * a),
                                         e.quadratic ? std::abs(target - a - c.c1 * (a - p) - c.c2 * (p - o)) : none};
        };
        if (options_.predictor == predictor_choice::per_coordinate) {
            for (std::size_t i = 0; i < history_.predictor.size(); ++i) history_.predictor[i] = best_of(errors(i));
            return;
        }
        // the fitted guess, where it can be formed: the other guesses are combinations in its span, so on the
        // step it is learnt from it is at least as close as the best of them. In the first two steps after a
        // (re)start it has fewer terms (p := a or o := p makes a column zero, whose weight is 0): w_0 q_dd,n,
        // which is at least as close as hold and stiff, then w_0 q_dd,n + w_1 (q_dd,n - q_dd,n-1), which is
        // at least as close as the line too. (Measured, 3 m cable on 1e5 elements, the first 20 steps after
        // the release: 48 Newton iterations and no factorisation against 50 and 1 with `stiff` in those steps.)
        const bool equal_last = e.linear && detail::equal_steps(h, history_.previous_step);
        const bool equal_older = equal_last && e.older && detail::equal_steps(h, history_.older_step);
        if (options_.fitted_predictor && (!e.linear || (equal_last && !e.older) || equal_older)) {
            const vector& p = e.linear ? history_.previous_q_ddot : state.q_ddot;
            const vector& o = e.older ? history_.older_q_ddot : p;
            const detail::extrapolation_fit fit = detail::fit_extrapolation_weights(q_ddot_, state.q_ddot, p, o);
            if (fit.valid) {
                history_.fitted_weights = fit.weights;
                std::fill(history_.predictor.begin(), history_.predictor.end(), acceleration_predictor::fitted);
                return;
            }
        }
        // the sums of the squared errors over all coordinates (as errors(i), vectorised)
        const auto a = state.q_ddot.array();
        const auto target = q_ddot_.array();
        const std::array<double, 4> squares{
            e.linear ? (target - a - c.ratio * (a - history_.previous_q_ddot.array())).square().sum() : none,
            (target - a).square().sum(), (target - stiff * a).square().sum(),
            e.quadratic ? (target - a - c.c1 * (a - history_.previous_q_ddot.array()) -
                           c.c2 * (history_.previous_q_ddot.array() - history_.older_q_ddot.array()))
                              .square()
                              .sum()
                        : none};
        std::fill(history_.predictor.begin(), history_.predictor.end(), best_of(squares));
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

    static constexpr double round_off_factor = 64 * std::numeric_limits<double>::epsilon();

    static void check_vector(const vector& v, Eigen::Index n, const char* name) {
        if (v.size() != n)
            throw std::invalid_argument(std::string("hht_index3: state.") + name + " has size " +
                                        std::to_string(v.size()) + ", expected " + std::to_string(n));
        if (!v.allFinite())
            throw std::invalid_argument(std::string("hht_index3: state.") + name + " contains NaN or infinity");
    }

    hht_options options_;
    double gamma_, beta_;
    hht_counters counters_;
    LinearSolver solver_;
    std::size_t topology_version_ = static_cast<std::size_t>(-1);
    const void* problem_ = nullptr;  ///< the problem initialize() or restart() bound the stepper to
    double evaluated_damping_power_ = 0, damping_power_ = 0;
    vector position_scales_;  ///< the correction norm's weights (empty: the coordinates' norm)
    bool factorization_valid_ = false;
    double factorized_step_ = 0;
    hht_history history_;
    sparse_matrix iteration_matrix_, constraint_jacobian_;
    vector factorized_constraints_;  ///< constraint_jacobian_'s values at the last factorisation
    vector forces_, phi_, gamma_rhs_, q_, q_dot_, q_ddot_, lambda_, base_q_, base_q_dot_, residual_,
        constraint_residual_, mass_acceleration_, delta_q_ddot_, delta_lambda_, residual_scale_;
};

}  // namespace aancf
