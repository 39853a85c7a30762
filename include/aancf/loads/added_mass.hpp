#pragma once
/// @file added_mass.hpp
/// The added mass of the water as a line load with a mass (line_load.hpp: mass()), THEORY.md section 10.6, in
/// MoorDyn's convention: per unit reference length, below the free surface (h < h_s, per quadrature point),
///     Ma = rho_w A_h (C_an (I - t t^T) + C_at t t^T),   t = r_x/|r_x|,   A_h = pi d_h^2/4,
/// on the acceleration of the position, zero above the surface. The problem's mass matrix becomes
/// M(q) = M_cable + Int S^T Ma(t(q)) S ds (cable_problem::has_configuration_mass). The load has no force; its
/// mass_power() is -1/2 r_dot^T (dMa/dt) r_dot = rho_w A_h (C_an - C_at) (r_dot . t) (r_dot . t_dot), with
/// t_dot = (I - t t^T) r_x_dot/|r_x|: the power the rotation of the tangent takes out of T = 1/2 q_dot^T M(q)
/// q_dot (zero where C_an = C_at, an isotropic, constant mass).
///
///     aancf::water<double, 2> sea(1025.0, {0.0, -9.81});
///     cable.add_line_load(aancf::added_mass<double, 2>(sea, 0.0766, 1.0, 0.0));   // C_an = 1, C_at = 0
#include <Eigen/Core>

#include "aancf/loads/line_load.hpp"
#include "aancf/loads/water.hpp"
#include "aancf/validation.hpp"

namespace aancf {

template <class Scalar = double, int Dim = 2>
class added_mass {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    using space_matrix = Eigen::Matrix<Scalar, Dim, Dim>;

    /// The added mass in `fluid` of a cable of hydrodynamic diameter d_h [m] > 0 with the normal and axial
    /// added-mass coefficients C_an and C_at, both >= 0.
    added_mass(const water<Scalar, Dim>& fluid, Scalar hydrodynamic_diameter, Scalar added_mass_normal,
               Scalar added_mass_axial)
        : up_(fluid.up()), surface_(fluid.surface()) {
        require_positive(hydrodynamic_diameter, "added_mass", "hydrodynamic diameter", "m");
        require_non_negative(added_mass_normal, "added_mass", "added_mass_normal (C_an)");
        require_non_negative(added_mass_axial, "added_mass", "added_mass_axial (C_at)");
        const Scalar displaced = fluid.density() * Scalar(EIGEN_PI) * hydrodynamic_diameter * hydrodynamic_diameter / 4;
        normal_ = displaced * added_mass_normal;
        axial_ = displaced * added_mass_axial;
    }

    /// rho_w A_h C_an [kg/m], the added mass across the cable.
    Scalar normal_mass() const { return normal_; }
    /// rho_w A_h C_at [kg/m], the added mass along it.
    Scalar axial_mass() const { return axial_; }

    // --- the line-load requirements (a mass, no force) ---------------------------------------------
    /// Ma = m_n I + (m_t - m_n) t t^T below the surface, 0 above [kg/m].
    void mass(const cable_point<Scalar, Dim>& p, line_mass<Scalar, Dim>& Ma) const {
        if (!submerged(p)) {
            Ma.setZero();
            return;
        }
        const space_vector t = p.r_x / p.r_x.norm();
        Ma = (axial_ - normal_) * (t * t.transpose());
        Ma.diagonal().array() += normal_;
    }
    /// -1/2 r_dot^T (dMa/dt) r_dot = (m_n - m_t) (r_dot . t) (r_dot . t_dot) [W/m] below the surface, 0 above.
    Scalar mass_power(const cable_point<Scalar, Dim>& p) const {
        if (!submerged(p)) return 0;
        const Scalar stretch = p.r_x.norm();
        const space_vector t = p.r_x / stretch;
        const space_vector t_dot = (p.r_x_dot - t * t.dot(p.r_x_dot)) / stretch;
        return (normal_ - axial_) * p.r_dot.dot(t) * p.r_dot.dot(t_dot);
    }
    /// 5 Gauss points, as the drag: S^T Ma S is of degree 6 where t is constant along the element (a straight
    /// element, which 4 points integrate exactly); on a bent one t t^T varies, and 5 points integrate exactly its
    /// part up to degree 3 in s (degree 9 in all), so the error is of the order of the tangent's rotation over
    /// the element to the fourth power (THEORY.md section 10.6).
    int quadrature_points() const { return 5; }

private:
    bool submerged(const cable_point<Scalar, Dim>& p) const { return up_.dot(p.r) < surface_; }
    space_vector up_;
    Scalar surface_;
    Scalar normal_ = 0, axial_ = 0;
};

}  // namespace aancf
