// The discrete Gaussian footprint kernel (DESIGN §6, "Footprint").
#include <glint/ndf/footprint.h>

#include <algorithm>
#include <cmath>

namespace glint {
namespace {

constexpr double kOneThird = 1.0 / 3.0;
constexpr double kTwoThirds = 2.0 / 3.0;

// Centroid offset inside its cell of triangle k (see TexelTriangle).
glm::dvec2 centroid_offset(int k) {
  return k == 0 ? glm::dvec2(kTwoThirds, kOneThird) : glm::dvec2(kOneThird, kTwoThirds);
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

}  // namespace

Footprint Footprint::from_differentials(glm::dvec2 uv, glm::dvec2 duv_dx, glm::dvec2 duv_dy,
                                        double sigma_pixels, double truncation) {
  Footprint f;
  f.center = uv;
  double s2 = sigma_pixels * sigma_pixels;
  // σ² J Jᵀ with J's columns the one-pixel differentials.
  f.covariance = s2 * (glm::outerProduct(duv_dx, duv_dx) + glm::outerProduct(duv_dy, duv_dy));
  f.truncation = truncation;
  return f;
}

Footprint Footprint::isotropic_texels(glm::dvec2 uv, double sigma_texels, int width, int height,
                                      double truncation) {
  Footprint f;
  f.center = uv;
  f.covariance = glm::dmat2(sqr(sigma_texels / width), 0.0, 0.0, sqr(sigma_texels / height));
  f.truncation = truncation;
  return f;
}

FootprintKernel::FootprintKernel(const Footprint& footprint, int width, int height)
    : m_width(width), m_height(height), m_truncation(footprint.truncation) {
  m_center = glm::dvec2(footprint.center.x * width - 0.5, footprint.center.y * height - 0.5);
  glm::dmat2 scale(double(width), 0.0, 0.0, double(height));
  m_covariance = clamp_eigenvalues(scale * footprint.covariance * scale, 1.0, &m_clamped);
  m_precision = glm::inverse(m_covariance);

  double ex = m_truncation * std::sqrt(m_covariance[0][0]);
  double ey = m_truncation * std::sqrt(m_covariance[1][1]);
  m_cell_lo = glm::i64vec2(int64_t(std::floor(m_center.x - ex - 1.0)),
                           int64_t(std::floor(m_center.y - ey - 1.0)));
  m_cell_hi = glm::i64vec2(int64_t(std::ceil(m_center.x + ex)), int64_t(std::ceil(m_center.y + ey)));

  double sum = 0.0, count = 0.0;
  m_row_count = int(2 * (m_cell_hi.y - m_cell_lo.y + 1));
  for (int r = 0; r < m_row_count; ++r) {
    int64_t j = m_cell_lo.y + r / 2, lo, hi;
    int k = r % 2;
    Row row{0, 0, 0.0};
    if (row_range(j, k, &lo, &hi)) {
      sum += row_sum(j, k, lo, hi);
      count += double(hi - lo + 1);
      row.i_lo = lo;
      row.count = hi - lo + 1;
    }
    row.cumulative = sum;
    if (r < kMaxCachedRows) m_rows[r] = row;
  }
  m_texel_count = 0.5 * count;
  m_z = 0.5 * sum;  // every triangle has texel-space area 1/2
}

double FootprintKernel::weight_exponent(const TexelTriangle& tri) const {
  glm::dvec2 d = centroid(tri) - m_center;
  double q = m_precision[0][0] * d.x * d.x + 2.0 * m_precision[0][1] * d.x * d.y +
             m_precision[1][1] * d.y * d.y;
  return m_truncation * m_truncation - q;
}

double FootprintKernel::weight(const TexelTriangle& tri) const {
  double e = weight_exponent(tri);
  if (e < 0.0) return 0.0;
  return std::exp(-0.5 * (m_truncation * m_truncation - e));
}

bool FootprintKernel::row_range(int64_t j, int k, int64_t* i_lo, int64_t* i_hi) const {
  glm::dvec2 off = centroid_offset(k);
  double dy = double(j) + off.y - m_center.y;
  double a = m_precision[0][0], b = m_precision[0][1] * dy;
  double c = m_precision[1][1] * dy * dy - m_truncation * m_truncation;
  double disc = b * b - a * c;
  double mid = -b / a, half = disc > 0.0 ? std::sqrt(disc) / a : 0.0;
  int64_t lo = int64_t(std::ceil(m_center.x + mid - half - off.x));
  int64_t hi = int64_t(std::floor(m_center.x + mid + half - off.x));
  if (lo > hi) lo = hi = int64_t(std::llround(m_center.x + mid - off.x));
  // The quadratic's roots only suggest the range; contains() is the authority, so the
  // ends agree exactly with the per-triangle test used by the queries.
  auto in = [&](int64_t i) { return contains({i, j, k}); };
  while (in(lo - 1)) --lo;
  while (lo <= hi && !in(lo)) ++lo;
  while (in(hi + 1)) ++hi;
  while (hi >= lo && !in(hi)) --hi;
  *i_lo = lo;
  *i_hi = hi;
  return lo <= hi;
}

FootprintKernel::RowWalk FootprintKernel::row_walk(int64_t j, int k, int64_t i_lo) const {
  glm::dvec2 off = centroid_offset(k);
  double dy = double(j) + off.y - m_center.y;
  double dx = double(i_lo) + off.x - m_center.x;
  double a = m_precision[0][0], b = m_precision[0][1] * dy;
  double q = a * dx * dx + 2.0 * b * dx + m_precision[1][1] * dy * dy;
  return {std::exp(-0.5 * q), std::exp(-0.5 * (a * (2.0 * dx + 1.0) + 2.0 * b)), std::exp(-a)};
}

double FootprintKernel::row_sum(int64_t j, int k, int64_t i_lo, int64_t i_hi) const {
  RowWalk walk = row_walk(j, k, i_lo);
  double sum = 0.0;
  for (int64_t i = i_lo; i <= i_hi; ++i) sum += walk.next();
  return sum;
}

FootprintSample FootprintKernel::sample(glm::dvec3 u) const {
  const double target = u.x * (2.0 * m_z);  // in units of Σ W
  // The row: binary search of the cached running sums, else a walk over the rows.
  int r = -1;
  int64_t lo = 0, hi = -1;
  double before = 0.0;
  if (m_row_count <= kMaxCachedRows) {
    const Row* end = m_rows + m_row_count;
    const Row* it = std::upper_bound(m_rows, end, target,
                                     [](double t, const Row& row) { return t < row.cumulative; });
    if (it == end) it = end - 1;  // rounding: the target at the very end
    while (it > m_rows && it->count == 0) --it;
    r = int(it - m_rows);
    before = r > 0 ? m_rows[r - 1].cumulative : 0.0;
    lo = it->i_lo;
    hi = it->i_lo + it->count - 1;
  } else {
    double acc = 0.0;
    for (int q = 0; q < m_row_count; ++q) {
      int64_t qlo, qhi;
      if (!row_range(m_cell_lo.y + q / 2, q % 2, &qlo, &qhi)) continue;
      double row = row_sum(m_cell_lo.y + q / 2, q % 2, qlo, qhi);
      r = q;
      lo = qlo;
      hi = qhi;
      before = acc;
      if (acc + row > target) break;
      acc += row;
    }
  }
  const int64_t j = m_cell_lo.y + r / 2;
  const int k = r % 2;
  // Walk the row with the same recurrence as row_sum.
  RowWalk walk = row_walk(j, k, lo);
  double acc = before;
  int64_t i = lo;
  for (; i < hi; ++i) {
    if (acc + walk.term > target) break;
    acc += walk.next();
  }
  TexelTriangle chosen{i, j, k};
  // Uniform point in the triangle: (max, min) lies below the diagonal (k = 0).
  double p = std::max(u.y, u.z), q = std::min(u.y, u.z);
  glm::dvec2 local = k == 0 ? glm::dvec2(p, q) : glm::dvec2(q, p);
  return {chosen, glm::dvec2(double(i), double(j)) + local};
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
