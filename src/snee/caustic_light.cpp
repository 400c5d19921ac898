// src/snee/caustic_light.cpp — the light end of a caustic path (caustic_light.h).
#include <glint/snee/caustic_light.h>

#include <cmath>
#include <limits>

namespace glint {

CausticLightPoint caustic_light_point(const Light& light, const std::optional<AreaLightPoint>& area_point) {
  CausticLightPoint out;
  if (const auto* pl = std::get_if<PointLight>(&light)) {
    out.end.p = pl->position;
  } else if (const auto* sl = std::get_if<SpotLight>(&light)) {
    out.end.p = sl->position;
  } else if (const auto* dl = std::get_if<DirectionalLight>(&light)) {
    out.end.at_infinity = true;
    out.end.dir = -dl->direction;
  } else if (std::holds_alternative<AreaLight>(light) && area_point) {
    out.end.p = area_point->p;
    out.n = area_point->n;
    out.pdf_area = area_point->pdf_area;
  } else {
    return out;
  }
  out.ok = true;
  return out;
}

glm::vec3 caustic_light_term(const Light& light, const CausticLightPoint& lp, glm::vec3 p_s, glm::vec3* l,
                             float* dist) {
  if (lp.end.at_infinity) {
    *l = lp.end.dir;
    *dist = std::numeric_limits<float>::infinity();
    if (const auto* dl = std::get_if<DirectionalLight>(&light)) return dl->irradiance;
    if (!(lp.pdf_dir > 0.0f)) return glm::vec3(0.0f);
    return light_Le(light, lp.end.dir) / lp.pdf_dir;  // an environment map's direction
  }
  const glm::vec3 d = lp.end.p - p_s;
  const float d2 = glm::dot(d, d);
  if (!(d2 > 0.0f)) return glm::vec3(0.0f);
  *dist = std::sqrt(d2);
  *l = d / *dist;
  if (const auto* pl = std::get_if<PointLight>(&light)) return pl->intensity / d2;
  if (const auto* sl = std::get_if<SpotLight>(&light))
    return sl->intensity * (sl->falloff(glm::dot(-*l, sl->frame.n)) / d2);
  const auto& al = std::get<AreaLight>(light);
  const float cos_l = -glm::dot(*l, lp.n);
  if (!(cos_l > 0.0f)) return glm::vec3(0.0f);
  return area_light_L(al, lp.n, -*l) * (cos_l / (d2 * lp.pdf_area));
}

}  // namespace glint
