#pragma once
/// @file buoyancy.hpp
/// Buoyancy as a line load (line_load.hpp), THEORY.md section 10.2: per unit reference length
///     f = rho_w |g| A_h up    where the point is below the free surface (h < h_s), 0 above,
/// A_h = pi d_h^2 / 4 with d_h the hydrodynamic (volume-equivalent) diameter, the volume per unit reference
/// length as MoorDyn takes it (the stretch does not change it). A conservative load of potential
///     V = rho_w |g| A_h (h_s - h)  below the surface, 0 above
/// (continuous at the surface; zero stiffness). It is evaluated per quadrature point, so that an element that
/// crosses the surface is integrated as partly submerged; its force then changes by w_k rho_w |g| A_h L when a
/// Gauss point (weight w_k) crosses the surface.
///
///     aancf::water<double, 2> sea(1025.0, {0.0, -9.81});
///     cable.add_line_load(aancf::buoyancy<double, 2>(sea, 0.0766));
#include <Eigen/Core>

#include "aancf/loads/line_load.hpp"
#include "aancf/loads/water.hpp"
#include "aancf/validation.hpp"

namespace aancf {

template <class Scalar = double, int Dim = 2>
class buoyancy {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;

    /// The buoyancy in `fluid` of a cable of hydrodynamic diameter d_h [m] > 0.
    buoyancy(const water<Scalar, Dim>& fluid, Scalar hydrodynamic_diameter)
        : up_(fluid.up()), surface_(fluid.surface()) {
        require_positive(hydrodynamic_diameter, "buoyancy", "hydrodynamic diameter", "m");
        const Scalar area = Scalar(EIGEN_PI) * hydrodynamic_diameter * hydrodynamic_diameter / 4;
        weight_of_water_ = fluid.density() * fluid.gravity_magnitude() * area;
    }

    /// rho_w |g| A_h [N/m], the force per unit length where submerged.
    Scalar force_per_length() const { return weight_of_water_; }

    // --- the line-load requirements ---------------------------------------------------------------
    void force(const cable_point<Scalar, Dim>& p, line_force<Scalar, Dim>& f) const {
        if (submerged(p))
            f.position = weight_of_water_ * up_;
        else
            f.position.setZero();
        f.slope.setZero();
    }
    /// V = rho_w |g| A_h (h_s - h) below the surface, 0 above [J/m].
    Scalar potential(const cable_point<Scalar, Dim>& p) const {
        return submerged(p) ? weight_of_water_ * (surface_ - up_.dot(p.r)) : Scalar(0);
    }

private:
    bool submerged(const cable_point<Scalar, Dim>& p) const { return up_.dot(p.r) < surface_; }
    space_vector up_;
    Scalar surface_;
    Scalar weight_of_water_ = 0;
};

}  // namespace aancf
