#pragma once
/// @file obstacle_contact.hpp
/// Contact of the cable with a rigid circle (plane) or circular cylinder (space) that it touches from outside: a
/// sheave, a pulley, a capstan, fixed, moving or turning (THEORY.md section 11.1). With the centre c(t) (in space
/// a point on the axis, of unit direction a; P = I - a a^T, P = I in the plane), the distance rho = |P (r - c)|
/// of the cable's centre line from the centre or axis and the outward normal n = P (r - c) / rho, the penetration
/// is delta = R + d_h/2 - rho; where delta > 0 the obstacle pushes with the normal force per unit reference length
///     F_n = max(0, k d_h delta - c d_h n . (r_dot - c_dot))   along n
/// (the seabed's law, seabed_contact.hpp, on the normal relative to the moving centre; clipped so that the obstacle
/// never pulls) and resists slip by isotropic regularised Coulomb friction
///     f_fr = -mu F_n phi(u),   phi(u) = u / max(v_s, |u|),   u = (I - n n^T) (r_dot - v_o(r)),
/// against the obstacle's own rigid velocity at the cable's point, v_o(r) = c_dot + omega a x (r - c) (in the plane
/// a = +z): a cable that moves with the sheave as a rigid body, at its centre line's radius (the rope's pitch
/// radius), does not slip.
///
/// As the seabed's, the contact is two loads (the concept, line_load.hpp, asks of a load with a potential that its
/// force be that potential's gradient), added together by add_obstacle_contact:
///   obstacle_spring      f = k d_h delta n (delta > 0), V = k d_h delta^2 / 2: conservative;
///   obstacle_resistance  the rest, (F_n - k d_h delta) n + f_fr: the damping, the clip and the friction.
/// Neither acts on the slope. Both are integrated with 8 Gauss points per element by default, and with 4 on an
/// element that the contact touches whole (obstacle_touches_whole: no edge on it; THEORY.md section 11.1). An
/// element whose hull clears a fixed obstacle (obstacle_clears) is not integrated. Without damping and
/// friction the resistance is zero and add_obstacle_contact adds the spring alone. The spring's potential depends
/// on the time through c(t), so the resistance's dissipated power books the moving obstacle's work on it, -f_s .
/// c_dot, for the energy balance to close; a turning or moving obstacle can drive the cable (negative power). The
/// friction's tangent is not symmetric: a solver that factorises the symmetric part of the iteration matrix
/// converges slowly while the friction slips (bench/obstacle_cost.cpp).
///
///     aancf::rigid_obstacle<double, 2> sheave({aancf::time_function<>::constant(0.0),
///                                              aancf::time_function<>::constant(0.0)}, 0.5, 1e8, 1e4, 0.3);
///     aancf::add_obstacle_contact(cable, sheave, 0.02);
///     auto summary = aancf::obstacle_contact(cable, sheave, 0.02, t, q, q_dot);   // wrap angle, resultant
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "aancf/element/quadrature.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/loads/line_load.hpp"
#include "aancf/model/time_function.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// A rigid circle (Dim 2) or circular cylinder (Dim 3) that the cable can touch from outside.
template <class Scalar = double, int Dim = 2>
class rigid_obstacle {
    static_assert(Dim == 2 || Dim == 3, "rigid_obstacle: Dim must be 2 or 3");

public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    using space_matrix = Eigen::Matrix<Scalar, Dim, Dim>;

