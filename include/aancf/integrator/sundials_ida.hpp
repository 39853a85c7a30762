#pragma once
/// @file sundials_ida.hpp
/// A reference integrator built on SUNDIALS IDA (opt-in: link aancf::sundials; the rest of the library
/// never includes a SUNDIALS header). It cross-checks the HHT-I3 stepper on the same problem by a method
/// that shares nothing with it but the problem interface (assembly/cable_problem.hpp).
///
/// The constrained equations of THEORY.md section 2, M q_dd + Phi_q^T lambda = Q(q, q_d, t), Phi(q, t) = 0,
/// are integrated in their index-1 form (the start-up system of THEORY.md section 3 applied at every
/// instant): with y = (q, v),
///
///     y' = f(t, y) = (v, a(t, q, v)),   [ M  Phi_q^T ] [ a      ]   [ Q(q, v, t) ]
///                                       [ Phi_q  0   ] [ lambda ] = [ gamma      ],
///     gamma = -(Phi_q v)_q v - 2 Phi_qt v - Phi_tt,
///
/// an ODE that IDA solves as the implicit residual F(t, y, y') = y' - f(t, y) = 0 with its variable-order
/// (1-5), variable-step BDF, SUNDIALS' dense linear solver and its difference-quotient Jacobian. The saddle
/// point system is solved by a policy of linear_solver/saddle_point.hpp (symbolic analysis once; the
/// numeric factorisation is redone only when Phi_q changes, so constant Jacobians such as the supports'
/// are factorised once).
///
/// What a reference it is, and for what:
///   - small problems only: the dense Jacobian costs 2n residual evaluations (each a force evaluation and
///     a saddle-point solve) and O((2n)^3) to factorise, n = problem.dofs(); a few elements are what a
///     cross-check needs, not the 36 of a study;
///   - accuracy set by scalar tolerances (rtol, atol) on every component of y (m and m/s alike), so its
///     error can be made far smaller than the time-step error of the stepper it checks;
///   - the constraints are enforced only at the acceleration level (Phi_dd = 0 exactly in f), so Phi and
///     Phi_d are not projected back: they drift. For constraints linear in q (the supports) with a
///     consistent start the drift stays at the level of the tolerances (Newton residuals of each step),
///     for nonlinear ones it grows with time; constraint_violation() reports max |Phi| at the current
///     time, so a run says how far from the constraint manifold it ended. The start must satisfy
///     Phi(q0, t0) = 0 (checked) and Phi_q v0 + Phi_t = 0 (the caller's responsibility).
///
/// Failures are never silent: every SUNDIALS return flag is checked, and a failing call throws
/// std::runtime_error naming the call, the flag (e.g. IDA_TOO_MUCH_WORK) and IDA's own message. A bad
/// argument (wrong size, NaN or infinity, an inconsistent start, a time before the current one) throws
/// std::invalid_argument.
///
///     aancf::ida_reference<aancf::cable_problem<>> ida(cable, 0.0, q0, v0, {1e-10, 1e-12});
///     ida.integrate_to(0.2, q, v);                       // q, v at t = 0.2 s
///     double drift = ida.constraint_violation();         // max |Phi(q(0.2), 0.2)|
///     long steps = ida.statistics().steps;
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>

#include <ida/ida.h>
#include <ida/ida_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "aancf/integrator/dae_problem.hpp"
#include "aancf/linear_solver/saddle_point.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// Options of ida_reference. The defaults make IDA's error far smaller than HHT's at the benchmark's
/// steps (THEORY.md section 5): rtol 1e-10 of a coordinate of order 1 m is 1e-10 m per step.
struct ida_options {
    double relative_tolerance = 1e-10;  ///< IDASStolerances reltol (> 0)
    double absolute_tolerance = 1e-12;  ///< IDASStolerances abstol (>= 0), in m and m/s
    long max_steps = 100000;            ///< IDASetMaxNumSteps: steps allowed per integrate_to() call (>= 1)
    int max_order = 5;                  ///< IDASetMaxOrd: highest BDF order, 1 to 5
    double max_step = 0;                ///< IDASetMaxStep [s]: 0 = no limit
    double initial_step = 0;            ///< IDASetInitStep [s]: 0 = IDA's own estimate
    /// The start must satisfy ||Phi(q0, t0)||_inf <= this (in the constraints' units, m for supports):
    /// the index-1 ODE would otherwise carry the violation along for the whole run.
    double consistency_tolerance = 1e-10;
};

