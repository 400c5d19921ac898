// src/render/fresnel.cpp — Fresnel equations and the named-conductor table.
#include <glint/render/fresnel.h>

#include <array>
#include <algorithm>
#include <cmath>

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

double fresnel_diffuse_reflectance(float eta) {
  // Composite Simpson of g over [0, 1] with n (even) intervals.
  auto simpson = [](auto g, int n) {
    const double h = 1.0 / n;
    double s = g(0.0) + g(1.0);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * g(i * h);
    return s * h / 3.0;
  };
  auto F = [eta](double mu) { return double(fresnel_dielectric(float(mu), eta)); };
  if (eta >= 1.0f) return simpson([&](double mu) { return 2.0 * F(mu) * mu; }, 2048);
  // Total internal reflection below μc = cos θc = √(1 − η²) contributes μc². Above, F has a
  // square-root edge at μc: μ = μc + (1 − μc) t² makes the integrand smooth in t.
  const double mu_c = std::sqrt(1.0 - double(eta) * eta);
  const double rest = simpson(
      [&](double t) {
        const double mu = mu_c + (1.0 - mu_c) * t * t;
        return 2.0 * F(mu) * mu * 2.0 * (1.0 - mu_c) * t;
      },
      2048);
  return mu_c * mu_c + rest;
}

// The exact conductor Fresnel term in real arithmetic (the usual a², b² form of the complex
// Snell law, as Mitsuba's fresnelConductorExact): with n = η + ik,
//   a² + b² = √((η² − k² − sin²θ)² + 4η²k²),  a = √((a² + b² + η² − k² − sin²θ) / 2),
//   R⊥ = (a² + b² − 2a cosθ + cos²θ) / (a² + b² + 2a cosθ + cos²θ),
//   R∥ = R⊥ (cos²θ (a² + b²) − 2a cosθ sin²θ + sin⁴θ) / (cos²θ (a² + b²) + 2a cosθ sin²θ + sin⁴θ).
// Double precision inside (cancellation in η² − k² − sin²θ for k ≫ η).
float fresnel_conductor(float cos_theta_i, float eta, float k) {
  const double c = std::clamp(double(cos_theta_i), 0.0, 1.0);
  const double c2 = c * c, s2 = 1.0 - c2, e2 = double(eta) * eta, k2 = double(k) * k;
  const double t0 = e2 - k2 - s2;
  const double a2b2 = std::sqrt(t0 * t0 + 4.0 * e2 * k2);
  const double a = std::sqrt(std::max(0.0, 0.5 * (a2b2 + t0)));
  const double r_perp = (a2b2 - 2.0 * a * c + c2) / (a2b2 + 2.0 * a * c + c2);
  const double t1 = c2 * a2b2 + s2 * s2, t2 = 2.0 * a * c * s2;
  const double r_parl = r_perp * (t1 - t2) / (t1 + t2);
  return float(0.5 * (r_perp + r_parl));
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
