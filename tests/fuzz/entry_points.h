// tests/fuzz/entry_points.h — the fuzz targets' entry points: each takes the fuzzer's bytes,
// drives one input path of the libraries and returns 0. Bad input must end in a
// glint::Error (caught here) or success; any other exception, a crash, a sanitizer report or
// a failed GLINT_FUZZ_CHECK is a bug. The libFuzzer executables (tests/fuzz/CMakeLists.txt)
// and the replay of kept inputs (test_fuzz_regressions.cpp) call the same functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint::fuzz {

int scene_parser(const uint8_t* data, size_t size);    // Mitsuba XML: includes, refs, defaults, -D
int mesh(const uint8_t* data, size_t size);            // OBJ and PLY through load_mesh
int normal_map(const uint8_t* data, size_t size);      // image file → NormalMap::load
int envmap(const uint8_t* data, size_t size);          // image file → the envmap light
int generator_spec(const uint8_t* data, size_t size);  // "kind:size:key=value" specs
int exr_metadata(const uint8_t* data, size_t size);    // glint:* attributes → compare, merge
int ndf_query(const uint8_t* data, size_t size);       // one NDF query on a small map

struct EntryPoint {
  const char* name;  // the target's name: fuzz_<name>, tests/data/fuzz-regressions/<name>/
  int (*run)(const uint8_t*, size_t);
};
const std::vector<EntryPoint>& entry_points();

}  // namespace glint::fuzz
