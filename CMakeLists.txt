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
option(GLINT_BUILD_PYTHON "Build the glint Python module when Python 3 and pybind11 are found" ON)
set(GLINT_MARCH "" CACHE STRING "Value for -march (e.g. native, x86-64-v3); empty = compiler default")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/sanitizers.cmake)

# ---- dependencies (all Debian 12 packages; see tools/setup.sh) ---------------
find_package(glm CONFIG REQUIRED)            # vector math, header only (public)
find_package(TBB CONFIG REQUIRED)            # parallel runtime: tree build, generators, renderer
find_package(OpenImageIO CONFIG REQUIRED)    # image reading (PNG/TIFF/JPEG/EXR), PNG writing
find_package(OpenEXR CONFIG REQUIRED)        # EXR writing with metadata
find_package(embree 3 CONFIG REQUIRED)       # ray tracing: used by the renderer only
find_package(CLI11 CONFIG REQUIRED)          # command line of the glint executable
find_package(pugixml CONFIG REQUIRED)        # scene files (Mitsuba 3 XML subset)
find_package(assimp CONFIG REQUIRED)         # meshes: OBJ and PLY (ASCII and binary)
find_package(ZLIB REQUIRED)                  # Mitsuba's serialized meshes
if(GLINT_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(GLINT_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()
# The Python module (optional): Python 3 with its headers and pybind11 (Debian
# python3-dev, pybind11-dev). -DPython3_EXECUTABLE=... picks the interpreter.
set(GLINT_HAVE_PYTHON OFF)
if(GLINT_BUILD_PYTHON)
  find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  # The module hands out NumPy arrays: an interpreter without NumPy (say a pyenv one first on
  # PATH) could build it but not import it.
  if(Python3_FOUND AND pybind11_FOUND)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _glint_numpy
                    OUTPUT_QUIET ERROR_QUIET)
    if(NOT _glint_numpy EQUAL 0)
      message(STATUS "glint: Python module not built: ${Python3_EXECUTABLE} has no NumPy "
                     "(-DPython3_EXECUTABLE=/usr/bin/python3 picks Debian's, with python3-numpy)")
      set(_glint_python_reported ON)
      set(pybind11_FOUND OFF)
    endif()
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(GLINT_HAVE_PYTHON ON)
  elseif(NOT _glint_python_reported)
    message(STATUS "glint: Python module not built (needs Python 3 with headers and pybind11)")
  endif()
endif()

set(GLINT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
add_library(glint_options INTERFACE)
target_compile_options(glint_options INTERFACE $<BUILD_INTERFACE:${GLINT_WARNINGS}>)
if(GLINT_MARCH)
  target_compile_options(glint_options INTERFACE $<BUILD_INTERFACE:-march=${GLINT_MARCH}>)
endif()

# ---- the libraries -----------------------------------------------------------
# Modules (dependencies point down; docs/architecture.md):
#   glint::ndf     core -> io -> ndf                              GLM, oneTBB, OpenImageIO
#   glint::render  image, scene_io -> render -> snee -> transport + OpenEXR, Embree, pugixml, Assimp
#   glint (CLI)    app
# Public headers: include/glint/<module>/; internal ones sit beside their sources in src/.
function(glint_library target export_name)
  add_library(${target} STATIC ${ARGN})
  add_library(glint::${export_name} ALIAS ${target})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name} OUTPUT_NAME ${target})
endfunction()

file(GLOB_RECURSE GLINT_NDF_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/core/*.cpp ${PROJECT_SOURCE_DIR}/src/io/*.cpp
     ${PROJECT_SOURCE_DIR}/src/ndf/*.cpp)
glint_library(glint_ndf ndf ${GLINT_NDF_SOURCES})
# GLM is configured once, here, for the library and everything that links it.
target_compile_definitions(glint_ndf PUBLIC GLM_FORCE_XYZW_ONLY GLM_FORCE_SIZE_T_LENGTH)
target_link_libraries(glint_ndf
  PUBLIC glm::glm
  PRIVATE TBB::tbb OpenImageIO::OpenImageIO $<BUILD_INTERFACE:glint_options>)
if(GLINT_SANITIZE)
  # A sanitized static library needs the sanitizer runtime wherever it is linked.
  target_link_options(glint_ndf INTERFACE $<INSTALL_INTERFACE:-fsanitize=${GLINT_SANITIZE}>)
endif()

file(GLOB_RECURSE GLINT_RENDER_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/image/*.cpp ${PROJECT_SOURCE_DIR}/src/scene_io/*.cpp
     ${PROJECT_SOURCE_DIR}/src/render/*.cpp ${PROJECT_SOURCE_DIR}/src/snee/*.cpp
     ${PROJECT_SOURCE_DIR}/src/transport/*.cpp)
glint_library(glint_render render ${GLINT_RENDER_SOURCES})
target_link_libraries(glint_render
  PUBLIC glint_ndf
  PRIVATE TBB::tbb OpenEXR::OpenEXR embree pugixml::pugixml assimp::assimp ZLIB::ZLIB
          $<BUILD_INTERFACE:glint_options>)

# ---- the command-line program -----------------------------------------------
file(GLOB GLINT_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/app/*.cpp)
add_executable(glint_cli ${GLINT_APP_SOURCES})
set_target_properties(glint_cli PROPERTIES OUTPUT_NAME glint)
target_include_directories(glint_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(glint_cli PRIVATE glint_render CLI11::CLI11 TBB::tbb glint_options)

# ---- install + exported package: find_package(glint [COMPONENTS ndf render]) ---------
install(TARGETS glint_ndf EXPORT glintNdfTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS glint_render EXPORT glintRenderTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS glint_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/glint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT glintNdfTargets NAMESPACE glint:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glint)
install(EXPORT glintRenderTargets NAMESPACE glint:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glint)
configure_package_config_file(cmake/glintConfig.cmake.in
  ${PROJECT_BINARY_DIR}/glintConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glint)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/glintConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/glintConfig.cmake ${PROJECT_BINARY_DIR}/glintConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glint)

# ---- the Python module: <build>/python/glint, installed to GLINT_PYTHON_INSTALL_DIR -----
if(GLINT_HAVE_PYTHON)
  # Relative to the prefix: Debian's interpreter searches <prefix>/lib/python3.X/dist-packages
  # for /usr/local, others lib/python3.X/site-packages.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
                    "import sys; print(any(p.endswith('dist-packages') for p in sys.path))"
                  OUTPUT_VARIABLE _glint_dist_packages OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_glint_dist_packages STREQUAL "True")
    set(_glint_site dist-packages)
  else()
    set(_glint_site site-packages)
  endif()
  set(GLINT_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_glint_site}
      CACHE STRING "Where the glint Python package is installed (relative to the prefix)")
  add_subdirectory(src/python)
endif()

# ---- tests and benchmarks ----------------------------------------------------
if(GLINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLINT_BUILD_BENCH)
  add_subdirectory(bench)
endif()

