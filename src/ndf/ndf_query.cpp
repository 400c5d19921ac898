// Filtered NDF queries: tree traversal, per-triangle tests and contributions, residual,
// sampling (docs/method.md §5; paper §5.2–5.5).
#include <glint/ndf/ndf_query.h>

#include "ndf/ndf_counters.h"
#include <glint/ndf/slope.h>
#include <glint/ndf/disc_coverage.h>
#include <glint/ndf/smooth_solve.h>
#include <glint/ndf/triangle_integral.h>
#include <glint/ndf/triangle_sampling.h>

#include <algorithm>
#include <cmath>

namespace glint {

const char* to_string(NdfMode mode) {
  switch (mode) {
    case NdfMode::Rough: return "rough";
    case NdfMode::Conservative: return "conservative";
    case NdfMode::Smooth: return "smooth";
    case NdfMode::BruteForce: return "brute";
  }
  return "?";
}

bool parse_ndf_mode(std::string_view name, NdfMode* mode) {
  for (NdfMode m : {NdfMode::Rough, NdfMode::Conservative, NdfMode::Smooth, NdfMode::BruteForce})
    if (name == to_string(m)) {
      *mode = m;
      return true;
    }
  return false;
}

namespace {

constexpr double kTexelTriangleArea = 0.5;

// How a triangle is tested and what it contributes (Ellipse: a smooth map under an area
// light, NdfQuery::light_ellipse).
enum class Test { Clamp, Solve, All, Ellipse };

// Everything a traversal needs, in texel coordinates. The slope triangle of texel
// triangle (t0, t1, t2) is s_j = g(t_j) − n~(t_j) with g(t) = h~_c + A (t − c) (Eq. 23–24).
struct Geometry {
  const NormalMap* map;
  const FootprintKernel* kernel;
  glm::dvec2 g_centre;  // h~_c
  glm::dmat2 A;         // ∂(h~ − n~_s)/∂t per texel
  glm::dvec2 centre;    // c (texel coordinates)
  glm::dvec2 alpha, inv_alpha;
  Test test;
  double radius2 = 0.0;  // clamp radius² in unit-roughness (u) space
  glm::dmat2 ellipse{0.0};         // Ellipse: NdfQuery::light_ellipse
  glm::dvec2 region_lo{0.0}, region_hi{0.0};  // Ellipse: the light region's bounding box
  int polygon_count = 0;                      // Ellipse: NdfQuery::light_polygon
  glm::dvec2 polygon[NdfQuery::kMaxLightPolygon]{};
  bool no_tree = false;

