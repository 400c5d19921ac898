// Pictures of P̄ over a window of half-vector slopes, and their colour-mapped previews.
#include <glint/core/rng.h>
#include <glint/ndf/ndf_image.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>

namespace glint {
namespace {

// A perceptual dark-to-bright colour map (black, violet, red-orange, yellow, white).
glm::vec3 colour_map(float x) {
  static const glm::vec3 stops[] = {{0.0f, 0.0f, 0.02f}, {0.32f, 0.06f, 0.45f},
                                    {0.85f, 0.25f, 0.2f}, {0.99f, 0.75f, 0.1f},
                                    {1.0f, 1.0f, 0.92f}};
  x = std::clamp(x, 0.0f, 1.0f) * 4.0f;
  int i = std::min(int(x), 3);
  return glm::mix(stops[i], stops[i + 1], x - float(i));
}

// Window: centred on the footprint's mean slope unless given, wide enough for its slopes.
void fit_window(const NormalMap& map, const FootprintKernel& kernel, glm::dvec2 alpha, glm::dvec2& centre,
                double& half) {
  glm::dvec2 lo(1e30), hi(-1e30);
  for (int64_t j = kernel.cell_lo().y; j <= kernel.cell_hi().y; ++j)
    for (int64_t i = kernel.cell_lo().x; i <= kernel.cell_hi().x; ++i) {
      glm::dvec2 s(map.slope_at(int(wrap_mod<int64_t>(i, map.width())), int(wrap_mod<int64_t>(j, map.height()))));
      lo = glm::min(lo, s);
      hi = glm::max(hi, s);
    }
  centre = 0.5 * (lo + hi);
  half = 0.5 * std::max(hi.x - lo.x, hi.y - lo.y) * 1.1 + 4.0 * std::max(alpha.x, alpha.y) + 1e-3;
}

}  // namespace

NdfImage render_ndf_image(const NormalMap& map, const SlopeTree& tree, const NdfImageSettings& o,
                          const std::function<void()>& row_done) {
  NdfQuery q;
  q.footprint = Footprint::isotropic_texels(o.uv, o.sigma, map.width(), map.height());
  q.alpha = o.alpha;
  q.mode = o.mode;
  q.dhalf_duv = glm::dmat2(o.dhalf * map.width(), 0.0, 0.0, o.dhalf * map.height());
  FootprintKernel kernel(q.footprint, map.width(), map.height());

  NdfImage out;
  out.cell_count = kernel.cell_count();
  out.clamped = kernel.was_clamped();
  glm::dvec2 centre = o.window_centre;
  double half = o.window;
  if (half == 0.0) fit_window(map, kernel, o.alpha, centre, half);
  out.centre = centre;
  out.half = half;

  Image& img = out.image;
  img.width = img.height = o.size;
  img.channels = 1;
  img.pixels.assign(size_t(o.size) * o.size, 0.0f);
  std::atomic<uint64_t> nodes{0}, tested{0}, integrated{0};
  auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(tbb::blocked_range<int>(0, o.size), [&](const tbb::blocked_range<int>& r) {
    uint64_t n = 0, t = 0, ig = 0;
    for (int y = r.begin(); y < r.end(); ++y) {
      Rng rng(o.seed, uint64_t(y));
      for (int x = 0; x < o.size; ++x) {
        NdfQuery pq = q;
        // Row 0 at the top = largest slope y.
        pq.half_slope = centre + half * glm::dvec2(2.0 * (x + 0.5) / o.size - 1.0,
                                                   1.0 - 2.0 * (y + 0.5) / o.size);
        pq.residual_u = {rng.next_double(), rng.next_double(), rng.next_double()};
        NdfResult res = evaluate_ndf(tree, kernel, pq);
        img.pixels[size_t(y) * o.size + x] = float(res.value);
        n += res.stats.nodes_visited;
        t += res.stats.triangles_tested;
        ig += res.stats.triangles_integrated;
      }
      if (row_done) row_done();
    }
    nodes += n;
    tested += t;
    integrated += ig;
  });
  out.query_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.nodes_visited = nodes;
  out.triangles_tested = tested;
  out.triangles_integrated = integrated;

  double pixel_area = sqr(2.0 * half / o.size);
  for (float v : img.pixels) {
    out.integral += double(v) * pixel_area;
    out.peak = std::max(out.peak, v);
  }
  return out;
}

Image ndf_preview(const Image& ndf, float peak, bool log_scale) {
  Image png;
  png.width = ndf.width;
  png.height = ndf.height;
  png.channels = 3;
  png.pixels.resize(ndf.pixels.size() * 3);
  for (size_t i = 0; i < ndf.pixels.size(); ++i) {
    float v = peak > 0 ? ndf.pixels[i] / peak : 0.0f;
    if (log_scale) v = ndf.pixels[i] > 0 ? std::max(0.0f, 1.0f + std::log10(v) / 4.0f) : 0.0f;
    glm::vec3 c = colour_map(log_scale ? v : std::sqrt(v));
    for (int ch = 0; ch < 3; ++ch) png.pixels[i * 3 + ch] = c[ch];
  }
  return png;
}

}  // namespace glint
