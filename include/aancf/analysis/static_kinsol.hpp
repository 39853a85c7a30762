#pragma once
/// @file static_kinsol.hpp
/// SUNDIALS KINSOL as the corrector of static_solver (opt-in: link aancf::kinsol; the rest of the library
/// never includes a SUNDIALS header). It solves the same equations as newton_line_search,
///
///     F(u) = [ Phi_q^T mu - Q(q) ; Phi(q) ] = 0,   u = [q; mu],
///
/// with KINSOL's Newton iteration (full steps, or its line search with line_search = true), the exact Jacobian
/// [K Phi_q^T; Phi_q 0] (forces_and_iteration_matrix, refreshed at every iteration: KINSetMaxSetupCalls 1) in
/// SUNDIALS' dense matrix and dense LU: a reference for small problems, which shares the problem's residual
/// and nothing else with the built-in Newton. Scaling: F's force rows by 1/K_ii (as newton_line_search), mu by
/// 1/max K_ii; the stopping tests are set so that it stops where newton_line_search does (see correct()). Every
/// SUNDIALS flag is checked; a failure of KINSol is returned as an unconverged increment
/// naming KINSOL's flag (static_solver then halves the increment).
///
///     aancf::static_solver<aancf::kinsol_corrector> solver(options);
///     auto result = solver.solve(cable, q0);
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>

#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "aancf/analysis/static_solver.hpp"

namespace aancf {

class kinsol_corrector {
public:
    using vector = Eigen::VectorXd;
    static constexpr const char* name = "kinsol";
    /// KINSOL's global strategy: false (default) for full Newton steps (KIN_NONE), true for its line search on
    /// ||fscale F|| (KIN_LINESEARCH), which on slender cables takes many short steps (the residual's norm rises
    /// after a good bending step: see newton_line_search::correct; measured 625 against 24 iterations).
    bool line_search = false;

