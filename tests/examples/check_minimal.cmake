# Runs examples/minimal and checks what it prints: a header, one line every 0.05 s up to t = 0.5 s, a tip that
# stays on the sphere of the cable's length about the clamped root, and a mesh that divided (the paper's
# adaptive mesh refines the root within the first 0.5 s).
# With FALLING_CABLE, also that its tip at 0.5 s is falling_cable's on the same adaptive mesh (the program layer
# runs the same library loop: the two must agree to the 6 printed decimals).
#   cmake -DPROGRAM=<path to minimal> [-DFALLING_CABLE=<path> -DOUT=<folder>] -P check_minimal.cmake
cmake_policy(SET CMP0007 NEW)  # lists keep empty elements
execute_process(COMMAND "${PROGRAM}" RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "minimal exited with ${status}: ${errors}")
endif()
string(STRIP "${output}" output)
string(REPLACE "\n" ";" lines "${output}")
list(GET lines 0 header)
if(NOT header STREQUAL "t tip_x tip_y elements")
  message(FATAL_ERROR "unexpected header '${header}'")
endif()
list(REMOVE_AT lines 0)
list(LENGTH lines rows)
if(NOT rows EQUAL 11)  # t = 0, 0.05, ..., 0.5
  message(FATAL_ERROR "expected 11 rows (t = 0 to 0.5 s every 0.05 s), got ${rows}:\n${output}")
endif()
set(most_elements 0)
foreach(line IN LISTS lines)
  separate_arguments(fields UNIX_COMMAND "${line}")
  list(GET fields 0 t)
  list(GET fields 1 x)
  list(GET fields 2 y)
  list(GET fields 3 elements)
  # The tip's distance from the root: the cable is 3 m long and its strain is about T/EA ~ 1e-5 (EA = 1.6e5
  # N, T at most a few N), so the chord is never more than 3 m + 1 mm (and the truncation to mm only lowers
  # it); its bending keeps the chord above 2.5 m within the first 0.5 s, while the tip falls about 1 m.
  # cmake's math() is integer-only: the coordinates as whole millimetres (truncated; |x|, |y| < 4 m)
  foreach(c x y)
    string(REGEX REPLACE "^-?([0-9]+)\\.([0-9][0-9][0-9]).*" "\\1\\2" mm "${${c}}")
    string(REGEX REPLACE "^0+" "" mm "${mm}")
    if(mm STREQUAL "")
      set(mm 0)
    endif()
    set(${c}_mm ${mm})
  endforeach()
  math(EXPR r2 "${x_mm} * ${x_mm} + ${y_mm} * ${y_mm}")
  if(r2 GREATER 9006001 OR r2 LESS 6250000)  # (3001 mm)^2, (2500 mm)^2
    message(FATAL_ERROR "tip at t = ${t} s is ${x}, ${y}: not 2.5-3.001 m from the root")
  endif()
  if(elements GREATER most_elements)
    set(most_elements ${elements})
  endif()
endforeach()
if(NOT t STREQUAL "0.5000")
  message(FATAL_ERROR "the last row is at t = ${t}, not 0.5000")
endif()
if(NOT y LESS 0)
  message(FATAL_ERROR "the tip did not fall (tip_y = ${y} at t = 0.5 s)")
endif()
if(NOT most_elements GREATER 6)
  message(FATAL_ERROR "the adaptive mesh never divided (at most ${most_elements} elements)")
endif()
if(FALLING_CABLE)
  file(REMOVE_RECURSE "${OUT}")
  execute_process(COMMAND "${FALLING_CABLE}" --mesh adaptive --t-end 0.5 --out "${OUT}" RESULT_VARIABLE status
                  OUTPUT_QUIET ERROR_VARIABLE errors)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "falling_cable exited with ${status}: ${errors}")
  endif()
  file(STRINGS "${OUT}/history.csv" rows REGEX "^0\\.5,")
  list(GET rows 0 row)
  string(REPLACE "," ";" columns "${row}")
  list(GET columns 2 program_x)
  list(GET columns 3 program_y)
  foreach(c x y)
    # |minimal's 6-decimal value - the program's| <= 5e-7 (the rounding of the print), checked as
    # |round(program * 1e6) - minimal * 1e6| <= 1 in integers
    string(REGEX REPLACE "^(-?)([0-9]+)\\.([0-9]+)$" "\\1\\2\\3" printed "${${c}}")
    math(EXPR printed "${printed}")
    string(REGEX MATCH "^(-?)([0-9]+)\\.([0-9]*)" whole "${program_${c}}")
    set(sign "${CMAKE_MATCH_1}")
    string(SUBSTRING "${CMAKE_MATCH_3}0000000" 0 7 digits)  # 7 decimals, truncated
    math(EXPR micro "(${CMAKE_MATCH_2}${digits} + 5) / 10")  # round to 6 decimals
    if(sign STREQUAL "-")
      math(EXPR micro "-${micro}")
    endif()
    math(EXPR gap "${micro} - ${printed}")
    if(gap GREATER 1 OR gap LESS -1)
      message(FATAL_ERROR "tip_${c} at 0.5 s: minimal ${${c}}, falling_cable ${program_${c}}")
    endif()
  endforeach()
endif()
message(STATUS "minimal: 11 rows, tip within 2.5-3.001 m of the root, tip_y = ${y} m at 0.5 s, up to ${most_elements} elements")
