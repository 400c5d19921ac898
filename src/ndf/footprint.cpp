// The discrete Gaussian footprint kernel (docs/method.md §5).
#include <glint/ndf/footprint.h>

#include <algorithm>
#include <cmath>

namespace glint {
namespace {

constexpr double kOneThird = 1.0 / 3.0;
constexpr double kTwoThirds = 2.0 / 3.0;
constexpr double kLatticeTruncation = 5.0;  // subsampled kernels (footprint.h)
constexpr double kMinLatticeCells = 9.0;  // s.x s.y below 9 saves little against 5σ

// Centroid offset inside its cell of triangle k (see TexelTriangle).
glm::dvec2 centroid_offset(int k) {
  return k == 0 ? glm::dvec2(kTwoThirds, kOneThird) : glm::dvec2(kOneThird, kTwoThirds);
}

double smallest_eigenvalue(const glm::dmat2& m) {
  const double a = m[0][0], b = 0.5 * (m[0][1] + m[1][0]), d = m[1][1];
  return 0.5 * (a + d) - std::sqrt(0.25 * sqr(a - d) + b * b);
}

// Raises the eigenvalues of a symmetric 2×2 matrix to at least `lo`.
glm::dmat2 clamp_eigenvalues(const glm::dmat2& m, double lo, bool* clamped) {
  double a = m[0][0], b = 0.5 * (m[0][1] + m[1][0]), d = m[1][1];
  double mean = 0.5 * (a + d), half = std::sqrt(0.25 * sqr(a - d) + b * b);
  double l0 = mean + half, l1 = mean - half;  // l0 >= l1
  *clamped = !(l1 >= lo);
  if (!*clamped) return glm::dmat2(a, b, b, d);
  // Eigenvector of l0 (unit); the other is its perpendicular.
  glm::dvec2 v0 = std::abs(b) > 1e-300 ? glm::normalize(glm::dvec2(l0 - d, b))
                                       : (a >= d ? glm::dvec2(1, 0) : glm::dvec2(0, 1));
  glm::dvec2 v1(-v0.y, v0.x);
  l0 = std::isfinite(l0) ? std::max(l0, lo) : lo;
  l1 = lo;
  return l0 * glm::outerProduct(v0, v0) + l1 * glm::outerProduct(v1, v1);
}

// min over nonzero dual-lattice vectors k = (m/s.x, n/s.y) of kᵀΣk >= c²? Only the m with
// |m| ≤ c s.x / √λ_min can fail (kᵀΣk ≥ λ_min |k|²), and for each m the quadratic in n is
// smallest next to its vertex.
bool dual_lattice_clear(const glm::dmat2& cov, double lambda_min, glm::i64vec2 s, double c2) {
  const double sxx = cov[0][0], sxy = cov[0][1], syy = cov[1][1];
  const double mmax = std::floor(std::sqrt(c2 / lambda_min) * double(s.x));
  for (double m = 0.0; m <= mmax; m += 1.0) {
    const double kx = m / double(s.x);
    // kᵀΣk = sxx kx² + 2 sxy kx ky + syy ky², ky = n / s.y; vertex at ky = −sxy kx / syy.
    const double n0 = std::floor(-sxy * kx / syy * double(s.y));
    for (double n = n0 - 1.0; n <= n0 + 2.0; n += 1.0) {
      if (m == 0.0 && n == 0.0) continue;
      const double ky = n / double(s.y);
      if (sxx * kx * kx + 2.0 * sxy * kx * ky + syy * ky * ky < c2) return false;
    }
  }
  return true;
}

}  // namespace

glm::i64vec2 FootprintKernel::lattice_strides(const glm::dmat2& cov, double c) {
  const double a = cov[0][0], d = cov[1][1];
  const double lambda_min = std::max(smallest_eigenvalue(cov), 1e-12);
  const double c2 = c * c;
  const double max_x = std::min(std::floor(std::sqrt(a) / c), 1e9);
  const double max_y = std::min(std::floor(std::sqrt(d) / c), 1e9);
  if (max_x * max_y < kMinLatticeCells) return glm::i64vec2(1);  // no candidate can qualify
  glm::i64vec2 best(1);
  double best_n = 1.0;
  auto consider = [&](double sx, double sy) {
    sx = std::max(1.0, std::floor(sx));
    sy = std::max(1.0, std::floor(sy));
    if (sx * sy <= best_n) return;
    const glm::i64vec2 s{int64_t(sx), int64_t(sy)};
    if (dual_lattice_clear(cov, lambda_min, s, c2)) {
      best = s;
      best_n = sx * sy;
    }
  };
  // Candidates: the per-axis maxima scaled down (axis-aligned and mildly rotated
  // footprints), one axis only (grazing footprints along a diagonal), isotropic.
  for (double t = 1.0; t >= 0.09; t *= 0.8) consider(t * max_x, t * max_y);
  for (double t = 1.0; t >= 0.09; t *= 0.8) {
    consider(t * max_x, 1.0);
    consider(1.0, t * max_y);
  }
  consider(std::sqrt(lambda_min) / c, std::sqrt(lambda_min) / c);
  return best_n >= kMinLatticeCells ? best : glm::i64vec2(1);
}

Footprint Footprint::from_differentials(glm::dvec2 uv, glm::dvec2 duv_dx, glm::dvec2 duv_dy,
                                        double sigma_pixels, double truncation) {
  Footprint f;
  f.centre = uv;
  double s2 = sigma_pixels * sigma_pixels;
  // σ² J Jᵀ with J's columns the one-pixel differentials.
  f.covariance = s2 * (glm::outerProduct(duv_dx, duv_dx) + glm::outerProduct(duv_dy, duv_dy));
  f.truncation = truncation;
  return f;
}

Footprint Footprint::isotropic_texels(glm::dvec2 uv, double sigma_texels, int width, int height,
                                      double truncation) {
  Footprint f;
  f.centre = uv;
  f.covariance = glm::dmat2(sqr(sigma_texels / width), 0.0, 0.0, sqr(sigma_texels / height));
  f.truncation = truncation;
  return f;
}

// Walks the lattice cell (i, j) along the rows' first cells with
// W = exp(−q/2) and its ratios to the next lattice point right (R) and down (C): moving
// right multiplies W by R, R by e^(−P₀₀ s.x²), C by e^(−P₀₁ s.x s.y); moving down multiplies
// W by C, C by e^(−P₁₁ s.y²), R by e^(−P₀₁ s.x s.y) (q is quadratic). The rows' first
// cells follow the truncation ellipse's edge, a few steps apart; longer moves (the
// ellipse's top and bottom, sheared lattices) restart from exps.
struct FootprintKernel::KernelWalker {
  static constexpr int64_t kMaxSteps = 6;
  const FootprintKernel& f;
  bool started = false;
  int64_t i = 0, j = 0;
  double w = 0.0, right = 0.0, down = 0.0;
  double e_xx, inv_e_xx, e_xy, inv_e_xy, e_yy;

