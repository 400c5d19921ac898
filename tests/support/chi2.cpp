#include "support/chi2.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

namespace glint::test {
namespace {

// Gauss–Legendre nodes and weights on [0, 1] (Newton on the Legendre recurrence).
void gauss_legendre(int n, std::vector<double>* x, std::vector<double>* w) {
  x->assign(n, 0.0);
  w->assign(n, 0.0);
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i) {
    double z = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = 0.0;
      for (int k = 1; k <= n; ++k) {
        double p2 = p1;
        p1 = p0;
        p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
      }
      dp = n * (z * p0 - p1) / (z * z - 1.0);
      double dz = p0 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    (*x)[i] = 0.5 * (1.0 - z);
    (*w)[i] = 1.0 / ((1.0 - z * z) * dp * dp);  // = 2/((1-z²)p'²) on [-1,1], halved
  }
}

// Adaptive Simpson with a minimum depth (so a small feature inside the interval is not
// missed by the first five points) and a maximum depth.
template <class F>
double simpson_rec(const F& f, double a, double b, double fa, double fm, double fb, double whole,
                   double eps, int depth, int min_depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || (min_depth <= 0 && std::abs(delta) <= 15.0 * eps))
    return left + right + delta / 15.0;
  return simpson_rec(f, a, m, fa, flm, fm, left, 0.5 * eps, depth - 1, min_depth - 1) +
         simpson_rec(f, m, b, fm, frm, fb, right, 0.5 * eps, depth - 1, min_depth - 1);
}

template <class F>
double simpson(const F& f, double a, double b, double rel_tol, int max_depth) {
  const double fa = f(a), fm = f(0.5 * (a + b)), fb = f(b);
  const double whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
  // Tolerance relative to a rough magnitude; the floor keeps zero integrals finite.
  const double mag = (b - a) * (std::abs(fa) + std::abs(fm) + std::abs(fb)) / 3.0;
  const double eps = rel_tol * mag + 1e-300;
  return simpson_rec(f, a, b, fa, fm, fb, whole, eps, max_depth, 3);
}

inline double sqr_helper(double x) { return x * x; }

struct Bin {
  double observed = 0.0, expected = 0.0;
};

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, a);
  return buf;
}

}  // namespace

double regularized_gamma_q(double a, double x) {
  if (!(a > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (!(x > 0.0)) return 1.0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {
    // Series for P(a, x) = e^-x x^a / Γ(a+1) Σ x^n / ((a+1)…(a+n)).
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-17) break;
    }
    return std::clamp(1.0 - sum * std::exp(log_prefix), 0.0, 1.0);
  }
  // Continued fraction for Q(a, x), modified Lentz.
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return std::clamp(std::exp(log_prefix) * h, 0.0, 1.0);
}

double chi2_survival(double statistic, int dof) {
  if (dof <= 0) return 1.0;
  return regularized_gamma_q(0.5 * dof, 0.5 * statistic);
}

