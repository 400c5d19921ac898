// Procedural normal maps: spec parsing and canonical form, defaults, dispatch to the
// per-kind generators (src/ndf/generators/), and the on-disk cache.
#include <glint/core/error.h>
#include "core/parse_number.h"
#include "io/atomic_write.h"
#include <glint/ndf/generators.h>
#include <glint/ndf/slope.h>

#include "generators/generator_kinds.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <stdexcept>
#include <vector>

namespace glint {
namespace {

// Bump when any generator's output changes: it is part of the cache file name.
constexpr int kGeneratorVersion = 1;
constexpr int kMaxSize = 16384;
constexpr double kMaxStrength = 10.0;
constexpr int kMaxCountPerTexelRow = 64;  // scratches: at most 64 × size segments

struct KindInfo {
  NormalMapKind kind;
  const char* name;
  double strength, feature;        // defaults
  double feature_min, feature_max;
};

constexpr KindInfo kKinds[] = {
    {NormalMapKind::Scratches, "scratches", 0.3, 2.0, 0.5, 64.0},
    {NormalMapKind::Brushed, "brushed", 0.08, 96.0, 2.0, 16384.0},
    {NormalMapKind::Flakes, "flakes", 0.2, 8.0, 1.0, 16384.0},
    {NormalMapKind::Bumps, "bumps", 0.15, 64.0, 2.0, 16384.0},
    {NormalMapKind::Waves, "waves", 0.15, 128.0, 2.0, 16384.0},
    {NormalMapKind::Flat, "flat", 0.0, 0.0, 0.0, 0.0},
};

const KindInfo& info(NormalMapKind kind) {
  for (const KindInfo& k : kKinds)
    if (k.kind == kind) return k;
  throw Error("unknown normal-map kind " + std::to_string(int(kind)));
}

// Shortest decimal that reads back to the same double.
std::string format_double(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

// The fields as given (unresolved), for messages about invalid specs.
std::string format_raw(const GeneratorSpec& s) {
  std::string out;
  bool known = false;
  for (const KindInfo& k : kKinds) known |= k.kind == s.kind;
  out = known ? to_string(s.kind) : "kind" + std::to_string(int(s.kind));
  out += ":" + std::to_string(s.size) + ":seed=" + std::to_string(s.seed);
  if (s.strength != 0) out += ":strength=" + format_double(s.strength);
  if (s.feature != 0) out += ":feature=" + format_double(s.feature);
  if (s.count != 0) out += ":count=" + std::to_string(s.count);
  return out;
}

// Validates and fills in the defaults (strength, feature, count <= 0). Errors start with
// `prefix` (default: "normal-map spec '<all fields>'").
GeneratorSpec resolve(const GeneratorSpec& spec, const std::string& prefix = {}) {
  auto fail = [&](const std::string& why) {
    throw Error((prefix.empty() ? "normal-map spec '" + format_raw(spec) + "'" : prefix) + ": " +
                why);
  };
  bool known = false;
  for (const KindInfo& k : kKinds) known |= k.kind == spec.kind;
  if (!known) fail("unknown kind");
  if (spec.size < 1 || spec.size > kMaxSize)
    fail("size " + std::to_string(spec.size) + " out of range 1.." + std::to_string(kMaxSize));
  GeneratorSpec r = spec;
  const KindInfo& k = info(spec.kind);
  if (spec.kind == NormalMapKind::Flat) {
    r.seed = 0;
    r.strength = r.feature = 0;
    r.count = 0;
    return r;
  }
  if (!std::isfinite(r.strength)) fail("strength is not finite");
  if (!std::isfinite(r.feature)) fail("feature is not finite");
  if (r.strength <= 0) r.strength = k.strength;
  if (r.feature <= 0) r.feature = k.feature;
  if (r.strength > kMaxStrength)
    fail("strength " + format_double(r.strength) + " above the maximum " +
         format_double(kMaxStrength));
  if (r.feature < k.feature_min || r.feature > k.feature_max)
    fail("feature " + format_double(r.feature) + " out of range [" +
         format_double(k.feature_min) + ", " + format_double(k.feature_max) + "] for " + k.name);
  if (spec.kind == NormalMapKind::Scratches) {
    // Mean length ≈ 0.0746 size, so 2·size grooves touch ≈40% of texels at any size.
    if (r.count <= 0) r.count = 2 * spec.size;
    const int max_count = kMaxCountPerTexelRow * spec.size;
    if (r.count > max_count)
      fail("count " + std::to_string(r.count) + " above the maximum " +
           std::to_string(max_count) + " (" + std::to_string(kMaxCountPerTexelRow) + " x size)");
  } else {
    r.count = 0;
  }
  return r;
}

// Stores the whole of `text` as a T (parse_exact) in value; false if it is not one.
template <class T>
bool parse_number(const std::string& text, T& value) {
  const std::optional<T> v = parse_exact<T>(text);
  if (v) value = *v;
  return v.has_value();
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t begin = 0;
  while (true) {
    size_t pos = s.find(sep, begin);
    parts.push_back(s.substr(begin, pos == std::string::npos ? std::string::npos : pos - begin));
    if (pos == std::string::npos) return parts;
    begin = pos + 1;
  }
}

// The cache file: "GLINTSLP", format version, width, height (little-endian int32), then the
// slope planes x and y (float32, row-major) exactly as the map holds them — read back with
// two reads, bit-identical to the generated map (a float EXR of normals is 10x slower to
// load and rounds the slopes).
constexpr char kCacheMagic[8] = {'G', 'L', 'I', 'N', 'T', 'S', 'L', 'P'};
constexpr int32_t kCacheFormat = 1;

std::optional<NormalMap> read_slope_cache(const std::string& path, int size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  char magic[8];
  int32_t header[3];
  in.read(magic, sizeof magic);
  in.read(reinterpret_cast<char*>(header), sizeof header);
  if (!in || std::memcmp(magic, kCacheMagic, sizeof magic) != 0 || header[0] != kCacheFormat ||
      header[1] != size || header[2] != size)
    return std::nullopt;
  NormalMap map(size, size);
  const std::streamsize bytes = std::streamsize(map.texel_count() * sizeof(float));
  in.read(reinterpret_cast<char*>(map.slopes_x()), bytes);
  in.read(reinterpret_cast<char*>(map.slopes_y()), bytes);
  if (!in || in.peek() != std::char_traits<char>::eof()) return std::nullopt;  // truncated or longer
  return map;
}

// Written atomically (a temporary file, then a rename): readers never see a partial file.
void write_slope_cache(const std::string& path, const NormalMap& map) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    const int32_t header[3] = {kCacheFormat, map.width(), map.height()};
    out.write(kCacheMagic, sizeof kCacheMagic);
    out.write(reinterpret_cast<const char*>(header), sizeof header);
    const std::streamsize bytes = std::streamsize(map.texel_count() * sizeof(float));
    out.write(reinterpret_cast<const char*>(map.slopes_x()), bytes);
    out.write(reinterpret_cast<const char*>(map.slopes_y()), bytes);
    out.close();
    if (!out) throw std::runtime_error("write failed (disk full?)");
  });
}

}  // namespace