    template <class Problem>
    corrector_result correct(const Problem& problem, vector& q, vector& mu, const static_options& options) {
        const Eigen::Index n = problem.dofs(), m = problem.constraint_count();
        binding<Problem> bound{problem,
                               options.time,
                               n,
                               m,
                               problem.iteration_matrix_pattern(),
                               problem.constraint_jacobian_pattern(),
                               vector(),
                               vector(),
                               vector(),
                               {}};
        corrector_result result;
        const vector zero = vector::Zero(n);
        problem.forces_and_iteration_matrix(options.time, q, zero, 0.0, 0.0, 1.0, false, bound.forces, bound.tangent);
        const vector scales = detail::residual_scales(bound.tangent);

        context_holder context;
#if SUNDIALS_VERSION_MAJOR >= 7
        check(SUNContext_Create(SUN_COMM_NULL, &context.raw), "SUNContext_Create");
#else
        check(SUNContext_Create(nullptr, &context.raw), "SUNContext_Create");
#endif
        const sunindextype size = static_cast<sunindextype>(n + m);
        vector_holder u(N_VNew_Serial(size, context.raw)), u_scale(N_VNew_Serial(size, context.raw)),
            f_scale(N_VNew_Serial(size, context.raw));
        if (!u.raw || !u_scale.raw || !f_scale.raw) throw std::runtime_error("kinsol_corrector: N_VNew_Serial failed");
        Eigen::Map<vector> u_data(N_VGetArrayPointer(u.raw), n + m), us(N_VGetArrayPointer(u_scale.raw), n + m),
            fs(N_VGetArrayPointer(f_scale.raw), n + m);
        u_data << q, mu;
        us.head(n).setOnes();
        us.tail(m).setConstant(scales.minCoeff());  // 1/max K_ii: mu [N] -> m
        fs.head(n) = scales;
        fs.tail(m).setOnes();

        // the matrix and the linear solver are declared before KINSOL's memory, so that KINFree runs first
        matrix_holder matrix{SUNDenseMatrix(size, size, context.raw)};
        solver_holder linear{matrix.raw ? SUNLinSol_Dense(u.raw, matrix.raw, context.raw) : nullptr};
        if (!matrix.raw || !linear.raw)
            throw std::runtime_error("kinsol_corrector: SUNDenseMatrix/SUNLinSol_Dense failed");
        memory_holder memory{KINCreate(context.raw)};
        if (!memory.raw) throw std::runtime_error("kinsol_corrector: KINCreate failed");
        check(KINInit(memory.raw, &kinsol_corrector::residual<Problem>, u.raw), "KINInit");
        check(KINSetUserData(memory.raw, &bound), "KINSetUserData");
#if SUNDIALS_VERSION_MAJOR < 7
        check(KINSetErrHandlerFn(memory.raw, &kinsol_corrector::silent, nullptr), "KINSetErrHandlerFn");
#endif
        check(KINSetPrintLevel(memory.raw, 0), "KINSetPrintLevel");
        check(KINSetLinearSolver(memory.raw, linear.raw, matrix.raw), "KINSetLinearSolver");
        check(KINSetJacFn(memory.raw, &kinsol_corrector::jacobian<Problem>), "KINSetJacFn");
        check(KINSetMaxSetupCalls(memory.raw, 1), "KINSetMaxSetupCalls");  // exact Newton
        const double bound_value = options.tolerance * std::max(1.0, q.lpNorm<Eigen::Infinity>());
        set_limits(memory.raw, options, bound_value, q.lpNorm<Eigen::Infinity>());

        const int flag = KINSol(memory.raw, u.raw, line_search ? KIN_LINESEARCH : KIN_NONE, u_scale.raw, f_scale.raw);
        const double fnorm = read_statistics(memory.raw, result);
        if (!bound.error.empty()) {
            result.reason = "the residual failed: " + bound.error;
            return result;
        }
        if (flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK ||
            (flag == KIN_STEP_LT_STPTOL && fnorm <= bound_value)) {
            result.converged = true;
            q = u_data.head(n);
            mu = u_data.tail(m);
            return result;
        }
        char* flag_name = KINGetReturnFlagName(flag);
        result.reason = std::string("KINSol returned ") + (flag_name ? flag_name : "?") + " (scaled residual " +
                        std::to_string(fnorm) + " m)";
        std::free(flag_name);
        return result;
    }

private:
    /// The iteration limits and the stopping tests. KINSOL stops on ||fscale F||_inf <= fnormtol alone; the
    /// scaled residual r_i / K_ii underestimates the error of the soft (bending) directions by up to EA L^2 / EI,
    /// so its bound is 1e-4 of newton_line_search's, and the step test (KIN_STEP_LT_STPTOL, accepted when the
    /// residual bound holds) ends it at the same increment size as Newton's. A Newton step may be as long as the
    /// cable's size (KINSOL's default 1000 ||u_0|| is meant for O(1) data).
    static void set_limits(void* kinsol, const static_options& options, double bound_value, double q_norm) {
        check(KINSetNumMaxIters(kinsol, options.max_iterations), "KINSetNumMaxIters");
        check(KINSetMaxBetaFails(kinsol, options.max_backtracks), "KINSetMaxBetaFails");
        check(KINSetFuncNormTol(kinsol, 1e-4 * bound_value), "KINSetFuncNormTol");
        check(KINSetScaledStepTol(kinsol, bound_value), "KINSetScaledStepTol");
        check(KINSetMaxNewtonStep(kinsol, 1e3 * std::max(1.0, q_norm)), "KINSetMaxNewtonStep");
    }

    /// KINSOL's counts into `result`; returns the final ||fscale F||_inf (also result.scaled_residual).
    static double read_statistics(void* kinsol, corrector_result& result) {
        long iterations = 0, evaluations = 0, backtracks = 0;
        KINGetNumNonlinSolvIters(kinsol, &iterations);
        KINGetNumFuncEvals(kinsol, &evaluations);
        KINGetNumBacktrackOps(kinsol, &backtracks);
        double fnorm = 0;
        KINGetFuncNorm(kinsol, &fnorm);
        result.iterations = static_cast<int>(iterations);
        result.force_evaluations = static_cast<int>(evaluations);
        result.backtracks = static_cast<int>(backtracks);
        result.factorizations = static_cast<int>(iterations);
        result.scaled_residual = fnorm;
        return fnorm;
    }

