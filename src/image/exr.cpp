// src/image/exr.cpp — EXR writing with OpenEXR: float or half channels, ZIP, string
// metadata as header attributes; atomic (temporary file, then rename).
#include <glint/image/exr.h>

#include <glint/core/error.h>
#include <glint/ndf/slope.h>

#include "core/text.h"
#include "io/atomic_write.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <Imath/half.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace glint {
namespace {

// OpenEXR compresses blocks on its global pool, which is empty by default.
void ensure_exr_threads() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (Imf::globalThreadCount() == 0)
      Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
  });
}

const char* const* exr_channel_names(int channels) {
  static const char* const kNames[4][4] = {
      {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  return kNames[channels - 1];
}

Imf::Header exr_header(int width, int height, int channels, bool half,
                       const std::map<std::string, std::string>& metadata) {
  Imf::Header header(width, height);
  header.compression() = Imf::ZIP_COMPRESSION;
  const char* const* names = exr_channel_names(channels);
  for (int c = 0; c < channels; ++c)
    header.channels().insert(names[c], Imf::Channel(half ? Imf::HALF : Imf::FLOAT));
  for (const auto& [key, value] : metadata) {
    try {
      header.insert(key, Imf::StringAttribute(value));
    } catch (const std::exception& e) {
      throw WriteFailure("metadata '" + key + "': " + e.what());
    }
  }
  return header;
}

// Interleaved pixels whose row y0 starts at `data`. OpenEXR addresses a slice from the
// position of pixel (0, 0), so the base is moved back by y0 rows (never dereferenced).
Imf::FrameBuffer exr_frame_buffer(const char* const* names, int channels, const void* data,
                                  int width, int y0, Imf::PixelType type, size_t elem) {
  const size_t xs = size_t(channels) * elem, ys = xs * size_t(width);
  const auto base = reinterpret_cast<uintptr_t>(data) - uintptr_t(y0) * ys;
  Imf::FrameBuffer fb;
  for (int c = 0; c < channels; ++c)
    fb.insert(names[c], Imf::Slice(type, reinterpret_cast<char*>(base + size_t(c) * elem), xs, ys));
  return fb;
}

}  // namespace

void write_exr_rows(const std::string& path, int width, int height, int channels,
                    const std::function<void(int y0, int y1, float* rows)>& fill,
                    const std::map<std::string, std::string>& metadata, int strip_rows) {
  if (width <= 0 || height <= 0)
    throw Error("cannot write " + quoted(path) + ": empty image (" + std::to_string(width) +
                "x" + std::to_string(height) + ")");
  if (channels < 1 || channels > 4)
    throw Error("cannot write " + quoted(path) + ": " + std::to_string(channels) +
                " channels (1 to 4 supported)");
  const char* const* names = exr_channel_names(channels);
  ensure_exr_threads();
  write_atomically(path, [&](const std::string& tmp) {
    Imf::OutputFile file(tmp.c_str(), exr_header(width, height, channels, false, metadata));
    // Strips of whole ZIP blocks (16 scanlines), ~32 MB: enough blocks per writePixels
    // call for OpenEXR to compress them in parallel.
    const size_t row_floats = size_t(width) * size_t(channels);
    const int strip = strip_rows > 0
                          ? strip_rows
                          : std::max(16, int(((size_t(32) << 20) / (row_floats * 4)) / 16 * 16));
    std::vector<float> rows(row_floats * size_t(std::min(strip, height)));
    for (int y0 = 0; y0 < height; y0 += strip) {
      const int y1 = std::min(height, y0 + strip);
      fill(y0, y1, rows.data());
      file.setFrameBuffer(exr_frame_buffer(names, channels, rows.data(), width, y0, Imf::FLOAT,
                                           sizeof(float)));
      file.writePixels(y1 - y0);
    }
  });
}

void write_exr(const std::string& path, const Image& image,
               const std::map<std::string, std::string>& metadata, bool half) {
  check_writable(path, image, 4);
  const char* const* names = exr_channel_names(image.channels);
  ensure_exr_threads();

  write_atomically(path, [&](const std::string& tmp) {
    const Imf::Header header = exr_header(image.width, image.height, image.channels, half, metadata);
    std::vector<Imath::half> halves;
    const char* base = reinterpret_cast<const char*>(image.pixels.data());
    size_t elem = sizeof(float);
    if (half) {
      halves.resize(image.pixels.size());
      tbb::parallel_for(tbb::blocked_range<size_t>(0, halves.size()), [&](const auto& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) halves[i] = Imath::half(image.pixels[i]);
      });
      base = reinterpret_cast<const char*>(halves.data());
      elem = sizeof(Imath::half);
    }
    Imf::OutputFile file(tmp.c_str(), header);  // closed (offsets written) at scope end
    file.setFrameBuffer(exr_frame_buffer(names, image.channels, base, image.width, 0,
                                         half ? Imf::HALF : Imf::FLOAT, elem));
    file.writePixels(image.height);
  });
}

void write_normal_map_exr(const std::string& path, const NormalMap& map) {
  // Streamed in strips: a full float RGB copy of a 16k map would need 3 GB.
  const int w = map.width();
  write_exr_rows(
      path, map.width(), map.height(), 3,
      [&](int y0, int y1, float* rows) {
        tbb::parallel_for(tbb::blocked_range<int>(y0, y1), [&](const tbb::blocked_range<int>& r) {
          for (int y = r.begin(); y < r.end(); ++y)
            for (int x = 0; x < w; ++x) {
              const glm::vec3 n = slope_to_normal(map.slope_at(x, y));
              float* p = rows + (size_t(y - y0) * size_t(w) + size_t(x)) * 3;
              p[0] = n.x;
              p[1] = n.y;
              p[2] = n.z;
            }
        });
      },
      {{"glint:content", "tangent-space unit normals, RGB = n"}});
}

}  // namespace glint