/// IDA's counters (IDAGet*) and the reference's own, summed over the object's life.
struct ida_statistics {
    long steps = 0;                           ///< IDAGetNumSteps
    long residual_evaluations = 0;            ///< IDAGetNumResEvals (without those of the Jacobian)
    long jacobian_evaluations = 0;            ///< IDAGetNumJacEvals
    long jacobian_residual_evaluations = 0;   ///< IDAGetNumLinResEvals: residuals spent on the DQ Jacobian
    long linear_solver_setups = 0;            ///< IDAGetNumLinSolvSetups
    long error_test_failures = 0;             ///< IDAGetNumErrTestFails
    long nonlinear_iterations = 0;            ///< IDAGetNumNonlinSolvIters
    long nonlinear_convergence_failures = 0;  ///< IDAGetNumNonlinSolvConvFails
    int last_order = 0;                       ///< IDAGetLastOrder
    double last_step = 0;                     ///< IDAGetLastStep [s]
    long saddle_point_factorizations = 0;     ///< numeric factorisations of [M Phi_q^T; Phi_q 0]
};

namespace detail {
/// A problem that says whether its mass depends on the configuration (cable_problem::has_configuration_mass).
template <class P, class = void>
struct reports_configuration_mass : std::false_type {};
template <class P>
struct reports_configuration_mass<P, std::void_t<decltype(bool(std::declval<const P&>().has_configuration_mass()))>>
    : std::true_type {};
}  // namespace detail

/// IDA on the index-1 form of a constrained problem (see the file comment). Problem: an index-1 problem of
/// integrator/dae_problem.hpp (dofs, constraint_count, topology_version, mass_matrix,
/// constraint_jacobian_pattern, forces, constraints, constraint_acceleration_rhs; checked at compile time).
/// LinearSolver: a
/// saddle-point policy of linear_solver/saddle_point.hpp (M is symmetric positive definite, so the
/// Schur complement over Eigen's LL^T is the default). The object keeps a reference to the problem,
/// which must not change during its life (its mesh is checked through topology_version(); M is copied
/// at construction, so neither may point masses be added), and a pointer to itself inside IDA, so it is
/// neither copyable nor movable.
template <class Problem, class LinearSolver = eigen_schur_solver>
class ida_reference {
    static_assert((check_index1_problem<Problem>(), true));

public:
    using vector = Eigen::VectorXd;
    using sparse_matrix = Eigen::SparseMatrix<double>;

