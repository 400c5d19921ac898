// src/render/fresnel.cpp — Fresnel equations and the named-conductor table.
#include <glint/render/fresnel.h>

#include <array>
#include <complex>

namespace glint {

float fresnel_dielectric(float cos_theta_i, float eta) {
  float c = std::clamp(cos_theta_i, -1.0f, 1.0f);
  if (c < 0.0f) {  // light arrives from below: swap the media
    eta = 1.0f / eta;
    c = -c;
  }
  // Snell: sin²θt = sin²θi / η².
  const float sin2_t = (1.0f - c * c) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;  // total internal reflection
  const float cos_t = std::sqrt(std::max(0.0f, 1.0f - sin2_t));
  const float r_parl = (eta * c - cos_t) / (eta * c + cos_t);
  const float r_perp = (c - eta * cos_t) / (c + eta * cos_t);
  return 0.5f * (r_parl * r_parl + r_perp * r_perp);
}

float fresnel_conductor(float cos_theta_i, float eta, float k) {
  using C = std::complex<float>;
  const float c = std::clamp(cos_theta_i, 0.0f, 1.0f);
  const C n(eta, k);
  const C sin2_t = C(1.0f - c * c, 0.0f) / (n * n);
  const C cos_t = std::sqrt(C(1.0f, 0.0f) - sin2_t);
  const C r_parl = (n * c - cos_t) / (n * c + cos_t);
  const C r_perp = (c - n * cos_t) / (c + n * cos_t);
  return 0.5f * (std::norm(r_parl) + std::norm(r_perp));
}

glm::vec3 fresnel_conductor(float cos_theta_i, glm::vec3 eta, glm::vec3 k) {
  return {fresnel_conductor(cos_theta_i, eta.x, k.x), fresnel_conductor(cos_theta_i, eta.y, k.y),
          fresnel_conductor(cos_theta_i, eta.z, k.z)};
}

namespace {
struct NamedConductor {
  std::string_view name;
  ConductorIor ior;
};
// RGB averages of the measured spectral data Mitsuba ships (approximate).
constexpr std::array<NamedConductor, 6> kConductors{{
    {"none", {{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}}},  // perfect mirror (F = 1)
    {"Au", {{0.143119f, 0.374957f, 1.44248f}, {3.98316f, 2.38572f, 1.60322f}}},
    {"Ag", {{0.155265f, 0.116723f, 0.138342f}, {4.82835f, 3.12225f, 2.14696f}}},
    {"Cu", {{0.200438f, 0.924033f, 1.10221f}, {3.91295f, 2.45285f, 2.14219f}}},
    {"Al", {{1.65746f, 0.880369f, 0.521229f}, {9.22387f, 6.26952f, 4.837f}}},
    {"Cr", {{4.36968f, 2.9167f, 1.6547f}, {5.20643f, 4.23136f, 3.75495f}}},
}};
}  // namespace

std::optional<ConductorIor> conductor_ior(std::string_view name) {
  for (const auto& c : kConductors)
    if (c.name == name) return c.ior;
  return std::nullopt;
}

}  // namespace glint
