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
#include <string>
#include <vector>

#include "aancf/io/state_stream.hpp"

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
    double alpha = -0.1;      ///< HHT alpha in [-1/3, 0] (THEORY.md section 5: -0.1)
    int max_iterations = 12;  ///< Newton iterations per step attempt
    /// Increment test [m]: ||beta h^2 dq_dd|| <= increment_abs + increment_rel ||q||_inf in the norm `correction`,
    /// on the correction and on the error it leaves, theta / (1 - theta) times it (theta the contraction rate).
    /// Why: the Newton error a step leaves is carried on and adds up over the run, and must stay well below the
    /// time-step error (docs/RESULTS.md, "The stepper's Newton iteration"); the relative part (1350 eps) keeps
    /// the test above the round-off of long cables' coordinates.
    double increment_abs = 1e-12;
    double increment_rel = 3e-13;
    /// Scaled residual test [m]: ||w . beta h^2 r_1,i / A_ii||_inf <= residual_abs + residual_rel ||q||_inf, each
    /// equation's residual as the change of the position field that would remove it (A_ii the diagonal of the
    /// iteration matrix, w the weights of `correction`). Why not newtons: a force means nothing across DOFs
    /// (along the stiff axial direction of the paper's cable 1e-4 N moves a node by 1e-13 m).
    double residual_abs = 1e-12;
    double residual_rel = 1e-12;
    /// Constraint test: ||Phi||_inf <= constraint_tolerance, in the constraints' units (m for supports). An
    /// iterate is also accepted when its correction has reached round-off, <= 64 eps ||q||.
    double constraint_tolerance = 1e-11;
    /// When the iteration matrix is remade. Modified Newton by default: on the benchmark it takes a third of
    /// full Newton's time per step (bench/stepper_bench).
    jacobian_update update = jacobian_update::when_slow;
    /// With a kept matrix, correct by T S^-1 T^T r instead of S^-1 r, T the turn of the problem's nodes and elements
    /// since S was made (where the problem offers node_rotations, dae_problem.hpp; THEORY.md section 3.2): the stiff
    /// directions of S (axial on long elements, bending on short ones, each damped 1/(beta h) times) turn with the
    /// cable.
    bool rotate_kept_matrix = true;
    /// A matrix kept across steps serves at most this many steps (0: no limit); the next step starts with a fresh one.
    /// Why: a kept matrix contracts the worse the older it is (on the benchmark, turned, the rate after 16, 64 and 256
    /// steps is 0.025, 0.10 and 0.47: THEORY.md section 3.2), and a step that stops after one correction does not
    /// measure it, so its error is accepted as if the rate were small; those errors share their sign from step to
    /// step and add up. Measured on the benchmark (36 elements, 3 s, tip against full Newton to 1e-15): no limit
    /// 4.0e-7 m, 85 factorisations; 16 steps 2.8e-9 m, 771 factorisations, and fewer Newton iterations and force
    /// evaluations than either (12,053 and 13,162 against 14,441 and 15,150); 25 steps 5.3e-9 m, 501, but the linear
    /// Newton start's error grows to 6e-8 m (2.3e-8, 3.8e-8, 4.9e-8 m at 10, 16, 20 steps).
    int max_kept_steps = 16;
    /// With when_slow: refresh if ||dx_k|| > contraction_limit ||dx_k-1|| (dx_k-1 made with the same matrix) or after 3
    /// iterations, unless dx_k already passes the increment test (then only the residual test is left, and the rate
    /// may be a ratio of round-off).
    double contraction_limit = 0.25;
    /// The norm of Newton's correction and of the scaled residual, in all the tests above. Position by default,
    /// where a slope's correction counts for the position change it makes, at most (4/27) L times it, so the
    /// tolerances are metres of the cable's position; in the coordinates' norm a dimensionless slope is held
    /// 81 (the benchmark) to 2e5 (a 0.03 mm element) times tighter, and costs refreshes of the kept matrix.
    correction_norm correction = correction_norm::position;
    /// A step attempt is abandoned (and retried as two halves by advance()) once its correction grows by more
    /// than this factor in two consecutive iterations, each with a matrix made at its iterate; a correction that grows
    /// by more with a matrix made at an earlier iterate is undone (newton_convergence.hpp, newton_verdict::retract).
    double divergence_growth = 2;
    int max_halvings = 12;  ///< advance(): a step may be halved this often before failing
    /// advance()'s first step after initialize() is taken as a ramp of sub-steps h 2^-k, h 2^-k, h 2^-(k-1), ..., h/2
    /// (k = start_ramp; 0: one step). Why: the index-1 accelerations of the start hold the transient of the stiff
    /// modes (a released cable's nodes fall at g for the nanoseconds before its elements respond), which HHT's
    /// update carries over a whole step as h^2 q_dd,0; where the step is far longer than those modes' periods, the
    /// strain it leaves is held by the Kelvin-Voigt damping for its time C: a 1 mm cable with d = 1 cm made
    /// 1.5e-5 J of strain energy from 1e-11 J of gravity's work in 0.01 s, 2e-13 J with k = 20 (THEORY.md 3.4).
    int start_ramp = 20;
    /// How the Newton start chooses among its guesses. Global by default: per coordinate, neighbours on a fine
    /// mesh take different guesses, a jagged start that the stiff axial direction turns into large residuals.
    predictor_choice predictor = predictor_choice::global;
    /// Whether the parabola through the last three accelerations is among the Newton start's guesses
    /// (acceleration_predictor::quadratic). On by default: fewer Newton iterations and factorisations.
    bool quadratic_predictor = true;
    /// Whether the global choice may take the `fitted` guess (acceleration_predictor::fitted), the combination of
    /// q_dd,n, q_dd,n - q_dd,n-1 and q_dd,n-1 - q_dd,n-2 that fitted the last step's accelerations best (equal
    /// steps only). On by default: it follows a stiff transient superposed on smooth motion, which no single
    /// guess does, and is at least as close as each of them on the step it is learnt from.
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
    /// Modified Newton's back-off from matrices kept across steps (hht_index3::learn_from_kept_matrix): the steps in a
    /// row whose kept matrix had to be refreshed at its first use (at most max_kept_matrix_failures), and how many of
    /// the next steps start with a fresh matrix instead.
    int kept_matrix_failures = 0;
    int fresh_start_steps = 0;
    static constexpr int max_kept_matrix_failures = 5;
};

