# Test suite. Each test executable is made with aancf_add_test(); Catch2
# test cases become separate ctest entries named "<test name>.<case>".

find_package(Catch2 2 REQUIRED)  # Debian 12: Catch2 v2, header <catch2/catch.hpp>
include(Catch)                   # catch_discover_tests()

# Catch2's main(), compiled once for all test executables.
add_library(aancf_catch_main STATIC catch_main.cpp)
target_link_libraries(aancf_catch_main PUBLIC Catch2::Catch2)
target_compile_features(aancf_catch_main PUBLIC cxx_std_17)

# aancf_add_test(NAME <name> SOURCES <file>... [LIBS <target>...])
#
# Builds executable <name> from SOURCES (relative to tests/), linked to
# Catch2's main and aancf::aancf plus LIBS (e.g. aancf::cholmod), always
# optimised (-O2: Eigen code at -O0 makes the numeric tests crawl), and
# registers each of its test cases with ctest. If a LIBS target does not
# exist (its backend was not found), the test is skipped with a warning.
function(aancf_add_test)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "NAME" "SOURCES;LIBS")
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "aancf_add_test: NAME and SOURCES are required")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "aancf_add_test(${ARG_NAME}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  aancf_add_optimised_executable(${ARG_NAME} SOURCES ${ARG_SOURCES} LIBS aancf_catch_main ${ARG_LIBS} WHAT test)
  if(NOT AANCF_EXECUTABLE_ADDED)
    return()
  endif()
  catch_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}.")
endfunction()

# aancf_add_test_if_present(...): as aancf_add_test, but only once all
# SOURCES exist, for tests whose files are still being written.
function(aancf_add_test_if_present)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "NAME" "SOURCES;LIBS")
  foreach(source IN LISTS ARG_SOURCES)
    if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${source}")
      return()
    endif()
  endforeach()
  aancf_add_test(NAME ${ARG_NAME} SOURCES ${ARG_SOURCES} LIBS ${ARG_LIBS})
endfunction()

# Installs the library and builds a consumer project against it.
add_subdirectory(package)

# --- Test executables ---------------------------------------------------------
aancf_add_test_if_present(NAME test_element    SOURCES element/ancf_cable.test.cpp)
aancf_add_test_if_present(NAME test_mesh       SOURCES mesh/line_mesh.test.cpp)
aancf_add_test_if_present(NAME test_integrator SOURCES integrator/hht_index3.test.cpp
                          LIBS aancf::cholmod)
aancf_add_test_if_present(NAME test_linear_solver SOURCES linear_solver/saddle_point.test.cpp
                          LIBS aancf::cholmod)
aancf_add_test_if_present(NAME test_adaptivity SOURCES adaptivity/adaptivity.test.cpp
                          LIBS aancf::cholmod)
aancf_add_test_if_present(NAME test_estimators SOURCES adaptivity/estimators.test.cpp)
aancf_add_test_if_present(NAME test_sundials SOURCES integrator/sundials_ida.test.cpp LIBS aancf::cholmod aancf::sundials)
aancf_add_test_if_present(NAME test_model      SOURCES model/model.test.cpp)

