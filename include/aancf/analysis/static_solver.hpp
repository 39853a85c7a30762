#pragma once
/// @file static_solver.hpp
/// Static equilibrium of a constrained cable problem by load stepping (THEORY.md section 2 without inertia):
///
///     F(q, mu; f) = [ Phi_q^T mu - Q(q; f) ]  = 0,     Q = Q_internal(q) + f Q_external(q, t),
///                   [ Phi(q, t)           ]
///
/// for the load factor f from 0 to 1 (the problem's set_load_factor scales gravity, point forces and
/// distributed loads; prescribed motions and time functions are evaluated at options.time). Each load
/// increment is solved by a corrector policy from the previous equilibrium:
///   newton_line_search<LinearSolver>  Newton on the problem's own residual and tangent
///       [K Phi_q^T; Phi_q 0] (forces_and_iteration_matrix with c_M = c_D = 0, c_K = 1, K including the load
///       stiffness of follower forces), the saddle-point system solved by a policy of
///       linear_solver/saddle_point.hpp, with a backtracking line search against divergence (a step whose end
///       needs a much larger correction than it made, or has a non-finite residual, is halved; see
///       newton_line_search::correct for why not a stricter one);
///   kinsol_corrector                    SUNDIALS KINSOL (analysis/static_kinsol.hpp, opt-in aancf::kinsol).
/// Increments adapt: a failed one is retried with half the size, an easy one (at most
/// options.easy_iterations iterations) lets the next grow by options.growth. When the increment falls below
/// options.min_increment the solver throws static_failure, which keeps the last converged load factor and
/// state: a limit point (snap-through, buckling), an unsupported mechanism or a load the model cannot carry.
///
/// Convergence of an increment: ||dq||_inf <= tol max(1, ||q||_inf) for the last correction, and the scaled
/// residual (force rows scaled by 1/K_ii: each entry the coordinate change that would remove it, as hht_index3
/// scales its residual) and ||Phi||_inf below the same bound (tol = options.tolerance, relative; coordinates in m). A
/// correction at round-off (64 eps ||q||) is accepted too.
///
/// The default linear solver is the full saddle-point matrix with SparseLU: it takes the non-symmetric tangent
/// of follower loads and indefinite tangents (compression) without a fallback. A Schur complement over
/// CHOLMOD (cholmod_schur_solver) is faster on large symmetric problems.
///
///     aancf::static_solver<> solver({/*load_steps*/ 4});
///     aancf::static_result result = solver.solve(cable, cable.straight_configuration({0, 0}, {1, 0}));
///     Eigen::Vector2d tip = cable.tip_position(result.q);      // result.load_factor == 1
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/assembly/cable_problem.hpp"
#include "aancf/integrator/dae_problem.hpp"
#include "aancf/linear_solver/saddle_point.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// Options of static_solver (the keys of a scenario's [analysis] table for type = "static").
struct static_options {
    int load_steps = 1;           ///< the first increment is 1/load_steps (>= 1)
    double tolerance = 1e-10;     ///< relative convergence bound (see the file comment), > 0
    int max_iterations = 50;      ///< corrector iterations per increment (>= 1)
    double min_increment = 1e-6;  ///< smallest load increment before giving up (> 0)
    double max_increment = 1.0;   ///< largest load increment (> 0)
    int easy_iterations = 4;      ///< an increment that converged in at most this many iterations lets the next grow
    double growth = 1.5;          ///< ... by this factor (>= 1)
    int max_backtracks = 10;      ///< line search halvings of one step (>= 0)
    /// the line search halves a step whose end needs a correction this many times larger than the step (> 1)
    double correction_growth = 100;
    double time = 0;  ///< t [s] at which time functions and prescribed motions are evaluated

