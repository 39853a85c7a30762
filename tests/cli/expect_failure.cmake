# expect_failure.cmake: runs a program with options it must refuse, and checks that it does so cleanly.
#
#   cmake -DPROGRAM=<exe> "-DARGS=<options, space separated>" -DOPTION=<name>[,<name>...] -DOUT=<folder>
#         [-DSTATUS=<exit status>] -P expect_failure.cmake
#
# Runs `<exe> <ARGS> --out <OUT>` and fails unless
#   - it exits with status STATUS (default 2, falling_cable's status for bad options; a crash or signal
#     is not an exit status and fails too),
#   - its output (stdout and stderr) names OPTION (each of them: the options of an impossible combination), and
#   - the folder OUT was not created (bad options are refused before anything is written).
foreach(var PROGRAM ARGS OPTION OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "expect_failure.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED STATUS)
  set(STATUS 2)
endif()

set(RUN_TIMEOUT 60)
include("${CMAKE_CURRENT_LIST_DIR}/run_program.cmake")
if(NOT status MATCHES "^[0-9]+$")
  message(FATAL_ERROR "${what} did not exit normally (${status}); output:\n${output}")
endif()
if(status EQUAL 0)
  message(FATAL_ERROR "${what} exited with status 0, expected a refusal; output:\n${output}")
endif()
if(NOT status EQUAL STATUS)
  message(FATAL_ERROR "${what} exited with status ${status}, expected ${STATUS}; output:\n${output}")
endif()
string(REPLACE "," ";" options "${OPTION}")
foreach(option IN LISTS options)
  string(FIND "${output}" "${option}" position)
  if(position EQUAL -1)
    message(FATAL_ERROR "${what}: the message does not name ${option}:\n${output}")
  endif()
endforeach()
if(EXISTS "${OUT}")
  message(FATAL_ERROR "${what} created its output folder ${OUT} although it refused the options")
endif()
message(STATUS "${what} refused with status ${status}: ${output}")
