// src/snee/light_shifted_box.cpp — the least-squares fit of a caustic footprint's motion with
// the light point (light_shifted_box.h).
#include <glint/snee/light_shifted_box.h>

#include <cmath>

namespace glint {

LightShiftedBox fit_light_shifted_box(const glm::vec3* light_points, const glm::vec3* hits, size_t n, float margin,
                                      float eps) {
  LightShiftedBox out;
  if (n < 16) return out;
  glm::dvec3 l_mean(0.0), v_mean(0.0);
  for (size_t i = 0; i < n; ++i) {
    l_mean += glm::dvec3(light_points[i]);
    v_mean += glm::dvec3(hits[i]);
  }
  l_mean /= double(n);
  v_mean /= double(n);
  glm::dmat3 c_ll(0.0), c_vl(0.0);
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 dl = glm::dvec3(light_points[i]) - l_mean, dv = glm::dvec3(hits[i]) - v_mean;
    c_ll += glm::outerProduct(dl, dl);
    c_vl += glm::outerProduct(dv, dl);
  }
  const double trace = c_ll[0][0] + c_ll[1][1] + c_ll[2][2];
  if (!(trace > 0.0)) return out;  // a single light point: nothing moves
  const glm::dmat3 M = c_vl * glm::inverse(c_ll + glm::dmat3(1e-6 * trace));
  glm::vec3 lower(std::numeric_limits<float>::infinity()), upper(-std::numeric_limits<float>::infinity());
  const glm::mat3 Mf(M);
  const glm::vec3 lf(l_mean);
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 r = hits[i] - Mf * (light_points[i] - lf);
    lower = glm::min(lower, r);
    upper = glm::max(upper, r);
  }
  const glm::vec3 pad(margin * glm::length(upper - lower) + eps);
  lower -= pad;
  upper += pad;
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(lower[k]) || !std::isfinite(upper[k]) || !std::isfinite(Mf[0][k] + Mf[1][k] + Mf[2][k]))
      return LightShiftedBox{};
  out.shift = Mf;
  out.light_mean = lf;
  out.lower = lower;
  out.upper = upper;
  return out;
}

}  // namespace glint
