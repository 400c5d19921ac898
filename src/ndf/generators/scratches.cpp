// Scratches: random line segments, each a V-shaped groove of width `feature` whose
// cross-section slope is ±strength_i (strength × U[0.5, 1.5]), tapering to 0 over the
// last 15% of the segment at both ends. Overlapping grooves superpose (heights add, so
// slopes sum): linear, hence exactly box-filtered and independent of drawing order.
//
// Parallel and deterministic: segments are binned into fixed 64×64 tiles (with the
// periodic copy they need there: segments wrap around the map edges), then each tile is
// rasterized by one task, its segments in index order.
#include "generator_kinds.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <vector>

namespace glint::gen {
namespace {

constexpr int kTile = 64;
constexpr float kMaxSlope = 50.0f;  // |slope| cap where many grooves overlap

struct Segment {
  glm::dvec2 p0;    // start, unwrapped (the centre lies in [0, size)²)
  glm::dvec2 dir;   // unit direction
  double length;
  double strength;  // slope magnitude on either flank of the V
};

// A segment's copy in one tile: add `shift` (multiples of size) to its coordinates.
struct BinEntry {
  uint32_t segment;
  float shift_x, shift_y;
};

Segment draw_segment(const GeneratorSpec& spec, uint64_t key, double dominant, uint32_t i) {
  Rng rng = feature_rng(key, i);
  const double size = spec.size;
  const glm::dvec2 centre(rng.next_double() * size, rng.next_double() * size);
  double theta;
  if (rng.next_double() < 0.6) {  // the dominant family, std. dev. 0.15 rad (~9°)
    theta = dominant + 0.15 * gaussian_pair(rng).a;
  } else {
    theta = rng.next_double() * kPi;
  }
  // Log-uniform lengths: many short scratches, a few long ones.
  double length = size * std::exp(std::log(0.01) + std::log(25.0) * rng.next_double());
  length = std::clamp(length, std::min(2.0, size / 2), size / 2);
  const double strength = spec.strength * (0.5 + rng.next_double());
  const glm::dvec2 dir(std::cos(theta), std::sin(theta));
  return {centre - 0.5 * length * dir, dir, length, strength};
}

// Calls emit(tile_index, shift) for every tile that a texel within `radius` of the
// segment (in the periodic map) can lie in, once per periodic copy.
template <class Emit>
void for_each_tile(const Segment& s, double radius, int size, int tiles, Emit emit) {
  const glm::dvec2 p0 = s.p0, p1 = s.p0 + s.length * s.dir;
  const double y_min = std::min(p0.y, p1.y) - radius, y_max = std::max(p0.y, p1.y) + radius;
  const auto n = double(size);
  for (int ky = int(std::floor(y_min / n)); ky * n <= y_max; ++ky) {
    const double lo_y = std::max(y_min - ky * n, 0.0), hi_y = std::min(y_max - ky * n, n);
    if (lo_y >= hi_y) continue;
    const int ty0 = int(lo_y) / kTile, ty1 = std::min(int(hi_y) / kTile, tiles - 1);
    for (int ty = ty0; ty <= ty1; ++ty) {
      // The part of the segment whose band meets this tile row (unwrapped y range).
      const double band0 = ky * n + ty * kTile - radius;
      const double band1 = ky * n + std::min((ty + 1) * kTile, size) + radius;
      double t0 = 0, t1 = 1;
      const double dy = p1.y - p0.y;
      if (std::abs(dy) > 1e-12) {
        double a = (band0 - p0.y) / dy, b = (band1 - p0.y) / dy;
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1) continue;
      } else if (p0.y < band0 || p0.y > band1) {
        continue;
      }
      const double xa = p0.x + t0 * (p1.x - p0.x), xb = p0.x + t1 * (p1.x - p0.x);
      const double x_min = std::min(xa, xb) - radius, x_max = std::max(xa, xb) + radius;
      for (int kx = int(std::floor(x_min / n)); kx * n <= x_max; ++kx) {
        const double lo_x = std::max(x_min - kx * n, 0.0), hi_x = std::min(x_max - kx * n, n);
        if (lo_x >= hi_x) continue;
        const int tx0 = int(lo_x) / kTile, tx1 = std::min(int(hi_x) / kTile, tiles - 1);
        for (int tx = tx0; tx <= tx1; ++tx)
          emit(ty * tiles + tx, glm::vec2(float(-kx * n), float(-ky * n)));
      }
    }
  }
}

// The groove profile across the scratch: f(d) = sign(d) on |d| < h, 0 outside (slope
// in units of the strength, d the signed distance from the centre line). G is its second
// antiderivative (odd): g(u) = u²/2 for u <= h, h u - h²/2 beyond.
double profile_g2(double d, double h) {
  const double u = std::abs(d);
  const double g = u <= h ? 0.5 * u * u : h * u - 0.5 * h * h;
  return d < 0 ? -g : g;
}
double profile_g1(double d, double h) { return std::min(std::abs(d), h); }

// Mean of f over a unit texel centred at distance d: the square projects onto the normal
// n as the sum of two uniforms of widths a = |n.x| and b = |n.y|, so the mean is f
// convolved with two boxes — a second difference of G (exact for a straight groove).
double filtered_profile(double d, double h, double a, double b) {
  if (std::min(a, b) < 1e-3) {
    const double w = std::max(a, b);
    return (profile_g1(d + w / 2, h) - profile_g1(d - w / 2, h)) / w;
  }
  const double p = (a + b) / 2, q = (a - b) / 2;
  return (profile_g2(d + p, h) - profile_g2(d + q, h) - profile_g2(d - q, h) +
          profile_g2(d - p, h)) /
         (a * b);
}

// Along the segment: box-filtered coverage of [0, L] (footprint width w) times the taper.
double along_weight(double s, double length, double w) {
  const double cover = (std::clamp(s + w / 2, 0.0, length) - std::clamp(s - w / 2, 0.0, length)) / w;
  const double taper = std::clamp(std::min(s, length - s) / (0.15 * length), 0.0, 1.0);
  return cover * taper;
}

// [lo, hi] ∩ {x : |c + k x| <= r}, for the texel-centre coordinate x.
void clip_slab(double c, double k, double r, double& lo, double& hi) {
  if (std::abs(k) < 1e-12) {
    if (std::abs(c) > r) hi = lo - 1;
    return;
  }
  double a = (-r - c) / k, b = (r - c) / k;
  if (a > b) std::swap(a, b);
  lo = std::max(lo, a);
  hi = std::min(hi, b);
}

void rasterize(const Segment& seg, glm::dvec2 shift, double half_width, int x0, int y0, int x1,
               int y1, int size, float* sx, float* sy) {
  const glm::dvec2 p0 = seg.p0 + shift;
  const glm::dvec2 nrm(-seg.dir.y, seg.dir.x);
  const double a = std::abs(nrm.x), b = std::abs(nrm.y);  // texel widths across and along
  const double across_r = half_width + (a + b) / 2;
  const double along_w = std::abs(seg.dir.x) + std::abs(seg.dir.y);
  const double mid = seg.length / 2, along_r = mid + along_w / 2;

  const double cy0 = std::max(double(y0), std::min(p0.y, p0.y + seg.length * seg.dir.y) - across_r - along_w);
  const double cy1 = std::min(double(y1), std::max(p0.y, p0.y + seg.length * seg.dir.y) + across_r + along_w);
  for (int y = std::max(y0, int(std::floor(cy0 - 0.5))); y < y1 && y <= int(cy1); ++y) {
    const double yc = y + 0.5 - p0.y;
    // Texel centres x + ½ with |d| <= across_r and |s - L/2| <= along_r.
    double lo = x0 + 0.5, hi = x1 - 0.5;
    clip_slab(yc * nrm.y - p0.x * nrm.x, nrm.x, across_r, lo, hi);
    clip_slab(yc * seg.dir.y - p0.x * seg.dir.x - mid, seg.dir.x, along_r, lo, hi);
    if (lo > hi) continue;
    const int xa = std::max(x0, int(std::ceil(lo - 0.5))), xb = std::min(x1 - 1, int(std::floor(hi - 0.5)));
    for (int x = xa; x <= xb; ++x) {
      const double xc = x + 0.5 - p0.x;
      const double d = xc * nrm.x + yc * nrm.y;
      const double s = xc * seg.dir.x + yc * seg.dir.y;
      const double v = seg.strength * along_weight(s, seg.length, along_w) *
                       filtered_profile(d, half_width, a, b);
      if (v == 0.0) continue;
      const size_t i = size_t(y) * size_t(size) + size_t(x);
      sx[i] += float(v * nrm.x);
      sy[i] += float(v * nrm.y);
    }
  }
}

}  // namespace

