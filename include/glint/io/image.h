// glint/io/image.h — reading images (OpenImageIO: PNG, TIFF, JPEG, EXR …) and writing PNG
// previews; EXR writing is glint/image/exr.h. Writers never leave a half-written file: they
// write to a temporary name in the same directory and rename it over the target.
#pragma once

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
// naming the file when it is missing, unreadable or corrupt, and, before allocating, when
// the decoded pixels plus `extra_bytes_per_pixel` (what the caller builds from them: a
// normal map's slopes and tree) would exceed the memory limit (glint/core/memory_limit.h).
Image read_image(const std::string& path, ImageFileInfo* info = nullptr, double extra_bytes_per_pixel = 0.0);

// Throws glint::Error "cannot write '<path>': ..." for an image no writer takes: empty,
// channels outside 1..max_channels, or a pixel buffer of the wrong size.
void check_writable(const std::string& path, const Image& image, int max_channels);

// 8-bit PNG preview: linear values times 2^exposure, sRGB-encoded, clamped. 1 channel is
// written as grey; 2 and 4 channels drop the last (alpha) so a preview never shows
// through; NaN becomes 0. Atomic.
void write_png_preview(const std::string& path, const Image& image, float exposure = 0.0f);

// 8-bit PNG of already display-ready values in [0,1] (no transfer curve), every channel
// (1-4) kept as given, clamped, rounded. Atomic.
void write_png_raw(const std::string& path, const Image& image);

}  // namespace glint
