#include "support/numerical_integration.h"

#include <cmath>
#include <queue>
#include <vector>

namespace glint::test {
namespace {

// 7–15 Gauss–Kronrod nodes and weights on [-1, 1] (Kronrod 1965; QUADPACK's table).
constexpr double kGkX[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                            0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                            0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                            0.207784955007898467600689403773245, 0.0};
constexpr double kGkW[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                            0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                            0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                            0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kGW[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                           0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Interval {
  double a, b;
  long double value;
  double error;
  bool operator<(const Interval& o) const { return error < o.error; }
};

Interval gk15(const std::function<double(double)>& f, double a, double b) {
  const double m = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(m);
  long double k = (long double)kGkW[7] * fc, g = (long double)kGW[3] * fc;
  for (int i = 0; i < 7; ++i) {
    long double fs = (long double)f(m - h * kGkX[i]) + (long double)f(m + h * kGkX[i]);
    k += kGkW[i] * fs;
    if (i & 1) g += kGW[i / 2] * fs;
  }
  return {a, b, k * h, (double)std::fabs((k - g) * h)};
}

// 7-point degree-5 rule (Radon): barycentric points and weights.
struct Rule7 {
  double b[7][3];
  double w[7];
  Rule7() {
    const double s15 = std::sqrt(15.0);
    const double a1 = (6.0 - s15) / 21.0, a2 = (6.0 + s15) / 21.0;
    const double w1 = (155.0 - s15) / 1200.0, w2 = (155.0 + s15) / 1200.0;
    const double pts[7][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3},
                              {a1, a1, 1 - 2 * a1}, {a1, 1 - 2 * a1, a1}, {1 - 2 * a1, a1, a1},
                              {a2, a2, 1 - 2 * a2}, {a2, 1 - 2 * a2, a2}, {1 - 2 * a2, a2, a2}};
    const double ws[7] = {9.0 / 40, w1, w1, w1, w2, w2, w2};
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 3; ++j) b[i][j] = pts[i][j];
      w[i] = ws[i];
    }
  }
};

const Rule7& rule7() {
  static const Rule7 r;
  return r;
}

struct Tri {
  glm::dvec2 p[3];
  long double value;  // Σ of the 4 children's rule values
  double error;
  bool operator<(const Tri& o) const { return error < o.error; }
};

long double apply_rule(const std::function<double(glm::dvec2)>& f, const glm::dvec2 p[3]) {
  const Rule7& r = rule7();
  const double area = 0.5 * std::abs((p[1].x - p[0].x) * (p[2].y - p[0].y) -
                                     (p[1].y - p[0].y) * (p[2].x - p[0].x));
  long double sum = 0.0L;
  for (int i = 0; i < 7; ++i) {
    glm::dvec2 q = r.b[i][0] * p[0] + r.b[i][1] * p[1] + r.b[i][2] * p[2];
    sum += (long double)r.w[i] * f(q);
  }
  return sum * area;
}

void children(const glm::dvec2 p[3], glm::dvec2 out[4][3]) {
  const glm::dvec2 m01 = 0.5 * (p[0] + p[1]), m12 = 0.5 * (p[1] + p[2]), m20 = 0.5 * (p[2] + p[0]);
  const glm::dvec2 c[4][3] = {{p[0], m01, m20}, {m01, p[1], m12}, {m20, m12, p[2]}, {m12, m20, m01}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = c[i][j];
}

// A triangle with its refined value and error estimate (5 rule applications).
Tri make_tri(const std::function<double(glm::dvec2)>& f, const glm::dvec2 p[3], long* evals) {
  Tri t;
  for (int j = 0; j < 3; ++j) t.p[j] = p[j];
  long double coarse = apply_rule(f, p);
  glm::dvec2 ch[4][3];
  children(p, ch);
  long double fine = 0.0L;
  for (auto& c : ch) fine += apply_rule(f, c);
  *evals += 35;
  t.value = fine;
  t.error = (double)std::fabs(fine - coarse);
  return t;
}

}  // namespace

IntegrationResult integrate_1d(const std::function<double(double)>& f, double a, double b,
                               const IntegrationOptions& options) {
  IntegrationResult res;
  if (a == b) {
    res.converged = true;
    return res;
  }
  std::priority_queue<Interval> heap;
  heap.push(gk15(f, a, b));
  long double total = heap.top().value;
  long double error = heap.top().error;
  res.evaluations = 15;
  int regions = 1;
  while (true) {
    if (error <= std::max((long double)options.abs_tol, options.rel_tol * std::fabs(total))) {
      res.converged = true;
      break;
    }
    if (regions >= options.max_regions) break;
    Interval w = heap.top();
    heap.pop();
    double m = 0.5 * (w.a + w.b);
    Interval l = gk15(f, w.a, m), r = gk15(f, m, w.b);
    res.evaluations += 30;
    total += l.value + r.value - w.value;
    error += (long double)l.error + r.error - w.error;
    heap.push(l);
    heap.push(r);
    ++regions;
  }
  // Re-sum to remove drift from the incremental updates.
  total = 0.0L;
  error = 0.0L;
  while (!heap.empty()) {
    total += heap.top().value;
    error += heap.top().error;
    heap.pop();
  }
  res.value = (double)total;
  res.error = (double)error;
  return res;
}

IntegrationResult integrate_triangle(const std::function<double(glm::dvec2)>& f, glm::dvec2 p0,
                                     glm::dvec2 p1, glm::dvec2 p2,
                                     const IntegrationOptions& options) {
  IntegrationResult res;
  // Subdivide the barycentric domain (the standard triangle) rather than the triangle
  // itself: midpoints and areas of children then stay exact even for slivers far from the
  // origin. Points and the Jacobian are formed in long double.
  const long double e1x = (long double)p1.x - p0.x, e1y = (long double)p1.y - p0.y;
  const long double e2x = (long double)p2.x - p0.x, e2y = (long double)p2.y - p0.y;
  const long double jac = std::fabs(e1x * e2y - e1y * e2x);  // 2 × area
  if (jac == 0.0L) {
    res.converged = true;
    return res;
  }
  auto g = [&](glm::dvec2 b) {
    glm::dvec2 s((double)(p0.x + b.x * e1x + b.y * e2x), (double)(p0.y + b.x * e1y + b.y * e2y));
    return f(s);
  };
  const std::function<double(glm::dvec2)> gf = g;
  const glm::dvec2 p[3] = {glm::dvec2(0.0), glm::dvec2(1.0, 0.0), glm::dvec2(0.0, 1.0)};
  std::priority_queue<Tri> heap;
  heap.push(make_tri(gf, p, &res.evaluations));
  long double total = heap.top().value;
  long double error = heap.top().error;
  int regions = 1;
  while (true) {
    if (error * jac <= std::max((long double)options.abs_tol, options.rel_tol * std::fabs(total) * jac)) {
      res.converged = true;
      break;
    }
    if (regions >= options.max_regions) break;
    Tri w = heap.top();
    heap.pop();
    glm::dvec2 ch[4][3];
    children(w.p, ch);
    total -= w.value;
    error -= w.error;
    for (auto& c : ch) {
      Tri t = make_tri(gf, c, &res.evaluations);
      total += t.value;
      error += t.error;
      heap.push(t);
    }
    regions += 3;
  }
  total = 0.0L;
  error = 0.0L;
  while (!heap.empty()) {
    total += heap.top().value;
    error += heap.top().error;
    heap.pop();
  }
  res.value = (double)(total * jac);
  res.error = (double)(error * jac);
  return res;
}

IntegrationResult integrate_rectangle(const std::function<double(glm::dvec2)>& f, glm::dvec2 lo,
                                      glm::dvec2 hi, const IntegrationOptions& options) {
  IntegrationOptions half = options;
  half.abs_tol = 0.5 * options.abs_tol;
  half.max_regions = std::max(1, options.max_regions / 2);
  IntegrationResult a = integrate_triangle(f, lo, glm::dvec2(hi.x, lo.y), hi, half);
  IntegrationResult b = integrate_triangle(f, lo, hi, glm::dvec2(lo.x, hi.y), half);
  IntegrationResult r;
  r.value = a.value + b.value;
  r.error = a.error + b.error;
  r.evaluations = a.evaluations + b.evaluations;
  r.converged = a.converged && b.converged;
  return r;
}

}  // namespace glint::test