    /// centre: one time function per coordinate [m] (constant functions for a fixed obstacle; in space a point
    /// on the axis); radius R > 0 [m]; stiffness k > 0 [Pa/m]; damping c >= 0 [Pa s/m]; friction mu >= 0;
    /// friction_velocity v_s > 0 [m/s]; angular_velocity omega(t) [rad/s] about the axis (right hand; in the
    /// plane about +z); axis (Dim 3 only, non-zero, normalised here; ignored in the plane).
    /// Throws std::invalid_argument naming the parameter.
    rigid_obstacle(std::array<time_function<Scalar>, Dim> centre, Scalar radius, Scalar stiffness, Scalar damping = 0,
                   Scalar friction = 0, Scalar friction_velocity = Scalar(1e-3),
                   time_function<Scalar> angular_velocity = time_function<Scalar>::constant(0),
                   const space_vector& axis = space_vector::Unit(Dim - 1))
        : centre_(std::move(centre)),
          angular_velocity_(std::move(angular_velocity)),
          radius_(radius),
          stiffness_(stiffness),
          damping_(damping),
          friction_(friction),
          friction_velocity_(friction_velocity) {
        require_positive(radius, "rigid_obstacle", "radius", "m");
        require_positive(stiffness, "rigid_obstacle", "stiffness", "Pa/m");
        require_non_negative(damping, "rigid_obstacle", "damping", "Pa s/m");
        require_non_negative(friction, "rigid_obstacle", "friction");
        require_positive(friction_velocity, "rigid_obstacle", "friction_velocity", "m/s");
        fixed_ = true;
        for (int i = 0; i < Dim; ++i) fixed_ = fixed_ && std::strcmp(centre_[i].name(), "constant") == 0;
        steady_spin_ = std::strcmp(angular_velocity_.name(), "constant") == 0;
        if (fixed_)
            for (int i = 0; i < Dim; ++i) fixed_centre_(i) = centre_[i](0).value;
        if constexpr (Dim == 3) {
            require_parameter(is_finite(axis.norm()) && axis.norm() > 0, "rigid_obstacle", "axis",
                              "non-zero and finite", axis.norm());
            axis_ = axis / axis.norm();
            radial_projection_ = space_matrix::Identity() - axis_ * axis_.transpose();
            // a unit vector across the axis, from the coordinate axis least along it, and a x it: the angles' basis
            Eigen::Index least = 0;
            axis_.cwiseAbs().minCoeff(&least);
            first_ = (radial_projection_ * space_vector::Unit(least)).normalized();
            second_ = axis_.cross(first_);
        } else {
            axis_ = space_vector::Zero();
            radial_projection_ = space_matrix::Identity();
            first_ = space_vector::UnitX();
            second_ = space_vector::UnitY();
        }
        if (steady_spin_) spin_ = spin(angular_velocity_(0).value);
    }

    Scalar radius() const { return radius_; }
    Scalar stiffness() const { return stiffness_; }
    Scalar damping() const { return damping_; }
    Scalar friction() const { return friction_; }
    Scalar friction_velocity() const { return friction_velocity_; }
    /// The unit axis (Dim 3; zero in the plane, where the axis is +z).
    const space_vector& axis() const { return axis_; }
    /// True if every centre function is constant: the obstacle does not move (it may turn).
    bool fixed() const { return fixed_; }
    /// c(t) [m] and c_dot(t) [m/s].
    space_vector centre(Scalar t) const {
        if (fixed_) return fixed_centre_;
        space_vector c;
        for (int i = 0; i < Dim; ++i) c(i) = centre_[i](t).value;
        return c;
    }
    space_vector centre_velocity(Scalar t) const {
        if (fixed_) return space_vector::Zero();
        space_vector v;
        for (int i = 0; i < Dim; ++i) v(i) = centre_[i](t).rate;
        return v;
    }
    /// omega(t) [rad/s].
    Scalar angular_velocity(Scalar t) const { return angular_velocity_(t).value; }
    /// P d: d without its part along the axis (d itself in the plane).
    space_vector across_axis(const space_vector& d) const {
        if constexpr (Dim == 3)
            return d - axis_.dot(d) * axis_;
        else
            return d;
    }
    /// P = I - a a^T (I in the plane).
    const space_matrix& radial_projection() const { return radial_projection_; }
    /// W = omega [a]x, so that omega a x d = W d.
    space_matrix spin(Scalar omega) const {
        space_matrix W;
        if constexpr (Dim == 3)
            W << 0, -axis_(2), axis_(1), axis_(2), 0, -axis_(0), -axis_(1), axis_(0), 0;
        else
            W << 0, -1, 1, 0;
        return omega * W;
    }
    /// W(t) = omega(t) [a]x (kept once if omega is constant).
    space_matrix spin_at(Scalar t) const { return steady_spin_ ? spin_ : spin(angular_velocity(t)); }
    /// The obstacle's rigid velocity at r: v_o = c_dot + omega a x (r - c) [m/s].
    space_vector surface_velocity(const space_vector& r, Scalar t) const {
        return centre_velocity(t) + spin_at(t) * (r - centre(t));
    }
    /// penetration delta = R + d_h/2 - distance of r from the centre (plane) or the axis (space) [m]
    Scalar penetration(const space_vector& r, Scalar t, Scalar hydrodynamic_diameter) const {
        return radius_ + hydrodynamic_diameter / 2 - across_axis(r - centre(t)).norm();
    }
    /// The angle of r about the centre or axis [rad], in (-pi, pi] (in the plane from +x towards +y).
    Scalar angle_of(const space_vector& r, Scalar t) const {
        const space_vector d = r - centre(t);
        return std::atan2(second_.dot(d), first_.dot(d));
    }

private:
    std::array<time_function<Scalar>, Dim> centre_;
    time_function<Scalar> angular_velocity_;
    Scalar radius_, stiffness_, damping_, friction_, friction_velocity_;
    bool fixed_ = false, steady_spin_ = false;
    space_vector fixed_centre_ = space_vector::Zero();
    space_matrix spin_ = space_matrix::Zero();
    space_vector axis_, first_, second_;
    space_matrix radial_projection_;
};

