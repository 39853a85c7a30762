#pragma once
/// @file initial_shape.hpp
/// The scenario's initial shapes (docs/SCENARIOS.md): `initial_shape = "catenary"`, the elastic catenary of
/// THEORY.md section 10.5 from cable.start to cable.to in the vertical plane through them, of the cable's length
/// and axial stiffness and its weight in the fluid per length, (rhoA - rho_w A_h) |g| in [water], rhoA |g|
/// without; laid on the bed where it meets it when the scenario has a [seabed] (the closed form's frictionless
/// bed at the start's height), hanging freely otherwise. `initial_shape = [[s, x, y], ...]`, the not-a-knot cubic
/// spline through the rows (spline_shape.hpp).
#include <Eigen/Core>

#include <cmath>
#include <utility>
#include <vector>

#include "aancf/model/catenary.hpp"
#include "aancf/model/spline_shape.hpp"
#include "aancf/scenario/scenario.hpp"

namespace aancf::scenarios {

/// The catenary and its plane in Dim dimensions; throws std::invalid_argument if there is none (a `to` farther
/// than the cable reaches, straight above the start, a line that would double back on the bed).
template <int Dim>
std::pair<aancf::elastic_catenary<double>, aancf::catenary_plane<double, Dim>> initial_catenary(const scenario& s) {
    using vector = Eigen::Matrix<double, Dim, 1>;
    const auto& c = s.cable;
    const double pi = 3.14159265358979323846;
    const double buoyancy = s.water.given ? s.water.density * pi * c.diameter_hydro * c.diameter_hydro / 4 : 0.0;
    aancf::catenary_line<double> line;
    line.length = c.length;
    line.axial_stiffness = c.properties.EA;
    line.weight_per_length = (c.properties.rhoA - buoyancy) * s.gravity.norm();
    line.on_seabed = s.seabed.given;
    const aancf::catenary_plane<double, Dim> plane(vector(c.start.head<Dim>()), vector(c.to.head<Dim>()),
                                                   vector(s.gravity.head<Dim>()));
    return {aancf::elastic_catenary<double>(line, plane.span(), plane.height()), plane};
}

/// The spline through cable.shape_rows in Dim dimensions (the reader has checked them: at least 2, s ascending
/// from 0 to the cable's length, finite).
template <int Dim>
aancf::cubic_spline_curve<double, Dim> initial_spline(const scenario& s) {
    const auto& rows = s.cable.shape_rows;
    std::vector<double> parameters(rows.size());
    Eigen::Matrix<double, Dim, Eigen::Dynamic> points(Dim, static_cast<Eigen::Index>(rows.size()));
    for (std::size_t k = 0; k < rows.size(); ++k) {
        parameters[k] = rows[k][0];
        for (int i = 0; i < Dim; ++i) points(i, static_cast<Eigen::Index>(k)) = rows[k][std::size_t(i) + 1];
    }
    return aancf::cubic_spline_curve<double, Dim>(std::move(parameters), std::move(points));
}

}  // namespace aancf::scenarios
