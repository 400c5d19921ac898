# cmake/sanitizers.cmake — sanitizer and fuzzing builds (docs/testing.md).
#
#   -DGLINT_SANITIZE=address,undefined   ASan + UBSan (or `thread` for TSan), empty = none
#   -DGLINT_FUZZ=ON                      libFuzzer targets in tests/fuzz/ (clang only); the
#                                        code is built with coverage feedback
#                                        (-fsanitize=fuzzer-no-link) and, unless
#                                        GLINT_SANITIZE says otherwise, ASan + UBSan
# Every target of the project (libraries, CLI, tests, fuzz targets) gets the flags; the
# installed libraries carry the link flag, so a consumer links their sanitizer runtime.
set(GLINT_SANITIZE "" CACHE STRING
    "Sanitizers for every target, as -fsanitize= takes them (address,undefined or thread); empty = none")
option(GLINT_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

set(GLINT_SANITIZE_FLAGS "")
if(GLINT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GLINT_FUZZ=ON needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ (Debian: clang-14, libclang-rt-14-dev)")
  endif()
  if(NOT GLINT_SANITIZE)
    set(GLINT_SANITIZE address,undefined)
  endif()
endif()

if(GLINT_SANITIZE)
  set(GLINT_SANITIZE_FLAGS -fsanitize=${GLINT_SANITIZE} -fno-omit-frame-pointer)
  # A UBSan report ends the process (non-zero status), so a test or fuzz run cannot pass
  # over one.
  if(GLINT_SANITIZE MATCHES "undefined")
    list(APPEND GLINT_SANITIZE_FLAGS -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${GLINT_SANITIZE_FLAGS})
  add_link_options(-fsanitize=${GLINT_SANITIZE})
  message(STATUS "glint: sanitizers: ${GLINT_SANITIZE}")
endif()
if(GLINT_FUZZ)
  # Coverage counters and comparison hooks for libFuzzer in all code; only the fuzz targets
  # link libFuzzer itself (-fsanitize=fuzzer), the other executables keep their main().
  add_compile_options(-fsanitize=fuzzer-no-link)
  message(STATUS "glint: fuzz targets on (tests/fuzz)")
endif()