Chi2Result chi2_test(const std::vector<glm::dvec2>& samples,
                     const std::function<double(glm::dvec2)>& pdf, const Chi2Domain& domain,
                     const Chi2Options& options) {
  Chi2Result res;
  const int nx = domain.nx, ny = domain.ny, ncell = nx * ny;
  const glm::dvec2 size = domain.hi - domain.lo;
  const glm::dvec2 cell = size / glm::dvec2(nx, ny);
  const double n_total = double(samples.size());

  // Observed counts; index ncell is the outside cell.
  std::vector<double> observed(ncell + 1, 0.0);
  for (const glm::dvec2& p : samples) {
    glm::dvec2 q = (p - domain.lo) / cell;
    if (!(q.x >= 0.0 && q.y >= 0.0 && q.x < nx && q.y < ny)) {
      observed[ncell] += 1.0;
      continue;
    }
    int ix = std::min(int(q.x), nx - 1), iy = std::min(int(q.y), ny - 1);
    observed[iy * nx + ix] += 1.0;
  }

  // Integrals of the pdf over the cells.
  std::vector<double> integral(ncell, 0.0);
  std::vector<double> gx, gw;
  if (options.integrator == Chi2Integrator::GaussLegendre)
    gauss_legendre(std::max(1, options.resolution), &gx, &gw);
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const glm::dvec2 c0 = domain.lo + glm::dvec2(ix, iy) * cell, c1 = c0 + cell;
      double v = 0.0;
      if (options.integrator == Chi2Integrator::GaussLegendre) {
        for (size_t j = 0; j < gx.size(); ++j)
          for (size_t i = 0; i < gx.size(); ++i)
            v += gw[i] * gw[j] * pdf(glm::dvec2(c0.x + gx[i] * cell.x, c0.y + gx[j] * cell.y));
        v *= cell.x * cell.y;
      } else {
        auto inner = [&](double x) {
          auto fy = [&](double y) { return pdf(glm::dvec2(x, y)); };
          return simpson(fy, c0.y, c1.y, options.simpson_tolerance, options.simpson_max_depth);
        };
        v = simpson(inner, c0.x, c1.x, options.simpson_tolerance, options.simpson_max_depth);
      }
      integral[iy * nx + ix] = v;
    }
  }
  const double sum_integral = std::accumulate(integral.begin(), integral.end(), 0.0);
  res.pdf_integral = sum_integral;

  // Expected counts.
  std::vector<double> expected(ncell + 1, 0.0);
  bool use_outside = options.pdf_normalized;
  double n_used = n_total;
  if (options.pdf_normalized) {
    for (int i = 0; i < ncell; ++i) expected[i] = n_total * integral[i];
    expected[ncell] = n_total * std::max(0.0, 1.0 - sum_integral);
  } else {
    n_used = n_total - observed[ncell];
    const double scale = sum_integral > 0.0 ? n_used / sum_integral : 0.0;
    for (int i = 0; i < ncell; ++i) expected[i] = scale * integral[i];
  }
  const int nbins_raw = use_outside ? ncell + 1 : ncell;

  std::ostringstream rep;
  auto label = [&](int i) {
    if (i == ncell) return std::string("outside");
    int ix = i % nx, iy = i / nx;
    glm::dvec2 c = domain.lo + (glm::dvec2(ix, iy) + 0.5) * cell;
    char buf[96];
    std::snprintf(buf, sizeof(buf), "(%d,%d) at (%.4g, %.4g)", ix, iy, c.x, c.y);
    return std::string(buf);
  };

  // A sample where the pdf is (numerically) zero fails outright.
  int impossible = -1;
  for (int i = 0; i < nbins_raw; ++i)
    if (observed[i] > 0.0 && expected[i] < 1e-12 * std::max(1.0, n_used)) impossible = i;

  // Pool the cells expecting fewer than min_expected samples.
  std::vector<Bin> bins;
  Bin pool;
  int pooled_cells = 0;
  for (int i = 0; i < nbins_raw; ++i) {
    if (expected[i] < options.min_expected) {
      pool.observed += observed[i];
      pool.expected += expected[i];
      ++pooled_cells;
    } else {
      bins.push_back({observed[i], expected[i]});
    }
  }
  if (pooled_cells > 0 && (pool.expected > 0.0 || pool.observed > 0.0)) {
    if (pool.expected >= options.min_expected || bins.empty()) {
      bins.push_back(pool);
    } else {  // too small on its own: merge with the smallest regular bin
      auto it = std::min_element(bins.begin(), bins.end(),
                                 [](const Bin& a, const Bin& b) { return a.expected < b.expected; });
      it->observed += pool.observed;
      it->expected += pool.expected;
    }
  }

  double stat = 0.0;
  for (const Bin& b : bins)
    if (b.expected > 0.0) stat += sqr_helper(b.observed - b.expected) / b.expected;
  res.statistic = stat;
  res.dof = int(bins.size()) - 1;
  res.p_value = impossible >= 0 ? 0.0 : chi2_survival(stat, res.dof);
  const double alpha = 1.0 - std::pow(1.0 - options.significance, 1.0 / std::max(1, options.test_count));
  res.passed = res.dof > 0 && res.p_value >= alpha;

  rep << "chi2 test: " << (res.passed ? "passed" : "FAILED") << "  N=" << samples.size()
      << "  cells=" << nx << "x" << ny << "  bins=" << bins.size() << " (" << pooled_cells
      << " pooled)  dof=" << res.dof << "  statistic=" << fmt("%.6g", stat)
      << "  p=" << fmt("%.6g", res.p_value) << "  threshold(Sidak)=" << fmt("%.3g", alpha)
      << "\n  pdf integral over domain = " << fmt("%.9g", sum_integral)
      << "  outside: observed " << observed[ncell] << ", expected "
      << (use_outside ? fmt("%.2f", expected[ncell]) : std::string("(ignored)")) << "\n";
  if (impossible >= 0)
    rep << "  samples in a cell where the pdf integrates to ~0: " << label(impossible) << " observed "
        << observed[impossible] << "\n";
  std::vector<int> order(nbins_raw);
  std::iota(order.begin(), order.end(), 0);
  auto contribution = [&](int i) {
    return expected[i] > 0.0 ? sqr_helper(observed[i] - expected[i]) / expected[i]
                             : (observed[i] > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return contribution(a) > contribution(b); });
  rep << "  worst cells:            observed     expected   (o-e)^2/e\n";
  for (int k = 0; k < std::min<int>(options.report_cells, nbins_raw); ++k) {
    int i = order[k];
    std::string l = label(i);
    l.resize(std::max<size_t>(l.size(), 32), ' ');
    rep << "    " << l << fmt("%9.0f", observed[i]) << fmt("  %11.2f", expected[i])
        << fmt("  %10.3g", contribution(i)) << "\n";
  }
  res.report = rep.str();
  return res;
}

Chi2Result chi2_test(const std::function<glm::dvec2(size_t)>& sampler, size_t count,
                     const std::function<double(glm::dvec2)>& pdf, const Chi2Domain& domain,
                     const Chi2Options& options) {
  std::vector<glm::dvec2> samples(count);
  for (size_t i = 0; i < count; ++i) samples[i] = sampler(i);
  return chi2_test(samples, pdf, domain, options);
}

}  // namespace glint::test
