# A project outside aancf's tree that uses the installed package, as any
# consumer would. Built by tests/package/run_consumer_test.cmake.
cmake_minimum_required(VERSION 3.16)
project(aancf_consumer LANGUAGES CXX)

# AANCF_COMPONENTS: comma-separated optional aancf targets (cholmod, sundials, scenario)
# to require and try.
string(REPLACE "," ";" AANCF_COMPONENTS "${AANCF_COMPONENTS}")
find_package(aancf REQUIRED COMPONENTS ${AANCF_COMPONENTS})
message(STATUS "aancf_DIR=${aancf_DIR} aancf_VERSION=${aancf_VERSION}")

add_executable(aancf_consumer main.cpp)
target_link_libraries(aancf_consumer PRIVATE aancf::aancf)

foreach(component IN LISTS AANCF_COMPONENTS)
  add_executable(aancf_consumer_${component} ${component}_check.cpp)
  target_link_libraries(aancf_consumer_${component} PRIVATE aancf::${component})
endforeach()
