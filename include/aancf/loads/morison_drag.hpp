#pragma once
/// @file morison_drag.hpp
/// The quadratic (Morison) drag of the water on the cable as a line load (line_load.hpp), THEORY.md section
/// 10.3, in MoorDyn's convention (per unit reference length, on the velocity relative to the current, split
/// along the unit tangent t = r_x/|r_x|):
///     v_r = U(h) - r_dot,  v_rt = (v_r . t) t,  v_rn = v_r - v_rt,
///     f = 1/2 rho_w d_h C_dn |v_rn| v_rn + 1/2 rho_w (pi d_h) C_dt |v_rt| v_rt,
/// below the free surface (h < h_s), zero above, at each quadrature point. It depends on the velocity (its
/// damping D = -df/dr_dot), on the slope through t and on the position through the current's gradient dU/dh
/// (its stiffness K = -df/d(r, r_x)), both exact (section 10.3); it has no potential. dissipated_power() is
/// -f . r_dot, the power it takes out of the cable: the fluid's dissipation f . v_r >= 0
/// (fluid_dissipation()) less the power f . U with which a current drives the cable, so it can be negative in
/// a current and is the fluid's dissipation in still water.
///
///     aancf::water<double, 2> sea(1025.0, {0.0, -9.81});
///     cable.add_line_load(aancf::morison_drag<double, 2>(sea, 0.0766, 1.2, 0.05));
#include <Eigen/Core>
#include <cmath>

#include "aancf/loads/line_load.hpp"
#include "aancf/loads/water.hpp"
#include "aancf/validation.hpp"

namespace aancf {

template <class Scalar = double, int Dim = 2>
class morison_drag {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    using space_matrix = Eigen::Matrix<Scalar, Dim, Dim>;

    /// The drag in `fluid` on a cable of hydrodynamic diameter d_h [m] > 0 with the normal and axial drag
    /// coefficients C_dn (on d_h) and C_dt (on pi d_h), both >= 0.
    morison_drag(const water<Scalar, Dim>& fluid, Scalar hydrodynamic_diameter, Scalar drag_normal, Scalar drag_axial)
        : fluid_(fluid) {
        require_positive(hydrodynamic_diameter, "morison_drag", "hydrodynamic diameter", "m");
        require_non_negative(drag_normal, "morison_drag", "drag_normal (C_dn)");
        require_non_negative(drag_axial, "morison_drag", "drag_axial (C_dt)");
        normal_ = fluid.density() * hydrodynamic_diameter * drag_normal / 2;
        axial_ = fluid.density() * Scalar(EIGEN_PI) * hydrodynamic_diameter * drag_axial / 2;
    }

    /// 1/2 rho_w d_h C_dn [kg/m^2], the factor of |v_rn| v_rn.
    Scalar normal_factor() const { return normal_; }
    /// 1/2 rho_w pi d_h C_dt [kg/m^2], the factor of |v_rt| v_rt.
    Scalar axial_factor() const { return axial_; }

    // --- the line-load requirements ---------------------------------------------------------------
    void force(const cable_point<Scalar, Dim>& p, line_force<Scalar, Dim>& f) const {
        f.slope.setZero();
        if (!fluid_.submerged(p.r)) {
            f.position.setZero();
            return;
        }
        const kinematics k(*this, p);
        f.position = normal_ * k.vn.norm() * k.vn + axial_ * std::abs(k.a) * k.a * k.t;
    }
    /// D = -df/dr_dot = df/dv_r = c_n G(v_rn) (I - t t^T) + 2 c_t |a| t t^T, G(w) = |w| I + w w^T/|w|.
    void damping(const cable_point<Scalar, Dim>& p, line_tangent<Scalar, Dim>& D) const {
        D.setZero();
        if (!fluid_.submerged(p.r)) return;
        const kinematics k(*this, p);
        D.template topLeftCorner<Dim, Dim>() = relative_velocity_jacobian(k);
    }
    /// K = -df/d(r, r_x): through U(h) on the position, -df/dv_r dU/dh up^T, and through t on the slope,
    /// -df/dt (I - t t^T)/|r_x| (THEORY.md section 10.3).
    void stiffness(const cable_point<Scalar, Dim>& p, line_tangent<Scalar, Dim>& K) const {
        K.setZero();
        if (!fluid_.submerged(p.r)) return;
        const kinematics k(*this, p);
        const space_vector& up = fluid_.up();
        K.template topLeftCorner<Dim, Dim>() =
            -relative_velocity_jacobian(k) * fluid_.current().gradient(up.dot(p.r)) * up.transpose();
        const space_matrix I = space_matrix::Identity();
        const space_matrix projector = I - k.t * k.t.transpose();
        const Scalar speed_n = k.vn.norm();
        space_matrix G = speed_n * I;
        if (speed_n > 0) G += k.vn * k.vn.transpose() / speed_n;
        // df/dt for a variation of t (v_rn = v_r - (v_r . t) t, a = v_r . t)
        const space_matrix df_dt = -normal_ * G * (k.t * k.vr.transpose() + k.a * I) +
                                   axial_ * std::abs(k.a) * (2 * k.t * k.vr.transpose() + k.a * I);
        K.template topRightCorner<Dim, Dim>() = -df_dt * projector / p.r_x.norm();
    }
    /// -f . r_dot [W/m], the power the drag takes out of the cable (negative where a current drives it).
    Scalar dissipated_power(const cable_point<Scalar, Dim>& p) const {
        line_force<Scalar, Dim> f;
        force(p, f);
        return -f.position.dot(p.r_dot);
    }
    /// f . v_r = c_n |v_rn|^3 + c_t |v_rt|^3 >= 0 [W/m], what the fluid dissipates.
    Scalar fluid_dissipation(const cable_point<Scalar, Dim>& p) const {
        if (!fluid_.submerged(p.r)) return 0;
        const kinematics k(*this, p);
        return normal_ * std::pow(k.vn.norm(), 3) + axial_ * std::pow(std::abs(k.a), 3);
    }
    /// 5 Gauss points: |w| w is not a polynomial in the element's coordinates; where v_rn keeps its direction
    /// along the element (a straight element in still water) it is, of degree 6 with the cubic velocity, and
    /// 5 points integrate its product with the cubic shapes (degree 9) exactly.
    int quadrature_points() const { return 5; }

private:
    struct kinematics {
        space_vector t, vr, vn;
        Scalar a;
        kinematics(const morison_drag& drag, const cable_point<Scalar, Dim>& p) {
            t = p.r_x / p.r_x.norm();
            vr = drag.fluid_.current().at(drag.fluid_.up().dot(p.r)) - p.r_dot;
            a = vr.dot(t);
            vn = vr - a * t;
        }
    };
    /// df/dv_r.
    space_matrix relative_velocity_jacobian(const kinematics& k) const {
        const space_matrix I = space_matrix::Identity();
        const Scalar speed_n = k.vn.norm();
        space_matrix J = normal_ * speed_n * (I - k.t * k.t.transpose());
        if (speed_n > 0) J += normal_ * k.vn * k.vn.transpose() / speed_n;
        return J + 2 * axial_ * std::abs(k.a) * k.t * k.t.transpose();
    }

    water<Scalar, Dim> fluid_;
    Scalar normal_ = 0, axial_ = 0;
};

}  // namespace aancf
