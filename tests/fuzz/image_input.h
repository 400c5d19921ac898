// tests/fuzz/image_input.h — the fuzzer's bytes as an image file for OpenImageIO, for the
// normal-map and environment-map targets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace glint::fuzz {

// Writes the bytes to <scratch>/<stem><ext> with the extension of their magic number
// (image_extension) and returns the path; nullopt when the bytes start like none of the
// formats. What a header may claim is bounded by glint's own checks: the targets load the
// file under a ScopedMemoryLimit (fuzz_support.h).
std::optional<std::string> image_input(const char* stem, const uint8_t* data, size_t size);

}  // namespace glint::fuzz
