# run_program.cmake, included by the CLI check scripts: runs `<PROGRAM> <ARGS> --out <OUT>` in a fresh OUT
# (removed first) and leaves its exit status in `status`, its stdout and stderr in `output`, and a
# description of the command in `what`. RUN_TIMEOUT [s] bounds it (default 120).
if(NOT DEFINED RUN_TIMEOUT)
  set(RUN_TIMEOUT 120)
endif()
file(REMOVE_RECURSE "${OUT}")
separate_arguments(args UNIX_COMMAND "${ARGS}")
execute_process(COMMAND "${PROGRAM}" ${args} --out "${OUT}"
                RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output
                TIMEOUT ${RUN_TIMEOUT})
set(what "`${PROGRAM} ${ARGS} --out ${OUT}`")
