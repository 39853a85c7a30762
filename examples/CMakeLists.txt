# Example programs. falling_cable is the paper's benchmark (THEORY.md section 5).
find_package(CLI11 CONFIG REQUIRED)          # Debian: libcli11-dev
find_package(nlohmann_json 3 CONFIG REQUIRED) # Debian: nlohmann-json3-dev

add_library(aancf_falling_cable_study INTERFACE)
target_include_directories(aancf_falling_cable_study INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/falling_cable)
target_link_libraries(aancf_falling_cable_study INTERFACE aancf::cholmod nlohmann_json::nlohmann_json)

add_executable(falling_cable falling_cable/falling_cable.cpp)
target_link_libraries(falling_cable PRIVATE aancf_falling_cable_study CLI11::CLI11)
