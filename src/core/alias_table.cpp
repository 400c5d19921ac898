// src/core/alias_table.cpp — Vose's construction of the alias table (core/alias_table.h).
#include <glint/core/alias_table.h>
#include <glint/core/math.h>

#include <algorithm>
#include <cmath>

namespace glint {

AliasTable::AliasTable(const std::vector<float>& weights) : m_bins(weights.size()) {
  const size_t n = weights.size();
  if (n == 0) return;
  double sum = 0.0;
  for (float w : weights) sum += std::isfinite(w) && w > 0.0f ? double(w) : 0.0;
  std::vector<double> scaled(n);  // the bins' probabilities × n: 1 for an average bin
  for (size_t i = 0; i < n; ++i) {
    const double w = std::isfinite(weights[i]) && weights[i] > 0.0f ? double(weights[i]) : 0.0;
    const double p = sum > 0.0 ? w / sum : 1.0 / double(n);
    m_bins[i].pmf = float(p);
    scaled[i] = p * double(n);
  }
  // Each column of height 1 is filled by a bin below 1 and topped up by one above it.
  std::vector<uint32_t> small, large;
  for (size_t i = 0; i < n; ++i) (scaled[i] < 1.0 ? small : large).push_back(uint32_t(i));
  while (!small.empty() && !large.empty()) {
    const uint32_t s = small.back(), l = large.back();
    small.pop_back();
    m_bins[s].keep = float(scaled[s]);
    m_bins[s].alias = l;
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // What is left is 1 up to rounding: such columns keep all of their height. A bin of
  // probability 0 left here would be sampled: give its column to its alias instead.
  for (uint32_t i : small) m_bins[i].keep = m_bins[i].pmf > 0.0f ? 1.0f : 0.0f;
  for (uint32_t i : large) m_bins[i].keep = 1.0f;
  // A zero bin left without an alias of positive probability (only after rounding): the first
  // bin with probability takes its column.
  const auto first = std::find_if(m_bins.begin(), m_bins.end(), [](const Bin& b) { return b.pmf > 0.0f; });
  for (Bin& b : m_bins)
    if (b.keep <= 0.0f && m_bins[b.alias].pmf <= 0.0f) b.alias = uint32_t(first - m_bins.begin());
}

size_t AliasTable::sample(float u, float* pmf_out, float* u_remapped) const {
  const size_t n = m_bins.size();
  if (n == 0) {
    if (pmf_out) *pmf_out = 0.0f;
    if (u_remapped) *u_remapped = 0.0f;
    return 0;
  }
  // u picks a column, what is left of it where in the column.
  const double x = double(std::clamp(u, 0.0f, kOneMinusEpsilon)) * double(n);
  const size_t column = std::min(size_t(x), n - 1);
  const float f = std::min(float(x - double(column)), kOneMinusEpsilon);  // not rounded up to 1
  const Bin& b = m_bins[column];
  size_t i;
  float r;
  if (f < b.keep) {
    i = column;
    r = f / b.keep;
  } else {
    i = b.alias;
    r = (f - b.keep) / (1.0f - b.keep);
  }
  if (pmf_out) *pmf_out = m_bins[i].pmf;
  if (u_remapped) *u_remapped = std::min(std::max(r, 0.0f), kOneMinusEpsilon);
  return i;
}

}  // namespace glint