  glm::dvec2 g(glm::dvec2 t) const { return g_centre + A * (t - centre); }
};

}  // namespace

double clamp_radius(NdfMode mode) { return mode == NdfMode::Conservative ? kClampRadius999 : kClampRadius95; }

glm::dmat2 texel_gradient(const NdfQuery& q, int width, int height) {
  const glm::dmat2 d = q.dhalf_duv - q.dnormal_duv;
  return glm::dmat2(d[0] / double(width), d[1] / double(height));
}

namespace {

Geometry make_geometry(const SlopeTree& tree, const FootprintKernel& kernel, const NdfQuery& q) {
  const NormalMap& map = tree.map();
  Geometry geo{};
  geo.map = &map;
  geo.kernel = &kernel;
  geo.g_centre = q.half_slope;
  geo.A = texel_gradient(q, map.width(), map.height());
  geo.centre = kernel.centre();
  geo.alpha = q.alpha;
  bool smooth = !(q.alpha.x > 0.0 && q.alpha.y > 0.0);
  geo.inv_alpha = smooth ? glm::dvec2(0.0) : 1.0 / q.alpha;
  geo.no_tree = q.no_tree || q.mode == NdfMode::BruteForce;  // the reference never prunes
  const bool ellipse = q.light_ellipse[0] != glm::dvec2(0.0) || q.light_ellipse[1] != glm::dvec2(0.0);
  if (smooth && q.light_polygon_count >= 3) {
    geo.test = Test::Ellipse;
    geo.polygon_count = std::min(q.light_polygon_count, NdfQuery::kMaxLightPolygon);
    geo.region_lo = geo.region_hi = q.light_polygon[0];
    for (int k = 0; k < geo.polygon_count; ++k) {
      geo.polygon[k] = q.light_polygon[k];
      geo.region_lo = glm::min(geo.region_lo, q.light_polygon[k]);
      geo.region_hi = glm::max(geo.region_hi, q.light_polygon[k]);
    }
  } else if (smooth && ellipse) {
    geo.test = Test::Ellipse;
    geo.ellipse = q.light_ellipse;
    // s = L⁻¹ u over |u| ≤ 1: each coordinate's extent is the norm of its row of L⁻¹.
    const glm::dmat2 inv = glm::inverse(q.light_ellipse);
    geo.region_hi = {std::hypot(inv[0].x, inv[1].x), std::hypot(inv[0].y, inv[1].y)};
    geo.region_lo = -geo.region_hi;
  } else if (smooth) {
    geo.test = Test::Solve;
  } else if (q.mode == NdfMode::BruteForce) {
    geo.test = Test::All;
  } else {
    geo.test = Test::Clamp;
    geo.radius2 = sqr(clamp_radius(q.mode));
  }
  return geo;
}

struct SlopeTriangle {
  glm::dvec2 t[3];  // texel-space vertices (unwrapped)
  glm::dvec2 s[3];  // slope-space vertices
};

SlopeTriangle slope_triangle(const Geometry& geo, const TexelTriangle& tri) {
  SlopeTriangle st;
  double x = double(tri.i), y = double(tri.j);
  st.t[0] = {x, y};
  st.t[1] = tri.k == 0 ? glm::dvec2(x + 1, y) : glm::dvec2(x + 1, y + 1);
  st.t[2] = tri.k == 0 ? glm::dvec2(x + 1, y + 1) : glm::dvec2(x, y + 1);
  for (int m = 0; m < 3; ++m) {
    glm::vec2 n = geo.map->slope_at(int(wrap_mod<int64_t>(int64_t(st.t[m].x), geo.map->width())),
                                    int(wrap_mod<int64_t>(int64_t(st.t[m].y), geo.map->height())));
    st.s[m] = geo.g(st.t[m]) - glm::dvec2(n);
  }
  return st;
}

// A refined kernel's pieces of a texel triangle (footprint.h, FootprintLattice): sub-cell
// (a, b) of the n × n sub-cells of its cell, split like the cell into pieces kk = 0, 1; the
// texel triangle of kind k holds the pieces of sub-cells below (k = 0: a > b) or above
// (k = 1: a < b) the diagonal and piece k of those on it.
bool piece_in_triangle(int k, int a, int b, int kk) { return a == b ? kk == k : (a > b) == (k == 0); }

// The piece's vertices and slopes, by the texel triangle's linear interpolation (exact: the
// map's slope field is linear on the triangle).
SlopeTriangle piece_slope_triangle(const SlopeTriangle& st, int k, int n, int a, int b, int kk) {
  const double inv = 1.0 / double(n);
  const glm::dvec2 corner(double(a) * inv, double(b) * inv);
  const glm::dvec2 local[3] = {corner, corner + (kk == 0 ? glm::dvec2(inv, 0.0) : glm::dvec2(inv, inv)),
                               corner + (kk == 0 ? glm::dvec2(inv, inv) : glm::dvec2(0.0, inv))};
  SlopeTriangle piece;
  for (int m = 0; m < 3; ++m) {
    const glm::dvec2 p = local[m];
    const glm::dvec2 bary = k == 0 ? glm::dvec2(p.x - p.y, p.y) : glm::dvec2(p.x, p.y - p.x);
    piece.t[m] = st.t[0] + p;
    piece.s[m] = st.s[0] + bary.x * (st.s[1] - st.s[0]) + bary.y * (st.s[2] - st.s[0]);
  }
  return piece;
}

// The sub-cell (a, b) of n × n holding the cell-local point p ∈ [0, 1]².
glm::ivec2 sub_cell_at(glm::dvec2 p, int n) {
  return glm::clamp(glm::ivec2(glm::floor(p * double(n))), glm::ivec2(0), glm::ivec2(n - 1));
}

// Does the triangle (in u space) meet the disk |u| <= r? Exact: origin inside, or an
// edge closer than r.
bool triangle_meets_disk(const glm::dvec2 u[3], double r2) {
  double c0 = cross2(u[1] - u[0], -u[0]);
  double c1 = cross2(u[2] - u[1], -u[1]);
  double c2 = cross2(u[0] - u[2], -u[2]);
  // Inside (a degenerate triangle has all three zero: its edges decide below).
  bool any = c0 != 0.0 || c1 != 0.0 || c2 != 0.0;
  if (any && ((c0 >= 0 && c1 >= 0 && c2 >= 0) || (c0 <= 0 && c1 <= 0 && c2 <= 0))) return true;
  for (int e = 0; e < 3; ++e) {
    glm::dvec2 p = u[e], d = u[(e + 1) % 3] - u[e];
    double dd = glm::dot(d, d);
    double tt = dd > 0.0 ? std::clamp(-glm::dot(p, d) / dd, 0.0, 1.0) : 0.0;
    glm::dvec2 c = p + tt * d;
    if (glm::dot(c, c) <= r2) return true;
  }
  return false;
}

// Per-triangle test (the one both the deterministic sum and the residual use) and the
// triangle's contribution without W/Z: area_tex · ⟨P⟩ (rough) or area_tex / area(Δ~)
// (smooth). Returns false when the triangle is excluded.
bool triangle_contribution(const Geometry& geo, const SlopeTriangle& st, double* value) {
  if (geo.test == Test::Solve) {
    SmoothSolution sol;
    if (!solve_smooth_triangle(st.s[0], st.s[1], st.s[2], &sol) || !(sol.slope_area > 0.0))
      return false;
    *value = kTexelTriangleArea / sol.slope_area;
    return true;
  }
  if (geo.test == Test::Ellipse) {
    const glm::dvec2 lo = glm::min(glm::min(st.s[0], st.s[1]), st.s[2]);
    const glm::dvec2 hi = glm::max(glm::max(st.s[0], st.s[1]), st.s[2]);
    if (lo.x > geo.region_hi.x || lo.y > geo.region_hi.y || hi.x < geo.region_lo.x || hi.y < geo.region_lo.y)
      return false;
    double fraction = 0.0;
    if (geo.polygon_count >= 3) {
      fraction = triangle_star_polygon_fraction(st.s[0], st.s[1], st.s[2], geo.polygon, geo.polygon_count);
    } else {
      const glm::dvec2 u[3] = {geo.ellipse * st.s[0], geo.ellipse * st.s[1], geo.ellipse * st.s[2]};
      fraction = triangle_unit_disc_fraction(u[0], u[1], u[2]);
    }
    if (!(fraction > 0.0)) return false;
    *value = kTexelTriangleArea * fraction;
    return true;
  }
  if (geo.test == Test::Clamp) {
    glm::dvec2 u[3] = {st.s[0] * geo.inv_alpha, st.s[1] * geo.inv_alpha, st.s[2] * geo.inv_alpha};
    // The bounding box first (cheap, rejects most), then the exact test.
    const glm::dvec2 lo = glm::min(glm::min(u[0], u[1]), u[2]), hi = glm::max(glm::max(u[0], u[1]), u[2]);
    const double cx = std::max({lo.x, -hi.x, 0.0}), cy = std::max({lo.y, -hi.y, 0.0});
    if (cx * cx + cy * cy > geo.radius2) return false;
    if (!triangle_meets_disk(u, geo.radius2)) return false;
  }
  *value = kTexelTriangleArea * ggx_triangle_mean_density(st.s[0], st.s[1], st.s[2], geo.alpha);
  return true;
}

// A texel triangle's contribution under a refined kernel (footprint.h), W included: each
// piece's own W (w[b][a], sub-cell (a, b)) times its contribution, whose area is 1/n² of
// the triangle's. Smooth: the one solution point's sub-cell W (exact, no pieces needed).
double refined_contribution(const Geometry& geo, const SlopeTriangle& st, int k, int n,
                            const double w[FootprintKernel::kMaxRefinement][FootprintKernel::kMaxRefinement]) {
  if (geo.test == Test::Solve) {
    SmoothSolution sol;
    if (!solve_smooth_triangle(st.s[0], st.s[1], st.s[2], &sol) || !(sol.slope_area > 0.0)) return 0.0;
    const glm::dvec2 p = sol.barycentric.x * (st.t[1] - st.t[0]) + sol.barycentric.y * (st.t[2] - st.t[0]);
    const glm::ivec2 sub = sub_cell_at(p, n);
    return w[sub.y][sub.x] * kTexelTriangleArea / sol.slope_area;
  }
  double total = 0.0;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      if (!(w[b][a] > 0.0)) continue;
      for (int kk = 0; kk < 2; ++kk) {
        if (!piece_in_triangle(k, a, b, kk)) continue;
        double value;
        if (triangle_contribution(geo, piece_slope_triangle(st, k, n, a, b, kk), &value)) total += w[b][a] * value;
      }
    }
  return total / (double(n) * double(n));
}

// Does the slope box [lo, hi] (a tree node's, in double precision) meet the clamp region
// (or contain 0 for the smooth solve)? Every triangle under the node lies in the box.
bool box_may_contribute(const Geometry& geo, glm::dvec2 lo, glm::dvec2 hi) {
  if (geo.test == Test::All) return true;
  if (geo.test == Test::Solve) return lo.x <= 0.0 && hi.x >= 0.0 && lo.y <= 0.0 && hi.y >= 0.0;
  if (geo.test == Test::Ellipse)
    return lo.x <= geo.region_hi.x && hi.x >= geo.region_lo.x && lo.y <= geo.region_hi.y && hi.y >= geo.region_lo.y;
  // Closest point of the box to the origin, in u space.
  double cx = std::max({lo.x, -hi.x, 0.0}) * geo.inv_alpha.x;
  double cy = std::max({lo.y, -hi.y, 0.0}) * geo.inv_alpha.y;
  return cx * cx + cy * cy <= geo.radius2;
}

// box_may_contribute in single precision for the leaf scan, with the margin folded in.
struct BoxTest {
  Test test;
  float inv_ax, inv_ay, radius2, margin, rlx, rly, rhx, rhy;
  BoxTest(const Geometry& geo, float m)
      : test(geo.test), inv_ax(float(geo.inv_alpha.x)), inv_ay(float(geo.inv_alpha.y)),
        radius2(float(geo.radius2)), margin(m), rlx(float(geo.region_lo.x)), rly(float(geo.region_lo.y)),
        rhx(float(geo.region_hi.x)), rhy(float(geo.region_hi.y)) {}

