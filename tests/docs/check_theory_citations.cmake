# Checks that the theory the code cites is in the repository (run with cmake -P, no compiler needed):
#
#   cmake -DSOURCE_DIR=<the checkout> [-DVERBOSE=ON] -P tests/docs/check_theory_citations.cmake
#
# (VERBOSE lists every citation found.)
#
# 1. Every citation of a section of docs/THEORY.md in include/, examples/, bench/, tests/, docs/ and README.md
#    names a heading that docs/THEORY.md has: "THEORY.md section 3", "section 3.2", "sections 1 and 5",
#    "sections 2, 3 and 5", "sections 2-4" (a range of top-level sections means every one in it), also when the
#    citation is wrapped onto the next comment line. Top-level headings are "## N. Title", subsections
#    "### N.M Title", and a subsection must sit under its section.
# 2. No file there points outside the repository for the theory (the design notes or the paper's text beside the
#    checkout), and a markdown link to THEORY.md resolves to docs/THEORY.md.
# 3. No tracker numbers ("issue 11", "issues 8 and 9", "Issue #7") in include/, examples/, bench/, docs/ and
#    README.md: they mean nothing to a reader of the code.
#
# Every problem is reported with its file and line before the script fails, so that one run lists them all.
# Not scanned: the fuzzers' corpus (generated inputs, tests/fuzz/corpus) and this script (it names the
# patterns it looks for).

cmake_minimum_required(VERSION 3.16)  # the policies of a modern CMake (while(), if() on constants)

