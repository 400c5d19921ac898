// src/io/image.cpp — image reading (OpenImageIO, any format) and PNG writing (OpenImageIO).
// Writers go through a temporary file in the target directory and rename it over the
// target, so readers never see a partial file.
#include <glint/core/error.h>
#include <glint/core/memory_limit.h>
#include <glint/core/srgb.h>
#include "core/text.h"
#include "io/atomic_write.h"
#include "io/exr_header.h"
#include "io/png_chunks.h"
#include "io/stderr_capture.h"
#include <glint/io/image.h>

#include <OpenImageIO/imageio.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace glint {
namespace {

namespace fs = std::filesystem;

// OpenImageIO's error text on one line: its lines, trimmed, repeats dropped, joined by "; ".
std::string one_line(const std::string& text, const char* fallback) {
  std::string out, line;
  std::vector<std::string> seen;
  for (size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && text[i] != '\n' && text[i] != '\r') {
      line += text[i];
      continue;
    }
    const size_t a = line.find_first_not_of(" \t"), b = line.find_last_not_of(" \t");
    if (a != std::string::npos) {
      std::string t = line.substr(a, b - a + 1);
      if (std::find(seen.begin(), seen.end(), t) == seen.end()) {
        out += (out.empty() ? "" : "; ") + t;
        seen.push_back(std::move(t));
      }
    }
    line.clear();
  }
  return out.empty() ? std::string(fallback) : out;
}

}  // namespace

void check_writable(const std::string& path, const Image& image, int max_channels) {
  if (image.width <= 0 || image.height <= 0)
    throw Error("cannot write " + quoted(path) + ": empty image (" +
                std::to_string(image.width) + "x" + std::to_string(image.height) + ")");
  if (image.channels < 1 || image.channels > max_channels)
    throw Error("cannot write " + quoted(path) + ": " + std::to_string(image.channels) +
                " channels (1 to " + std::to_string(max_channels) + " supported)");
  size_t expected = size_t(image.width) * size_t(image.height) * size_t(image.channels);
  if (image.pixels.size() != expected)
    throw Error("cannot write " + quoted(path) + ": pixel buffer holds " +
                std::to_string(image.pixels.size()) + " values, expected " +
                std::to_string(expected));
}

namespace {


// Linear -> 8-bit sRGB code by binary search over the 255 code boundaries (exact rounding
// of the sRGB curve without a pow per value).
class SrgbEncoder {
 public:
  SrgbEncoder() {
    for (int k = 0; k < 255; ++k) m_bounds[k] = static_cast<float>(srgb_to_linear((k + 0.5) / 255.0));
  }
  uint8_t encode(float v) const {
    if (!(v > 0.0f)) return 0;  // also NaN
    int lo = 0, hi = 255;       // answer in [lo, hi]
    while (lo < hi) {
      int mid = (lo + hi) / 2;
      if (v >= m_bounds[mid]) lo = mid + 1;
      else hi = mid;
    }
    return uint8_t(lo);
  }

 private:
  std::array<float, 255> m_bounds{};
};

uint8_t to_byte(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 1.0f) return 255;
  return uint8_t(v * 255.0f + 0.5f);
}

void write_png_bytes(const std::string& path, int width, int height, int channels,
                     const std::vector<uint8_t>& bytes) {
  write_atomically(path, [&](const std::string& tmp) {
    // Created by format name: the temporary file's extension says nothing.
    auto out = OIIO::ImageOutput::create("png");
    if (!out) throw WriteFailure("no PNG writer: " + OIIO::geterror());
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);  // write the bytes as given, no un-premultiply
    if (!out->open(tmp, spec)) throw WriteFailure(out->geterror());
    if (!out->write_image(OIIO::TypeDesc::UINT8, bytes.data()))
      throw WriteFailure(out->geterror());
    if (!out->close()) throw WriteFailure(out->geterror());
  });
}

