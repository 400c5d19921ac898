// Normal maps: decoding, validation and conversion to slopes (docs/method.md §1, §5).
#include <glint/core/error.h>
#include <glint/core/memory_limit.h>
#include <glint/io/image.h>
#include <glint/ndf/normal_map.h>
#include <glint/ndf/slope.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cstdio>
#include <limits>

namespace glint {
namespace {

enum class Defect { None, NonFinite, ZeroLength, BelowHorizon };

// Bad texels found in a range of rows; merging keeps the row-major first one, so the
// result is the same for any partition (counts are integers, min is order-free).
struct DefectScan {
  size_t count[3] = {0, 0, 0};  // NonFinite, ZeroLength, BelowHorizon
  size_t first = std::numeric_limits<size_t>::max();
  Defect first_defect = Defect::None;
  glm::dvec3 first_value{0.0};

  void add(size_t i, Defect d, glm::dvec3 n) {
    ++count[int(d) - 1];
    if (i < first) {
      first = i;
      first_defect = d;
      first_value = n;
    }
  }
  size_t total() const { return count[0] + count[1] + count[2]; }
  static DefectScan merge(DefectScan a, const DefectScan& b) {
    for (int k = 0; k < 3; ++k) a.count[k] += b.count[k];
    if (b.first < a.first) {
      a.first = b.first;
      a.first_defect = b.first_defect;
      a.first_value = b.first_value;
    }
    return a;
  }
};

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string describe(Defect d, glm::dvec3 n, double min_z) {
  std::string v = "(" + fmt(n.x) + ", " + fmt(n.y) + ", " + fmt(n.z) + ")";
  switch (d) {
    case Defect::NonFinite: return "non-finite normal " + v;
    case Defect::ZeroLength: return "zero-length normal " + v;
    case Defect::BelowHorizon:
      return "normal at or below the horizon, " + v + " after normalization (n.z <= " +
             fmt(min_z) + ")";
    case Defect::None: break;
  }
  return "ok";
}

// Decodes every texel with `fetch(x, y)` (a normal, not yet normalized), validates it and
// writes its slope. `zero_length` is the threshold on |n| below which n is no direction.
template <class Fetch>
NormalMap convert(int width, int height, const std::string& name, Fetch fetch,
                  double zero_length, const NormalMapLoadOptions& options,
                  NormalMapLoadReport* report) {
  if (!(options.min_z >= 0.0 && options.min_z < 1.0))
    throw Error("'" + name + "': min_z must be in [0, 1), got " + fmt(options.min_z));
  NormalMap map(width, height);
  float* sx = map.slopes_x();
  float* sy = map.slopes_y();
  const double flip = options.green_down ? -1.0 : 1.0;

  DefectScan scan = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, height, 16), DefectScan{},
      [&](const tbb::blocked_range<int>& rows, DefectScan acc) {
        for (int y = rows.begin(); y < rows.end(); ++y) {
          for (int x = 0; x < width; ++x) {
            const size_t i = size_t(y) * size_t(width) + size_t(x);
            glm::dvec3 n = fetch(x, y);
            n.y *= flip;
            Defect d = Defect::None;
            double len = glm::length(n);
            if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
              d = Defect::NonFinite;
            else if (!(len >= zero_length))
              d = Defect::ZeroLength;
            else if (n.z / len <= options.min_z)
              d = Defect::BelowHorizon;
            if (d != Defect::None) {
              acc.add(i, d, d == Defect::BelowHorizon ? n / len : n);
              sx[i] = 0.0f;  // the up normal (0,0,1); only kept when repairing
              sy[i] = 0.0f;
              continue;
            }
            sx[i] = float(-n.x / n.z);
            sy[i] = float(-n.y / n.z);
          }
        }
        return acc;
      },
      DefectScan::merge);

  if (scan.total() > 0 && !options.repair) {
    const int fx = int(scan.first % size_t(width)), fy = int(scan.first / size_t(width));
    throw Error("'" + name + "': bad texel (" + std::to_string(fx) + ", " +
                std::to_string(fy) + "): " +
                describe(scan.first_defect, scan.first_value, options.min_z) + "; " +
                std::to_string(scan.total()) + " bad texel(s) in total (" +
                std::to_string(scan.count[0]) + " non-finite, " +
                std::to_string(scan.count[1]) + " zero-length, " +
                std::to_string(scan.count[2]) +
                " below the horizon); load with repair to replace them by (0,0,1)");
  }
  if (report) report->repaired_texels = scan.total();
  return map;
}

}  // namespace

