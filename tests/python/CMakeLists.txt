# tests/python — python.pytest: the Python module's pytest suite, checked against the C++
# API (glint_py_reference, reference.cpp) and the CLI. Skipped (exit 77) when the module is
# not built; fails when it is built but cannot be imported or pytest is missing.
add_executable(glint_py_reference reference.cpp)
target_link_libraries(glint_py_reference PRIVATE glint_ndf glint_options)
if(GLINT_HAVE_PYTHON)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600 LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GLINT_PY_REFERENCE=$<TARGET_FILE:glint_py_reference>;GLINT_CLI=$<TARGET_FILE:glint_cli>;GLINT_PYTHON_DIR=${PROJECT_BINARY_DIR}/python/glint")
else()
  add_test(NAME python.pytest COMMAND bash -c "echo 'the glint Python module is not built: skipped'; exit 77")
  set_tests_properties(python.pytest PROPERTIES SKIP_RETURN_CODE 77 LABELS python)
endif()
add_dependencies(glint_tests glint_py_reference)
