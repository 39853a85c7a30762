#pragma once
/// @file spline_shape.hpp
/// A cable's initial shape through given points: the cubic spline r(s) through rows (s_k, r_k), s_0 < s_1 < ...
/// < s_{n-1}, one per coordinate in the material coordinate s, and the ANCF nodal coordinates on it (r_j = r(s_j),
/// r_x,j = dr/ds(s_j), so the initial stretch |r_x| - 1 is what the rows imply: rows 2 m apart in s and 2.02 m
/// apart in space give about 1 %).
///
/// The spline is the not-a-knot one (de Boor, A Practical Guide to Splines, chapter IV): C2 at every row, with the
/// third derivative also continuous at the second and the last but one row. A natural spline (r'' = 0 at both
/// ends) would force a straight end onto a cable that is curved there (a mooring line's fairlead), an O(h^2)
/// error near the ends; not-a-knot assumes nothing of the ends, reproduces every cubic exactly and converges at
/// O(h^4) in position and O(h^3) in slope all along (h the largest row spacing). Two rows give the straight line
/// through them, three the parabola. The slopes m_k = dr/ds(s_k) solve the spline's tridiagonal equations (the end
/// conditions folded into the neighbouring rows, which leaves a diagonally dominant system, solved without
/// pivoting in O(n)); between rows the curve is the cubic Hermite interpolant of (r_k, m_k), so it passes
/// through every row exactly. (Eigen's unsupported Splines module interpolates by a dense n x n QR on knots
/// averaged from the parameters: neither this spline nor affordable for 10^5 rows.)
///
///     Eigen::Matrix2Xd points(2, 3);
///     points << 0, 5, 10,  0, -1, 0;                                 // x and y of three rows
///     aancf::cubic_spline_curve<double, 2> curve({0.0, 5.1, 10.2}, points);   // s of the rows [m]
///     Eigen::VectorXd q = aancf::spline_nodal_coordinates(curve, cable.mesh());  // ANCF nodes on it
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "aancf/mesh/line_mesh.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// The not-a-knot cubic spline r(s) through points r_k at material coordinates s_k (ascending), in Dim dimensions.
template <class Scalar = double, int Dim = 2>
class cubic_spline_curve {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    using point_matrix = Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>;

    /// The spline through the columns of `points` at `s`. Throws std::invalid_argument for fewer than two rows, as
    /// many s as points not given, an s or a point that is not finite, s not strictly ascending, or slopes that
    /// are not finite (rows too close in s for the distance between their points).
    cubic_spline_curve(std::vector<Scalar> s, point_matrix points) : s_(std::move(s)), r_(std::move(points)) {
        const Eigen::Index n = static_cast<Eigen::Index>(s_.size());
        require_parameter(n >= 2, "cubic_spline_curve", "number of rows", "at least 2", n);
        require_parameter(r_.cols() == n, "cubic_spline_curve", "number of points", "one per s", r_.cols());
        for (Eigen::Index k = 0; k < n; ++k) {
            require_parameter(is_finite(s_[k]), "cubic_spline_curve", "s", "finite", s_[k], "m");
            require_parameter(is_finite(r_.col(k).norm()), "cubic_spline_curve", "point", "finite", r_.col(k).norm(),
                              "m");
            if (k > 0)
                require_parameter(s_[k] > s_[k - 1], "cubic_spline_curve", "s", "strictly ascending", s_[k], "m");
        }
        solve_slopes();
        for (Eigen::Index k = 0; k < n; ++k)  // rows so close in s that the slopes overflow
            require_parameter(is_finite(m_.col(k).norm()), "cubic_spline_curve",
                              "slope (rows too close in s for the distance between their points)", "finite",
                              m_.col(k).norm());
    }

