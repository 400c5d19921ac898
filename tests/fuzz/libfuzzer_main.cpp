// tests/fuzz/libfuzzer_main.cpp — libFuzzer's hook for one entry point, chosen at compile
// time by GLINT_FUZZ_ENTRY (tests/fuzz/CMakeLists.txt builds one executable per entry).
#include "entry_points.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return glint::fuzz::GLINT_FUZZ_ENTRY(data, size);
}