if(NOT SOURCE_DIR)
  get_filename_component(SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
endif()
set(_theory "${SOURCE_DIR}/docs/THEORY.md")
set(_problems "")
set(_problem_count 0)

# _report(<text>): one problem (a function, so that a file's "${...}" in the text is never expanded)
function(_report text)
  set(_problems "${_problems}  ${text}\n" PARENT_SCOPE)
  math(EXPR _count "${_problem_count} + 1")
  set(_problem_count ${_count} PARENT_SCOPE)
endfunction()

if(NOT EXISTS "${_theory}")
  message(FATAL_ERROR "check_theory_citations: ${_theory} does not exist")
endif()

# --- the headings of docs/THEORY.md -------------------------------------------------------------------------
file(READ "${_theory}" _theory_text)
set(_sections "")
set(_subsections "")
string(REGEX MATCHALL "(^|\n)##+ [^\n]*" _headings "${_theory_text}")
foreach(_heading IN LISTS _headings)
  string(STRIP "${_heading}" _heading)
  if(_heading MATCHES "^## ([0-9]+)\\. [^ ]")
    if("${CMAKE_MATCH_1}" IN_LIST _sections)
      _report("docs/THEORY.md: section ${CMAKE_MATCH_1} appears twice (heading \"${_heading}\")")
    endif()
    list(APPEND _sections "${CMAKE_MATCH_1}")
  elseif(_heading MATCHES "^### ([0-9]+)\\.([0-9]+) [^ ]")
    set(_subsection "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}")
    set(_current "")
    if(_sections)
      list(GET _sections -1 _current)
    endif()
    if(NOT _current STREQUAL CMAKE_MATCH_1)
      set(_where "heading \"${_heading}\"")
      _report("docs/THEORY.md: subsection ${_subsection} is not under section ${CMAKE_MATCH_1} (${_where})")
    endif()
    if(_subsection IN_LIST _subsections)
      _report("docs/THEORY.md: subsection ${_subsection} appears twice (heading \"${_heading}\")")
    endif()
    list(APPEND _subsections "${_subsection}")
  elseif(_heading MATCHES "^##+ [0-9]")
    _report("docs/THEORY.md: heading \"${_heading}\" is numbered neither \"## N. Title\" nor \"### N.M Title\"")
  endif()
endforeach()
if(NOT _sections)
  message(FATAL_ERROR "check_theory_citations: docs/THEORY.md has no numbered headings (\"## N. Title\")")
endif()

# --- the files to scan --------------------------------------------------------------------------------------
set(_text_globs "*.hpp" "*.cpp" "*.h" "*.md" "*.txt" "*.cmake" "*.py" "*.sh" "*.toml" "*.in" "*.dict")
set(_all_files "${SOURCE_DIR}/README.md")
set(_tracker_files "${SOURCE_DIR}/README.md")
foreach(_root IN ITEMS include examples bench tests docs)
  set(_globs "")
  foreach(_glob IN LISTS _text_globs)
    list(APPEND _globs "${SOURCE_DIR}/${_root}/${_glob}")
  endforeach()
  file(GLOB_RECURSE _found LIST_DIRECTORIES false ${_globs})
  list(FILTER _found EXCLUDE REGEX "/tests/fuzz/corpus/")
  list(FILTER _found EXCLUDE REGEX "/tests/docs/check_theory_citations\\.cmake$")
  list(SORT _found)
  list(APPEND _all_files ${_found})
  if(NOT _root STREQUAL "tests")
    list(APPEND _tracker_files ${_found})
  endif()
endforeach()

# _matches(<content> <regex> <out>): every match of regex in content as "line|text" items (text with its
# newlines and semicolons replaced, so that it stays one list item).
function(_matches content regex out)
  set(_result "")
  set(_rest "${content}")
  set(_line 1)
  while(TRUE)
    string(REGEX MATCH "${regex}" _match "${_rest}")
    if(_match STREQUAL "")
      break()
    endif()
    string(FIND "${_rest}" "${_match}" _at)
    string(SUBSTRING "${_rest}" 0 ${_at} _before)
    string(REGEX MATCHALL "\n" _breaks "${_before}")
    list(LENGTH _breaks _count)
    math(EXPR _line "${_line} + ${_count}")
    string(REGEX MATCHALL "\n" _inner "${_match}")
    list(LENGTH _inner _inner_count)
    string(LENGTH "${_match}" _length)
    math(EXPR _next "${_at} + ${_length}")
    string(SUBSTRING "${_rest}" ${_next} -1 _rest)
    string(REGEX REPLACE "[ \t]*\n[ \t]*" " " _flat "${_match}")
    string(REPLACE ";" "," _flat "${_flat}")
    list(APPEND _result "${_line}|${_flat}")
    math(EXPR _line "${_line} + ${_inner_count}")
  endwhile()
  set(${out} "${_result}" PARENT_SCOPE)
endfunction()

# _report_each(<variable> <regex> <what>): reports every match of regex in the variable's value as
# "<file>:<line>: "<match>" <what>" (the file is _name). The value is passed by name, so that a file's own
# "${...}" is never expanded.
macro(_report_each variable regex what)
  string(REGEX MATCH "${regex}" _any "${${variable}}")
  if(_any)
    _matches("${${variable}}" "${regex}" _found)
    foreach(_item IN LISTS _found)
      string(REGEX MATCH "^([0-9]+)\\|(.*)$" _unused "${_item}")
      _report("${_name}:${CMAKE_MATCH_1}: \"${CMAKE_MATCH_2}\" ${what}")
    endforeach()
  endif()
endmacro()

# a space or a line break (the citations are matched in a copy of the file without the comment prefixes of its
# lines, so that a citation wrapped onto the next comment line reads as one; CMake's regular expressions allow
# only a few groups)
set(_gap "[ \t\n]+")
set(_number "[0-9]+(\\.[0-9]+)?")
set(_separator "(,${_gap}|${_gap}and${_gap}|-|${_gap}to${_gap})")
set(_citation "THEORY\\.md${_gap}sections?${_gap}${_number}(${_separator}${_number})*")
set(_outside "shared/(design|seed)")
set(_tracker "[Ii]ssues? #?[0-9]+")
set(_citation_count 0)

foreach(_file IN LISTS _all_files)
  file(RELATIVE_PATH _name "${SOURCE_DIR}" "${_file}")
  file(READ "${_file}" _content)

  # 1. section citations
  string(FIND "${_content}" "THEORY" _has_theory)
  if(NOT _has_theory EQUAL -1)
    string(REGEX REPLACE "\n[ \t]*(//+|#+|\\*)" "\n" _uncommented "${_content}")
    _matches("${_uncommented}" "${_citation}" _found)
    foreach(_item IN LISTS _found)
      string(REGEX MATCH "^([0-9]+)\\|(.*)$" _unused "${_item}")
      set(_line "${CMAKE_MATCH_1}")
      set(_text "${CMAKE_MATCH_2}")
      math(EXPR _citation_count "${_citation_count} + 1")
      if(VERBOSE)
        message(STATUS "${_name}:${_line}: ${_text}")
      endif()
      string(REGEX REPLACE "^THEORY\\.md sections? " "" _numbers "${_text}")
      string(REGEX REPLACE " +to +" "-" _numbers "${_numbers}")  # "2 to 4" is the range 2-4
      string(REGEX MATCHALL "${_number}(-${_number})?" _parts "${_numbers}")
      foreach(_part IN LISTS _parts)
        set(_wanted "")
        if(_part MATCHES "^([0-9]+)-([0-9]+)$")
          if(CMAKE_MATCH_1 GREATER CMAKE_MATCH_2)
            _report("${_name}:${_line}: \"${_text}\": the range ${_part} is empty")
          else()
            foreach(_n RANGE ${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
              list(APPEND _wanted "${_n}")
            endforeach()
          endif()
        elseif(_part MATCHES "^(.+)-(.+)$")
          list(APPEND _wanted "${CMAKE_MATCH_1}" "${CMAKE_MATCH_2}")
        else()
          list(APPEND _wanted "${_part}")
        endif()
        foreach(_section IN LISTS _wanted)
          if(_section MATCHES "\\.")
            list(FIND _subsections "${_section}" _index)
          else()
            list(FIND _sections "${_section}" _index)
          endif()
          if(_index EQUAL -1)
            _report("${_name}:${_line}: \"${_text}\" cites section ${_section}, which docs/THEORY.md does not have")
          endif()
        endforeach()
      endforeach()
    endforeach()

    # 2. markdown links to THEORY.md resolve to docs/THEORY.md
    _matches("${_content}" "\\]\\([^)\n]*THEORY\\.md[^)\n]*\\)" _links)
    foreach(_item IN LISTS _links)
      string(REGEX MATCH "^([0-9]+)\\|\\]\\(([^)#]*)" _unused "${_item}")
      set(_line "${CMAKE_MATCH_1}")
      get_filename_component(_directory "${_file}" DIRECTORY)
      get_filename_component(_target "${_directory}/${CMAKE_MATCH_2}" ABSOLUTE)
      if(NOT _target STREQUAL _theory)
        _report("${_name}:${_line}: a link to ${CMAKE_MATCH_2}, which is not docs/THEORY.md")
      endif()
    endforeach()
  endif()

  # 2. the theory outside the repository
  _report_each(_content "[^ \t\n(`\"']*${_outside}[^ \t\n)`\"']*"
               "points outside the repository (the theory is docs/THEORY.md)")
endforeach()

# 3. tracker numbers
foreach(_file IN LISTS _tracker_files)
  file(RELATIVE_PATH _name "${SOURCE_DIR}" "${_file}")
  file(READ "${_file}" _content)
  _report_each(_content "${_tracker}" "is a tracker number: say what the thing is instead")
endforeach()

list(LENGTH _all_files _file_count)
list(LENGTH _sections _section_count)
list(LENGTH _subsections _subsection_count)
if(_problem_count GREATER 0)
  message(FATAL_ERROR "check_theory_citations: ${_problem_count} problem(s) in ${_file_count} files:\n${_problems}")
endif()
message(STATUS "check_theory_citations: ${_citation_count} citations of docs/THEORY.md (${_section_count} sections, "
               "${_subsection_count} subsections) in ${_file_count} files resolve; no tracker numbers")
