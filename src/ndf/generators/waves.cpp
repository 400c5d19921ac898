// Ocean waves: a sum of directional sinusoids h = Σ A_i cos(k_i·p + φ_i) whose wave
// vectors are integer numbers of cycles per map (so the sum tiles), with the slope taken
// analytically: ∇h = -Σ A_i k_i sin(k_i·p + φ_i).
//
// Spectrum (Phillips-like, Tessendorf 2001): wavenumbers log-uniform over [kp/2, 8 kp]
// (kp = size / feature cycles per map), directions with density ∝ cos²θ about the wind
// (+x), each a Rayleigh-distributed slope amplitude damped by exp(-(kp/k)²/2) below the
// peak. With log-uniform k a Phillips height spectrum k⁻⁴ gives slope power flat per
// octave, which is what constant expected amplitudes over log k represent.
#include "generator_kinds.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <set>
#include <utility>
#include <vector>

namespace glint::gen {
namespace {

constexpr int kWaveCount = 48;

struct Wave {
  int64_t a, b;    // cycles per map along x and y
  int64_t phase;   // in half-texel units of the 2·size sine table
  double cx, cy;   // slope amplitude times the unit wave direction
};

std::vector<Wave> draw_waves(const GeneratorSpec& spec) {
  const int size = spec.size;
  Rng rng = feature_rng(family_key(spec.seed, 0xa7e5), 0);
  const double kp = std::max(1.0, size / spec.feature);
  // Wavelengths of at least 4 texels: shorter sinusoids alias on the texel grid.
  const double k_max = std::max(1.0, size / 4.0);
  const double lo = std::log(std::min(kp / 2, k_max)), hi = std::log(std::min(8 * kp, k_max));
  std::vector<Wave> waves;
  std::set<std::pair<int64_t, int64_t>> used;
  for (int i = 0; i < kWaveCount; ++i) {
    int64_t a = 1, b = 0;
    for (int attempt = 0; attempt < 64; ++attempt) {
      const double k = std::exp(lo + (hi - lo) * rng.next_double());
      double theta;
      do {  // rejection sampling of the cos² spreading about +x
        theta = (rng.next_double() - 0.5) * kPi;
      } while (rng.next_double() > sqr(std::cos(theta)));
      a = std::llround(k * std::cos(theta));
      b = std::llround(k * std::sin(theta));
      if (a == 0 && b == 0) a = 1;
      if (used.insert({a, b}).second) break;  // distinct vectors keep the RMS exact
    }
    const double k = std::sqrt(double(a * a + b * b));
    const double damp = std::exp(-0.5 * sqr(kp / k));
    const double rayleigh = std::sqrt(-2.0 * std::log(1.0 - rng.next_double()));
    const double amp = damp * rayleigh;
    const auto phase = int64_t(rng.next_double() * 2 * size);
    waves.push_back({a, b, phase, amp * double(a) / k, amp * double(b) / k});
  }
  // RMS slope of Σ c_i sin(...) with distinct wave vectors: sqrt(Σ |c_i|² / 2).
  double power = 0;
  for (const Wave& w : waves) power += (sqr(w.cx) + sqr(w.cy)) / 2;
  const double scale = power > 0 ? spec.strength / std::sqrt(power) : 0.0;
  for (Wave& w : waves) {
    w.cx *= scale;
    w.cy *= scale;
  }
  return waves;
}

}  // namespace

void generate_waves(const GeneratorSpec& spec, NormalMap& map) {
  const int size = spec.size;
  const std::vector<Wave> waves = draw_waves(spec);
  // Phases in half-texel units modulo one period 2 size: at the texel centre
  // (x + ½, y + ½) wave i has phase index (2a x + a + phase) + (2b y + b), so
  // sin(k·p + φ) = sin(X) cos(Y) + cos(X) sin(Y) with both parts from one table each.
  const int64_t period = 2 * int64_t(size);
  std::vector<float> sine(static_cast<size_t>(period)), cosine(static_cast<size_t>(period));
  for (int64_t j = 0; j < period; ++j) {
    sine[size_t(j)] = float(std::sin(kPi * double(j) / size));
    cosine[size_t(j)] = float(std::cos(kPi * double(j) / size));
  }
  auto mod = [period](int64_t v) { return wrap_mod(v, period); };

  // Blocks of kRows × kCols texels: the x part of each wave is tabulated once per block
  // and reused for its rows; the inner loop is a vectorizable multiply-add.
  constexpr int kRows = 16, kCols = 128;
  const int bx = (size + kCols - 1) / kCols, by = (size + kRows - 1) / kRows;
  tbb::parallel_for(tbb::blocked_range<int>(0, bx * by), [&](const tbb::blocked_range<int>& r) {
    float sx_part[kCols], cx_part[kCols];
    float acc_x[kRows][kCols], acc_y[kRows][kCols];
    for (int b = r.begin(); b < r.end(); ++b) {
      const int x0 = (b % bx) * kCols, y0 = (b / bx) * kRows;
      const int nx = std::min(kCols, size - x0), ny = std::min(kRows, size - y0);
      for (int row = 0; row < ny; ++row)
        for (int t = 0; t < nx; ++t) acc_x[row][t] = acc_y[row][t] = 0.0f;
      for (const Wave& w : waves) {
        const int64_t step = mod(2 * w.a);
        int64_t j = mod(2 * w.a * x0 + w.a + w.phase);
        for (int t = 0; t < nx; ++t) {
          sx_part[t] = sine[size_t(j)];
          cx_part[t] = cosine[size_t(j)];
          j += step;
          if (j >= period) j -= period;
        }
        const auto cx = float(w.cx), cy = float(w.cy);
        for (int row = 0; row < ny; ++row) {
          const int64_t jy = mod(2 * w.b * (y0 + row) + w.b);
          const float s_y = sine[size_t(jy)], c_y = cosine[size_t(jy)];
          float* ax = acc_x[row];
          float* ay = acc_y[row];
          for (int t = 0; t < nx; ++t) {
            const float s = sx_part[t] * c_y + cx_part[t] * s_y;
            ax[t] += cx * s;
            ay[t] += cy * s;
          }
        }
      }
      for (int row = 0; row < ny; ++row) {
        float* sx = map.slopes_x() + size_t(y0 + row) * size + x0;
        float* sy = map.slopes_y() + size_t(y0 + row) * size + x0;
        for (int t = 0; t < nx; ++t) {
          sx[t] = acc_x[row][t];
          sy[t] = acc_y[row][t];
        }
      }
    }
  });
}

}  // namespace glint::gen
