// Image reading (OpenImageIO, any format) and writing (OpenEXR for EXR with metadata,
// OpenImageIO for PNG). Writers go through a temporary file in the target directory and
// rename it over the target, so readers never see a partial file.
#include <glint/core/error.h>
#include <glint/io/atomic_write.h>
#include <glint/io/image.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <unistd.h>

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

namespace glint {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& path) { return "'" + path + "'"; }

void check_image(const std::string& path, const Image& image, int max_channels) {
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

// A failure inside a writer callback; write_atomically prefixes the path.
struct WriteFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// OpenEXR compresses blocks on its global pool, which is empty by default.
void ensure_exr_threads() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (Imf::globalThreadCount() == 0)
      Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
  });
}

// Linear -> 8-bit sRGB code by binary search over the 255 code boundaries (exact rounding
// of the sRGB curve without a pow per value).
class SrgbEncoder {
 public:
  SrgbEncoder() {
    for (int k = 0; k < 255; ++k) m_bounds[k] = srgb_to_linear((k + 0.5) / 255.0);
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
  static float srgb_to_linear(double e) {
    return float(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
  }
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

Image read_image(const std::string& path, ImageFileInfo* info) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw Error("cannot open " + quoted(path) + ": no such file");
  if (fs::is_directory(path, ec)) throw Error("cannot open " + quoted(path) + ": is a directory");

  // Keep alpha as stored: premultiplying would corrupt data images such as normal maps.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    std::string why = OIIO::geterror();
    throw Error("cannot open " + quoted(path) + ": " +
                (why.empty() ? std::string("not a readable image") : why));
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
    throw Error("cannot read " + quoted(path) + ": unsupported dimensions " +
                std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
                std::to_string(spec.nchannels));

  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
    std::string why = in->geterror();
    throw Error("cannot read " + quoted(path) + ": " +
                (why.empty() ? std::string("corrupt image data") : why));
  }
  // Some readers (PNG) report truncated data as an error without failing the call.
  if (in->has_error()) throw Error("cannot read " + quoted(path) + ": " + in->geterror());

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
  check_image(path, image, 4);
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

void write_png_preview(const std::string& path, const Image& image, float exposure) {
  check_image(path, image, 4);
  const int out_channels = image.channels == 1 || image.channels == 3 ? image.channels
                                                                      : image.channels - 1;
  const float scale = std::exp2(exposure);
  static const SrgbEncoder encoder;
  auto bytes = convert_to_bytes(image, out_channels,
                                [&](float v) { return encoder.encode(v * scale); });
  write_png_bytes(path, image.width, image.height, out_channels, bytes);
}

void write_png_raw(const std::string& path, const Image& image) {
  check_image(path, image, 4);
  auto bytes = convert_to_bytes(image, image.channels, to_byte);
  write_png_bytes(path, image.width, image.height, image.channels, bytes);
}

}  // namespace glint