    void validate() const {
        require_parameter(load_steps >= 1, "static_options", "load_steps", ">= 1", load_steps);
        require_positive(tolerance, "static_options", "tolerance");
        require_parameter(max_iterations >= 1, "static_options", "max_iterations", ">= 1", max_iterations);
        require_positive(min_increment, "static_options", "min_increment");
        require_positive(max_increment, "static_options", "max_increment");
        require_parameter(easy_iterations >= 0, "static_options", "easy_iterations", ">= 0", easy_iterations);
        require_parameter(growth >= 1 && std::isfinite(growth), "static_options", "growth", ">= 1 and finite", growth);
        require_parameter(max_backtracks >= 0, "static_options", "max_backtracks", ">= 0", max_backtracks);
        require_parameter(correction_growth > 1, "static_options", "correction_growth", "> 1", correction_growth);
        require_parameter(std::isfinite(time), "static_options", "time", "finite", time, "s");
    }
};

/// What one corrector call did (one load increment).
struct corrector_result {
    bool converged = false;
    int iterations = 0, backtracks = 0, factorizations = 0, force_evaluations = 0;
    double scaled_residual = 0;            ///< ||F_scaled||_inf at the last evaluation [m]
    std::vector<double> residual_history;  ///< scaled residual at each iteration's start (for rates)
    std::string reason;                    ///< why it failed
};

/// The outcome of static_solver::solve.
struct static_result {
    Eigen::VectorXd q;            ///< the equilibrium configuration
    Eigen::VectorXd multipliers;  ///< mu: Phi_q^T mu are the support reactions' generalised forces [N]
    double load_factor = 0;       ///< 1 when solve() returns
    int load_steps = 0, rejected_steps = 0, iterations = 0, backtracks = 0, factorizations = 0, force_evaluations = 0;
    double scaled_residual = 0;  ///< of the last increment [m]
    double constraint_violation = 0;
    corrector_result last_increment;
};

/// Thrown when the load cannot be followed; keeps the last converged state.
struct static_failure : std::runtime_error {
    static_failure(const std::string& message, double factor, Eigen::VectorXd q_converged, Eigen::VectorXd mu_converged)
        : std::runtime_error(message),
          load_factor(factor),
          q(std::move(q_converged)),
          multipliers(std::move(mu_converged)) {}
    double load_factor;  ///< the last converged load factor (0 if none)
    Eigen::VectorXd q;   ///< its configuration (the start if none converged)
    Eigen::VectorXd multipliers;
};

namespace detail {
/// The problem interface a static analysis needs: a constrained problem of integrator/dae_problem.hpp with
/// iteration_matrix_pattern(upper), forces_and_iteration_matrix (without the damping power), and the load
/// factor the load stepping sets (load_factor() and set_load_factor(factor), see cable_problem.hpp).
template <class P, class = void>
struct has_load_factor : std::false_type {};
template <class P>
struct has_load_factor<
    P, std::void_t<decltype(std::declval<const P&>().load_factor()), decltype(std::declval<P&>().set_load_factor(1.0))>>
    : std::true_type {};

template <class P>
struct is_static_problem : std::bool_constant<is_constrained_problem_v<P> && has_iteration_matrix_pattern<P>::value &&
                                              has_forces_and_iteration_matrix<P>::value && has_load_factor<P>::value> {
};

/// Compile-time check with a readable message naming the first requirement of a static problem P misses.
template <class P>
constexpr void check_static_problem() {
    check_constrained_problem<P>();
    static_assert(has_iteration_matrix_pattern<P>::value,
                  "aancf: this Problem type does not meet the static problem requirements: it needs "
                  "`Eigen::SparseMatrix<double> iteration_matrix_pattern(bool upper_triangle_only) const` "
                  "(see aancf/integrator/dae_problem.hpp)");
    static_assert(has_forces_and_iteration_matrix<P>::value,
                  "aancf: this Problem type does not meet the static problem requirements: it needs "
                  "`void forces_and_iteration_matrix(t, q, q_dot, c_M, c_D, c_K, upper_triangle_only, Q, A) const` "
                  "(see aancf/integrator/dae_problem.hpp)");
    static_assert(has_load_factor<P>::value,
                  "aancf: this Problem type does not meet the static problem requirements: it needs "
                  "`double load_factor() const` and `void set_load_factor(double)` (see assembly/cable_problem.hpp)");
}

template <class P, class = void>
struct has_model_check_for : std::false_type {};
template <class P>
struct has_model_check_for<P, std::void_t<decltype(std::declval<const P&>().check_model(
                                  0.0, std::declval<const Eigen::VectorXd&>(), model_purpose::static_equilibrium))>>
    : std::true_type {};

/// Puts a problem's load factor back when it goes out of scope (also when an exception leaves solve()).
template <class Problem>
class load_factor_guard {
public:
    explicit load_factor_guard(Problem& problem) : problem_(problem), saved_(problem.load_factor()) {}
    load_factor_guard(const load_factor_guard&) = delete;
    load_factor_guard& operator=(const load_factor_guard&) = delete;
    ~load_factor_guard() { problem_.set_load_factor(saved_); }

private:
    Problem& problem_;
    double saved_;
};

/// The scaled residual pieces shared by the correctors: r = Phi_q^T mu - Q (n), Phi (m), and the row scales
/// 1/|K_ii| (floored at 1e-12 of the largest, for DOFs without stiffness).
inline Eigen::VectorXd residual_scales(const Eigen::SparseMatrix<double>& K) {
    Eigen::VectorXd diagonal = K.diagonal().cwiseAbs();
    const double largest = diagonal.size() ? diagonal.maxCoeff() : 1.0;
    return diagonal.cwiseMax(1e-12 * largest).cwiseMax(std::numeric_limits<double>::min()).cwiseInverse();
}
}  // namespace detail

