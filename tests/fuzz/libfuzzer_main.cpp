// tests/fuzz/libfuzzer_main.cpp — libFuzzer's hook for one entry point, chosen at compile
// time by GLINT_FUZZ_ENTRY (tests/fuzz/CMakeLists.txt builds one executable per entry).
#include "entry_points.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return glint::fuzz::GLINT_FUZZ_ENTRY(data, size);
}

#ifdef GLINT_FUZZ_FULL_UNWIND
// Allocation stacks unwound without frame pointers, through OpenImageIO and libstdc++ (built
// without them), so that a leak inside OpenImageIO shows the frame lsan.supp names
// (tools/sanitizers/). Slower per allocation: only for the targets that read images.
// ASAN_OPTIONS, when set, takes precedence.
extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0"; }
#endif
