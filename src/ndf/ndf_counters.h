// src/ndf/ndf_counters.h — running totals of the NDF queries made by every thread, for
// reports (`glint render` prints queries/s and nodes per query). Counting costs two plain
// stores per query: each thread owns its counters; readers sum them (relaxed atomics).
#pragma once

#include <cstdint>

namespace glint {

struct NdfCounters {
  uint64_t queries = 0;               // evaluate_ndf calls (all modes)
  uint64_t nodes_visited = 0;         // NdfStats totals
  uint64_t triangles_tested = 0;
  uint64_t triangles_integrated = 0;

  NdfCounters operator-(const NdfCounters& o) const {
    return {queries - o.queries, nodes_visited - o.nodes_visited, triangles_tested - o.triangles_tested,
            triangles_integrated - o.triangles_integrated};
  }
};

struct NdfStats;
// Adds one query with its statistics to the calling thread's counters.
void count_ndf_query(const NdfStats& stats);
// The totals over every thread so far (monotonic: subtract two snapshots for an interval).
NdfCounters ndf_counters_total();

}  // namespace glint