/// Gauss points per element of the obstacle's loads on an element that the contact touches whole
/// (obstacle_touches_whole), in place of their `points`: the integrand has no edge there, and 4 points integrate
/// its smooth pressure to the cubic's own misfit of the arc (THEORY.md section 11.1).
inline constexpr int obstacle_smooth_points = 4;

/// True if the obstacle is fixed and the element of control points `hull` lies outside the contact distance R +
/// d_h/2 with a margin: some direction m across the axis (towards one of the control points, or their mean) has
/// m . (B_i - c) > R + d_h/2 for all four, by more than 1e-12 of the hull's scale, |c|_1 and R + d_h/2. Every
/// point of the element is then in that half-space, where rho >= m . (r - c) > R + d_h/2: the penetration computed
/// at a Gauss point is negative although its round-off is of the order of 1e-16 of that scale (seabed_clears'
/// margin). False for a moving obstacle (vanishes_on has no time) and for a state that is not finite.
template <class Scalar, int Dim>
bool obstacle_clears(const rigid_obstacle<Scalar, Dim>& obstacle, Scalar hydrodynamic_diameter,
                     const element_hull<Scalar, Dim>& hull) {
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    if (!obstacle.fixed() || !hull.finite) return false;
    const space_vector c = obstacle.centre(0);
    const Scalar reach = obstacle.radius() + hydrodynamic_diameter / 2;
    const Scalar margin = Scalar(1e-12) * (hull.scale + c.cwiseAbs().sum() + reach);
    Eigen::Matrix<Scalar, Dim, 4> d;
    for (int i = 0; i < 4; ++i) d.col(i) = obstacle.across_axis(hull.points.col(i) - c);
    if (!(d.colwise().squaredNorm().minCoeff() > reach * reach)) return false;  // a control point within reach
    const auto separates = [&](const space_vector& direction) {
        const Scalar length = direction.norm();
        if (!(length > 0)) return false;
        return ((direction / length).transpose() * d).minCoeff() - reach > margin;
    };
    if (separates(d.rowwise().sum())) return true;
    for (int i = 0; i < 4; ++i)
        if (separates(d.col(i))) return true;
    return false;
}

/// True if the obstacle is fixed and the element of control points `hull` lies inside the contact distance R + d_h/2
/// with obstacle_clears' margin: every control point's distance from the centre (plane) or the axis (space) is
/// below it, and so, the disk and the cylinder being convex, is every point of the element: the contact touches
/// all of it (the penetration is positive everywhere) and has no edge on it. False for a moving obstacle and for a
/// state that is not finite.
template <class Scalar, int Dim>
bool obstacle_touches_whole(const rigid_obstacle<Scalar, Dim>& obstacle, Scalar hydrodynamic_diameter,
                            const element_hull<Scalar, Dim>& hull) {
    if (!obstacle.fixed() || !hull.finite) return false;
    const Eigen::Matrix<Scalar, Dim, 1> c = obstacle.centre(0);
    const Scalar reach = obstacle.radius() + hydrodynamic_diameter / 2;
    const Scalar inner = reach - Scalar(1e-12) * (hull.scale + c.cwiseAbs().sum() + reach);
    Scalar farthest = 0;
    for (int i = 0; i < 4; ++i)
        farthest = std::max(farthest, obstacle.across_axis(hull.points.col(i) - c).squaredNorm());
    return inner > 0 && farthest < inner * inner;
}

