// The memory budget of large allocations (glint/core/memory_limit.h).
#include <glint/core/memory_limit.h>

#include <glint/core/error.h>
#include "core/parse_number.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace glint {
namespace {

std::atomic<uint64_t> g_limit{0};  // 0: the default

uint64_t physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : 0;
}

// cgroup v2's memory.max of this process's group ("max" = none), or v1's limit_in_bytes.
uint64_t cgroup_limit() {
  std::string group;
  {
    std::ifstream in("/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("0::", 0) == 0) group = line.substr(3);
  }
  for (const std::string& path : {"/sys/fs/cgroup" + group + "/memory.max", std::string("/sys/fs/cgroup/memory.max"),
                                  std::string("/sys/fs/cgroup/memory/memory.limit_in_bytes")}) {
    std::ifstream in(path);
    std::string text;
    if (!(in >> text) || text == "max") continue;
    if (const auto v = parse_exact<uint64_t>(text); v && *v > 0 && *v < (uint64_t(1) << 62)) return *v;
  }
  return 0;
}

uint64_t min_known(uint64_t a, uint64_t b) { return a == 0 ? b : b == 0 ? a : std::min(a, b); }

}  // namespace

void set_memory_limit(uint64_t bytes) { g_limit.store(bytes); }

uint64_t available_memory_limit() {
  uint64_t limit = min_known(physical_memory(), cgroup_limit());
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) limit = min_known(limit, uint64_t(as.rlim_cur));
  return limit;
}

uint64_t memory_limit() {
  const uint64_t set = g_limit.load();
  return set > 0 ? set : available_memory_limit();
}

uint64_t resident_memory() {
  std::ifstream in("/proc/self/statm");
  uint64_t size = 0, resident = 0;
  if (!(in >> size >> resident)) return 0;
  const long page = sysconf(_SC_PAGE_SIZE);
  return page > 0 ? resident * uint64_t(page) : 0;
}

void ensure_memory_fits(double bytes, const std::string& what) {
  const uint64_t limit = memory_limit();
  if (limit == 0) return;
  const double in_use = double(resident_memory());
  if (!(in_use + bytes > double(limit))) return;
  throw Error(what + " needs " + format_bytes(bytes) + ", more than the memory limit of " + format_bytes(double(limit)) +
              " allows with " + format_bytes(in_use) + " in use" +
              (g_limit.load() > 0 ? std::string(" (--max-memory)") : std::string(" (this machine's memory)")));
}

uint64_t parse_memory_size(const std::string& text) {
  const auto bad = [&] {
    return Error("bad memory size '" + text + "' (expected a number of bytes with an optional K, M, G or T suffix, "
                 "e.g. 512M or 8G)");
  };
  size_t end = 0;
  while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '.')) ++end;
  const auto number = parse_exact<double>(std::string_view(text).substr(0, end));
  if (!number || !std::isfinite(*number) || !(*number > 0.0)) throw bad();
  std::string unit = text.substr(end);
  for (char& c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
  if (unit.size() > 1 && unit.substr(1) != "B" && unit.substr(1) != "IB") throw bad();
  double scale = 1.0;
  switch (unit.empty() ? 'B' : unit[0]) {
    case 'B': scale = unit.size() <= 1 ? 1.0 : 0.0; break;
    case 'K': scale = 1024.0; break;
    case 'M': scale = 1024.0 * 1024.0; break;
    case 'G': scale = 1024.0 * 1024.0 * 1024.0; break;
    case 'T': scale = 1024.0 * 1024.0 * 1024.0 * 1024.0; break;
    default: scale = 0.0;
  }
  const double bytes = *number * scale;
  if (!(bytes >= 1.0) || bytes > 9.0e18) throw bad();
  return uint64_t(bytes);
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 5) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : bytes < 10.0 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  return buf;
}

}  // namespace glint
