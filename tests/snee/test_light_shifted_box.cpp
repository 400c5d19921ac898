// tests/snee/test_light_shifted_box.cpp — the fit of a caustic footprint's motion with the
// light point (snee/light_shifted_box.h): it recovers a planted linear motion, its residual
// box holds every ray it was fitted to, and a flat light (no spread along its normal) or too
// few rays fall back to no test.
#include <glint/core/rng.h>
#include <glint/snee/light_shifted_box.h>

#include <gtest/gtest.h>

#include <vector>

namespace glint {
namespace {

TEST(LightShiftedBox, RecoversAPlantedMotion) {
  // Landing points a + M0 (p_l − c) + e, e uniform in ±0.01: the footprint of one light point.
  const glm::mat3 M0(glm::vec3(-0.6f, 0.1f, 0.0f), glm::vec3(0.05f, -0.7f, 0.0f), glm::vec3(0.2f, 0.3f, 0.0f));
  const glm::vec3 a(1.0f, 2.0f, -1.5f), centre(3.0f, -1.0f, 10.0f);
  Rng rng(5);
  std::vector<glm::vec3> lights, hits;
  for (int i = 0; i < 500; ++i) {
    const glm::vec3 p_l = centre + 0.5f * glm::vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f);
    const glm::vec3 e = 0.02f * glm::vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, 0.0f);
    lights.push_back(p_l);
    hits.push_back(a + M0 * (p_l - centre) + e);
  }
  const LightShiftedBox box = fit_light_shifted_box(lights.data(), hits.data(), hits.size(), 0.05f, 1e-4f);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(box.shift[c][r], M0[c][r], 0.01f) << c << "," << r;
  for (size_t i = 0; i < hits.size(); ++i) ASSERT_TRUE(box.contains(hits[i], lights[i])) << i;
  // The residual box is the footprint (0.02 wide, padded), not the blur of the light (0.35).
  EXPECT_LT(box.upper.x - box.lower.x, 0.03f);
  EXPECT_LT(box.upper.y - box.lower.y, 0.03f);
  // A landing point off the shifted footprint is not reached from that light point.
  EXPECT_FALSE(box.contains(hits[0] + glm::vec3(0.05f, 0.0f, 0.0f), lights[0]));
}

TEST(LightShiftedBox, FlatLightsAndFewRays) {
  // A panel light in z = 5: no spread along z, the fit stays finite and holds its rays.
  Rng rng(9);
  std::vector<glm::vec3> lights, hits;
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 p_l(rng.next_float(), rng.next_float(), 5.0f);
    lights.push_back(p_l);
    hits.push_back(glm::vec3(-0.3f * p_l.x, -0.3f * p_l.y, 0.0f) + 0.01f * glm::vec3(rng.next_float(), rng.next_float(), 0.0f));
  }
  const LightShiftedBox box = fit_light_shifted_box(lights.data(), hits.data(), hits.size(), 0.05f, 1e-4f);
  for (size_t i = 0; i < hits.size(); ++i) ASSERT_TRUE(box.contains(hits[i], lights[i])) << i;
  EXPECT_NEAR(box.shift[0][0], -0.3f, 0.01f);
  // Fewer than 16 rays: no residual test at all.
  const LightShiftedBox none = fit_light_shifted_box(lights.data(), hits.data(), 10, 0.05f, 1e-4f);
  EXPECT_TRUE(none.contains(glm::vec3(1e6f), lights[0]));
}

}  // namespace
}  // namespace glint
