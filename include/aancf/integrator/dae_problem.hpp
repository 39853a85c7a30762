#pragma once
/// @file dae_problem.hpp
/// The vocabulary of the time integrators (THEORY.md section 2): the state of a constrained mechanical
/// system, what a step attempt found, the exception of a step that cannot be completed, and the problem
/// concept that the steppers, the IDA reference, simulation and the static solver are written against.
///
/// Requirements on a problem type P, for `p` a const P, t a double, q, q_dot, v vectors (Eigen::VectorXd),
/// Q, phi, gamma, out vectors written to, A and J Eigen::SparseMatrix<double> written to:
///   p.dofs()                                 the number n of coordinates q (Eigen::Index).
///   p.constraint_count()                     the number m of constraint rows Phi (Eigen::Index).
///   p.topology_version()                     a number that changes whenever the mesh (and with it n, m and the
///                                            patterns) changes (std::size_t).
///   p.constraint_jacobian_pattern()          the pattern of Phi_q (m x n, compressed).
///   p.constraints(t, q, phi, J)              Phi(q, t) and its Jacobian Phi_q, written into J's pattern.
///   p.forces(t, q, q_dot, Q)                 the generalised force Q(q, q_dot, t) [N].
/// These six make a constrained problem (is_constrained_problem_v). A DAE problem (is_dae_problem_v, what
/// hht_index3 integrates) has also:
///   p.constraint_acceleration_rhs(t, q, q_dot, gamma)   gamma of Phi_q q_dd = gamma (THEORY.md section 3).
///   p.mass_times(v, out)                     out = M v.
///   p.iteration_matrix_pattern(upper)        the pattern of M, D and K (n x n; with upper = true its upper
///                                            triangle only, for symmetric solvers).
///   p.forces(t, q, q_dot, Q, &power)         Q and, through a double* (may be null), the damping power
///                                            -q_dot^T Q_d [W] of the same pass.
///   p.forces_and_iteration_matrix(t, q, q_dot, c_M, c_D, c_K, upper, Q, A, &power)
///                                            Q and A = c_M M + c_D D + c_K K (D = -dQ/dq_dot, K = -dQ/dq) in
///                                            A's pattern; the damping power as above (the pointer may be
///                                            left out, then none is computed).
/// An index-1 problem (is_index1_problem_v, what the IDA reference integrates) is a constrained problem with
/// constraint_acceleration_rhs and p.mass_matrix() (M, n x n, sparse).
/// Optional, used where present: p.coordinate_position_scales() (the weights of hht_options::correction),
/// p.check_model(t, q) (validation before a run); a mass that depends on the configuration, M(q) (a fluid's
/// added mass): p.mass_times(q, v, out), out = M(q) v, which hht_index3 then uses in place of mass_times(v, out)
/// (the iteration matrix's c_M M is then M(q) too), p.mass_matrix(q) (modal analysis) and
/// p.kinetic_energy(q, q_dot) (simulation's energies); p.node_rotations(q_from, q_to, rotations) and
/// p.rotate_as_nodes(rotations, v, transpose) (v := T v or T^T v, T the turn of the problem from q_from to q_to, an
/// invertible map of the coordinates' changes that leaves those a constraint acts on as they are, with which a kept
/// iteration matrix S is used as T^-T S T^-1: hht_options::rotate_kept_matrix); simulation needs
/// p.kinetic_energy(q_dot), p.strain_energy(q) and p.gravity_potential(q) [J] (has_energies_v), and
/// p.damping_power(q, q_dot) [W] for a stepper that does not report it; a condition a step must meet beyond its
/// equations, set by a parameter of the problem that the step adjusts (a constant-tension winch's rate, THEORY.md
/// section 11.6): p.begin_step_condition(t_n, h) at the start of each attempt, and
/// p.step_condition(t_n+1, h, q, q_dot, lambda) after Newton converged, a step_condition (met; adjusted: the
/// parameter changed, iterate again; failed);
/// p.changes_abruptly(t_from, t_to) -> bool, true if the problem's time-dependent model changed non-smoothly in
/// (t_from, t_to] (a winch's rate that jumps where min_length stops a reel-in), after which simulation restarts the
/// stepper (the history of the steps before belongs to the old model). assembly/cable_problem.hpp meets all of them.
///
/// Each requirement is a detection trait (std::void_t on the call), and check_dae_problem<P>() (and the
/// others below) stop the compiler with a message naming the first requirement P misses:
///
///     aancf::check_dae_problem<my_problem>();   // e.g. "... it needs `void mass_times(v, out) const`"
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace aancf {

/// Time, coordinates, velocities, accelerations and multipliers of a constrained mechanical system. The accelerations
/// and multipliers may be left out of its initialiser ({t, q, q_dot}: the stepper's initialize() computes them); their
/// empty default initialisers say so to -Wmissing-field-initializers.
template <class Scalar = double>
struct dynamic_state {
    using vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
    Scalar t = 0;
    vector q, q_dot, q_ddot{}, lambda{};
};

/// What a stepper's try_step found; the state is advanced only if converged.
struct step_result {
    bool converged = false;
    int iterations = 0;
    double residual = 0;  ///< ||r_1||_inf at the last evaluation [N]
    /// ||w . beta h^2 r_1,i / A_ii||_inf at the last evaluation [m], w the weights of hht_options::correction
    double scaled_residual = 0;
    double increment = 0;    ///< ||w . beta h^2 dq_dd||_inf of the last correction [m]
    int factorizations = 0;  ///< of the iteration matrix in this attempt (0: a kept one served)
    std::string reason;      ///< why it failed, empty if converged
};

/// What a problem's step condition (file comment) says of a converged attempt.
enum class step_condition_verdict {
    met,       ///< the attempt may be accepted
    adjusted,  ///< the problem changed its parameter for this step: Newton iterates again from the iterate
    failed     ///< the condition cannot be met in this attempt: it is rejected (a shorter one may meet it)
};

/// Thrown when a step cannot be completed even with the smallest allowed step.
struct step_failure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

namespace detail {
// the arguments of the detected calls (declared only: used in decltype)
const Eigen::VectorXd& dae_in();
Eigen::VectorXd& dae_out();
Eigen::SparseMatrix<double>& dae_out_matrix();

#define AANCF_PROBLEM_TRAIT(trait, call) \
    template <class P, class = void>     \
    struct trait : std::false_type {};   \
    template <class P>                   \
    struct trait<P, std::void_t<decltype(std::declval<const P&>().call)>> : std::true_type {}

AANCF_PROBLEM_TRAIT(has_dofs, dofs());
AANCF_PROBLEM_TRAIT(has_constraint_count, constraint_count());
AANCF_PROBLEM_TRAIT(has_topology_version, topology_version());
AANCF_PROBLEM_TRAIT(has_constraint_jacobian_pattern, constraint_jacobian_pattern());
AANCF_PROBLEM_TRAIT(has_constraints, constraints(0.0, dae_in(), dae_out(), dae_out_matrix()));
AANCF_PROBLEM_TRAIT(has_forces, forces(0.0, dae_in(), dae_in(), dae_out()));
AANCF_PROBLEM_TRAIT(has_constraint_acceleration_rhs, constraint_acceleration_rhs(0.0, dae_in(), dae_in(), dae_out()));
AANCF_PROBLEM_TRAIT(has_mass_times, mass_times(dae_in(), dae_out()));
AANCF_PROBLEM_TRAIT(has_mass_matrix, mass_matrix());
AANCF_PROBLEM_TRAIT(has_iteration_matrix_pattern, iteration_matrix_pattern(true));
AANCF_PROBLEM_TRAIT(has_forces_with_power, forces(0.0, dae_in(), dae_in(), dae_out(), static_cast<double*>(nullptr)));
AANCF_PROBLEM_TRAIT(has_forces_and_iteration_matrix, forces_and_iteration_matrix(0.0, dae_in(), dae_in(), 0.0, 0.0, 1.0,
                                                                                 true, dae_out(), dae_out_matrix()));
AANCF_PROBLEM_TRAIT(has_forces_and_iteration_matrix_with_power,
                    forces_and_iteration_matrix(0.0, dae_in(), dae_in(), 0.0, 0.0, 1.0, true, dae_out(),
                                                dae_out_matrix(), static_cast<double*>(nullptr)));
AANCF_PROBLEM_TRAIT(has_kinetic_energy, kinetic_energy(dae_in()));
/// Whether a problem's mass depends on the configuration: M(q) v, M(q), q_dot^T M(q) q_dot / 2.
AANCF_PROBLEM_TRAIT(has_configuration_mass_times, mass_times(dae_in(), dae_in(), dae_out()));
AANCF_PROBLEM_TRAIT(has_configuration_mass_matrix, mass_matrix(dae_in()));
AANCF_PROBLEM_TRAIT(has_configuration_kinetic_energy, kinetic_energy(dae_in(), dae_in()));
AANCF_PROBLEM_TRAIT(has_strain_energy, strain_energy(dae_in()));
AANCF_PROBLEM_TRAIT(has_gravity_potential, gravity_potential(dae_in()));
AANCF_PROBLEM_TRAIT(has_damping_power, damping_power(dae_in(), dae_in()));
/// Whether a problem offers coordinate_position_scales() (hht_options::correction).
AANCF_PROBLEM_TRAIT(has_position_scales, coordinate_position_scales());
/// Whether a problem has a step condition (file comment).
AANCF_PROBLEM_TRAIT(has_step_condition, step_condition(0.0, 0.0, dae_in(), dae_in(), dae_in()));
/// Whether a problem offers check_model(t, q) (model validation before a run).
AANCF_PROBLEM_TRAIT(has_check_model, check_model(0.0, dae_in()));
/// Whether a problem offers node_rotations(q_from, q_to, rotations) and rotate_as_nodes(rotations, v, transpose) (a
/// kept iteration matrix transported with the nodes' rotations, hht_index3; assembly/cable_problem.hpp).
AANCF_PROBLEM_TRAIT(has_node_rotations, node_rotations(dae_in(), dae_in(), dae_out()));
AANCF_PROBLEM_TRAIT(has_rotate_as_nodes, rotate_as_nodes(dae_in(), dae_out(), true));
template <class P>
struct has_node_rotation : std::conjunction<has_node_rotations<P>, has_rotate_as_nodes<P>> {};
#undef AANCF_PROBLEM_TRAIT
}  // namespace detail

/// True if P is a constrained problem (the first six requirements of the file comment).
template <class P>
inline constexpr bool is_constrained_problem_v = detail::has_dofs<P>::value&& detail::has_constraint_count<P>::value&&
    detail::has_topology_version<P>::value&& detail::has_constraint_jacobian_pattern<P>::value&&
        detail::has_constraints<P>::value&& detail::has_forces<P>::value;

/// True if P is a DAE problem that hht_index3 integrates (see the file comment).
template <class P>
inline constexpr bool is_dae_problem_v =
    is_constrained_problem_v<P>&& detail::has_constraint_acceleration_rhs<P>::value&& detail::has_mass_times<P>::value&&
        detail::has_iteration_matrix_pattern<P>::value&& detail::has_forces_with_power<P>::value&&
            detail::has_forces_and_iteration_matrix<P>::value&&
                detail::has_forces_and_iteration_matrix_with_power<P>::value;
template <class P>
struct is_dae_problem : std::bool_constant<is_dae_problem_v<P>> {};

/// True if P is an index-1 problem that the IDA reference integrates (see the file comment).
template <class P>
inline constexpr bool is_index1_problem_v =
    is_constrained_problem_v<P>&& detail::has_constraint_acceleration_rhs<P>::value&& detail::has_mass_matrix<P>::value;

/// True if P offers the energies simulation reports (kinetic_energy, strain_energy, gravity_potential).
template <class P>
inline constexpr bool has_energies_v = detail::has_kinetic_energy<P>::value&& detail::has_strain_energy<P>::value&&
    detail::has_gravity_potential<P>::value;

#define AANCF_PROBLEM_REQUIRES(trait, kind, what)                                             \
    static_assert(detail::trait<P>::value, "aancf: this Problem type does not meet the " kind \
                                           " problem "                                        \
                                           "requirements: it needs " what " (see aancf/integrator/dae_problem.hpp)")

/// Compile-time check with a readable message naming the first constrained-problem requirement P misses.
template <class P>
constexpr void check_constrained_problem() {
    AANCF_PROBLEM_REQUIRES(has_dofs, "constrained", "`Eigen::Index dofs() const`");
    AANCF_PROBLEM_REQUIRES(has_constraint_count, "constrained", "`Eigen::Index constraint_count() const`");
    AANCF_PROBLEM_REQUIRES(has_topology_version, "constrained", "`std::size_t topology_version() const`");
    AANCF_PROBLEM_REQUIRES(has_constraint_jacobian_pattern, "constrained",
                           "`const Eigen::SparseMatrix<double>& constraint_jacobian_pattern() const`");
    AANCF_PROBLEM_REQUIRES(has_constraints, "constrained", "`void constraints(t, q, phi, jacobian) const`");
    AANCF_PROBLEM_REQUIRES(has_forces, "constrained", "`void forces(t, q, q_dot, Q) const`");
}

/// Compile-time check with a readable message naming the first DAE-problem requirement P misses.
template <class P>
constexpr void check_dae_problem() {
    check_constrained_problem<P>();
    AANCF_PROBLEM_REQUIRES(has_constraint_acceleration_rhs, "DAE",
                           "`void constraint_acceleration_rhs(t, q, q_dot, gamma) const`");
    AANCF_PROBLEM_REQUIRES(has_mass_times, "DAE", "`void mass_times(v, out) const`");
    AANCF_PROBLEM_REQUIRES(has_iteration_matrix_pattern, "DAE",
                           "`Eigen::SparseMatrix<double> iteration_matrix_pattern(bool upper_triangle_only) const`");
    AANCF_PROBLEM_REQUIRES(has_forces_with_power, "DAE", "`void forces(t, q, q_dot, Q, double* damping_power) const`");
    AANCF_PROBLEM_REQUIRES(has_forces_and_iteration_matrix, "DAE",
                           "`void forces_and_iteration_matrix(t, q, q_dot, c_M, c_D, c_K, upper_triangle_only, Q, "
                           "A) const`");
    AANCF_PROBLEM_REQUIRES(has_forces_and_iteration_matrix_with_power, "DAE",
                           "`void forces_and_iteration_matrix(t, q, q_dot, c_M, c_D, c_K, upper_triangle_only, Q, A, "
                           "double* damping_power) const`");
}

/// Compile-time check with a readable message naming the first index-1-problem requirement P misses.
template <class P>
constexpr void check_index1_problem() {
    check_constrained_problem<P>();
    AANCF_PROBLEM_REQUIRES(has_constraint_acceleration_rhs, "index-1",
                           "`void constraint_acceleration_rhs(t, q, q_dot, gamma) const`");
    AANCF_PROBLEM_REQUIRES(has_mass_matrix, "index-1", "`Eigen::SparseMatrix<double> mass_matrix() const`");
}

/// Compile-time check with a readable message naming the first energy P misses (simulation::energies()).
template <class P>
constexpr void check_energies() {
    AANCF_PROBLEM_REQUIRES(has_kinetic_energy, "simulation", "`double kinetic_energy(q_dot) const`");
    AANCF_PROBLEM_REQUIRES(has_strain_energy, "simulation", "`double strain_energy(q) const`");
    AANCF_PROBLEM_REQUIRES(has_gravity_potential, "simulation", "`double gravity_potential(q) const`");
}
#undef AANCF_PROBLEM_REQUIRES

}  // namespace aancf