/// Newton's method with a backtracking line search on the problem's own residual and tangent.
template <class LinearSolver = eigen_lu_saddle_solver>
class newton_line_search {
public:
    using vector = Eigen::VectorXd;
    using sparse_matrix = Eigen::SparseMatrix<double>;
    static constexpr const char* name = "newton";

    /// Solves F(q, mu) = 0 at the problem's current load factor from (q, mu), which it updates.
    template <class Problem>
    corrector_result correct(const Problem& problem, vector& q, vector& mu, const static_options& options) {
        prepare(problem);
        corrector_result result;
        const double t = options.time;
        const vector zero = vector::Zero(problem.dofs());
        bool increment_small = false;
        double previous_correction = std::numeric_limits<double>::infinity(), step = 1;
        int backtracks_of_step = 0;
        for (int iteration = 0;; ++iteration) {
            evaluate(problem, t, q, mu, zero, iteration == 0, result);
            const double q_scale = std::max(1.0, q.lpNorm<Eigen::Infinity>());
            const double bound = options.tolerance * q_scale;
            result.scaled_residual = residual_.cwiseProduct(scales_).lpNorm<Eigen::Infinity>();
            const double violation = phi_.size() ? phi_.lpNorm<Eigen::Infinity>() : 0.0;
            const bool finite = std::isfinite(result.scaled_residual) && std::isfinite(violation);
            if (finite) result.residual_history.push_back(std::max(result.scaled_residual, violation));
            if (finite && iteration > 0 && increment_small && result.scaled_residual <= bound && violation <= bound) {
                result.converged = true;
                return result;
            }
            if (iteration == options.max_iterations) {
                result.reason = "no convergence in " + std::to_string(options.max_iterations) +
                                " iterations (scaled residual " + to_text(result.scaled_residual) + " m)";
                return result;
            }
            double correction = std::numeric_limits<double>::infinity();
            if (finite && !solve_correction(result, correction)) return result;
            // Backtracking on divergence: the step just taken is kept unless the correction at its end is more
            // than options.correction_growth times the one that produced it (or the residual there is not
            // finite); then the iterate goes back along that correction to half the step. Corrections are
            // coordinate changes, judged through the tangent at the new point. A stricter test (monotone
            // corrections, a decrease of the residual's norm or of the energy along the step) rejects good steps
            // of slender cables: with EA L^2 / EI ~ 1e5 Newton alternates between a bending step, which leaves
            // large axial forces along its straight-line path, and an axial one (measured on a 16-element
            // cantilever: corrections 9e-4, 1e-2, 2e-4, 5e-4, 5e-7, 3e-9 m, converged; the stricter tests took
            // 3x-30x more iterations).
            const bool contracting = std::isfinite(correction) &&
                                     (iteration == 0 || correction <= options.correction_growth * previous_correction ||
                                      correction <= bound);
            if (!contracting) {
                if (backtracks_of_step == options.max_backtracks) {
                    result.reason = "Newton diverges: the correction grew from " + to_text(previous_correction) +
                                    " m to " + to_text(correction) + " m, and still after " +
                                    std::to_string(options.max_backtracks) + " halvings of the step";
                    return result;
                }
                step /= 2;
                ++backtracks_of_step;
                ++result.backtracks;
                q = base_q_ - step * base_delta_q_;
                mu = base_mu_ - step * base_delta_mu_;
                increment_small = false;
                continue;
            }
            base_q_ = q;
            base_mu_ = mu;
            base_delta_q_ = delta_q_;
            base_delta_mu_ = delta_mu_;
            previous_correction = correction;
            step = 1;
            backtracks_of_step = 0;
            q -= delta_q_;
            mu -= delta_mu_;
            ++result.iterations;
            increment_small = correction <= bound || correction <= round_off * q_scale;
        }
    }