  // The test for a known mode: branch-free, so loops over cells vectorize.
  template <Test kTest>
  bool passes(float lx, float ly, float hx, float hy) const {
    lx -= margin;
    ly -= margin;
    hx += margin;
    hy += margin;
    if constexpr (kTest == Test::All) {
      return true;
    } else if constexpr (kTest == Test::Solve) {
      return (lx <= 0.0f) & (hx >= 0.0f) & (ly <= 0.0f) & (hy >= 0.0f);
    } else if constexpr (kTest == Test::Ellipse) {
      return (lx <= rhx) & (hx >= rlx) & (ly <= rhy) & (hy >= rly);
    } else {
      float cx = std::max(std::max(lx, -hx), 0.0f) * inv_ax;
      float cy = std::max(std::max(ly, -hy), 0.0f) * inv_ay;
      return cx * cx + cy * cy <= radius2 * 1.0001f;
    }
  }
  bool may_contribute(float lx, float ly, float hx, float hy) const {
    switch (test) {
      case Test::All: return passes<Test::All>(lx, ly, hx, hy);
      case Test::Solve: return passes<Test::Solve>(lx, ly, hx, hy);
      case Test::Ellipse: return passes<Test::Ellipse>(lx, ly, hx, hy);
      case Test::Clamp: break;
    }
    return passes<Test::Clamp>(lx, ly, hx, hy);
  }
};

// pass[cx] = may the cell between vertex rows a (y) and b (y + 1), columns cx and cx + 1,
// contribute — BoxTest::passes over the whole row, written so it vectorizes.
template <Test kTest>
void cell_row_pass(const BoxTest& box, const float* ax, const float* ay, const float* bx,
                   const float* by, int ncells, int32_t* pass) {
  for (int cx = 0; cx < ncells; ++cx) {
    float lx = std::min(std::min(ax[cx], ax[cx + 1]), std::min(bx[cx], bx[cx + 1]));
    float hx = std::max(std::max(ax[cx], ax[cx + 1]), std::max(bx[cx], bx[cx + 1]));
    float ly = std::min(std::min(ay[cx], ay[cx + 1]), std::min(by[cx], by[cx + 1]));
    float hy = std::max(std::max(ay[cx], ay[cx + 1]), std::max(by[cx], by[cx + 1]));
    pass[cx] = int32_t(box.passes<kTest>(lx, ly, hx, hy));
  }
}

// Visits every contributing triangle of the footprint: visit(tri, st, W_i · value).
// Returns false if the visitor stopped the walk.
template <class Visitor>
class Traversal {
 public:
  Traversal(const SlopeTree& tree, const Geometry& geo, NdfStats* stats, Visitor& visit)
      : m_tree(tree), m_geo(geo), m_stats(stats), m_visit(visit), m_stride(geo.kernel->stride()),
        m_subsampled(geo.kernel->subsampled()) {}

