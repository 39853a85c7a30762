# aancf_add_optimised_executable(<name> SOURCES <file>... [LIBS <target>...] [WHAT <word>])
#
# The executable <name>, linked to aancf::aancf and LIBS, always compiled with -O2 (timings and numeric
# tests of Eigen code at -O0 mean nothing); AANCF_OPTIMISE_FLAG overrides it (the sanitizer build of
# scripts/sanitize-and-test.sh uses -O1, which compiles a third faster there). If a LIBS target of the
# form ns::name does not exist (its backend was not found), nothing is built and a message says which
# <WHAT> (e.g. "test") is skipped.
# Sets AANCF_EXECUTABLE_ADDED in the caller's scope to TRUE or FALSE. Used by tests/ and bench/.
set(AANCF_OPTIMISE_FLAG -O2 CACHE STRING "Optimisation flag of the test and benchmark executables")

function(aancf_add_optimised_executable name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "WHAT" "SOURCES;LIBS")
  if(NOT ARG_WHAT)
    set(ARG_WHAT "program")
  endif()
  set(AANCF_EXECUTABLE_ADDED FALSE PARENT_SCOPE)
  foreach(lib IN LISTS ARG_LIBS)
    if(lib MATCHES "::" AND NOT TARGET ${lib})
      message(WARNING "aancf: skipping the ${ARG_WHAT} ${name}, ${lib} is not available")
      return()
    endif()
  endforeach()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE aancf::aancf ${ARG_LIBS})
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${name} PRIVATE ${AANCF_OPTIMISE_FLAG})
  endif()
  set(AANCF_EXECUTABLE_ADDED TRUE PARENT_SCOPE)
endfunction()
