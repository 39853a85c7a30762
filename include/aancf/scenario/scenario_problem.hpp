#pragma once
/// @file scenario_problem.hpp
/// A scenario (scenario.hpp) as the library's objects: the cable_problem with its supports and loads, and the
/// initial configuration and velocity (docs/SCENARIOS.md says what each key means).
///
///     auto cable = aancf::scenarios::make_problem<Element>(s);          // mesh, section, gravity, supports, loads
///     Eigen::VectorXd q0 = aancf::scenarios::initial_configuration(s, cable);
///     cable.check_model(0.0, q0);
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/assembly/cable_problem.hpp"
#include "aancf/loads/added_mass.hpp"
#include "aancf/loads/buoyancy.hpp"
#include "aancf/loads/morison_drag.hpp"
#include "aancf/loads/obstacle_contact.hpp"
#include "aancf/loads/seabed_contact.hpp"
#include "aancf/loads/water.hpp"
#include "aancf/mesh/line_mesh.hpp"
#include "aancf/model/constraints.hpp"
#include "aancf/model/loads.hpp"
#include "aancf/scenario/initial_shape.hpp"
#include "aancf/scenario/scenario.hpp"

namespace aancf::scenarios {

/// The initial mesh: uniform on [0, length] with cable.elements, or through cable.nodes.
inline aancf::line_mesh<double> initial_mesh(const scenario& s) {
    if (!s.cable.nodes.empty()) return aancf::line_mesh<double>(s.cable.nodes);
    return aancf::line_mesh<double>(s.cable.length, s.cable.elements);
}

/// The initial configuration on `mesh` of a Dim-dimensional cable (cable.dim): straight from cable.start along
/// cable.direction, stretched uniformly, r(s) = start + s (1 + stretch) d, r_x = (1 + stretch) d; or on the
/// catenary of initial_shape = "catenary"; or on the spline through the rows of initial_shape = [[s, x, y], ...].
template <int Dim = 2>
Eigen::VectorXd initial_configuration(const scenario& s, const aancf::line_mesh<double>& mesh) {
    if (s.cable.initial_shape == "catenary") {  // on the elastic catenary to cable.to (initial_shape.hpp)
        const auto [shape, plane] = initial_catenary<Dim>(s);
        return aancf::catenary_nodal_coordinates(shape, plane, mesh);
    }
    if (s.cable.initial_shape == "rows")  // on the cubic spline through the rows (spline_shape.hpp)
        return aancf::spline_nodal_coordinates(initial_spline<Dim>(s), mesh);
    const double lambda = 1 + s.cable.stretch;
    const Eigen::Matrix<double, Dim, 1> start = s.cable.start.head<Dim>(), d = s.cable.direction.head<Dim>();
    Eigen::VectorXd q(2 * Dim * mesh.node_count());
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        const double sj = mesh.node_at(j).s;
        q.segment<Dim>(2 * Dim * j) = start + (lambda == 1 ? sj : sj * lambda) * d;
        q.segment<Dim>(2 * Dim * j + Dim) = lambda * d;
    }
    return q;
}
template <class Problem>
Eigen::VectorXd initial_configuration(const scenario& s, const Problem& cable) {
    return initial_configuration<Problem::dim>(s, cable.mesh());
}

/// The initial velocity: uniform, or the piecewise-linear table of rows [s, v_x, v_y(, v_z)] (held beyond its
/// ends), with the slope rates its derivative d v / d s: at a row between two pieces the mean of their slopes, at
/// the first and the last row the slope of the piece inside the table, beyond the table 0.
template <class Problem>
Eigen::VectorXd initial_velocity(const scenario& s, const Problem& cable) {
    constexpr int dim = Problem::dim, n = Problem::node_dofs;
    using vector = Eigen::Matrix<double, dim, 1>;
    const auto& mesh = cable.mesh();
    Eigen::VectorXd v = Eigen::VectorXd::Zero(cable.dofs());
    const auto& table = s.cable.velocity_table;
    const auto row = [&](std::size_t k) {
        return vector(Eigen::Vector3d(table[k][1], table[k][2], table[k][3]).head<dim>());
    };
    const auto slope_of = [&](std::size_t k) {  // of the piece [row k, row k + 1]
        return vector((row(k + 1) - row(k)) / (table[k + 1][0] - table[k][0]));
    };
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        if (table.empty()) {
            v.segment<dim>(n * j) = s.cable.initial_velocity.head<dim>();
            continue;
        }
        const double sj = mesh.node_at(j).s;
        const std::size_t last = table.size() - 1;
        if (sj <= table.front()[0] || sj >= table.back()[0] || last == 0) {
            const bool before = sj <= table.front()[0];
            v.segment<dim>(n * j) = before ? row(0) : row(last);
            if (last > 0 && sj == table.front()[0]) v.segment<dim>(n * j + dim) = slope_of(0);
            if (last > 0 && sj == table.back()[0]) v.segment<dim>(n * j + dim) = slope_of(last - 1);
            continue;
        }
        std::size_t k = 0;
        while (table[k + 1][0] < sj) ++k;  // sj in (s_k, s_k+1]
        const double w = (sj - table[k][0]) / (table[k + 1][0] - table[k][0]);
        v.segment<dim>(n * j) = (1 - w) * row(k) + w * row(k + 1);
        v.segment<dim>(n * j + dim) = table[k + 1][0] == sj ? vector((slope_of(k) + slope_of(k + 1)) / 2) : slope_of(k);
    }
    return v;
}