  explicit KernelWalker(const FootprintKernel& kernel) : f(kernel) {
    const double sx = double(f.m_stride.x), sy = double(f.m_stride.y);
    e_xx = f.m_walk_step;
    inv_e_xx = 1.0 / e_xx;
    e_xy = std::exp(-f.m_precision[0][1] * sx * sy);
    inv_e_xy = 1.0 / e_xy;
    e_yy = std::exp(-f.m_precision[1][1] * sy * sy);
  }

  void restart(int64_t ri, int64_t rj) {
    const double dx = double(ri) + kCellCentre - f.m_centre.x, dy = double(rj) + kCellCentre - f.m_centre.y;
    const double a = f.m_precision[0][0], b = f.m_precision[0][1], d = f.m_precision[1][1];
    const double sx = double(f.m_stride.x), sy = double(f.m_stride.y);
    w = std::exp(-0.5 * (a * dx * dx + 2.0 * b * dx * dy + d * dy * dy));
    right = std::exp(-0.5 * (a * sx * (2.0 * dx + sx) + 2.0 * b * sx * dy));
    down = std::exp(-0.5 * (d * sy * (2.0 * dy + sy) + 2.0 * b * sy * dx));
    i = ri;
    j = rj;
    started = true;
  }

  // The RowWalk of row rj from its first lattice cell ri (rows in increasing order).
  RowWalk row_start(int64_t rj, int64_t ri) {
    const int64_t sx = f.m_stride.x, sy = f.m_stride.y;
    const int64_t steps = (rj - j) / sy + std::abs(ri - i) / sx;
    if (!started || rj < j || steps > kMaxSteps) {
      restart(ri, rj);
    } else {
      for (; j < rj; j += sy) {
        w *= down;
        down *= e_yy;
        right *= e_xy;
      }
      for (; i < ri; i += sx) {
        w *= right;
        right *= e_xx;
        down *= e_xy;
      }
      for (; i > ri; i -= sx) {
        right *= inv_e_xx;
        w /= right;
        down *= inv_e_xy;
      }
      if (!(w > 1e-250)) restart(ri, rj);  // never reached with σ ≥ 1 texel; a guard
    }
    return {w, right, e_xx};
  }
};

FootprintKernel::FootprintKernel(const Footprint& footprint, int width, int height,
                                 const FootprintLattice& lattice)
    : m_width(width), m_height(height), m_truncation(footprint.truncation) {
  m_centre = glm::dvec2(footprint.centre.x * width - 0.5, footprint.centre.y * height - 0.5);
  glm::dmat2 scale(double(width), 0.0, 0.0, double(height));
  glm::dmat2 covariance = scale * footprint.covariance * scale;
  // Narrower than a texel: refined into n × n sub-cells (footprint.h, FootprintLattice), the
  // kernel's own cells from here on.
  if (lattice.max_refinement > 1) {
    const double lambda_min = smallest_eigenvalue(covariance);
    if (!(lambda_min >= 1.0)) {
      const double n = lambda_min > 0.0 ? std::ceil(1.0 / std::sqrt(lambda_min)) : double(kMaxRefinement);
      m_refine = int(std::clamp(n, 2.0, double(std::min(lattice.max_refinement, kMaxRefinement))));
      m_inv_refine2 = 1.0 / (double(m_refine) * double(m_refine));
      m_centre *= double(m_refine);
      covariance *= double(m_refine) * double(m_refine);
    }
  }
  m_covariance = clamp_eigenvalues(covariance, 1.0, &m_clamped);
  m_precision = glm::inverse(m_covariance);

  if (lattice.sigma_per_stride > 0.0 && m_refine == 1) {
    m_stride = lattice_strides(m_covariance, lattice.sigma_per_stride);
    const glm::dvec2 u = glm::clamp(lattice.u, 0.0, 1.0);
    m_lattice_offset = glm::min(glm::i64vec2(u * glm::dvec2(m_stride)), m_stride - int64_t(1));
    // A wider truncation makes the lattice sums track the full ones (footprint.h).
    if (subsampled()) m_truncation = std::max(m_truncation, kLatticeTruncation);
  }

  m_walk_step = std::exp(-m_precision[0][0] * double(m_stride.x) * double(m_stride.x));
  m_inv_p00 = 1.0 / m_precision[0][0];

  double ex = m_truncation * std::sqrt(m_covariance[0][0]);
  double ey = m_truncation * std::sqrt(m_covariance[1][1]);
  m_cell_lo = glm::i64vec2(int64_t(std::floor(m_centre.x - ex - 1.0)),
                           int64_t(std::floor(m_centre.y - ey - 1.0)));
  m_cell_hi = glm::i64vec2(int64_t(std::ceil(m_centre.x + ex)), int64_t(std::ceil(m_centre.y + ey)));

  m_first_row_j = first_on_lattice(m_cell_lo.y, 1);
  m_row_count = m_first_row_j > m_cell_hi.y ? 0 : int((m_cell_hi.y - m_first_row_j) / m_stride.y + 1);
}

void FootprintKernel::build_rows() const {
  double sum = 0.0, count = 0.0;
  KernelWalker walker(*this);
  for (int r = 0; r < m_row_count; ++r) {
    const int64_t j = m_first_row_j + r * m_stride.y;
    int64_t lo, hi;
    Row row{0, 0, 0.0};
    if (row_range(j, &lo, &hi)) {
      sum += row_sum(walker.row_start(j, lo), lo, hi);
      row.i_lo = lo;
      row.count = (hi - lo) / m_stride.x + 1;
      count += double(row.count);
    }
    row.cumulative = sum;
    if (r < kMaxCachedRows) m_rows[r] = row;
  }
  m_cell_count = count;  // cells: two triangles of area 1/2 each
  m_z = sum;
  m_rows_ready = true;
}

double FootprintKernel::mahalanobis2(const TexelTriangle& tri) const {
  // cell centre − kernel centre, inlined (hot).
  const glm::dvec2 d(double(tri.i) + kCellCentre - m_centre.x, double(tri.j) + kCellCentre - m_centre.y);
  return m_precision[0][0] * d.x * d.x + 2.0 * m_precision[0][1] * d.x * d.y +
         m_precision[1][1] * d.y * d.y;
}

bool FootprintKernel::cached_contains(const TexelTriangle& tri) const {
  int64_t r = tri.j - m_first_row_j;
  if (r < 0) return false;
  if (m_stride.y > 1) {
    if (r % m_stride.y != 0) return false;
    r /= m_stride.y;
  }
  if (r >= m_row_count) return false;
  const Row& row = m_rows[r];
  int64_t di = tri.i - row.i_lo;
  if (row.count == 0 || di < 0) return false;
  if (m_stride.x > 1) {
    if (di % m_stride.x != 0) return false;
    di /= m_stride.x;
  }
  return di < row.count;
}

bool FootprintKernel::refined_contains(const TexelTriangle& tri) const {
  const int64_t n = m_refine, i0 = tri.i * n, j0 = tri.j * n;
  for (int64_t j = j0; j < j0 + n; ++j) {
    int64_t lo, hi;
    if (row_range(j, &lo, &hi) && lo <= i0 + n - 1 && hi >= i0) return true;
  }
  return false;
}

void FootprintKernel::sub_weights(const TexelTriangle& tri, double w[kMaxRefinement][kMaxRefinement]) const {
  const int n = m_refine;
  const int64_t i0 = tri.i * n, j0 = tri.j * n;
  for (int b = 0; b < n; ++b) {
    for (int a = 0; a < n; ++a) w[b][a] = 0.0;
    int64_t lo, hi;
    if (!row_range(j0 + b, &lo, &hi)) continue;
    lo = std::max(lo, i0);
    hi = std::min(hi, i0 + n - 1);
    if (lo > hi) continue;
    RowWalk walk = row_walk(j0 + b, lo);
    for (int64_t i = lo; i <= hi; ++i) w[b][i - i0] = walk.next();
  }
}

bool FootprintKernel::contains(const TexelTriangle& tri) const {
  if (m_refine > 1) return refined_contains(tri);
  if (m_rows_ready && m_row_count <= kMaxCachedRows) return cached_contains(tri);
  int64_t lo, hi;
  return row_range(tri.j, &lo, &hi) && tri.i >= lo && tri.i <= hi &&
         (!subsampled() || on_lattice(tri.i, tri.j));
}

double FootprintKernel::weight(const TexelTriangle& tri) const {
  if (!contains(tri)) return 0.0;
  if (m_refine == 1) return std::exp(-0.5 * mahalanobis2(tri));
  // The mean W of the triangle's n² sub-triangles: sub-cells (a, b) below the diagonal
  // (a > b) lie in triangle 0, above it in 1, and those on it give one half to each.
  double w[kMaxRefinement][kMaxRefinement];
  sub_weights(tri, w);
  double sum = 0.0;
  for (int b = 0; b < m_refine; ++b)
    for (int a = 0; a < m_refine; ++a)
      if (a == b) sum += w[b][a];
      else if ((a > b) == (tri.k == 0)) sum += 2.0 * w[b][a];
  return sum * m_inv_refine2;
}

bool FootprintKernel::row_range(int64_t j, int64_t* i_lo, int64_t* i_hi) const {
  if (m_stride.y > 1 && floor_mod(j - m_lattice_offset.y, 1) != 0) return false;
  const double dy = double(j) + kCellCentre - m_centre.y;
  // Row quadratic in dx = i + ½ − c.x: a dx² + 2 b dx + c <= 0 inside.
  const double a = m_precision[0][0], b = m_precision[0][1] * dy;
  const double c = m_precision[1][1] * dy * dy - m_truncation * m_truncation;
  const double disc = b * b - a * c;
  if (!(disc >= 0.0)) return false;
  const double mid = m_centre.x - kCellCentre - b * m_inv_p00, half = std::sqrt(disc) * m_inv_p00;
  // Snapped to the lattice: lo up, hi down.
  const int64_t lo = first_on_lattice(int64_t(std::ceil(mid - half)), 0);
  int64_t hi = int64_t(std::floor(mid + half));
  hi -= floor_mod(hi - m_lattice_offset.x, 0);
  *i_lo = lo;
  *i_hi = hi;
  return lo <= hi;
}

FootprintKernel::RowWalk FootprintKernel::row_walk(int64_t j, int64_t i_lo) const {
  const double dy = double(j) + kCellCentre - m_centre.y;
  const double dx = double(i_lo) + kCellCentre - m_centre.x;
  const double a = m_precision[0][0], b = m_precision[0][1] * dy;
  const double q = a * dx * dx + 2.0 * b * dx + m_precision[1][1] * dy * dy;
  const double s = double(m_stride.x);
  return {std::exp(-0.5 * q), std::exp(-0.5 * (a * s * (2.0 * dx + s) + 2.0 * b * s)), m_walk_step};
}

double FootprintKernel::row_sum(RowWalk walk, int64_t i_lo, int64_t i_hi) const {
  const int64_t n = (i_hi - i_lo) / m_stride.x + 1;
  if (n < 8) {
    double sum = 0.0;
    for (int64_t m = 0; m < n; ++m) sum += walk.next();
    return sum;
  }
  // Four interleaved chains (the single recurrence is latency-bound): chain l holds the
  // terms m ≡ l (mod 4), stepping by T(x + 4s) = T(x) R(x), R(x) = Π₀³ ratio(x + ls) =
  // ratio(x)⁴ step⁶, and R(x + 4s) = R(x) step¹⁶.
  double t[4], r[4];
  const double step = walk.step, step2 = step * step, step4 = step2 * step2;
  const double step6 = step4 * step2, step16 = step4 * step4 * step4 * step4;
  for (int l = 0; l < 4; ++l) {
    t[l] = walk.term;
    const double r2 = walk.ratio * walk.ratio;
    r[l] = r2 * r2 * step6;
    walk.next();
  }
  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  int64_t m = 0;
  for (; m + 4 <= n; m += 4)
    for (int l = 0; l < 4; ++l) {
      sum[l] += t[l];
      t[l] *= r[l];
      r[l] *= step16;
    }
  for (int l = 0; m < n; ++m, ++l) sum[0] += t[l];  // the last < 4 terms
  return (sum[0] + sum[1]) + (sum[2] + sum[3]);
}

FootprintSample FootprintKernel::sample(glm::dvec3 u) const {
  ensure_rows();
  const double target = u.x * m_z;  // Σ W over cells (each of area 1)
  // The row: binary search of the cached running sums, else a walk over the rows.
  int r = -1;
  int64_t lo = 0, hi = -1;
  double before = 0.0;
  if (m_row_count <= kMaxCachedRows) {
    const Row* rows = m_rows;
    const Row* end = rows + m_row_count;
    const Row* it = std::upper_bound(rows, end, target,
                                     [](double t, const Row& row) { return t < row.cumulative; });
    if (it == end) it = end - 1;  // rounding: the target at the very end
    while (it > rows && it->count == 0) --it;
    r = int(it - rows);
    before = r > 0 ? rows[r - 1].cumulative : 0.0;
    lo = it->i_lo;
    hi = it->i_lo + (it->count - 1) * m_stride.x;
  } else {
    double acc = 0.0;
    for (int q = 0; q < m_row_count; ++q) {
      const int64_t qj = m_first_row_j + q * m_stride.y;
      int64_t qlo, qhi;
      if (!row_range(qj, &qlo, &qhi)) continue;
      double row = row_sum(qj, qlo, qhi);
      r = q;
      lo = qlo;
      hi = qhi;
      before = acc;
      if (acc + row > target) break;
      acc += row;
    }
  }
  const int64_t j = m_first_row_j + r * m_stride.y;
  // Walk the row with the same recurrence as row_sum.
  RowWalk walk = row_walk(j, lo);
  double acc = before;
  int64_t i = lo;
  for (; i < hi; i += m_stride.x) {
    if (acc + walk.term > target) break;
    acc += walk.next();
  }
  // A uniform point in the cell; its triangle: k = 0 below the diagonal (TexelTriangle).
  const glm::dvec2 local(u.y, u.z);
  if (m_refine > 1) {  // a sub-cell: the point in texel coordinates, and its texel triangle
    const glm::dvec2 t = (glm::dvec2(double(i), double(j)) + local) / double(m_refine);
    return {triangle_at(t), t};
  }
  return {TexelTriangle{i, j, local.x >= local.y ? 0 : 1}, glm::dvec2(double(i), double(j)) + local};
}

TexelTriangle FootprintKernel::triangle_at(glm::dvec2 t) {
  double fx = std::floor(t.x), fy = std::floor(t.y);
  int k = (t.x - fx) >= (t.y - fy) ? 0 : 1;
  return {int64_t(fx), int64_t(fy), k};
}

glm::dvec2 FootprintKernel::centroid(const TexelTriangle& tri) {
  return glm::dvec2(double(tri.i), double(tri.j)) + centroid_offset(tri.k);
}

}  // namespace glint
