# package_consumer: installs this build tree into a scratch prefix, then
# configures, builds and runs tests/package/consumer against it with
# find_package(aancf). It uses only the install component
# aancf_development, so it needs none of the other test executables.

set(_components "")
foreach(component cholmod sundials scenario)
  if(TARGET aancf::${component})
    list(APPEND _components ${component})
  endif()
endforeach()
string(REPLACE ";" "," _components "${_components}")

add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DAANCF_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_consumer
    -DEXPECTED_VERSION=${PROJECT_VERSION}
    -DCOMPONENTS=${_components}
    -DCONFIG=$<CONFIG>
    -DGENERATOR=${CMAKE_GENERATOR}
    -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 600 LABELS package)

# package_programs: `cmake --install --component aancf_programs` puts falling_cable, taut_pulse and aancf-run
# into the prefix's bin/, and each runs from there (--help, and aancf-run on a shipped scenario).
if(TARGET aancf-run AND TARGET falling_cable AND TARGET taut_pulse)
  include(GNUInstallDirs)
  add_test(NAME package_programs
    COMMAND ${CMAKE_COMMAND}
      -DAANCF_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_programs
      -DBINDIR=${CMAKE_INSTALL_BINDIR}
      -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/scenarios/cantilever_tip_force.toml
      -DCONFIG=$<CONFIG>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_programs_install_test.cmake)
  set_tests_properties(package_programs PROPERTIES TIMEOUT 300 LABELS package)
endif()