/// Counters of a run, available after it.
struct hht_counters {
    std::size_t steps = 0, rejected_steps = 0, newton_iterations = 0, factorizations = 0, symbolic_analyses = 0,
                force_evaluations = 0, jacobian_evaluations = 0;
};

/// Everything the stepper carries between steps that decides a later step's floating-point result, for a
/// checkpoint and a bit-exact restart (hht_index3::save_state(), load_state() and restart_from_checkpoint()):
/// the history and
/// predictor, the counters, the damping power of the last step, and the kept factorisation of a modified
/// Newton iteration as the values of the iteration matrix and of the constraint Jacobian it was made from
/// (in the problem's patterns), the step it was made for, its residual scaling and the configuration and step it
/// was made at. A restore refactorises exactly those values, which gives the very same factors (the factorisation
/// is a deterministic function of them), so the run goes on as if it had never stopped.
struct hht_stepper_state {
    hht_history history;
    hht_counters counters;
    double damping_power = 0;  ///< [W]
    bool factorization_valid = false;
    double factorized_step = 0;              ///< [s]
    Eigen::VectorXd factorized_matrix;       ///< the iteration matrix's values (empty if none is kept)
    Eigen::VectorXd factorized_constraints;  ///< the constraint Jacobian's values it was factorised with
    Eigen::VectorXd residual_scale;          ///< w beta h^2 / |A_ii| [m/N], w the weights of hht_options::correction
    Eigen::VectorXd factorized_q;            ///< the configuration it was made at (hht_options::rotate_kept_matrix)
    std::size_t factorized_at_step = 0;      ///< counters.steps when it was made (hht_options::max_kept_steps)

