// glint/ndf/normal_map.h — a tangent-space normal map stored as slopes (docs/method.md §5).
//
// Texel (x, y) holds the slope of its normal, m~ = (-n.x/n.z, -n.y/n.z), in structure-of-
// arrays form (two float planes). Texel centres form the vertices of the triangle grid the
// NDF queries integrate over; addressing wraps in both directions (maps tile).
// Texture coordinates: u = (x + 0.5) / width, v = (y + 0.5) / height, with y = 0 the
// first row of the file (v grows downwards in the image, as in Mitsuba and pbrt's uv for
// images loaded top row first).
#pragma once

#include <glint/core/math.h>

#include <cstddef>
#include <string>
#include <vector>

namespace glint {

// Validation (applied after decoding and the green flip, before normalization):
//  - non-finite: any component NaN or Inf;
//  - zero-length: |n| < 1e-6 for float data; for 8/16-bit data |n| < 4 quantization steps
//    (step = 2/(2^bits - 1): 0.031 at 8 bits, 1.2e-4 at 16 bits), because a vector that
//    small is encoding noise, not a direction — e.g. the 8-bit texel (128,128,128) decodes
//    to (0.004,0.004,0.004), which would otherwise become a 55° normal;
//  - below horizon: n.z <= min_z after normalization.
// Errors name the file, the first bad texel "(x, y)" in row-major order, and the number of
// bad texels of each kind.
struct NormalMapLoadOptions {
  // Green-down ("DirectX") maps store -y; set this to flip the green channel on load.
  bool green_down = false;
  // Texels whose normal is NaN, zero-length or at/below the horizon (n.z <= min_z after
  // normalization) are an error by default. With repair = true they are replaced by the
  // up normal (0,0,1) and counted in NormalMapLoadReport::repaired_texels.
  bool repair = false;
  double min_z = 1e-3;  // slopes up to ~1000: steeper normals are treated as horizon
};

struct NormalMapLoadReport {
  size_t repaired_texels = 0;
  int bits_per_channel = 0;
  bool was_float = false;
};

class NormalMap {
 public:
  NormalMap() = default;
  // An all-flat map (slope 0) of the given size (both >= 1, else glint::Error).
  NormalMap(int width, int height);

  // From unit (or unnormalized) tangent-space normals, row-major; validated like float
  // data (green_down flips y here too). Throws glint::Error naming the texel for NaN,
  // zero-length or below-horizon normals (unless repair).
  static NormalMap from_normals(int width, int height, const std::vector<glm::vec3>& normals,
                                const std::string& name = "normals",
                                const NormalMapLoadOptions& options = {},
                                NormalMapLoadReport* report = nullptr);

  // The same from a pointer to width × height row-major (x, y, z) float triples (what an
  // H×W×3 array holds); the input is read once, not kept.
  static NormalMap from_normals(int width, int height, const float* xyz,
                                const std::string& name = "normals",
                                const NormalMapLoadOptions& options = {},
                                NormalMapLoadReport* report = nullptr);
  // From width × height row-major slope pairs m~ = (sx, sy) (an H×W×2 array), validated as
  // the float normals (−sx, −sy, 1) would be: non-finite slopes, and slopes at or beyond
  // the horizon (n.z <= min_z) are errors unless repaired; green_down negates sy.
  static NormalMap from_slopes(int width, int height, const float* slopes,
                               const std::string& name = "slopes",
                               const NormalMapLoadOptions& options = {},
                               NormalMapLoadReport* report = nullptr);

  // Loads a tangent-space map: 8/16-bit PNG/TIFF/JPEG (RGB in [0,1] -> n = 2 c - 1) or
  // float EXR/TIFF (RGB taken as the normal itself). A 4th (alpha) channel and any further
  // channels are ignored. Throws glint::Error naming the file (and texel) for unreadable
  // files, fewer than 3 channels or bad normals.
  static NormalMap load(const std::string& path, const NormalMapLoadOptions& options = {},
                        NormalMapLoadReport* report = nullptr);

  // (Saving as EXR: write_normal_map_exr, glint/image/exr.h.)

  int width() const { return m_width; }
  int height() const { return m_height; }
  size_t texel_count() const { return size_t(m_width) * size_t(m_height); }

  // Slope at texel (x, y), wrapping.
  glm::vec2 slope(int x, int y) const {
    size_t i = index(wrap(x, m_width), wrap(y, m_height));
    return {m_sx[i], m_sy[i]};
  }
  // Unwrapped access: 0 <= x < width, 0 <= y < height.
  glm::vec2 slope_at(int x, int y) const {
    size_t i = index(x, y);
    return {m_sx[i], m_sy[i]};
  }
  void set_slope(int x, int y, glm::vec2 s) {
    size_t i = index(x, y);
    m_sx[i] = s.x;
    m_sy[i] = s.y;
  }
  glm::vec3 normal(int x, int y) const;

  const float* slopes_x() const { return m_sx.data(); }
  const float* slopes_y() const { return m_sy.data(); }
  float* slopes_x() { return m_sx.data(); }
  float* slopes_y() { return m_sy.data(); }

  size_t bytes() const { return (m_sx.capacity() + m_sy.capacity()) * sizeof(float); }

  static int wrap(int i, int n) { return wrap_mod(i, n); }

 private:
  size_t index(int x, int y) const { return size_t(y) * size_t(m_width) + size_t(x); }

  int m_width = 0, m_height = 0;
  std::vector<float> m_sx, m_sy;
};

}  // namespace glint
