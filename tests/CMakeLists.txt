include(GoogleTest)
# tests/<module>/ mirrors src/<module>/; tests/support/ holds what the tests share.
file(GLOB_RECURSE GLINT_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/ndf/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/scene_io/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/snee/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/transport/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
# The fuzz entry points (tests/fuzz/; with GLINT_FUZZ=ON also the libFuzzer targets), whose
# kept inputs test_fuzz_regressions.cpp replays.
add_subdirectory(fuzz)
add_executable(glint_tests ${GLINT_TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/test_fuzz_regressions.cpp)
target_include_directories(glint_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(glint_tests PRIVATE glint_render glint_fuzz_entries GTest::gtest_main TBB::tbb ZLIB::ZLIB glint_options)
target_compile_definitions(glint_tests PRIVATE
  GLINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GLINT_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  GLINT_CLI_PATH="$<TARGET_FILE:glint_cli>")
add_dependencies(glint_tests glint_cli)
# A sanitized build runs the statistical tests several times slower (docs/testing.md).
set(GLINT_TEST_TIMEOUT 300)
if(GLINT_SANITIZE)
  set(GLINT_TEST_TIMEOUT 1500)
endif()
gtest_discover_tests(glint_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${GLINT_TEST_TIMEOUT})
# The equal-time grid script end to end on a tiny film (bench/glint_grid.sh --smoke).
add_test(NAME bench.glint_grid_smoke
         COMMAND bash ${PROJECT_SOURCE_DIR}/bench/glint_grid.sh --smoke --glint $<TARGET_FILE:glint_cli>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/tmp/glint-grid-smoke)
set_tests_properties(bench.glint_grid_smoke PROPERTIES TIMEOUT 300 LABELS bench
                     ENVIRONMENT "GLINT_MAP_CACHE=${CMAKE_CURRENT_BINARY_DIR}/tmp/glint-maps")
add_subdirectory(install)
# The Python module's pytest suite (tests/python/CMakeLists.txt).
add_subdirectory(python)