    template <class Problem>
    struct binding {
        const Problem& problem;
        double time;
        Eigen::Index n, m;
        Eigen::SparseMatrix<double> tangent, constraint_jacobian;
        vector forces, phi, q;
        std::string error;
    };

    template <class Problem>
    static int residual(N_Vector u, N_Vector f, void* data) {
        auto& b = *static_cast<binding<Problem>*>(data);
        try {
            const Eigen::Map<const vector> x(N_VGetArrayPointer(u), b.n + b.m);
            Eigen::Map<vector> out(N_VGetArrayPointer(f), b.n + b.m);
            b.q = x.head(b.n);
            b.problem.forces(b.time, b.q, vector::Zero(b.n), b.forces);
            b.problem.constraints(b.time, b.q, b.phi, b.constraint_jacobian);
            out.head(b.n) = b.constraint_jacobian.transpose() * x.tail(b.m) - b.forces;
            out.tail(b.m) = b.phi;
            return out.allFinite() ? 0 : 1;  // 1: recoverable, KINSOL shortens the step
        } catch (const std::exception& e) {
            b.error = e.what();
            return -1;
        }
    }

    template <class Problem>
    static int jacobian(N_Vector u, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector) {
        auto& b = *static_cast<binding<Problem>*>(data);
        try {
            const Eigen::Map<const vector> x(N_VGetArrayPointer(u), b.n + b.m);
            b.q = x.head(b.n);
            b.problem.forces_and_iteration_matrix(b.time, b.q, vector::Zero(b.n), 0.0, 0.0, 1.0, false, b.forces,
                                                  b.tangent);
            b.problem.constraints(b.time, b.q, b.phi, b.constraint_jacobian);
            SUNMatZero(J);
            // dF/du = [K G^T; G 0] (column-major dense storage of SUNDIALS)
            for (Eigen::Index c = 0; c < b.tangent.outerSize(); ++c)
                for (Eigen::SparseMatrix<double>::InnerIterator it(b.tangent, c); it; ++it)
                    SM_ELEMENT_D(J, it.row(), it.col()) = it.value();
            for (Eigen::Index c = 0; c < b.constraint_jacobian.outerSize(); ++c)
                for (Eigen::SparseMatrix<double>::InnerIterator it(b.constraint_jacobian, c); it; ++it) {
                    SM_ELEMENT_D(J, b.n + it.row(), it.col()) = it.value();
                    SM_ELEMENT_D(J, it.col(), b.n + it.row()) = it.value();
                }
            return 0;
        } catch (const std::exception& e) {
            b.error = e.what();
            return -1;
        }
    }

#if SUNDIALS_VERSION_MAJOR < 7
    static void silent(int, const char*, const char*, char*, void*) {}
#endif

    static void check(int flag, const char* call) {
        if (flag < 0)
            throw std::runtime_error(std::string("kinsol_corrector: ") + call + " failed (flag " +
                                     std::to_string(flag) + ")");
    }

    struct context_holder {
        SUNContext raw = nullptr;
        ~context_holder() {
            if (raw) SUNContext_Free(&raw);
        }
    };
    struct vector_holder {
        explicit vector_holder(N_Vector v) : raw(v) {}
        vector_holder(const vector_holder&) = delete;
        vector_holder& operator=(const vector_holder&) = delete;
        ~vector_holder() {
            if (raw) N_VDestroy(raw);
        }
        N_Vector raw;
    };
    struct matrix_holder {
        SUNMatrix raw = nullptr;
        ~matrix_holder() {
            if (raw) SUNMatDestroy(raw);
        }
    };
    struct solver_holder {
        SUNLinearSolver raw = nullptr;
        ~solver_holder() {
            if (raw) SUNLinSolFree(raw);
        }
    };
    struct memory_holder {
        void* raw = nullptr;
        ~memory_holder() {
            if (raw) KINFree(&raw);
        }
    };
};

}  // namespace aancf
