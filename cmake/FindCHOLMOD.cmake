#[=======================================================================[.rst:
FindCHOLMOD
-----------

Finds CHOLMOD, the sparse Cholesky solver of SuiteSparse, for SuiteSparse
versions that ship no CMake package configuration (Debian 12's SuiteSparse
5.12 is one).

Imported target
^^^^^^^^^^^^^^^

``CHOLMOD::CHOLMOD``
  The CHOLMOD library with its include directory and the SuiteSparse
  libraries it depends on (suitesparseconfig, amd, colamd, camd, ccolamd).
  When ``libcholmod`` is a static archive, BLAS, LAPACK, METIS (if found)
  and OpenMP (if found) are added too, since a static archive does not carry
  its own dependencies. A shared ``libcholmod`` records them itself.

Result variables
^^^^^^^^^^^^^^^^

``CHOLMOD_FOUND``
  True when the header and all libraries were found.
``CHOLMOD_VERSION``
  CHOLMOD's version, from ``CHOLMOD_MAIN_VERSION`` etc. (e.g. ``3.0.14``).
``CHOLMOD_SUITESPARSE_VERSION``
  The SuiteSparse release the header belongs to (e.g. ``5.12.0``), if known.
``CHOLMOD_INCLUDE_DIRS``
  Directory to add so that ``#include <cholmod.h>`` works.
``CHOLMOD_LIBRARIES``
  Libraries to link, in link order.

Cache variables
^^^^^^^^^^^^^^^

``CHOLMOD_INCLUDE_DIR``, ``CHOLMOD_LIBRARY`` and ``CHOLMOD_<DEP>_LIBRARY``
for ``<DEP>`` in ``AMD COLAMD CAMD CCOLAMD SUITESPARSECONFIG``. Set
``CHOLMOD_ROOT`` (or ``SuiteSparse_ROOT``) to search a non-standard prefix.
#]=======================================================================]

include(FindPackageHandleStandardArgs)

set(_cholmod_hints ${CHOLMOD_ROOT} $ENV{CHOLMOD_ROOT} ${SuiteSparse_ROOT} $ENV{SuiteSparse_ROOT})

find_path(CHOLMOD_INCLUDE_DIR
  NAMES cholmod.h
  HINTS ${_cholmod_hints}
  PATH_SUFFIXES suitesparse include/suitesparse include)

find_library(CHOLMOD_LIBRARY
  NAMES cholmod
  HINTS ${_cholmod_hints}
  PATH_SUFFIXES lib lib64)

# The SuiteSparse libraries that libcholmod calls into.
set(_cholmod_deps AMD COLAMD CAMD CCOLAMD SUITESPARSECONFIG)
set(_cholmod_dep_vars)
foreach(_dep IN LISTS _cholmod_deps)
  string(TOLOWER "${_dep}" _name)
  find_library(CHOLMOD_${_dep}_LIBRARY
    NAMES ${_name}
    HINTS ${_cholmod_hints}
    PATH_SUFFIXES lib lib64)
  mark_as_advanced(CHOLMOD_${_dep}_LIBRARY)
  list(APPEND _cholmod_dep_vars CHOLMOD_${_dep}_LIBRARY)
endforeach()

# Reads "<prefix>_MAIN_VERSION", "_SUB_VERSION", "_SUBSUB_VERSION" from a header
# into "<out>" as "main.sub.subsub"; leaves "<out>" empty if any is missing.
function(_cholmod_read_version file prefix out)
  set(_version "")
  if(EXISTS "${file}")
    file(STRINGS "${file}" _lines REGEX "^#define ${prefix}_(MAIN|SUB|SUBSUB)_VERSION +[0-9]+")
    set(_parts)
    foreach(_part MAIN SUB SUBSUB)
      string(REGEX MATCH "${prefix}_${_part}_VERSION +([0-9]+)" _match "${_lines}")
      if(_match)
        list(APPEND _parts "${CMAKE_MATCH_1}")
      endif()
    endforeach()
    list(LENGTH _parts _count)
    if(_count EQUAL 3)
      list(JOIN _parts "." _version)
    endif()
  endif()
  set(${out} "${_version}" PARENT_SCOPE)