    std::size_t size() const { return s_.size(); }
    Scalar front() const { return s_.front(); }  ///< s_0 [m]
    Scalar back() const { return s_.back(); }    ///< s_{n-1} [m]
    const std::vector<Scalar>& parameters() const { return s_; }
    const point_matrix& points() const { return r_; }
    /// m_k = dr/ds(s_k), one column per row.
    const point_matrix& slopes() const { return m_; }

    /// r(s) [m]; beyond the rows the end pieces continued.
    space_vector position(Scalar s) const {
        const Eigen::Index k = piece(s);
        const Scalar h = s_[k + 1] - s_[k], t = (s - s_[k]) / h, u = 1 - t;
        // the cubic Hermite basis: exactly (1, 0, 0, 0) at t = 0 and (0, 0, 1, 0) at t = 1
        return ((1 + 2 * t) * u * u) * r_.col(k) + (t * u * u * h) * m_.col(k) + (t * t * (3 - 2 * t)) * r_.col(k + 1) -
               (t * t * u * h) * m_.col(k + 1);
    }
    /// dr/ds(s) [-], the stretched tangent.
    space_vector derivative(Scalar s) const {
        const Eigen::Index k = piece(s);
        const Scalar h = s_[k + 1] - s_[k], t = (s - s_[k]) / h;
        return (6 * t * (1 - t) / h) * (r_.col(k + 1) - r_.col(k)) + ((1 - t) * (1 - 3 * t)) * m_.col(k) +
               (t * (3 * t - 2)) * m_.col(k + 1);
    }

private:
    /// The piece [s_k, s_k+1] that holds s: the last k with s_k <= s, kept in [0, n - 2].
    Eigen::Index piece(Scalar s) const {
        const auto after = std::upper_bound(s_.begin(), s_.end(), s);
        const Eigen::Index k = static_cast<Eigen::Index>(after - s_.begin()) - 1;
        return std::min(std::max(k, Eigen::Index(0)), static_cast<Eigen::Index>(s_.size()) - 2);
    }