    const LinearSolver& linear_solver() const { return solver_; }

private:
    static constexpr double round_off = 64 * std::numeric_limits<double>::epsilon();

    /// Q and K at (q, t) and Phi, Phi_q; the residual r = Phi_q^T mu - Q; the row scales at the first iterate.
    template <class Problem>
    void evaluate(const Problem& problem, double t, const vector& q, const vector& mu, const vector& zero, bool first,
                  corrector_result& result) {
        problem.forces_and_iteration_matrix(t, q, zero, 0.0, 0.0, 1.0, LinearSolver::symmetric, forces_, tangent_);
        problem.constraints(t, q, phi_, jacobian_);
        ++result.force_evaluations;
        if (first) scales_ = detail::residual_scales(tangent_);
        residual_.noalias() = jacobian_.transpose() * mu;
        residual_ -= forces_;
    }

    /// Factorises [K Phi_q^T; Phi_q 0] and solves for (delta_q_, delta_mu_), `correction` = |delta_q|_inf; false
    /// (with result.reason) if the tangent is singular.
    bool solve_correction(corrector_result& result, double& correction) {
        solver_.factorize(tangent_, jacobian_);
        ++result.factorizations;
        if (solver_.info() != Eigen::Success) {
            result.reason =
                "the tangent [K Phi_q^T; Phi_q 0] is singular (a limit point, or a mechanism the "
                "supports leave free)";
            return false;
        }
        solver_.solve(jacobian_, residual_, phi_, delta_q_, delta_mu_);
        correction = delta_q_.lpNorm<Eigen::Infinity>();
        return true;
    }

    static std::string to_text(double value) {
        std::ostringstream out;
        out.precision(6);
        out << value;
        return out.str();
    }

    template <class Problem>
    void prepare(const Problem& problem) {
        const std::size_t version = problem.topology_version();
        if (analysed_ && version == topology_version_) return;
        tangent_ = problem.iteration_matrix_pattern(LinearSolver::symmetric);  // upper triangle for symmetric solvers
        jacobian_ = problem.constraint_jacobian_pattern();
        solver_.analyzePattern(tangent_, jacobian_);
        topology_version_ = version;
        analysed_ = true;
    }

    LinearSolver solver_;
    bool analysed_ = false;
    std::size_t topology_version_ = 0;
    sparse_matrix tangent_, jacobian_;
    vector forces_, phi_, residual_, scales_, delta_q_, delta_mu_, base_q_, base_mu_, base_delta_q_, base_delta_mu_;
};

