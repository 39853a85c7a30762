#pragma once
/// @file water.hpp
/// The water a cable lies in, as the fluid loads (buoyancy.hpp, morison_drag.hpp) read it (THEORY.md section
/// 10.1): its density rho_w, the gravity g that defines "up" = -g/|g| and the height h = up . r of a point, the
/// height h_s of the free surface (a point is submerged where h < h_s), and the current U(h), uniform or
/// piecewise linear in the height between rows (h_i, U_i) and held at the first and last row beyond them.
///
///     aancf::water<double, 2> sea(1025.0, {0.0, -9.81}, 0.0, aancf::water_current<double, 2>::uniform({0.5, 0.0}));
///     aancf::buoyancy<double, 2> lift(sea, 0.0766);   // buoyancy.hpp
#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aancf/validation.hpp"

namespace aancf {

/// The current U(h) [m/s] as a function of the height h [m]: uniform, or piecewise linear between rows
/// (h_i, U_i) of strictly ascending heights and constant beyond the first and the last (THEORY.md section 10.1).
template <class Scalar = double, int Dim = 2>
class water_current {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    struct row {
        Scalar height;       ///< h_i [m]
        space_vector value;  ///< U_i [m/s]
    };

    /// Still water, U = 0.
    water_current() : rows_{{Scalar(0), space_vector::Zero()}} {}
    /// The same U [m/s] at every height.
    static water_current uniform(const space_vector& U) {
        require_parameter(is_finite(U.norm()), "water_current", "uniform current", "finite", U.norm(), "m/s");
        water_current current;
        current.rows_.front().value = U;
        return current;
    }
    /// U(h) linear between the rows, held beyond them; the heights strictly ascending (at least one row).
    static water_current piecewise_linear(std::vector<row> rows) {
        if (rows.empty()) throw std::invalid_argument("water_current: rows must not be empty");
        for (std::size_t i = 0; i < rows.size(); ++i) {
            require_parameter(is_finite(rows[i].height), "water_current", "row height", "finite", rows[i].height, "m");
            require_parameter(is_finite(rows[i].value.norm()), "water_current", "row current", "finite",
                              rows[i].value.norm(), "m/s");
            if (i > 0)
                require_parameter(rows[i].height > rows[i - 1].height, "water_current",
                                  ("height of row " + std::to_string(i)).c_str(),
                                  "greater than the previous row's (ascending)", rows[i].height, "m");
        }
        water_current current;
        current.rows_ = std::move(rows);
        return current;
    }

    /// U(h) [m/s].
    space_vector at(Scalar h) const {
        if (h <= rows_.front().height) return rows_.front().value;
        if (h >= rows_.back().height) return rows_.back().value;
        const std::size_t i = interval(h);
        return rows_[i].value + (h - rows_[i].height) * slope(i);
    }
    /// dU/dh [1/s]: the slope of the row interval [h_i, h_i+1) that h lies in, zero beyond the rows.
    space_vector gradient(Scalar h) const {
        if (rows_.size() == 1 || h < rows_.front().height || !(h < rows_.back().height)) return space_vector::Zero();
        return slope(interval(h));
    }
    /// True if U is the same at every height (one row).
    bool is_uniform() const { return rows_.size() == 1; }
    const std::vector<row>& rows() const { return rows_; }

private:
    /// The i with h_i <= h < h_i+1, for h inside the rows.
    std::size_t interval(Scalar h) const {
        std::size_t i = 0;
        while (i + 2 < rows_.size() && !(h < rows_[i + 1].height)) ++i;
        return i;
    }
    space_vector slope(std::size_t i) const {
        return (rows_[i + 1].value - rows_[i].value) / (rows_[i + 1].height - rows_[i].height);
    }
    std::vector<row> rows_;
};

/// The water: density, gravity (which defines up), free surface and current (THEORY.md section 10.1).
template <class Scalar = double, int Dim = 2>
class water {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;

    /// rho_w [kg/m^3] > 0, g [m/s^2] non-zero, h_s [m] the height of the free surface, U(h) the current.
    water(Scalar density, const space_vector& gravity, Scalar surface = 0, water_current<Scalar, Dim> current = {})
        : density_(density), gravity_(gravity), surface_(surface), current_(std::move(current)) {
        require_positive(density, "water", "density", "kg/m^3");
        require_parameter(is_finite(gravity.norm()) && gravity.norm() > 0, "water", "gravity",
                          "non-zero and finite (it defines up)", gravity.norm(), "m/s^2");
        require_parameter(is_finite(surface), "water", "surface", "finite", surface, "m");
        up_ = -gravity / gravity.norm();
    }

    Scalar density() const { return density_; }
    const space_vector& gravity() const { return gravity_; }
    /// |g| [m/s^2].
    Scalar gravity_magnitude() const { return gravity_.norm(); }
    /// up = -g/|g|.
    const space_vector& up() const { return up_; }
    /// h = up . r [m].
    Scalar height(const space_vector& r) const { return up_.dot(r); }
    Scalar surface() const { return surface_; }
    /// True where the point is below the free surface (h < h_s), where the fluid loads act.
    bool submerged(const space_vector& r) const { return height(r) < surface_; }
    const water_current<Scalar, Dim>& current() const { return current_; }

private:
    Scalar density_;
    space_vector gravity_, up_;
    Scalar surface_;
    water_current<Scalar, Dim> current_;
};

}  // namespace aancf