/// The scenario's [water] as the library's water (THEORY.md section 10.1): density, gravity, surface and the
/// uniform or piecewise-linear current, in Dim dimensions (the scenario has a [water] table).
template <int Dim>
aancf::water<double, Dim> scenario_water(const scenario& s) {
    using vector = Eigen::Matrix<double, Dim, 1>;
    auto current = aancf::water_current<double, Dim>::uniform(s.water.current.head<Dim>());
    if (!s.water.current_table.empty()) {
        std::vector<typename aancf::water_current<double, Dim>::row> rows;
        for (const auto& r : s.water.current_table) rows.push_back({r[0], Eigen::Map<const vector>(r.data() + 1)});
        current = aancf::water_current<double, Dim>::piecewise_linear(std::move(rows));
    }
    return {s.water.density, vector(s.gravity.head<Dim>()), s.water.surface, std::move(current)};
}

/// The scenario's [seabed] as the library's seabed (THEORY.md section 10.4), in Dim dimensions (it has one).
template <int Dim>
aancf::seabed<double, Dim> scenario_seabed(const scenario& s) {
    const auto& b = s.seabed;
    return {Eigen::Matrix<double, Dim, 1>(s.gravity.head<Dim>()),
            b.height,
            b.stiffness,
            b.damping,
            b.friction_axial,
            b.friction_lateral,
            b.friction_velocity};
}

/// The scenario's k-th [[obstacle]] (k from 0, in file order) as the library's rigid obstacle (THEORY.md section
/// 11), in Dim dimensions: in the plane the circle about z, in space the cylinder about its axis.
template <int Dim>
aancf::rigid_obstacle<double, Dim> scenario_obstacle(const scenario& s, std::size_t k) {
    const obstacle_spec& o = s.obstacles.at(k);
    std::array<aancf::time_function<double>, Dim> center;
    for (std::size_t i = 0; i < std::size_t(Dim); ++i) center[i] = o.center[i];
    if constexpr (Dim == 3)
        return {center, o.radius, o.stiffness, o.damping, o.friction, o.friction_velocity, o.angular_velocity, o.axis};
    else
        return {center, o.radius, o.stiffness, o.damping, o.friction, o.friction_velocity, o.angular_velocity};
}

/// The scenario's water (buoyancy, and Morison drag and added mass where cable.drag_* and added_mass_* are given)
/// and seabed (contact and friction) as the line loads of THEORY.md section 10, and its obstacles (contact and
/// friction, THEORY.md section 11), added to `cable`.
template <class Problem>
void add_environment(const scenario& s, Problem& cable) {
    constexpr int dim = Problem::dim;
    const auto& c = s.cable;
    if (s.water.given) {
        const aancf::water<double, dim> fluid = scenario_water<dim>(s);
        cable.add_line_load(aancf::buoyancy<double, dim>(fluid, c.diameter_hydro));
        if (c.drag_normal > 0 || c.drag_axial > 0)
            cable.add_line_load(aancf::morison_drag<double, dim>(fluid, c.diameter_hydro, c.drag_normal, c.drag_axial));
        if (c.added_mass_normal > 0 || c.added_mass_axial > 0)
            cable.add_line_load(
                aancf::added_mass<double, dim>(fluid, c.diameter_hydro, c.added_mass_normal, c.added_mass_axial));
    }
    if (s.seabed.given) aancf::add_seabed_contact(cable, scenario_seabed<dim>(s), c.diameter_hydro);
    for (std::size_t k = 0; k < s.obstacles.size(); ++k)
        aancf::add_obstacle_contact(cable, scenario_obstacle<dim>(s, k), c.diameter_hydro);
}

