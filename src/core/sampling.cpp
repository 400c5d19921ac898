// src/core/sampling.cpp — warps, piecewise-constant distributions and MIS heuristics
// (see include/glint/core/sampling.h for the measures).
#include <glint/core/sampling.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace glint {

namespace {

constexpr float kTwoPiF = 2.0f * kPiF;

float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }

}  // namespace

// ---- warps -------------------------------------------------------------------------------

// z uniform in [−1, 1] (Archimedes), φ uniform: pdf 1/(4π). sin θ from (1 − z)(1 + z),
// which keeps precision near the poles.
glm::vec3 sample_uniform_sphere(glm::vec2 u) {
  const float z = 1.0f - 2.0f * u.x;
  const float r = safe_sqrt((1.0f - z) * (1.0f + z));
  const float phi = kTwoPiF * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// 1 − cos θ uniform in [0, 1 − cos_max] (Mitsuba 3's warp::square_to_uniform_cone, written
// in terms of 1 − cos θ so tiny cones keep their precision): sin²θ = (1 − cos θ)(1 + cos θ).
glm::vec3 sample_uniform_cone(glm::vec2 u, float cos_max) {
  const float one_minus_cos = u.x * (1.0f - cos_max);
  const float cos_theta = 1.0f - one_minus_cos;
  const float sin_theta = safe_sqrt(one_minus_cos * (2.0f - one_minus_cos));
  const float phi = kTwoPiF * u.y;
  return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
}

float pdf_uniform_cone(glm::vec3 w, float cos_max) {
  if (w.z < cos_max) return 0.0f;
  return 1.0f / (kTwoPiF * (1.0f - cos_max));
}

// Shirley & Chiu 1997, as pbrt-v4's SampleUniformDiskConcentric: the square [−1,1]² is
// mapped wedge by wedge to the disk, area preserving up to the constant π/4.
glm::vec2 sample_uniform_disk_concentric(glm::vec2 u) {
  const glm::vec2 d = 2.0f * u - 1.0f;
  if (d.x == 0.0f && d.y == 0.0f) return {0.0f, 0.0f};
  float r, theta;
  if (std::abs(d.x) > std::abs(d.y)) {
    r = d.x;
    theta = 0.25f * kPiF * (d.y / d.x);
  } else {
    r = d.y;
    theta = 0.5f * kPiF - 0.25f * kPiF * (d.x / d.y);
  }
  return r * glm::vec2(std::cos(theta), std::sin(theta));
}

// Malley's method: a uniform disk point lifted to the hemisphere has pdf cos θ/π.
glm::vec3 sample_cosine_hemisphere(glm::vec2 u) {
  const glm::vec2 p = sample_uniform_disk_concentric(u);
  return {p.x, p.y, safe_sqrt(1.0f - p.x * p.x - p.y * p.y)};
}

// Heitz 2019, "A low-distortion map between triangle and square" (pbrt-v4's
// SampleUniformTriangle): measure preserving, so the pdf is 1/area.
glm::vec2 sample_uniform_triangle(glm::vec2 u) {
  float b1, b2;
  if (u.x < u.y) {
    b1 = 0.5f * u.x;
    b2 = u.y - b1;
  } else {
    b2 = 0.5f * u.y;
    b1 = u.x - b2;
  }
  return {b1, b2};
}

// ---- Distribution1D (pbrt-v4 PiecewiseConstant1D) ---------------------------------------

Distribution1D::Distribution1D(const std::vector<float>& values) : m_func(values) {
  const size_t n = m_func.size();
  m_cdf.assign(n + 1, 0.0f);
  if (n == 0) return;
  // Negative / NaN / ∞ values are outside the contract; treat them as 0 rather than
  // poisoning the whole table.
  for (float& f : m_func)
    if (!(f > 0.0f) || !std::isfinite(f)) f = 0.0f;
  double sum = 0.0;
  std::vector<double> running(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) {
    sum += static_cast<double>(m_func[i]);
    running[i + 1] = sum;
  }
  m_integral = static_cast<float>(sum / static_cast<double>(n));
  for (size_t i = 1; i <= n; ++i) {
    m_cdf[i] = sum > 0.0 ? static_cast<float>(running[i] / sum)
                         : static_cast<float>(static_cast<double>(i) / static_cast<double>(n));
  }
  m_cdf[n] = 1.0f;
}

float Distribution1D::pmf(size_t i) const {
  if (i >= m_func.size()) return 0.0f;
  return m_cdf[i + 1] - m_cdf[i];
}

size_t Distribution1D::sample_discrete(float u, float* pmf_out, float* u_remapped) const {
  const size_t n = m_func.size();
  if (n == 0) {
    if (pmf_out) *pmf_out = 0.0f;
    if (u_remapped) *u_remapped = 0.0f;
    return 0;
  }
  // u < 1 = cdf[n], so the last i with cdf[i] ≤ u has cdf[i + 1] > u ≥ cdf[i]: a bin of
  // positive probability, never a zero bin (they have cdf[i] = cdf[i + 1]).
  u = std::clamp(u, 0.0f, kOneMinusEpsilon);
  const auto it = std::upper_bound(m_cdf.begin(), m_cdf.end(), u);
  size_t i = static_cast<size_t>(it - m_cdf.begin());
  i = std::clamp<size_t>(i, 1, n) - 1;
  const float p = m_cdf[i + 1] - m_cdf[i];
  if (pmf_out) *pmf_out = p;
  if (u_remapped) *u_remapped = p > 0.0f ? std::min((u - m_cdf[i]) / p, kOneMinusEpsilon) : 0.0f;
  return i;
}

float Distribution1D::sample_continuous(float u, float* pdf_out, size_t* bin) const {
  const size_t n = m_func.size();
  float p = 0.0f, du = 0.0f;
  const size_t i = sample_discrete(u, &p, &du);
  if (bin) *bin = i;
  // Density per unit length = probability of the bin / its width 1/n.
  if (pdf_out) *pdf_out = p * static_cast<float>(n);
  if (n == 0) return 0.0f;
  const float nf = static_cast<float>(n);
  float x = std::min((static_cast<float>(i) + du) / nf, kOneMinusEpsilon);
  // Rounding of (i + du)/n may cross a bin edge; step back into bin i so that
  // pdf_continuous(x) (which bins by ⌊x n⌋) agrees — at most a few ulps.
  while (x > 0.0f && static_cast<size_t>(x * nf) > i) x = std::nextafter(x, 0.0f);
  while (static_cast<size_t>(x * nf) < i) x = std::nextafter(x, 1.0f);
  return x;
}

float Distribution1D::pdf_continuous(float x) const {
  const size_t n = m_func.size();
  if (n == 0 || !(x >= 0.0f) || !(x < 1.0f)) return 0.0f;
  const size_t i = std::min(static_cast<size_t>(x * static_cast<float>(n)), n - 1);
  return pmf(i) * static_cast<float>(n);
}

// ---- Distribution2D (pbrt-v4 PiecewiseConstant2D) ---------------------------------------

Distribution2D::Distribution2D(const std::vector<float>& values, int nu, int nv)
    : m_nu(std::max(nu, 0)), m_nv(std::max(nv, 0)) {
  if (m_nu == 0 || m_nv == 0 || values.size() < size_t(m_nu) * size_t(m_nv)) {
    m_nu = m_nv = 0;
    return;
  }
  m_conditional.reserve(size_t(m_nv));
  std::vector<float> marginal(static_cast<size_t>(m_nv));
  for (int v = 0; v < m_nv; ++v) {
    const auto row = values.begin() + static_cast<std::ptrdiff_t>(size_t(v) * size_t(m_nu));
    m_conditional.emplace_back(std::vector<float>(row, row + m_nu));
    marginal[size_t(v)] = m_conditional.back().integral();
  }
  m_marginal = Distribution1D(marginal);
}

glm::vec2 Distribution2D::sample(glm::vec2 u, float* pdf_out) const {
  if (m_conditional.empty()) {
    if (pdf_out) *pdf_out = 0.0f;
    return {0.0f, 0.0f};
  }
  float pdf_v = 0.0f, pdf_u = 0.0f;
  size_t row = 0;
  const float v = m_marginal.sample_continuous(u.y, &pdf_v, &row);
  const float x = m_conditional[row].sample_continuous(u.x, &pdf_u);
  if (pdf_out) *pdf_out = pdf_u * pdf_v;
  return {x, v};
}

float Distribution2D::pdf(glm::vec2 p) const {
  if (m_conditional.empty() || !(p.x >= 0.0f && p.x < 1.0f && p.y >= 0.0f && p.y < 1.0f))
    return 0.0f;
  const size_t row =
      std::min(static_cast<size_t>(p.y * static_cast<float>(m_nv)), size_t(m_nv) - 1);
  return m_conditional[row].pdf_continuous(p.x) * m_marginal.pdf_continuous(p.y);
}

// ---- MIS (Veach 1997, §9.2) --------------------------------------------------------------
// Written as 1/(1 + (pg/pf)^β) so that large finite pdfs do not overflow.

float balance_heuristic(float pf, float pg) {
  if (std::isinf(pf)) return 1.0f;
  if (!(pf > 0.0f)) return 0.0f;
  if (!(pg > 0.0f)) return 1.0f;
  return 1.0f / (1.0f + pg / pf);  // pg = ∞ gives 0
}

float power_heuristic(float pf, float pg) {
  if (std::isinf(pf)) return 1.0f;
  if (!(pf > 0.0f)) return 0.0f;
  if (!(pg > 0.0f)) return 1.0f;
  const float r = pg / pf;
  return 1.0f / (1.0f + r * r);
}

}  // namespace glint