namespace detail {
/// The geometry of a point against the obstacle: delta, rho, n and N = dn/dr = (P - n n^T) / rho.
template <class Scalar, int Dim>
struct obstacle_geometry {
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    using space_matrix = Eigen::Matrix<Scalar, Dim, Dim>;
    bool active = false;  ///< delta > 0 and rho > 0 (on the axis itself there is no normal: no force)
    Scalar delta = 0, rho = 0;
    space_vector centre, n;
    obstacle_geometry(const rigid_obstacle<Scalar, Dim>& obstacle, Scalar diameter, const space_vector& r, Scalar t)
        : centre(obstacle.centre(t)) {
        const space_vector d = obstacle.across_axis(r - centre);
        rho = d.norm();
        delta = obstacle.radius() + diameter / 2 - rho;
        active = delta > 0 && rho > 0;
        n = active ? (d / rho).eval() : space_vector::Zero().eval();
    }
    space_matrix normal_derivative(const rigid_obstacle<Scalar, Dim>& obstacle) const {
        return (obstacle.radial_projection() - n * n.transpose()) / rho;
    }
};
}  // namespace detail

/// The obstacle's elastic part, f = k d_h delta n where delta > 0 (THEORY.md section 11.1): conservative.
template <class Scalar = double, int Dim = 2>
class obstacle_spring {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    using space_matrix = Eigen::Matrix<Scalar, Dim, Dim>;

    /// On a cable of hydrodynamic diameter d_h [m] > 0, with `points` Gauss points per element (>= 4).
    obstacle_spring(const rigid_obstacle<Scalar, Dim>& obstacle, Scalar hydrodynamic_diameter, int points = 8)
        : obstacle_(obstacle), diameter_(hydrodynamic_diameter), points_(points) {
        require_positive(hydrodynamic_diameter, "obstacle_spring", "hydrodynamic diameter", "m");
        require_parameter(points >= 4, "obstacle_spring", "quadrature points", "at least 4", points);
    }

    const rigid_obstacle<Scalar, Dim>& obstacle() const { return obstacle_; }

    // --- the line-load requirements ---------------------------------------------------------------
    void force(const cable_point<Scalar, Dim>& p, line_force<Scalar, Dim>& f) const {
        const detail::obstacle_geometry<Scalar, Dim> g(obstacle_, diameter_, p.r, p.t);
        f.position =
            g.active ? (obstacle_.stiffness() * diameter_ * g.delta * g.n).eval() : space_vector::Zero().eval();
        f.slope.setZero();
    }
    /// K = k d_h (n n^T - delta N) on the position where delta > 0, N = (P - n n^T) / rho: symmetric.
    void stiffness(const cable_point<Scalar, Dim>& p, line_tangent<Scalar, Dim>& K) const {
        K.setZero();
        const detail::obstacle_geometry<Scalar, Dim> g(obstacle_, diameter_, p.r, p.t);
        if (!g.active) return;
        const Scalar kd = obstacle_.stiffness() * diameter_;
        K.template topLeftCorner<Dim, Dim>() = kd * (g.n * g.n.transpose() - g.delta * g.normal_derivative(obstacle_));
    }
    bool symmetric_tangent() const { return true; }
    /// V = k d_h delta^2 / 2 where delta > 0 [J/m].
    Scalar potential(const cable_point<Scalar, Dim>& p) const {
        const detail::obstacle_geometry<Scalar, Dim> g(obstacle_, diameter_, p.r, p.t);
        return g.active ? obstacle_.stiffness() * diameter_ * g.delta * g.delta / 2 : Scalar(0);
    }
    int quadrature_points() const { return points_; }
    /// True if the element clears a fixed obstacle (obstacle_clears).
    bool vanishes_on(const element_hull<Scalar, Dim>& hull) const {
        return obstacle_clears(obstacle_, diameter_, hull);
    }
    /// True if the contact touches the whole element (obstacle_touches_whole), which then takes
    /// smooth_quadrature_points() (THEORY.md section 11.1).
    bool smooth_on(const element_hull<Scalar, Dim>& hull) const {
        return obstacle_touches_whole(obstacle_, diameter_, hull);
    }
    int smooth_quadrature_points() const { return obstacle_smooth_points; }

private:
    rigid_obstacle<Scalar, Dim> obstacle_;
    Scalar diameter_;
    int points_;
};

