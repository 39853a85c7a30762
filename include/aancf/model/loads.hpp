#pragma once
/// @file loads.hpp
/// Point masses, point forces and distributed loads. Point loads are attached to nodes by stable id (they
/// follow their node through divides and merges); distributed loads to a range of the material coordinate s.
///
///     cable.add_point_mass({tip_id, 1.0});                                                    // 1 kg
///     cable.add_point_force(aancf::dead_force<double>(tip_id, {0, -30}));                      // N, fixed direction
///     cable.add_point_force(aancf::follower_force<double>(tip_id, {0, -30},                    // N, in the frame
///                                                        aancf::time_function<>::ramp(0, 1)));  // of the tangent
///     cable.add_distributed_load(aancf::distributed_load<double>{{0, -50}});                   // N/m, whole cable
///
/// A follower force is given by its components (f_t, f_n) along the unit tangent t = r_x/|r_x| at its node and
/// the normal n = (-t_y, t_x) (t turned by +90 degrees): F = f_t t + f_n n. Its load stiffness
/// -dF/dr_x = -(f_t I + f_n J)(I - t t^T)/|r_x| (J the +90 degree turn) is part of the problem's iteration
/// matrix, so Newton converges quadratically with it; the matrix is then not symmetric (a symmetric solver
/// gets its symmetric part only, and converges linearly).
///
/// A distributed load w [N/m] per unit reference length acts on [start, end] in a fixed direction (a dead
/// load, like self-weight); its consistent nodal loads are Int S^T w ds over each element's overlap with the
/// range (THEORY.md section 1's shape functions), exact for the constant w.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "aancf/model/time_function.hpp"

namespace aancf {

/// A point mass m [kg] at a node: adds m to the translational mass and m g to the gravity force.
template <class Scalar = double>
struct point_mass {
    std::size_t node_id;
    Scalar mass;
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
    std::size_t node_id;
    std::function<Eigen::Matrix<Scalar, Dim, 1>(Scalar)> force;
    force_frame frame = force_frame::global;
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

/// A dead load per unit reference length w f(t) [N/m] on s in [start, end] (the whole cable by default;
/// end is clipped to the cable's end). Dim = 3 for the spatial cable.
template <class Scalar = double, int Dim = 2>
struct distributed_load {
    Eigen::Matrix<Scalar, Dim, 1> intensity;
    Scalar start = 0;
    Scalar end = std::numeric_limits<Scalar>::infinity();
    time_function<Scalar> time = {};
};

}  // namespace aancf