endfunction()

# SuiteSparse 5 keeps CHOLMOD_MAIN_VERSION in cholmod_core.h, SuiteSparse 7
# in cholmod.h itself.
set(CHOLMOD_VERSION "")
set(CHOLMOD_SUITESPARSE_VERSION "")
if(CHOLMOD_INCLUDE_DIR)
  _cholmod_read_version("${CHOLMOD_INCLUDE_DIR}/cholmod.h" CHOLMOD CHOLMOD_VERSION)
  if(NOT CHOLMOD_VERSION)
    _cholmod_read_version("${CHOLMOD_INCLUDE_DIR}/cholmod_core.h" CHOLMOD CHOLMOD_VERSION)
  endif()
  _cholmod_read_version("${CHOLMOD_INCLUDE_DIR}/SuiteSparse_config.h" SUITESPARSE
                        CHOLMOD_SUITESPARSE_VERSION)
endif()

# A static libcholmod.a needs its BLAS, LAPACK, METIS and OpenMP on the link
# line; a shared libcholmod.so names them itself (DT_NEEDED), so skip them.
set(_cholmod_extra_libs)
set(_cholmod_extra_vars)
if(CHOLMOD_LIBRARY MATCHES "\\${CMAKE_STATIC_LIBRARY_SUFFIX}$")
  find_package(LAPACK QUIET)
  find_package(BLAS QUIET)
  set(CHOLMOD_LAPACK_FOUND ${LAPACK_FOUND})
  set(CHOLMOD_BLAS_FOUND ${BLAS_FOUND})
  list(APPEND _cholmod_extra_vars CHOLMOD_LAPACK_FOUND CHOLMOD_BLAS_FOUND)
  if(LAPACK_FOUND AND BLAS_FOUND)
    list(APPEND _cholmod_extra_libs ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})
  endif()
  find_library(CHOLMOD_METIS_LIBRARY NAMES metis HINTS ${_cholmod_hints} PATH_SUFFIXES lib lib64)
  mark_as_advanced(CHOLMOD_METIS_LIBRARY)
  if(CHOLMOD_METIS_LIBRARY)
    list(APPEND _cholmod_extra_libs ${CHOLMOD_METIS_LIBRARY})
  endif()
  find_package(OpenMP QUIET COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    list(APPEND _cholmod_extra_libs OpenMP::OpenMP_CXX)
  endif()
  find_library(CHOLMOD_M_LIBRARY NAMES m)
  mark_as_advanced(CHOLMOD_M_LIBRARY)
  if(CHOLMOD_M_LIBRARY)
    list(APPEND _cholmod_extra_libs ${CHOLMOD_M_LIBRARY})
  endif()
endif()

find_package_handle_standard_args(CHOLMOD
  REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR ${_cholmod_dep_vars} ${_cholmod_extra_vars}
  VERSION_VAR CHOLMOD_VERSION)

if(CHOLMOD_FOUND)
  set(CHOLMOD_INCLUDE_DIRS "${CHOLMOD_INCLUDE_DIR}")
  set(CHOLMOD_LIBRARIES "${CHOLMOD_LIBRARY}")
  foreach(_var IN LISTS _cholmod_dep_vars)
    list(APPEND CHOLMOD_LIBRARIES "${${_var}}")
  endforeach()
  list(APPEND CHOLMOD_LIBRARIES ${_cholmod_extra_libs})

  if(NOT TARGET CHOLMOD::CHOLMOD)
    add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
    set(_cholmod_link_deps "${CHOLMOD_LIBRARIES}")
    list(REMOVE_AT _cholmod_link_deps 0)
    set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
      IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "${_cholmod_link_deps}")
  endif()
endif()

mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY)
unset(_cholmod_hints)
unset(_cholmod_deps)
unset(_cholmod_dep_vars)
unset(_cholmod_extra_libs)
unset(_cholmod_extra_vars)
unset(_cholmod_link_deps)
