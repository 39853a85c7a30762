#pragma once
/// @file constraints.hpp
/// Constraints on the coordinates of a few nodes, named by stable node id so they follow their node
/// through every divide and merge (THEORY.md section 2).
///
/// A node_constraint sees the n k coordinates x = [r_1; r_x,1; ...; r_k; r_x,k] of its k nodes (n = 4 in the
/// plane, 6 in space) and gives Phi(x, t), its Jacobian Phi_x (rows x n k, dense) and the acceleration right-hand side
/// gamma = -(Phi_x x_dot)_x x_dot - 2 Phi_xt x_dot - Phi_tt of the index-1 system. cable_problem checks the
/// shapes a constraint returns (phi and gamma of `rows` entries, a rows x n k Jacobian) on every call and
/// refuses a wrong one with an error naming it. The supports are factory functions that build one:
///
///     auto root  = aancf::clamped_node<double>(0, {0, 0}, {1, 0});   // r = 0, r_x parallel to (1, 0)
///     auto pin   = aancf::pinned_node<double>(6, {3, 0});             // r = (3, 0), slope free
///     auto wall  = aancf::fixed_node<double>(0, {0, 0}, {1, 0});      // r = 0 and r_x = (1, 0)
///     auto rail  = aancf::slider_node<double>(6, aancf::node_coordinate::y, 0.0);       // y = 0, x free
///     auto shake = aancf::prescribed_coordinate<double>(0, aancf::node_coordinate::y, 0.0,
///                                                       aancf::time_function<>::sine(0.05, 0.04));
///     auto drive = aancf::prescribed_position<double>(0, {0, 0}, {0.1, 0}, aancf::time_function<>::ramp(0, 1));
///
/// The spatial cable (docs/SPATIAL.md) takes the same supports with 3-vectors and Dim = 3:
///
///     auto ball  = aancf::pinned_node<double, 3>(0, {0, 0, 0});              // spherical joint: r = 0
///     auto root3 = aancf::clamped_node<double, 3>(0, {0, 0, 0}, {1, 0, 0});  // r = 0, r_x parallel to x (5 rows)
///     auto lift  = aancf::prescribed_coordinate<double, 3>(6, aancf::node_coordinate::z, 0.0, f);
///     auto plane = aancf::planar_node<double>(3);                           // z = 0 and r_x,z = 0 (a planar model)
///
/// All supports here are linear in q (Phi_qq = 0), which the static solver's tangent relies on.
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aancf/validation.hpp"
#include "aancf/model/time_function.hpp"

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

/// Pinned node: r = r0 (Dim rows; in space a spherical joint); the slope is free.
template <class Scalar = double, int Dim = 2>
node_constraint<Scalar> pinned_node(std::size_t node_id, const Eigen::Matrix<Scalar, Dim, 1>& r0) {
    using c = node_constraint<Scalar>;
    c out;
    out.name = "pinned node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = Dim;
    out.evaluate = [r0](Scalar, const typename c::vector& x, typename c::vector& phi, typename c::matrix& J) {
        phi = x.template head<Dim>() - r0;
        J.setZero(Dim, 2 * Dim);
        for (int d = 0; d < Dim; ++d) J(d, d) = 1;
    };
    out.acceleration_rhs = [](Scalar, const typename c::vector&, const typename c::vector&, typename c::vector& g) {
        g.setZero(Dim);
    };
    return out;
}

/// Clamped node: r = r0 and the slope parallel to `direction`, d x r_x = 0 (3 rows in the plane; in space the
/// 2 independent rows n_1 . r_x = 0, n_2 . r_x = 0 with (d, n_1, n_2) orthonormal: 5 rows). The slope's
/// length stays free, so the root can stretch (THEORY.md section 5).
template <class Scalar = double, int Dim = 2>
node_constraint<Scalar> clamped_node(std::size_t node_id, const Eigen::Matrix<Scalar, Dim, 1>& r0,
                                     const Eigen::Matrix<Scalar, Dim, 1>& direction) {
    using std::isfinite;
    const Scalar norm = direction.norm();
    require_parameter(isfinite(norm) && norm > 0, "clamped_node", "direction length", "positive and finite", norm);
    const Eigen::Matrix<Scalar, Dim, 1> d = direction / norm;
    using c = node_constraint<Scalar>;
    c out;
    out.name = "clamped node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = 2 * Dim - 1;
    if constexpr (Dim == 2) {
        out.evaluate = [r0, d](Scalar, const typename c::vector& x, typename c::vector& phi, typename c::matrix& J) {
            phi.resize(3);
            phi.template head<2>() = x.template head<2>() - r0;
            phi(2) = d(0) * x(3) - d(1) * x(2);  // d x r_x
            J.setZero(3, 4);
            J(0, 0) = J(1, 1) = 1;
            J(2, 2) = -d(1);
            J(2, 3) = d(0);
        };
    } else {
        // n_1, n_2: an orthonormal basis of the plane normal to d (from the axis d is least aligned with)
        Eigen::Index least;
        d.cwiseAbs().minCoeff(&least);
        const Eigen::Matrix<Scalar, 3, 1> n1 = d.cross(Eigen::Matrix<Scalar, 3, 1>::Unit(least)).normalized();
        const Eigen::Matrix<Scalar, 3, 1> n2 = d.cross(n1);
        out.evaluate = [r0, n1, n2](Scalar, const typename c::vector& x, typename c::vector& phi,
                                    typename c::matrix& J) {
            phi.resize(5);
            phi.template head<3>() = x.template head<3>() - r0;
            phi(3) = n1.dot(x.template segment<3>(3));
            phi(4) = n2.dot(x.template segment<3>(3));
            J.setZero(5, 6);
            for (int k = 0; k < 3; ++k) J(k, k) = 1;
            J.template block<1, 3>(3, 3) = n1.transpose();
            J.template block<1, 3>(4, 3) = n2.transpose();
        };
    }
    out.acceleration_rhs = [](Scalar, const typename c::vector&, const typename c::vector&, typename c::vector& g) {
        g.setZero(2 * Dim - 1);
    };
    return out;
}

