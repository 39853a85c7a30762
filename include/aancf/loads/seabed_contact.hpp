#pragma once
/// @file seabed_contact.hpp
/// Contact of the cable with a flat seabed as line loads (line_load.hpp), THEORY.md section 10.4. The bed is
/// the plane h = h_b (h = up . r, up = -g/|g|); at a point of penetration delta = h_b - h > 0 it pushes with
/// the normal force per unit reference length (MoorDyn's kBot, cBot on the diameter, clipped so that the
/// ground never pulls)
///     F_n = max(0, k d_h delta - c d_h dh/dt)   along up,
/// and resists slip by regularised Coulomb friction: the slip velocity v_g (the velocity projected on the
/// bed) splits along tau, the cable's tangent projected on the bed, into v_a = (v_g . tau) tau and v_l =
/// v_g - v_a, and
///     f_fr = -F_n (mu_a phi(v_a) + mu_l phi(v_l)),   phi(u) = u / max(v_s, |u|),
/// full friction mu F_n against the slip above the slip speed v_s, linear in it below (as MoorDyn-F's
/// friction with its static/kinetic ratio 1, its linear branch's slope set by v_s).
///
/// The concept (line_load.hpp) asks of a load with a potential that its force be that potential's gradient,
/// so the contact is two loads, added together by add_seabed_contact:
///   seabed_spring      f = k d_h delta up (delta > 0), V = k d_h delta^2 / 2: conservative;
///   seabed_resistance  the rest, (F_n - k d_h delta) up + f_fr: the bed's damping (and the clip) and the
///                      friction, dissipative (dissipated_power() = -f . r_dot >= 0).
/// Both are integrated with 8 Gauss points per element by default (THEORY.md section 10.4: the C1 cubic can
/// touch the bed between Gauss points; 8 points leave gaps of at most 0.18 L between them, 4 points 0.34 L).
/// An element that lies wholly above the bed (seabed_clears) is not integrated: its contact is exactly zero; one
/// that lies wholly in it (seabed_touches_whole) has no edge and takes 4 points, exact there for the spring.
///
///     aancf::seabed<double, 2> bed({0.0, -9.81}, -200.0, 3.0e6, 3.0e5);
///     aancf::add_seabed_contact(cable, bed, 0.0766);
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "aancf/loads/line_load.hpp"
#include "aancf/loads/water.hpp"
#include "aancf/validation.hpp"

namespace aancf {

/// A flat seabed: its height, its stiffness and damping per unit penetration and diameter, its friction.
template <class Scalar = double, int Dim = 2>
class seabed {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;

    /// g [m/s^2] non-zero (it defines up), h_b [m] the bed's height, k [Pa/m] > 0 (kBot), c [Pa s/m] >= 0 (cBot),
    /// mu_a, mu_l >= 0 the axial and lateral friction coefficients, v_s [m/s] > 0 the slip speed.
    seabed(const space_vector& gravity, Scalar height, Scalar stiffness, Scalar damping = 0, Scalar friction_axial = 0,
           Scalar friction_lateral = 0, Scalar slip_velocity = Scalar(0.01))
        : height_(height),
          stiffness_(stiffness),
          damping_(damping),
          friction_axial_(friction_axial),
          friction_lateral_(friction_lateral),
          slip_velocity_(slip_velocity) {
        require_parameter(is_finite(gravity.norm()) && gravity.norm() > 0, "seabed", "gravity",
                          "non-zero and finite (it defines up)", gravity.norm(), "m/s^2");
        require_parameter(is_finite(height), "seabed", "height", "finite", height, "m");
        require_positive(stiffness, "seabed", "stiffness", "Pa/m");
        require_non_negative(damping, "seabed", "damping", "Pa s/m");
        require_non_negative(friction_axial, "seabed", "friction_axial");
        require_non_negative(friction_lateral, "seabed", "friction_lateral");
        require_positive(slip_velocity, "seabed", "friction_velocity", "m/s");
        up_ = -gravity / gravity.norm();
    }

