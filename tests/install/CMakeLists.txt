# tests/install — install.consumer_project: installs the built project into a scratch
# prefix, then configures, builds and runs a separate consumer project against it with
# find_package(glint 0.1 REQUIRED). Needs the main targets built (runs after the build).
add_test(NAME install.consumer_project
  COMMAND ${CMAKE_COMMAND}
    -DGLINT_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DGLINT_CONFIG=$<CONFIG>
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_project
    -DCONSUMER_GENERATOR=${CMAKE_GENERATOR}
    -DCONSUMER_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DCONSUMER_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.consumer_project PROPERTIES TIMEOUT 600 LABELS install)
