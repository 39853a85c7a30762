# check_run.cmake: runs falling_cable and checks the files it documents (examples/common/program.hpp).
#
#   cmake -DPROGRAM=<exe> "-DARGS=<options, space separated>" -DOUT=<folder> -DELEMENTS=<n>
#         -DTIMES=<t0,t1,...> -DSTEPS=<n> -P check_run.cmake
#
# Runs `<exe> <ARGS> --out <OUT>` and fails unless it exits with status 0 and
#   - OUT/history.csv has exactly the documented header, then one row of 11 numbers per output time
#     in TIMES (in order, compared as numbers), each with ELEMENTS elements;
#   - OUT/events.csv, snapshots.csv, curvature.csv and shape.csv exist with their documented headers;
#   - OUT/run.json parses, says status "completed", final_time T_END, final_elements ELEMENTS,
#     counters.steps STEPS and parameters.elements ELEMENTS, T_END being the last of TIMES. STEPS "controlled": an
#     error-controlled step, whose step_control counters are checked for consistency instead.
# Without -DELEMENTS (an adaptive run whose count varies) the element counts are not compared.
# (CMake's if(EQUAL) compares numbers as doubles, so "0.03" matches 3 * 0.01 printed to 12 digits.)
foreach(var PROGRAM ARGS OUT TIMES STEPS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_run.cmake: -D${var}=... is required")
  endif()
endforeach()
string(REPLACE "," ";" times "${TIMES}")
list(LENGTH times ROWS)
list(GET times -1 T_END)

set(RUN_TIMEOUT 120)
include("${CMAKE_CURRENT_LIST_DIR}/run_program.cmake")
if(NOT status STREQUAL "0")
  message(FATAL_ERROR "${what} failed (status ${status}); output:\n${output}")
endif()

# --- history.csv ---
set(history "${OUT}/history.csv")
if(NOT EXISTS "${history}")
  message(FATAL_ERROR "${what} wrote no ${history}")
endif()
file(STRINGS "${history}" lines)
list(LENGTH lines line_count)
if(line_count EQUAL 0)
  message(FATAL_ERROR "${history} is empty")
endif()
list(GET lines 0 header)
set(expected_header "t,elements,tip_x,tip_y,tip_vx,tip_vy,kinetic,strain,gravity,dissipated,total")
if(NOT header STREQUAL expected_header)
  message(FATAL_ERROR "${history}: header is\n  ${header}\nexpected\n  ${expected_header}")
endif()
math(EXPR rows "${line_count} - 1")
if(NOT rows EQUAL ROWS)
  message(FATAL_ERROR "${history} has ${rows} rows, expected ${ROWS} (one per output time from t = 0 to ${T_END})")
endif()
set(number "[-+]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][-+]?[0-9]+)?")
foreach(k RANGE 1 ${rows})
  list(GET lines ${k} row)
  string(REPLACE "," ";" fields "${row}")
  list(LENGTH fields field_count)
  if(NOT field_count EQUAL 11)
    message(FATAL_ERROR "${history} row ${k} has ${field_count} fields, expected 11: ${row}")
  endif()
  foreach(field IN LISTS fields)
    if(NOT field MATCHES "^${number}$")
      message(FATAL_ERROR "${history} row ${k}: '${field}' is not a number: ${row}")
    endif()
  endforeach()
  list(GET fields 0 t)
  list(GET fields 1 elements)
  math(EXPR index "${k} - 1")
  list(GET times ${index} expected_t)
  if(NOT t EQUAL expected_t)
    message(FATAL_ERROR "${history} row ${k} is at t = ${t}, expected ${expected_t}: ${row}")
  endif()
  if(DEFINED ELEMENTS AND NOT elements EQUAL ELEMENTS)
    message(FATAL_ERROR "${history} row ${k} has ${elements} elements, expected ${ELEMENTS}: ${row}")
  endif()
endforeach()
if(NOT t EQUAL T_END)
  message(FATAL_ERROR "${history}: the last row is at t = ${t}, expected t-end = ${T_END}")
endif()

# --- the other files: their documented headers (the contract with scripts) ---
foreach(entry IN ITEMS
    "events.csv|t,action,element,x0,x1,length,dq_d0,dq_d1,energy_before,energy_after"
    "snapshots.csv|t,node,s,x,y"
    "curvature.csv|t,s,curvature"
    "shape.csv|t,s,x,y")
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 expected)
  if(NOT EXISTS "${OUT}/${name}")
    message(FATAL_ERROR "${what} wrote no ${OUT}/${name}")
  endif()
  file(STRINGS "${OUT}/${name}" file_lines LIMIT_COUNT 1)
  if(NOT file_lines STREQUAL expected)
    message(FATAL_ERROR "${OUT}/${name}: header is\n  ${file_lines}\nexpected\n  ${expected}")
  endif()
endforeach()

# --- run.json ---
set(report_file "${OUT}/run.json")
if(NOT EXISTS "${report_file}")
  message(FATAL_ERROR "${what} wrote no ${report_file}")
endif()
file(READ "${report_file}" report)
macro(json_get variable)
  string(JSON ${variable} ERROR_VARIABLE json_error GET "${report}" ${ARGN})
  if(json_error)
    message(FATAL_ERROR "${report_file}: ${ARGN}: ${json_error}\n${report}")
  endif()
endmacro()
json_get(run_status status)
json_get(final_time final_time)
json_get(final_elements final_elements)
json_get(steps counters steps)
json_get(parameter_elements parameters elements)
if(NOT run_status STREQUAL "completed")
  message(FATAL_ERROR "${report_file}: status is '${run_status}', expected 'completed'")
endif()
if(NOT final_time EQUAL T_END)
  message(FATAL_ERROR "${report_file}: final_time is ${final_time}, expected ${T_END}")
endif()
if(DEFINED ELEMENTS AND (NOT final_elements EQUAL ELEMENTS OR NOT parameter_elements EQUAL ELEMENTS))
  message(FATAL_ERROR "${report_file}: final_elements ${final_elements}, parameters.elements ${parameter_elements}, expected ${ELEMENTS}")
endif()
if(STEPS STREQUAL "controlled")
  # an error-controlled step: run.json's step_control counts the same steps, at least one per output interval,
  # each no longer than an output interval (the equal division of each interval) and no shorter than the smallest
  json_get(controlled_steps step_control steps)
  json_get(smallest step_control smallest_step)
  json_get(largest step_control largest_step)
  math(EXPR intervals "${ROWS} - 1")
  if(NOT controlled_steps EQUAL steps OR steps LESS intervals)
    message(FATAL_ERROR "${report_file}: counters.steps ${steps}, step_control.steps ${controlled_steps}, for "
                        "${intervals} output intervals")
  endif()
  if(NOT smallest GREATER 0 OR smallest GREATER largest OR largest GREATER 0.0100000001)
    message(FATAL_ERROR "${report_file}: steps in [${smallest}, ${largest}] s")
  endif()
elseif(NOT steps EQUAL STEPS)
  message(FATAL_ERROR "${report_file}: counters.steps is ${steps}, expected ${STEPS}")
endif()
message(STATUS "${what}: history.csv (${rows} rows) and run.json (${steps} steps) as documented")
