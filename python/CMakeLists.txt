# The compiled module aancf._aancf (src/aancf_module.cpp): glue over the runner library aancf_scenario_runner and
# the instance libraries, which keep their -O2 (nanobind_add_module's -Os applies to the glue alone). Installed in
# the component "python", which scikit-build-core puts into the wheel beside the package's Python files (aancf/).
find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)
if(NOT nanobind_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_VARIABLE _aancf_nanobind_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _aancf_nb)
  if(NOT _aancf_nb EQUAL 0)
    message(FATAL_ERROR "AANCF_BUILD_PYTHON: nanobind is not installed for ${Python_EXECUTABLE} (pip install nanobind)")
  endif()
  set(nanobind_DIR "${_aancf_nanobind_dir}")
endif()
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_aancf NB_STATIC src/aancf_module.cpp)
target_link_libraries(_aancf PRIVATE aancf_scenario_runner)
install(TARGETS _aancf LIBRARY DESTINATION aancf COMPONENT python)
