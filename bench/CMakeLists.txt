# Benchmarks: programs that print timings (they are not tests and are not registered with ctest).
#
# aancf_add_bench(<name> <source> [<lib>...])
#
# Builds executable <name> from <source> (relative to bench/), linked to aancf::aancf and the optional
# libs (e.g. aancf::cholmod). Always optimised (-O2), whatever the build type, as a timing of Eigen code
# at -O0 means nothing. If a lib target does not exist (its backend was not found), the benchmark is
# skipped with a message. One benchmark is one line below.
function(aancf_add_bench name source)
  aancf_add_optimised_executable(${name} SOURCES ${source} LIBS ${ARGN} WHAT benchmark)
endfunction()

# --- Benchmark executables ----------------------------------------------------
aancf_add_bench(element_bench element_bench.cpp)  # element forces and tangents: analytic vs autodiff
aancf_add_bench(stepper_bench stepper_bench.cpp aancf::cholmod)  # HHT-I3 on the benchmark: us/step per mesh, variants side by side
find_package(CLI11 CONFIG QUIET)
if(TARGET CLI11::CLI11 AND TARGET aancf_falling_cable_model AND TARGET aancf_taut_pulse_model)  # the examples' models
  aancf_add_bench(adapt_lab adapt_lab.cpp aancf_falling_cable_model aancf_taut_pulse_model)  # one run of the accuracy-per-cost runner
  # error against cost of uniform, graded and adaptive meshes (docs/RESULTS.md)
  aancf_add_bench(accuracy_per_cost accuracy_per_cost.cpp aancf_falling_cable_model aancf_taut_pulse_model)
  # the same with the time axis: fixed pairs (elements x dt) against the one-tolerance preset (docs/RESULTS.md)
  aancf_add_bench(time_accuracy time_accuracy.cpp aancf_falling_cable_model aancf_taut_pulse_model)
  # the spatial cable against the planar one, side by side, and the spatial benchmarks S1-S3 (docs/SPATIAL.md)
  aancf_add_bench(spatial_bench spatial_bench.cpp aancf_falling_cable_model)
  if(TARGET accuracy_per_cost)
    target_compile_definitions(accuracy_per_cost PRIVATE "AANCF_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
  endif()
endif()
aancf_add_bench(winch_cost winch_cost.cpp)  # a payout against fixed cables of its element counts, side by side
aancf_add_bench(obstacle_cost obstacle_cost.cpp aancf::cholmod)  # a cable over a sheave against a straight one, side by side
aancf_add_bench(scaling scaling.cpp aancf::cholmod)  # 1e2 to 1e5 elements: time per step per element, peak memory (bench/scaling.cpp)
if(TARGET scaling)
  target_compile_definitions(scaling PRIVATE "AANCF_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
endif()
if(TARGET aancf::scenario)  # the mooring line with and without water and seabed, side by side (docs/RESULTS.md)
  aancf_add_bench(environment_cost environment_cost.cpp aancf::cholmod aancf::scenario)
  if(TARGET environment_cost)
    target_compile_definitions(environment_cost PRIVATE "AANCF_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
  endif()
endif()