    /// The slopes m_k: at the interior rows h_k m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_{k-1} m_{k+1} = 3 (h_k d_{k-1}
    /// + h_{k-1} d_k) (C2; h_k = s_{k+1} - s_k, d_k = (r_{k+1} - r_k)/h_k), at the ends not-a-knot, h_1 m_0 + (h_0 +
    /// h_1) m_1 = (h_1 (3 h_0 + 2 h_1) d_0 + h_0^2 d_1)/(h_0 + h_1) and its mirror image. Subtracting it from the
    /// first interior row leaves (h_0 + h_1) m_1 + h_0 m_2 = (h_1^2 d_0 + h_0 (2 h_0 + 3 h_1) d_1)/(h_0 + h_1): the
    /// system in m_1 .. m_{n-2} is diagonally dominant (Thomas' algorithm is stable on it), and m_0, m_{n-1} follow.
    void solve_slopes() {
        const Eigen::Index n = static_cast<Eigen::Index>(s_.size());
        std::vector<Scalar> h(n - 1);
        point_matrix d(Dim, n - 1);
        for (Eigen::Index k = 0; k + 1 < n; ++k) {
            h[k] = s_[k + 1] - s_[k];
            d.col(k) = (r_.col(k + 1) - r_.col(k)) / h[k];
        }
        m_.resize(Dim, n);
        if (n == 2) {  // the straight line
            m_.col(0) = m_.col(1) = d.col(0);
            return;
        }
        if (n == 3) {  // the parabola r_0 + d_0 (s - s_0) + c (s - s_0)(s - s_1), c = (d_1 - d_0)/(s_2 - s_0)
            const space_vector c = (d.col(1) - d.col(0)) / (h[0] + h[1]);
            m_.col(0) = d.col(0) - h[0] * c;
            m_.col(1) = d.col(0) + h[0] * c;
            m_.col(2) = d.col(0) + (h[0] + 2 * h[1]) * c;
            return;
        }
        // the rows of m_1 .. m_{n-2}: lower[i] m_{i-1} + diagonal[i] m_i + upper[i] m_{i+1} = rhs.col(i)
        const Eigen::Index last = n - 2;
        std::vector<Scalar> lower(n, 0), diagonal(n, 0), upper(n, 0);
        point_matrix rhs = point_matrix::Zero(Dim, n);
        for (Eigen::Index i = 1; i <= last; ++i) {
            lower[i] = h[i];
            diagonal[i] = 2 * (h[i - 1] + h[i]);
            upper[i] = h[i - 1];
            rhs.col(i) = 3 * (h[i] * d.col(i - 1) + h[i - 1] * d.col(i));
        }
        diagonal[1] = h[0] + h[1];
        rhs.col(1) = (h[1] * h[1] * d.col(0) + h[0] * (2 * h[0] + 3 * h[1]) * d.col(1)) / (h[0] + h[1]);
        const Scalar outer = h[last], inner = h[last - 1];  // the mirror image at the far end
        diagonal[last] = outer + inner;
        rhs.col(last) =
            (inner * inner * d.col(last) + outer * (2 * outer + 3 * inner) * d.col(last - 1)) / (outer + inner);
        for (Eigen::Index i = 2; i <= last; ++i) {  // Thomas' forward elimination
            const Scalar factor = lower[i] / diagonal[i - 1];
            diagonal[i] -= factor * upper[i - 1];
            rhs.col(i) -= factor * rhs.col(i - 1);
        }
        m_.col(last) = rhs.col(last) / diagonal[last];
        for (Eigen::Index i = last - 1; i >= 1; --i) m_.col(i) = (rhs.col(i) - upper[i] * m_.col(i + 1)) / diagonal[i];
        // the not-a-knot rows themselves give the end slopes
        const space_vector first_end =
            (h[1] * (3 * h[0] + 2 * h[1]) * d.col(0) + h[0] * h[0] * d.col(1)) / (h[0] + h[1]);
        m_.col(0) = (first_end - (h[0] + h[1]) * m_.col(1)) / h[1];
        const space_vector last_end =
            (inner * (3 * outer + 2 * inner) * d.col(last) + outer * outer * d.col(last - 1)) / (outer + inner);
        m_.col(n - 1) = (last_end - (outer + inner) * m_.col(last)) / inner;
    }

    std::vector<Scalar> s_;
    point_matrix r_, m_;
};

/// The ANCF nodal coordinates of `mesh` on `curve`: at each node, in the mesh's order and cable_problem's layout
/// [r_j; r_x,j], the position r(s_j) and the slope dr/ds(s_j). The curve's rows must span the mesh, its first and
/// last s those of the mesh's first and last node (to 1e-12 of the mesh's length), else std::invalid_argument.
template <class Scalar, int Dim>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> spline_nodal_coordinates(const cubic_spline_curve<Scalar, Dim>& curve,
                                                                  const line_mesh<Scalar>& mesh) {
    using std::abs;
    const Scalar tolerance = Scalar(1e-12) * mesh.length();
    require_parameter(abs(curve.front() - mesh.node_at(0).s) <= tolerance, "spline_nodal_coordinates",
                      "first row's s (the mesh's first node)", "equal to it", curve.front(), "m");
    require_parameter(abs(curve.back() - mesh.node_at(mesh.node_count() - 1).s) <= tolerance,
                      "spline_nodal_coordinates", "last row's s (the mesh's last node)", "equal to it", curve.back(),
                      "m");
    constexpr int node_dofs = 2 * Dim;
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> q(static_cast<Eigen::Index>(node_dofs * mesh.node_count()));
    for (std::size_t j = 0; j < mesh.node_count(); ++j) {
        const Scalar s = mesh.node_at(j).s;
        const Eigen::Index at = static_cast<Eigen::Index>(node_dofs * j);
        q.template segment<Dim>(at) = curve.position(s);
        q.template segment<Dim>(at + Dim) = curve.derivative(s);
    }
    return q;
}

}  // namespace aancf