    /// Starts at (t0, q0, v0). Throws std::invalid_argument for bad options, a state of the wrong size or
    /// with NaN/inf, or Phi(q0, t0) beyond options.consistency_tolerance; std::runtime_error if a SUNDIALS
    /// call fails or the saddle-point matrix is singular at the start.
    ida_reference(const Problem& problem, double t0, const vector& q0, const vector& v0, ida_options options = {})
        : problem_(problem), options_(options), n_(problem.dofs()), topology_version_(problem.topology_version()) {
        validate_options();
        require_parameter(std::isfinite(t0), "ida_reference", "t0", "finite", t0, "s");
        check_state(q0, "q0");
        check_state(v0, "v0");
        t_ = t0;

        if constexpr (detail::reports_configuration_mass<Problem>::value)
            if (problem_.has_configuration_mass())
                throw std::invalid_argument(
                    "ida_reference: the problem's mass depends on its configuration (a load with a mass, the added "
                    "mass of a fluid: THEORY.md section 10.6); this reference integrates a constant mass matrix");
        mass_ = problem_.mass_matrix();
        constraint_jacobian_ = problem_.constraint_jacobian_pattern();
        solver_.analyzePattern(mass_, constraint_jacobian_);
        q_ = q0;
        v_ = v0;
        const double violation = evaluate_constraints(t0, q_);
        if (!(violation <= options_.consistency_tolerance)) {
            std::ostringstream message;
            message.precision(6);
            message << "ida_reference: the initial state violates the constraints, max |Phi(q0, t0)| = " << violation
                    << " > consistency_tolerance " << options_.consistency_tolerance;
            throw std::invalid_argument(message.str());
        }
        evaluate_acceleration(t0, q_, v_);  // consistent y'(t0) = f(t0, y0)
        if (!acceleration_.allFinite() || !lambda_.allFinite())
            throw std::runtime_error("ida_reference: the consistent initial acceleration is not finite");

        const sunindextype size = static_cast<sunindextype>(2 * n_);
#if SUNDIALS_VERSION_MAJOR >= 7
        check_flag(SUNContext_Create(SUN_COMM_NULL, &context_.raw), "SUNContext_Create", flag_kind::sundials);
#else
        check_flag(SUNContext_Create(nullptr, &context_.raw), "SUNContext_Create", flag_kind::sundials);
#endif
        y_.reset(N_VNew_Serial(size, context_.raw));
        check_pointer(y_.get(), "N_VNew_Serial");
        y_dot_.reset(N_VNew_Serial(size, context_.raw));
        check_pointer(y_dot_.get(), "N_VNew_Serial");
        store(q_, v_, y_.get());
        store(v_, acceleration_, y_dot_.get());

        memory_.raw = IDACreate(context_.raw);
        check_pointer(memory_.raw, "IDACreate");
#if SUNDIALS_VERSION_MAJOR < 7
        // IDA's messages go into the exception text instead of stderr (SUNDIALS 7 routes them through
        // its logger, SUNContext_PushErrHandler, and leaves them there)
        check_flag(IDASetErrHandlerFn(memory_.raw, &ida_reference::error_handler, this), "IDASetErrHandlerFn");
#endif
        check_flag(IDAInit(memory_.raw, &ida_reference::residual, t0, y_.get(), y_dot_.get()), "IDAInit");
        check_flag(IDASetUserData(memory_.raw, this), "IDASetUserData");
        check_flag(IDASStolerances(memory_.raw, options_.relative_tolerance, options_.absolute_tolerance),
                   "IDASStolerances");
        matrix_.reset(SUNDenseMatrix(size, size, context_.raw));
        check_pointer(matrix_.get(), "SUNDenseMatrix");
        linear_solver_.reset(SUNLinSol_Dense(y_.get(), matrix_.get(), context_.raw));
        check_pointer(linear_solver_.get(), "SUNLinSol_Dense");
        // no IDASetJacFn: IDA's difference-quotient dense Jacobian
        check_flag(IDASetLinearSolver(memory_.raw, linear_solver_.get(), matrix_.get()), "IDASetLinearSolver",
                   flag_kind::ida_ls);
        check_flag(IDASetMaxNumSteps(memory_.raw, options_.max_steps), "IDASetMaxNumSteps");
        check_flag(IDASetMaxOrd(memory_.raw, options_.max_order), "IDASetMaxOrd");
        if (options_.max_step > 0) check_flag(IDASetMaxStep(memory_.raw, options_.max_step), "IDASetMaxStep");
        if (options_.initial_step > 0) check_flag(IDASetInitStep(memory_.raw, options_.initial_step), "IDASetInitStep");
    }

    ida_reference(const ida_reference&) = delete;
    ida_reference& operator=(const ida_reference&) = delete;
    ida_reference(ida_reference&&) = delete;
    ida_reference& operator=(ida_reference&&) = delete;

    const ida_options& options() const { return options_; }
    double time() const { return t_; }
    const vector& q() const { return q_; }
    const vector& v() const { return v_; }