/// The obstacle's dissipative part (THEORY.md section 11.1): f = (F_n - k d_h delta) n - mu F_n phi(u) where delta >
/// 0 (the damping, and the clip of F_n at zero, on the normal; the regularised friction on the tangent plane).
template <class Scalar = double, int Dim = 2>
class obstacle_resistance {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    using space_matrix = Eigen::Matrix<Scalar, Dim, Dim>;

    /// On a cable of hydrodynamic diameter d_h [m] > 0, with `points` Gauss points per element (>= 4).
    obstacle_resistance(const rigid_obstacle<Scalar, Dim>& obstacle, Scalar hydrodynamic_diameter, int points = 8)
        : obstacle_(obstacle), diameter_(hydrodynamic_diameter), points_(points) {
        require_positive(hydrodynamic_diameter, "obstacle_resistance", "hydrodynamic diameter", "m");
        require_parameter(points >= 4, "obstacle_resistance", "quadrature points", "at least 4", points);
    }

    const rigid_obstacle<Scalar, Dim>& obstacle() const { return obstacle_; }

    // --- the line-load requirements ---------------------------------------------------------------
    void force(const cable_point<Scalar, Dim>& p, line_force<Scalar, Dim>& f) const {
        f.slope.setZero();
        const contact c(*this, p);
        if (!c.geometry.active) {
            f.position.setZero();
            return;
        }
        f.position = (c.normal_force - c.spring_force) * c.geometry.n - c.normal_force * c.friction_direction;
    }
    /// K = -df/dr (THEORY.md section 11.1), exact away from the contact's edge, the clip and |u| = v_s.
    void stiffness(const cable_point<Scalar, Dim>& p, line_tangent<Scalar, Dim>& K) const {
        K.setZero();
        const contact c(*this, p);
        if (!c.geometry.active) return;
        const space_vector& n = c.geometry.n;
        const space_matrix N = c.geometry.normal_derivative(obstacle_);
        const Scalar kd = obstacle_.stiffness() * diameter_;
        if (c.clipped) {  // f = -k d delta n
            K.template topLeftCorner<Dim, Dim>() = -kd * n * n.transpose() + kd * c.geometry.delta * N;
            return;
        }
        const Scalar cd = obstacle_.damping() * diameter_;
        const space_vector Nw = N * c.relative_velocity;  // dv_n/dr = (N w)^T
        // dF_n/dr = -k d n^T - c d (N w)^T; f = -c d v_n n - F_n g
        const Eigen::Matrix<Scalar, 1, Dim> dFn = -kd * n.transpose() - cd * Nw.transpose();
        space_matrix df = -cd * (n * Nw.transpose() + c.normal_rate * N) - c.friction_direction * dFn;
        if (c.frictional) {
            // du/dr = -T W - ((n . g) I + n g^T) N, g = r_dot - v_o, T = I - n n^T
            const space_matrix I = space_matrix::Identity();
            const space_matrix T = I - n * n.transpose();
            const space_matrix du = -T * c.spin - (n.dot(c.slip_rate) * I + n * c.slip_rate.transpose()) * N;
            df -= (c.normal_force * obstacle_.friction()) * phi_jacobian(c.slip) * du;
        }
        K.template topLeftCorner<Dim, Dim>() = -df;
    }
    /// D = -df/dr_dot = c d_h (n - mu phi(u)) n^T + mu F_n phi'(u) (I - n n^T) (THEORY.md section 11.1).
    void damping(const cable_point<Scalar, Dim>& p, line_tangent<Scalar, Dim>& D) const {
        D.setZero();
        const contact c(*this, p);
        if (!c.geometry.active || c.clipped) return;
        const space_vector& n = c.geometry.n;
        const Scalar cd = obstacle_.damping() * diameter_;
        D.template topLeftCorner<Dim, Dim>() = cd * (n - c.friction_direction) * n.transpose();
        if (c.frictional)
            D.template topLeftCorner<Dim, Dim>() += (c.normal_force * obstacle_.friction()) * phi_jacobian(c.slip) *
                                                    (space_matrix::Identity() - n * n.transpose());
    }
    /// The power the contact takes out of the cable's mechanical energy [W/m]: -f . r_dot - f_s . c_dot, with f_s
    /// = k d_h delta n the spring's force (THEORY.md section 11.1: the spring's potential depends on the time
    /// through c(t), dV/dt = -f_s . (r_dot - c_dot), so the balance needs the obstacle's work on it). On a fixed
    /// obstacle -f . r_dot >= 0; a turning or moving one can drive the cable (it is then negative).
    Scalar dissipated_power(const cable_point<Scalar, Dim>& p) const {
        const contact c(*this, p);
        if (!c.geometry.active) return 0;
        const space_vector f = (c.normal_force - c.spring_force) * c.geometry.n - c.normal_force * c.friction_direction;
        return -f.dot(p.r_dot) - c.spring_force * c.geometry.n.dot(c.centre_velocity);
    }
    int quadrature_points() const { return points_; }
    /// True if the element clears a fixed obstacle (obstacle_clears): every part of the load is zero there.
    bool vanishes_on(const element_hull<Scalar, Dim>& hull) const {
        return obstacle_clears(obstacle_, diameter_, hull);
    }
    /// True if the contact touches the whole element (obstacle_touches_whole), which then takes
    /// smooth_quadrature_points() (THEORY.md section 11.1).
    bool smooth_on(const element_hull<Scalar, Dim>& hull) const {
        return obstacle_touches_whole(obstacle_, diameter_, hull);
    }
    int smooth_quadrature_points() const { return obstacle_smooth_points; }

private:
    /// The contact state at a point.
    struct contact {
        detail::obstacle_geometry<Scalar, Dim> geometry;
        bool clipped = false;
        bool frictional = false;                          ///< mu != 0 and the normal force non-zero (else g = 0)
        Scalar spring_force = 0, normal_force = 0;        ///< k d delta, F_n [N/m]
        Scalar normal_rate = 0;                           ///< v_n = n . (r_dot - c_dot) [m/s]
        space_vector centre_velocity, relative_velocity;  ///< c_dot, w = r_dot - c_dot
        space_vector slip_rate, slip;                     ///< g = r_dot - v_o(r), u = (I - n n^T) g
        space_matrix spin;                                ///< W = omega [a]x
        space_vector friction_direction;                  ///< mu phi(u): f_fr = -F_n mu phi(u)
        contact(const obstacle_resistance& load, const cable_point<Scalar, Dim>& p)
            : geometry(load.obstacle_, load.diameter_, p.r, p.t) {
            friction_direction.setZero();
            if (!geometry.active) return;
            const rigid_obstacle<Scalar, Dim>& obstacle = load.obstacle_;
            const space_vector& n = geometry.n;
            centre_velocity = obstacle.centre_velocity(p.t);
            relative_velocity = p.r_dot - centre_velocity;
            normal_rate = n.dot(relative_velocity);
            spring_force = obstacle.stiffness() * load.diameter_ * geometry.delta;
            const Scalar total = spring_force - obstacle.damping() * load.diameter_ * normal_rate;
            clipped = !(total > 0);
            normal_force = clipped ? Scalar(0) : total;
            frictional = obstacle.friction() != 0 && !clipped;
            if (!frictional) return;
            spin = obstacle.spin_at(p.t);
            slip_rate = relative_velocity - spin * (p.r - geometry.centre);
            slip = slip_rate - n.dot(slip_rate) * n;
            friction_direction = obstacle.friction() * load.phi(slip);
        }
    };
    /// phi(u) = u / max(v_s, |u|).
    space_vector phi(const space_vector& u) const { return u / std::max(obstacle_.friction_velocity(), u.norm()); }
    /// dphi/du: I / v_s below the slip speed, (I - u u^T/|u|^2)/|u| above.
    space_matrix phi_jacobian(const space_vector& u) const {
        const Scalar speed = u.norm();
        if (speed < obstacle_.friction_velocity()) return space_matrix::Identity() / obstacle_.friction_velocity();
        return (space_matrix::Identity() - u * u.transpose() / (speed * speed)) / speed;
    }

