#pragma once
/// @file distributed_load.hpp
/// A distributed dead load w f(t) [N/m] per unit reference length on s in [start, end], in a fixed direction
/// (like self-weight), as a line load (line_load.hpp). Its consistent nodal loads Int S^T w ds over each
/// element's overlap with the range (THEORY.md section 1's shapes) are exact for the constant w with 3 Gauss
/// points (S cubic); cable_problem computes them once per mesh and scales them by f(t).
#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <utility>

#include "aancf/element/quadrature.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/loads/line_load.hpp"
#include "aancf/validation.hpp"
#include "aancf/model/time_function.hpp"

namespace aancf {

/// A dead load per unit reference length w f(t) [N/m] on s in [start, end] (the whole cable by default;
/// end is clipped to the cable's end). Dim = 3 for the spatial cable.
template <class Scalar = double, int Dim = 2>
struct distributed_load {
    Eigen::Matrix<Scalar, Dim, 1> intensity;
    Scalar start = 0;
    Scalar end = std::numeric_limits<Scalar>::infinity();
    time_function<Scalar> time = {};

    /// Checks the load against a cable on [s0, s1] and clips `end` to s1; throws std::invalid_argument naming
    /// the field.
    void check_on(Scalar s0, Scalar s1) {
        require_parameter(is_finite(intensity.norm()), "distributed_load", "intensity", "finite", intensity.norm(),
                          "N/m");
        require_parameter(is_finite(start) && start >= s0 && start < s1, "distributed_load", "start",
                          "in [0, length) of the cable", start, "m");
        require_parameter(!(end <= start) && !(end != end), "distributed_load", "end", "greater than start", end, "m");
        if (end > s1) end = s1;
    }

    // --- the line-load requirements ---------------------------------------------------------------
    void force(const cable_point<Scalar, Dim>& p, line_force<Scalar, Dim>& f) const {
        f.position = time_factor(p.t) * intensity;
        f.slope.setZero();
    }
    /// V = -f(t) w . r [J/m] at the current time (its gradient is the force; the load is not conservative
    /// when f varies).
    Scalar potential(const cable_point<Scalar, Dim>& p) const { return -time_factor(p.t) * intensity.dot(p.r); }
    std::pair<Scalar, Scalar> range() const { return {start, end}; }
    Scalar time_factor(Scalar t) const { return time(t).value; }
    /// Int S^T w ds over the element's overlap with [start, end] (3 Gauss points), added into Qe.
    template <class Element, class Out>
    void add_reference_force(const Element& /*element*/, Scalar element_start, Scalar length, Out&& Qe) const {
        static const auto rule = gauss_legendre_unit<Scalar>(3);
        const Scalar a = std::max(start, element_start) - element_start;
        const Scalar b = std::min(end, element_start + length) - element_start;
        if (!(b > a)) return;
        for (std::size_t k = 0; k < rule.size(); ++k) {
            const Scalar x = a + rule.points[k] * (b - a);
            const auto shape = hermite_shape<Scalar>(x, length);
            for (int node_vector = 0; node_vector < 4; ++node_vector)
                Qe.template segment<Dim>(Dim * node_vector) +=
                    rule.weights[k] * (b - a) * shape.value(node_vector) * intensity;
        }
    }
};

}  // namespace aancf
