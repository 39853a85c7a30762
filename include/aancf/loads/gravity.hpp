#pragma once
/// @file gravity.hpp
/// Gravity on the cable as a line load (line_load.hpp): the weight rho A g per unit reference length, a dead
/// load whose consistent element force is the element's own gravity_force(g), rho A L [1/2, L/12, 1/2, -L/12]
/// (x) g for the cubic (exact), which cable_problem computes once per mesh (set_gravity). The point masses'
/// weights m g join it there (point_loads.hpp).
#include <Eigen/Core>

#include "aancf/loads/line_load.hpp"

namespace aancf {

/// The weight of a cable of mass per length `mass_per_length` [kg/m] in the gravitational acceleration g [m/s^2].
template <class Scalar = double, int Dim = 2>
struct gravity_load {
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    space_vector g = space_vector::Zero();
    Scalar mass_per_length = 0;

    /// f = rho A g on the position, nothing on the slope.
    void force(const cable_point<Scalar, Dim>&, line_force<Scalar, Dim>& f) const {
        f.position = mass_per_length * g;
        f.slope.setZero();
    }
    /// V = -rho A g . r [J/m]: zero at y = 0 for gravity along -y.
    Scalar potential(const cable_point<Scalar, Dim>& p) const { return -mass_per_length * g.dot(p.r); }
    /// The element's exact consistent weight (the Element's gravity_force, which knows its own rho A).
    template <class Element, class Out>
    void add_reference_force(const Element& element, Scalar /*start*/, Scalar /*length*/, Out&& Qe) const {
        Qe += element.gravity_force(g);
    }
};

}  // namespace aancf
