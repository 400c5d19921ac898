// ray_differentials.cpp — Igehy 1999 ray differentials, pbrt-v4's differential geometry.
#include <glint/render/ray_differentials.h>

#include <cmath>

namespace glint {

namespace {

// An orthonormal pair perpendicular to the unit vector n (Duff et al. 2017).
void tangent_frame(glm::vec3 n, glm::vec3* s, glm::vec3* t) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  *s = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
  *t = {b, sign + n.y * n.y * a, -n.y};
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

float clamp_finite(float x) { return std::isfinite(x) ? std::clamp(x, -1e8f, 1e8f) : 0.0f; }

}  // namespace

void scale_differentials(RayDifferential& rd, float s) {
  if (!rd.has_differentials) return;
  rd.rx_o = rd.ray.o + (rd.rx_o - rd.ray.o) * s;
  rd.ry_o = rd.ray.o + (rd.ry_o - rd.ray.o) * s;
  rd.rx_d = rd.ray.d + (rd.rx_d - rd.ray.d) * s;
  rd.ry_d = rd.ray.d + (rd.ry_d - rd.ray.d) * s;
}

bool triangle_dpduv(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec2 uv0, glm::vec2 uv1,
                    glm::vec2 uv2, glm::vec3* dpdu, glm::vec3* dpdv) {
  // p(uv) is affine: [e1 e2] = [dpdu dpdv] M with M = [duv1 duv2] (columns).
  const glm::vec3 e1 = p1 - p0, e2 = p2 - p0;
  const glm::vec2 d1 = uv1 - uv0, d2 = uv2 - uv0;
  const float det = cross2(d1, d2);
  const float max_uv = std::max(std::max(std::abs(d1.x), std::abs(d1.y)),
                                std::max(std::abs(d2.x), std::abs(d2.y)));
  if (std::abs(det) > 1e-9f * max_uv * max_uv && std::isfinite(det)) {
    const float inv = 1.0f / det;
    const glm::vec3 u = (d2.y * e1 - d1.y * e2) * inv;
    const glm::vec3 v = (d1.x * e2 - d2.x * e1) * inv;
    if (finite(u) && finite(v) && glm::length(glm::cross(u, v)) > 0.0f) {
      *dpdu = u;
      *dpdv = v;
      return true;
    }
  }
  // Degenerate uvs (pbrt-v4): any tangent frame of the geometric normal.
  glm::vec3 ng = glm::cross(e1, e2);
  const float len = glm::length(ng);
  ng = len > 0.0f ? ng / len : glm::vec3(0.0f, 0.0f, 1.0f);
  tangent_frame(ng, dpdu, dpdv);
  return false;
}

bool triangle_dnduv(glm::vec3 n0, glm::vec3 n1, glm::vec3 n2, glm::vec2 uv0, glm::vec2 uv1,
                    glm::vec2 uv2, glm::vec2 bary_uv, glm::vec3* dndu, glm::vec3* dndv) {
  *dndu = glm::vec3(0.0f);
  *dndv = glm::vec3(0.0f);
  const glm::vec2 d1 = uv1 - uv0, d2 = uv2 - uv0;
  const float det = cross2(d1, d2);
  const float max_uv = std::max(std::max(std::abs(d1.x), std::abs(d1.y)),
                                std::max(std::abs(d2.x), std::abs(d2.y)));
  if (!(std::abs(det) > 1e-9f * max_uv * max_uv) || !std::isfinite(det)) return false;
  const glm::vec3 raw = (1.0f - bary_uv.x - bary_uv.y) * n0 + bary_uv.x * n1 + bary_uv.y * n2;
  const float len = glm::length(raw);
  if (!(len > 0.0f)) return false;
  // Unnormalized normal, same affine solve as dp/du.
  const glm::vec3 e1 = n1 - n0, e2 = n2 - n0;
  const float inv = 1.0f / det;
  const glm::vec3 ru = (d2.y * e1 - d1.y * e2) * inv;
  const glm::vec3 rv = (d1.x * e2 - d2.x * e1) * inv;
  // d(r/|r|) = (dr − n (n·dr)) / |r|.
  const glm::vec3 n = raw / len;
  const glm::vec3 u = (ru - n * glm::dot(n, ru)) / len;
  const glm::vec3 v = (rv - n * glm::dot(n, rv)) / len;
  if (!finite(u) || !finite(v)) return false;
  *dndu = u;
  *dndv = v;
  return true;
}

bool tangent_plane_offset(glm::vec3 o, glm::vec3 d, glm::vec3 p, glm::vec3 n, glm::vec3 dpdu,
                          glm::vec3 dpdv, glm::vec3* dp, glm::vec2* duv) {
  const float nd = glm::dot(n, d);
  if (nd == 0.0f) return false;
  // Tangent plane n·x = n·p (Igehy 1999 Eq. 11 transfer, evaluated exactly).
  const float t = (glm::dot(n, p) - glm::dot(n, o)) / nd;
  *dp = o + t * d - p;
  if (!finite(*dp)) return false;
  // Least squares: AᵀA [du dv]ᵀ = Aᵀ dp with A = [dpdu dpdv] (pbrt-v4).
  const float a00 = glm::dot(dpdu, dpdu), a01 = glm::dot(dpdu, dpdv), a11 = glm::dot(dpdv, dpdv);
  float inv_det = 1.0f / (a00 * a11 - a01 * a01);
  if (!std::isfinite(inv_det)) inv_det = 0.0f;
  const float b0 = glm::dot(dpdu, *dp), b1 = glm::dot(dpdv, *dp);
  *duv = {clamp_finite((a11 * b0 - a01 * b1) * inv_det), clamp_finite((a00 * b1 - a01 * b0) * inv_det)};
  return true;
}

SurfaceDifferentials compute_surface_differentials(const RayDifferential& rd, glm::vec3 p,
                                                   glm::vec3 n, glm::vec3 dpdu,
                                                   glm::vec3 dpdv) {
  SurfaceDifferentials sd;
  if (!rd.has_differentials) return sd;
  if (!tangent_plane_offset(rd.rx_o, rd.rx_d, p, n, dpdu, dpdv, &sd.dpdx, &sd.duvdx) ||
      !tangent_plane_offset(rd.ry_o, rd.ry_d, p, n, dpdu, dpdv, &sd.dpdy, &sd.duvdy))
    return SurfaceDifferentials{};
  return sd;
}

Footprint footprint_from_differentials(glm::vec2 uv, const SurfaceDifferentials& sd,
                                       double sigma_px, double truncation) {
  return Footprint::from_differentials(glm::dvec2(uv), glm::dvec2(sd.duvdx),
                                       glm::dvec2(sd.duvdy), sigma_px, truncation);
}

NormalDifferentials normal_differentials(const SurfaceDifferentials& sd, glm::vec3 dndu,
                                         glm::vec3 dndv) {
  return {dndu * sd.duvdx.x + dndv * sd.duvdx.y, dndu * sd.duvdy.x + dndv * sd.duvdy.y};
}

namespace {

// Shared tail: origins on the tangent plane, discard absurd directions (pbrt-v4).
RayDifferential finish(const Ray& new_ray, glm::vec3 p, const SurfaceDifferentials& sd,
                       glm::vec3 rx_d, glm::vec3 ry_d) {
  RayDifferential out;
  out.ray = new_ray;
  out.rx_o = p + sd.dpdx;
  out.ry_o = p + sd.dpdy;
  out.rx_d = rx_d;
  out.ry_d = ry_d;
  out.has_differentials = finite(rx_d) && finite(ry_d) && finite(out.rx_o) &&
                          finite(out.ry_o) && glm::dot(rx_d, rx_d) < 1e16f &&
                          glm::dot(ry_d, ry_d) < 1e16f;
  return out;
}

}  // namespace

RayDifferential reflect_differentials(const RayDifferential& incident, const Ray& new_ray,
                                      glm::vec3 p, glm::vec3 n, const SurfaceDifferentials& sd,
                                      const NormalDifferentials& dn) {
  if (!incident.has_differentials) return RayDifferential{new_ray};
  // wi = −wo + 2 (wo·n) n  ⇒  dwi = −dwo + 2 [(wo·n) dn + d(wo·n) n]  (Igehy 1999 Eq. 14).
  const glm::vec3 wo = -incident.ray.d;
  const glm::vec3 wi = new_ray.d;
  const glm::vec3 dwodx = -incident.rx_d - wo, dwody = -incident.ry_d - wo;
  const float cos_o = glm::dot(wo, n);
  const float dcos_dx = glm::dot(dwodx, n) + glm::dot(wo, dn.dndx);
  const float dcos_dy = glm::dot(dwody, n) + glm::dot(wo, dn.dndy);
  return finish(new_ray, p, sd, wi - dwodx + 2.0f * (cos_o * dn.dndx + dcos_dx * n),
                wi - dwody + 2.0f * (cos_o * dn.dndy + dcos_dy * n));
}

RayDifferential refract_differentials(const RayDifferential& incident, const Ray& new_ray,
                                      glm::vec3 p, glm::vec3 n, float eta,
                                      const SurfaceDifferentials& sd,
                                      const NormalDifferentials& dn_in) {
  if (!incident.has_differentials) return RayDifferential{new_ray};
  const glm::vec3 wo = -incident.ray.d;
  NormalDifferentials dn = dn_in;
  if (glm::dot(wo, n) < 0.0f) {
    n = -n;
    dn.dndx = -dn.dndx;
    dn.dndy = -dn.dndy;
  }
  const float cos_i = glm::dot(wo, n);
  const float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return RayDifferential{new_ray};  // total internal reflection
  const float cos_t = std::sqrt(1.0f - sin2_t);
  const float mu = cos_i / eta - cos_t;
  const float dmu_dcos = 1.0f / eta - cos_i / (eta * eta * cos_t);
  const glm::vec3 wt = new_ray.d;
  const glm::vec3 dwodx = -incident.rx_d - wo, dwody = -incident.ry_d - wo;
  const float dcos_dx = glm::dot(dwodx, n) + glm::dot(wo, dn.dndx);
  const float dcos_dy = glm::dot(dwody, n) + glm::dot(wo, dn.dndy);
  return finish(new_ray, p, sd, wt - dwodx / eta + mu * dn.dndx + dmu_dcos * dcos_dx * n,
                wt - dwody / eta + mu * dn.dndy + dmu_dcos * dcos_dy * n);
}

RayDifferential widen_differentials(const Ray& new_ray, glm::vec3 p,
                                    const SurfaceDifferentials& sd, float spread) {
  const glm::vec3 d = glm::normalize(new_ray.d);
  // Tilt each offset direction away from the main ray along its own offset (dpdx, dpdy
  // made perpendicular to d), so the offset's distance from the main ray only grows with
  // the distance travelled; a tilt in a fixed frame could point back towards the main ray
  // and shrink the footprint through zero.
  auto away = [&](glm::vec3 offset, glm::vec3 fallback) {
    const glm::vec3 q = offset - d * glm::dot(offset, d);
    const float len = glm::length(q);
    return len > 1e-12f * (1.0f + glm::length(offset)) && std::isfinite(len) ? q / len : fallback;
  };
  glm::vec3 s, t;
  tangent_frame(d, &s, &t);
  const glm::vec3 ex = away(sd.dpdx, s);
  const glm::vec3 ey = away(sd.dpdy, glm::normalize(glm::cross(d, ex)));
  const float tan_spread = std::tan(spread);
  const float len = glm::length(new_ray.d);  // keep the offset rays' normalization
  return finish(new_ray, p, sd, len * glm::normalize(d + tan_spread * ex),
                len * glm::normalize(d + tan_spread * ey));
}

}  // namespace glint
