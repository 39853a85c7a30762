#pragma once
/// @file loads.hpp
/// Point masses and point forces attached to nodes by stable id (they follow their node).
#include <Eigen/Core>
#include <functional>

namespace aancf {

/// A point mass m [kg] at a node: adds m to the translational mass and m g to the gravity force.
template <class Scalar = double>
struct point_mass {
    std::size_t node_id;
    Scalar mass;
};

/// A force [N] on a node's position, possibly time-dependent (t in s).
template <class Scalar = double>
struct point_force {
    std::size_t node_id;
    std::function<Eigen::Matrix<Scalar, 2, 1>(Scalar)> force;
};

}  // namespace aancf