    rigid_obstacle<Scalar, Dim> obstacle_;
    Scalar diameter_;
    int points_;
};

/// Adds the obstacle's spring and resistance to problem (a cable_problem of the obstacle's Dim). Without damping
/// and friction (c = mu = 0) the resistance is zero (F_n = k d_h delta is never clipped) and only the spring is
/// added: the same forces and tangents at half the cost.
template <class Problem, class Scalar, int Dim>
void add_obstacle_contact(Problem& problem, const rigid_obstacle<Scalar, Dim>& obstacle, Scalar hydrodynamic_diameter,
                          int points = 8) {
    static_assert(Problem::dim == Dim, "add_obstacle_contact: the obstacle's Dim is not the problem's");
    problem.add_line_load(obstacle_spring<Scalar, Dim>(obstacle, hydrodynamic_diameter, points));
    if (obstacle.damping() != 0 || obstacle.friction() != 0)
        problem.add_line_load(obstacle_resistance<Scalar, Dim>(obstacle, hydrodynamic_diameter, points));
}

/// What the obstacle does on the cable at (t, q, q_dot).
template <class Scalar, int Dim>
struct obstacle_contact_summary {
    /// [rad] the angle the contact wraps the cable by: the turning, about the centre/axis, of the cable's tangent
    /// across the axis over each stretch in contact, summed (for a cable over a circle the geometric wrap, which the
    /// angle that the contact points span exceeds by the penalty's reach into the straight parts; more than 2 pi on
    /// a helix of several turns; 0 without contact)
    Scalar wrap_angle = 0;
    Scalar contact_force = 0;  ///< [N] |resultant| of the contact force (normal + friction) integrated along the cable
    Eigen::Matrix<Scalar, Dim, 1> resultant =
        Eigen::Matrix<Scalar, Dim, 1>::Zero();  ///< [N] that resultant, on the cable
};