    const space_vector& up() const { return up_; }
    Scalar height() const { return height_; }
    Scalar stiffness() const { return stiffness_; }
    Scalar damping() const { return damping_; }
    Scalar friction_axial() const { return friction_axial_; }
    Scalar friction_lateral() const { return friction_lateral_; }
    Scalar slip_velocity() const { return slip_velocity_; }
    /// delta = h_b - up . r [m], positive where the point is in the bed.
    Scalar penetration(const space_vector& r) const { return height_ - up_.dot(r); }

private:
    space_vector up_;
    Scalar height_, stiffness_, damping_, friction_axial_, friction_lateral_, slip_velocity_;
};

/// Checks that `bed` lies in `fluid`: below its free surface, with the same up (the same gravity direction, to
/// 1e-12); throws std::invalid_argument naming the seabed's height or gravity otherwise.
template <class Scalar, int Dim>
void check_seabed_in_water(const seabed<Scalar, Dim>& bed, const water<Scalar, Dim>& fluid) {
    require_parameter(bed.height() < fluid.surface(), "seabed", "height", "below the water's surface", bed.height(),
                      "m");
    require_parameter((bed.up() - fluid.up()).norm() <= Scalar(1e-12), "seabed", "gravity",
                      "along the water's gravity (|up_bed - up_water|)", (bed.up() - fluid.up()).norm());
}

/// F_n = max(0, k d_h delta - c d_h dh/dt) for delta > 0, else 0 [N/m]: the bed's normal force per unit
/// reference length on a cable of hydrodynamic diameter d_h at the point (position r, velocity r_dot).
template <class Scalar, int Dim>
Scalar seabed_normal_force(const seabed<Scalar, Dim>& bed, Scalar hydrodynamic_diameter,
                           const Eigen::Matrix<Scalar, Dim, 1>& r, const Eigen::Matrix<Scalar, Dim, 1>& r_dot) {
    const Scalar delta = bed.penetration(r);
    if (!(delta > 0)) return 0;
    return std::max(Scalar(0), hydrodynamic_diameter * (bed.stiffness() * delta - bed.damping() * bed.up().dot(r_dot)));
}

/// True if the element of control points `hull` lies above the bed with a margin: its lowest control point
/// (and so every point of it) is higher than h_b by more than 1e-12 of the hull's scale
/// and |h_b|. The penetration computed at a Gauss point is then negative although its round-off is of the order of
/// 1e-16 of that scale, so that a point's contact is zero exactly where the element is skipped; an element that
/// clears the bed by less (1e-9 m on a cable of 1 km) is integrated. False for a state that is not finite.
/// (The element lies in the hull, line_load.hpp: element_hull; the height is linear in r, so its least value on
/// the hull is at a control point.)
template <class Scalar, int Dim>
bool seabed_clears(const seabed<Scalar, Dim>& bed, const element_hull<Scalar, Dim>& hull) {
    const Scalar lowest = (bed.up().transpose() * hull.points).minCoeff();
    return hull.finite && lowest - bed.height() > Scalar(1e-12) * (hull.scale + std::abs(bed.height()));
}

/// True if the element of control points `hull` lies below the bed with seabed_clears' margin: its highest control
/// point (and so every point of it) is lower than h_b. The contact then touches the whole element and has no edge
/// on it. False for a state that is not finite.
template <class Scalar, int Dim>
bool seabed_touches_whole(const seabed<Scalar, Dim>& bed, const element_hull<Scalar, Dim>& hull) {
    const Scalar highest = (bed.up().transpose() * hull.points).maxCoeff();
    return hull.finite && bed.height() - highest > Scalar(1e-12) * (hull.scale + std::abs(bed.height()));
}

/// Gauss points per element of the bed's loads on an element that lies wholly in the bed (seabed_touches_whole), in
/// place of their `points`: there the spring's force is linear in r and 4 points integrate it exactly (degree 6),
/// as they do the resistance's without friction where F_n is not clipped (THEORY.md section 10.4).
inline constexpr int seabed_smooth_points = 4;

/// The bed's elastic part, f = k d_h delta up where delta > 0 (THEORY.md section 10.4): conservative.
template <class Scalar = double, int Dim = 2>
class seabed_spring {
public:
    /// On a cable of hydrodynamic diameter d_h [m] > 0, with `points` Gauss points per element (>= 4).
    seabed_spring(const seabed<Scalar, Dim>& bed, Scalar hydrodynamic_diameter, int points = 8)
        : bed_(bed), diameter_(hydrodynamic_diameter), points_(points) {
        require_positive(hydrodynamic_diameter, "seabed_spring", "hydrodynamic diameter", "m");
        require_parameter(points >= 4, "seabed_spring", "quadrature points", "at least 4", points);
    }