    /// Integrates from time() to t_out (>= time()) and returns q, v there. IDA steps exactly onto t_out
    /// (IDASetStopTime), so the result is a step's solution, not an interpolant. Throws std::runtime_error
    /// naming IDASolve and its flag if IDA fails (IDA_TOO_MUCH_WORK when more than options.max_steps steps
    /// would be needed, IDA_RES_FAIL with the reason if the problem threw or the saddle-point matrix became
    /// singular, ...); the state is then the last one IDA reached.
    void integrate_to(double t_out, vector& q, vector& v) {
        require_parameter(std::isfinite(t_out) && t_out >= t_, "ida_reference::integrate_to", "t_out",
                          (">= the current time " + std::to_string(t_) + " s and finite").c_str(), t_out, "s");
        if (problem_.topology_version() != topology_version_)
            throw std::logic_error("ida_reference::integrate_to: the problem's topology changed since construction");
        if (t_out > t_) {
            check_flag(IDASetStopTime(memory_.raw, t_out), "IDASetStopTime");
            sunrealtype t_reached = t_;
            message_.clear();
            callback_error_ = nullptr;
            nonfinite_residuals_ = 0;
            const int flag = IDASolve(memory_.raw, t_out, &t_reached, y_.get(), y_dot_.get(), IDA_NORMAL);
            load(y_.get(), q_, v_);
            t_ = t_reached;
            if (flag < 0) fail("IDASolve", flag);
            if (flag != IDA_SUCCESS && flag != IDA_TSTOP_RETURN) fail("IDASolve (unexpected return)", flag);
            if (t_reached != t_out) fail("IDASolve (did not reach the stop time)", flag);
        }
        q = q_;
        v = v_;
    }

    /// As integrate_to, returning the state with the accelerations and multipliers of the index-1 system.
    dynamic_state<double> state_at(double t_out) {
        dynamic_state<double> s;
        integrate_to(t_out, s.q, s.q_dot);
        s.t = t_;
        s.q_ddot = acceleration_at(s.q, s.q_dot);
        s.lambda = lambda_;
        return s;
    }

    /// max |Phi(q, t)| at the current time: the drift the index-1 integration allowed (see the file comment).
    double constraint_violation() const {
        vector phi;
        sparse_matrix jacobian = problem_.constraint_jacobian_pattern();
        problem_.constraints(t_, q_, phi, jacobian);
        return phi.size() ? phi.template lpNorm<Eigen::Infinity>() : 0.0;
    }

    /// IDA's counters so far (each IDAGet* flag checked).
    ida_statistics statistics() const {
        ida_statistics s;
        check_flag(IDAGetNumSteps(memory_.raw, &s.steps), "IDAGetNumSteps");
        check_flag(IDAGetNumResEvals(memory_.raw, &s.residual_evaluations), "IDAGetNumResEvals");
        check_flag(IDAGetNumJacEvals(memory_.raw, &s.jacobian_evaluations), "IDAGetNumJacEvals", flag_kind::ida_ls);
        check_flag(IDAGetNumLinResEvals(memory_.raw, &s.jacobian_residual_evaluations), "IDAGetNumLinResEvals",
                   flag_kind::ida_ls);
        check_flag(IDAGetNumLinSolvSetups(memory_.raw, &s.linear_solver_setups), "IDAGetNumLinSolvSetups");
        check_flag(IDAGetNumErrTestFails(memory_.raw, &s.error_test_failures), "IDAGetNumErrTestFails");
        check_flag(IDAGetNumNonlinSolvIters(memory_.raw, &s.nonlinear_iterations), "IDAGetNumNonlinSolvIters");
        check_flag(IDAGetNumNonlinSolvConvFails(memory_.raw, &s.nonlinear_convergence_failures),
                   "IDAGetNumNonlinSolvConvFails");
        check_flag(IDAGetLastOrder(memory_.raw, &s.last_order), "IDAGetLastOrder");
        sunrealtype last_step = 0;
        check_flag(IDAGetLastStep(memory_.raw, &last_step), "IDAGetLastStep");
        s.last_step = last_step;
        s.saddle_point_factorizations = factorizations_;
        return s;
    }

private:
    // --- RAII holders of the SUNDIALS objects (declared so that IDA's memory goes first, the context last)
    struct context_holder {
        SUNContext raw = nullptr;
        ~context_holder() {
            if (raw) SUNContext_Free(&raw);
        }
    };
    struct vector_deleter {
        void operator()(N_Vector v) const { N_VDestroy(v); }
    };
    struct matrix_deleter {
        void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
    };
    struct linear_solver_deleter {
        void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
    };
    struct memory_holder {
        void* raw = nullptr;
        ~memory_holder() {
            if (raw) IDAFree(&raw);
        }
    };

