# tests/install — install.consumer_ndf and install.consumer_render: install the built project
# into a scratch prefix, then configure, build and run a separate consumer project against
# it: one with find_package(glint COMPONENTS ndf) linking glint::ndf alone, one with
# COMPONENTS render. Need the main targets built (run after the build).
foreach(consumer ndf render)
  add_test(NAME install.consumer_${consumer}
    COMMAND ${CMAKE_COMMAND}
      -DGLINT_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DGLINT_CONFIG=$<CONFIG>
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer_${consumer}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_${consumer}
      -DCONSUMER_GENERATOR=${CMAKE_GENERATOR}
      -DCONSUMER_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
      -DCONSUMER_CXX_COMPILER=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
  set_tests_properties(install.consumer_${consumer} PROPERTIES TIMEOUT 600 LABELS install)
endforeach()
# install.python: the installed Python package imports from its prefix (run_python.cmake).
if(GLINT_HAVE_PYTHON)
  add_test(NAME install.python
    COMMAND ${CMAKE_COMMAND}
      -DGLINT_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DGLINT_CONFIG=$<CONFIG>
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/python
      -DPYTHON=${Python3_EXECUTABLE}
      -DPYTHON_INSTALL_DIR=${GLINT_PYTHON_INSTALL_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  set_tests_properties(install.python PROPERTIES TIMEOUT 600 LABELS "install;python")
endif()