void generate_scratches(const GeneratorSpec& spec, NormalMap& map) {
  const int size = spec.size;
  const uint64_t key = family_key(spec.seed, 0x5c7a7c4);
  Rng global = feature_rng(key, ~0ULL);
  const double dominant = global.next_double() * kPi;
  const double half_width = spec.feature / 2;

  std::vector<Segment> segments(size_t(spec.count));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, segments.size()), [&](const auto& r) {
    for (size_t i = r.begin(); i < r.end(); ++i)
      segments[i] = draw_segment(spec, key, dominant, uint32_t(i));
  });

  // Bin into tiles (CSR: count, prefix sum, fill) in segment order, so each tile's list is
  // sorted by segment index whatever the thread count.
  const int tiles = (size + kTile - 1) / kTile;
  const double radius = half_width + 2.0;  // the filter reaches < 1.5 texels further
  std::vector<size_t> start(size_t(tiles) * tiles + 1, 0);
  for (const Segment& s : segments)
    for_each_tile(s, radius, size, tiles, [&](int t, glm::vec2) { ++start[size_t(t) + 1]; });
  for (size_t t = 1; t < start.size(); ++t) start[t] += start[t - 1];
  std::vector<BinEntry> bins(start.back());
  std::vector<size_t> fill(start.begin(), start.end() - 1);
  for (size_t i = 0; i < segments.size(); ++i)
    for_each_tile(segments[i], radius, size, tiles, [&](int t, glm::vec2 shift) {
      bins[fill[size_t(t)]++] = {uint32_t(i), shift.x, shift.y};
    });

  float* sx = map.slopes_x();
  float* sy = map.slopes_y();
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles * tiles), [&](const auto& r) {
    for (int t = r.begin(); t < r.end(); ++t) {
      const int tx = t % tiles, ty = t / tiles;
      const int x0 = tx * kTile, y0 = ty * kTile;
      const int x1 = std::min(x0 + kTile, size), y1 = std::min(y0 + kTile, size);
      for (size_t e = start[size_t(t)]; e < start[size_t(t) + 1]; ++e) {
        const BinEntry& b = bins[e];
        rasterize(segments[b.segment], glm::dvec2(b.shift_x, b.shift_y), half_width, x0, y0, x1,
                  y1, size, sx, sy);
      }
      // Safety net for pathological overlap (huge count, width and strength together).
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const size_t i = size_t(y) * size_t(size) + size_t(x);
          const float m = std::hypot(sx[i], sy[i]);
          if (m > kMaxSlope) {
            sx[i] *= kMaxSlope / m;
            sy[i] *= kMaxSlope / m;
          }
        }
    }
  });
}

}  // namespace glint::gen
