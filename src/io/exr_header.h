// src/io/exr_header.h — a walk over an OpenEXR file's header before OpenImageIO opens it.
// OpenEXR 3.1 allocates what an attribute's size field claims, and the chunk-offset table
// of the claimed data window, before it compares either with the file: a 1.4 KB file can
// ask for gigabytes. The walk reads only the name, type and size of each attribute and
// refuses a claim the file cannot hold.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace glint {

// The largest part of the file, as its header describes it.
struct ExrHeaderSize {
  int64_t width = 0, height = 0;  // the data window
  int channels = 0;
  int bytes_per_pixel = 0;  // of the file's samples: 2 (half) or 4 (float, uint) per channel
};

// nullopt when the file does not start with OpenEXR's magic number. Throws glint::Error
// "cannot read '<path>': corrupt EXR header: ..." when an attribute claims more bytes
// than the file has after it, or the header ends before the file says it does.
std::optional<ExrHeaderSize> check_exr_header(const std::string& path);

}  // namespace glint
