#pragma once
/// @file cable_properties.hpp
/// Material and cross-section data of a cable, in SI units (THEORY.md sections 1 and 5).
///
///     auto props = aancf::cable_properties<double>::circular(2e9, 7800, 0.01, 0.1);  // E, rho, d, C
///     props.validate();   // throws std::invalid_argument naming a bad parameter
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace aancf {

/// Throws std::invalid_argument "<owner>: <name> must be <condition>, got <value> <unit>" unless ok.
template <class Scalar>
void require_parameter(bool ok, const char* owner, const char* name, const char* condition, Scalar value,
                       const char* unit = "") {
    if (ok) return;
    std::ostringstream message;
    message.precision(17);
    message << owner << ": " << name << " must be " << condition << ", got " << value;
    if (unit[0] != '\0') message << ' ' << unit;
    throw std::invalid_argument(message.str());
}

/// True if value is neither NaN nor infinite; for non-arithmetic scalars (automatic differentiation,
/// multiprecision) through comparisons only: NaN != NaN and inf - inf is NaN.
template <class Scalar>
bool is_finite(const Scalar& value) {
    if constexpr (std::is_arithmetic_v<Scalar>)
        return std::isfinite(value);
    else
        return value == value && value - value == Scalar(0);
}

/// Checks value > 0 and finite.
template <class Scalar>
void require_positive(Scalar value, const char* owner, const char* name, const char* unit = "") {
    require_parameter(is_finite(value) && value > 0, owner, name, "positive and finite", value, unit);
}

/// Checks value >= 0 and finite.
template <class Scalar>
void require_non_negative(Scalar value, const char* owner, const char* name, const char* unit = "") {
    require_parameter(is_finite(value) && value >= 0, owner, name, "non-negative and finite", value, unit);
}

/// Homogeneous elastic cable: Young's modulus E [Pa], density rho [kg/m^3], cross-section area A [m^2],
/// second moment of area I [m^4], Kelvin-Voigt damping coefficient C [s] (stress = E (eps + C eps_dot),
/// on both the axial and the bending term; THEORY.md section 1).
template <class Scalar = double>
struct cable_properties {
    Scalar youngs_modulus;
    Scalar density;
    Scalar area;
    Scalar second_moment;
    Scalar damping = 0;

    /// A solid circular section of diameter d [m]: A = pi d^2/4, I = pi d^4/64.
    static cable_properties circular(Scalar youngs_modulus, Scalar density, Scalar diameter, Scalar damping = 0) {
        require_positive(diameter, "cable_properties", "diameter", "m");
        const Scalar pi = Scalar(3.14159265358979323846264338327950288L);
        return {youngs_modulus, density, pi * diameter * diameter / 4,
                pi * diameter * diameter * diameter * diameter / 64, damping};
    }

    Scalar axial_stiffness() const { return youngs_modulus * area; }             ///< EA [N]
    Scalar bending_stiffness() const { return youngs_modulus * second_moment; }  ///< EI [N m^2]
    Scalar mass_per_length() const { return density * area; }                   ///< rho A [kg/m]

    /// Throws std::invalid_argument naming the first parameter out of range.
    void validate() const {
        require_positive(youngs_modulus, "cable_properties", "youngs_modulus", "Pa");
        require_positive(density, "cable_properties", "density", "kg/m^3");
        require_positive(area, "cable_properties", "area", "m^2");
        require_positive(second_moment, "cable_properties", "second_moment", "m^4");
        require_non_negative(damping, "cable_properties", "damping", "s");
    }
};

}  // namespace aancf
