// src/ndf/generators/gradient_noise.h — private: periodic 2D gradient noise (Perlin 2002,
// quintic fade) with analytic derivatives, evaluated a row of texels at a time.
#pragma once

#include "generator_kinds.h"

#include <array>
#include <cmath>

namespace glint::gen {

// One octave: a lattice of `cells_x` × `cells_y` cells stretched over the whole map, so
// the noise is periodic with the map. Gradients are hashed from (key, wrapped corner).
// The lattice is shifted by a random fraction of a cell (also from the key): octaves whose
// lattice lines all met at the map edge would make the seam statistically special (the
// quintic fade flattens the noise near lattice lines).
class PeriodicGradientNoise {
 public:
  PeriodicGradientNoise(int cells_x, int cells_y, int size, uint64_t key)
      : m_cx(cells_x), m_cy(cells_y), m_key(key) {
    const uint64_t h = mix64(key ^ 0x0ff5e7ULL);
    m_off_x = int64_t(hash_to_unit(h) * 2.0 * size);
    m_off_y = int64_t(hash_to_unit(mix64(h)) * 2.0 * size);
  }

  // Adds amplitude × ∇h (per texel, h = noise) at the centres of row y of a size-wide map
  // to sx[0..size), sy[0..size). One lattice cell at a time, so the inner loop has no
  // branch and vectorizes; float is ample for slopes.
  void add_row_gradient(int y, int size, double amplitude, float* sx, float* sy) const {
    // Lattice coordinates as exact ratios: u = ((2x + 1) cx + off_x) / (2 size).
    const int64_t two_n = 2 * int64_t(size);
    const int64_t v_num = (2 * int64_t(y) + 1) * m_cy + m_off_y;
    const int j0 = int((v_num / two_n) % m_cy);
    const int j1 = j0 + 1 == m_cy ? 0 : j0 + 1;
    const auto fv = float(double(v_num % two_n) / double(two_n));
    const float sv = fade(fv), dsv = dfade(fv);
    const auto ax = float(amplitude * m_cx / size), ay = float(amplitude * m_cy / size);
    const auto inv_two_n = float(1.0 / double(two_n));
    const int64_t step = 2 * int64_t(m_cx);

    int x = 0;
    for (int64_t i = (m_cx + m_off_x) / two_n; x < size; ++i) {  // unwrapped cell index
      // Texels of cell i end where (2x + 1) cx + off_x >= (i + 1) 2 size.
      const int64_t rest = (i + 1) * two_n - m_off_x - m_cx;
      const int x_end = int(std::min<int64_t>(size, rest <= 0 ? 0 : (rest + step - 1) / step));
      if (x_end <= x) continue;
      const int i0 = int(i % m_cx), i1 = i0 + 1 == m_cx ? 0 : i0 + 1;
      const glm::vec2 g00 = gradient(i0, j0), g10 = gradient(i1, j0);
      const glm::vec2 g01 = gradient(i0, j1), g11 = gradient(i1, j1);
      // Terms of the corner ramps that depend on v only.
      const float A = g00.y * fv, B = g10.y * fv, C = g01.y * (fv - 1), D = g11.y * (fv - 1);
      const float dkx = g00.x - g10.x - g01.x + g11.x, dky = g00.y - g10.y - g01.y + g11.y;
      const auto num0 = int((2 * int64_t(x) + 1) * m_cx + m_off_x - i * two_n);  // in [0, 2 size)
      const int count = x_end - x;
      float* px = sx + x;
      float* py = sy + x;
      for (int t = 0; t < count; ++t) {
        const float fu = float(num0 + int(step) * t) * inv_two_n;
        const float su = fade(fu), dsu = dfade(fu);
        // Corner ramps a..d and the blend n = a + su(b-a) + sv(c-a) + su sv k.
        const float a = g00.x * fu + A, b = g10.x * (fu - 1) + B;
        const float c = g01.x * fu + C, d = g11.x * (fu - 1) + D;
        const float k = a - b - c + d;
        const float dn_du = g00.x + dsu * (b - a) + su * (g10.x - g00.x) + sv * (g01.x - g00.x) +
                            dsu * sv * k + su * sv * dkx;
        const float dn_dv = g00.y + su * (g10.y - g00.y) + dsv * (c - a) + sv * (g01.y - g00.y) +
                            su * dsv * k + su * sv * dky;
        px[t] += ax * dn_du;
        py[t] += ay * dn_dv;
      }
      x = x_end;
    }
  }

 private:
  static float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }
  static float dfade(float t) { return 30 * t * t * (t * (t - 2) + 1); }

  glm::vec2 gradient(int i, int j) const {
    static const std::array<glm::vec2, 256> table = [] {
      std::array<glm::vec2, 256> t{};
      for (int k = 0; k < 256; ++k) {
        double phi = (k + 0.5) * (2 * kPi / 256);
        t[k] = {float(std::cos(phi)), float(std::sin(phi))};
      }
      return t;
    }();
    uint64_t h = mix64(m_key ^ (uint64_t(j) * uint64_t(m_cx) + uint64_t(i)));
    return table[h >> 56];
  }

  int m_cx, m_cy;
  uint64_t m_key;
  int64_t m_off_x = 0, m_off_y = 0;  // lattice shift, in units of 1 / (2 size) cells
};

}  // namespace glint::gen