namespace detail {
/// A node path t -> r(t) (a non-deduced parameter type, so that a lambda converts as it always did).
template <class Scalar, int Dim>
struct path_of {
    using type = std::function<Eigen::Matrix<Scalar, Dim, 1>(Scalar)>;
};
}  // namespace detail

/// Prescribed motion of a node: r = f(t), given f, f' and f'' (Dim rows). Neither function may be empty.
template <class Scalar = double, int Dim = 2>
node_constraint<Scalar> prescribed_node(std::size_t node_id, typename detail::path_of<Scalar, Dim>::type position,
                                        typename detail::path_of<Scalar, Dim>::type acceleration) {
    if (!position || !acceleration)
        throw std::invalid_argument("prescribed_node " + std::to_string(node_id) + ": the " +
                                    (!position ? "position" : "acceleration") + " function is empty");
    using c = node_constraint<Scalar>;
    c out;
    out.name = "prescribed node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = Dim;
    out.evaluate = [position](Scalar t, const typename c::vector& x, typename c::vector& phi, typename c::matrix& J) {
        phi = x.template head<Dim>() - position(t);
        J.setZero(Dim, 2 * Dim);
        for (int d = 0; d < Dim; ++d) J(d, d) = 1;
    };
    out.acceleration_rhs = [acceleration](Scalar t, const typename c::vector&, const typename c::vector&,
                                          typename c::vector& g) { g = acceleration(t); };
    return out;
}

/// One of a node's coordinates: in the plane [x, y, r_x,x, r_x,y] (the order of q, the enumerators' values), in
/// space also z and slope_z, q's order there being [x, y, z, r_x,x, r_x,y, r_x,z] (coordinate_index()).
enum class node_coordinate { x = 0, y = 1, slope_x = 2, slope_y = 3, z = 4, slope_z = 5 };

/// "x", "y", "slope_x", "slope_y", "z", "slope_z".
inline const char* to_string(node_coordinate c) {
    static const char* const names[] = {"x", "y", "slope_x", "slope_y", "z", "slope_z"};
    return names[static_cast<int>(c)];
}

/// The coordinate named "x", "y", "slope_x" or "slope_y" (and in space "z", "slope_z"); throws
/// std::invalid_argument naming the allowed ones.
inline node_coordinate node_coordinate_from_string(const std::string& name, int dim = 2) {
    for (int c = 0; c < (dim == 3 ? 6 : 4); ++c)
        if (name == to_string(static_cast<node_coordinate>(c))) return static_cast<node_coordinate>(c);
    throw std::invalid_argument("node_coordinate: \"" + name + "\" is not one of x, y, slope_x, slope_y" +
                                (dim == 3 ? ", z, slope_z" : ""));
}

/// The index of the coordinate within a node's 2 Dim coordinates; throws std::invalid_argument for z or slope_z
/// in the plane.
template <int Dim>
int coordinate_index(node_coordinate c) {
    static_assert(Dim == 2 || Dim == 3, "coordinate_index: Dim is 2 or 3");
    const int k = static_cast<int>(c);
    if constexpr (Dim == 2) {
        if (k >= 4)
            throw std::invalid_argument(std::string("node_coordinate: ") + to_string(c) +
                                        " does not exist on the planar cable (x, y, slope_x, slope_y)");
        return k;
    } else {
        static const int index[] = {0, 1, 3, 4, 2, 5};
        return index[k];
    }
}