namespace detail {
template <class C, class P, class = void>
struct is_static_corrector : std::false_type {};
template <class C, class P>
struct is_static_corrector<
    C, P,
    std::void_t<decltype(C::name), decltype(std::declval<corrector_result&>() = std::declval<C&>().correct(
                                                std::declval<const P&>(), std::declval<Eigen::VectorXd&>(),
                                                std::declval<Eigen::VectorXd&>(),
                                                std::declval<const static_options&>()))>> : std::true_type {};
}  // namespace detail

/// Load stepping around a corrector (newton_line_search by default); see the file comment.
template <class Corrector = newton_line_search<>>
class static_solver {
public:
    using vector = Eigen::VectorXd;

    /// The corrector is default-constructed (linear solvers are not copyable); corrector() configures it.
    explicit static_solver(static_options options = {}) : options_(options) { options_.validate(); }

    const static_options& options() const { return options_; }
    Corrector& corrector() { return corrector_; }

    /// Equilibrium at load factor 1 from the configuration q_start (which must satisfy the supports, see
    /// cable_problem::check_model). The problem's load factor is stepped and put back afterwards.
    template <class Problem>
    static_result solve(Problem& problem, const vector& q_start) {
        static_assert((detail::check_static_problem<Problem>(), true));
        static_assert(detail::is_static_corrector<Corrector, Problem>::value,
                      "static_solver: the corrector must provide `name` and corrector_result correct(problem, q, mu, "
                      "options) (see newton_line_search)");
        if (q_start.size() != problem.dofs())
            throw std::invalid_argument("static_solver: q_start has size " + std::to_string(q_start.size()) +
                                        ", expected " + std::to_string(problem.dofs()));
        if (!q_start.allFinite()) throw std::invalid_argument("static_solver: q_start contains NaN or infinity");
        if constexpr (detail::has_model_check_for<Problem>::value)
            problem.check_model(options_.time, q_start, model_purpose::static_equilibrium);

        detail::load_factor_guard<Problem> guard(problem);
        static_result result;
        vector q = q_start, mu = vector::Zero(problem.constraint_count());
        double factor = 0, increment = std::min(options_.max_increment, 1.0 / options_.load_steps);
        while (factor < 1) {
            const double target = 1 - factor <= increment * (1 + 1e-12) ? 1.0 : factor + increment;
            problem.set_load_factor(target);
            vector q_try = q, mu_try = mu;
            corrector_result step = corrector_.correct(problem, q_try, mu_try, options_);
            result.iterations += step.iterations;
            result.backtracks += step.backtracks;
            result.factorizations += step.factorizations;
            result.force_evaluations += step.force_evaluations;
            if (step.converged) {
                q = std::move(q_try);
                mu = std::move(mu_try);
                factor = target;
                ++result.load_steps;
                if (step.iterations <= options_.easy_iterations)
                    increment = std::min(options_.max_increment, increment * options_.growth);
                result.last_increment = std::move(step);
                continue;
            }
            ++result.rejected_steps;
            const double tried = target - factor;
            increment = tried / 2;
            if (increment < options_.min_increment) {
                std::ostringstream message;
                message.precision(10);
                message << "static_solver (" << Corrector::name << "): the load cannot be followed beyond load factor "
                        << factor << ": the increment to " << target << " failed (" << step.reason
                        << ") and halving it " << result.rejected_steps
                        << " times in all reached the smallest increment " << options_.min_increment
                        << "; a limit point (snap-through, buckling), a mechanism or a load the model cannot carry. "
                           "The last converged state is kept in the exception.";
                throw static_failure(message.str(), factor, q, mu);
            }
        }
        result.q = std::move(q);
        result.multipliers = std::move(mu);
        result.load_factor = factor;
        result.scaled_residual = result.last_increment.scaled_residual;
        vector phi;
        Eigen::SparseMatrix<double> jacobian = problem.constraint_jacobian_pattern();
        problem.constraints(options_.time, result.q, phi, jacobian);
        result.constraint_violation = phi.size() ? phi.lpNorm<Eigen::Infinity>() : 0.0;
        return result;
    }

private:
    static_options options_;
    Corrector corrector_;
};

}  // namespace aancf
