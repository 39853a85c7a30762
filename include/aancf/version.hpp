#pragma once
/// @file version.hpp
/// The library's version, for programs that report what they were built with.
namespace aancf {
inline constexpr int version_major = 0;
inline constexpr int version_minor = 1;
inline constexpr int version_patch = 0;
inline constexpr const char* version_string = "0.1.0";
}  // namespace aancf
