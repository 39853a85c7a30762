#pragma once
/// @file constraints.hpp
/// Constraints on the coordinates of a few nodes, named by stable node id so they follow their node
/// through every divide and merge (THEORY.md section 2).
///
/// A node_constraint sees the 4k coordinates x = [r_1; r_x,1; ...; r_k; r_x,k] of its k nodes and gives
/// Phi(x, t), its Jacobian Phi_x (rows x 4k, dense) and the acceleration right-hand side
/// gamma = -(Phi_x x_dot)_x x_dot - 2 Phi_xt x_dot - Phi_tt of the index-1 system. Supports are
/// factory functions that build one:
///
///     auto root = aancf::clamped_node<double>(0, {0, 0}, {1, 0});   // node id 0: r = 0, r_x parallel to (1, 0)
///     auto pin  = aancf::pinned_node<double>(6, {3, 0});
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "aancf/model/cable_properties.hpp"

namespace aancf {

template <class Scalar = double>
struct node_constraint {
    using vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
    using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
    std::string name;                   ///< for messages: "clamped node 0", ...
    std::vector<std::size_t> node_ids;  ///< the nodes whose coordinates x stacks, in this order
    int rows = 0;                       ///< number of scalar equations
    /// phi (rows) and jacobian (rows x 4k) at time t [s] and coordinates x.
    std::function<void(Scalar t, const vector& x, vector& phi, matrix& jacobian)> evaluate;
    /// gamma (rows) for the acceleration-level equation Phi_x x_dd = gamma.
    std::function<void(Scalar t, const vector& x, const vector& x_dot, vector& gamma)> acceleration_rhs;
};

/// Pinned node: r = r0 (2 rows); the slope is free.
template <class Scalar = double>
node_constraint<Scalar> pinned_node(std::size_t node_id, const Eigen::Matrix<Scalar, 2, 1>& r0) {
    using c = node_constraint<Scalar>;
    c out;
    out.name = "pinned node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = 2;
    out.evaluate = [r0](Scalar, const typename c::vector& x, typename c::vector& phi, typename c::matrix& J) {
        phi = x.template head<2>() - r0;
        J.setZero(2, 4);
        J(0, 0) = J(1, 1) = 1;
    };
    out.acceleration_rhs = [](Scalar, const typename c::vector&, const typename c::vector&, typename c::vector& g) {
        g.setZero(2);
    };
    return out;
}

/// Clamped node: r = r0 and the slope parallel to `direction`, d x r_x = 0 (3 rows). The slope's
/// length stays free, so the root can stretch (THEORY.md section 5).
template <class Scalar = double>
node_constraint<Scalar> clamped_node(std::size_t node_id, const Eigen::Matrix<Scalar, 2, 1>& r0,
                                     const Eigen::Matrix<Scalar, 2, 1>& direction) {
    using std::isfinite;
    const Scalar norm = direction.norm();
    require_parameter(isfinite(norm) && norm > 0, "clamped_node", "direction length", "positive and finite", norm);
    const Eigen::Matrix<Scalar, 2, 1> d = direction / norm;
    using c = node_constraint<Scalar>;
    c out;
    out.name = "clamped node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = 3;
    out.evaluate = [r0, d](Scalar, const typename c::vector& x, typename c::vector& phi, typename c::matrix& J) {
        phi.resize(3);
        phi.template head<2>() = x.template head<2>() - r0;
        phi(2) = d(0) * x(3) - d(1) * x(2);  // d x r_x
        J.setZero(3, 4);
        J(0, 0) = J(1, 1) = 1;
        J(2, 2) = -d(1);
        J(2, 3) = d(0);
    };
    out.acceleration_rhs = [](Scalar, const typename c::vector&, const typename c::vector&, typename c::vector& g) {
        g.setZero(3);
    };
    return out;
}

/// Prescribed motion of a node: r = f(t), given f, f' and f'' (2 rows).
template <class Scalar = double>
node_constraint<Scalar> prescribed_node(std::size_t node_id,
                                        std::function<Eigen::Matrix<Scalar, 2, 1>(Scalar)> position,
                                        std::function<Eigen::Matrix<Scalar, 2, 1>(Scalar)> acceleration) {
    using c = node_constraint<Scalar>;
    c out;
    out.name = "prescribed node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = 2;
    out.evaluate = [position](Scalar t, const typename c::vector& x, typename c::vector& phi, typename c::matrix& J) {
        phi = x.template head<2>() - position(t);
        J.setZero(2, 4);
        J(0, 0) = J(1, 1) = 1;
    };
    out.acceleration_rhs = [acceleration](Scalar t, const typename c::vector&, const typename c::vector&,
                                          typename c::vector& g) { g = acceleration(t); };
    return out;
}

}  // namespace aancf
