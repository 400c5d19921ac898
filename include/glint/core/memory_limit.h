// glint/core/memory_limit.h — the memory budget that large allocations (images, normal maps
// and their trees, films, meshes) are checked against before they are made, so work that
// cannot fit fails with a message naming what and how much instead of meeting the OOM
// killer or std::bad_alloc.
//
// The limit is the one set (`glint render --max-memory`, set_memory_limit) or else what the
// machine gives this process: physical memory, lowered by a cgroup limit (containers,
// cluster jobs) and by RLIMIT_AS. A check compares the resident memory now plus the
// predicted size with the limit; the predictions are measured peaks per element (each
// documented where it is made), so they hold for one allocation at a time, not for
// several threads allocating at once.
#pragma once

#include <cstdint>
#include <string>

namespace glint {

// Sets the limit in bytes; 0 restores the default (what the machine gives).
void set_memory_limit(uint64_t bytes);
// The limit in bytes (0 when unknown: checks then pass).
uint64_t memory_limit();
// What the machine gives this process: min(physical memory, cgroup memory.max, RLIMIT_AS).
uint64_t available_memory_limit();
// Bytes resident now (/proc/self/statm; 0 if unknown).
uint64_t resident_memory();

// Throws glint::Error "<what> needs <bytes> ..., more than the <limit> memory limit allows
// (<resident> in use)" when resident_memory() + bytes exceeds memory_limit().
void ensure_memory_fits(double bytes, const std::string& what);

// "512M", "8G", "1.5GiB", "2T", "1000000" (bytes); K/M/G/T are powers of 1024 with or
// without "iB"/"B". Throws glint::Error naming the text for anything else or for 0.
uint64_t parse_memory_size(const std::string& text);

// "1.5 GiB", "320 MiB", "12 KiB", "100 B".
std::string format_bytes(double bytes);

}  // namespace glint
