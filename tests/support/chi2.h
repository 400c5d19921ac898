// tests/support/chi2.h — χ² goodness-of-fit test of a 2D sampler against its pdf, in the
// spirit of Mitsuba 3's chi2.py (and pbrt-v4's bsdfs_test.cpp).
//
// The rectangle [lo, hi] is split into nx × ny cells. Observed counts come from the samples;
// expected counts are N × the pdf integrated over each cell (numerically). Samples outside
// the rectangle (or NaN) fall into one extra "outside" cell. Cells with an expected count
// below `min_expected` are pooled into one; the p-value comes from the χ² distribution
// with (bins − 1) degrees of freedom, and the test passes when p ≥ the Šidák-corrected
// significance 1 − (1 − significance)^(1/test_count). A sample in a cell whose expected
// count is ~0 fails the test outright.
//
//   Chi2Domain dom{{-1, -1}, {1, 1}, 40, 40};
//   std::vector<glm::dvec2> xs = ...;                       // N samples
//   Chi2Result r = chi2_test(xs, [&](glm::dvec2 p) { return my_pdf(p); }, dom);
//   EXPECT_TRUE(r.passed) << r.report;                       // table of the worst cells
//
// Choose N and the cells so that most cells expect ≥ ~50 samples. The pdf must be in the
// measure of the 2D coordinates the samples are expressed in (e.g. slope-space area).
#pragma once

#include <glint/core/math.h>  // GLM configured once (GLM_FORCE_*)

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace glint::test {

struct Chi2Domain {
  glm::dvec2 lo{0.0}, hi{1.0};  // the rectangle
  int nx = 20, ny = 20;         // cells per axis
};

enum class Chi2Integrator {
  GaussLegendre,    // `resolution` × `resolution` Gauss–Legendre points per cell: smooth pdfs
  AdaptiveSimpson,  // nested adaptive Simpson per cell: pdfs with edges inside cells
};

struct Chi2Options {
  double significance = 0.01;  // per family of tests, before the Šidák correction
  int test_count = 1;          // number of χ² tests in the family (Šidák correction)
  // true: the pdf integrates to 1 over the whole plane, so the outside cell expects
  // N (1 − Σ cell integrals). false: the pdf is only known up to a constant over the
  // rectangle; expected counts are rescaled to the number of samples inside it and
  // samples outside are ignored.
  bool pdf_normalized = true;
  Chi2Integrator integrator = Chi2Integrator::GaussLegendre;
  int resolution = 6;                // Gauss–Legendre points per axis per cell
  double simpson_tolerance = 1e-7;   // relative, per 1D integral (AdaptiveSimpson)
  int simpson_max_depth = 14;        // recursion limit per 1D integral (AdaptiveSimpson)
  double min_expected = 5.0;         // cells expecting fewer samples are pooled
  int report_cells = 12;             // worst cells listed in the report
};

struct Chi2Result {
  bool passed = false;
  double p_value = 0.0;
  double statistic = 0.0;
  int dof = 0;
  double pdf_integral = 0.0;  // Σ cell integrals: ≈ 1 when the rectangle holds the support
  std::string report;         // summary and table of the worst cells (always filled)
};

// Samples given directly.
Chi2Result chi2_test(const std::vector<glm::dvec2>& samples,
                     const std::function<double(glm::dvec2)>& pdf, const Chi2Domain& domain,
                     const Chi2Options& options = {});

// Samples drawn by a callback: sampler(i) for i = 0 … count−1 (a NaN point counts as
// outside, e.g. for a failed sample).
Chi2Result chi2_test(const std::function<glm::dvec2(size_t)>& sampler, size_t count,
                     const std::function<double(glm::dvec2)>& pdf, const Chi2Domain& domain,
                     const Chi2Options& options = {});

// Regularized upper incomplete gamma Q(a, x) = Γ(a, x) / Γ(a) (series / continued
// fraction); the χ² survival function is Q(dof/2, x/2).
double regularized_gamma_q(double a, double x);
double chi2_survival(double statistic, int dof);

}  // namespace glint::test
