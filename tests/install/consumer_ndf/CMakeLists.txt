# A separate project using only the installed NDF library (tests/install/run_consumer.cmake):
# find_package(glint COMPONENTS ndf) must not need the renderer's dependencies.
cmake_minimum_required(VERSION 3.25)
project(glint_ndf_consumer LANGUAGES CXX)

find_package(glint 0.1 REQUIRED COMPONENTS ndf)
message(STATUS "glint ${glint_VERSION} from ${glint_DIR}")
foreach(renderer_only glint::render embree assimp::assimp pugixml::pugixml OpenEXR::OpenEXR)
  if(TARGET ${renderer_only})
    message(FATAL_ERROR "find_package(glint COMPONENTS ndf) brought in ${renderer_only}")
  endif()
endforeach()

add_executable(app main.cpp)
target_link_libraries(app PRIVATE glint::ndf)
# bin/app for single- and multi-config generators alike (the genex disables the per-config
# subdirectory).
set_target_properties(app PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin$<0:>")
