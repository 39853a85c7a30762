#pragma once
/// @file validation.hpp
/// The checks of a parameter's range that every component runs on its inputs, with one message format:
/// std::invalid_argument "<owner>: <name> must be <condition>, got <value> <unit>".
///
///     aancf::require_positive(dt, "simulation::run_to", "dt", "s");   // "... dt must be positive and finite, got -1
///         s"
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

}  // namespace aancf
