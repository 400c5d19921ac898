// src/snee/binned_sah.h — the split of a top-down BVH build by the surface area heuristic over
// binned centroids (Wald 2007, "On fast construction of SAH-based bounding volume
// hierarchies"), shared by the caustic-box and the Walter hierarchies.
#pragma once

#include <glint/core/math.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace glint::snee_detail {

inline float half_area(glm::vec3 lower, glm::vec3 upper) {
  const glm::vec3 d = glm::max(upper - lower, glm::vec3(0.0f));
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

// Partitions items[begin, end) along `axis` at the binned split of least cost
// A_left·N_left + A_right·N_right; the items' bounds are item.lower / item.upper, their
// centroids centroid(item), spanning [c_lower, c_lower + extent] (extent[axis] > 0).
// Returns the first item of the right side, or `begin` when no split separates them.
template <int kBins, class T, class Centroid>
uint32_t binned_sah_split(std::vector<T>& items, uint32_t begin, uint32_t end, int axis, glm::vec3 c_lower,
                          glm::vec3 extent, Centroid&& centroid) {
  struct Bin {
    glm::vec3 lower{std::numeric_limits<float>::infinity()}, upper{-std::numeric_limits<float>::infinity()};
    uint32_t count = 0;
  };
  std::array<Bin, kBins> bins;
  auto bin_of = [&](const T& item) {
    const float t = (centroid(item)[axis] - c_lower[axis]) / extent[axis];
    return std::clamp(int(t * float(kBins)), 0, kBins - 1);
  };
  for (uint32_t i = begin; i < end; ++i) {
    Bin& bin = bins[size_t(bin_of(items[i]))];
    bin.lower = glm::min(bin.lower, items[i].lower);
    bin.upper = glm::max(bin.upper, items[i].upper);
    ++bin.count;
  }
  std::array<float, kBins> left_cost{};
  Bin acc;
  for (int k = 0; k < kBins - 1; ++k) {
    acc.lower = glm::min(acc.lower, bins[size_t(k)].lower);
    acc.upper = glm::max(acc.upper, bins[size_t(k)].upper);
    acc.count += bins[size_t(k)].count;
    left_cost[size_t(k)] = half_area(acc.lower, acc.upper) * float(acc.count);
  }
  acc = Bin{};
  float best = std::numeric_limits<float>::infinity();
  int best_split = -1;
  for (int k = kBins - 1; k > 0; --k) {
    acc.lower = glm::min(acc.lower, bins[size_t(k)].lower);
    acc.upper = glm::max(acc.upper, bins[size_t(k)].upper);
    acc.count += bins[size_t(k)].count;
    const uint32_t left_count = (end - begin) - acc.count;
    if (left_count == 0 || acc.count == 0) continue;
    const float cost = left_cost[size_t(k - 1)] + half_area(acc.lower, acc.upper) * float(acc.count);
    if (cost < best) {
      best = cost;
      best_split = k;
    }
  }
  if (best_split <= 0) return begin;
  const auto it = std::partition(items.begin() + begin, items.begin() + end,
                                 [&](const T& item) { return bin_of(item) < best_split; });
  return uint32_t(it - items.begin());
}

}  // namespace glint::snee_detail
