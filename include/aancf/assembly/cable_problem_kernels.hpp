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
    sync_winch(t);
    vector winch_rates;  // at a winch the loads and the damping read the material rates (THEORY.md section 11.3)
    if (winch_) winch_rates = material_rates(t, q, q_dot);
    const vector& rates = winch_ ? winch_rates : q_dot;
    loads_.forces(mesh_, load_factor_, t, q, rates, Q);
    typename Element::element_vector Qe;
    scalar power = 0, element_power = 0;
    for (std::size_t i = 0; i < elements_.size(); ++i) {
        elements_[i].internal_forces(q.template segment<element_dofs>(node_dofs * i),
                                     rates.template segment<element_dofs>(node_dofs * i), Qe,
                                     damping_power ? &element_power : nullptr);
        Q.template segment<element_dofs>(node_dofs * i) += Qe;
        power += element_power;
    }
    if (winch_) add_winch_inertia(t, q, q_dot, Q);
    if (damping_power) *damping_power = power;
}

template <class Element>
void cable_problem<Element>::add_winch_inertia(scalar t, const vector& q, const vector& q_dot, vector& Q, scalar c_D,
                                               scalar c_K, typename Element::element_matrix* Ae) const {
    if (Ae) Ae->setZero();
    const transport_coefficients coefficients = winch_transport_coefficients(t);
    if (!coefficients.moving) return;
    const std::size_t i = winch_element();
    const scalar u = coefficients.u;
    const Eigen::Matrix<scalar, 4, 4>&T = coefficients.T, &C = coefficients.C;
    const Eigen::Matrix<scalar, 4, 4>& M = assembler_.element_mass_block(i);
    const Eigen::Matrix<scalar, 4, 4> MT = M * T, MC = M * C;
    const typename Element::element_vector e = q.template segment<element_dofs>(node_dofs * i);
    const typename Element::element_vector e_dot = q_dot.template segment<element_dofs>(node_dofs * i);
    Q.template segment<element_dofs>(node_dofs * i) -= apply_nodal<dim>(Eigen::Matrix<scalar, 4, 4>(2 * u * MT), e_dot);
    Q.template segment<element_dofs>(node_dofs * i) -= apply_nodal<dim>(MC, e);
    if (Ae) {
        const Eigen::Matrix<scalar, 4, 4> A4 = (c_D * 2 * u) * MT + c_K * MC;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                for (int d = 0; d < dim; ++d) (*Ae)(dim * r + d, dim * c + d) = A4(r, c);
    }
}

template <class Element>
typename cable_problem<Element>::scalar cable_problem<Element>::winch_power(scalar t, const vector& q,
                                                                            const vector& q_dot,
                                                                            const vector& lambda) const {
    if (!winch_) return 0;
    sync_winch(t);
    const scalar u = winch_rate(t).first;
    const std::size_t i = winch_element();
    const Eigen::Index base = static_cast<Eigen::Index>(node_dofs * i);
    const scalar L = mesh_.element_length(i);
    const typename Element::element_vector e = q.template segment<element_dofs>(base);
    // the material rates differ from q_dot only on the element at the winch, by u T e (material_rates)
    const typename Element::element_vector Te = apply_nodal<dim>(winch_transport<scalar>(winch_->at, L), e);
    const typename Element::element_vector transport = u * Te;
    const Eigen::Index local = winch_->at == cable_end::start ? 0 : node_dofs;  // the winch's node in the element
    const space_vector r_w = e.template segment<dim>(local);
    const space_vector v_w = q_dot.template segment<dim>(base + local) + transport.template segment<dim>(local);
    const scalar rhoA = properties_.mass_per_length();
    // the strain energy the material carries in, U_L + Q_el . T e at fixed e (THEORY.md section 11.3), with U_L the
    // element's derivative of its strain energy with its length, exact to round-off: U_L and Q_el . T e nearly
    // cancel (each is about the tension, their sum the energy density)
    typename Element::element_vector Q_elastic;
    elements_[i].internal_forces(e, Element::element_vector::Zero().eval(), Q_elastic);
    const scalar U_L = elements_[i].strain_energy_length_derivative(e, Q_elastic);
    const scalar carried = rhoA * v_w.squaredNorm() / 2 - rhoA * gravity_.dot(r_w) + U_L + Q_elastic.dot(Te);
    // the reaction's work on the material that moves through the exit: -(Phi_q^T lambda) . (v - q_dot)
    return u * carried - constraint_forces(t, q, lambda).template segment<element_dofs>(base).dot(transport);
}