    void validate_options() const {
        require_positive(options_.relative_tolerance, "ida_reference", "relative_tolerance");
        require_non_negative(options_.absolute_tolerance, "ida_reference", "absolute_tolerance");
        require_parameter(options_.max_steps >= 1, "ida_reference", "max_steps", ">= 1", options_.max_steps);
        require_parameter(options_.max_order >= 1 && options_.max_order <= 5, "ida_reference", "max_order", "in [1, 5]",
                          options_.max_order);
        require_non_negative(options_.max_step, "ida_reference", "max_step", "s");
        require_non_negative(options_.initial_step, "ida_reference", "initial_step", "s");
        require_non_negative(options_.consistency_tolerance, "ida_reference", "consistency_tolerance");
    }

    void check_state(const vector& x, const char* name) const {
        if (x.size() != n_)
            throw std::invalid_argument(std::string("ida_reference: ") + name + " has size " +
                                        std::to_string(x.size()) + ", expected " + std::to_string(n_));
        if (!x.allFinite())
            throw std::invalid_argument(std::string("ida_reference: ") + name + " contains NaN or infinity");
    }

    static void check_pointer(const void* p, const char* call) {
        if (!p) throw std::runtime_error(std::string("ida_reference: ") + call + " failed (returned NULL)");
    }

    /// Which family a return flag belongs to, for its name: IDA_* (ida.h), IDALS_* (ida_ls.h) or a
    /// plain SUNDIALS code.
    enum class flag_kind { ida, ida_ls, sundials };

    /// Throws for a failure: a negative IDA/IDALS flag (IDA_SUCCESS and the other non-negative returns,
    /// IDA_TSTOP_RETURN, IDA_WARNING, are successes), or any non-zero plain SUNDIALS code.
    void check_flag(int flag, const char* call, flag_kind kind = flag_kind::ida) const {
        if (flag < 0 || (kind == flag_kind::sundials && flag != 0)) fail(call, flag, kind);
    }

    [[noreturn]] void fail(const char* call, int flag, flag_kind kind = flag_kind::ida) const {
        std::ostringstream message;
        message.precision(12);
        message << "ida_reference: " << call << " failed with " << flag_name(flag, kind) << " (flag " << flag
                << ") at t = " << t_ << " s";
        if (!message_.empty()) message << ": " << message_;
        if (nonfinite_residuals_ > 0)
            message << "; the acceleration was not finite in " << nonfinite_residuals_
                    << " residual evaluations of this call, the last at t = " << last_nonfinite_time_ << " s";
        if (callback_error_) {
            try {
                std::rethrow_exception(callback_error_);
            } catch (const std::exception& e) {
                message << "; the residual function threw: " << e.what();
            } catch (...) {
                message << "; the residual function threw a non-standard exception";
            }
        }
        throw std::runtime_error(message.str());
    }

    static std::string flag_name(int flag, flag_kind kind) {
        if (kind == flag_kind::sundials) return "SUNDIALS error code";
        // IDA{,LS}GetReturnFlagName allocate the name; the caller frees it
        char* name = kind == flag_kind::ida ? IDAGetReturnFlagName(flag) : IDAGetLinReturnFlagName(flag);
        std::string out = name ? name : "unknown flag";
        std::free(name);
        return out;
    }

#if SUNDIALS_VERSION_MAJOR < 7
    static void error_handler(int error_code, const char* module, const char* function, char* text, void* data) {
        auto* self = static_cast<ida_reference*>(data);
        std::string entry =
            std::string(module ? module : "IDA") + "::" + (function ? function : "?") + ": " + (text ? text : "");
        if (error_code == IDA_WARNING) entry = "warning " + entry;
        if (!self->message_.empty()) self->message_ += "; ";
        self->message_ += entry;
    }
#endif

    void store(const vector& top, const vector& bottom, N_Vector out) const {
        sunrealtype* data = N_VGetArrayPointer(out);
        Eigen::Map<vector>(data, n_) = top;
        Eigen::Map<vector>(data + n_, n_) = bottom;
    }
    void load(N_Vector in, vector& top, vector& bottom) const {
        const sunrealtype* data = N_VGetArrayPointer(in);
        top = Eigen::Map<const vector>(data, n_);
        bottom = Eigen::Map<const vector>(data + n_, n_);
    }