/// What the obstacle does on the cable at (t, q, q_dot): the resultant Int f ds of its spring and resistance with
/// `points` Gauss points per element (as the loads are integrated), and the wrap angle (THEORY.md section 11.1):
/// along the cable, at its end nodes and every Gauss point in order of s, the signed turning of the tangent across
/// the axis between consecutive samples in contact, and between one in contact and one not up to the contact's
/// edge (the zero of delta between them, by bisection); each stretch in contact adds the size of its sum. It is
/// resolved to a fraction of an element's angle L_e/rho: the element that holds a point where the cable leaves the
/// obstacle has a linear curvature and turns partly outside the contact.
template <class Problem, class Scalar, int Dim>
obstacle_contact_summary<Scalar, Dim> obstacle_contact(const Problem& problem,
                                                       const rigid_obstacle<Scalar, Dim>& obstacle,
                                                       Scalar hydrodynamic_diameter, Scalar t,
                                                       const typename Problem::vector& q,
                                                       const typename Problem::vector& q_dot, int points = 8) {
    static_assert(Problem::dim == Dim, "obstacle_contact: the obstacle's Dim is not the problem's");
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    constexpr int node_dofs = 2 * Dim, element_dofs = 4 * Dim;
    const obstacle_spring<Scalar, Dim> spring(obstacle, hydrodynamic_diameter, points);
    const obstacle_resistance<Scalar, Dim> resistance(obstacle, hydrodynamic_diameter, points);
    const quadrature_rule<Scalar> rule = gauss_legendre_unit<Scalar>(points);
    const auto& mesh = problem.mesh();
    obstacle_contact_summary<Scalar, Dim> out;
    const auto element_coordinates = [&](std::size_t i) {
        return q.template segment<element_dofs>(static_cast<Eigen::Index>(node_dofs * i));
    };
    const auto shape_at = [&](std::size_t i, Scalar x) { return hermite_shape<Scalar>(x, mesh.element_length(i)); };
    const auto penetration = [&](const space_vector& r) { return obstacle.penetration(r, t, hydrodynamic_diameter); };
    // the samples along the cable: the first node, every Gauss point, the last node; each with its tangent across
    // the axis (the slope without its part along the axis)
    struct sample {
        std::size_t element;
        Scalar x, delta;
        space_vector tangent;
    };
    std::vector<sample> samples;
    samples.reserve(mesh.element_count() * rule.size() + 2);
    const auto add_sample = [&](std::size_t i, Scalar x, const space_vector& r, const space_vector& r_x) {
        samples.push_back({i, x, penetration(r), obstacle.across_axis(r_x)});
    };
    cable_point<Scalar, Dim> p;
    line_force<Scalar, Dim> fs, fr;
    p.t = t;
    for (std::size_t i = 0; i < mesh.element_count(); ++i) {
        const auto e = element_coordinates(i);
        const auto e_dot = q_dot.template segment<element_dofs>(static_cast<Eigen::Index>(node_dofs * i));
        const Scalar s0 = mesh.element_start(i), L_e = mesh.element_length(i);
        if (i == 0) add_sample(i, Scalar(0), e.template segment<Dim>(0), e.template segment<Dim>(Dim));
        for (std::size_t k = 0; k < rule.size(); ++k) {
            const Scalar x = rule.points[k] * L_e, w = rule.weights[k] * L_e;
            const hermite_shape_values<Scalar> shape = hermite_shape<Scalar>(x, L_e);
            p.s = s0 + x;
            p.r = interpolate(shape.value, e);
            p.r_x = interpolate(shape.dx, e);
            p.r_dot = interpolate(shape.value, e_dot);
            p.r_x_dot = interpolate(shape.dx, e_dot);
            spring.force(p, fs);
            resistance.force(p, fr);
            out.resultant += w * (fs.position + fr.position);
            add_sample(i, x, p.r, p.r_x);
        }
        if (i + 1 == mesh.element_count())
            add_sample(i, L_e, e.template segment<Dim>(2 * Dim), e.template segment<Dim>(3 * Dim));
    }
    // The turning of the tangent across the axis from u to v, signed about the axis (+z in the plane) [rad].
    const auto turning = [&](const space_vector& u, const space_vector& v) {
        Scalar sine;
        if constexpr (Dim == 3)
            sine = obstacle.axis().dot(u.cross(v));
        else
            sine = u(0) * v(1) - u(1) * v(0);
        return std::atan2(sine, u.dot(v));
    };
    // The tangent across the axis at the contact's edge between a sample in contact and the next or previous one
    // out of it: at the zero of delta along the cable found by bisection (in the element where delta changes
    // sign, which the node between them decides if they are in two elements).
    const auto edge_tangent = [&](const sample& in, const sample& out_of_contact) {
        std::size_t element = in.element;
        Scalar inside = in.x, outside = out_of_contact.x;
        if (in.element != out_of_contact.element) {
            const std::size_t later = std::max(in.element, out_of_contact.element);
            const bool in_is_later = in.element == later;
            if (penetration(element_coordinates(later).template segment<Dim>(0)) > 0) {  // the node is in contact
                element = out_of_contact.element;
                inside = in_is_later ? mesh.element_length(element) : Scalar(0);
            } else {
                outside = in_is_later ? Scalar(0) : mesh.element_length(element);
            }
        }
        for (int k = 0; k < 60; ++k) {
            const Scalar middle = (inside + outside) / 2;
            if (middle == inside || middle == outside) break;
            (penetration(interpolate(shape_at(element, middle).value, element_coordinates(element))) > 0 ? inside
                                                                                                         : outside) =
                middle;
        }
        return obstacle.across_axis(interpolate(shape_at(element, inside).dx, element_coordinates(element))).eval();
    };
    // Each stretch of consecutive samples in contact turns the cable by the signed sum of its samples' turnings,
    // from the edge where it starts to the edge where it ends; the wrap angle sums their sizes.
    Scalar stretch_turning = 0;
    for (std::size_t j = 1; j < samples.size(); ++j) {
        const sample &a = samples[j - 1], &b = samples[j];
        const bool a_in = a.delta > 0, b_in = b.delta > 0;
        if (a_in && b_in) stretch_turning += turning(a.tangent, b.tangent);
        if (!a_in && b_in) stretch_turning = turning(edge_tangent(b, a), b.tangent);
        if (a_in && !b_in) {
            stretch_turning += turning(a.tangent, edge_tangent(a, b));
            out.wrap_angle += std::abs(stretch_turning);
            stretch_turning = 0;
        }
    }
    if (!samples.empty() && samples.back().delta > 0) out.wrap_angle += std::abs(stretch_turning);
    out.contact_force = out.resultant.norm();
    return out;
}

}  // namespace aancf
