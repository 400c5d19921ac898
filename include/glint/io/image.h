// glint/io/image.h — reading and writing images. The only module that includes
// OpenImageIO and OpenEXR. Writers never leave a half-written file: they write to a
// temporary name in the same directory and rename it over the target.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace glint {

// A float image, interleaved channels, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> pixels;  // width * height * channels

  float& at(int x, int y, int c) { return pixels[(size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const { return pixels[(size_t(y) * width + x) * channels + c]; }
};

// Facts about a file as read, for messages and the normal-map loader.
struct ImageFileInfo {
  int bits_per_channel = 0;  // 8, 16, 32 (float) ...
  bool is_float = false;     // stored as floating point (EXR, float TIFF)
  std::string format;        // "png", "openexr", "tiff", "jpeg" ...
  std::map<std::string, std::string> metadata;  // string-typed attributes (EXR header ...)
};

// Reads any format OpenImageIO reads into float (8/16-bit integers map to [0,1]), first
// subimage, all channels; alpha is left unassociated (as stored). Throws glint::Error
// naming the file when it is missing, unreadable or corrupt.
Image read_image(const std::string& path, ImageFileInfo* info = nullptr);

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

// 8-bit PNG preview: linear values times 2^exposure, sRGB-encoded, clamped. 1 channel is
// written as grey; 2 and 4 channels drop the last (alpha) so a preview never shows
// through; NaN becomes 0. Atomic.
void write_png_preview(const std::string& path, const Image& image, float exposure = 0.0f);

// 8-bit PNG of already display-ready values in [0,1] (no transfer curve), every channel
// (1-4) kept as given, clamped, rounded. Atomic.
void write_png_raw(const std::string& path, const Image& image);

}  // namespace glint
