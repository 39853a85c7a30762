#pragma once
/// @file aancf.hpp
/// Umbrella header of the core (Eigen only; no CHOLMOD, no SUNDIALS: those backends have their own headers).
#include "aancf/version.hpp"
#include "aancf/model/cable_properties.hpp"
#include "aancf/element/quadrature.hpp"
#include "aancf/element/shape_functions.hpp"
#include "aancf/element/strain_measures.hpp"
#include "aancf/element/ancf_cable.hpp"
