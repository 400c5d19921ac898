// tests/support/numerical_integration.h — adaptive quadrature for reference values in tests.
//
// Slow and careful (long double accumulation, global adaptivity): use it to check closed
// forms and to compute expected counts, never in library code.
//
//   double v = glint::test::integrate_1d([](double x) { return std::exp(-x * x); }, -5, 5).value;
//   auto r = glint::test::integrate_triangle(f, p0, p1, p2, {.rel_tol = 1e-10});
#pragma once

#include <glint/core/math.h>  // GLM configured once (GLM_FORCE_*)

#include <functional>

namespace glint::test {

struct IntegrationOptions {
  double rel_tol = 1e-10;     // stop when error <= max(abs_tol, rel_tol · |value|)
  double abs_tol = 0.0;
  int max_regions = 200000;   // intervals (1D) or triangles (2D) before giving up
};

struct IntegrationResult {
  double value = 0.0;
  double error = 0.0;         // estimated absolute error (conservative)
  long evaluations = 0;
  bool converged = false;     // false: max_regions reached before the tolerance
};

// ∫_a^b f(x) dx by globally adaptive 7–15 Gauss–Kronrod (the interval with the largest
// |K15 - G7| is bisected first). a > b gives the negated integral.
IntegrationResult integrate_1d(const std::function<double(double)>& f, double a, double b,
                               const IntegrationOptions& options = {});

// ∫_T f(p) dp over the triangle (p0, p1, p2) (area measure, orientation ignored). Globally
// adaptive: each triangle is split into its 4 midpoint children, the error estimate of a
// triangle is |Σ children − parent| of a 7-point degree-5 rule, and the worst triangle is
// refined first. A zero-area triangle gives 0.
IntegrationResult integrate_triangle(const std::function<double(glm::dvec2)>& f, glm::dvec2 p0,
                                     glm::dvec2 p1, glm::dvec2 p2,
                                     const IntegrationOptions& options = {});

// ∫ over the axis-aligned rectangle [lo, hi] as two triangles (same method).
IntegrationResult integrate_rectangle(const std::function<double(glm::dvec2)>& f, glm::dvec2 lo,
                                      glm::dvec2 hi, const IntegrationOptions& options = {});

}  // namespace glint::test
