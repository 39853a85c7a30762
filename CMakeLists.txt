cmake_minimum_required(VERSION 3.16)

# Release means -O2 here, not CMake's -O3 default: a value given on the
# command line (-DCMAKE_CXX_FLAGS_RELEASE=...) still wins. This has to be set
# before project(), which would otherwise create the cache entry.
if(NOT DEFINED CMAKE_CXX_FLAGS_RELEASE)
  set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING
      "Flags used by the C++ compiler during Release builds.")
endif()

project(aancf
  VERSION 0.1.0
  DESCRIPTION "Adaptive ANCF cable simulation (header-only C++17)"
  LANGUAGES CXX)

get_property(_aancf_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(NOT _aancf_multi_config AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(aancf_executable)  # aancf_add_optimised_executable(), for tests and benchmarks

# Tests, examples and benchmarks are built by default only when aancf is the
# top-level project, not when it is pulled in with add_subdirectory().
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_aancf_top_level ON)
else()
  set(_aancf_top_level OFF)
endif()
# The project's own code (library instances, tests, examples, benchmarks, the Python module) compiles with GCC's and
# clang's -Wall -Wextra when aancf is the top-level project; it is warning-free there, and -Wall's -Wdangling-pointer
# found an Eigen expression returned by `auto` that referred to a temporary. Not an error: another compiler version
# may warn where this one does not. The headers' users set their own flags.
option(AANCF_WARNINGS "Compile aancf's own targets with -Wall -Wextra (GCC, clang)" ${_aancf_top_level})
if(AANCF_WARNINGS AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra)
endif()
option(AANCF_BUILD_TESTS "Build the test suite" ${_aancf_top_level})
option(AANCF_BUILD_EXAMPLES "Build the example programs" ${_aancf_top_level})
option(AANCF_BUILD_BENCHMARKS "Build the benchmark programs" ${_aancf_top_level})
# The Python package's compiled module (python/; pyproject.toml builds it with scikit-build-core): it needs the
# examples' runner library, and position-independent code in every static library it links.
option(AANCF_BUILD_PYTHON "Build the Python module aancf._aancf (needs nanobind)" OFF)
if(AANCF_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(NOT AANCF_BUILD_EXAMPLES)
    message(FATAL_ERROR "AANCF_BUILD_PYTHON needs AANCF_BUILD_EXAMPLES (the module links aancf-run's runner)")
  endif()
endif()

# --- Core library: headers + Eigen ---------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(aancf INTERFACE)
add_library(aancf::aancf ALIAS aancf)
target_include_directories(aancf INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(aancf INTERFACE cxx_std_17)
target_link_libraries(aancf INTERFACE Eigen3::Eigen)

# --- Optional backends: each is its own target, as its headers are opt-in ---
# aancf_add_backend(<name> <imported target>...): the INTERFACE target aancf::<name> = aancf + those targets,
# exported under that name (installed below, each with its own export file).
function(aancf_add_backend name)
  add_library(aancf_${name} INTERFACE)
  add_library(aancf::${name} ALIAS aancf_${name})
  set_target_properties(aancf_${name} PROPERTIES EXPORT_NAME ${name})
  target_link_libraries(aancf_${name} INTERFACE aancf ${ARGN})
endfunction()

# aancf::cholmod = aancf + SuiteSparse CHOLMOD (include/aancf/linear_solver/cholmod.hpp)
find_package(CHOLMOD)
if(CHOLMOD_FOUND)
  aancf_add_backend(cholmod CHOLMOD::CHOLMOD)
else()
  message(STATUS "aancf: CHOLMOD not found, target aancf::cholmod is not available")
endif()

# aancf::sundials = aancf + SUNDIALS IDA (include/aancf/integrator/sundials_ida.hpp)
set(AANCF_SUNDIALS_COMPONENTS ida nvecserial sunmatrixdense sunlinsoldense)
find_package(SUNDIALS 6 CONFIG QUIET COMPONENTS ${AANCF_SUNDIALS_COMPONENTS})
if(SUNDIALS_FOUND)
  message(STATUS "aancf: found SUNDIALS ${SUNDIALS_VERSION}")
  aancf_add_backend(sundials
    SUNDIALS::ida SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
else()
  message(STATUS "aancf: SUNDIALS (IDA) not found, target aancf::sundials is not available")
endif()

# aancf::kinsol = aancf + SUNDIALS KINSOL (include/aancf/analysis/static_kinsol.hpp)
find_package(SUNDIALS 6 CONFIG QUIET COMPONENTS kinsol nvecserial sunmatrixdense sunlinsoldense)
if(SUNDIALS_FOUND AND TARGET SUNDIALS::kinsol)
  aancf_add_backend(kinsol
    SUNDIALS::kinsol SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
else()
  message(STATUS "aancf: SUNDIALS KINSOL not found, target aancf::kinsol is not available")
endif()

# aancf::spectra = aancf + Spectra (include/aancf/analysis/modal_spectra.hpp; header-only)
find_package(Spectra CONFIG QUIET)
if(Spectra_FOUND)
  aancf_add_backend(spectra Spectra::Spectra)
else()
  message(STATUS "aancf: Spectra not found, target aancf::spectra is not available")
endif()

# aancf::scenario = aancf + toml++ (include/aancf/scenario: the scenario files of aancf-run, read and made into a
# problem)
find_package(tomlplusplus 3 CONFIG QUIET)
if(tomlplusplus_FOUND)
  aancf_add_backend(scenario tomlplusplus::tomlplusplus)
else()
  message(STATUS "aancf: toml++ not found, target aancf::scenario is not available")
endif()

# --- Install and package config --------------------------------------------
# Everything a consumer needs is in the component "aancf_development", so
# that it can be installed without building any test, example or benchmark.
set(AANCF_INSTALL_CMAKEDIR "lib/cmake/aancf" CACHE STRING
    "Where aancfConfig.cmake is installed, relative to the prefix")
set(_aancf_component COMPONENT aancf_development)

install(DIRECTORY include/aancf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${_aancf_component})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/aancf ${_aancf_component}
        OPTIONAL)

install(TARGETS aancf EXPORT aancfTargets ${_aancf_component})
install(EXPORT aancfTargets NAMESPACE aancf:: DESTINATION ${AANCF_INSTALL_CMAKEDIR}
        ${_aancf_component})
if(TARGET aancf_cholmod)
  install(TARGETS aancf_cholmod EXPORT aancfCholmodTargets ${_aancf_component})
  install(EXPORT aancfCholmodTargets NAMESPACE aancf:: DESTINATION ${AANCF_INSTALL_CMAKEDIR}
          ${_aancf_component})
  install(FILES cmake/FindCHOLMOD.cmake DESTINATION ${AANCF_INSTALL_CMAKEDIR}
          ${_aancf_component})
endif()
# the other backends: aancf<Name>Targets.cmake each (aancfConfig.cmake includes those present)
foreach(_backend IN ITEMS "sundials;Sundials" "kinsol;Kinsol" "spectra;Spectra" "scenario;Scenario")
  list(GET _backend 0 _name)
  list(GET _backend 1 _export)
  if(TARGET aancf_${_name})
    install(TARGETS aancf_${_name} EXPORT aancf${_export}Targets ${_aancf_component})
    install(EXPORT aancf${_export}Targets NAMESPACE aancf:: DESTINATION ${AANCF_INSTALL_CMAKEDIR}
            ${_aancf_component})
  endif()
endforeach()

configure_package_config_file(cmake/aancfConfig.cmake.in
  "${PROJECT_BINARY_DIR}/aancfConfig.cmake"
  INSTALL_DESTINATION ${AANCF_INSTALL_CMAKEDIR})
# 0.x releases may break the interface in any minor version.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/aancfConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion
  ARCH_INDEPENDENT)
install(FILES
  "${PROJECT_BINARY_DIR}/aancfConfig.cmake"
  "${PROJECT_BINARY_DIR}/aancfConfigVersion.cmake"
  DESTINATION ${AANCF_INSTALL_CMAKEDIR} ${_aancf_component})

# --- Tests, examples, benchmarks ---------------------------------------------
# AANCF_PROGRAM_ELEMENTS: the element types the programs' run loop (examples/common) and the compiled
# instances below are built for: all (the four pairs of strain measures, in 2D and 3D) or default (green and
# geometric only: the sanitizer build, scripts/sanitize-and-test.sh, where the run loop's instantiations were
# a third of the compile time; the programs refuse other measures, exit 2).
set(AANCF_PROGRAM_ELEMENTS all CACHE STRING "element types of the programs' run loop: all | default")
set_property(CACHE AANCF_PROGRAM_ELEMENTS PROPERTY STRINGS all default)
if(NOT AANCF_PROGRAM_ELEMENTS MATCHES "^(all|default)$")
  message(FATAL_ERROR "AANCF_PROGRAM_ELEMENTS must be all or default, got ${AANCF_PROGRAM_ELEMENTS}")
endif()

# aancf_instances: cable_problem's members that run the element kernels, compiled once for the element types
# the tests and programs use, the chain solvers and Eigen's SparseLU (instances/, AANCF_COMPILED_INSTANCES in
# cable_problem.hpp, chain.hpp and saddle_point.hpp), instead of in every file that uses them; their template
# instantiation was most of each test file's compile time. Internal to this project: the installed library stays header-only.
if(AANCF_BUILD_TESTS OR AANCF_BUILD_EXAMPLES)
  set(_aancf_instance_set 2)  # all eight element types
  if(AANCF_PROGRAM_ELEMENTS STREQUAL "default")
    set(_aancf_instance_set 1)  # the default element's only
  endif()
  add_library(aancf_instances STATIC instances/cable_problem_planar.cpp instances/cable_problem_spatial.cpp
              instances/chain_solver.cpp instances/sparse_lu.cpp)
  target_link_libraries(aancf_instances PUBLIC aancf::aancf)
  target_compile_definitions(aancf_instances PUBLIC AANCF_COMPILED_INSTANCES=${_aancf_instance_set})
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(aancf_instances PRIVATE ${AANCF_OPTIMISE_FLAG})  # as the tests and programs
  endif()
endif()

# examples/ before tests/: Ninja starts the compilations in this order, and the programs' run loops and
# aancf-run are the longest of the build; started first, they leave the short test files to fill the two
# cores at the end (measured on 2 cores: the Release build's 800 s became 661 s). The tests name the
# programs' targets by generator expressions, which are resolved once all targets exist.
if(AANCF_BUILD_TESTS)
  enable_testing()
endif()
if(AANCF_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  add_subdirectory(examples)
endif()
if(AANCF_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(AANCF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(AANCF_BUILD_BENCHMARKS AND EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()
