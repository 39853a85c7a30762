#pragma once
/// @file point_loads.hpp
/// Point masses and point forces, attached to nodes by stable id (they follow their node through divides
/// and merges).
///
///     cable.add_point_mass({tip_id, 1.0});                                                    // 1 kg
///     cable.add_point_force(aancf::dead_force<double>(tip_id, {0, -30}));                      // N, fixed direction
///     cable.add_point_force(aancf::follower_force<double>(tip_id, {0, -30},                    // N, in the frame
///                                                        aancf::time_function<>::ramp(0, 1)));  // of the tangent
///
/// A point load acts on the coordinates [r_j; r_x,j] of its node. What the problem asks of each kind:
///   point_mass   mass [kg], added to the translational mass of the node, and weight(g) = m g [N], added to
///                the gravity force (cable_problem's gravity cache);
///   point_force  position_force(t, r_x) [N], the force on the node's position at time t (a follower's
///                frame is its slope r_x), and for a follower the load stiffness
///                follower_stiffness(t, r_x, scale) = -scale dF/dr_x; it meets the point-load requirements
///                (point_load.hpp) too, as nodal_force and nodal_stiffness.
/// A follower force is given by its components (f_t, f_n) along the unit tangent t = r_x/|r_x| at its node and
/// the normal n = (-t_y, t_x) (t turned by +90 degrees): F = f_t t + f_n n. Its load stiffness
/// -dF/dr_x = -(f_t I + f_n J)(I - t t^T)/|r_x| (J the +90 degree turn) is part of the problem's iteration
/// matrix, so Newton converges quadratically with it; the matrix is then not symmetric (a symmetric solver
/// gets its symmetric part only, and converges linearly).
#include <Eigen/Core>
#include <cstddef>
#include <functional>

#include "aancf/loads/point_load.hpp"
#include "aancf/validation.hpp"
#include "aancf/model/time_function.hpp"

namespace aancf {

/// A point mass m [kg] at a node: adds m to the translational mass and m g to the gravity force.
template <class Scalar = double>
struct point_mass {
    std::size_t node_id;
    Scalar mass;

    /// Its weight m g [N] in the gravitational acceleration g [m/s^2].
    template <class Vector>
    Vector weight(const Vector& g) const {
        return mass * g;
    }
};

/// The frame a point force's components are given in.
enum class force_frame {
    global,  ///< a dead load: (F_x, F_y) in the fixed axes
    tangent  ///< a follower load: (f_t, f_n) along the node's unit tangent and normal
};

/// A force [N] on a node's position, F(t) (t in s) in the given frame; `force` must not be empty. Dim = 3 for
/// the spatial cable (docs/SPATIAL.md), which takes global forces only.
template <class Scalar = double, int Dim = 2>
struct point_force {
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    std::size_t node_id;
    std::function<space_vector(Scalar)> force;
    force_frame frame = force_frame::global;

    /// The force on the node's position at time t [N]; `slope` is the node's r_x (a follower's frame).
    space_vector position_force(Scalar t, const space_vector& slope) const {
        const space_vector F = force(t);
        if (frame == force_frame::global) return F;
        if constexpr (Dim == 2) {  // the spatial cable refuses followers (no normal frame without torsion)
            const space_vector tangent = slope / slope.norm(), normal(-tangent(1), tangent(0));
            return F(0) * tangent + F(1) * normal;
        } else {
            return F;
        }
    }
    /// -scale dF/dr_x of a follower force (planar) at time t and slope r_x: the block of its node's position
    /// rows and slope columns; `scale` is c_K times the load factor.
    Eigen::Matrix<Scalar, 2, 2> follower_stiffness(Scalar t, const Eigen::Matrix<Scalar, 2, 1>& slope,
                                                   Scalar scale) const {
        const Eigen::Matrix<Scalar, 2, 1> F = force(t);
        const Scalar length = slope.norm();
        const Eigen::Matrix<Scalar, 2, 1> tangent = slope / length;
        Eigen::Matrix<Scalar, 2, 2> rotation_sum;  // f_t I + f_n J
        rotation_sum << F(0), -F(1), F(1), F(0);
        const Eigen::Matrix<Scalar, 2, 2> projector =
            Eigen::Matrix<Scalar, 2, 2>::Identity() - tangent * tangent.transpose();
        return -(scale / length) * rotation_sum * projector;
    }
    // --- the point-load requirements (point_load.hpp) -----------------------------------------------
    void nodal_force(Scalar t, const nodal_state<Scalar, Dim>& x, nodal_state<Scalar, Dim>& F) const {
        F.template head<Dim>() = position_force(t, x.template tail<Dim>());
        F.template tail<Dim>().setZero();
    }
    void nodal_stiffness(Scalar t, const nodal_state<Scalar, Dim>& x, line_tangent<Scalar, Dim>& K) const {
        K.setZero();
        if constexpr (Dim == 2)
            if (frame == force_frame::tangent)
                K.template topRightCorner<2, 2>() = follower_stiffness(t, x.template tail<2>(), Scalar(1));
    }
};

/// A dead force F f(t) [N] on a node (F a 2- or a 3-vector: dead_force<double, 3>(id, {0, 0, -30})).
template <class Scalar = double, int Dim = 2>
point_force<Scalar, Dim> dead_force(std::size_t node_id, const Eigen::Matrix<Scalar, Dim, 1>& force,
                                    time_function<Scalar> time = {}) {
    require_parameter(is_finite(force.norm()), "dead_force", "force", "finite", force.norm(), "N");
    return {node_id, [force, time](Scalar t) -> Eigen::Matrix<Scalar, Dim, 1> { return time(t).value * force; },
            force_frame::global};
}

/// A follower force (f_t, f_n) f(t) [N] on a node, in the frame of its tangent (planar cable only).
template <class Scalar = double>
point_force<Scalar> follower_force(std::size_t node_id, const Eigen::Matrix<Scalar, 2, 1>& tangential_normal,
                                   time_function<Scalar> time = {}) {
    require_parameter(is_finite(tangential_normal.norm()), "follower_force", "force", "finite",
                      tangential_normal.norm(), "N");
    return {node_id,
            [tangential_normal, time](Scalar t) -> Eigen::Matrix<Scalar, 2, 1> {
                return time(t).value * tangential_normal;
            },
            force_frame::tangent};
}

}  // namespace aancf
