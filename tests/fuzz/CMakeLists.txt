# tests/fuzz — the fuzz entry points (entry_points.h), built in every test build for the
# replay of kept inputs (test_fuzz_regressions.cpp, part of glint_tests), and with
# GLINT_FUZZ=ON one libFuzzer executable per entry point, fuzz_<name>, each registered as a
# 30-second smoke run (CTest label `fuzz`) over seeds collected from the repository
# (collect_seeds.sh) and the small ones in seeds/, with its dictionary from dict/.
set(GLINT_FUZZ_ENTRIES scene_parser mesh normal_map envmap generator_spec exr_metadata ndf_query)

add_library(glint_fuzz_entries STATIC
  fuzz_support.cpp image_input.cpp entry_points.cpp
  scene_parser.cpp mesh.cpp normal_map.cpp envmap.cpp generator_spec.cpp exr_metadata.cpp ndf_query.cpp)
target_include_directories(glint_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(glint_fuzz_entries PUBLIC glint_render PRIVATE OpenImageIO::OpenImageIO glint_options)

if(NOT GLINT_FUZZ)
  return()
endif()

# Seeds: <build>/tests/fuzz/seeds/<entry>/, collected again when the script or a committed
# seed changes (after adding scenes: `cmake --build <dir> --target fuzz_seeds`, or touch
# the script).
set(GLINT_FUZZ_SEED_DIR ${CMAKE_CURRENT_BINARY_DIR}/seeds)
file(GLOB_RECURSE GLINT_FUZZ_COMMITTED_SEEDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/*)
add_custom_command(OUTPUT ${GLINT_FUZZ_SEED_DIR}/.stamp
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/collect_seeds.sh ${PROJECT_SOURCE_DIR} ${GLINT_FUZZ_SEED_DIR}
  COMMAND ${CMAKE_COMMAND} -E touch ${GLINT_FUZZ_SEED_DIR}/.stamp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/collect_seeds.sh ${GLINT_FUZZ_COMMITTED_SEEDS}
  COMMENT "collecting fuzz seeds into ${GLINT_FUZZ_SEED_DIR}")
add_custom_target(fuzz_seeds ALL DEPENDS ${GLINT_FUZZ_SEED_DIR}/.stamp)

foreach(entry IN LISTS GLINT_FUZZ_ENTRIES)
  add_executable(fuzz_${entry} libfuzzer_main.cpp)
  target_compile_definitions(fuzz_${entry} PRIVATE GLINT_FUZZ_ENTRY=${entry})
  if(entry MATCHES "^(normal_map|envmap)$")
    target_compile_definitions(fuzz_${entry} PRIVATE GLINT_FUZZ_FULL_UNWIND)
  endif()
  target_link_libraries(fuzz_${entry} PRIVATE glint_fuzz_entries glint_options)
  target_link_options(fuzz_${entry} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_${entry} fuzz_seeds)

  # The smoke run: new inputs go to corpus/<entry>/ (first directory), crashes to artifacts/.
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${entry})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${entry})
  file(MAKE_DIRECTORY ${corpus} ${artifacts})
  set(dict "")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dict/${entry}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/${entry}.dict)
  endif()
  add_test(NAME fuzz.${entry}
    COMMAND fuzz_${entry} -max_total_time=30 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
            ${dict} -artifact_prefix=${artifacts}/ ${corpus} ${GLINT_FUZZ_SEED_DIR}/${entry})
  set_tests_properties(fuzz.${entry} PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()
