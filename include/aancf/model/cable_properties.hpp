#pragma once
/// @file cable_properties.hpp
/// Section and material data of a cable as the element uses them, in SI units (THEORY.md sections 1 and 5):
/// the axial stiffness EA, the bending stiffness EI, the mass per length rho A and one Kelvin-Voigt time for
/// each term. A section is given in whichever form a reference states it:
///
///     using props = aancf::cable_properties<double>;
///     auto steel  = props::circular(2e9, 7800, 0.01, 0.1);          // E [Pa], rho [kg/m^3], d [m], C [s]
///     auto beam   = props::section(2e11, 7800, 1e-4, 8.33e-10);      // E, rho, A [m^2], I [m^4]
///     auto rope   = props::resultants(1e6, 0.0, 0.5);                 // EA [N], EI [N m^2], rho A [kg/m]
///     auto split  = props::resultants(1e6, 833.3, 78).with_damping(0.05, 0.1);  // axial, bending times [s]
///     steel.validate();   // throws std::invalid_argument naming a bad parameter
///
/// The names of the fields are the keys of a scenario file (EA, EI, rhoA, damping_axial, damping_bending).
///
/// EI = 0 is a pure cable: the element drops its bending term. Its elastic stiffness has no transverse part
/// where the cable is not stretched, so a static problem is well posed only from a configuration in which
/// every element is in tension (aancf::static_solver checks that, cable_problem::check_model says which
/// element is slack); a dynamic one always is (the mass matrix carries the iteration), and a modal analysis
/// reports the transverse mechanisms of a slack pure cable as zero frequencies.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "aancf/validation.hpp"

namespace aancf {

/// Which rate of the bending measure the Kelvin-Voigt term damps in space (docs/SPATIAL.md section 2). In the plane
/// both are the planar element's form, C kappa_dot (the curvature is a scalar there, and rotation-invariant).
enum class damping_form {
    /// The rate of the curvature magnitude, d|kappa|/dt = (kappa/|kappa|) . kappa_dot, and the axial strain rate:
    /// zero for every rigid motion (objective). The default.
    objective,
    /// The rate of the global curvature vector, kappa_dot, as established codes damp it: not objective in space
    /// (a rigid rotation of a bent cable is damped). For comparisons with them.
    global_rate
};

/// "objective", "global-rate".
inline const char* to_string(damping_form form) {
    return form == damping_form::objective ? "objective" : "global-rate";
}

/// A homogeneous elastic cable section (THEORY.md section 1): axial force N = EA (eps + damping_axial eps_dot),
/// bending moment M = EI (kappa + damping_bending kappa_dot) (Kelvin-Voigt, each with its own time).
template <class Scalar = double>
struct cable_properties {
    Scalar EA = 0;               ///< axial stiffness [N], > 0
    Scalar EI = 0;               ///< bending stiffness [N m^2], >= 0 (0: a pure cable, the bending term drops)
    Scalar rhoA = 0;             ///< mass per unit reference length [kg/m], > 0
    Scalar damping_axial = 0;    ///< Kelvin-Voigt time of the axial term [s], >= 0
    Scalar damping_bending = 0;  ///< Kelvin-Voigt time of the bending term [s], >= 0
    /// The rate the bending damping acts on in space (docs/SPATIAL.md section 2); no effect in the plane.
    aancf::damping_form bending_damping_form = aancf::damping_form::objective;
    /// The curvature scale delta [1/m] of the objective bending damping in space (docs/SPATIAL.md sections 2 and 5):
    /// it damps P_delta kappa_dot, P_delta = (kappa kappa^T + delta^2 I)/(|kappa|^2 + delta^2), the rate of |kappa|
    /// where |kappa| >> delta (objective to delta^2/|kappa|^2) and the global rate kappa_dot where the cable is
    /// straight, smoothly (its tangent bounded by 2 |kappa_dot|/delta). A property of the section, not of the mesh,
    /// so that refining or adapting the mesh does not change the model. >= 0; 0 is the unregularised form, whose
    /// tangent grows like 1/|kappa| near a straight point. No effect in the plane or with the global-rate form.
    Scalar objective_damping_scale = Scalar(default_objective_damping_scale);
    /// The default delta [1/m]: see docs/SPATIAL.md section 6 for the choice.
    static constexpr double default_objective_damping_scale = 1e-2;

