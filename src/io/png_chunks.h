// src/io/png_chunks.h — a walk over a PNG file's chunks before OpenImageIO opens it. libpng
// allocates what a chunk's length field claims (up to 2³¹ − 1 bytes) before it finds the
// file ending: a 1.8 KB file with a text chunk claiming 1.7 GB took seconds and gigabytes
// to refuse (fuzz_normal_map). The walk reads only each chunk's length and type.
#pragma once

#include <string>

namespace glint {

// Does nothing for a file that does not start with PNG's signature. Throws glint::Error
// "cannot read '<path>': corrupt PNG: chunk '<type>' claims N bytes, the file has M after
// it" for the first chunk (before IEND) whose data and CRC run past the end of the file.
void check_png_chunks(const std::string& path);

}  // namespace glint
