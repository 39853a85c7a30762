#pragma once
/// @file observables.hpp
/// What a cable problem's state measures, as free functions of the problem (cable_problem keeps members of
/// the same names that call these): the energies of the balance of THEORY.md section 2 (kinetic, strain,
/// gravity potential, the potentials of the loads added as types, the damping's and the loads' dissipated power),
/// the momenta and the total mass.
///
///     double E = aancf::kinetic_energy(cable, q_dot) + aancf::strain_energy(cable, q) +
///         aancf::gravity_potential(cable, q);
///     Eigen::Vector2d p = aancf::linear_momentum(cable, q_dot);
#include <Eigen/Core>
#include <cstddef>

#include "aancf/element/strain_measures.hpp"

namespace aancf {

/// T = q_dot^T M q_dot / 2 [J].
template <class Problem>
typename Problem::scalar kinetic_energy(const Problem& problem, const typename Problem::vector& q_dot) {
    typename Problem::vector momentum;
    problem.mass_times(q_dot, momentum);
    return q_dot.dot(momentum) / 2;
}

/// T = q_dot^T M(q) q_dot / 2 [J], with the mass the line loads add at q (THEORY.md section 10.6).
template <class Problem>
typename Problem::scalar kinetic_energy(const Problem& problem, const typename Problem::vector& q,
                                        const typename Problem::vector& q_dot) {
    typename Problem::vector momentum;
    problem.mass_times(q, q_dot, momentum);
    return q_dot.dot(momentum) / 2;
}

/// The elastic energy of the elements [J].
template <class Problem>
typename Problem::scalar strain_energy(const Problem& problem, const typename Problem::vector& q) {
    constexpr int n = Problem::node_dofs, ne = Problem::element_dofs;
    typename Problem::scalar energy = 0;
    const auto& elements = problem.elements();
    for (std::size_t i = 0; i < elements.size(); ++i)
        energy += elements[i].strain_energy(q.template segment<ne>(n * i));
    return energy;
}

/// -q_dot^T Q_d >= 0, the power the Kelvin-Voigt damping dissipates [W].
template <class Problem>
typename Problem::scalar damping_power(const Problem& problem, const typename Problem::vector& q,
                                       const typename Problem::vector& q_dot) {
    constexpr int n = Problem::node_dofs, ne = Problem::element_dofs;
    typename Problem::scalar power = 0;
    const auto& elements = problem.elements();
    for (std::size_t i = 0; i < elements.size(); ++i)
        power += elements[i].damping_power(q.template segment<ne>(n * i), q_dot.template segment<ne>(n * i));
    return power;
}

/// V = -Q_g^T q: zero at y = 0 for gravity along -y (zero without gravity; at load factor 1, as dynamics runs).
template <class Problem>
typename Problem::scalar gravity_potential(const Problem& problem, const typename Problem::vector& q) {
    return -problem.gravity_force().dot(q);
}

/// Linear momentum Int rho A r_dot ds plus the point masses' [kg m/s] (exact for the cubic: the weights of
/// gravity_force per unit g). The cable's own: a load's added mass is the fluid's (THEORY.md section 10.6).
template <class Problem>
typename Problem::space_vector linear_momentum(const Problem& problem, const typename Problem::vector& q_dot) {
    using scalar = typename Problem::scalar;
    constexpr int dim = Problem::dim, node_dofs = Problem::node_dofs;
    problem.check_size(q_dot, "q_dot");
    const auto& mesh = problem.mesh();
    typename Problem::space_vector p = Problem::space_vector::Zero();
    for (std::size_t i = 0; i < problem.elements().size(); ++i) {
        const scalar L = mesh.element_length(i), m = problem.properties().mass_per_length() * L;
        const scalar weights[4] = {scalar(0.5), L / 12, scalar(0.5), -L / 12};
        for (int k = 0; k < 4; ++k) p += m * weights[k] * q_dot.template segment<dim>(node_dofs * i + dim * k);
    }
    for (const auto& mass : problem.point_masses())
        p += mass.mass * q_dot.template segment<dim>(node_dofs * *mesh.index_of(mass.node_id));
    return p;
}

/// Angular momentum about `origin`, Int rho A (r - origin) x r_dot ds plus the point masses' [kg m^2/s]: with
/// the consistent mass m_kl (M_e = m (x) I), sum_kl m_kl e_k x e_dot_l - origin x p, exact for the cubic. A
/// 3-vector in space, the scalar (z) component in the plane.
template <class Problem>
auto angular_momentum(const Problem& problem, const typename Problem::vector& q, const typename Problem::vector& q_dot,
                      const typename Problem::space_vector& origin) {
    using space_vector = typename Problem::space_vector;
    constexpr int dim = Problem::dim, node_dofs = Problem::node_dofs;
    problem.check_size(q, "q");
    problem.check_size(q_dot, "q_dot");
    const auto cross = [](const space_vector& a, const space_vector& b) {
        if constexpr (dim == 2)
            return cross2(a, b);
        else
            return space_vector(a.cross(b));
    };
    using value = decltype(cross(origin, origin));
    value h = cross(origin, origin);  // zero of the right type
    for (std::size_t i = 0; i < problem.elements().size(); ++i)
        for (int k = 0; k < 4; ++k)
            for (int l = 0; l < 4; ++l)
                h += problem.assembler().element_mass_block(i)(k, l) *
                     cross(q.template segment<dim>(node_dofs * i + dim * k),
                           q_dot.template segment<dim>(node_dofs * i + dim * l));
    for (const auto& mass : problem.point_masses()) {
        const Eigen::Index j = static_cast<Eigen::Index>(node_dofs * *problem.mesh().index_of(mass.node_id));
        h += mass.mass * cross(q.template segment<dim>(j), q_dot.template segment<dim>(j));
    }
    return value(h - cross(origin, linear_momentum(problem, q_dot)));
}

/// The potential energy Int V ds of the line loads added as types at (t, q) [J] (those that have one; at load
/// factor 1), for the energy balance.
template <class Problem>
typename Problem::scalar line_load_potential(const Problem& problem, typename Problem::scalar t,
                                             const typename Problem::vector& q) {
    typename Problem::scalar sum = 0;
    for (const auto& load : problem.line_loads()) sum += load.potential(problem.mesh(), t, q);
    return sum;
}

/// The power the line loads added as types dissipate at (t, q, q_dot) [W] (those that say; at load factor 1).
template <class Problem>
typename Problem::scalar line_load_dissipated_power(const Problem& problem, typename Problem::scalar t,
                                                    const typename Problem::vector& q,
                                                    const typename Problem::vector& q_dot) {
    typename Problem::scalar sum = 0;
    for (const auto& load : problem.line_loads()) sum += load.dissipated_power(problem.mesh(), t, q, q_dot);
    return sum;
}

/// Int l.mass_power ds of the line loads with a mass at (q, q_dot) [W]: -1/2 q_dot^T M_dot q_dot, what the
/// configuration dependence of M(q) takes out of T + V (THEORY.md section 10.6); the energy balance integrates
/// it as it does the dissipated power.
template <class Problem>
typename Problem::scalar line_load_mass_power(const Problem& problem, const typename Problem::vector& q,
                                              const typename Problem::vector& q_dot) {
    typename Problem::scalar sum = 0;
    for (const auto& load : problem.line_loads())
        if (load.has_mass()) sum += load.mass_power(problem.mesh(), q, q_dot);
    return sum;
}

/// The potential energy of the point loads added as types at (t, q) [J] (those that have one; at load factor 1).
template <class Problem>
typename Problem::scalar point_load_potential(const Problem& problem, typename Problem::scalar t,
                                              const typename Problem::vector& q) {
    constexpr int node_dofs = Problem::node_dofs;
    problem.check_size(q, "q");
    typename Problem::scalar sum = 0;
    for (const auto& load : problem.point_loads())
        sum += load.potential(t, q.template segment<node_dofs>(node_dofs * *problem.mesh().index_of(load.node_id())));
    return sum;
}

/// Total mass of cable and point masses [kg].
template <class Problem>
typename Problem::scalar total_mass(const Problem& problem) {
    typename Problem::scalar mass = problem.properties().mass_per_length() * problem.mesh().length();
    for (const auto& m : problem.point_masses()) mass += m.mass;
    return mass;
}

}  // namespace aancf
