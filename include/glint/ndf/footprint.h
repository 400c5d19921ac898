// glint/ndf/footprint.h — the Gaussian pixel footprint in texture space and its discrete
// normalization over the normal map's texel triangles (docs/method.md §5).
#pragma once

#include <glint/core/math.h>

#include <cmath>
#include <cstdint>

namespace glint {

// A Gaussian kernel W(t) over texture space (uv in [0,1)², maps tile), truncated at
// `truncation` standard deviations (Mahalanobis radius).
struct Footprint {
  glm::dvec2 centre{0.5};                  // uv
  glm::dmat2 covariance{1e-6, 0, 0, 1e-6};  // uv² (symmetric, positive semi-definite)
  double truncation = 3.0;

  // From one-pixel uv differentials (Igehy 1999): covariance = σ² J Jᵀ with
  // J = [duv_dx, duv_dy] and σ the footprint's standard deviation in pixels (a standard
  // deviation, not a filter radius; docs/method.md §8 uses σ = 0.5/√2 for a Gaussian pixel filter
  // of σ = 0.5 split into jitter and footprint).
  static Footprint from_differentials(glm::dvec2 uv, glm::dvec2 duv_dx, glm::dvec2 duv_dy,
                                      double sigma_pixels, double truncation = 3.0);
  // An isotropic footprint of standard deviation `sigma_texels` on a map `width` texels wide.
  static Footprint isotropic_texels(glm::dvec2 uv, double sigma_texels, int width, int height,
                                    double truncation = 3.0);
};

// One triangle of the texel grid. Texel centres are the grid vertices: in texel
// coordinates t = (u·width − 0.5, v·height − 0.5) texel (x, y) sits at (x, y). Cell (i, j)
// spans [i, i+1] × [j, j+1] and splits along its diagonal into
//   k = 0: (i, j), (i+1, j), (i+1, j+1)   centroid (i + 2/3, j + 1/3)
//   k = 1: (i, j), (i+1, j+1), (i, j+1)   centroid (i + 1/3, j + 2/3)
// each of texel-space area 1/2. i, j are unwrapped (may lie outside the map: tiling).
struct TexelTriangle {
  int64_t i = 0, j = 0;
  int k = 0;
};

// Large footprints are subsampled (docs/method.md §5; an addition to the paper): of
// the cells (i, j) only those of a sub-lattice i ≡ o.x (mod s.x), j ≡ o.y (mod s.y) are
// kept, with an offset o placed by two uniforms. Over the offsets each cell is kept with
// probability 1/(s.x s.y), so any lattice sum Σ_i W_i c_i is that fraction of the full sum
// in expectation; the discrete normalization Z over the same lattice makes the kernel a
// proper density again. The strides are the largest (by s.x s.y, at least 9) for which
// every nonzero vector k of the dual lattice {(m/s.x, n/s.y)} has kᵀΣk ≥ c², c =
// sigma_per_stride, Σ the texel covariance: by Poisson summation the lattice sums of the
// Gaussian then equal the full sums up to e^(−2π²c²) (3e-9 for c = 1) — this allows long
// strides along a grazing footprint's major axis, not just the isotropic ⌊σ_minor/c⌋. A
// subsampled kernel is truncated at 5σ instead of 3σ (W < 4e-6 at the cut), so the cut's
// discreteness is negligible too, and the ratio (lattice sum / lattice Z) keeps the full
// footprint's mean. The approximation's error is checked by
// tests/ndf/test_footprint_lattice.cpp (docs/results.md, "Accuracy checks"). A query then costs ~π (5c)² cells (a whole 8k map in one pixel, or a sliver
// thousands of texels long).
//
// Footprints narrower than a texel are refined instead (an addition to the paper): with
// max_refinement n_max > 1, a kernel whose texel covariance has a standard deviation
// σ_min < 1 texel splits every cell into n × n sub-cells, n = min(⌈1/σ_min⌉, n_max), and
// takes W constant per sub-cell (at its centre) — the statements above, over sub-cells of
// area 1/n², with the same accuracy as an unrefined kernel at σ ≥ 1 texel. The map's slope
// field is linear on each texel triangle, so its sub-triangles (the sub-cells split along the
// same diagonal, each inside one texel triangle) are exact pieces of it: the query integrates
// each piece with its own W (ndf_query.cpp) and nothing is blurred. Only footprints thinner
// than 1/n_max texel are still widened (was_clamped()).
struct FootprintLattice {
  double sigma_per_stride = 0.0;  // c; ≤ 0: no subsampling (stride 1, every triangle)
  glm::dvec2 u{0.0};              // uniforms in [0,1) placing the lattice offset
  int max_refinement = 1;         // n_max; 1: cells are never split, σ clamped to 1 texel
};

// A point drawn from the discrete footprint distribution.
struct FootprintSample {
  TexelTriangle triangle;
  glm::dvec2 t{0.0};  // texel coordinates, unwrapped, inside `triangle`
};

// The footprint in a map's texel coordinates, with the weights the NDF query uses:
// W is treated as constant over each texel cell — both of its triangles —, W_i =
// exp(−d_i²/2) at the cell's centre (d = Mahalanobis distance), 0 when d_i > truncation, and
// normalized discretely, Z = Σ_i W_i · area_i, so Σ_i (W_i/Z) area_i = 1 exactly (docs/method.md §5,
// which takes W per triangle: per cell halves the kernel's rows and keeps Σ W·area exact;
// at σ ≥ 1 texel the discrete sum is the continuous integral to ~1e-4 either way).
// Close-ups: the covariance is clamped from below to σ ≥ 1 texel in every direction
// (eigenvalues of the texel-space covariance raised to at least 1), see was_clamped(), or
// with FootprintLattice::max_refinement to σ ≥ 1 sub-cell of a refined kernel.
// A refined kernel (refinement() = n > 1) keeps the interface in texel units: weight() of a
// triangle is the mean W of its sub-triangles, sub_weights() gives them one by one.
// With a FootprintLattice, the triangles are those of the lattice's cells only (weight 0
// elsewhere) and every statement above holds over them.
class FootprintKernel {
 public:
  FootprintKernel(const Footprint& footprint, int width, int height,
                  const FootprintLattice& lattice = {});

