# A separate project using the installed renderer library (tests/install/run_consumer.cmake).
cmake_minimum_required(VERSION 3.25)
project(glint_consumer LANGUAGES CXX)

find_package(glint 0.1 REQUIRED COMPONENTS render)
message(STATUS "glint ${glint_VERSION} from ${glint_DIR}")

add_executable(app main.cpp)
target_link_libraries(app PRIVATE glint::render)
# bin/app for single- and multi-config generators alike (the genex disables the per-config
# subdirectory).
set_target_properties(app PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin$<0:>")
