// The NDF image (ndf_image.h): its pixels are NDF queries at the documented half-vector
// slopes, the fitted window holds the density's mass, and the preview's colour scale.
#include "../support/generated_map.h"
#include <glint/ndf/ndf_image.h>
#include <glint/ndf/normal_map_tools.h>

#include <gtest/gtest.h>

#include <atomic>

namespace glint {
namespace {

using test::make_map;

TEST(NdfImage, PixelsAreQueriesAtTheWindowSlopes) {
  const auto g = make_map(NormalMapKind::Bumps, 64, 3);
  NdfImageSettings s;
  s.uv = {0.3, 0.6};
  s.sigma = 4.0;
  s.alpha = {0.05, 0.08};
  s.mode = NdfMode::Conservative;  // no residual: each pixel is deterministic
  s.size = 12;
  s.window = 0.4;
  s.window_centre = {0.05, -0.02};
  std::atomic<int> rows{0};
  const NdfImage img = render_ndf_image(*g.map, *g.tree, s, [&] { ++rows; });
  EXPECT_EQ(rows.load(), s.size);
  ASSERT_EQ(img.image.width, s.size);
  ASSERT_EQ(img.image.height, s.size);
  ASSERT_EQ(img.image.channels, 1);
  EXPECT_EQ(img.centre, s.window_centre);
  EXPECT_EQ(img.half, s.window);

  NdfQuery q;
  q.footprint = Footprint::isotropic_texels(s.uv, s.sigma, g.map->width(), g.map->height());
  q.alpha = s.alpha;
  q.mode = s.mode;
  float peak = 0.0f;
  for (int y = 0; y < s.size; ++y)
    for (int x = 0; x < s.size; ++x) {
      // Row 0 at the top = largest slope y.
      q.half_slope = s.window_centre + s.window * glm::dvec2(2.0 * (x + 0.5) / s.size - 1.0,
                                                             1.0 - 2.0 * (y + 0.5) / s.size);
      const float v = float(evaluate_ndf(*g.tree, q).value);
      EXPECT_EQ(img.image.at(x, y, 0), v) << x << ", " << y;
      peak = std::max(peak, v);
    }
  EXPECT_EQ(img.peak, peak);
  EXPECT_GT(img.peak, 0.0f);
}

TEST(NdfImage, FittedWindowHoldsTheMassAndIsDeterministic) {
  const auto g = make_map(NormalMapKind::Bumps, 64, 5);
  NdfImageSettings s;
  s.sigma = 3.0;
  s.alpha = glm::dvec2(0.05);
  s.size = 96;
  const NdfImage a = render_ndf_image(*g.map, *g.tree, s);
  EXPECT_GT(a.half, 4.0 * 0.05);
  EXPECT_NEAR(a.integral, 1.0, 0.05);  // ∫ P̄ dh~ = 1, minus GGX's tail outside the window
  EXPECT_GT(a.nodes_visited, 0u);
  EXPECT_GT(a.triangles_integrated, 0u);
  const NdfImage b = render_ndf_image(*g.map, *g.tree, s);  // residual from Rng(seed, row)
  EXPECT_EQ(a.image.pixels, b.image.pixels);
}

TEST(NdfImage, PreviewColourScale) {
  Image ndf;
  ndf.width = 3;
  ndf.height = 1;
  ndf.channels = 1;
  ndf.pixels = {0.0f, 2.0f, 8.0f};
  const Image p = ndf_preview(ndf, 8.0f, false);
  ASSERT_EQ(p.channels, 3);
  ASSERT_EQ(p.width, 3);
  EXPECT_EQ(p.at(0, 0, 0), 0.0f);  // black
  EXPECT_FLOAT_EQ(p.at(2, 0, 0), 1.0f);  // the peak is white-yellow (1, 1, 0.92)
  EXPECT_FLOAT_EQ(p.at(2, 0, 2), 0.92f);
  const Image l = ndf_preview(ndf, 8.0f, true);
  EXPECT_FLOAT_EQ(l.at(2, 0, 1), 1.0f);
  EXPECT_EQ(l.at(0, 0, 0), 0.0f);
}

TEST(NormalMapTools, FlatMap) {
  const auto g = make_map(NormalMapKind::Flat, 16, 1);
  const SlopeStats st = slope_stats(*g.map);
  EXPECT_EQ(st.sum, 0.0);
  EXPECT_EQ(st.max, 0.0);
  const Image c = normal_colours(*g.map);
  ASSERT_EQ(c.channels, 3);
  EXPECT_EQ(c.width, 16);
  EXPECT_FLOAT_EQ(c.at(5, 7, 0), 0.5f);
  EXPECT_FLOAT_EQ(c.at(5, 7, 1), 0.5f);
  EXPECT_FLOAT_EQ(c.at(5, 7, 2), 1.0f);
}

}  // namespace
}  // namespace glint
