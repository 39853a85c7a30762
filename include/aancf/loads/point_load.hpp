#pragma once
/// @file point_load.hpp
/// The point-load concept: a load on the coordinates x = [r_j; r_x,j] of one node, as the point forces of
/// point_loads.hpp are (a spring to a fixed point, a buoy, a winch's pull are others). A new one is a new type
/// that meets the requirements below, added with cable_problem::add_point_load; the problem is not edited
/// for it. It follows its node (by stable id) through divides and merges, and the node cannot be merged away.
///
/// Requirements on a point-load type P, for the problem's Scalar and Dim, `x` a const nodal_state<Scalar, Dim>&
/// (the node's [r; r_x], 2 Dim entries) and `t` the time [s]:
///   p.node_id                  REQUIRED. The node's stable id (a std::size_t member).
///   p.nodal_force(t, x, F)     REQUIRED. Fills the nodal_state<Scalar, Dim>& F: the generalised force on
///                              [r; r_x] [N, N m].
///   p.nodal_stiffness(t, x, K) optional. K = -dF/dx, a line_tangent<Scalar, Dim>& (2 Dim x 2 Dim), exact
///                              where smooth; without it the load adds nothing to the iteration matrix.
///   p.nodal_potential(t, x)    optional. V [J] with F = -dV/dx (cable_problem::point_load_potential).
/// The problem sums point loads after the line loads, scaled by the load factor as every load.
///
///     struct anchor_spring {   // a linear spring k [N/m] from node `node_id` to the fixed point p0
///         std::size_t node_id;
///         double k;
///         Eigen::Vector2d p0;
///         void nodal_force(double, const aancf::nodal_state<double, 2>& x, aancf::nodal_state<double, 2>& F) const {
///             F << -k * (x.head<2>() - p0), 0, 0;
///         }
///     };
///     cable.add_point_load(anchor_spring{tip_id, 50.0, {3, 0}});
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>

#include "aancf/loads/line_load.hpp"

namespace aancf {

/// A node's coordinates [r; r_x] (2 Dim entries), or a generalised force on them.
template <class Scalar, int Dim>
using nodal_state = Eigen::Matrix<Scalar, 2 * Dim, 1>;

namespace detail {
template <class P, class S, int D, class = void>
struct has_nodal_force : std::false_type {};
template <class P, class S, int D>
struct has_nodal_force<
    P, S, D,
    std::void_t<decltype(std::declval<const P&>().nodal_force(S(), std::declval<const nodal_state<S, D>&>(),
                                                              std::declval<nodal_state<S, D>&>())),
                std::enable_if_t<std::is_convertible_v<decltype(std::declval<const P&>().node_id), std::size_t>>>>
    : std::true_type {};
template <class P, class S, int D, class = void>
struct has_nodal_stiffness : std::false_type {};
template <class P, class S, int D>
struct has_nodal_stiffness<P, S, D,
                           std::void_t<decltype(std::declval<const P&>().nodal_stiffness(
                               S(), std::declval<const nodal_state<S, D>&>(), std::declval<line_tangent<S, D>&>()))>>
    : std::true_type {};
template <class P, class S, int D, class = void>
struct has_nodal_potential : std::false_type {};
template <class P, class S, int D>
struct has_nodal_potential<
    P, S, D,
    std::enable_if_t<std::is_convertible_v<
        decltype(std::declval<const P&>().nodal_potential(S(), std::declval<const nodal_state<S, D>&>())), S>>>
    : std::true_type {};
}  // namespace detail

/// True if P meets the point-load requirements for Scalar and Dim (see the file comment).
template <class P, class Scalar, int Dim>
inline constexpr bool is_point_load_v = detail::has_nodal_force<P, Scalar, Dim>::value;
template <class P, class Scalar, int Dim>
inline constexpr bool point_load_has_stiffness_v = detail::has_nodal_stiffness<P, Scalar, Dim>::value;
template <class P, class Scalar, int Dim>
inline constexpr bool point_load_has_potential_v = detail::has_nodal_potential<P, Scalar, Dim>::value;

/// Compile-time check with a readable message; called where a point load is added to a problem.
template <class P, class Scalar, int Dim>
constexpr void check_point_load() {
    static_assert(is_point_load_v<P, Scalar, Dim>,
                  "aancf: this type does not meet the point-load requirements: it needs a member `std::size_t "
                  "node_id` and `void nodal_force(Scalar t, const aancf::nodal_state<Scalar, Dim>& x, "
                  "aancf::nodal_state<Scalar, Dim>& F) const` for the problem's Scalar and Dim (see "
                  "aancf/loads/point_load.hpp)");
}

/// One point load of any type, behind one interface (one virtual call per load and evaluation).
template <class Scalar, int Dim>
class any_point_load {
public:
    using state = nodal_state<Scalar, Dim>;
    using tangent = line_tangent<Scalar, Dim>;

    template <class P, class = std::enable_if_t<!std::is_same_v<std::decay_t<P>, any_point_load>>>
    any_point_load(P load) : self_(std::make_unique<model<std::decay_t<P>>>(std::move(load))) {
        static_assert((check_point_load<std::decay_t<P>, Scalar, Dim>(), true));
    }
    any_point_load(const any_point_load& other) : self_(other.self_->clone()) {}
    any_point_load& operator=(const any_point_load& other) {
        if (this != &other) self_ = other.self_->clone();
        return *this;
    }
    any_point_load(any_point_load&&) noexcept = default;
    any_point_load& operator=(any_point_load&&) noexcept = default;

    std::size_t node_id() const { return self_->node_id(); }
    void force(Scalar t, const state& x, state& F) const { self_->force(t, x, F); }
    /// False if the load has no stiffness (then stiffness() gives zero).
    bool has_stiffness() const { return self_->has_stiffness(); }
    void stiffness(Scalar t, const state& x, tangent& K) const { self_->stiffness(t, x, K); }
    /// V [J] (0 for a load without one).
    Scalar potential(Scalar t, const state& x) const { return self_->potential(t, x); }
    template <class P>
    const P* target() const {
        const auto* m = dynamic_cast<const model<P>*>(self_.get());
        return m ? &m->load : nullptr;
    }

private:
    struct concept_base {
        virtual ~concept_base() = default;
        virtual std::unique_ptr<concept_base> clone() const = 0;
        virtual std::size_t node_id() const = 0;
        virtual void force(Scalar, const state&, state&) const = 0;
        virtual bool has_stiffness() const = 0;
        virtual void stiffness(Scalar, const state&, tangent&) const = 0;
        virtual Scalar potential(Scalar, const state&) const = 0;
    };
    template <class P>
    struct model final : concept_base {
        P load;
        explicit model(P l) : load(std::move(l)) {}
        std::unique_ptr<concept_base> clone() const override { return std::make_unique<model>(*this); }
        std::size_t node_id() const override { return load.node_id; }
        void force(Scalar t, const state& x, state& F) const override { load.nodal_force(t, x, F); }
        bool has_stiffness() const override { return point_load_has_stiffness_v<P, Scalar, Dim>; }
        void stiffness(Scalar t, const state& x, tangent& K) const override {
            if constexpr (point_load_has_stiffness_v<P, Scalar, Dim>)
                load.nodal_stiffness(t, x, K);
            else
                K.setZero();
        }
        Scalar potential(Scalar t, const state& x) const override {
            if constexpr (point_load_has_potential_v<P, Scalar, Dim>)
                return load.nodal_potential(t, x);
            else
                return Scalar(0);
        }
    };
    std::unique_ptr<concept_base> self_;
};

}  // namespace aancf