NormalMap::NormalMap(int width, int height) : m_width(width), m_height(height) {
  if (width <= 0 || height <= 0)
    throw Error("normal map size must be positive, got " + std::to_string(width) + "x" +
                std::to_string(height));
  ensure_memory_fits(double(texel_count()) * 2.0 * sizeof(float),
                     "a " + std::to_string(width) + "x" + std::to_string(height) + " normal map");
  m_sx.assign(texel_count(), 0.0f);
  m_sy.assign(texel_count(), 0.0f);
}

NormalMap NormalMap::from_normals(int width, int height, const std::vector<glm::vec3>& normals,
                                  const std::string& name, const NormalMapLoadOptions& options,
                                  NormalMapLoadReport* report) {
  if (width <= 0 || height <= 0 || normals.size() != size_t(width) * size_t(height))
    throw Error("'" + name + "': " + std::to_string(normals.size()) + " normals for a " +
                std::to_string(width) + "x" + std::to_string(height) + " map");
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
  return from_normals(width, height, &normals[0].x, name, options, report);
}

namespace {
// A map from a float array (from_normals, from_slopes): its size, and the load report of
// 32-bit float samples.
void check_array_size(int width, int height, const std::string& name, NormalMapLoadReport* report) {
  if (width <= 0 || height <= 0)
    throw Error("'" + name + "': normal map size must be positive, got " + std::to_string(width) + "x" +
                std::to_string(height));
  if (report) *report = NormalMapLoadReport{0, 32, true};
}
}  // namespace

NormalMap NormalMap::from_normals(int width, int height, const float* xyz, const std::string& name,
                                  const NormalMapLoadOptions& options, NormalMapLoadReport* report) {
  check_array_size(width, height, name, report);
  return convert(
      width, height, name,
      [&](int x, int y) {
        const float* p = xyz + 3 * (size_t(y) * size_t(width) + size_t(x));
        return glm::dvec3(p[0], p[1], p[2]);
      },
      1e-6, options, report);
}

NormalMap NormalMap::from_slopes(int width, int height, const float* slopes, const std::string& name,
                                 const NormalMapLoadOptions& options, NormalMapLoadReport* report) {
  check_array_size(width, height, name, report);
  // m = (−sx, −sy, 1) has the slope (sx, sy) exactly, and the validation of float normals.
  return convert(
      width, height, name,
      [&](int x, int y) {
        const float* p = slopes + 2 * (size_t(y) * size_t(width) + size_t(x));
        return glm::dvec3(-double(p[0]), -double(p[1]), 1.0);
      },
      1e-6, options, report);
}

NormalMap NormalMap::load(const std::string& path, const NormalMapLoadOptions& options,
                          NormalMapLoadReport* report) {
  ImageFileInfo info;
  Image image = read_image(path, &info, 2.0 * sizeof(float));  // and the slopes made from it
  if (image.channels < 3)
    throw Error("'" + path + "': a normal map needs 3 channels (RGB), found " +
                std::to_string(image.channels));
  if (report) *report = NormalMapLoadReport{0, info.bits_per_channel, info.is_float};

  const int ch = image.channels;
  const float* px = image.pixels.data();
  auto base = [&](int x, int y) { return px + (size_t(y) * size_t(image.width) + x) * ch; };
  if (info.is_float)
    return convert(
        image.width, image.height, path,
        [&](int x, int y) {
          const float* p = base(x, y);
          return glm::dvec3(p[0], p[1], p[2]);
        },
        1e-6, options, report);

  // n = 2c - 1; below 4 quantization steps a decoded vector has no direction (header).
  const int bits = info.bits_per_channel > 0 ? std::min(info.bits_per_channel, 32) : 8;
  const double step = 2.0 / (std::exp2(double(bits)) - 1.0);
  const double zero_length = std::clamp(4.0 * step, 1e-6, 0.5);
  return convert(
      image.width, image.height, path,
      [&](int x, int y) {
        const float* p = base(x, y);
        return glm::dvec3(2.0 * p[0] - 1.0, 2.0 * p[1] - 1.0, 2.0 * p[2] - 1.0);
      },
      zero_length, options, report);
}

glm::vec3 NormalMap::normal(int x, int y) const { return slope_to_normal(slope(x, y)); }

}  // namespace glint
