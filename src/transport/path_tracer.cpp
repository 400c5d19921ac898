// src/transport/path_tracer.cpp — continuation rays with propagated ray differentials.
#include <glint/transport/path_tracer.h>

namespace glint {

glm::vec3 specular_normal(glm::vec3 wo, glm::vec3 wi, float eta, glm::vec3 ns) {
  const glm::vec3 h = wo + eta * wi;
  const float len = glm::length(h);
  if (!(len > 1e-6f) || !std::isfinite(len)) return ns;
  return glm::dot(h, ns) < 0.0f ? -h / len : h / len;
}

RayDifferential spawn_ray(const RayDifferential& incident, const SurfaceInteraction& si,
                          const glm::vec3& shading_n, glm::vec3 wi, bool is_delta,
                          bool is_transmission, float eta, float rough_spread,
                          glm::vec3 origin_offset) {
  const glm::vec3 p = si.p + origin_offset;
  Ray ray;
  ray.o = offset_ray_origin(p, si.ng, wi);
  ray.d = wi;
  if (!incident.has_differentials) {
    RayDifferential rd;
    rd.ray = ray;
    return rd;
  }
  if (!is_delta) return widen_differentials(ray, p, si.diff, rough_spread);
  // Specular: Igehy's propagation with the shading normal's screen-space derivatives.
  const NormalDifferentials dn = normal_differentials(si.diff, si.dndu, si.dndv);
  RayDifferential unit = incident;
  const float len = glm::length(unit.ray.d);
  if (len != 1.0f) {
    unit.ray.d /= len;
    unit.rx_d = glm::normalize(unit.rx_d);
    unit.ry_d = glm::normalize(unit.ry_d);
  }
  if (is_transmission) return refract_differentials(unit, ray, p, shading_n, eta, si.diff, dn);
  return reflect_differentials(unit, ray, p, shading_n, si.diff, dn);
}

}  // namespace glint
