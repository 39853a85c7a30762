#pragma once
/// @file aancf.hpp
/// Umbrella header of the core (Eigen only; the CHOLMOD and SUNDIALS backends have their own headers:
/// aancf/linear_solver/cholmod.hpp and aancf/integrator/sundials_ida.hpp).
#include "aancf/version.hpp"
#include "aancf/diagnostics.hpp"
#include "aancf/model/cable_properties.hpp"
#include "aancf/model/constraints.hpp"
#include "aancf/model/loads.hpp"
#include "aancf/element/quadrature.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/element/strain_measures.hpp"
#include "aancf/element/ancf_cable.hpp"
#include "aancf/mesh/mesh_change.hpp"
#include "aancf/mesh/line_mesh.hpp"
#include "aancf/assembly/cable_problem.hpp"
#include "aancf/linear_solver/saddle_point.hpp"
#include "aancf/integrator/hht_index3.hpp"
#include "aancf/integrator/simulation.hpp"
#include "aancf/adaptivity/state_transfer.hpp"
#include "aancf/adaptivity/merge_policies.hpp"
#include "aancf/adaptivity/refinement_policy.hpp"
#include "aancf/adaptivity/adaptive_driver.hpp"
#include "aancf/io/vtk.hpp"