  // Unnormalized weight W_i (0 outside the truncation and off the lattice).
  double weight(const TexelTriangle& tri) const;
  // Inside the truncation (its row's interval, row_range) and on the lattice.
  bool contains(const TexelTriangle& tri) const;
  // The lattice triangles (i, j, k) of row (j, k) the kernel contains: i in [lo, hi] on
  // the lattice (stepping by stride().x); false when there are none.
  bool row_interval(int64_t j, int /*k: both triangles of a cell*/, int64_t* lo, int64_t* hi) const {
    return row_range(j, lo, hi);
  }
  // W of a triangle known to be contained (no membership test; unrefined kernels).
  double weight_inside(const TexelTriangle& tri) const { return std::exp(-0.5 * mahalanobis2(tri)); }
  double normalization() const {  // Z, in texel area
    ensure_rows();
    return m_z * m_inv_refine2;
  }
  // Sub-cells per texel cell along each axis (1: not refined).
  int refinement() const { return m_refine; }
  static constexpr int kMaxRefinement = 8;
  // A refined kernel's W of the n × n sub-cells of tri's cell, w[b][a] for sub-cell (a, b)
  // (x, y from the cell's corner (i, j)); 0 outside the truncation.
  void sub_weights(const TexelTriangle& tri, double w[kMaxRefinement][kMaxRefinement]) const;

  // Draws a cell with probability W_i·area_i/Z and a uniform point inside it (and so the
  // triangle holding it), from three uniforms in [0,1): u.x selects, (u.y, u.z) place. The density of t (texel-area measure)
  // is W_i/Z — see pdf(). Cost: a binary search over the rows' cumulative sums, then a walk
  // along one row (footprints of more than kMaxCachedRows rows walk the rows too).
  FootprintSample sample(glm::dvec3 u) const;
  double pdf(const TexelTriangle& tri) const { return weight(tri) / normalization(); }

  // Cells that may hold a triangle of positive weight: [cell_lo, cell_hi] inclusive.
  glm::i64vec2 cell_lo() const { return coarse_cell(m_cell_lo); }
  glm::i64vec2 cell_hi() const { return coarse_cell(m_cell_hi); }
  glm::dvec2 centre() const { return m_centre / double(m_refine); }  // texel coordinates
  glm::dmat2 covariance() const { return m_covariance * m_inv_refine2; }  // texel², after clamping
  glm::dmat2 precision() const {  // inverse covariance
    return m_refine == 1 ? m_precision : m_precision / m_inv_refine2;
  }
  double truncation() const { return m_truncation; }
  bool was_clamped() const { return m_clamped; }
  int width() const { return m_width; }
  int height() const { return m_height; }
  double cell_count() const {  // cells inside the truncation (refined: their sub-cells' area)
    ensure_rows();
    return m_cell_count * m_inv_refine2;
  }
  // The sub-lattice (strides (1, 1), offset 0 without subsampling).
  glm::i64vec2 stride() const { return m_stride; }
  bool subsampled() const { return m_stride.x > 1 || m_stride.y > 1; }
  glm::i64vec2 lattice_offset() const { return m_lattice_offset; }
  bool on_lattice(int64_t i, int64_t j) const {
    return floor_mod(i - m_lattice_offset.x, 0) == 0 && floor_mod(j - m_lattice_offset.y, 1) == 0;
  }
  // The first lattice index >= a along x (axis 0) or y (axis 1).
  int64_t first_on_lattice(int64_t a, int axis) const {
    return a + floor_mod(m_lattice_offset[axis] - a, axis);
  }
  // The strides the kernel of texel covariance `covariance` uses (see FootprintLattice).
  static glm::i64vec2 lattice_strides(const glm::dmat2& covariance, double sigma_per_stride);