    // --- the line-load requirements ---------------------------------------------------------------
    void force(const cable_point<Scalar, Dim>& p, line_force<Scalar, Dim>& f) const {
        const Scalar delta = bed_.penetration(p.r);
        f.position = delta > 0 ? (bed_.stiffness() * diameter_ * delta * bed_.up()).eval()
                               : Eigen::Matrix<Scalar, Dim, 1>::Zero().eval();
        f.slope.setZero();
    }
    /// K = k d_h up up^T on the position where delta > 0.
    void stiffness(const cable_point<Scalar, Dim>& p, line_tangent<Scalar, Dim>& K) const {
        K.setZero();
        if (bed_.penetration(p.r) > 0)
            K.template topLeftCorner<Dim, Dim>() = bed_.stiffness() * diameter_ * bed_.up() * bed_.up().transpose();
    }
    /// V = k d_h delta^2 / 2 where delta > 0 [J/m].
    Scalar potential(const cable_point<Scalar, Dim>& p) const {
        const Scalar delta = std::max(Scalar(0), bed_.penetration(p.r));
        return bed_.stiffness() * diameter_ * delta * delta / 2;
    }
    int quadrature_points() const { return points_; }
    /// True if the element lies above the bed: no force, tangent or potential on it (seabed_clears).
    bool vanishes_on(const element_hull<Scalar, Dim>& hull) const { return seabed_clears(bed_, hull); }
    /// True if the element lies wholly in the bed (seabed_touches_whole): it takes smooth_quadrature_points().
    bool smooth_on(const element_hull<Scalar, Dim>& hull) const { return seabed_touches_whole(bed_, hull); }
    int smooth_quadrature_points() const { return seabed_smooth_points; }

private:
    seabed<Scalar, Dim> bed_;
    Scalar diameter_;
    int points_;
};

/// The bed's dissipative part (THEORY.md section 10.4): f = (F_n - k d_h delta) up + f_fr where delta > 0 (the
/// damping, and the clip of F_n at zero, on the normal; the regularised friction along the bed).
template <class Scalar = double, int Dim = 2>
class seabed_resistance {
public:
    using space_vector = Eigen::Matrix<Scalar, Dim, 1>;
    using space_matrix = Eigen::Matrix<Scalar, Dim, Dim>;

    /// On a cable of hydrodynamic diameter d_h [m] > 0, with `points` Gauss points per element (>= 4).
    seabed_resistance(const seabed<Scalar, Dim>& bed, Scalar hydrodynamic_diameter, int points = 8)
        : bed_(bed), diameter_(hydrodynamic_diameter), points_(points) {
        require_positive(hydrodynamic_diameter, "seabed_resistance", "hydrodynamic diameter", "m");
        require_parameter(points >= 4, "seabed_resistance", "quadrature points", "at least 4", points);
    }