// Rows in parallel: out[(y*w + x)*out_ch + c] = f(in value of channel c).
template <class F>
std::vector<uint8_t> convert_to_bytes(const Image& image, int out_channels, F f) {
  std::vector<uint8_t> bytes(size_t(image.width) * image.height * out_channels);
  tbb::parallel_for(tbb::blocked_range<int>(0, image.height), [&](const auto& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < image.width; ++x)
        for (int c = 0; c < out_channels; ++c)
          bytes[(size_t(y) * image.width + x) * out_channels + c] = f(image.at(x, y, c));
  });
  return bytes;
}

}  // namespace

Image read_image(const std::string& path, ImageFileInfo* info, double extra_bytes_per_pixel) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw Error("cannot open " + quoted(path) + ": no such file");
  if (fs::is_directory(path, ec)) throw Error("cannot open " + quoted(path) + ": is a directory");

  // A header can claim any size: refuse what the memory limit cannot hold before
  // allocating. The peak is the float pixels, OpenImageIO's buffer of the file's own
  // samples (its PNG and JPEG readers decode the whole image first), and the caller's use.
  const auto ensure_fits = [&](double width, double height, double channels, double file_bytes_per_pixel) {
    const double bytes = width * height * (channels * sizeof(float) + file_bytes_per_pixel + extra_bytes_per_pixel);
    ensure_memory_fits(bytes, "cannot read " + quoted(path) + ": a " + std::to_string(int64_t(width)) + "x" +
                                  std::to_string(int64_t(height)) + "x" + std::to_string(int64_t(channels)) +
                                  " image");
  };
  // OpenEXR allocates what its header claims while OpenImageIO opens the file: the header
  // is checked against the file, and its data window (which bounds the chunk-offset table
  // too) against the limit, first.
  if (const auto exr = check_exr_header(path))
    ensure_fits(double(exr->width), double(exr->height), exr->channels, exr->bytes_per_pixel);
  check_png_chunks(path);  // libpng, likewise, allocates a chunk's claimed length first

  // Keep alpha as stored: premultiplying would corrupt data images such as normal maps.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  // libpng prints its errors to stderr itself as well: held back while the file is read,
  // dropped when the read fails (the error below says it), passed on otherwise.
  StderrCapture held_back;
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    held_back.release();
    throw Error("cannot open " + quoted(path) + ": " + one_line(OIIO::geterror(), "not a readable image"));
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
    throw Error("cannot read " + quoted(path) + ": unsupported dimensions " +
                std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
                std::to_string(spec.nchannels));

  ensure_fits(spec.width, spec.height, spec.nchannels, double(spec.pixel_bytes(true)));
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(size_t(spec.width) * spec.height * spec.nchannels);
  // Some readers (PNG) report truncated data as an error without failing the call.
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()) || in->has_error()) {
    held_back.release();
    throw Error("cannot read " + quoted(path) + ": " + one_line(in->geterror(), "corrupt image data"));
  }

  if (info) {
    const OIIO::TypeDesc fmt = spec.format;
    info->is_float = fmt.basetype == OIIO::TypeDesc::FLOAT ||
                     fmt.basetype == OIIO::TypeDesc::HALF ||
                     fmt.basetype == OIIO::TypeDesc::DOUBLE;
    info->bits_per_channel = spec.get_int_attribute("oiio:BitsPerSample", int(fmt.size() * 8));
    info->format = in->format_name();
    info->metadata.clear();
    for (const auto& p : spec.extra_attribs)
      if (p.type() == OIIO::TypeDesc::STRING) info->metadata[p.name().string()] = p.get_string();
  }
  return image;
}

void write_png_preview(const std::string& path, const Image& image, float exposure) {
  check_writable(path, image, 4);
  const int out_channels = image.channels == 1 || image.channels == 3 ? image.channels
                                                                      : image.channels - 1;
  const float scale = std::exp2(exposure);
  static const SrgbEncoder encoder;
  auto bytes = convert_to_bytes(image, out_channels,
                                [&](float v) { return encoder.encode(v * scale); });
  write_png_bytes(path, image.width, image.height, out_channels, bytes);
}

void write_png_raw(const std::string& path, const Image& image) {
  check_writable(path, image, 4);
  auto bytes = convert_to_bytes(image, image.channels, to_byte);
  write_png_bytes(path, image.width, image.height, image.channels, bytes);
}

}  // namespace glint
