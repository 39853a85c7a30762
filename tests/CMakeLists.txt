# Test suite. Each test executable is made with aancf_add_test(); Catch2
# test cases become separate ctest entries named "<test name>.<case>".

find_package(Catch2 2 REQUIRED)  # Debian 12: Catch2 v2, header <catch2/catch.hpp>
include(Catch)                   # catch_discover_tests()

# Catch2's main(), compiled once for all test executables.
add_library(aancf_catch_main STATIC catch_main.cpp)
target_link_libraries(aancf_catch_main PUBLIC Catch2::Catch2)
target_compile_features(aancf_catch_main PUBLIC cxx_std_17)
# unoptimised: it is the runner (command line, reporters), not the code under test, and -O0 compiles it in
# about half the time (21 s -> 11-15 s; a third in the sanitizer build, 68 s -> 22 s)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(aancf_catch_main PRIVATE -O0)
endif()

# AANCF_SKIP_TESTS: test executables (names as below) not to build, e.g. the slowest to compile in the
# sanitizer build of scripts/sanitize-and-test.sh; empty by default.
set(AANCF_SKIP_TESTS "" CACHE STRING "test executables not to build (a ;-list of names)")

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
  if(ARG_NAME IN_LIST AANCF_SKIP_TESTS)
    return()
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "aancf_add_test(${ARG_NAME}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  aancf_add_optimised_executable(${ARG_NAME} SOURCES ${ARG_SOURCES} LIBS aancf_catch_main aancf_instances ${ARG_LIBS}
                                 WHAT test)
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
# Longest to compile first: Ninja starts compilations in the order they are defined here, and the short
# ones then fill both cores at the end of the build instead of one long file running alone.
aancf_add_test_if_present(NAME test_spatial  SOURCES spatial/spatial.test.cpp LIBS aancf::cholmod aancf_falling_cable_model)
aancf_add_test_if_present(NAME test_analysis   SOURCES analysis/analysis.test.cpp
                          LIBS aancf::cholmod aancf::kinsol aancf::spectra)
aancf_add_test_if_present(NAME test_integrator SOURCES integrator/hht_index3.test.cpp integrator/step_control.test.cpp
                          LIBS aancf::cholmod)
