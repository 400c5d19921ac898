# tests/install/run_python.cmake — install.python: `cmake --install` into a scratch prefix,
# then `import glint` from it with PYTHONPATH=<prefix>/GLINT_PYTHON_INSTALL_DIR (as
# docs/python.md says), outside the source and build trees, and one query.
cmake_minimum_required(VERSION 3.25)

foreach(var GLINT_BINARY_DIR WORK_DIR PYTHON PYTHON_INSTALL_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_python.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${prefix}")
set(config_args "")
if(NOT "${GLINT_CONFIG}" STREQUAL "")
  set(config_args --config "${GLINT_CONFIG}")
endif()

execute_process(COMMAND ${CMAKE_COMMAND} --install "${GLINT_BINARY_DIR}" --prefix "${prefix}" ${config_args}
                RESULT_VARIABLE rv OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rv EQUAL 0)
  message(FATAL_ERROR "install.python: cmake --install failed (${rv}):\n${out}")
endif()

set(site "${prefix}/${PYTHON_INSTALL_DIR}")
set(script [=[
import pathlib, sys
import glint
assert pathlib.Path(glint.__file__).resolve().is_relative_to(pathlib.Path(sys.argv[1]).resolve()), glint.__file__
tree = glint.SlopeTree(glint.NormalMap(16, 16))
r = glint.query(tree, [(0.0, 0.0), (0.01, 0.0)], sigma=2, alpha=0.01)
expected = 1 / (3.141592653589793 * 0.01 ** 2)  # a flat map: P(h) exactly
assert abs(r["value"][0] - expected) < 1e-9 * expected, r
print("import glint from", glint.__file__, "ok")
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${site}" ${PYTHON} -c "${script}" "${prefix}"
                WORKING_DIRECTORY "${WORK_DIR}"
                RESULT_VARIABLE rv OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rv EQUAL 0)
  message(FATAL_ERROR "install.python: import from ${site} failed (${rv}):\n${out}")
endif()
message(STATUS "${out}")
