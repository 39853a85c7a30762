# cmake -DCOMPILER=... -DSOURCE=... -DINCLUDES="a;b" -DDEFINE=BAD_X -DMESSAGE=regex -P expect_compile_error.cmake
# Compiles SOURCE with -fsyntax-only. With DEFINE, the compilation must fail and its output must match
# MESSAGE (the library's static_assert text); without DEFINE it must succeed. -Wfatal-errors: the compiler
# stops at its first error, so the message must be that first error, the one a user reads (the library
# evaluates its checks before the code that uses the type; without it the compiler went on through that code,
# which took the dae_problem case 35 s).
set(args -std=c++17 -fsyntax-only -Wfatal-errors)
foreach(dir IN LISTS INCLUDES)
  list(APPEND args "-I${dir}")
endforeach()
if(DEFINE)
  list(APPEND args "-D${DEFINE}")
endif()
execute_process(COMMAND "${COMPILER}" ${args} "${SOURCE}" RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT DEFINE)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "the control case does not compile:\n${err}")
  endif()
  return()
endif()
if(status EQUAL 0)
  message(FATAL_ERROR "compiling with -D${DEFINE} succeeded; the policy check should have stopped it")
endif()
if(NOT "${out}${err}" MATCHES "${MESSAGE}")
  message(FATAL_ERROR "the compiler stopped, but without the message '${MESSAGE}':\n${err}")
endif()
