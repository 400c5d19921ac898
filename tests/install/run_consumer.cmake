# tests/install/run_consumer.cmake — run with `cmake -D... -P run_consumer.cmake`:
#   1. cmake --install GLINT_BINARY_DIR --prefix WORK_DIR/prefix
#   2. configure + build CONSUMER_SOURCE_DIR with -DCMAKE_PREFIX_PATH=WORK_DIR/prefix
#   3. run the consumer's `app`
# Each failing step stops with FATAL_ERROR naming the step and showing its output.
cmake_minimum_required(VERSION 3.25)

foreach(var GLINT_BINARY_DIR CONSUMER_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

get_filename_component(consumer "${CONSUMER_SOURCE_DIR}" NAME)
set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${prefix}" "${build}")

set(config_args "")
if(NOT "${GLINT_CONFIG}" STREQUAL "")
  set(config_args --config "${GLINT_CONFIG}")
endif()

# Runs a command; on failure prints its output and stops, naming the step.
function(run_step step)
  string(REPLACE ";" " " shown "${ARGN}")
  message(STATUS "[${step}] ${shown}")
  execute_process(COMMAND ${ARGN}
                  RESULT_VARIABLE rv OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rv EQUAL 0)
    message(FATAL_ERROR "install.${consumer}: step '${step}' failed (${rv}):\n"
                        "  ${shown}\n${out}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# ---- 1. install ------------------------------------------------------------------
run_step(install ${CMAKE_COMMAND} --install "${GLINT_BINARY_DIR}" --prefix "${prefix}"
         ${config_args})
file(GLOB_RECURSE glint_config "${prefix}/*/glintConfig.cmake")
if(NOT glint_config)
  message(FATAL_ERROR "install.${consumer}: no glintConfig.cmake under ${prefix}")
endif()
message(STATUS "installed package config: ${glint_config}")

# ---- 2. configure + build the consumer ----------------------------------------------
set(configure_args -S "${CONSUMER_SOURCE_DIR}" -B "${build}"
    "-DCMAKE_PREFIX_PATH=${prefix}"
    # only this prefix may provide glint: no user/system package registries
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
if(NOT "${CONSUMER_GENERATOR}" STREQUAL "")
  list(APPEND configure_args -G "${CONSUMER_GENERATOR}")
endif()
if(NOT "${CONSUMER_MAKE_PROGRAM}" STREQUAL "")
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${CONSUMER_MAKE_PROGRAM}")
endif()
if(NOT "${CONSUMER_CXX_COMPILER}" STREQUAL "")
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CONSUMER_CXX_COMPILER}")
endif()
if(NOT "${GLINT_CONFIG}" STREQUAL "")
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${GLINT_CONFIG}")
endif()
run_step(configure ${CMAKE_COMMAND} ${configure_args})

# The package must have come from the scratch prefix, not from some other install.
file(STRINGS "${build}/CMakeCache.txt" glint_dir_line REGEX "^glint_DIR:")
string(REGEX REPLACE "^glint_DIR:[A-Z]+=" "" glint_dir "${glint_dir_line}")
file(REAL_PATH "${prefix}" prefix_real)
file(REAL_PATH "${glint_dir}" glint_dir_real)
string(FIND "${glint_dir_real}/" "${prefix_real}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "install.${consumer}: find_package(glint) used '${glint_dir}', "
                      "not the package installed under ${prefix}")
endif()

run_step(build ${CMAKE_COMMAND} --build "${build}" ${config_args})

# ---- 3. run it ----------------------------------------------------------------------
set(app "${build}/bin/app")
if(NOT EXISTS "${app}" AND EXISTS "${app}.exe")
  set(app "${app}.exe")
endif()
if(NOT EXISTS "${app}")
  message(FATAL_ERROR "install.${consumer}: the consumer built no ${app}")
endif()
run_step(run "${app}")
message(STATUS "consumer output:\n${step_output}")
message(STATUS "install.${consumer}: OK")