  // The texel triangle holding the (unwrapped) texel-space point t.
  static TexelTriangle triangle_at(glm::dvec2 t);
  static glm::dvec2 centroid(const TexelTriangle& tri);
  // Where W of a triangle is taken: its cell's centre.
  static constexpr double kCellCentre = 0.5;
  static glm::dvec2 weight_point(const TexelTriangle& tri) {
    return glm::dvec2(double(tri.i) + kCellCentre, double(tri.j) + kCellCentre);
  }

 private:
  // The rows' ranges and running sums (and Z) are built on first use (normalization(),
  // sample(), pdf(), cell_count()): a query that finds no contributing triangle never
  // needs them. Before, contains() takes each row's range from its roots; after, from the
  // cache — the same integers. A kernel is used by one thread (a shading point's).
  void ensure_rows() const {
    if (!m_rows_ready) build_rows();
  }
  // Below, "cells" are the kernel's own: texel cells, or a refined kernel's sub-cells (in
  // sub-cell coordinates, n × texel coordinates: m_centre, m_covariance, m_precision,
  // m_cell_lo/hi, the rows and m_z are in them).
  glm::i64vec2 coarse_cell(glm::i64vec2 c) const {
    if (m_refine == 1) return c;
    const int64_t n = m_refine;
    auto floor_div = [n](int64_t a) { return a >= 0 ? a / n : -((-a + n - 1) / n); };
    return {floor_div(c.x), floor_div(c.y)};
  }
  bool refined_contains(const TexelTriangle& tri) const;
  void build_rows() const;
  int64_t floor_mod(int64_t a, int axis) const {
    const int64_t s = m_stride[axis];
    if (s == 1) return 0;
    const int64_t r = a % s;
    return r < 0 ? r + s : r;
  }
  // d² at the cell's centre (the weight is exp(−d²/2)).
  double mahalanobis2(const TexelTriangle& tri) const;
  // Inclusive range of lattice i with cell (i, j) inside the truncation ellipse, from the
  // roots of the row's quadratic: the single membership test (every sum, sample and
  // contains() agree on it exactly); false when the row is empty.
  bool row_range(int64_t j, int64_t* i_lo, int64_t* i_hi) const;
  double row_sum(int64_t j, int64_t i_lo, int64_t i_hi) const {
    return row_sum(row_walk(j, i_lo), i_lo, i_hi);
  }
  // The weights exp(−q_i/2) of row j from i_lo on in lattice steps s = s.x, by the
  // recurrence q(x+s) − q(x) = a(2dx·s + s²) + 2bs: two multiplications per term, no exp.
  struct RowWalk {
    double term, ratio, step;
    double next() {  // returns the current weight and advances to the next cell
      double w = term;
      term *= ratio;
      ratio *= step;
      return w;
    }
  };
  RowWalk row_walk(int64_t j, int64_t i_lo) const;
  double row_sum(RowWalk walk, int64_t i_lo, int64_t i_hi) const;

  // Row r = (j − j_first)/s.y of the cell lattice: its first i and the running sum of W over
  // rows 0..r (for sampling). Kept inline so a kernel needs no allocation.
  static constexpr int kMaxCachedRows = 256;
  struct Row {  // no initializers: only rows [0, m_row_count) are ever written and read
    int64_t i_lo;
    int64_t count;  // 0 for an empty row
    double cumulative;
  };
  mutable Row m_rows[kMaxCachedRows];
  mutable bool m_rows_ready = false;
  // The first weights of successive rows of one triangle kind, by recurrences over the
  // lattice instead of two exps per row (footprint.cpp).
  struct KernelWalker;
  // contains() from the cached rows (m_row_count ≤ kMaxCachedRows): no square root.
  bool cached_contains(const TexelTriangle& tri) const;
  int m_row_count = 0;     // rows in the lattice (may exceed kMaxCachedRows)
  int64_t m_first_row_j = 0;  // j of row 0
  glm::i64vec2 m_stride{1};
  glm::i64vec2 m_lattice_offset{0};
  double m_walk_step = 1.0;  // exp(−P₀₀ s.x²): RowWalk's constant second-order factor
  double m_inv_p00 = 1.0;    // 1 / P₀₀ (row_range)
  mutable double m_cell_count = 0.0;

  int m_width, m_height;
  glm::dvec2 m_centre;
  glm::dmat2 m_covariance, m_precision;
  double m_truncation;
  mutable double m_z = 0.0;
  bool m_clamped = false;
  int m_refine = 1;
  double m_inv_refine2 = 1.0;  // 1/n²: a sub-cell's area in texels
  glm::i64vec2 m_cell_lo, m_cell_hi;
};

}  // namespace glint