    /// A solid circular section of diameter d [m]: A = pi d^2/4, I = pi d^4/64; C [s] on both terms.
    static cable_properties circular(Scalar youngs_modulus, Scalar density, Scalar diameter, Scalar damping = 0) {
        require_positive(diameter, "cable_properties", "diameter", "m");
        const Scalar pi = Scalar(3.14159265358979323846264338327950288L);
        return section(youngs_modulus, density, pi * diameter * diameter / 4,
                       pi * diameter * diameter * diameter * diameter / 64, damping);
    }

    /// Young's modulus E [Pa], density rho [kg/m^3], area A [m^2] and second moment I [m^4] (I = 0: a pure
    /// cable); C [s] on both terms.
    static cable_properties section(Scalar youngs_modulus, Scalar density, Scalar area, Scalar second_moment,
                                    Scalar damping = 0) {
        require_positive(youngs_modulus, "cable_properties", "youngs_modulus", "Pa");
        require_positive(density, "cable_properties", "density", "kg/m^3");
        require_positive(area, "cable_properties", "area", "m^2");
        require_non_negative(second_moment, "cable_properties", "second_moment", "m^4");
        return resultants(youngs_modulus * area, youngs_modulus * second_moment, density * area, damping);
    }

    /// The resultants directly: EA [N], EI [N m^2] (0: a pure cable), rho A [kg/m]; C [s] on both terms.
    static cable_properties resultants(Scalar EA, Scalar EI, Scalar rhoA, Scalar damping = 0) {
        cable_properties p;
        p.EA = EA;
        p.EI = EI;
        p.rhoA = rhoA;
        p.damping_axial = p.damping_bending = damping;
        p.validate();
        return p;
    }

    /// A copy with the Kelvin-Voigt time C [s] on both terms (the shorthand).
    cable_properties with_damping(Scalar damping) const { return with_damping(damping, damping); }
    /// A copy with separate Kelvin-Voigt times [s] for the axial and the bending term.
    cable_properties with_damping(Scalar axial, Scalar bending) const {
        cable_properties p = *this;
        p.damping_axial = axial;
        p.damping_bending = bending;
        p.validate();
        return p;
    }

    /// A copy whose bending damping acts on the given rate (in space; see damping_form).
    cable_properties with_damping_form(aancf::damping_form form) const {
        cable_properties p = *this;
        p.bending_damping_form = form;
        return p;
    }
    /// A copy with the objective damping's curvature scale delta [1/m] (>= 0; see objective_damping_scale).
    cable_properties with_objective_damping_scale(Scalar delta) const {
        cable_properties p = *this;
        p.objective_damping_scale = delta;
        p.validate();
        return p;
    }

    Scalar axial_stiffness() const { return EA; }    ///< EA [N]
    Scalar bending_stiffness() const { return EI; }  ///< EI [N m^2]
    Scalar mass_per_length() const { return rhoA; }  ///< rho A [kg/m]
    /// True for EI = 0: no bending term (see the file comment for when such a problem is well posed).
    bool pure_cable() const { return EI == Scalar(0); }

    /// Throws std::invalid_argument naming the first parameter out of range.
    void validate() const {
        require_positive(EA, "cable_properties", "EA (axial stiffness)", "N");
        require_non_negative(EI, "cable_properties", "EI (bending stiffness)", "N m^2");
        require_positive(rhoA, "cable_properties", "rhoA (mass per length)", "kg/m");
        require_non_negative(damping_axial, "cable_properties", "damping_axial", "s");
        require_non_negative(damping_bending, "cable_properties", "damping_bending", "s");
        require_non_negative(objective_damping_scale, "cable_properties", "objective_damping_scale (delta)", "1/m");
    }
};

}  // namespace aancf
