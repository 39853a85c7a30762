# cmake -P script behind the ctest test package_programs (see CMakeLists.txt):
#   1. cmake --install AANCF_BUILD_DIR --component aancf_programs --prefix WORK_DIR/prefix
#   2. each of falling_cable, taut_pulse and aancf-run is in WORK_DIR/prefix/BINDIR and answers --help;
#   3. the installed aancf-run runs SCENARIO (a static analysis, a second) and writes its result.json.
foreach(var AANCF_BUILD_DIR WORK_DIR BINDIR SCENARIO)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_programs_install_test.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()
set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

execute_process(COMMAND ${CMAKE_COMMAND} --install "${AANCF_BUILD_DIR}" --config "${CONFIG}"
                        --component aancf_programs --prefix "${prefix}"
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "package_programs: install failed (${result}):\n${output}")
endif()
foreach(program falling_cable taut_pulse aancf-run)
  set(exe "${prefix}/${BINDIR}/${program}")
  if(NOT EXISTS "${exe}")
    message(FATAL_ERROR "package_programs: the install put no ${BINDIR}/${program} in ${prefix}:\n${output}")
  endif()
  execute_process(COMMAND "${exe}" --help RESULT_VARIABLE result OUTPUT_VARIABLE help ERROR_VARIABLE help)
  if(NOT result EQUAL 0 OR NOT help MATCHES "Usage:")
    message(FATAL_ERROR "package_programs: ${exe} --help exited ${result}:\n${help}")
  endif()
endforeach()
execute_process(COMMAND "${prefix}/${BINDIR}/aancf-run" "${SCENARIO}" --out "${WORK_DIR}/run" --quiet
                RESULT_VARIABLE result OUTPUT_VARIABLE run_output ERROR_VARIABLE run_output)
if(NOT result EQUAL 0 OR NOT EXISTS "${WORK_DIR}/run/result.json")
  message(FATAL_ERROR "package_programs: the installed aancf-run exited ${result}:\n${run_output}")
endif()
file(READ "${WORK_DIR}/run/result.json" result_json)
if(NOT result_json MATCHES "\"status\": \"completed\"")
  message(FATAL_ERROR "package_programs: the installed aancf-run did not complete:\n${result_json}")
endif()
message(STATUS "package_programs: falling_cable, taut_pulse and aancf-run installed into ${prefix}/${BINDIR} and run")
