cmake_minimum_required(VERSION 3.25)
project(glint VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Glints on high-resolution normal maps and specular next event estimation")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GLINT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GLINT_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(GLINT_MARCH "" CACHE STRING "Value for -march (e.g. native, x86-64-v3); empty = compiler default")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- dependencies (all Debian 12 packages; see tools/setup.sh) ---------------
find_package(glm CONFIG REQUIRED)            # vector math, header only (public)
find_package(TBB CONFIG REQUIRED)            # parallel runtime: tree build, generators, renderer
find_package(OpenImageIO CONFIG REQUIRED)    # image reading (PNG/TIFF/JPEG/EXR), PNG writing
find_package(OpenEXR CONFIG REQUIRED)        # EXR writing with metadata
find_package(embree 3 CONFIG REQUIRED)       # ray tracing: used by the renderer only
find_package(CLI11 CONFIG REQUIRED)          # command line of the glint executable
find_package(pugixml CONFIG REQUIRED)        # scene files (Mitsuba 3 XML subset)
find_package(assimp CONFIG REQUIRED)         # meshes: OBJ and PLY (ASCII and binary)
if(GLINT_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(GLINT_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()

set(GLINT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
add_library(glint_options INTERFACE)
target_compile_options(glint_options INTERFACE $<BUILD_INTERFACE:${GLINT_WARNINGS}>)
if(GLINT_MARCH)
  target_compile_options(glint_options INTERFACE $<BUILD_INTERFACE:-march=${GLINT_MARCH}>)
endif()

# ---- the library -------------------------------------------------------------
# Layers (dependencies point down): core -> io -> ndf -> render -> transport. One source per concept.
file(GLOB_RECURSE GLINT_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/core/*.cpp
     ${PROJECT_SOURCE_DIR}/src/io/*.cpp
     ${PROJECT_SOURCE_DIR}/src/ndf/*.cpp
     ${PROJECT_SOURCE_DIR}/src/render/*.cpp
     ${PROJECT_SOURCE_DIR}/src/transport/*.cpp)
add_library(glint STATIC ${GLINT_SOURCES})
add_library(glint::glint ALIAS glint)
target_include_directories(glint PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(glint
  PUBLIC glm::glm
  PRIVATE TBB::tbb OpenImageIO::OpenImageIO OpenEXR::OpenEXR embree pugixml::pugixml assimp::assimp
          $<BUILD_INTERFACE:glint_options>)
target_compile_features(glint PUBLIC cxx_std_20)
set_target_properties(glint PROPERTIES EXPORT_NAME glint)

# ---- the command-line program -----------------------------------------------
file(GLOB GLINT_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/app/*.cpp)
add_executable(glint_cli ${GLINT_APP_SOURCES})
set_target_properties(glint_cli PROPERTIES OUTPUT_NAME glint)
target_link_libraries(glint_cli PRIVATE glint CLI11::CLI11 TBB::tbb glint_options)

# ---- install + exported package (find_package(glint)) -----------------------
install(TARGETS glint glint_cli EXPORT glintTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/glint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT glintTargets NAMESPACE glint:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glint)
configure_package_config_file(cmake/glintConfig.cmake.in
  ${PROJECT_BINARY_DIR}/glintConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glint)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/glintConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/glintConfig.cmake ${PROJECT_BINARY_DIR}/glintConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glint)

# ---- tests and benchmarks ----------------------------------------------------
if(GLINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLINT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
