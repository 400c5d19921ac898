// glint/core/alias_table.h — a discrete distribution sampled in constant time (Walker's alias
// method with Vose's construction; pbrt-v4's AliasTable): one bin chosen from one uniform with
// two memory reads, however many bins — where a Distribution1D's binary search over a large
// CDF (the triangles of a tessellated area light) would miss the cache at every step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint {

class AliasTable {
 public:
  AliasTable() = default;
  // weights ≥ 0 and finite (a negative or non-finite one counts as 0); all zero: uniform.
  explicit AliasTable(const std::vector<float>& weights);

  size_t size() const { return m_bins.size(); }
  // The probability of bin i (0 outside).
  float pmf(size_t i) const { return i < m_bins.size() ? m_bins[i].pmf : 0.0f; }
  // A bin with probability pmf(bin), never one of probability 0; *u_remapped (optional) a
  // fresh uniform in [0, 1) from what u had left. u in [0, 1).
  size_t sample(float u, float* pmf_out = nullptr, float* u_remapped = nullptr) const;

 private:
  struct Bin {
    float keep = 1.0f;   // the share of the bin's column that stays with it
    uint32_t alias = 0;  // the bin that takes the rest
    float pmf = 0.0f;
  };
  std::vector<Bin> m_bins;
};

}  // namespace glint