    /// ||Phi(q, t)||_inf, refilling constraint_jacobian_.
    double evaluate_constraints(double t, const vector& q) {
        problem_.constraints(t, q, phi_, constraint_jacobian_);
        return phi_.size() ? phi_.template lpNorm<Eigen::Infinity>() : 0.0;
    }

    /// acceleration_ and lambda_ from the index-1 system at (t, q, v). The matrix is refactorised only when
    /// Phi_q has changed (M is constant per topology).
    void evaluate_acceleration(double t, const vector& q, const vector& v) {
        evaluate_constraints(t, q);
        const Eigen::Index nnz = constraint_jacobian_.nonZeros();
        const double* values = constraint_jacobian_.valuePtr();
        if (factorizations_ == 0 || !std::equal(values, values + nnz, factorized_jacobian_.data())) {
            solver_.factorize(mass_, constraint_jacobian_);
            ++factorizations_;
            if (solver_.info() != Eigen::Success) {
                factorizations_ = 0;  // nothing valid is kept
                throw std::runtime_error(
                    "ida_reference: the saddle-point matrix [M Phi_q^T; Phi_q 0] is singular at t = " +
                    std::to_string(t) + " s (redundant constraints?)");
            }
            factorized_jacobian_ = Eigen::Map<const vector>(values, nnz);
        }
        problem_.forces(t, q, v, forces_);
        problem_.constraint_acceleration_rhs(t, q, v, gamma_);
        solver_.solve(constraint_jacobian_, forces_, gamma_, acceleration_, lambda_);
    }

    vector acceleration_at(const vector& q, const vector& v) {
        evaluate_acceleration(t_, q, v);
        return acceleration_;
    }

    /// F(t, y, y') = y' - f(t, y). Returns 0, 1 (recoverable: a non-finite acceleration, IDA retries with a
    /// smaller step) or -1 (the problem or the saddle-point solve threw; kept for the exception text).
    static int residual(sunrealtype t, N_Vector y, N_Vector y_dot, N_Vector r, void* data) {
        auto* self = static_cast<ida_reference*>(data);
        try {
            const Eigen::Index n = self->n_;
            self->load(y, self->work_q_, self->work_v_);
            self->evaluate_acceleration(t, self->work_q_, self->work_v_);
            if (!self->acceleration_.allFinite()) {
                ++self->nonfinite_residuals_;
                self->last_nonfinite_time_ = t;
                return 1;
            }
            const Eigen::Map<const vector> yd(N_VGetArrayPointer(y_dot), 2 * n);
            Eigen::Map<vector> out(N_VGetArrayPointer(r), 2 * n);
            out.head(n) = yd.head(n) - self->work_v_;
            out.tail(n) = yd.tail(n) - self->acceleration_;
            return 0;
        } catch (...) {
            self->callback_error_ = std::current_exception();
            return -1;
        }
    }

    const Problem& problem_;
    ida_options options_;
    Eigen::Index n_;
    std::size_t topology_version_;
    double t_ = 0;
    vector q_, v_;

    LinearSolver solver_;
    sparse_matrix mass_, constraint_jacobian_;
    vector factorized_jacobian_;
    long factorizations_ = 0;
    vector phi_, forces_, gamma_, acceleration_, lambda_, work_q_, work_v_;

    std::string message_;                ///< IDA's messages during the current call
    std::exception_ptr callback_error_;  ///< what the residual function caught
    long nonfinite_residuals_ = 0;       ///< residual evaluations of the current call with a non-finite a
    double last_nonfinite_time_ = 0;

    context_holder context_;
    std::unique_ptr<std::remove_pointer_t<N_Vector>, vector_deleter> y_, y_dot_;
    std::unique_ptr<std::remove_pointer_t<SUNMatrix>, matrix_deleter> matrix_;
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, linear_solver_deleter> linear_solver_;
    memory_holder memory_;
};

}  // namespace aancf