# --- CLI tests of the falling_cable benchmark program ---------------------------
# Bad options must exit with status 2 and a message naming the option, before the
# --out folder is created (cli/expect_failure.cmake); a short good run must write
# history.csv and run.json as documented in examples/common/program.hpp
# (cli/check_run.cmake). examples/ is added after tests/: the program is named by
# a generator expression, which is resolved once all targets exist.
if(AANCF_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  set(_aancf_cli_out "${CMAKE_CURRENT_BINARY_DIR}/cli")
  # <test name>|<options>|<the option the message must name>
  foreach(_case IN ITEMS
      "unknown_flag|--bogus|--bogus"
      "elements_zero|--elements 0|--elements"
      "dt_zero|--dt 0|--dt"
      "t_end_negative|--t-end -1|--t-end"
      "alpha_positive|--alpha 0.5|--alpha"
      "density_zero|--density 0|--density"
      "damping_negative|--damping -1|--damping"
      "dt_not_a_number|--dt abc|--dt"
      "mesh_unknown|--mesh coarse|--mesh"
      "merge_unknown|--mesh adaptive --merge smooth|--merge"
      "phi_min_not_below_phi_max|--mesh adaptive --phi-min 0.7|--phi-min"
      "l_max_zero|--mesh adaptive --l-max 0|--l-max"
      "delta0_negative|--mesh adaptive --merge continuity --delta0 -1e-4|--delta0"
      "snapshot_after_end|--t-end 0.5 --snapshots 0.6|--snapshots")
    string(REPLACE "|" ";" _fields "${_case}")
    list(GET _fields 0 _name)
    list(GET _fields 1 _options)
    list(GET _fields 2 _option)
    add_test(NAME cli.falling_cable.rejects.${_name}
      COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>" "-DARGS=${_options}"
              "-DOPTION=${_option}" "-DOUT=${_aancf_cli_out}/rejects_${_name}"
              -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_failure.cmake")
  endforeach()

  # 0.05 s with output every 0.01 s: 6 rows from t = 0; 200 steps of the default dt = 2.5e-4 s.
  set(_aancf_cli_times "0,0.01,0.02,0.03,0.04,0.05")
  # The short run with explicit snapshot times inside [0, t-end] ...
  add_test(NAME cli.falling_cable.short_run
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
            "-DARGS=--elements 6 --t-end 0.05 --snapshots 0.05" "-DOUT=${_aancf_cli_out}/short_run"
            -DELEMENTS=6 "-DTIMES=${_aancf_cli_times}" -DSTEPS=200
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
  # The adaptive mesh writes the same files (no change happens in the first 0.05 s: the first divide of the
  # benchmark is at 0.37 s).
  add_test(NAME cli.falling_cable.short_run_adaptive
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
            "-DARGS=--mesh adaptive --merge continuity --elements 6 --t-end 0.05 --snapshots 0.05"
            "-DOUT=${_aancf_cli_out}/short_run_adaptive"
            -DELEMENTS=6 "-DTIMES=${_aancf_cli_times}" -DSTEPS=200
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
  # ParaView output (--vtk-every): the collection and every frame are consistent (io/check_vtk.py, needs
  # only Python's standard library). 0.05 s every 0.01 s: 6 frames; adaptive, so the frames follow the mesh.
  find_program(AANCF_PYTHON3 NAMES python3)
  if(AANCF_PYTHON3)
    add_test(NAME cli.falling_cable.vtk_frames
      COMMAND "${AANCF_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/io/check_vtk.py" "$<TARGET_FILE:falling_cable>"
              "${_aancf_cli_out}/vtk_frames" 6 0.01 --mesh adaptive --t-end 0.05 --snapshots 0.05)
  endif()
  # ... and with the default snapshot times (0.5 ... 3 s), which lie beyond a short t-end: a user
  # who only shortens the run must not have to name --snapshots.
  add_test(NAME cli.falling_cable.short_run_default_snapshots
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
            "-DARGS=--elements 6 --t-end 0.05" "-DOUT=${_aancf_cli_out}/short_run_default_snapshots"
            -DELEMENTS=6 "-DTIMES=${_aancf_cli_times}" -DSTEPS=200
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
endif()

# --- Smoke test of scripts/plot_study.py (the study's figures) ------------------------------------
# Two short uniform runs of falling_cable into a folder, then the plot script on it; checks that
# fig09, fig10 and summary.txt are written (plot/run_plot_smoke.cmake). The script needs Debian's
# /usr/bin/python3 with matplotlib (python3-matplotlib), not a python3 earlier on PATH.
if(AANCF_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  find_program(AANCF_SYSTEM_PYTHON /usr/bin/python3)
  set(_aancf_plot_ok FALSE)
  if(AANCF_SYSTEM_PYTHON)
    execute_process(COMMAND "${AANCF_SYSTEM_PYTHON}" -c "import matplotlib, numpy"
                    RESULT_VARIABLE _aancf_plot_status OUTPUT_QUIET ERROR_QUIET)
    if(_aancf_plot_status EQUAL 0)
      set(_aancf_plot_ok TRUE)
    endif()
  endif()
  if(_aancf_plot_ok)
    add_test(NAME plot.study.smoke
      COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>" "-DPYTHON=${AANCF_SYSTEM_PYTHON}"
              "-DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/plot_study.py"
              "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/plot/smoke"
              -P "${CMAKE_CURRENT_SOURCE_DIR}/plot/run_plot_smoke.cmake")
    set_tests_properties(plot.study.smoke PROPERTIES TIMEOUT 600)
  else()
    message(STATUS "aancf: skipping the test plot.study.smoke: needs /usr/bin/python3 with matplotlib "
                   "and numpy (Debian: apt-get install python3-matplotlib)")
  endif()
endif()

# --- Compile-time checks of the adaptivity policies --------------------------------------------------
# A type that does not meet the estimator, marker or merge-rule requirements must stop the compiler with
# the library's message (adaptivity/policy_checks/bad_policy.cpp); the control case must compile.
set(_aancf_policy_includes "${PROJECT_SOURCE_DIR}/include;$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>")
foreach(_case IN ITEMS
    "control||"
    "estimator|BAD_ESTIMATOR|does not meet the estimator requirements"
    "marker|BAD_MARKER|does not meet the marker requirements"
    "merge_rule|BAD_MERGE_RULE|does not meet the merge-rule requirements")
  string(REPLACE "|" ";" _fields "${_case}")
  list(GET _fields 0 _name)
  list(GET _fields 1 _define)
  list(GET _fields 2 _message)
  add_test(NAME policy_check.${_name}
    COMMAND ${CMAKE_COMMAND} "-DCOMPILER=${CMAKE_CXX_COMPILER}"
            "-DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/adaptivity/policy_checks/bad_policy.cpp"
            "-DINCLUDES=${_aancf_policy_includes}" "-DDEFINE=${_define}" "-DMESSAGE=${_message}"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/adaptivity/policy_checks/expect_compile_error.cmake")
endforeach()
