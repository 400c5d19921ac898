// glint/core/sampling.h — warps from [0,1)² to common domains, each paired with its pdf
// (Mitsuba 3's core/warp.h idea), discrete/piecewise-constant distributions, and MIS
// heuristics. All pdfs are stated with their measure.
#pragma once

#include <glint/core/math.h>

#include <cstddef>
#include <vector>

namespace glint {

// Uniform direction on the unit sphere; pdf 1/(4π) per steradian.
glm::vec3 sample_uniform_sphere(glm::vec2 u);
inline float pdf_uniform_sphere() { return 0.25f * static_cast<float>(kInvPi); }

// Uniform direction in the cone around +z with cos θ ≥ cos_max (0 < ... ≤ 1 is handled
// stably for tiny cones); pdf 1/(2π(1 − cos_max)) per steradian inside, 0 outside.
glm::vec3 sample_uniform_cone(glm::vec2 u, float cos_max);
float pdf_uniform_cone(glm::vec3 w, float cos_max);

// Cosine-weighted hemisphere around +z (concentric disk lifted, Malley); pdf cos θ/π per
// steradian.
glm::vec3 sample_cosine_hemisphere(glm::vec2 u);
inline float pdf_cosine_hemisphere(glm::vec3 w) {
  return w.z > 0.0f ? w.z * static_cast<float>(kInvPi) : 0.0f;
}

// Concentric map to the unit disk (Shirley & Chiu 1997); pdf 1/π per unit area.
glm::vec2 sample_uniform_disk_concentric(glm::vec2 u);

// Uniform point in a triangle as barycentrics (b1, b2) of vertices 1 and 2 (the point is
// (1−b1−b2) p0 + b1 p1 + b2 p2); pdf 1/area per unit area. Heitz 2019's low-distortion map
// or the square-root map, either is fine as long as it is measure preserving.
glm::vec2 sample_uniform_triangle(glm::vec2 u);

// A piecewise-constant 1D distribution over n bins of [0, 1) (pbrt's PiecewiseConstant1D,
// Mitsuba's DiscreteDistribution). Values must be ≥ 0 and finite; all-zero input becomes
// uniform (so sampling never fails) and integral() reports 0.
class Distribution1D {
 public:
  Distribution1D() = default;
  explicit Distribution1D(const std::vector<float>& values);

  size_t size() const { return m_func.size(); }
  // ∫ f over [0,1) = mean of the values (before the all-zero fallback).
  float integral() const { return m_integral; }
  // Probability of bin i.
  float pmf(size_t i) const;
  // Bin index i with probability pmf(i); *u_remapped (optional) gets u re-stretched to
  // [0,1) within the bin, usable as a fresh random number.
  size_t sample_discrete(float u, float* pmf_out = nullptr, float* u_remapped = nullptr) const;
  // x in [0,1) with density f(x)/integral (per unit length); *bin the bin of x.
  float sample_continuous(float u, float* pdf_out, size_t* bin = nullptr) const;
  // Density of sample_continuous at x in [0,1) per unit length.
  float pdf_continuous(float x) const;

 private:
  std::vector<float> m_func, m_cdf;  // cdf has size()+1 entries, cdf[0] = 0, cdf[n] = 1
  float m_integral = 0.0f;
};

// A piecewise-constant 2D distribution over an nu × nv grid on [0,1)² (values row by row,
// v major: values[v * nu + u]); marginal in v, conditional in u (pbrt's
// PiecewiseConstant2D). Density per unit area of [0,1)².
class Distribution2D {
 public:
  Distribution2D() = default;
  Distribution2D(const std::vector<float>& values, int nu, int nv);

  // A point in [0,1)² with density pdf (per unit area of the square).
  glm::vec2 sample(glm::vec2 u, float* pdf_out) const;
  // Density of sample() at p in [0,1)², per unit area of the square.
  float pdf(glm::vec2 p) const;
  float integral() const { return m_marginal.integral(); }

 private:
  std::vector<Distribution1D> m_conditional;  // one per row v
  Distribution1D m_marginal;
  int m_nu = 0, m_nv = 0;
};

// Veach's MIS heuristics for one sample from each strategy with densities pf (the one
// used) and pg: balance pf/(pf+pg), power (β = 2) pf²/(pf²+pg²). 0 when pf = 0; a pdf of
// +∞ (a delta strategy) takes all the weight.
float balance_heuristic(float pf, float pg);
float power_heuristic(float pf, float pg);

}  // namespace glint