if(TARGET test_integrator)  # as test_loads, below
  set_target_properties(test_integrator PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endif()
aancf_add_test_if_present(NAME test_adaptivity SOURCES adaptivity/adaptivity.test.cpp
                          LIBS aancf::cholmod)
aancf_add_test_if_present(NAME test_model      SOURCES model/model.test.cpp)
aancf_add_test_if_present(NAME test_winch      SOURCES model/winch.test.cpp)
aancf_add_test_if_present(NAME test_loads      SOURCES loads/line_loads.test.cpp loads/water_ground.test.cpp
                          loads/mooring_statics.test.cpp loads/added_mass.test.cpp
                          loads/obstacle_contact.test.cpp)
# test_loads' files compiled as one unit (each file in a namespace of its own): they instantiate the same stepper,
# static solver and load models, which one unit compiles once (measured at -O2: 181 s instead of 254 s for five)
if(TARGET test_loads)
  set_target_properties(test_loads PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endif()
aancf_add_test_if_present(NAME test_linear_solver SOURCES linear_solver/saddle_point.test.cpp
                          LIBS aancf::cholmod)
aancf_add_test_if_present(NAME test_sundials SOURCES integrator/sundials_ida.test.cpp LIBS aancf::cholmod aancf::sundials)
# the adaptivity policies without integration: estimators and markers on constructed shapes, the state transfer
# across mesh changes, and marking then applying one pass (three files compiled as one unit, as test_loads)
aancf_add_test_if_present(NAME test_estimators SOURCES adaptivity/estimators.test.cpp adaptivity/state_transfer.test.cpp
                          adaptivity/marking.test.cpp)
if(TARGET test_estimators)
  set_target_properties(test_estimators PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endif()
aancf_add_test_if_present(NAME test_element    SOURCES element/ancf_cable.test.cpp)
aancf_add_test_if_present(NAME test_mesh       SOURCES mesh/line_mesh.test.cpp)

# --- CLI tests of the example programs (falling_cable, taut_pulse) -----------------------------
# Bad options must exit with status 2 and a message naming the option (or every option of an impossible
# combination), before the --out folder is created (cli/expect_failure.cmake); a short good run must write
# history.csv and run.json as documented in examples/common/program.hpp (cli/check_run.cmake).
# The program is named by a generator expression, which is resolved once all targets exist.
if(AANCF_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  set(_aancf_cli_out "${CMAKE_CURRENT_BINARY_DIR}/cli")
  # <program>|<test name>|<options>|<the options the message must name, comma separated>
  # The counts and sizes of a run are checked against --max-steps (1e8) and --max-memory (16384 MB).
  foreach(_case IN ITEMS
      "falling_cable|unknown_flag|--bogus|--bogus"
      "falling_cable|elements_zero|--elements 0|--elements"
      "falling_cable|dt_zero|--dt 0|--dt"
      "falling_cable|t_end_negative|--t-end -1|--t-end"
      "falling_cable|alpha_positive|--alpha 0.5|--alpha"
      "falling_cable|density_zero|--density 0|--density"
      "falling_cable|damping_negative|--damping -1|--damping"
      "falling_cable|dt_not_a_number|--dt abc|--dt"
      "falling_cable|mesh_unknown|--mesh coarse|--mesh"
      "falling_cable|merge_unknown|--mesh adaptive --merge smooth|--merge"
      "falling_cable|phi_min_not_below_phi_max|--mesh adaptive --phi-min 0.7|--phi-min"
      "falling_cable|l_max_zero|--mesh adaptive --l-max 0|--l-max"
      "falling_cable|delta0_negative|--mesh adaptive --merge continuity --delta0 -1e-4|--delta0"
      "falling_cable|snapshot_after_end|--t-end 0.5 --snapshots 0.6|--snapshots"
      "falling_cable|dt_1e-30|--dt 1e-30|--t-end,--dt,--max-steps"
      "falling_cable|dt_1e-300|--dt 1e-300|--t-end,--dt,--max-steps"
      "falling_cable|dt_nan|--dt nan|--dt"
      "falling_cable|t_end_inf|--t-end inf|--t-end"
      "falling_cable|t_end_1e30|--t-end 1e30|--t-end,--dt,--max-steps"
      "falling_cable|t_end_1e8|--t-end 1e8|--t-end,--dt,--max-steps"
      "falling_cable|output_every_1e-300|--output-every 1e-300|--t-end,--output-every,--max-steps"
      "falling_cable|output_every_1e-12|--output-every 1e-12|--t-end,--output-every,--max-steps"
      "falling_cable|steps_plus_outputs|--t-end 1e4 --dt 1e-4 --output-every 1e-4 --max-steps 1.5e8|--t-end,--dt,--output-every,--max-steps"
      "falling_cable|elements_1e9|--elements 1000000000|--elements,--max-memory"
      "falling_cable|elements_beyond_int|--elements 1e10|--elements"
      "falling_cable|max_elements_2e9|--mesh adaptive --max-elements 2000000000|--elements,--max-elements,--max-memory"
      "falling_cable|vtk_samples_memory|--vtk-every 0.1 --curvature-samples 10000 --elements 200000|--elements,--curvature-samples,--vtk-every,--max-memory"
      "falling_cable|curvature_samples_too_many|--curvature-samples 100000|--curvature-samples"
      "falling_cable|vtk_every_negative|--vtk-every -1|--vtk-every"
      "falling_cable|max_steps_zero|--max-steps 0|--max-steps"
      "falling_cable|max_steps_fraction|--max-steps 1.5|--max-steps"
      "falling_cable|max_steps_beyond_limit|--max-steps 1e13|--max-steps"
      "falling_cable|max_memory_zero|--max-memory 0|--max-memory"
      "falling_cable|probe_beyond_length|--probes 0.5,3.5|--probes,--length"
      "falling_cable|probe_negative|--probes -0.1|--probes"
      "falling_cable|probe_nan|--probes nan|--probes"
      "falling_cable|max_energy_error_negative|--max-energy-error -0.1|--max-energy-error"
      "falling_cable|max_mesh_change_rate_nan|--max-mesh-change-rate nan|--max-mesh-change-rate"
      "falling_cable|mesh_change_window_zero|--mesh-change-window 0|--mesh-change-window"
      "falling_cable|support_unknown|--support free|--support"
      "taut_pulse|prestretch_negative|--prestretch -0.1|--prestretch"
      "taut_pulse|prestretch_one|--prestretch 1|--prestretch"
      "taut_pulse|pulse_duration_zero|--pulse-duration 0|--pulse-duration"
      "taut_pulse|pulse_amplitude_inf|--pulse-amplitude inf|--pulse-amplitude"
      "taut_pulse|support_is_not_its_option|--support clamped|--support"
      "taut_pulse|dt_1e-30|--dt 1e-30|--t-end,--dt,--max-steps"
      "taut_pulse|output_every_1e-12|--output-every 1e-12|--t-end,--output-every,--max-steps"
      "taut_pulse|elements_1e9|--elements 1000000000|--elements,--max-memory"
      "taut_pulse|probe_beyond_length|--probes 3.01|--probes"
      "taut_pulse|mesh_unknown|--mesh graded2|--mesh"
      "falling_cable|grading_zero|--mesh graded --grading 0|--grading"
      "falling_cable|grading_underflow|--mesh graded --elements 2000 --grading 1e10|--grading"
      "falling_cable|preset_unknown|--preset best|--preset"
      "falling_cable|preset_with_uniform|--preset recommended --mesh uniform|--mesh"
      "falling_cable|estimator_unknown|--mesh adaptive --estimator kelly|--estimator"
      "falling_cable|norm_unknown|--mesh adaptive --estimator recovery --norm h1|--norm"
      "falling_cable|marker_unknown|--mesh adaptive --marker doerfler|--marker"
      "falling_cable|tolerance_zero|--mesh adaptive --marker tolerance --tolerance 0|--tolerance"
      "falling_cable|fraction_above_one|--mesh adaptive --marker fraction --fraction 1.5|--fraction"
      "falling_cable|coarsening_margin_below_one|--mesh adaptive --coarsening-margin 0.5|--coarsening-margin"
      "falling_cable|merge_below_above_divide|--mesh adaptive --estimator recovery --divide-above 1e-3 --merge-below 2e-3|--merge-below"
      "falling_cable|look_ahead_negative|--mesh adaptive --look-ahead -0.1|--look-ahead"
      "falling_cable|check_interval_nan|--mesh adaptive --check-interval nan|--check-interval"
      "falling_cable|check_every_steps_zero|--mesh adaptive --check-every-steps 0|--check-every"
      "falling_cable|min_dwell_negative|--mesh adaptive --min-dwell -1|--min-dwell"
      "falling_cable|hysteresis_below_one|--mesh adaptive --hysteresis 0.5|--hysteresis"
      "falling_cable|divide_at_unknown|--mesh adaptive --divide-at golden|--divide-at"
      "falling_cable|initial_passes_negative|--mesh adaptive --initial-passes -1|--initial-passes"
      "taut_pulse|preset_unknown|--preset fast|--preset"
      "falling_cable|dim_four|--dim 4|--dim"
      "falling_cable|damping_form_unknown|--dim 3 --damping-form kelvin|--damping-form"
      "falling_cable|initial_velocity_in_the_plane|--initial-velocity 2|--initial-velocity"
      "falling_cable|initial_velocity_profile_unknown|--dim 3 --initial-velocity-profile cubic|--initial-velocity-profile"
      "falling_cable|initial_velocity_inf|--dim 3 --initial-velocity inf|--initial-velocity"
      "falling_cable|objective_damping_scale_negative|--dim 3 --objective-damping-scale -1|--objective-damping-scale"
      "taut_pulse|dim_three_planar_program|--dim 3|--dim"
      "falling_cable|time_tolerance_zero|--time-tolerance 0|--time-tolerance"
      "falling_cable|time_tolerance_negative|--time-tolerance -1e-3|--time-tolerance"
      "falling_cable|time_tolerance_nan|--time-tolerance nan|--time-tolerance"
      "falling_cable|dt_min_without_time_tolerance|--dt-min 1e-6|--dt-min,--time-tolerance"
      "falling_cable|dt_max_without_time_tolerance|--dt-max 1e-3|--dt-max,--time-tolerance"
      "falling_cable|dt_min_above_dt_max|--time-tolerance 1e-3 --dt 1e-4 --dt-min 1e-3 --dt-max 1e-4|--dt-min,--dt-max"
      "falling_cable|dt_above_dt_max|--time-tolerance 1e-3 --dt 1e-3 --dt-max 1e-4|--dt,--dt-max,--time-tolerance"
      "falling_cable|dt_min_negative|--time-tolerance 1e-3 --dt-min -1|--dt-min")
    string(REPLACE "|" ";" _fields "${_case}")
    list(GET _fields 0 _program)
    list(GET _fields 1 _name)
    list(GET _fields 2 _options)
    list(GET _fields 3 _option)
    add_test(NAME cli.${_program}.rejects.${_name}
      COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:${_program}>" "-DARGS=${_options}"
              "-DOPTION=${_option}" "-DOUT=${_aancf_cli_out}/rejects_${_program}_${_name}"
              -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_failure.cmake")
  endforeach()

  # 0.05 s with output every 0.01 s: 6 rows from t = 0; 200 steps of the default dt = 2.5e-4 s, the first of them
  # taken as 21 sub-steps (hht_options::start_ramp = 20): 220 in run.json's counters.
  set(_aancf_cli_times "0,0.01,0.02,0.03,0.04,0.05")
  # The short run with explicit snapshot times inside [0, t-end] ...
  add_test(NAME cli.falling_cable.short_run
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
            "-DARGS=--elements 6 --t-end 0.05 --snapshots 0.05" "-DOUT=${_aancf_cli_out}/short_run"
            -DELEMENTS=6 "-DTIMES=${_aancf_cli_times}" -DSTEPS=220
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
  # The adaptive mesh writes the same files (no change happens in the first 0.05 s: the first divide of the
  # benchmark is at 0.37 s).
  add_test(NAME cli.falling_cable.short_run_adaptive
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
            "-DARGS=--mesh adaptive --merge continuity --elements 6 --t-end 0.05 --snapshots 0.05"
            "-DOUT=${_aancf_cli_out}/short_run_adaptive"
            -DELEMENTS=6 "-DTIMES=${_aancf_cli_times}" -DSTEPS=220
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
  # A graded mesh keeps its elements; the recommended preset and each estimator and marker run and write
  # the documented files (0.05 s: the preset refines the initial mesh at t = 0, so the element count is
  # not checked for it).
  add_test(NAME cli.falling_cable.short_run_graded
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
            "-DARGS=--mesh graded --elements 14 --grading 1.1 --t-end 0.05 --snapshots 0.05"
            "-DOUT=${_aancf_cli_out}/short_run_graded"
            -DELEMENTS=14 "-DTIMES=${_aancf_cli_times}" -DSTEPS=220
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
  foreach(_case IN ITEMS
      "jump_tolerance|--mesh adaptive --estimator curvature-jump --norm displacement --marker tolerance --tolerance 1e-5 --check-interval 0.005 --min-dwell 0.01"
      "recovery_fraction|--mesh adaptive --estimator recovery --marker fraction --fraction 0.3 --tolerance 1e-3 --divide-at equidistribute"
      "recovery_threshold|--mesh adaptive --estimator recovery --norm energy --marker threshold --divide-above 0.1 --look-ahead 0.02")
    string(REPLACE "|" ";" _fields "${_case}")
    list(GET _fields 0 _name)
    list(GET _fields 1 _options)
    add_test(NAME cli.falling_cable.short_run_${_name}
      COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
              "-DARGS=${_options} --t-end 0.05 --snapshots 0.05" "-DOUT=${_aancf_cli_out}/short_run_${_name}"
              "-DTIMES=${_aancf_cli_times}" -DSTEPS=220
              -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
  endforeach()
  # The recommended preset and --time-tolerance take the error-controlled step: the same files and output times,
  # and run.json's step_control consistent with its counters.
  add_test(NAME cli.falling_cable.short_run_preset
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
            "-DARGS=--preset recommended --tolerance 1e-3 --t-end 0.05 --snapshots 0.05"
            "-DOUT=${_aancf_cli_out}/short_run_preset" "-DTIMES=${_aancf_cli_times}" -DSTEPS=controlled
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
  add_test(NAME cli.falling_cable.short_run_time_tolerance
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
            "-DARGS=--elements 6 --time-tolerance 1e-4 --dt 1e-3 --t-end 0.05 --snapshots 0.05"
            "-DOUT=${_aancf_cli_out}/short_run_time_tolerance" -DELEMENTS=6 "-DTIMES=${_aancf_cli_times}"
            -DSTEPS=controlled -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
  # ParaView output (--vtk-every): the collection and every frame are consistent (io/check_vtk.py, needs
  # only Python's standard library). 0.05 s every 0.01 s: 6 frames; adaptive, so the frames follow the mesh.
  find_program(AANCF_PYTHON3 NAMES python3)
  if(AANCF_PYTHON3)
    add_test(NAME cli.falling_cable.vtk_frames
      COMMAND "${AANCF_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/io/check_vtk.py" "$<TARGET_FILE:falling_cable>"
              "${_aancf_cli_out}/vtk_frames" 6 0.01 --mesh adaptive --t-end 0.05 --snapshots 0.05)
    # Output integrity, probes and the pulse (cli/program_checks.py, Python's standard library): a signal
    # mid-run, a file-size limit, an earlier run in --out, probes.csv, and taut_pulse's physics.
    set(_aancf_checks "${CMAKE_CURRENT_SOURCE_DIR}/cli/program_checks.py")
    foreach(_signal SIGINT SIGTERM SIGHUP)
      add_test(NAME cli.falling_cable.interrupted_by_${_signal}
        COMMAND "${AANCF_PYTHON3}" "${_aancf_checks}" interrupt "$<TARGET_FILE:falling_cable>"
                "${_aancf_cli_out}/interrupted_${_signal}" ${_signal})
    endforeach()
    add_test(NAME cli.falling_cable.full_disk
      COMMAND "${AANCF_PYTHON3}" "${_aancf_checks}" full-disk "$<TARGET_FILE:falling_cable>"
              "${_aancf_cli_out}/full_disk")
    add_test(NAME cli.falling_cable.existing_run_folder
      COMMAND "${AANCF_PYTHON3}" "${_aancf_checks}" existing "$<TARGET_FILE:falling_cable>"
              "${_aancf_cli_out}/existing_run_folder")
    add_test(NAME cli.falling_cable.probes
      COMMAND "${AANCF_PYTHON3}" "${_aancf_checks}" probes "$<TARGET_FILE:falling_cable>"
              "${_aancf_cli_out}/probes")
    add_test(NAME cli.falling_cable.spatial_files_and_planar_equivalence
      COMMAND "${AANCF_PYTHON3}" "${_aancf_checks}" spatial "$<TARGET_FILE:falling_cable>"
              "${_aancf_cli_out}/spatial")
    add_test(NAME cli.falling_cable.health_monitors
      COMMAND "${AANCF_PYTHON3}" "${_aancf_checks}" health "$<TARGET_FILE:falling_cable>"
              "${_aancf_cli_out}/health")
    # Checkpoint and bit-exact restart (cli/checkpoint_checks.py, docs/CHECKPOINT.md): 0 -> 0.2 s in one go
    # against 0 -> 0.1 s, checkpoint, restart, 0.1 -> 0.2 s, every output file byte for byte and the final
    # state bit for bit: uniform, the paper's adaptive mesh (thresholds lowered so that it divides and merges
    # within 0.2 s; with VTK frames), the recommended preset (look-ahead and dwell: policy state), taut_pulse (a prescribed
    # end, constraint rows that move) and the spatial cable (S3, adaptive, out of the plane); a run interrupted by SIGINT
    # and restarted; refused checkpoints.
    set(_aancf_checkpoints "${CMAKE_CURRENT_SOURCE_DIR}/cli/checkpoint_checks.py")
    foreach(_case IN ITEMS
        "falling_cable|uniform|--elements 6"
        "falling_cable|paper_adaptive|--mesh adaptive --elements 6 --phi-max 0.05 --phi-min 0.02 --vtk-every 0.02"
        "falling_cable|preset|--preset recommended --tolerance 1e-3"
        "falling_cable|time_tolerance|--elements 8 --time-tolerance 1e-4 --dt 1e-3 --dt-max 5e-3"
        "taut_pulse|uniform|--elements 12 --output-every 0.005 --dt 1e-4"
        "falling_cable|spatial|--dim 3 --support pinned --initial-velocity-profile linear --initial-velocity 1 --mesh adaptive --elements 6 --phi-max 0.05 --phi-min 0.02 --vtk-every 0.02")
      string(REPLACE "|" ";" _fields "${_case}")
      list(GET _fields 0 _program)
      list(GET _fields 1 _name)
      list(GET _fields 2 _options)
      separate_arguments(_options UNIX_COMMAND "${_options}")
      add_test(NAME cli.${_program}.restart_bit_exact_${_name}
        COMMAND "${AANCF_PYTHON3}" "${_aancf_checkpoints}" restart "$<TARGET_FILE:${_program}>"
                "${_aancf_cli_out}/restart_${_program}_${_name}" ${_name} ${_options})
    endforeach()
    add_test(NAME cli.falling_cable.interrupted_restart_bit_exact
      COMMAND "${AANCF_PYTHON3}" "${_aancf_checkpoints}" interrupt "$<TARGET_FILE:falling_cable>"
              "${_aancf_cli_out}/interrupted_restart")
    add_test(NAME cli.falling_cable.restart_refusals
      COMMAND "${AANCF_PYTHON3}" "${_aancf_checkpoints}" refusals "$<TARGET_FILE:falling_cable>"
              "$<TARGET_FILE:taut_pulse>" "${_aancf_cli_out}/restart_refusals")
    add_test(NAME cli.taut_pulse.files_left_end_and_wave_speed
      COMMAND "${AANCF_PYTHON3}" "${_aancf_checks}" taut-pulse "$<TARGET_FILE:taut_pulse>"
              "${_aancf_cli_out}/taut_pulse")
    # What run.json and the messages say (cli/run_report_checks.py): a run that fails while it starts up,
    # a failed write of aancf-run's configuration.csv, the lock of a folder whose run is still going, a
    # folder that cannot be created, aancf-run stopped by a signal, and the progress line on a terminal.
    if(TARGET aancf-run)
      set(_aancf_reports "${CMAKE_CURRENT_SOURCE_DIR}/cli/run_report_checks.py")
      set(_aancf_scenario "${PROJECT_SOURCE_DIR}/examples/scenarios/falling_cable.toml")
      add_test(NAME cli.run_report.startup_failure
        COMMAND "${AANCF_PYTHON3}" "${_aancf_reports}" startup-failure "$<TARGET_FILE:falling_cable>"
                "$<TARGET_FILE:aancf-run>" "${_aancf_scenario}" "${_aancf_cli_out}/report_startup_failure")
      add_test(NAME cli.run_report.configuration_write_failure
        COMMAND "${AANCF_PYTHON3}" "${_aancf_reports}" configuration-write "$<TARGET_FILE:aancf-run>"
                "${_aancf_scenario}" "${_aancf_cli_out}/report_configuration_write")
      add_test(NAME cli.run_report.folder_lock
        COMMAND "${AANCF_PYTHON3}" "${_aancf_reports}" lock "$<TARGET_FILE:falling_cable>"
                "${_aancf_cli_out}/report_lock")
      add_test(NAME cli.run_report.folder_not_created
        COMMAND "${AANCF_PYTHON3}" "${_aancf_reports}" folder-not-created "$<TARGET_FILE:falling_cable>"
                "$<TARGET_FILE:aancf-run>" "${_aancf_scenario}" "${_aancf_cli_out}/report_folder_not_created")
      add_test(NAME cli.run_report.signal_checkpoint
        COMMAND "${AANCF_PYTHON3}" "${_aancf_reports}" signal-checkpoint "$<TARGET_FILE:aancf-run>"
                "$<TARGET_FILE:falling_cable>" "${_aancf_scenario}" "${_aancf_cli_out}/report_signal_checkpoint")
      add_test(NAME cli.run_report.progress_on_a_terminal
        COMMAND "${AANCF_PYTHON3}" "${_aancf_reports}" progress "$<TARGET_FILE:falling_cable>"
                "$<TARGET_FILE:taut_pulse>" "$<TARGET_FILE:aancf-run>" "${_aancf_scenario}"
                "${_aancf_cli_out}/report_progress")
      # Malformed obstacles: capstan.toml with a radius of 0, and without the contact's diameter, written here
      # at configure time, must be refused with exit 2 naming the key (cli/expect_failure.cmake)
      set(_aancf_capstan_file "${PROJECT_SOURCE_DIR}/examples/scenarios/capstan.toml")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_aancf_capstan_file}")
      file(READ "${_aancf_capstan_file}" _aancf_capstan)
      string(REPLACE "\nradius = 0.5 " "\nradius = 0.0 " _aancf_bad "${_aancf_capstan}")
      file(WRITE "${_aancf_cli_out}/obstacle_radius_zero.toml" "${_aancf_bad}")
      string(REGEX REPLACE "\ndiameter_hydro = [^\n]*" "" _aancf_bad "${_aancf_capstan}")
      file(WRITE "${_aancf_cli_out}/obstacle_without_diameter.toml" "${_aancf_bad}")
      foreach(_case IN ITEMS "radius_zero|obstacle.radius" "without_diameter|cable.diameter_hydro")
        string(REPLACE "|" ";" _fields "${_case}")
        list(GET _fields 0 _name)
        list(GET _fields 1 _key)
        add_test(NAME cli.aancf-run.rejects.obstacle_${_name}
          COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:aancf-run>"
                  "-DARGS=${_aancf_cli_out}/obstacle_${_name}.toml" "-DOPTION=${_key}"
                  "-DOUT=${_aancf_cli_out}/rejects_aancf-run_obstacle_${_name}"
                  -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_failure.cmake")
      endforeach()
      # The error-controlled step's keys in [analysis]: falling_cable.toml with a tolerance of 0, dt_min without a
      # tolerance, and dt above dt_max
      file(READ "${_aancf_scenario}" _aancf_falling)
      set(_aancf_dt_line "
dt = 2.5e-4                       # s")
      foreach(_case IN ITEMS "time_tolerance_zero|time_tolerance = 0.0|analysis.time_tolerance"
                             "dt_min_without_tolerance|dt_min = 1e-6|analysis.dt_min"
                             "dt_above_dt_max|time_tolerance = 1e-3
dt_max = 1e-4|analysis.dt,analysis.dt_max")
        string(REPLACE "|" ";" _fields "${_case}")
        list(GET _fields 0 _name)
        list(GET _fields 1 _keys)
        list(GET _fields 2 _key)
        string(REPLACE "${_aancf_dt_line}" "${_aancf_dt_line}
${_keys}" _aancf_bad "${_aancf_falling}")
        file(WRITE "${_aancf_cli_out}/analysis_${_name}.toml" "${_aancf_bad}")
        add_test(NAME cli.aancf-run.rejects.analysis_${_name}
          COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:aancf-run>"
                  "-DARGS=${_aancf_cli_out}/analysis_${_name}.toml" "-DOPTION=${_key}"
                  "-DOUT=${_aancf_cli_out}/rejects_aancf-run_analysis_${_name}"
                  -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_failure.cmake")
      endforeach()
    endif()
  endif()
  # ... and with the default snapshot times (0.5 ... 3 s), which lie beyond a short t-end: a user
  # who only shortens the run must not have to name --snapshots.
  add_test(NAME cli.falling_cable.short_run_default_snapshots
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:falling_cable>"
            "-DARGS=--elements 6 --t-end 0.05" "-DOUT=${_aancf_cli_out}/short_run_default_snapshots"
            -DELEMENTS=6 "-DTIMES=${_aancf_cli_times}" -DSTEPS=220
            -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake")
endif()

# --- The scenarios of aancf-run (examples/scenarios) against their references  --------------------------
# tests/scenarios/scenarios.test.cpp runs the program on each shipped scenario (scenario_runner.hpp) and
# compares with references it computes itself (Boost.Odeint for the elastica: Debian's libboost-dev).
if(AANCF_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  find_package(Boost 1.66 QUIET)
  find_package(nlohmann_json 3 CONFIG QUIET)
  if(Boost_FOUND AND nlohmann_json_FOUND)
    aancf_add_test(NAME test_scenarios SOURCES scenarios/scenarios.test.cpp scenarios/water.test.cpp
                                            scenarios/touchdown.test.cpp scenarios/obstacle.test.cpp
                                            scenarios/winch.test.cpp scenarios/winch_scenarios.test.cpp)
  endif()
  if(TARGET test_scenarios)  # (not when AANCF_SKIP_TESTS leaves it out)
    target_link_libraries(test_scenarios PRIVATE Boost::headers nlohmann_json::nlohmann_json)
    target_sources(test_scenarios PRIVATE scenarios/initial_shape.test.cpp)
    target_compile_definitions(test_scenarios PRIVATE
      "AANCF_RUN_PROGRAM=\"$<TARGET_FILE:aancf-run>\""
      "AANCF_FALLING_CABLE=\"$<TARGET_FILE:falling_cable>\""
      "AANCF_TAUT_PULSE=\"$<TARGET_FILE:taut_pulse>\""
      "AANCF_SCENARIOS=\"${PROJECT_SOURCE_DIR}/examples/scenarios\""
      "AANCF_TEST_OUT=\"${CMAKE_CURRENT_BINARY_DIR}/scenarios\"")
    add_dependencies(test_scenarios aancf-run falling_cable taut_pulse)
    # its files compiled as one unit (each in a namespace of its own): each includes the scenario reader, the runner
    # and the elastica's Boost.Odeint, which one unit parses once
    set_target_properties(test_scenarios PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  elseif(NOT (Boost_FOUND AND nlohmann_json_FOUND))
    message(STATUS "aancf: skipping test_scenarios: needs Boost (libboost-dev) and nlohmann-json")
  endif()
endif()

# --- The option table (include/aancf/options/option_table.hpp): a test-only entry on the command line, in a scenario,
# in run.json and in docs/PARAMETERS.md; the doc lists every mesh option with the table's unit and range.
if(AANCF_BUILD_EXAMPLES AND TARGET aancf::scenario)
  aancf_add_test(NAME test_option_table SOURCES options/option_table.test.cpp
                 LIBS aancf::scenario aancf_falling_cable_model aancf_taut_pulse_model)
  if(TARGET test_option_table)
    target_compile_definitions(test_option_table PRIVATE
      "AANCF_PARAMETERS_DOC=\"${PROJECT_SOURCE_DIR}/docs/PARAMETERS.md\"")
  endif()
endif()

# --- Replay of the fuzz corpus of the programs' options (tests/fuzz) ------------------------------
# scripts/fuzz.sh grows the corpus with libFuzzer (clang); here every input is replayed through the same
# target, built with the normal compiler: a finding aborts (an uncaught exception, a broken invariant).
if(AANCF_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  find_package(CLI11 CONFIG QUIET)
  if(CLI11_FOUND)
    aancf_add_optimised_executable(fuzz_program_options_replay
      SOURCES fuzz/program_options.fuzz.cpp fuzz/fuzz_replay.cpp
      LIBS aancf_falling_cable_model aancf_taut_pulse_model WHAT test)
    add_test(NAME fuzz.program_options.replay
      COMMAND fuzz_program_options_replay "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/program_options")
    # the checkpoint reader (fuzz/checkpoint.fuzz.cpp): header, checksum, decoding and restore
    aancf_add_optimised_executable(fuzz_checkpoint_replay
      SOURCES fuzz/checkpoint.fuzz.cpp fuzz/fuzz_replay.cpp LIBS aancf_program WHAT test)
    add_test(NAME fuzz.checkpoint.replay
      COMMAND fuzz_checkpoint_replay "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/checkpoint")
  endif()
  # the scenario files of aancf-run (fuzz/scenario.fuzz.cpp; corpus: the shipped scenarios and malformed ones)
  if(TARGET aancf::scenario)
    aancf_add_optimised_executable(fuzz_scenario_replay
      SOURCES fuzz/scenario.fuzz.cpp fuzz/fuzz_replay.cpp LIBS aancf::scenario WHAT test)
    add_test(NAME fuzz.scenario.replay
      COMMAND fuzz_scenario_replay "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/scenario")
  endif()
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
# A type that does not meet the estimator, marker, merge-rule, DAE-problem or load requirements must stop the
# compiler with the library's message as its first error (adaptivity/policy_checks/bad_policy.cpp); the control
# case must compile.
set(_aancf_policy_includes "${PROJECT_SOURCE_DIR}/include;$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>")
foreach(_case IN ITEMS
    "control||"
    "estimator|BAD_ESTIMATOR|does not meet the estimator requirements"
    "marker|BAD_MARKER|does not meet the marker requirements"
    "merge_rule|BAD_MERGE_RULE|does not meet the merge-rule requirements"
    "policy_state|BAD_POLICY_STATE|has only one of save_state / load_state"
    "dae_problem|BAD_PROBLEM|does not meet the DAE problem requirements: it needs `void mass_times"
    "line_load|BAD_LINE_LOAD|does not meet the line-load requirements"
    "point_load|BAD_POINT_LOAD|does not meet the point-load requirements")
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

# --- The theory the code cites is in the repository ------------------------------------------------------
# Every "THEORY.md section N[.M]" citation resolves to a heading of docs/THEORY.md, nothing points outside the
# checkout for it, and no tracker numbers are left in include/, examples/, bench/, docs/ and README.md
# (docs/check_theory_citations.cmake; no compiler needed).
add_test(NAME docs.theory_citations
  COMMAND ${CMAKE_COMMAND} "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/docs/check_theory_citations.cmake")

# examples/minimal runs, prints what it says, and agrees with falling_cable on the same adaptive run
# (tests/examples/check_minimal.cmake).
if(TARGET minimal)
  add_test(NAME example.minimal
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:minimal>" "-DFALLING_CABLE=$<TARGET_FILE:falling_cable>"
            "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_minimal" -P "${CMAKE_CURRENT_SOURCE_DIR}/examples/check_minimal.cmake")
endif()
