#pragma once
/// @file winch.hpp
/// A winch at an end of the cable, and the kinematics of the variable-length element at it (THEORY.md section
/// 11.3).
///
/// Unstretched cable enters the model at the winch's exit point (payout, rate u > 0) or leaves it there
/// (reel-in, u < 0). The cable keeps its material coordinate s everywhere but at the winch: the far end keeps
/// its s, and the winch end's coordinate moves, s_w(t) = s_w(t_0) - Int_{t_0}^t u (winch at the start) or
/// s_w(t_0) + Int u (at the end), so that the model's reference length grows by the paid-out length. The
/// element at the winch spans [s_w(t), s_1] (or [s_{n-1}, s_w(t)]): its length L(t) changes with L_dot = u, its
/// winch node is a spatial point (the exit), its other node a material one. Its local coordinate x moves over
/// the material (x = s - s_w(t) at the start), so the velocity of a material point is not S e_dot but
///     v = S (e_dot + u T e),     a = S (e_ddot + 2 u T e_dot + (u_dot T + u^2 (T' + T T)) e),
/// where T (4 x 4 on the nodal vectors [r_a, r_x,a, r_b, r_x,b], times the identity in space) gives the field's
/// rate of change under the moving x: at a start winch T e = [r_x,a; r_xx,a; 0; 0], at an end winch
/// T e = [0; 0; -r_x,b; -r_xx,b] (r_xx the cubic's second derivative at the winch node), and T' = dT/dL. The
/// element's inertia is M_e a (M_e its consistent mass), its Kelvin-Voigt damping and the rate-dependent loads
/// read the material rates e_dot + u T e.
///
///     aancf::winch<double> w;                      // at the start, paying out by the rate
///     w.rate = aancf::time_function<>::smooth_step(0.0, 1.0, 0.0, 0.5);   // m/s
///     w.min_length = 1.0;                          // m: reel-in stops there
///     cable.set_winch(w);                          // cable_problem: its element grows, divides, merges
///     w.tension = aancf::time_function<>::constant(5e3);   // or: a constant-tension winch (N), up to
///     w.max_rate = 1.0;                                    // this speed (m/s) either way
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>

#include "aancf/model/time_function.hpp"

namespace aancf {

/// Which end of the cable a winch (or another end attachment) is at.
enum class cable_end { start, end };

/// A winch at an end of the cable (see the file comment).
template <class Scalar = double>
struct winch {
    cable_end at = cable_end::start;
    /// u(t) [m/s]: unstretched cable paid out per second (negative: reeled in).
    time_function<Scalar> rate = time_function<Scalar>::constant(0);
    /// [m] the least reference length the model holds: a reel-in that would go below it stops there.
    Scalar min_length = 0;
    /// [m] the length h of the elements the winch makes as it pays out: the element at the winch is divided when it
    /// grows past 1.5 h (into one of length h and the rest at the winch) and merged with its neighbour when it
    /// shrinks below 0.5 h, h the smaller of this and the neighbour's length (adaptivity/winch_mesh.hpp). 0: the
    /// length of the element at the winch when the winch is set.
    Scalar element_length = 0;
    /// [s] the time at which the model holds the cable it was made with (the paid-out length counts from it).
    Scalar start_time = 0;
    /// A constant-tension winch (THEORY.md section 11.6, model/winch_drive.hpp): T_set(t) [N] the exit's reaction
    /// holds, up to max_rate [m/s] either way; `rate` is then not used. None: the winch pays out at `rate`.
    std::optional<time_function<Scalar>> tension;
    Scalar max_rate = 0;
    /// The relative error of the tension at the end of a step (the drive's secant stops within it).
    Scalar tension_tolerance = Scalar(1e-6);
};

/// T of the element at a winch (file comment) for an element of length L: the 4 x 4 factor on the nodal
/// values [r_a, r_x,a, r_b, r_x,b] (times the identity in each direction).
template <class Scalar>
Eigen::Matrix<Scalar, 4, 4> winch_transport(cable_end at, Scalar L) {
    Eigen::Matrix<Scalar, 4, 4> T = Eigen::Matrix<Scalar, 4, 4>::Zero();
    if (at == cable_end::start) {
        // r_x at node a, and r_xx(0) = 6/L^2 (r_b - r_a) - 4/L r_x,a - 2/L r_x,b
        T(0, 1) = 1;
        T.row(1) << -6 / (L * L), -4 / L, 6 / (L * L), -2 / L;
    } else {
        // -r_x at node b, and -r_xx(L) = -(6/L^2 (r_a - r_b) + 2/L r_x,a + 4/L r_x,b)
        T(2, 3) = -1;
        T.row(3) << -6 / (L * L), -2 / L, 6 / (L * L), -4 / L;
    }
    return T;
}

/// dT/dL of winch_transport.
template <class Scalar>
Eigen::Matrix<Scalar, 4, 4> winch_transport_derivative(cable_end at, Scalar L) {
    Eigen::Matrix<Scalar, 4, 4> dT = Eigen::Matrix<Scalar, 4, 4>::Zero();
    const Scalar L2 = L * L, L3 = L2 * L;
    if (at == cable_end::start)
        dT.row(1) << 12 / L3, 4 / L2, -12 / L3, 2 / L2;
    else
        dT.row(3) << 12 / L3, 2 / L2, -12 / L3, 4 / L2;
    return dT;
}

/// y = (T4 (x) I_Dim) e for a 4 x 4 factor and an element vector of 4 Dim entries.
template <int Dim, class Matrix4, class ElementVector>
ElementVector apply_nodal(const Matrix4& T4, const ElementVector& e) {
    ElementVector y;
    for (int r = 0; r < 4; ++r) {
        y.template segment<Dim>(Dim * r).setZero();
        for (int c = 0; c < 4; ++c)
            if (T4(r, c) != 0) y.template segment<Dim>(Dim * r) += T4(r, c) * e.template segment<Dim>(Dim * c);
    }
    return y;
}

}  // namespace aancf