/// Fixed node: r = r0 and r_x = slope (2 Dim rows): position and the whole slope, its length too, so the
/// cable cannot stretch at the support (a clamped_node leaves the slope's length free).
template <class Scalar = double, int Dim = 2>
node_constraint<Scalar> fixed_node(std::size_t node_id, const Eigen::Matrix<Scalar, Dim, 1>& r0,
                                   const Eigen::Matrix<Scalar, Dim, 1>& slope) {
    require_parameter(is_finite(r0.norm()), "fixed_node", "position", "finite", r0.norm(), "m");
    require_parameter(is_finite(slope.norm()) && slope.norm() > 0, "fixed_node", "slope length", "positive and finite",
                      slope.norm());
    using c = node_constraint<Scalar>;
    c out;
    out.name = "fixed node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = 2 * Dim;
    out.evaluate = [r0, slope](Scalar, const typename c::vector& x, typename c::vector& phi, typename c::matrix& J) {
        phi.resize(2 * Dim);
        phi.template head<Dim>() = x.template head<Dim>() - r0;
        phi.template tail<Dim>() = x.template segment<Dim>(Dim) - slope;
        J.setIdentity(2 * Dim, 2 * Dim);
    };
    out.acceleration_rhs = [](Scalar, const typename c::vector&, const typename c::vector&, typename c::vector& g) {
        g.setZero(2 * Dim);
    };
    return out;
}

/// One coordinate of a node following a time function: x_c = reference + f(t) (1 row; gamma = f'').
template <class Scalar = double, int Dim = 2>
node_constraint<Scalar> prescribed_coordinate(std::size_t node_id, node_coordinate coordinate, Scalar reference,
                                              time_function<Scalar> motion) {
    require_parameter(is_finite(reference), "prescribed_coordinate", "reference", "finite", reference);
    using c = node_constraint<Scalar>;
    const int k = coordinate_index<Dim>(coordinate);
    c out;
    out.name = "prescribed " + std::string(to_string(coordinate)) + " of node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = 1;
    out.evaluate = [k, reference, motion](Scalar t, const typename c::vector& x, typename c::vector& phi,
                                          typename c::matrix& J) {
        phi.resize(1);
        phi(0) = x(k) - (reference + motion(t).value);
        J.setZero(1, 2 * Dim);
        J(0, k) = 1;
    };
    out.acceleration_rhs = [motion](Scalar t, const typename c::vector&, const typename c::vector&,
                                    typename c::vector& g) {
        g.resize(1);
        g(0) = motion(t).acceleration;
    };
    return out;
}

/// A node's position moving along a fixed displacement vector: r = r0 + displacement f(t) (Dim rows).
template <class Scalar = double, int Dim = 2>
node_constraint<Scalar> prescribed_position(std::size_t node_id, const Eigen::Matrix<Scalar, Dim, 1>& r0,
                                            const Eigen::Matrix<Scalar, Dim, 1>& displacement,
                                            time_function<Scalar> motion) {
    require_parameter(is_finite(r0.norm()), "prescribed_position", "position", "finite", r0.norm(), "m");
    require_parameter(is_finite(displacement.norm()), "prescribed_position", "displacement", "finite",
                      displacement.norm(), "m");
    using c = node_constraint<Scalar>;
    c out;
    out.name = "prescribed node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = Dim;
    out.evaluate = [r0, displacement, motion](Scalar t, const typename c::vector& x, typename c::vector& phi,
                                              typename c::matrix& J) {
        phi = x.template head<Dim>() - (r0 + motion(t).value * displacement);
        J.setZero(Dim, 2 * Dim);
        for (int d = 0; d < Dim; ++d) J(d, d) = 1;
    };
    out.acceleration_rhs = [displacement, motion](Scalar t, const typename c::vector&, const typename c::vector&,
                                                  typename c::vector& g) { g = motion(t).acceleration * displacement; };
    return out;
}

/// Slider: one coordinate of a node held at a value (1 row), e.g. y = 0 for a roller on the x axis.
template <class Scalar = double, int Dim = 2>
node_constraint<Scalar> slider_node(std::size_t node_id, node_coordinate coordinate, Scalar value) {
    auto out = prescribed_coordinate<Scalar, Dim>(node_id, coordinate, value, time_function<Scalar>::constant(0));
    out.name = "slider (" + std::string(to_string(coordinate)) + ") node " + std::to_string(node_id);
    return out;
}

/// The planar constraint of a spatial node: z = z0 and r_x,z = 0 (2 rows). On every node of a spatial cable it
/// makes the model planar (in the plane z = z0): docs/SPATIAL.md.
template <class Scalar = double>
node_constraint<Scalar> planar_node(std::size_t node_id, Scalar z0 = Scalar(0)) {
    require_parameter(is_finite(z0), "planar_node", "z0", "finite", z0, "m");
    using c = node_constraint<Scalar>;
    c out;
    out.name = "planar node " + std::to_string(node_id);
    out.node_ids = {node_id};
    out.rows = 2;
    out.evaluate = [z0](Scalar, const typename c::vector& x, typename c::vector& phi, typename c::matrix& J) {
        phi.resize(2);
        phi(0) = x(2) - z0;
        phi(1) = x(5);
        J.setZero(2, 6);
        J(0, 2) = J(1, 5) = 1;
    };
    out.acceleration_rhs = [](Scalar, const typename c::vector&, const typename c::vector&, typename c::vector& g) {
        g.setZero(2);
    };
    return out;
}

}  // namespace aancf
