// test_camera.cpp — the perspective camera: Mitsuba's axes, fov_axis, projection, differentials.
#include <glint/render/camera.h>

#include "support/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace glint {
namespace {

using test::lookat;

float angle_between(glm::vec3 a, glm::vec3 b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f));
}

constexpr float kDeg = 3.14159265358979f / 180.0f;

const glm::vec3 kOrigin{1.0f, 2.0f, 3.0f}, kTarget{4.0f, -1.0f, 5.0f}, kUp{0.0f, 1.0f, 0.0f};

PerspectiveCamera make_camera(FovAxis axis = FovAxis::X, int w = 320, int h = 200) {
  return PerspectiveCamera(45.0, axis, w, h, 0.1, 100.0, lookat(kOrigin, kTarget, kUp));
}

TEST(PerspectiveCamera, CentreRayIsViewDirection) {
  const PerspectiveCamera cam = make_camera();
  const RayDifferential rd = cam.generate_ray({160.0f, 100.0f});
  EXPECT_NEAR(glm::length(rd.ray.d - glm::normalize(kTarget - kOrigin)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(rd.ray.o - kOrigin), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(rd.ray.d), 1.0f, 1e-6f);
  EXPECT_NEAR(rd.ray.tmin, 0.1f, 1e-6f);  // on the axis the near plane is at distance near
  EXPECT_NEAR(rd.ray.tmax, 100.0f, 1e-3f);
}

TEST(PerspectiveCamera, LookatOrientation) {
  const PerspectiveCamera cam = make_camera();
  const glm::vec2 c = cam.project(kTarget);
  EXPECT_NEAR(c.x, 160.0f, 1e-3f);
  EXPECT_NEAR(c.y, 100.0f, 1e-3f);
  const glm::vec3 dir = glm::normalize(kTarget - kOrigin);
  const glm::vec3 right = glm::normalize(glm::cross(dir, kUp));
  const glm::vec2 r = cam.project(kTarget + 0.3f * right);
  EXPECT_GT(r.x, 170.0f);  // to the camera's right: right of the centre
  EXPECT_NEAR(r.y, 100.0f, 1e-3f);
  const glm::vec3 up = glm::cross(right, dir);
  const glm::vec2 u = cam.project(kTarget + 0.3f * up);
  EXPECT_LT(u.y, 90.0f);  // up in the world: up in the image (film y points down)
  EXPECT_NEAR(u.x, 160.0f, 1e-3f);
}

TEST(PerspectiveCamera, FovAlongEachAxis) {
  const float half = 22.5f * kDeg;
  const glm::vec3 axis = glm::normalize(kTarget - kOrigin);
  {
    const PerspectiveCamera cam = make_camera(FovAxis::X);
    EXPECT_NEAR(angle_between(cam.generate_ray({0.0f, 100.0f}).ray.d, axis), half, 1e-5f);
    EXPECT_NEAR(angle_between(cam.generate_ray({320.0f, 100.0f}).ray.d, axis), half, 1e-5f);
  }
  for (FovAxis a : {FovAxis::Y, FovAxis::Smaller}) {  // aspect > 1: smaller is y
    const PerspectiveCamera cam = make_camera(a);
    EXPECT_NEAR(angle_between(cam.generate_ray({160.0f, 0.0f}).ray.d, axis), half, 1e-5f);
    EXPECT_NEAR(angle_between(cam.generate_ray({160.0f, 200.0f}).ray.d, axis), half, 1e-5f);
  }
  {
    const PerspectiveCamera cam = make_camera(FovAxis::Larger);
    EXPECT_NEAR(angle_between(cam.generate_ray({0.0f, 100.0f}).ray.d, axis), half, 1e-5f);
  }
  {
    const PerspectiveCamera tall = make_camera(FovAxis::Smaller, 200, 320);  // smaller is x
    EXPECT_NEAR(angle_between(tall.generate_ray({0.0f, 160.0f}).ray.d, axis), half, 1e-5f);
  }
  {
    const PerspectiveCamera cam = make_camera(FovAxis::Diagonal);
    EXPECT_NEAR(angle_between(cam.generate_ray({0.0f, 0.0f}).ray.d, axis), half, 1e-5f);
    EXPECT_NEAR(angle_between(cam.generate_ray({320.0f, 200.0f}).ray.d, axis), half, 1e-5f);
  }
}

TEST(PerspectiveCamera, ProjectInvertsGenerateRay) {
  const PerspectiveCamera cam = make_camera();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(0.0f, 320.0f), uy(0.0f, 200.0f), ut(0.5f, 50.0f);
  for (int i = 0; i < 200; ++i) {
    const glm::vec2 f{ux(rng), uy(rng)};
    const glm::vec2 g = cam.project(cam.generate_ray(f).ray.at(ut(rng)));
    EXPECT_NEAR(g.x, f.x, 2e-3f);
    EXPECT_NEAR(g.y, f.y, 2e-3f);
  }
}

TEST(PerspectiveCamera, NearClipIsAPlane) {
  const PerspectiveCamera cam = make_camera();
  const glm::vec3 axis = glm::normalize(kTarget - kOrigin);
  for (glm::vec2 f : {glm::vec2(0.0f, 0.0f), glm::vec2(300.0f, 20.0f), glm::vec2(10.0f, 190.0f)}) {
    const Ray r = cam.generate_ray(f).ray;
    EXPECT_NEAR(glm::dot(r.at(r.tmin) - kOrigin, axis), 0.1f, 1e-6f);
    EXPECT_NEAR(glm::dot(r.at(r.tmax) - kOrigin, axis), 100.0f, 1e-3f);
  }
}

TEST(PerspectiveCamera, DifferentialsMatchFiniteDifferences) {
  const PerspectiveCamera cam = make_camera(FovAxis::X, 64, 48);  // big pixels: a hard case
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> ux(0.0f, 64.0f), uy(0.0f, 48.0f);
  for (int i = 0; i < 100; ++i) {
    const glm::vec2 f{ux(rng), uy(rng)};
    const RayDifferential rd = cam.generate_ray(f);
    ASSERT_TRUE(rd.has_differentials);
    EXPECT_EQ(rd.rx_o, rd.ray.o);
    EXPECT_EQ(rd.ry_o, rd.ray.o);
    const glm::vec3 fdx = cam.generate_ray(f + glm::vec2(0.5f, 0.0f)).ray.d -
                          cam.generate_ray(f - glm::vec2(0.5f, 0.0f)).ray.d;
    const glm::vec3 fdy = cam.generate_ray(f + glm::vec2(0.0f, 0.5f)).ray.d -
                          cam.generate_ray(f - glm::vec2(0.0f, 0.5f)).ray.d;
    EXPECT_LT(glm::length(rd.rx_d - rd.ray.d - fdx), 2e-2f * glm::length(fdx));
    EXPECT_LT(glm::length(rd.ry_d - rd.ray.d - fdy), 2e-2f * glm::length(fdy));
    // Offset rays are exactly the rays one pixel over.
    EXPECT_LT(glm::length(rd.rx_d - cam.generate_ray(f + glm::vec2(1.0f, 0.0f)).ray.d), 1e-6f);
  }
}

TEST(PerspectiveCamera, FromDesc) {
  SensorDesc s;
  s.fov = 30.0;
  s.fov_axis = FovAxis::Y;
  s.width = 100;
  s.height = 50;
  s.to_world = lookat(kOrigin, kTarget, kUp);
  const PerspectiveCamera cam = PerspectiveCamera::from_desc(s);
  EXPECT_NEAR(cam.fov_x_deg(), fov_x_degrees(30.0, FovAxis::Y, 2.0), 1e-9);
  EXPECT_NEAR(fov_x_degrees(30.0, FovAxis::Y, 2.0),
              2.0 * std::atan(2.0 * std::tan(15.0 * kPi / 180.0)) * 180.0 / kPi, 1e-9);
  EXPECT_EQ(cam.width(), 100);
  EXPECT_EQ(cam.height(), 50);
}

}  // namespace
}  // namespace glint
