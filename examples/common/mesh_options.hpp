#pragma once
/// @file mesh_options.hpp
/// The programs' mesh and adaptivity options (aancf/options/mesh_options.hpp) and their registration.
#include <aancf/options/mesh_options.hpp>

#include "option_table.hpp"

namespace aancf_program {

/// Registers the mesh options: --mesh and --elements, then the adaptive ones.
inline void add_mesh_options(CLI::App& app, mesh_options& m) { mesh_options::table().add_to(app, m); }

}  // namespace aancf_program
