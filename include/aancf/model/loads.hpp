#pragma once
/// @file loads.hpp
/// The loads of a cable, in one include: point masses and point forces (loads/point_loads.hpp), the line
/// loads' concept (loads/line_load.hpp), gravity (loads/gravity.hpp) and distributed loads
/// (loads/distributed_load.hpp). Each load is a type in its own header; cable_problem takes new ones with
/// add_line_load.
///
///     cable.add_point_mass({tip_id, 1.0});                                                    // 1 kg
///     cable.add_point_force(aancf::dead_force<double>(tip_id, {0, -30}));                      // N, fixed direction
///     cable.add_distributed_load(aancf::distributed_load<double>{{0, -50}});                   // N/m, whole cable
#include "aancf/loads/distributed_load.hpp"
#include "aancf/loads/gravity.hpp"
#include "aancf/loads/line_load.hpp"
#include "aancf/loads/point_loads.hpp"