    /// Writes the fields in the order of docs/CHECKPOINT.md (HHT history, predictor, Newton contraction,
    /// counters, damping power, kept factorisation, older HHT history, back-off from kept matrices, the kept
    /// factorisation's configuration and step).
    void save_state(state_writer& out) const {
        const auto& h = history;
        out.write_vector(h.force_history);
        out.write_vector(h.previous_q_ddot);
        out.write_vector(h.previous_lambda);
        out.write_double(h.previous_step);
        out.write_size(h.predictor.size());
        for (auto p : h.predictor) out.write_u32(static_cast<std::uint32_t>(p));
        out.write_double(h.newton_contraction);
        const auto& c = counters;
        for (std::size_t v : {c.steps, c.rejected_steps, c.newton_iterations, c.factorizations, c.symbolic_analyses,
                              c.force_evaluations, c.jacobian_evaluations})
            out.write_size(v);
        out.write_double(damping_power);
        out.write_bool(factorization_valid);
        out.write_double(factorized_step);
        out.write_vector(factorized_matrix);
        out.write_vector(factorized_constraints);
        out.write_vector(residual_scale);
        out.write_vector(h.older_q_ddot);
        out.write_double(h.older_step);
        for (double w : h.fitted_weights) out.write_double(w);
        out.write_u32(static_cast<std::uint32_t>(h.kept_matrix_failures));
        out.write_u32(static_cast<std::uint32_t>(h.fresh_start_steps));
        out.write_vector(factorized_q);
        out.write_size(factorized_at_step);
    }
    /// Reads what save_state() wrote; throws state_stream_error for a truncated stream or an unknown predictor.
    /// Whether the sizes fit a problem is checked when a stepper restarts from it.
    void load_state(state_reader& in) {
        auto& h = history;
        h.force_history = in.read_vector("stepper force_history");
        h.previous_q_ddot = in.read_vector("stepper previous_q_ddot");
        h.previous_lambda = in.read_vector("stepper previous_lambda");
        h.previous_step = in.read_double("stepper previous_step");
        h.predictor.resize(in.read_count("stepper predictor", 4));
        for (auto& p : h.predictor) {
            const std::uint32_t v = in.read_u32("stepper predictor");
            if (v > static_cast<std::uint32_t>(acceleration_predictor::fitted))
                in.fail("stepper predictor " + std::to_string(v) + " is not a predictor");
            p = static_cast<acceleration_predictor>(v);
        }
        h.newton_contraction = in.read_double("stepper newton_contraction");
        auto& c = counters;
        for (std::size_t* v : {&c.steps, &c.rejected_steps, &c.newton_iterations, &c.factorizations,
                               &c.symbolic_analyses, &c.force_evaluations, &c.jacobian_evaluations})
            *v = in.read_size("stepper counters");
        damping_power = in.read_double("stepper damping_power");
        factorization_valid = in.read_bool("stepper factorization_valid");
        factorized_step = in.read_double("stepper factorized_step");
        factorized_matrix = in.read_vector("stepper factorized_matrix");
        factorized_constraints = in.read_vector("stepper factorized_constraints");
        residual_scale = in.read_vector("stepper residual_scale");
        h.older_q_ddot = in.read_vector("stepper older_q_ddot");
        h.older_step = in.read_double("stepper older_step");
        for (double& w : h.fitted_weights) w = in.read_double("stepper fitted_weights");
        const std::uint32_t failures = in.read_u32("stepper kept_matrix_failures");
        const std::uint32_t fresh = in.read_u32("stepper fresh_start_steps");
        if (failures > hht_history::max_kept_matrix_failures || fresh >= (1u << hht_history::max_kept_matrix_failures))
            in.fail("stepper back-off from kept matrices out of range (" + std::to_string(failures) + " failures, " +
                    std::to_string(fresh) + " fresh starts)");
        h.kept_matrix_failures = static_cast<int>(failures);
        h.fresh_start_steps = static_cast<int>(fresh);
        factorized_q = in.read_vector("stepper factorized_q");
        factorized_at_step = in.read_size("stepper factorized_at_step");
    }
};

}  // namespace aancf