/// The cable of the scenario on its initial mesh, with gravity, supports and loads. The supports hold their
/// nodes where the initial configuration puts them. Element is planar or spatial as cable.dim says (a scenario
/// of the other dimension is refused: std::invalid_argument).
template <class Element>
aancf::cable_problem<Element> make_problem(const scenario& s) {
    using problem = aancf::cable_problem<Element>;
    constexpr int dim = problem::dim, n = problem::node_dofs;
    using vector = Eigen::Matrix<double, dim, 1>;
    const auto& c = s.cable;
    if (c.dim != dim)
        throw std::invalid_argument("aancf: a scenario of cable.dim = " + std::to_string(c.dim) + " on a " +
                                    std::to_string(dim) + "D element");
    problem cable(initial_mesh(s), c.properties, aancf::quadrature_orders{c.axial_points, c.bending_points},
                  vector(s.gravity.head<dim>()));
    const Eigen::VectorXd q0 = initial_configuration(s, cable);
    for (const auto& support : s.supports) {
        const std::size_t id = cable.node_id_at(support.at.where);
        const std::size_t j = *cable.mesh().index_of(id);
        const vector r = q0.segment<dim>(n * j), slope = q0.segment<dim>(n * j + dim);
        const auto coordinate = [&] {
            return q0(n * Eigen::Index(j) + aancf::coordinate_index<dim>(support.coordinate));
        };
        if (support.type == "pinned" || support.type == "winch")  // a winch holds its exit point
            cable.add_constraint(aancf::pinned_node<double, dim>(id, r));
        else if (support.type == "clamped")
            cable.add_constraint(aancf::clamped_node<double, dim>(id, r, slope));
        else if (support.type == "fixed")
            cable.add_constraint(aancf::fixed_node<double, dim>(id, r, slope));
        else if (support.type == "prescribed")
            cable.add_constraint(
                aancf::prescribed_coordinate<double, dim>(id, support.coordinate, coordinate(), support.motion));
        else
            cable.add_constraint(aancf::slider_node<double, dim>(id, support.coordinate, coordinate()));
    }
    for (const auto& load : s.loads) {
        if (load.type == "point_mass") {
            cable.add_point_mass({cable.node_id_at(load.at.where), load.mass});
        } else if (load.type == "point_force") {
            const std::size_t id = cable.node_id_at(load.at.where);
            if constexpr (dim == 2) {
                cable.add_point_force(load.frame == "follower"
                                          ? aancf::follower_force<double>(id, load.force.head<2>(), load.time)
                                          : aancf::dead_force<double, 2>(id, load.force.head<2>(), load.time));
            } else {  // the reader refuses a follower force in space
                cable.add_point_force(aancf::dead_force<double, 3>(id, load.force, load.time));
            }
        } else {
            cable.add_distributed_load(aancf::distributed_load<double, dim>{vector(load.intensity.head<dim>()),
                                                                            load.start, load.end, load.time});
        }
    }
    add_environment(s, cable);
    for (const auto& support : s.supports)
        if (support.type == "winch") {  // THEORY.md section 11.3
            aancf::winch<double> w;
            w.at = support.at.where == "start" ? aancf::cable_end::start : aancf::cable_end::end;
            w.rate = support.rate;
            w.min_length = support.min_length;
            w.element_length = support.element_length;
            w.tension = support.tension;  // THEORY.md section 11.6
            w.max_rate = support.max_rate;
            w.tension_tolerance = support.tension_tolerance;
            cable.set_winch(w);
        }
    return cable;
}

/// The size of the element's bending measure at x [1/m]: kappa in the plane (signed), |kappa| in space.
template <class Element, class Coordinates>
double curvature_magnitude(const Element& element, const Coordinates& e, double x) {
    const auto kappa = element.curvature(e, x);
    if constexpr (std::is_arithmetic_v<std::decay_t<decltype(kappa)>>)
        return kappa;
    else
        return kappa.norm();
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

/// The bending moment at x of an element [N m] (in space its size, EI |kappa| or EI |kappa| / |r_x|): M = dW/d(theta')
/// of the bending energy W = EI kappa^2 / 2, theta'
/// the rate of the tangent's angle per reference length: EI kappa for the material curvature (kappa = theta'),
/// EI kappa / |r_x| for the geometric one (kappa = theta' / |r_x|).
template <class Element, class Coordinates>
double bending_moment(const Element& element, const aancf::cable_properties<double>& properties, const Coordinates& e,
                      double x) {
    const double kappa = curvature_magnitude(element, e, x);
    if constexpr (std::is_same_v<typename Element::curvature_measure, aancf::geometric_curvature>)
        return properties.EI * kappa / element.slope(e, x).norm();
    else
        return properties.EI * kappa;
}

}  // namespace aancf::scenarios
