// tests/transport/test_bsdf_plates.cpp — Mitsuba's plastic, roughplastic, thindielectric and
// blendbsdf through the whole integrator: a plate under constant radiance 1, seen from θ,
// one bounce (max_depth 2), shows its directional albedo at that angle. The references are
// the BSDFs integrated by quadrature (and the delta lobes' closed forms), and every direct
// mode must reach them: light sampling alone sees the smooth lobes only through NEE and
// the delta lobes only through BSDF sampling, MIS both.
#include "support/estimate.h"
#include "support/numerical_integration.h"
#include "support/render.h"

#include <glint/core/math.h>
#include <glint/render/bsdfs.h>
#include <glint/render/fresnel.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace glint::test {
namespace {

constexpr double kTheta = 1.0;  // radians from the plate's normal

// The unit plate z = 0 (normal +z) from distance 5 at kTheta, 2° field of view: 16 × 16 pixels
// on the plate, their view directions within 1° of kTheta.
std::string plate_scene(const std::string& bsdf) {
  const std::string origin = std::to_string(5.0 * std::sin(kTheta)) + ", 0, " + std::to_string(5.0 * std::cos(kTheta));
  return scene_xml("<emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>\n"
                   "<shape type=\"rectangle\">" + bsdf + "</shape>\n",
                   origin, "0, 0, 0", 16, 16, 2.0, 2);
}

glm::vec3 wo_local() { return glm::vec3(float(std::sin(kTheta)), 0.0f, float(std::cos(kTheta))); }

// ∫ f cos θi dωi of the BSDF's smooth lobes at wo_local(), by adaptive quadrature over
// (cos θi, φi); channel c.
double smooth_albedo(const Bsdf& b, int c) {
  return integrate_rectangle(
             [&](glm::dvec2 p) {
               const double s = std::sqrt(std::max(0.0, 1.0 - p.x * p.x));
               const glm::vec3 wi(glm::dvec3(s * std::cos(p.y), s * std::sin(p.y), p.x));
               return double(bsdf_eval(b, wo_local(), wi)[c]) * p.x;
             },
             {0.0, 0.0}, {1.0, 2.0 * kPi}, {.rel_tol = 1e-6, .max_regions = 400000})
      .value;
}

// Each pixel is an independent estimate of the albedo: their mean within 4 standard errors,
// and precise enough to resolve 1%, in every direct mode.
void expect_plate(const std::string& name, const std::string& bsdf, glm::dvec3 reference) {
  const auto scene = load_scene_xml(plate_scene(bsdf));
  for (DirectMode mode : {DirectMode::Mis, DirectMode::LightOnly, DirectMode::BsdfOnly}) {
    const Image img = render_image(*scene, 1024, 5, mode);
    for (int c = 0; c < 3; ++c) {
      MeanEstimator<> px;
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
          ASSERT_TRUE(std::isfinite(img.at(x, y, c))) << name;
          px.add(img.at(x, y, c));
        }
      const Estimate<> e = px.estimate(StderrDivisor::NMinus1);
      EXPECT_NEAR(e.mean, reference[c], 4.0 * e.stderr_ + 1e-5)
          << name << " mode " << int(mode) << " channel " << c << ": " << e.mean << " ± " << e.stderr_;
      EXPECT_LT(4.0 * e.stderr_, 0.01 * reference[c] + 1e-4) << name << " mode " << int(mode) << ": too noisy";
      if (c == 0)
        std::printf("plate %-15s mode %d red %.5f ± %.5f (reference %.5f)\n", name.c_str(), int(mode), e.mean,
                    e.stderr_, reference[c]);
    }
  }
}

const float kEta = 1.5f;  // int_ior 1.5, ext_ior 1 in the scenes

TEST(BsdfPlates, Plastic) {
  const glm::vec3 rho(0.8f, 0.5f, 0.2f);
  const Plastic p = Plastic::make(rho, glm::vec3(0.9f), kEta, false);
  glm::dvec3 ref;
  for (int c = 0; c < 3; ++c) ref[c] = smooth_albedo(Bsdf{p}, c) + 0.9 * fresnel_dielectric(wo_local().z, kEta);
  expect_plate("plastic",
               "<bsdf type=\"plastic\"><rgb name=\"diffuse_reflectance\" value=\"0.8, 0.5, 0.2\"/>"
               "<float name=\"specular_reflectance\" value=\"0.9\"/><float name=\"int_ior\" value=\"1.5\"/>"
               "<float name=\"ext_ior\" value=\"1\"/></bsdf>",
               ref);
}

TEST(BsdfPlates, RoughPlastic) {
  const glm::vec3 rho(0.8f, 0.5f, 0.2f);
  const RoughPlasticTables t = RoughPlasticTables::compute(0.3f, kEta);
  const RoughPlastic p = RoughPlastic::make(rho, glm::vec3(1.0f), true, &t);
  glm::dvec3 ref;
  for (int c = 0; c < 3; ++c) ref[c] = smooth_albedo(Bsdf{p}, c);
  expect_plate("roughplastic",
               "<bsdf type=\"roughplastic\"><rgb name=\"diffuse_reflectance\" value=\"0.8, 0.5, 0.2\"/>"
               "<float name=\"alpha\" value=\"0.3\"/><boolean name=\"nonlinear\" value=\"true\"/>"
               "<float name=\"int_ior\" value=\"1.5\"/><float name=\"ext_ior\" value=\"1\"/></bsdf>",
               ref);
}

// A sheet under uniform light from both sides: R' ks + (1 − R') kt, R' = R + T²R/(1 − R²).
TEST(BsdfPlates, ThinDielectric) {
  const double R1 = fresnel_dielectric(wo_local().z, kEta), T1 = 1.0 - R1;
  const double R = R1 + T1 * T1 * R1 / (1.0 - R1 * R1);
  const glm::dvec3 ref = glm::dvec3(0.8, 0.9, 1.0) * R + glm::dvec3(0.5) * (1.0 - R);
  expect_plate("thindielectric",
               "<bsdf type=\"thindielectric\"><float name=\"int_ior\" value=\"1.5\"/><float name=\"ext_ior\" value=\"1\"/>"
               "<rgb name=\"specular_reflectance\" value=\"0.8, 0.9, 1\"/>"
               "<float name=\"specular_transmittance\" value=\"0.5\"/></bsdf>",
               ref);
}

// 0.7 diffuse + 0.3 (plastic): 0.7 ρ + 0.3 A_plastic.
TEST(BsdfPlates, BlendBsdf) {
  const Plastic p = Plastic::make(glm::vec3(0.1f, 0.6f, 0.3f), glm::vec3(1.0f), kEta, false);
  glm::dvec3 ref;
  const glm::dvec3 rho(0.2, 0.4, 0.9);
  for (int c = 0; c < 3; ++c)
    ref[c] = 0.7 * rho[c] + 0.3 * (smooth_albedo(Bsdf{p}, c) + fresnel_dielectric(wo_local().z, kEta));
  expect_plate("blendbsdf",
               "<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"0.3\"/>"
               "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.2, 0.4, 0.9\"/></bsdf>"
               "<bsdf type=\"plastic\"><rgb name=\"diffuse_reflectance\" value=\"0.1, 0.6, 0.3\"/>"
               "<float name=\"int_ior\" value=\"1.5\"/><float name=\"ext_ior\" value=\"1\"/></bsdf></bsdf>",
               ref);
}

}  // namespace
}  // namespace glint::test
