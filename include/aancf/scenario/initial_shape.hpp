#pragma once
/// @file initial_shape.hpp
/// The scenario's initial shape `initial_shape = "catenary"` (docs/SCENARIOS.md): the elastic catenary of
/// THEORY.md section 10.5 from cable.start to cable.to in the vertical plane through them, of the cable's length
/// and axial stiffness and its weight in the fluid per length, (rhoA - rho_w A_h) |g| in [water], rhoA |g|
/// without; laid on the bed where it meets it when the scenario has a [seabed] (the closed form's frictionless
/// bed at the start's height), hanging freely otherwise.
#include <Eigen/Core>

#include <cmath>
#include <utility>

#include "aancf/model/catenary.hpp"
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

}  // namespace aancf::scenarios