namespace gen {

Normal2 gaussian_pair(Rng& rng) {
  const double u1 = 1.0 - rng.next_double();  // (0, 1]: log is finite
  const double u2 = rng.next_double();
  const double r = std::sqrt(-2.0 * std::log(u1));
  return {r * std::cos(2 * kPi * u2), r * std::sin(2 * kPi * u2)};
}

void normalize_rms_slope(NormalMap& map, double target) {
  const int w = map.width(), h = map.height();
  float* sx = map.slopes_x();
  float* sy = map.slopes_y();
  std::vector<double> row_sum(size_t(h), 0.0);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      double s = 0;
      for (size_t i = size_t(y) * w, e = i + size_t(w); i < e; ++i)
        s += double(sx[i]) * sx[i] + double(sy[i]) * sy[i];
      row_sum[size_t(y)] = s;
    }
  });
  double total = 0;
  for (double s : row_sum) total += s;
  if (!(total > 0)) return;
  const auto scale = float(target / std::sqrt(total / double(map.texel_count())));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, map.texel_count()), [&](const auto& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      sx[i] *= scale;
      sy[i] *= scale;
    }
  });
}

}  // namespace gen

const char* to_string(NormalMapKind kind) { return info(kind).name; }

NormalMapKind parse_normal_map_kind(const std::string& name) {
  for (const KindInfo& k : kKinds)
    if (name == k.name) return k.kind;
  std::string known;
  for (const KindInfo& k : kKinds) known += std::string(known.empty() ? "" : ", ") + k.name;
  throw Error("unknown normal-map kind '" + name + "' (expected one of " + known + ")");
}

