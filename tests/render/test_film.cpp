// tests/render/test_film.cpp — the pixel filters as sampling distributions (χ² against the
// normalized filter), and the film's per-pixel means.
#include <glint/core/rng.h>
#include <glint/render/film.h>

#include <gtest/gtest.h>

#include <cmath>

#include "support/chi2.h"

namespace glint {
namespace {

// The filter's density per unit area of film offset (normalized over its support).
double pdf_filter(const PixelFilter& f, glm::dvec2 x) {
  switch (f.type) {
    case FilterType::Box:
      return std::abs(x.x) <= 0.5 && std::abs(x.y) <= 0.5 ? 1.0 : 0.0;
    case FilterType::Tent: {
      auto tent = [&](double t) { return std::max(0.0, 1.0 - std::abs(t) / f.radius) / f.radius; };
      return tent(x.x) * tent(x.y);
    }
    case FilterType::Gaussian: {
      if (std::abs(x.x) > f.radius || std::abs(x.y) > f.radius) return 0.0;
      const double s = f.stddev;
      const double z = std::erf(f.radius / (s * std::sqrt(2.0)));  // per-axis truncated mass
      auto g = [&](double t) { return std::exp(-t * t / (2 * s * s)) / (s * std::sqrt(2 * kPi)) / z; };
      return g(x.x) * g(x.y);
    }
  }
  return 0.0;
}

TEST(PixelFilter, SamplesFollowTheFilterChi2) {
  const PixelFilter filters[] = {{FilterType::Box, 0.5f, 0.5f},
                                 {FilterType::Gaussian, 0.5f, 2.0f},
                                 {FilterType::Gaussian, 0.5f, 0.6f},  // truncation bites
                                 {FilterType::Tent, 0.5f, 1.0f},
                                 {FilterType::Tent, 0.5f, 1.5f}};
  for (const PixelFilter& f : filters) {
    Rng rng(17, static_cast<uint64_t>(f.type) * 10 + static_cast<uint64_t>(f.radius * 10));
    const double r = f.type == FilterType::Box ? 0.5 : f.radius;
    test::Chi2Domain dom{{-r, -r}, {r, r}, 24, 24};
    test::Chi2Options opt;
    opt.test_count = 5;
    opt.integrator = test::Chi2Integrator::AdaptiveSimpson;  // tent kinks, truncation edges
    const test::Chi2Result res = test::chi2_test(
        [&](size_t) {
          const glm::vec2 u{rng.next_float(), rng.next_float()};
          return glm::dvec2(f.sample(u, [&] { return glm::vec2(rng.next_float(), rng.next_float()); }));
        },
        200000, [&](glm::dvec2 x) { return pdf_filter(f, x); }, dom, opt);
    EXPECT_TRUE(res.passed) << "filter " << int(f.type) << " radius " << f.radius << "\n" << res.report;
    EXPECT_NEAR(res.pdf_integral, 1.0, 1e-4);
  }
}

TEST(Film, DevelopsPerPixelMeans) {
  Film film(3, 4, 2, 2);
  film.add(0, 0, glm::dvec3(2.0, 4.0, 6.0), 2);
  film.add(0, 0, glm::dvec3(1.0, 1.0, 1.0), 1);
  film.add(1, 1, glm::dvec3(0.5), 1);
  EXPECT_EQ(film.min_count(), 0u);  // two pixels have no sample
  const Image img = film.develop();
  EXPECT_FLOAT_EQ(img.at(0, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(img.at(0, 0, 1), 5.0f / 3.0f);
  EXPECT_FLOAT_EQ(img.at(1, 1, 2), 0.5f);
  EXPECT_FLOAT_EQ(img.at(1, 0, 0), 0.0f);
  EXPECT_EQ(film.x0(), 3);
  EXPECT_EQ(film.y0(), 4);
}

}  // namespace
}  // namespace glint
