#pragma once
// The paper's falling cable for the stepper's tests (tests/integrator/*.test.cpp): the cable and its release state.
#include <Eigen/Core>
#include <string>

#include "aancf/assembly/cable_problem.hpp"

namespace aancf_test {

using benchmark_problem = aancf::cable_problem<>;

// The paper's cable (THEORY.md section 5): L = 3 m, d = 1 cm, E = 2e9 Pa, rho = 7800 kg/m^3, g = 9.81 m/s^2,
// Kelvin-Voigt C [s]; clamped (r = 0, r_x parallel to +x) or pinned at x = 0, lying along +x.
inline benchmark_problem benchmark_cable(int elements, const std::string& support = "clamped", double damping = 0.1) {
    benchmark_problem cable(aancf::line_mesh<double>(3.0, elements),
                            aancf::cable_properties<double>::circular(2e9, 7800, 0.01, damping), {},
                            Eigen::Vector2d(0, -9.81));
    const std::size_t root = cable.mesh().node_at(0).id;
    if (support == "clamped")
        cable.add_constraint(aancf::clamped_node<double>(root, {0, 0}, {1, 0}));
    else
        cable.add_constraint(aancf::pinned_node<double>(root, {0, 0}));
    return cable;
}

// Straight along +x from the origin, at rest: the benchmark's release state.
inline aancf::dynamic_state<double> released_at_rest(const benchmark_problem& cable) {
    aancf::dynamic_state<double> state;
    state.q = cable.straight_configuration({0, 0}, {1, 0});
    state.q_dot.setZero(state.q.size());
    return state;
}

}  // namespace aancf_test