    // --- the line-load requirements ---------------------------------------------------------------
    void force(const cable_point<Scalar, Dim>& p, line_force<Scalar, Dim>& f) const {
        f.slope.setZero();
        f.position.setZero();
        const contact c(*this, p);
        if (!c.active) return;
        f.position = (c.normal_force - c.spring_force) * bed_.up() - c.normal_force * c.friction_direction;
    }
    /// K = -df/d(r, r_x) (THEORY.md section 10.4), exact away from the bed's edge, the clip and |v| = v_s.
    void stiffness(const cable_point<Scalar, Dim>& p, line_tangent<Scalar, Dim>& K) const {
        K.setZero();
        const contact c(*this, p);
        if (!c.active) return;
        const space_vector& n = bed_.up();
        const Scalar kd = bed_.stiffness() * diameter_;
        // -d/dr of (F_n - k d delta) n and of -F_n g, with dF_n/dr = -k d n^T (unclipped) or 0 (clipped)
        if (c.clipped)
            K.template topLeftCorner<Dim, Dim>() = -kd * n * n.transpose();
        else
            K.template topLeftCorner<Dim, Dim>() = -kd * c.friction_direction * n.transpose();
        // through tau: dv_a/dr_x = (tau v_g^T + (tau . v_g) I) dtau/dr_x, dv_l/dr_x = -dv_a/dr_x
        if (c.frictional && c.normal_force > 0 && c.ground_slope > 0) {
            const space_matrix I = space_matrix::Identity();
            const space_matrix dtau = (I - c.tau * c.tau.transpose()) * (I - n * n.transpose()) / c.ground_slope;
            const space_matrix dva = (c.tau * c.v_ground.transpose() + c.tau.dot(c.v_ground) * I) * dtau;
            K.template topRightCorner<Dim, Dim>() = c.normal_force *
                                                    (bed_.friction_axial() * phi_jacobian(c.v_axial) -
                                                     bed_.friction_lateral() * phi_jacobian(c.v_lateral)) *
                                                    dva;
        }
    }
    /// D = -df/dr_dot (THEORY.md section 10.4).
    void damping(const cable_point<Scalar, Dim>& p, line_tangent<Scalar, Dim>& D) const {
        D.setZero();
        const contact c(*this, p);
        if (!c.active || c.clipped) return;
        const space_vector& n = bed_.up();
        const Scalar cd = bed_.damping() * diameter_;
        if (!c.frictional) {  // the friction's term below is +-0 (mu_a = mu_l = 0): left out
            D.template topLeftCorner<Dim, Dim>() = cd * (n - c.friction_direction) * n.transpose();
            return;
        }
        const space_matrix I = space_matrix::Identity();
        const space_matrix axial = c.tau * c.tau.transpose(), lateral = I - n * n.transpose() - axial;
        D.template topLeftCorner<Dim, Dim>() =
            cd * (n - c.friction_direction) * n.transpose() +
            c.normal_force * (bed_.friction_axial() * phi_jacobian(c.v_axial) * axial +
                              bed_.friction_lateral() * phi_jacobian(c.v_lateral) * lateral);
    }
    /// -f . r_dot >= 0 [W/m]: the bed's damping (c d_h (dh/dt)^2, or k d_h delta dh/dt where clipped) and the
    /// friction's F_n (mu_a phi(v_a) . v_a + mu_l phi(v_l) . v_l).
    Scalar dissipated_power(const cable_point<Scalar, Dim>& p) const {
        line_force<Scalar, Dim> f;
        force(p, f);
        return -f.position.dot(p.r_dot);
    }
    int quadrature_points() const { return points_; }
    /// True if the element lies above the bed: delta <= 0 at each of its points, where every part of the load
    /// is zero (seabed_clears).
    bool vanishes_on(const element_hull<Scalar, Dim>& hull) const { return seabed_clears(bed_, hull); }
    /// True if the bed has no friction, the element lies wholly in it (seabed_touches_whole) and F_n is not clipped
    /// anywhere on it (k delta - c up . r_dot, linear in (r, r_dot), positive at the four pairs of control points):
    /// the force -c d_h (up . r_dot) up is then linear in the rates, and the element takes
    /// smooth_quadrature_points(), which integrate it exactly. (With friction, the rule's change where an element
    /// lands would change its force by the quadrature's error: a jump that costs Newton more than 4 points save.)
    bool smooth_on(const element_hull<Scalar, Dim>& hull) const {
        if (bed_.friction_axial() != 0 || bed_.friction_lateral() != 0 || !seabed_touches_whole(bed_, hull))
            return false;
        const Eigen::Matrix<Scalar, 1, 4> total =
            bed_.stiffness() * (bed_.height() - (bed_.up().transpose() * hull.points).array()).matrix() -
            bed_.damping() * (bed_.up().transpose() * hull.rates);
        return total.minCoeff() > 0;
    }
    int smooth_quadrature_points() const { return seabed_smooth_points; }

private:
    /// The contact state at a point.
    struct contact {
        bool active = false, clipped = false;
        bool frictional = false;                    ///< mu_a or mu_l non-zero (else tau and the slips are not set)
        Scalar spring_force = 0, normal_force = 0;  ///< k d delta, F_n [N/m]
        Scalar ground_slope = 0;                    ///< |P_g r_x|, the slope's length on the bed
        space_vector tau, v_ground, v_axial, v_lateral;
        space_vector friction_direction;  ///< g = mu_a phi(v_a) + mu_l phi(v_l): f_fr = -F_n g
        contact(const seabed_resistance& load, const cable_point<Scalar, Dim>& p) {
            const seabed<Scalar, Dim>& bed = load.bed_;
            const Scalar delta = bed.penetration(p.r);
            if (!(delta > 0)) return;
            active = true;
            const space_vector& n = bed.up();
            spring_force = bed.stiffness() * load.diameter_ * delta;
            const Scalar total = spring_force - bed.damping() * load.diameter_ * n.dot(p.r_dot);
            clipped = !(total > 0);
            normal_force = clipped ? Scalar(0) : total;
            frictional = bed.friction_axial() != 0 || bed.friction_lateral() != 0;
            if (!frictional) {  // g = 0 mu phi(v): +-0, and not finite where the rates are not, as that product
                friction_direction = Scalar(0) * p.r_dot;
                return;
            }
            v_ground = p.r_dot - n.dot(p.r_dot) * n;
            const space_vector slope_on_ground = p.r_x - n.dot(p.r_x) * n;
            ground_slope = slope_on_ground.norm();
            tau = ground_slope > 0 ? (slope_on_ground / ground_slope).eval() : space_vector::Zero().eval();
            v_axial = tau.dot(v_ground) * tau;
            v_lateral = v_ground - v_axial;
            friction_direction =
                bed.friction_axial() * load.phi(v_axial) + bed.friction_lateral() * load.phi(v_lateral);
        }
    };
    /// phi(u) = u / max(v_s, |u|).
    space_vector phi(const space_vector& u) const { return u / std::max(bed_.slip_velocity(), u.norm()); }
    /// dphi/du: I / v_s below the slip speed, (I - u u^T/|u|^2)/|u| above.
    space_matrix phi_jacobian(const space_vector& u) const {
        const Scalar speed = u.norm();
        if (speed < bed_.slip_velocity()) return space_matrix::Identity() / bed_.slip_velocity();
        return (space_matrix::Identity() - u * u.transpose() / (speed * speed)) / speed;
    }

    seabed<Scalar, Dim> bed_;
    Scalar diameter_;
    int points_;
};

/// Adds the seabed's contact to `problem` (a cable_problem of the seabed's Dim): its spring and its resistance.
template <class Problem, class Scalar, int Dim>
void add_seabed_contact(Problem& problem, const seabed<Scalar, Dim>& bed, Scalar hydrodynamic_diameter,
                        int points = 8) {
    problem.add_line_load(seabed_spring<Scalar, Dim>(bed, hydrodynamic_diameter, points));
    problem.add_line_load(seabed_resistance<Scalar, Dim>(bed, hydrodynamic_diameter, points));
}

}  // namespace aancf
