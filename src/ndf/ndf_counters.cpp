// Per-thread NDF query counters (ndf_counters.h).
#include "ndf/ndf_counters.h"
#include <glint/ndf/ndf_query.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

namespace glint {
namespace {

// One thread's counters: written by that thread only, read by anyone.
struct ThreadCounters {
  std::atomic<uint64_t> queries{0}, nodes{0}, tested{0}, integrated{0};
};

struct Registry {
  std::mutex mutex;
  std::vector<std::shared_ptr<ThreadCounters>> threads;  // kept after a thread exits
};

Registry& registry() {
  static Registry r;
  return r;
}

ThreadCounters& local_counters() {
  thread_local std::shared_ptr<ThreadCounters> mine = [] {
    auto c = std::make_shared<ThreadCounters>();
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    r.threads.push_back(c);
    return c;
  }();
  return *mine;
}

void add(std::atomic<uint64_t>& a, uint64_t v) {  // single writer: no read-modify-write
  a.store(a.load(std::memory_order_relaxed) + v, std::memory_order_relaxed);
}

}  // namespace

void count_ndf_query(const NdfStats& stats) {
  ThreadCounters& c = local_counters();
  add(c.queries, 1);
  add(c.nodes, stats.nodes_visited);
  add(c.tested, stats.triangles_tested);
  add(c.integrated, stats.triangles_integrated);
}

NdfCounters ndf_counters_total() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  NdfCounters total;
  for (const auto& c : r.threads) {
    total.queries += c->queries.load(std::memory_order_relaxed);
    total.nodes_visited += c->nodes.load(std::memory_order_relaxed);
    total.triangles_tested += c->tested.load(std::memory_order_relaxed);
    total.triangles_integrated += c->integrated.load(std::memory_order_relaxed);
  }
  return total;
}

}  // namespace glint
