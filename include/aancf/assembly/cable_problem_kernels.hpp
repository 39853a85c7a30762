#pragma once
/// @file cable_problem_kernels.hpp
/// cable_problem's members that run the element kernels over the cable (forces, the iteration matrix, the
/// model check, the strain energy, the damping power; THEORY.md sections 1-2), defined outside the class so
/// that an explicit instantiation declaration (AANCF_COMPILED_INSTANCES, cable_problem.hpp) keeps them out of
/// the files that use a compiled instance: they are most of cable_problem's compile time. Included by
/// cable_problem.hpp; not a header of its own.
#include "aancf/assembly/cable_problem.hpp"

namespace aancf {

// The members that run the element kernels over the cable, defined outside the class so that an explicit
// instantiation declaration (AANCF_COMPILED_INSTANCES, below) keeps them out of the files that use a
// compiled instance: they are most of cable_problem's compile time.
template <class Element>
void cable_problem<Element>::forces(scalar t, const vector& q, const vector& q_dot, vector& Q,
                                    scalar* damping_power) const {
    check_size(q, "q");
    check_size(q_dot, "q_dot");
    loads_.forces(mesh_, load_factor_, t, q, q_dot, Q);
    typename Element::element_vector Qe;
    scalar power = 0, element_power = 0;
    for (std::size_t i = 0; i < elements_.size(); ++i) {
        elements_[i].internal_forces(q.template segment<element_dofs>(node_dofs * i),
                                     q_dot.template segment<element_dofs>(node_dofs * i), Qe,
                                     damping_power ? &element_power : nullptr);
        Q.template segment<element_dofs>(node_dofs * i) += Qe;
        power += element_power;
    }
    if (damping_power) *damping_power = power;
}

template <class Element>
void cable_problem<Element>::forces_and_iteration_matrix(scalar t, const vector& q, const vector& q_dot, scalar c_M,
                                                         scalar c_D, scalar c_K, bool symmetric, vector& Q,
                                                         sparse_matrix& A, scalar* damping_power) const {
    check_size(q, "q");
    check_size(q_dot, "q_dot");
    const bool upper = A.nonZeros() == upper_nonzeros();
    if (A.rows() != dofs() || A.cols() != dofs() || !A.isCompressed() || (!upper && A.nonZeros() != full_nonzeros()))
        throw std::invalid_argument("cable_problem: iteration matrix does not have the current pattern");
    loads_.forces(mesh_, load_factor_, t, q, q_dot, Q);
    std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), scalar(0));
    typename Element::element_vector Qe;
    typename Element::element_matrix Ae;
    scalar power = 0, element_power = 0;
    for (std::size_t i = 0; i < elements_.size(); ++i) {
        const auto e = q.template segment<element_dofs>(node_dofs * i);
        const auto e_dot = q_dot.template segment<element_dofs>(node_dofs * i);
        scalar* const power_out = damping_power ? &element_power : nullptr;
        if constexpr (detail::has_symmetric_tangent<Element>::value) {
            if (upper) {  // the element's symmetric kernel fills just the upper triangle
                elements_[i].internal_forces_and_symmetric_tangent(e, e_dot, c_D, c_K, Qe, Ae, power_out);
                assembler_.add_element_mass(i, c_M, Ae);
                assembler_type::scatter(i, Ae, A, true);
                Q.template segment<element_dofs>(node_dofs * i) += Qe;
                power += element_power;
                continue;
            }
        }
        elements_[i].internal_forces_and_combined_tangent(e, e_dot, c_D, c_K, Qe, Ae, power_out);
        Q.template segment<element_dofs>(node_dofs * i) += Qe;
        power += element_power;
        assembler_.add_element_mass(i, c_M, Ae);
        if (upper || symmetric)
            assembler_type::scatter_symmetric(i, Ae, upper, A);
        else
            assembler_type::scatter(i, Ae, A);
    }
    add_point_masses(c_M, A);
    if (has_configuration_mass()) loads_.add_line_load_masses(mesh_, q, c_M, upper, A);
    loads_.add_follower_stiffness(mesh_, load_factor_, t, q, c_K, symmetric || upper, upper, A);
    loads_.add_line_load_tangents(mesh_, load_factor_, t, q, q_dot, c_D, c_K, symmetric, upper, A);
    loads_.add_point_load_stiffness(mesh_, load_factor_, t, q, c_K, symmetric, upper, A);
    if (damping_power) *damping_power = power;
}

template <class Element>
void cable_problem<Element>::check_model(scalar t, const vector& q, model_purpose purpose,
                                         const model_check_options& options) const {
    aancf::check_model(*this, t, q, purpose, options);
}

template <class Element>
typename cable_problem<Element>::scalar cable_problem<Element>::strain_energy(const vector& q) const {
    return aancf::strain_energy(*this, q);
}

template <class Element>
typename cable_problem<Element>::scalar cable_problem<Element>::damping_power(const vector& q,
                                                                              const vector& q_dot) const {
    return aancf::damping_power(*this, q, q_dot);
}

}  // namespace aancf