GeneratorSpec parse_generator_spec(const std::string& text) {
  auto fail = [&](const std::string& why) {
    throw Error("bad normal-map spec '" + text + "': " + why);
  };
  std::vector<std::string> parts = split(text, ':');
  if (text.empty()) fail("empty (expected kind:size[:key=value...])");
  GeneratorSpec spec;
  try {
    spec.kind = parse_normal_map_kind(parts[0]);
  } catch (const Error& e) {
    fail(e.what());
  }
  if (parts.size() < 2 || parts[1].empty()) fail("missing size (expected kind:size[:key=value...])");
  if (!parse_number(parts[1], spec.size) || spec.size < 1 || spec.size > kMaxSize)
    fail("size '" + parts[1] + "' is not an integer in 1.." + std::to_string(kMaxSize));

  std::set<std::string> seen;
  for (size_t p = 2; p < parts.size(); ++p) {
    const std::string& part = parts[p];
    const size_t eq = part.find('=');
    if (eq == std::string::npos) fail("'" + part + "' is not key=value");
    const std::string key = part.substr(0, eq), value = part.substr(eq + 1);
    if (!seen.insert(key).second) fail("'" + key + "' given twice");
    bool ok = false;
    if (key == "seed") {
      ok = parse_number(value, spec.seed);
    } else if (key == "strength") {
      ok = parse_number(value, spec.strength) && std::isfinite(spec.strength) && spec.strength >= 0;
    } else if (key == "feature") {
      ok = parse_number(value, spec.feature) && std::isfinite(spec.feature) && spec.feature >= 0;
    } else if (key == "count") {
      ok = parse_number(value, spec.count) && spec.count >= 0;
    } else {
      fail("unknown key '" + key + "' (expected seed, strength, feature or count)");
    }
    if (!ok)
      fail("bad value '" + value + "' for " + key +
           (key == "seed" ? " (a non-negative integer)"
            : key == "count" ? " (a non-negative integer, 0 = default)"
                             : " (a non-negative number, 0 = default)"));
  }
  resolve(spec, "bad normal-map spec '" + text + "'");  // range checks
  return spec;
}

std::string to_string(const GeneratorSpec& spec) {
  const GeneratorSpec r = resolve(spec);
  std::string out = std::string(to_string(r.kind)) + ":" + std::to_string(r.size);
  if (r.kind == NormalMapKind::Flat) return out;
  out += ":seed=" + std::to_string(r.seed) + ":strength=" + format_double(r.strength) +
         ":feature=" + format_double(r.feature);
  if (r.kind == NormalMapKind::Scratches) out += ":count=" + std::to_string(r.count);
  return out;
}

NormalMap generate_normal_map(const GeneratorSpec& spec) {
  const GeneratorSpec r = resolve(spec);
  NormalMap map(r.size, r.size);
  switch (r.kind) {
    case NormalMapKind::Scratches: gen::generate_scratches(r, map); break;
    case NormalMapKind::Brushed: gen::generate_brushed(r, map); break;
    case NormalMapKind::Flakes: gen::generate_flakes(r, map); break;
    case NormalMapKind::Bumps: gen::generate_bumps(r, map); break;
    case NormalMapKind::Waves: gen::generate_waves(r, map); break;
    case NormalMapKind::Flat: break;
  }
  return map;
}

NormalMap cached_normal_map(const GeneratorSpec& spec, const std::string& cache_dir) {
  std::string name = to_string(spec);
  for (char& c : name) {
    if (c == ':') c = '_';
    else if (c == '=') c = '-';
  }
  const std::string path =
      (std::filesystem::path(cache_dir) / (name + ".g" + std::to_string(kGeneratorVersion) + ".slopes"))
          .string();
  // Missing, foreign, truncated or wrong-sized: regenerate over it.
  if (std::optional<NormalMap> map = read_slope_cache(path, spec.size)) return std::move(*map);
  NormalMap map = generate_normal_map(spec);
  write_slope_cache(path, map);
  return map;
}

}  // namespace glint
