// tests/support/estimate.h — the mean of independent samples with its standard error, for
// Monte-Carlo checks of the form |mean − reference| < k · standard error.
//
//   MeanEstimator<> acc;
//   for (...) acc.add(weight);             // a failed sample adds 0
//   const Estimate<> e = acc.estimate();   // e.mean ± e.stderr_
#pragma once

#include <glint/core/math.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace glint::test {

// Mean and standard error of the mean; T is double or a glm vector of doubles (per channel).
template <class T = double>
struct Estimate {
  T mean{0.0}, stderr_{0.0};
};

// What the standard error divides the (biased) variance s2/n − mean² by:
//   N        — sqrt(var / n), the usual large-n estimate;
//   NMinus1  — sqrt(var / (n − 1)), i.e. sqrt(sample variance / n), for few samples (seeds).
enum class StderrDivisor { N, NMinus1 };

namespace detail {
inline double clamped_sqrt_div(double var, double d) { return std::sqrt(std::max(0.0, var) / d); }
template <glm::length_t L, glm::qualifier Q>
glm::vec<L, double, Q> clamped_sqrt_div(const glm::vec<L, double, Q>& var, double d) {
  return glm::sqrt(glm::max(glm::vec<L, double, Q>(0.0), var) / d);
}
}  // namespace detail

// Running sums of the samples and their squares.
template <class T = double>
class MeanEstimator {
 public:
  void add(const T& v) {
    s1_ += v;
    s2_ += v * v;
    ++n_;
  }
  int64_t count() const { return n_; }

  // mean = Σv / n; standard error = sqrt(max(0, Σv²/n − mean²) / divisor).
  Estimate<T> estimate(StderrDivisor divisor = StderrDivisor::N) const {
    const double n = double(n_);
    Estimate<T> e;
    e.mean = s1_ / n;
    e.stderr_ = detail::clamped_sqrt_div(s2_ / n - e.mean * e.mean,
                                         divisor == StderrDivisor::N ? n : n - 1.0);
    return e;
  }

 private:
  T s1_{0.0}, s2_{0.0};
  int64_t n_ = 0;
};

}  // namespace glint::test
