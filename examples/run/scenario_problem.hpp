#pragma once
/// @file scenario_problem.hpp
/// A scenario (scenario.hpp) as the library's objects: the cable_problem with its supports and loads, and the
/// initial configuration and velocity (docs/SCENARIOS.md says what each key means).
///
///     auto cable = aancf_run::make_problem<Element>(s);          // mesh, section, gravity, supports, loads
///     Eigen::VectorXd q0 = aancf_run::initial_configuration(s, cable);
///     cable.check_model(0.0, q0);
#include <Eigen/Core>

#include <aancf/assembly/cable_problem.hpp>
#include <aancf/integrator/hht_index3.hpp>
#include <aancf/mesh/line_mesh.hpp>
#include <aancf/model/constraints.hpp>
#include <aancf/model/loads.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "scenario.hpp"

namespace aancf_run {

/// The initial mesh: uniform on [0, length] with cable.elements, or through cable.nodes.
inline aancf::line_mesh<double> initial_mesh(const scenario& s) {
    if (!s.cable.nodes.empty()) return aancf::line_mesh<double>(s.cable.nodes);
    return aancf::line_mesh<double>(s.cable.length, s.cable.elements);
}

/// The initial configuration on `mesh`: straight from cable.start along cable.direction, stretched uniformly,
/// r(s) = start + s (1 + stretch) d, r_x = (1 + stretch) d.
inline Eigen::VectorXd initial_configuration(const scenario& s, const aancf::line_mesh<double>& mesh) {
    const double lambda = 1 + s.cable.stretch;
    Eigen::VectorXd q(4 * mesh.node_count());
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        const double sj = mesh.node_at(j).s;
        q.segment<2>(4 * j) = s.cable.start + (lambda == 1 ? sj : sj * lambda) * s.cable.direction;
        q.segment<2>(4 * j + 2) = lambda * s.cable.direction;
    }
    return q;
}
template <class Problem>
Eigen::VectorXd initial_configuration(const scenario& s, const Problem& cable) {
    return initial_configuration(s, cable.mesh());
}

/// The initial velocity: uniform, or the piecewise-linear table of rows [s, v_x, v_y] (held beyond its ends),
/// with the slope rates its derivative d v / d s: at a row between two pieces the mean of their slopes, at the
/// first and the last row the slope of the piece inside the table, beyond the table 0.
template <class Problem>
Eigen::VectorXd initial_velocity(const scenario& s, const Problem& cable) {
    const auto& mesh = cable.mesh();
    Eigen::VectorXd v = Eigen::VectorXd::Zero(cable.dofs());
    const auto& table = s.cable.velocity_table;
    const auto row = [&](std::size_t k) { return Eigen::Vector2d(table[k][1], table[k][2]); };
    const auto slope_of = [&](std::size_t k) {  // of the piece [row k, row k + 1]
        return Eigen::Vector2d((row(k + 1) - row(k)) / (table[k + 1][0] - table[k][0]));
    };
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        if (table.empty()) {
            v.segment<2>(4 * j) = s.cable.initial_velocity;
            continue;
        }
        const double sj = mesh.node_at(j).s;
        const std::size_t last = table.size() - 1;
        if (sj <= table.front()[0] || sj >= table.back()[0] || last == 0) {
            const bool before = sj <= table.front()[0];
            v.segment<2>(4 * j) = before ? row(0) : row(last);
            if (last > 0 && sj == table.front()[0]) v.segment<2>(4 * j + 2) = slope_of(0);
            if (last > 0 && sj == table.back()[0]) v.segment<2>(4 * j + 2) = slope_of(last - 1);
            continue;
        }
        std::size_t k = 0;
        while (table[k + 1][0] < sj) ++k;  // sj in (s_k, s_k+1]
        const double w = (sj - table[k][0]) / (table[k + 1][0] - table[k][0]);
        v.segment<2>(4 * j) = (1 - w) * row(k) + w * row(k + 1);
        v.segment<2>(4 * j + 2) = table[k + 1][0] == sj ? Eigen::Vector2d((slope_of(k) + slope_of(k + 1)) / 2) : slope_of(k);
    }
    return v;
}

/// The cable of the scenario on its initial mesh, with gravity, supports and loads. The supports hold their
/// nodes where the initial configuration puts them.
template <class Element>
aancf::cable_problem<Element> make_problem(const scenario& s) {
    const auto& c = s.cable;
    aancf::cable_problem<Element> cable(initial_mesh(s), c.properties,
                                        aancf::quadrature_orders{c.axial_points, c.bending_points}, s.gravity);
    const Eigen::VectorXd q0 = initial_configuration(s, cable);
    for (const auto& support : s.supports) {
        const std::size_t id = cable.node_id_at(support.at.where);
        const std::size_t j = *cable.mesh().index_of(id);
        const Eigen::Vector2d r = q0.segment<2>(4 * j), slope = q0.segment<2>(4 * j + 2);
        if (support.type == "pinned")
            cable.add_constraint(aancf::pinned_node<double>(id, r));
        else if (support.type == "clamped")
            cable.add_constraint(aancf::clamped_node<double>(id, r, slope));
        else if (support.type == "fixed")
            cable.add_constraint(aancf::fixed_node<double>(id, r, slope));
        else if (support.type == "prescribed")
            cable.add_constraint(aancf::prescribed_coordinate<double>(
                id, support.coordinate, q0(4 * Eigen::Index(j) + static_cast<int>(support.coordinate)), support.motion));
        else
            cable.add_constraint(aancf::slider_node<double>(
                id, support.coordinate, q0(4 * Eigen::Index(j) + static_cast<int>(support.coordinate))));
    }
    for (const auto& load : s.loads) {
        if (load.type == "point_mass") {
            cable.add_point_mass({cable.node_id_at(load.at.where), load.mass});
        } else if (load.type == "point_force") {
            const std::size_t id = cable.node_id_at(load.at.where);
            cable.add_point_force(load.frame == "follower" ? aancf::follower_force<double>(id, load.force, load.time)
                                                           : aancf::dead_force<double>(id, load.force, load.time));
        } else {
            cable.add_distributed_load(aancf::distributed_load<double>{load.intensity, load.start, load.end, load.time});
        }
    }
    return cable;
}

/// The force in the cable at x of an element with coordinates e, positive in tension [N]: T = dW/d|r_x| of the
/// axial energy W = EA eps^2 / 2, so EA eps for the engineering strain and EA eps |r_x| for the Green strain
/// (the force that balances the loads).
template <class Element, class Coordinates>
double axial_force(const Element& element, const aancf::cable_properties<double>& properties, const Coordinates& e,
                   double x) {
    const double eps = element.axial_strain_at(e, x);
    if constexpr (std::is_same_v<typename Element::axial_strain, aancf::green_lagrange_strain>)
        return properties.EA * eps * element.slope(e, x).norm();
    else
        return properties.EA * eps;
}

/// The bending moment at x of an element [N m]: M = dW/d(theta') of the bending energy W = EI kappa^2 / 2, theta'
/// the rate of the tangent's angle per reference length: EI kappa for the material curvature (kappa = theta'),
/// EI kappa / |r_x| for the geometric one (kappa = theta' / |r_x|).
template <class Element, class Coordinates>
double bending_moment(const Element& element, const aancf::cable_properties<double>& properties, const Coordinates& e,
                      double x) {
    const double kappa = element.curvature(e, x);
    if constexpr (std::is_same_v<typename Element::curvature_measure, aancf::geometric_curvature>)
        return properties.EI * kappa / element.slope(e, x).norm();
    else
        return properties.EI * kappa;
}

}  // namespace aancf_run