template <class Element>
typename cable_problem<Element>::space_vector cable_problem<Element>::winch_reaction(scalar t, const vector& q,
                                                                                     const vector& lambda) const {
    // M q_dd + Phi_q^T lambda = Q: the force is minus it
    const std::size_t node = winch_->at == cable_end::start ? 0 : mesh_.node_count() - 1;
    return -constraint_forces(t, q, lambda).template segment<dim>(node_dofs * node);
}

template <class Element>
step_condition_verdict cable_problem<Element>::step_condition(scalar t_next, scalar h, const vector& q, const vector&,
                                                              const vector& lambda) const {
    if (!drive_) return step_condition_verdict::met;
    sync_winch(t_next);
    // the tension the exit holds: the reaction's component along the cable, positive when it pulls the cable
    // toward the winch (a compression, a snap after a hard stop, is negative: the winch does not pay out into it)
    const std::size_t node = winch_->at == cable_end::start ? 0 : mesh_.node_count() - 1;
    const space_vector along = q.template segment<dim>(node_dofs * node + dim).normalized();  // r_x: into the cable
    const scalar pull = winch_reaction(t_next, q, lambda).dot(along);
    const scalar T = winch_->at == cable_end::start ? -pull : pull;
    // the first guess of dT/du_n+1 (THEORY.md section 11.6): paying out du more at the step's end (h du / 2 more
    // cable) slackens the element at the winch by EA h du / (2 L); within a step shorter than the axial wave's
    // passage over it, the wave's impedance sqrt(EA rhoA) bounds the response. The secant corrects it.
    const scalar EA = properties_.EA, rhoA = properties_.mass_per_length();
    const scalar slope = -std::min(EA * h / (2 * mesh_.element_length(winch_element())), std::sqrt(EA * rhoA));
    const step_condition_verdict verdict = drive_->settle(t_next, h, T, winch_stopped(t_next), slope);
    if (verdict == step_condition_verdict::adjusted) synced_time_ = std::numeric_limits<scalar>::quiet_NaN();
    return verdict;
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
    sync_winch(t);
    vector winch_rates;  // at a winch the loads and the damping read the material rates (THEORY.md section 11.3)
    if (winch_) winch_rates = material_rates(t, q, q_dot);
    const vector& rates = winch_ ? winch_rates : q_dot;
    loads_.forces(mesh_, load_factor_, t, q, rates, Q);
    std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), scalar(0));
    typename Element::element_vector Qe;
    typename Element::element_matrix Ae;
    scalar power = 0, element_power = 0;
    for (std::size_t i = 0; i < elements_.size(); ++i) {
        const auto e = q.template segment<element_dofs>(node_dofs * i);
        const auto e_dot = rates.template segment<element_dofs>(node_dofs * i);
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
    loads_.add_line_load_tangents(mesh_, load_factor_, t, q, rates, c_D, c_K, symmetric, upper, A);
    loads_.add_point_load_stiffness(mesh_, load_factor_, t, q, c_K, symmetric, upper, A);
    if (winch_) {  // the transport terms (their derivative through the material rates of the damping is left out)
        add_winch_inertia(t, q, q_dot, Q, c_D, c_K, &Ae);
        if (upper || symmetric)
            assembler_type::scatter_symmetric(winch_element(), Ae, upper, A);
        else
            assembler_type::scatter(winch_element(), Ae, A);
    }
    if (damping_power) *damping_power = power;
}

template <class Element>
void cable_problem<Element>::check_model(scalar t, const vector& q, model_purpose purpose,
                                         const model_check_options& options) const {
    sync_winch(t);
    aancf::check_model(*this, t, q, purpose, options);
}

template <class Element>
typename cable_problem<Element>::scalar cable_problem<Element>::strain_energy(const vector& q) const {
    return aancf::strain_energy(*this, q);
}

template <class Element>
typename cable_problem<Element>::scalar cable_problem<Element>::damping_power(const vector& q,
                                                                              const vector& q_dot) const {
    if (winch_) return aancf::damping_power(*this, q, material_rates(synced_time_, q, q_dot));
    return aancf::damping_power(*this, q, q_dot);
}

}  // namespace aancf
