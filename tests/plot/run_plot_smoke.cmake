# run_plot_smoke.cmake: scripts/plot_study.py on a small study the test makes itself.
#
#   cmake -DPROGRAM=<falling_cable> -DPYTHON=<python3 with matplotlib> -DSCRIPT=<plot_study.py>
#         -DOUT=<folder> -P run_plot_smoke.cmake
#
# Runs falling_cable twice (uniform, --elements 2 and 4, --t-end 0.5, --out OUT/u2 and OUT/u4), then
# `PYTHON SCRIPT OUT`, and fails unless every command exits with status 0 and OUT/figures/ holds
# non-empty fig09_uniform_convergence.png, fig10_tip_displacement.png and summary.txt.
# --snapshots 0.5 is named because the default snapshot times (0.5 ... 3 s) lie beyond t-end = 0.5 s.
foreach(var PROGRAM PYTHON SCRIPT OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_plot_smoke.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
# matplotlib writes its cache into MPLCONFIGDIR; keep it out of the user's home (and out of OUT, whose
# sub-folders are the runs).
set(ENV{MPLCONFIGDIR} "${OUT}.mplconfig")

foreach(n 2 4)
  set(command "${PROGRAM}" --mesh uniform --elements ${n} --t-end 0.5 --snapshots 0.5 --out "${OUT}/u${n}")
  execute_process(COMMAND ${command} RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output
                  TIMEOUT 300)
  if(NOT status STREQUAL "0")
    string(REPLACE ";" " " shown "${command}")
    message(FATAL_ERROR "`${shown}` failed (status ${status}); output:\n${output}")
  endif()
endforeach()

execute_process(COMMAND "${PYTHON}" "${SCRIPT}" "${OUT}"
                RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output TIMEOUT 300)
if(NOT status STREQUAL "0")
  message(FATAL_ERROR "`${PYTHON} ${SCRIPT} ${OUT}` failed (status ${status}); output:\n${output}")
endif()

foreach(name fig09_uniform_convergence.png fig10_tip_displacement.png summary.txt)
  set(file "${OUT}/figures/${name}")
  if(NOT EXISTS "${file}")
    message(FATAL_ERROR "plot_study.py wrote no ${file}; output:\n${output}")
  endif()
  file(SIZE "${file}" size)
  if(size EQUAL 0)
    message(FATAL_ERROR "${file} is empty; output:\n${output}")
  endif()
endforeach()
message(STATUS "plot_study.py on ${OUT}: fig09, fig10 and summary.txt written; output:\n${output}")
