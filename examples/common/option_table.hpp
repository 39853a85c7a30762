#pragma once
/// @file option_table.hpp
/// The programs' side of the option tables (aancf/options/option_table.hpp): their names in the program
/// layer's namespace, with CLI11 and nlohmann-json, which the tables' add_to and to_json are used with here.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <aancf/options/option_table.hpp>
#include <aancf/options/output_limits.hpp>

namespace aancf_program {
using namespace aancf::options;
}  // namespace aancf_program
