// src/snee/caustic_envmap.cpp — an environment map's bright set, caustic NEE's share of it
// (caustic_envmap.h).
#include <glint/snee/caustic_envmap.h>

#include <algorithm>
#include <cmath>

namespace glint {

EnvmapBrightSet::EnvmapBrightSet(const EnvmapLight& light, float fraction) {
  const Image& img = light.image;
  const int w = img.width, h = img.height;
  if (w <= 0 || h <= 0) return;
  m_width = w;
  m_height = h;
  m_to_world = light.to_world;
  const std::vector<float> lum = image_luminance(img);
  float max_lum = 0.0f;
  for (const float v : lum) max_lum = std::max(max_lum, v);
  if (!(max_lum > 0.0f)) return;
  const float threshold = std::clamp(fraction, 0.0f, 1.0f) * max_lum;
  // The bright texels' cells and their ring (bilinear support): x wraps, y clamps.
  std::vector<uint8_t> marked(lum.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!(lum[size_t(y) * size_t(w) + size_t(x)] >= threshold)) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int yy = std::clamp(y + dy, 0, h - 1);
        for (int dx = -1; dx <= 1; ++dx) marked[size_t(yy) * size_t(w) + size_t(wrap_mod(x + dx, w))] = 1;
      }
    }
  // ∫_cell L dω ≈ Ω(cell) × the bilinear reconstruction's mean over the cell in (u, v):
  // per axis the texels x−1, x, x+1 weigh 1/8, 6/8, 1/8 (clamping rows reproduces the
  // lookup's constant half-cells at the poles).
  constexpr double kWeight[3] = {0.125, 0.75, 0.125};
  double total = 0.0;
  std::vector<float> values;
  for (int y = 0; y < h; ++y) {
    const double omega = envmap_row_solid_angle(y, w, h);
    for (int x = 0; x < w; ++x) {
      double mean = 0.0;
      for (int dy = -1; dy <= 1; ++dy) {
        const size_t row = size_t(std::clamp(y + dy, 0, h - 1)) * size_t(w);
        for (int dx = -1; dx <= 1; ++dx)
          mean += kWeight[dy + 1] * kWeight[dx + 1] * double(lum[row + size_t(wrap_mod(x + dx, w))]);
      }
      const double value = mean * omega;
      total += value;
      const size_t cell = size_t(y) * size_t(w) + size_t(x);
      if (!marked[cell] || !(static_cast<float>(value) > 0.0f)) continue;
      m_cells.push_back(static_cast<uint32_t>(cell));
      values.push_back(static_cast<float>(value));
    }
  }
  // The densities; a cell whose probability rounds to 0 would be owned and never sampled:
  // it goes back to the path tracer (the others' probabilities only grow: one more pass).
  while (!m_cells.empty()) {
    m_choice = Distribution1D(values);
    m_density.resize(m_cells.size());
    size_t kept = 0;
    for (size_t k = 0; k < m_cells.size(); ++k) {
      const double density =
          double(m_choice.pmf(k)) / envmap_row_solid_angle(int(m_cells[k] / uint32_t(w)), w, h);
      if (!(static_cast<float>(density) > 0.0f) || !std::isfinite(static_cast<float>(density))) continue;
      m_cells[kept] = m_cells[k];
      values[kept] = values[k];
      m_density[kept] = static_cast<float>(density);
      ++kept;
    }
    if (kept == m_cells.size()) break;
    m_cells.resize(kept);
    values.resize(kept);
    m_density.resize(kept);
  }
  if (m_cells.empty()) return;
  double bright = 0.0;
  for (size_t k = 0; k < m_cells.size(); ++k) {
    bright += double(values[k]);
    m_solid_angle += envmap_row_solid_angle(int(m_cells[k] / uint32_t(w)), w, h);
  }
  m_power_share = total > 0.0 ? bright / total : 0.0;
}

uint32_t EnvmapBrightSet::cell_of(glm::vec3 d) const {
  float sin_theta = 0.0f;
  const glm::vec2 uv = envmap_world_to_uv(m_to_world, d, &sin_theta);
  const float fx = uv.x * float(m_width), fy = uv.y * float(m_height);
  const int x = fx >= 0.0f ? std::min(static_cast<int>(fx), m_width - 1) : 0;  // NaN: 0
  const int y = fy >= 0.0f ? std::min(static_cast<int>(fy), m_height - 1) : 0;
  return static_cast<uint32_t>(y) * static_cast<uint32_t>(m_width) + static_cast<uint32_t>(x);
}

int32_t EnvmapBrightSet::slot_of(glm::vec3 d) const {
  if (m_cells.empty()) return -1;
  const uint32_t cell = cell_of(d);
  const auto it = std::lower_bound(m_cells.begin(), m_cells.end(), cell);
  return it != m_cells.end() && *it == cell ? static_cast<int32_t>(it - m_cells.begin()) : -1;
}

float EnvmapBrightSet::pdf(glm::vec3 d) const {
  const int32_t s = slot_of(d);
  return s >= 0 ? m_density[size_t(s)] : 0.0f;
}

std::optional<EnvmapBrightSet::Direction> EnvmapBrightSet::sample(glm::vec2 u) const {
  if (m_cells.empty()) return std::nullopt;
  float pmf = 0.0f, u_phi = 0.0f;
  const size_t k = m_choice.sample_discrete(u.x, &pmf, &u_phi);
  if (!(pmf > 0.0f)) return std::nullopt;
  const uint32_t x = m_cells[k] % uint32_t(m_width), y = m_cells[k] / uint32_t(m_width);
  // Uniform in solid angle over the cell: φ uniform, cos θ uniform between the rows' edges.
  const double c0 = std::cos(kPi * y / m_height), c1 = std::cos(kPi * (y + 1) / m_height);
  const double cos_theta = std::clamp(c0 + double(u.y) * (c1 - c0), -1.0, 1.0);
  const glm::vec2 uv((float(x) + u_phi) / float(m_width), static_cast<float>(std::acos(cos_theta) / kPi));
  Direction out;
  out.dir = envmap_uv_to_world(m_to_world, uv);
  // The density of the cell the direction lands in (its own but for rounding at an edge).
  out.pdf = pdf(out.dir);
  if (!(out.pdf > 0.0f) || !std::isfinite(out.pdf)) return std::nullopt;
  return out;
}

CausticLightPoint EnvmapBrightSet::light_point(glm::vec2 u) const {
  CausticLightPoint lp;
  const std::optional<Direction> s = sample(u);
  if (!s) return lp;
  lp.end.at_infinity = true;
  lp.end.dir = s->dir;
  lp.pdf_dir = s->pdf;
  lp.ok = true;
  return lp;
}

}  // namespace glint
