# cmake -P script behind the ctest test package_consumer (see CMakeLists.txt):
#   1. cmake --install AANCF_BUILD_DIR --component aancf_development --prefix WORK_DIR/prefix
#   2. configure CONSUMER_SOURCE_DIR with CMAKE_PREFIX_PATH=WORK_DIR/prefix
#   3. build it and run its programs; the first must print EXPECTED_VERSION.
# COMPONENTS (comma-separated) are the optional aancf targets that the build
# tree has and the consumer must therefore find and use too.

foreach(var AANCF_BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR EXPECTED_VERSION GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer_test.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# Runs a command, echoing it; stops the test with its output if it fails.
function(run_step what)
  string(REPLACE ";" " " shown "${ARGN}")
  message(STATUS "package_consumer: ${what}: ${shown}")
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "package_consumer: ${what} failed (${result}):\n${output}")
  endif()
  set(step_output "${output}" PARENT_SCOPE)
endfunction()

run_step("install" ${CMAKE_COMMAND} --install "${AANCF_BUILD_DIR}" --config "${CONFIG}"
         --component aancf_development --prefix "${prefix}")
if(NOT EXISTS "${prefix}/include/aancf/version.hpp")
  message(FATAL_ERROR "package_consumer: install put no include/aancf/version.hpp in ${prefix}")
endif()

set(configure_args -S "${CONSUMER_SOURCE_DIR}" -B "${consumer_build}" -G "${GENERATOR}"
    "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_BUILD_TYPE=${CONFIG}" "-DAANCF_COMPONENTS=${COMPONENTS}")
if(MAKE_PROGRAM)
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
# Search only the scratch prefix for aancf, never CMake's user package registry.
list(APPEND configure_args -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run_step("configure consumer" ${CMAKE_COMMAND} ${configure_args})
string(FIND "${step_output}" "aancf_DIR=${prefix}/" found_at)
if(found_at EQUAL -1)
  message(FATAL_ERROR "package_consumer: the consumer did not find aancf in ${prefix}:\n${step_output}")
endif()

run_step("build consumer" ${CMAKE_COMMAND} --build "${consumer_build}" --config "${CONFIG}")

# The programs land in the build dir, or in a per-config subdirectory.
function(find_program_path name out)
  foreach(candidate "${consumer_build}/${name}" "${consumer_build}/${CONFIG}/${name}")
    if(EXISTS "${candidate}")
      set(${out} "${candidate}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "package_consumer: ${name} was not built in ${consumer_build}")
endfunction()

find_program_path(aancf_consumer exe)
run_step("run consumer" "${exe}")
string(STRIP "${step_output}" printed)
if(NOT printed STREQUAL "${EXPECTED_VERSION}")
  message(FATAL_ERROR "package_consumer: consumer printed '${printed}', "
                      "expected the project version '${EXPECTED_VERSION}'")
endif()

string(REPLACE "," ";" component_list "${COMPONENTS}")
foreach(component IN LISTS component_list)
  find_program_path(aancf_consumer_${component} exe)
  run_step("run ${component} consumer" "${exe}")
  message(STATUS "package_consumer: ${component}: ${step_output}")
endforeach()

message(STATUS "package_consumer: passed (aancf ${printed}; components: ${COMPONENTS})")
