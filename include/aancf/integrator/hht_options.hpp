#pragma once
/// @file hht_options.hpp
/// The data of the HHT-I3 stepper (integrator/hht_index3.hpp): its options, the history it carries from step
/// to step (the HHT force term and what the Newton start has learnt), its counters, and everything a
/// checkpoint saves of it. Plain structs and enums, so that a checkpoint writer, a program's option table
/// and the stepper's policies (integrator/acceleration_predictor.hpp, integrator/newton_convergence.hpp) can
/// use them without the stepper itself.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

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
    /// Per coordinate, the guess that was closest to the converged q_dd in the last step
    /// (best_guess_predictor::learn).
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

}  // namespace aancf
