#pragma once
/// @file winch_mesh.hpp
/// The mesh at a winch (model/winch.hpp; THEORY.md section 11.3): the element at the winch grows as cable is
/// paid out and shrinks as it is reeled in; after a step, update_winch_mesh divides it when it has grown past
/// 1.5 h (a material element of h and the rest at the winch) and merges it with its neighbour when it has shrunk
/// below 0.5 h, h = min(element_length, the neighbour's length): on an adaptive mesh the winch makes elements of
/// the size the estimator made there. The state is transferred in its material form (the
/// material rates and accelerations, cable_problem::material_rates and material_accelerations), so that the new
/// node, a material point, gets the velocity and acceleration of the material there: a division is exact, as
/// any division of the cubic is (the field, its velocity and its acceleration are unchanged).
///
///     sim.run_to(t_end, dt, [](auto& s) {
///         return aancf::update_winch_mesh(s.problem(), s.mutable_state());   // true: the mesh changed
///     });
#include <Eigen/Core>
#include <algorithm>

#include "aancf/adaptivity/state_transfer.hpp"
#include "aancf/integrator/dae_problem.hpp"
#include "aancf/model/winch.hpp"

namespace aancf {

/// What update_winch_mesh did.
enum class winch_mesh_action { none, divided, merged };

/// Divides or merges the element at the problem's winch as the file comment says, at the state's time, with the
/// state transferred; none if the element is within [0.5, 1.5] element_length (or is the only one and short).
/// The caller restarts the stepper after a change (simulation: a hook that returns true).
template <class Problem>
winch_mesh_action update_winch_mesh_action(Problem& problem, dynamic_state<double>& state) {
    constexpr int dim = Problem::dim;
    using vector = typename Problem::vector;
    if (!problem.has_winch()) return winch_mesh_action::none;
    problem.set_time(state.t);
    const auto& w = problem.winch_settings();
    const bool at_start = w.at == cable_end::start;
    const std::size_t i = problem.winch_element();
    const auto& mesh = problem.mesh();
    const std::size_t elements = mesh.element_count();
    // the size the winch makes: element_length, or its neighbour's where an adaptive mesh has refined there (so
    // that the winch does not merge what the estimator divided, nor the estimator divide what the winch merged)
    const double neighbour = elements > 1 ? mesh.element_length(at_start ? 1 : elements - 2) : w.element_length;
    const double L = mesh.element_length(i), ell = std::min(w.element_length, neighbour);
    const bool grow = L > 1.5 * ell, shrink = L < 0.5 * ell && elements > 1;
    if (!grow && !shrink) return winch_mesh_action::none;
    // the material form of the state
    vector v = problem.material_rates(state.t, state.q, state.q_dot);
    vector a = problem.material_accelerations(state.t, state.q, state.q_dot, state.q_ddot);
    if (grow) {
        // the piece at the winch keeps L - ell, the new material element ell
        const auto change = problem.divide(i, at_start ? (L - ell) / L : ell / L);
        transfer_state<dim>(change, state.q, v, a);
    } else {
        const auto change = problem.merge(at_start ? 0 : problem.mesh().element_count() - 2);
        transfer_state<dim>(change, state.q, v, a);
    }
    // back to the nodes' own rates on the new element at the winch
    const vector zero = vector::Zero(state.q.size());
    state.q_dot = v - problem.material_rates(state.t, state.q, zero);
    state.q_ddot = a - problem.material_accelerations(state.t, state.q, state.q_dot, zero);
    return grow ? winch_mesh_action::divided : winch_mesh_action::merged;
}

/// update_winch_mesh_action, true if the mesh changed.
template <class Problem>
bool update_winch_mesh(Problem& problem, dynamic_state<double>& state) {
    return update_winch_mesh_action(problem, state) != winch_mesh_action::none;
}

}  // namespace aancf
