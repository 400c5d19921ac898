// Summaries and previews of normal maps: slope magnitude statistics, (n + 1) / 2 colours.
#include <glint/ndf/normal_map_tools.h>
#include <glint/ndf/slope.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

namespace glint {

SlopeStats slope_stats(const NormalMap& map) {
  const float* sx = map.slopes_x();
  const float* sy = map.slopes_y();
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, map.texel_count()), SlopeStats{},
      [&](const tbb::blocked_range<size_t>& r, SlopeStats acc) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
          const double m = std::hypot(double(sx[i]), double(sy[i]));
          acc.sum += m;
          acc.max = std::max(acc.max, m);
        }
        return acc;
      },
      [](SlopeStats a, const SlopeStats& b) {
        a.sum += b.sum;
        a.max = std::max(a.max, b.max);
        return a;
      });
}

// The (n + 1) / 2 colour encoding of 8-bit normal maps.
Image normal_colours(const NormalMap& map) {
  Image image;
  image.width = map.width();
  image.height = map.height();
  image.channels = 3;
  image.pixels.resize(map.texel_count() * 3);
  tbb::parallel_for(tbb::blocked_range<int>(0, map.height()), [&](const auto& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < map.width(); ++x) {
        const glm::vec3 n = slope_to_normal(map.slope_at(x, y));
        for (int c = 0; c < 3; ++c) image.at(x, y, c) = 0.5f * (n[c] + 1.0f);
      }
  });
  return image;
}

}  // namespace glint
