#pragma once
/// @file output_limits.hpp
/// The largest outputs a program or a scenario may ask for (docs/PARAMETERS.md gives them as the ranges'
/// hard bounds): far above any useful value, low enough that a typing error cannot fill a disk.
#include <cstddef>

namespace aancf::options {

constexpr int max_curvature_samples = 10000;  ///< curvature.csv and configuration.csv: points per element
constexpr std::size_t max_probes = 10000;     ///< probes.csv: material coordinates

}  // namespace aancf::options
