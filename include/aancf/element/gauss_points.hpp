#pragma once
/// @file gauss_points.hpp
/// The Gauss points of an element's integrals (THEORY.md section 1.5): how many for the axial and the bending
/// term, and the tables of weights and shape derivatives at them, scaled to an element's length and shared by
/// the elements of equal length.
#include <Eigen/Core>
#include <map>
#include <memory>
#include <mutex>
#include <type_traits>
#include <utility>
#include <vector>

#include "aancf/element/quadrature.hpp"
#include "aancf/element/shape_functions.hpp"

namespace aancf {

/// Gauss points for the axial and the bending integral. Defaults 5 and 3: exact for the Green-Lagrange
/// axial energy density of a cubic (degree 8 integrand needs 5 points), and the usual reduced choice for
/// bending that established codes make.
struct quadrature_orders {
    int axial = 5;
    int bending = 3;
};

namespace detail {
/// A Gauss point on the unit element: weight w (summing to 1), and the shape derivatives with respect to
/// xi of S1, S2/L, S3, S4/L (first) and their second derivatives. An element of length L scales them by
/// (1/L, 1, 1/L, 1) and (1/L^2, 1/L, 1/L^2, 1/L) to get S_x and S_xx, and w by L.
template <class Scalar>
struct unit_gauss_point {
    Scalar weight;
    Eigen::Matrix<Scalar, 4, 1> d_xi, d_xi2;
};

/// The n-point table on the unit element, built once per order (gauss_points() scales it).
template <class Scalar>
const std::vector<unit_gauss_point<Scalar>>& unit_gauss_points(int order) {
    static std::mutex mutex;
    static std::array<std::unique_ptr<const std::vector<unit_gauss_point<Scalar>>>, 65> tables;
    const std::lock_guard<std::mutex> lock(mutex);
    auto& table = tables.at(static_cast<std::size_t>(order));
    if (!table) {
        const quadrature_rule<Scalar> rule = gauss_legendre_unit<Scalar>(order);
        auto points = std::make_unique<std::vector<unit_gauss_point<Scalar>>>();
        for (std::size_t i = 0; i < rule.size(); ++i) {
            const auto s = hermite_shape<Scalar>(rule.points[i], Scalar(1));  // on L = 1: d/dx = d/dxi
            points->push_back({rule.weights[i], s.dx, s.dxx});
        }
        table = std::move(points);
    }
    return *table;
}

/// A Gauss point of an element of length L: its weight times L, and S_k,x and S_k,xx there.
template <class Scalar>
struct gauss_point {
    Scalar weight;
    Eigen::Matrix<Scalar, 4, 1> dx, dxx;
};
template <class Scalar>
using gauss_table = std::vector<gauss_point<Scalar>>;

/// The unit table of `order` scaled to an element of `length` into `table` (resized, its storage kept): w L, d_xi
/// (1/L, 1, 1/L, 1), d_xi2 (1/L^2, 1/L, 1/L^2, 1/L).
template <class Scalar>
void scale_gauss_table(int order, Scalar length, gauss_table<Scalar>& table) {
    const Scalar inverse = 1 / length;
    Eigen::Matrix<Scalar, 4, 1> dx_scale, dxx_scale;
    dx_scale << inverse, Scalar(1), inverse, Scalar(1);
    dxx_scale << inverse * inverse, inverse, inverse * inverse, inverse;
    const std::vector<unit_gauss_point<Scalar>>& unit = unit_gauss_points<Scalar>(order);
    table.resize(unit.size());
    for (std::size_t k = 0; k < unit.size(); ++k)
        table[k] = {unit[k].weight * length, unit[k].d_xi.cwiseProduct(dx_scale),
                    unit[k].d_xi2.cwiseProduct(dxx_scale)};
}

/// A new table of `order` for an element of `length` (scale_gauss_table).
template <class Scalar>
std::shared_ptr<const gauss_table<Scalar>> make_gauss_table(int order, Scalar length) {
    auto table = std::make_shared<gauss_table<Scalar>>();
    scale_gauss_table(order, length, *table);
    return table;
}

/// The table of `order` for an element of `length` [m], shared by all elements of that order and (bit for bit)
/// length while one of them holds it: a uniform mesh, and the halvings of an adaptive one, keep one table per
/// length, so that the element holds two pointers and the points stay in cache (measured, reading them instead of
/// scaling the unit table at every point takes 8 % off the planar element's forces). Thread-safe. A Scalar that is
/// not a floating-point type (automatic differentiation) gets a table of its own.
template <class Scalar>
std::shared_ptr<const gauss_table<Scalar>> gauss_points(int order, Scalar length) {
    if constexpr (!std::is_floating_point_v<Scalar>) {
        return make_gauss_table(order, length);
    } else {
        using key = std::pair<int, Scalar>;
        static std::mutex mutex;
        static std::map<key, std::weak_ptr<const gauss_table<Scalar>>> tables;
        static std::size_t prune_at = 64;
        const std::lock_guard<std::mutex> lock(mutex);
        auto& slot = tables[key(order, length)];
        if (auto table = slot.lock()) return table;
        std::shared_ptr<const gauss_table<Scalar>> table = make_gauss_table(order, length);
        slot = table;
        if (tables.size() >= prune_at) {  // forget the lengths no element has any more
            for (auto it = tables.begin(); it != tables.end();)
                it = it->second.expired() ? tables.erase(it) : std::next(it);
            prune_at = 2 * tables.size() + 64;
        }
        return table;
    }
}
}  // namespace detail

}  // namespace aancf
