# Example programs: falling_cable (the paper's benchmark, THEORY.md section 5) and taut_pulse (a pulse
# on a pre-stretched cable, the accuracy-per-cost benchmark's second case). Both are a model on the shared
# program layer in common/ (options, output folder, run.json, CSV and VTK writers, signals, health monitors).
find_package(CLI11 CONFIG REQUIRED)          # Debian: libcli11-dev
find_package(nlohmann_json 3 CONFIG REQUIRED) # Debian: nlohmann-json3-dev
find_package(ZLIB REQUIRED)                   # Debian: zlib1g-dev (CRC-32 of checkpoints and output files)

# The shared program layer: headers, and its run loop compiled once for all programs
# (common/run_loop_elements.cpp, common/run_loop_spatial_elements.cpp).
add_library(aancf_program INTERFACE)
target_include_directories(aancf_program INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(aancf_program INTERFACE aancf::cholmod aancf_instances nlohmann_json::nlohmann_json CLI11::CLI11 ZLIB::ZLIB)
# AANCF_PROGRAM_ELEMENTS (top-level CMakeLists.txt): the element types the run loop is compiled for.
if(AANCF_PROGRAM_ELEMENTS STREQUAL "default")
  target_compile_definitions(aancf_program INTERFACE AANCF_PROGRAM_DEFAULT_ELEMENT_ONLY)
endif()
add_library(aancf_program_runs STATIC common/run_loop_elements.cpp common/run_loop_spatial_elements.cpp)
target_link_libraries(aancf_program_runs PUBLIC aancf_program)

# The models, each usable from benchmarks and tests (falling_cable_model.hpp, taut_pulse_model.hpp).
add_library(aancf_falling_cable_model INTERFACE)
target_include_directories(aancf_falling_cable_model INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/falling_cable)
target_link_libraries(aancf_falling_cable_model INTERFACE aancf_program)
add_library(aancf_taut_pulse_model INTERFACE)
target_include_directories(aancf_taut_pulse_model INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/taut_pulse)
target_link_libraries(aancf_taut_pulse_model INTERFACE aancf_program)

add_executable(falling_cable falling_cable/falling_cable.cpp)
target_link_libraries(falling_cable PRIVATE aancf_falling_cable_model aancf_program_runs)
add_executable(taut_pulse taut_pulse/taut_pulse.cpp)
target_link_libraries(taut_pulse PRIVATE aancf_taut_pulse_model aancf_program_runs)

# aancf-run: any planar or spatial cable problem from a TOML scenario file (docs/SCENARIOS.md), a thin program over
# the library's scenario component aancf::scenario (include/aancf/scenario, with toml++).
if(NOT TARGET aancf::scenario)
  message(FATAL_ERROR "aancf: aancf-run needs toml++ 3 (Debian: libtomlplusplus-dev; scripts/install-deps.sh installs "
                      "it), or configure with -DAANCF_BUILD_EXAMPLES=OFF")
endif()
# Its runner (run/scenario_runner.hpp) and the scenario as a stepped object (run/scenario_simulation.hpp) are a
# static library of their own, which the Python package (python/) links too.
add_library(aancf_scenario_runner STATIC run/scenario_runner.cpp run/scenario_simulation.cpp)
target_include_directories(aancf_scenario_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/run)
target_link_libraries(aancf_scenario_runner PUBLIC aancf::scenario aancf_program_runs)
if(TARGET aancf::spectra)
  target_link_libraries(aancf_scenario_runner PRIVATE aancf::spectra)
  target_compile_definitions(aancf_scenario_runner PRIVATE AANCF_RUN_HAS_SPECTRA)
endif()
add_executable(aancf-run run/aancf_run.cpp)
target_link_libraries(aancf-run PRIVATE aancf_scenario_runner)

# `cmake --install` puts the programs into bin/ beside the headers (component aancf_programs; the package
# test tests/package/run_programs_install_test.cmake installs it alone and runs each one).
install(TARGETS falling_cable taut_pulse aancf-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT aancf_programs)

# minimal: the library's own loop in numbered steps (cable, support, stepper, adaptive driver, an observer that
# prints the tip), with no program layer; built and run by ctest (tests/examples/check_minimal.cmake).
add_executable(minimal minimal/minimal.cpp)
target_link_libraries(minimal PRIVATE aancf::cholmod aancf_instances)