  void run() {
    const FootprintKernel& k = *m_geo.kernel;
    const int w = m_geo.map->width(), h = m_geo.map->height();
    glm::i64vec2 lo = k.cell_lo(), hi = k.cell_hi();
    auto floor_div = [](int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
    // Maps tile: visit each periodic copy of the map that the footprint overlaps.
    for (int64_t ty = floor_div(lo.y, h); ty <= floor_div(hi.y, h); ++ty)
      for (int64_t tx = floor_div(lo.x, w); tx <= floor_div(hi.x, w); ++tx) {
        m_offset = {tx * w, ty * h};
        m_lo = glm::max(lo - m_offset, glm::i64vec2(0));
        m_hi = glm::min(hi - m_offset, glm::i64vec2(w - 1, h - 1));
        if (m_lo.x > m_hi.x || m_lo.y > m_hi.y) continue;
        // Lattice strides of a leaf block or more (both axes) leave at most one cell per
        // leaf: the tree would cost more node visits than it prunes. Shorter strides keep the
        // tree, which prunes smooth maps well (docs/results.md, "Tried and dropped").
        if (m_geo.no_tree || std::min(m_stride.x, m_stride.y) >= (int64_t(1) << SlopeTree::kLeafLevel)) {
          if (!scan_cells(m_lo, m_hi, false)) return;
          continue;
        }
        // Start at the lowest level where the cell range spans at most 2 × 2 nodes: the
        // levels above would contain the whole footprint and rarely prune.
        int level = SlopeTree::kLeafLevel;
        const int64_t extent = std::max(m_hi.x - m_lo.x, m_hi.y - m_lo.y) + 1;
        while (level < m_tree.top_level() && (int64_t(1) << level) < extent) ++level;
        for (int64_t y = m_lo.y >> level; y <= (m_hi.y >> level); ++y)
          for (int64_t x = m_lo.x >> level; x <= (m_hi.x >> level); ++x)
            if (!visit_node(level, int(x), int(y))) return;
      }
  }

 private:
  bool visit_node(int level, int nx, int ny) {
    const int w = m_geo.map->width(), h = m_geo.map->height();
    glm::i64vec2 c0(int64_t(nx) << level, int64_t(ny) << level);
    glm::i64vec2 c1 = glm::min(c0 + glm::i64vec2((int64_t(1) << level) - 1), glm::i64vec2(w - 1, h - 1));
    c0 = glm::max(c0, m_lo);
    c1 = glm::min(c1, m_hi);
    if (c0.x > c1.x || c0.y > c1.y) return true;
    if (m_subsampled && !holds_lattice_cell(c0, c1)) return true;  // subsampled footprint
    ++m_stats->nodes_visited;
    // Bound g over the vertices of the cells [c0, c1] (affine: its corners), minus the
    // node's slope box.
    const SlopeBox& box = m_tree.node(level, nx, ny);
    glm::dvec2 t0 = glm::dvec2(c0 + m_offset) - m_geo.centre;
    glm::dvec2 t1 = glm::dvec2(c1 + m_offset) + 1.0 - m_geo.centre;
    glm::dvec2 gx_a = m_geo.A[0] * t0.x, gx_b = m_geo.A[0] * t1.x;
    glm::dvec2 gy_a = m_geo.A[1] * t0.y, gy_b = m_geo.A[1] * t1.y;
    glm::dvec2 g_lo = m_geo.g_centre + glm::min(gx_a, gx_b) + glm::min(gy_a, gy_b);
    glm::dvec2 g_hi = m_geo.g_centre + glm::max(gx_a, gx_b) + glm::max(gy_a, gy_b);
    glm::dvec2 s_lo = g_lo - glm::dvec2(box.hi_x, box.hi_y);
    glm::dvec2 s_hi = g_hi - glm::dvec2(box.lo_x, box.lo_y);
    if (!box_may_contribute(m_geo, s_lo, s_hi)) return true;
    if (level == SlopeTree::kLeafLevel) return scan_cells(c0, c1, true);
    int cl = level - 1;
    int cw = cl >= SlopeTree::kLeafLevel ? m_tree.level_width(cl) : 0;
    int ch = cl >= SlopeTree::kLeafLevel ? m_tree.level_height(cl) : 0;
    for (int y = 2 * ny; y < std::min(2 * ny + 2, ch); ++y)
      for (int x = 2 * nx; x < std::min(2 * nx + 2, cw); ++x)
        if (!visit_node(cl, x, y)) return false;
    return true;
  }

  // Cells [c0, c1] (local map coordinates, inclusive). With `prefilter` (a leaf block),
  // the block's vertex slopes are formed once in single precision (structure of arrays)
  // and a conservative box test per cell, then per triangle, skips most triangles before
  // the exact double-precision test.
  // A subsampled footprint (strides s, footprint.h) visits its lattice cells only: strides
  // up to 3 keep the block prefilter (most vertices are shared), larger ones test each
  // lattice cell's triangles directly.
  bool scan_cells(glm::i64vec2 c0, glm::i64vec2 c1, bool prefilter) {
    const glm::i64vec2 s = m_stride;
    if (!prefilter || s.x > 3 || s.y > 3 || c1.x - c0.x + 2 > kMaxVertices ||
        c1.y - c0.y + 2 > kMaxVertices)
      return scan_cells_without_prefilter(c0, c1);
    const int nvx = int(c1.x - c0.x + 2), nvy = int(c1.y - c0.y + 2);
    const float smax = form_block_vertex_slopes(c0, nvx, nvy);
    // Single-precision error of the vertices, with a wide safety factor.
    const float margin = 1e-5f * (1.0f + smax);
    return scan_block_cells(c0, nvx, nvy, margin);
  }

  // scan_cells without the block prefilter: each lattice cell's triangles get the exact test.
  [[gnu::always_inline]] bool scan_cells_without_prefilter(glm::i64vec2 c0, glm::i64vec2 c1) {
    const glm::i64vec2 s = m_stride;
    const glm::i64vec2 first = first_lattice_cell(c0);
    // Sparse lattice cells are far apart in memory: ask for all their texels first, so
    // the cache misses overlap instead of being paid one after another.
    if (m_subsampled && (s.x > 3 || s.y > 3)) {
      prefetch_cells(first, c1);
      // Row by row: the kernel's row intervals instead of a membership test per triangle
      // (both triangles of a cell share its row).
      const FootprintKernel& kernel = *m_geo.kernel;
      for (int64_t y = first.y; y <= c1.y; y += s.y) {
        int64_t lo, hi;
        if (!kernel.row_interval(y + m_offset.y, 0, &lo, &hi)) continue;
        lo = std::max(lo - m_offset.x, first.x);  // both on the lattice
        hi = std::min(hi - m_offset.x, c1.x);
        for (int64_t x = lo; x <= hi; x += s.x)
          if (!scan_lattice_cell(x, y)) return false;
      }
      return true;
    }
    for (int64_t y = first.y; y <= c1.y; y += s.y)
      for (int64_t x = first.x; x <= c1.x; x += s.x)
        for (int k = 0; k < 2; ++k)
          if (!test_triangle({x + m_offset.x, y + m_offset.y, k})) return false;
    return true;
  }

  // The block prefilter's vertex slopes g(t) − n of the nvx × nvy vertices from cell c0 in
  // single precision, into m_sx / m_sy; returns their largest magnitude.
  [[gnu::always_inline]] float form_block_vertex_slopes(glm::i64vec2 c0, int nvx, int nvy) {
    const NormalMap& map = *m_geo.map;
    const int w = map.width(), h = map.height();
    const glm::dvec2 g0d = m_geo.g(glm::dvec2(c0 + m_offset));
    const float g0x = float(g0d.x), g0y = float(g0d.y);
    const float axx = float(m_geo.A[0].x), axy = float(m_geo.A[0].y);
    const float ayx = float(m_geo.A[1].x), ayy = float(m_geo.A[1].y);
    const bool wraps = c0.x + nvx > w;
    float smax = 0.0f;
    for (int vy = 0; vy < nvy; ++vy) {
      const size_t row = size_t(NormalMap::wrap(int(c0.y) + vy, h)) * size_t(w);
      const float* nx = map.slopes_x() + row;
      const float* ny = map.slopes_y() + row;
      const float rx = g0x + ayx * float(vy), ry = g0y + ayy * float(vy);
      float* sx = m_sx[vy];
      float* sy = m_sy[vy];
      if (!wraps) {
        nx += c0.x;
        ny += c0.x;
        for (int vx = 0; vx < nvx; ++vx) {
          sx[vx] = rx + axx * float(vx) - nx[vx];
          sy[vx] = ry + axy * float(vx) - ny[vx];
        }
      } else {
        for (int vx = 0; vx < nvx; ++vx) {
          int xx = NormalMap::wrap(int(c0.x) + vx, w);
          sx[vx] = rx + axx * float(vx) - nx[xx];
          sy[vx] = ry + axy * float(vx) - ny[xx];
        }
      }
      for (int vx = 0; vx < nvx; ++vx) smax = std::max(smax, std::max(std::abs(sx[vx]), std::abs(sy[vx])));
    }
    return smax;
  }

  // The block prefilter's box tests over the vertex slopes in m_sx / m_sy, per cell row and
  // then per triangle; the exact test for the triangles that pass.
  [[gnu::always_inline]] bool scan_block_cells(glm::i64vec2 c0, int nvx, int nvy, float margin) {
    const glm::i64vec2 s = m_stride;
    const BoxTest box(m_geo, margin);
    const glm::i64vec2 first = first_lattice_cell(c0) - c0;
    for (int cy = int(first.y); cy + 1 < nvy; cy += int(s.y)) {
      const float* ax = m_sx[cy];
      const float* ay = m_sy[cy];
      const float* bx = m_sx[cy + 1];
      const float* by = m_sy[cy + 1];
      const int ncells = nvx - 1;
      // Cell boxes of the whole row first (branch-free, vectorized), then the cells.
      int32_t pass[kMaxVertices];
      switch (box.test) {
        case Test::Solve: cell_row_pass<Test::Solve>(box, ax, ay, bx, by, ncells, pass); break;
        case Test::Clamp: cell_row_pass<Test::Clamp>(box, ax, ay, bx, by, ncells, pass); break;
        case Test::All: cell_row_pass<Test::All>(box, ax, ay, bx, by, ncells, pass); break;
        case Test::Ellipse: cell_row_pass<Test::Ellipse>(box, ax, ay, bx, by, ncells, pass); break;
      }
      for (int cx = int(first.x); cx < ncells; cx += int(s.x)) {
        if (!pass[cx]) continue;
        // Cell corners a = (cx, cy), b = (cx+1, cy), c = (cx+1, cy+1), d = (cx, cy+1);
        // triangle 0 = (a, b, c), triangle 1 = (a, c, d).
        for (int k = 0; k < 2; ++k) {
          float px = k == 0 ? ax[cx + 1] : bx[cx], py = k == 0 ? ay[cx + 1] : by[cx];
          float tlx = std::min(std::min(ax[cx], bx[cx + 1]), px);
          float thx = std::max(std::max(ax[cx], bx[cx + 1]), px);
          float tly = std::min(std::min(ay[cx], by[cx + 1]), py);
          float thy = std::max(std::max(ay[cx], by[cx + 1]), py);
          if (!box.may_contribute(tlx, tly, thx, thy)) continue;
          if (!test_triangle({c0.x + cx + m_offset.x, c0.y + cy + m_offset.y, k})) return false;
        }
      }
    }
    return true;
  }

  // One cell of a sparse lattice (local map coordinates, inside the kernel): its four
  // vertex slopes in single precision and the conservative box tests of the leaf-block
  // prefilter (same margin), per cell and then per triangle; the exact test and the weight
  // (one exp per cell) only for triangles that pass. Most cells of a large footprint miss
  // the clamp region, so this skips the double-precision triangle setup for them.
  bool scan_lattice_cell(int64_t x, int64_t y) {
    const NormalMap& map = *m_geo.map;
    const int w = map.width(), h = map.height();
    const size_t r0 = size_t(y) * size_t(w), r1 = size_t(y + 1 < h ? y + 1 : 0) * size_t(w);
    const size_t x0 = size_t(x), x1 = size_t(x + 1 < w ? x + 1 : 0);
    const float* nx = map.slopes_x();
    const float* ny = map.slopes_y();
    const glm::dvec2 g0d = m_geo.g(glm::dvec2(x + m_offset.x, y + m_offset.y));
    const float g0x = float(g0d.x), g0y = float(g0d.y);
    const float axx = float(m_geo.A[0].x), axy = float(m_geo.A[0].y);
    const float ayx = float(m_geo.A[1].x), ayy = float(m_geo.A[1].y);
    // Corners a = (x, y), b = (x+1, y), c = (x+1, y+1), d = (x, y+1).
    const float ax = g0x - nx[r0 + x0], ay = g0y - ny[r0 + x0];
    const float bx = g0x + axx - nx[r0 + x1], by = g0y + axy - ny[r0 + x1];
    const float cx = g0x + axx + ayx - nx[r1 + x1], cy = g0y + axy + ayy - ny[r1 + x1];
    const float dx = g0x + ayx - nx[r1 + x0], dy = g0y + ayy - ny[r1 + x0];
    const float smax = std::max(std::max(std::max(std::abs(ax), std::abs(ay)), std::max(std::abs(bx), std::abs(by))),
                                std::max(std::max(std::abs(cx), std::abs(cy)), std::max(std::abs(dx), std::abs(dy))));
    const BoxTest box(m_geo, 1e-5f * (1.0f + smax));
    const float acx_lo = std::min(ax, cx), acx_hi = std::max(ax, cx);
    const float acy_lo = std::min(ay, cy), acy_hi = std::max(ay, cy);
    if (!box.may_contribute(std::min(acx_lo, std::min(bx, dx)), std::min(acy_lo, std::min(by, dy)),
                            std::max(acx_hi, std::max(bx, dx)), std::max(acy_hi, std::max(by, dy))))
      return true;
    double weight = -1.0;  // W of the cell, once a triangle passes
    for (int k = 0; k < 2; ++k) {
      const float px = k == 0 ? bx : dx, py = k == 0 ? by : dy;
      if (!box.may_contribute(std::min(acx_lo, px), std::min(acy_lo, py), std::max(acx_hi, px),
                              std::max(acy_hi, py)))
        continue;
      const TexelTriangle tri{x + m_offset.x, y + m_offset.y, k};
      if (weight < 0.0) weight = m_geo.kernel->weight_inside(tri);
      if (!test_inside_triangle(tri, weight)) return false;
    }
    return true;
  }

  bool test_triangle(const TexelTriangle& tri) {
    if (m_geo.kernel->refinement() > 1) return test_refined_triangle(tri);
    double w = m_geo.kernel->weight(tri);
    if (w <= 0.0) return true;
    return test_inside_triangle(tri, w);
  }
  // A refined kernel's triangle: its pieces with their own weights (refined_contribution).
  bool test_refined_triangle(const TexelTriangle& tri) {
    const FootprintKernel& kernel = *m_geo.kernel;
    double w[FootprintKernel::kMaxRefinement][FootprintKernel::kMaxRefinement];
    kernel.sub_weights(tri, w);
    const int n = kernel.refinement();
    bool any = false;
    for (int b = 0; b < n && !any; ++b)
      for (int a = 0; a < n; ++a) any = any || w[b][a] > 0.0;
    if (!any) return true;
    ++m_stats->triangles_tested;
    const SlopeTriangle st = slope_triangle(m_geo, tri);
    const double value = refined_contribution(m_geo, st, tri.k, n, w);
    if (!(value > 0.0)) return true;
    ++m_stats->triangles_integrated;
    return m_visit(tri, st, value);
  }
  // A triangle of the kernel (weight w > 0): the exact test and its contribution.
  bool test_inside_triangle(const TexelTriangle& tri, double w) {
    ++m_stats->triangles_tested;
    SlopeTriangle st = slope_triangle(m_geo, tri);
    double value;
    if (!triangle_contribution(m_geo, st, &value)) return true;
    ++m_stats->triangles_integrated;
    return m_visit(tri, st, w * value);
  }

  // Prefetches the four vertex texels (both slope planes) of the lattice cells from `first`
  // to c1 (local map coordinates), at most kMaxPrefetchCells of them.
  void prefetch_cells(glm::i64vec2 first, glm::i64vec2 c1) const {
    const NormalMap& map = *m_geo.map;
    const int w = map.width(), h = map.height();
    int budget = kMaxPrefetchCells;
    for (int64_t y = first.y; y <= c1.y; y += m_stride.y)
      for (int64_t x = first.x; x <= c1.x && budget > 0; x += m_stride.x, --budget) {
        const size_t r0 = size_t(y) * size_t(w), r1 = size_t(NormalMap::wrap(int(y) + 1, h)) * size_t(w);
        const size_t x0 = size_t(x), x1 = size_t(NormalMap::wrap(int(x) + 1, w));
        for (size_t i : {r0 + x0, r0 + x1, r1 + x0, r1 + x1}) {
          __builtin_prefetch(map.slopes_x() + i);
          __builtin_prefetch(map.slopes_y() + i);
        }
      }
  }
  static constexpr int kMaxPrefetchCells = 512;

  // The first lattice cell at or after local cell c (componentwise).
  glm::i64vec2 first_lattice_cell(glm::i64vec2 c) const {
    const FootprintKernel& k = *m_geo.kernel;
    return {k.first_on_lattice(c.x + m_offset.x, 0) - m_offset.x,
            k.first_on_lattice(c.y + m_offset.y, 1) - m_offset.y};
  }
  bool holds_lattice_cell(glm::i64vec2 c0, glm::i64vec2 c1) const {
    const glm::i64vec2 f = first_lattice_cell(c0);
    return f.x <= c1.x && f.y <= c1.y;
  }

  static constexpr int64_t kMaxVertices = (int64_t(1) << SlopeTree::kLeafLevel) + 1;
  const SlopeTree& m_tree;
  const Geometry& m_geo;
  NdfStats* m_stats;
  Visitor& m_visit;
  glm::i64vec2 m_stride;
  bool m_subsampled;
  glm::i64vec2 m_offset{0}, m_lo{0}, m_hi{0};
  float m_sx[kMaxVertices][kMaxVertices], m_sy[kMaxVertices][kMaxVertices];
};

template <class Visitor>
void traverse(const SlopeTree& tree, const Geometry& geo, NdfStats* stats, Visitor& visit) {
  Traversal<Visitor> t(tree, geo, stats, visit);
  t.run();
}

// Σ_i W_i · contribution_i over the footprint (the deterministic sum before 1/Z).
double contribution_sum(const SlopeTree& tree, const Geometry& geo) {
  NdfStats stats;
  double total = 0.0;
  auto accumulate = [&total](const TexelTriangle&, const SlopeTriangle&, double c) {
    total += c;
    return true;
  };
  traverse(tree, geo, &stats, accumulate);
  return total;
}

// Barycentrics (b1, b2) of texel point t in its triangle (see TexelTriangle).
glm::dvec2 texel_barycentric(const TexelTriangle& tri, glm::dvec2 t) {
  double x = t.x - double(tri.i), y = t.y - double(tri.j);
  return tri.k == 0 ? glm::dvec2(x - y, y) : glm::dvec2(x, y - x);
}

glm::dvec2 interpolate(const glm::dvec2 v[3], glm::dvec2 b) {
  return v[0] + b.x * (v[1] - v[0]) + b.y * (v[2] - v[0]);
}

glm::dvec2 wrap_uv(glm::dvec2 t, int w, int h) {
  glm::dvec2 uv((t.x + 0.5) / w, (t.y + 0.5) / h);
  return uv - glm::floor(uv);
}

// Unwrapped texel coordinates of uv nearest the footprint centre.
glm::dvec2 texel_near(glm::dvec2 uv, const FootprintKernel& k) {
  glm::dvec2 t(uv.x * k.width() - 0.5, uv.y * k.height() - 0.5);
  glm::dvec2 size(k.width(), k.height());
  return t + size * glm::round((k.centre() - t) / size);
}

}  // namespace

NdfResult evaluate_ndf(const SlopeTree& tree, const NdfQuery& query) {
  FootprintKernel kernel(query.footprint, tree.map().width(), tree.map().height());
  return evaluate_ndf(tree, kernel, query);
}

NdfResult evaluate_ndf(const SlopeTree& tree, const FootprintKernel& kernel, const NdfQuery& query) {
  NdfResult result;
  Geometry geo = make_geometry(tree, kernel, query);
  double sum = 0.0;
  glm::dvec2 moment(0.0);  // Σ c_i (centroid_i − centre)
  const glm::dvec2 centre = kernel.centre();
  auto accumulate = [&sum, &moment, centre](const TexelTriangle& tri, const SlopeTriangle&, double c) {
    sum += c;
    moment += c * (FootprintKernel::centroid(tri) - centre);
    return true;
  };
  traverse(tree, geo, &result.stats, accumulate);
  if (sum > 0.0) result.offset = moment / sum;
  const bool residual = geo.test == Test::Clamp && query.mode == NdfMode::Rough;
  // Z only when needed: most smooth queries of a sparse map find nothing (the kernel's rows
  // are built lazily, footprint.h).
  const double z = sum > 0.0 || residual ? kernel.normalization() : 0.0;
  result.deterministic = z > 0.0 ? sum / z : 0.0;

  // Residual (§5.3, Fig. 11): t drawn from the discrete footprint density W_i/Z, so the
  // estimate P(s(t)) of a triangle the clamp rejected has the expectation of exactly the
  // term the deterministic sum left out.
  if (residual && z > 0.0) {
    FootprintSample fs = kernel.sample(query.residual_u);
    SlopeTriangle st = slope_triangle(geo, fs.triangle);
    // A refined kernel's deterministic sum took the pieces one by one: the clamp test of the
    // piece holding t.
    SlopeTriangle tested = st;
    if (const int n = kernel.refinement(); n > 1) {
      const glm::dvec2 p = fs.t - st.t[0];
      const glm::ivec2 sub = sub_cell_at(p, n);
      const glm::dvec2 f = p * double(n) - glm::dvec2(sub);
      tested = piece_slope_triangle(st, fs.triangle.k, n, sub.x, sub.y, f.x >= f.y ? 0 : 1);
    }
    glm::dvec2 u[3] = {tested.s[0] * geo.inv_alpha, tested.s[1] * geo.inv_alpha, tested.s[2] * geo.inv_alpha};
    if (!triangle_meets_disk(u, geo.radius2)) {
      glm::dvec2 s = interpolate(st.s, texel_barycentric(fs.triangle, fs.t));
      result.residual = pdf_ggx_slope(s, geo.alpha);
    }
  }
  result.value = result.deterministic + result.residual;
  count_ndf_query(result.stats);
  return result;
}

bool sample_ndf_position(const SlopeTree& tree, const FootprintKernel& kernel,
                         const NdfQuery& query, glm::dvec4 u, NdfPositionSample* out) {
  if (kernel.refinement() > 1) return false;  // per-triangle weights only (ndf_query.h)
  Geometry geo = make_geometry(tree, kernel, query);
  if (geo.test == Test::Ellipse) return false;  // a fraction, not a density to sample
  const double total = contribution_sum(tree, geo);
  if (!(total > 0.0)) return false;
  // Second walk, same order: stop at the triangle where the running sum passes u.x·total.
  const double target = u.x * total;
  double acc = 0.0, chosen_c = 0.0;
  bool found = false;
  TexelTriangle chosen{};
  SlopeTriangle chosen_st{};
  auto pick = [&](const TexelTriangle& tri, const SlopeTriangle& st, double c) {
    chosen = tri;
    chosen_st = st;
    chosen_c = c;
    found = true;
    acc += c;
    return acc <= target;
  };
  NdfStats stats2;
  traverse(tree, geo, &stats2, pick);
  if (!found) return false;
  const double p_tri = chosen_c / total;
  const int w = tree.map().width(), h = tree.map().height();
  glm::dvec2 b;
  if (geo.test == Test::Solve) {
    SmoothSolution sol;
    solve_smooth_triangle(chosen_st.s[0], chosen_st.s[1], chosen_st.s[2], &sol);
    b = sol.barycentric;
    out->pdf = p_tri;
    out->discrete = true;
  } else {
    TriangleSlopeSample ts;
    if (ggx_triangle_has_density(chosen_st.s[0], chosen_st.s[1], chosen_st.s[2]) &&
        sample_ggx_triangle(chosen_st.s[0], chosen_st.s[1], chosen_st.s[2], geo.alpha,
                            glm::dvec2(u.y, u.z), &ts)) {
      b = ts.barycentric;
      double slope_area = 0.5 * std::abs(cross2(chosen_st.s[1] - chosen_st.s[0],
                                                chosen_st.s[2] - chosen_st.s[0]));
      out->pdf = p_tri * ts.pdf * slope_area / kTexelTriangleArea;
    } else {
      // Degenerate Δ~ (no density over slopes): uniform over the texel triangle.
      double a = std::max(u.y, u.z), c = std::min(u.y, u.z);
      b = glm::dvec2(a - c, c);
      out->pdf = p_tri / kTexelTriangleArea;
    }
    out->pdf *= double(w) * double(h);  // texel area -> uv area
    out->discrete = false;
  }
  out->triangle = chosen;
  out->uv = wrap_uv(interpolate(chosen_st.t, b), w, h);
  return true;
}

double pdf_ndf_position(const SlopeTree& tree, const FootprintKernel& kernel,
                        const NdfQuery& query, glm::dvec2 uv) {
  if (kernel.refinement() > 1) return 0.0;  // not sampled (sample_ndf_position)
  Geometry geo = make_geometry(tree, kernel, query);
  if (geo.test == Test::Solve || geo.test == Test::Ellipse) return 0.0;  // discrete / not sampled
  const double total = contribution_sum(tree, geo);
  if (!(total > 0.0)) return 0.0;
  glm::dvec2 t = texel_near(uv, kernel);
  TexelTriangle tri = FootprintKernel::triangle_at(t);
  double w = kernel.weight(tri);
  if (w <= 0.0) return 0.0;
  SlopeTriangle st = slope_triangle(geo, tri);
  double value;
  if (!triangle_contribution(geo, st, &value)) return 0.0;
  double p_tri = w * value / total;
  double slope_area = 0.5 * std::abs(cross2(st.s[1] - st.s[0], st.s[2] - st.s[0]));
  glm::dvec2 s = interpolate(st.s, texel_barycentric(tri, t));
  double pdf_s = pdf_ggx_triangle(st.s[0], st.s[1], st.s[2], geo.alpha, s);
  double pdf_tex = ggx_triangle_has_density(st.s[0], st.s[1], st.s[2]) ? p_tri * pdf_s * slope_area / kTexelTriangleArea
                               : p_tri / kTexelTriangleArea;
  return pdf_tex * double(kernel.width()) * double(kernel.height());
}

glm::dvec2 sample_microfacet_slope(const SlopeTree& tree, const FootprintKernel& kernel,
                                   const NdfQuery& query, const double u[5], glm::dvec2* texel) {
  const NormalMap& map = tree.map();
  FootprintSample fs = kernel.sample(glm::dvec3(u[0], u[1], u[2]));
  if (texel) *texel = fs.t;
  // n~(t): barycentric interpolation of the map slopes; n~_s(t): curvature (Eq. 23).
  Geometry geo = make_geometry(tree, kernel, query);
  geo.g_centre = glm::dvec2(0.0);
  geo.A = -glm::dmat2(query.dnormal_duv[0] / double(map.width()),
                      query.dnormal_duv[1] / double(map.height()));
  SlopeTriangle st = slope_triangle(geo, fs.triangle);  // s_j = −n~_s(t_j) − n~_j
  glm::dvec2 m = -interpolate(st.s, texel_barycentric(fs.triangle, fs.t));
  if (query.alpha.x > 0.0 && query.alpha.y > 0.0)
    m += sample_ggx_slope(glm::dvec2(u[3], u[4]), query.alpha);
  return m;
}

NdfResult pdf_microfacet_slope(const SlopeTree& tree, const FootprintKernel& kernel,
                               const NdfQuery& query, glm::dvec2 slope) {
  NdfQuery q = query;
  q.half_slope = slope;
  q.dhalf_duv = glm::dmat2(0.0);
  return evaluate_ndf(tree, kernel, q);
}

}  // namespace glint
