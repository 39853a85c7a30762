/// minimal: the library's own loop in five numbered steps, with nothing written but the tip on stdout.
/// The paper's falling cable (THEORY.md section 5): 3 m, clamped at x = 0, released horizontally
/// under gravity, on the paper's adaptive mesh (bending angle, plain merge), for 0.5 s.
///
///     build/examples/minimal            # prints "t tip_x tip_y elements" every 0.05 s
#include <cstdio>

#include <aancf/adaptivity/adaptive_driver.hpp>
#include <aancf/adaptivity/merge_rules.hpp>
#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/integrator/simulation.hpp>
#include <aancf/linear_solver/cholmod.hpp>
#include <aancf/model/constraints.hpp>

int main() {
    // 1. The cable: 3 m on 6 elements, steel-like (E = 2e9 Pa, rho = 7800 kg/m^3), d = 1 cm, Kelvin-Voigt
    //    time 0.1 s (the benchmark's values), and gravity along -y.
    const auto section = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);
    aancf::cable_problem<> cable(aancf::line_mesh<double>(3.0, 6), section, {}, Eigen::Vector2d(0, -9.81));

    // 2. Its support: node 0 clamped at the origin, its slope along +x. Nodes are named by stable ids, so
    //    the support and the tip stay the same nodes while the mesh divides and merges.
    const std::size_t root = cable.mesh().node_at(0).id;
    const std::size_t tip = cable.mesh().node_at(cable.mesh().node_count() - 1).id;
    cable.add_constraint(aancf::clamped_node<double>(root, {0, 0}, {1, 0}));

    // 3. The initial state: straight along +x, at rest.
    aancf::dynamic_state<double> start;
    start.q = cable.straight_configuration({0, 0}, {1, 0});
    start.q_dot.setZero(start.q.size());

    // 4. A stepper (HHT-alpha for the index-3 DAE, alpha = -0.1, CHOLMOD on the Schur complement) and an
    //    adaptive driver (the paper's: bending angle between thresholds, plain merge).
    aancf::hht_options options;
    options.alpha = -0.1;
    aancf::hht_index3<aancf::cholmod_schur_solver> stepper(options);
    auto driver = aancf::paper_adaptive_driver(aancf::bending_angle_parameters<double>{}, aancf::plain_merge{});

    // 5. Run with an observer: after each step the driver may change the mesh, then the tip is printed at
    //    every output time. The hook returns whether the mesh changed.
    aancf::simulation sim(cable, stepper, start);
    const double dt = 2.5e-4, output_every = 0.05;
    double next_output = 0;
    auto print_tip = [&](const auto& s) {
        const auto& mesh = s.problem().mesh();
        const auto r_tip = s.state().q.template segment<2>(4 * *mesh.index_of(tip));  // node dofs: r, r_x
        std::printf("%.4f %.6f %.6f %zu\n", s.state().t, r_tip(0), r_tip(1), mesh.element_count());
        next_output += output_every;
    };
    auto observe = [&](auto& s) {
        const bool changed = driver(s);
        if (s.state().t >= next_output - 0.5 * dt) print_tip(s);
        return changed;
    };
    std::printf("t tip_x tip_y elements\n");
    print_tip(sim);
    sim.run_to(0.5, dt, observe);
    return 0;
}
