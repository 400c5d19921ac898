// glint/image/exr.h — writing EXR files with metadata (OpenEXR). Writers never leave a
// half-written file: they write to a temporary name in the same directory and rename it
// over the target.
#pragma once

#include <glint/io/image.h>
#include <glint/ndf/normal_map.h>

#include <functional>
#include <map>
#include <string>

namespace glint {

// Float EXR (half = false: 32-bit float channels; channel names R,G,B[,A] or Y; two
// channels are Y,A), ZIP compressed, with string metadata written as EXR header
// attributes. Atomic (temp + rename); creates missing parent directories. Throws
// glint::Error naming the path and the reason.
void write_exr(const std::string& path, const Image& image,
               const std::map<std::string, std::string>& metadata = {}, bool half = false);

// The same file as write_exr of a float image, without holding the whole image: rows are
// produced in strips by fill(y0, y1, rows), which writes rows [y0, y1) interleaved
// (width × channels floats per row) into `rows`. For maps too large to copy. strip_rows:
// rows per strip, 0 = about 32 MB worth (rounded to the 16-line ZIP blocks).
void write_exr_rows(const std::string& path, int width, int height, int channels,
                    const std::function<void(int y0, int y1, float* rows)>& fill,
                    const std::map<std::string, std::string>& metadata = {},
                    int strip_rows = 0);

// A normal map as an EXR of unit tangent-space normals (RGB = n), streamed in strips.
void write_normal_map_exr(const std::string& path, const NormalMap& map);

}  // namespace glint
