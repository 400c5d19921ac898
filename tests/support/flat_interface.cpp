#include "support/flat_interface.h"

#include <optional>

namespace glint::test {
namespace {

// Refraction of the unit direction d at a plane of normal n (towards d's origin side),
// eta = n_from / n_to; nullopt under total internal reflection.
std::optional<glm::dvec3> refract(glm::dvec3 d, glm::dvec3 n, double eta) {
  const double cos_i = -glm::dot(d, n);
  const double sin2_t = eta * eta * (1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return std::nullopt;
  const double cos_t = std::sqrt(1.0 - sin2_t);
  return eta * d + (eta * cos_i - cos_t) * n;
}

}  // namespace

FlatInterfacePath flat_mirror_path(glm::dvec3 p_l, glm::dvec3 p_v) {
  const glm::dvec3 image(p_l.x, p_l.y, -p_l.z);
  const double t = p_v.z / (p_v.z - image.z);  // where p_v → p_l′ crosses z = 0
  FlatInterfacePath r;
  r.p_s = p_v + t * (image - p_v);
  const glm::dvec3 w = p_v - image;
  const double d2 = glm::dot(w, w);
  r.cos_light = std::abs(w.z) / std::sqrt(d2);
  r.E_perp = 1.0 / d2;
  r.E_z = r.E_perp * r.cos_light;  // the ray arrives at the receiver at the same angle
  return r;
}

bool flat_refraction_path(glm::dvec3 p_l, glm::dvec3 p_v, double n_l, double n_v,
                          FlatInterfacePath* out) {
  const double h_l = std::abs(p_l.z), h_v = std::abs(p_v.z);
  const glm::dvec2 span(p_v.x - p_l.x, p_v.y - p_l.y);
  const double R = glm::length(span);
  const glm::dvec2 e = R > 0.0 ? span / R : glm::dvec2(1.0, 0.0);
  // n_l sin θ_l = n_v sin θ_v along the plane of incidence: increasing in ρ.
  auto g = [&](double rho) {
    return n_l * rho / std::hypot(rho, h_l) - n_v * (R - rho) / std::hypot(R - rho, h_v);
  };
  double lo = 0.0, hi = R;
  for (int i = 0; i < 200 && R > 0.0; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  const double rho = 0.5 * (lo + hi);
  const glm::dvec3 p_s(p_l.x + rho * e.x, p_l.y + rho * e.y, 0.0);
  const glm::dvec3 n(0.0, 0.0, p_l.z > 0.0 ? 1.0 : -1.0);  // towards the light's side
  // The ray map: interface point (x, y) → where its refracted ray meets the receiver's plane.
  bool ok = true;
  auto land = [&](glm::dvec2 x) {
    const glm::dvec3 s(x.x, x.y, 0.0);
    const auto t = refract(glm::normalize(s - p_l), n, n_l / n_v);
    if (!t) {
      ok = false;
      return glm::dvec2(0.0);
    }
    const glm::dvec3 q = s + *t * (p_v.z / t->z);
    return glm::dvec2(q.x, q.y);
  };
  const double h = 1e-5 * std::max(h_l, h_v);
  const glm::dvec2 x0(p_s.x, p_s.y);
  const glm::dvec2 dx = (land(x0 + glm::dvec2(h, 0.0)) - land(x0 - glm::dvec2(h, 0.0))) / (2.0 * h);
  const glm::dvec2 dy = (land(x0 + glm::dvec2(0.0, h)) - land(x0 - glm::dvec2(0.0, h))) / (2.0 * h);
  if (!ok) return false;
  const glm::dvec3 to_s = p_s - p_l;
  const double rl2 = glm::dot(to_s, to_s);
  out->p_s = p_s;
  out->cos_light = h_l / std::sqrt(rl2);
  // Flux per interface area cos/r_l², spread over |det ∂q/∂x| of receiver plane per interface area.
  out->E_z = out->cos_light / rl2 / std::abs(cross2(dx, dy));
  const glm::dvec3 to_v = p_v - p_s;
  out->E_perp = out->E_z * glm::length(to_v) / h_v;
  return true;
}

}  // namespace glint::test
