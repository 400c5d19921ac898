#include "support/caster_reference.h"

#include <glint/render/microfacet.h>
#include <glint/render/slope_lobe.h>

namespace glint::test {

double luminance(glm::dvec3 rgb) { return glm::dot(glm::dvec3(0.212671, 0.715160, 0.072169), rgb); }

double caster_tau_at(const Frame& frame, const CasterLobe& lobe, glm::vec3 p_s, glm::vec2 slope,
                     glm::vec3 p_v, const LightEnd& light, bool with_G) {
  const glm::dvec3 to_v = glm::dvec3(p_v) - glm::dvec3(p_s);
  const double rv2 = glm::dot(to_v, to_v);
  const glm::dvec3 to_l = light.at_infinity ? glm::dvec3(light.dir) : glm::dvec3(light.p) - glm::dvec3(p_s);
  const glm::vec3 v = frame.to_local(glm::vec3(glm::normalize(to_v)));
  const glm::vec3 l = frame.to_local(glm::vec3(glm::normalize(to_l)));
  if ((v.z * l.z < 0.0f) != lobe.refract) return 0.0;
  glm::vec3 f;
  if (lobe.dielectric)
    f = SlopeTranslatedDielectric{slope, lobe.alpha.x, lobe.alpha.y, lobe.eta}.eval(v, l);
  else
    f = SlopeTranslatedConductor{slope, lobe.alpha.x, lobe.alpha.y, lobe.eta_c, lobe.k_c}.eval(v, l);
  double t = luminance(glm::dvec3(f)) * std::abs(double(v.z) * double(l.z)) / rv2;
  if (!with_G) {
    const double G = GgxDistribution(lobe.alpha.x, lobe.alpha.y).G(v, l);
    t = G > 0.0 ? t / G : 0.0;
  }
  return t;
}

double caster_tau(const CasterTriangle& tri, const CasterLobe& lobe, glm::vec3 p_v,
                  const LightEnd& light, glm::dvec2 b, bool with_G) {
  const double b0 = 1.0 - b.x - b.y;
  const glm::dvec3 p = b0 * glm::dvec3(tri.p[0]) + b.x * glm::dvec3(tri.p[1]) + b.y * glm::dvec3(tri.p[2]);
  const glm::dvec2 s = b0 * glm::dvec2(tri.slope[0]) + b.x * glm::dvec2(tri.slope[1]) +
                       b.y * glm::dvec2(tri.slope[2]);
  return caster_tau_at(tri.frame, lobe, glm::vec3(p), glm::vec2(s), p_v, light, with_G);
}

IntegrationResult caster_transport_quadrature(const CasterTriangle& tri, const CasterLobe& lobe,
                                              glm::vec3 p_v, const LightEnd& light, double rel_tol,
                                              bool with_G) {
  const double area2 = glm::length(glm::cross(glm::dvec3(tri.p[1]) - glm::dvec3(tri.p[0]),
                                               glm::dvec3(tri.p[2]) - glm::dvec3(tri.p[0])));
  IntegrationOptions opt;
  opt.rel_tol = rel_tol;
  opt.max_regions = 400000;
  IntegrationResult r = integrate_triangle(
      [&](glm::dvec2 b) { return caster_tau(tri, lobe, p_v, light, b, with_G); }, glm::dvec2(0.0),
      glm::dvec2(1.0, 0.0), glm::dvec2(0.0, 1.0), opt);
  r.value *= area2;
  r.error *= area2;
  return r;
}

}  // namespace glint::test
