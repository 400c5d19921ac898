// src/app/progress.h — a progress line with ETA on stderr for long CLI work. Thread-safe:
// workers call advance(). On a terminal the line is rewritten every half second; into a
// log (not a terminal) one line is written every 5 s, so short jobs stay quiet.
#pragma once

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace glint::app {

class Progress {
 public:
  Progress(std::string label, uint64_t total)
      : m_label(std::move(label)), m_total(total), m_start(Clock::now()),
        m_tty(isatty(STDERR_FILENO) != 0) {}

  void advance(uint64_t n = 1) {
    const uint64_t done = m_done.fetch_add(n) + n;
    update(double(done) / double(m_total));
  }

  // Reports a fraction done in [0, 1] directly (work that is not counted in units).
  void update(double frac) {
    double t = seconds();
    if (t - m_last.load() < (m_tty ? 0.5 : 5.0)) return;
    std::unique_lock lock(m_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    m_last = t;
    double eta = frac > 0.0 ? t * (1.0 - frac) / frac : 0.0;
    std::fprintf(stderr, "%s%s: %5.1f%%, %.0f s elapsed, ETA %.0f s%s", m_tty ? "\r" : "",
                 m_label.c_str(), 100.0 * frac, t, eta, m_tty ? "   " : "\n");
    m_printed = true;
  }

  // Ends the line (if one was printed).
  void finish() {
    std::lock_guard lock(m_mutex);
    if (m_printed && m_tty) std::fprintf(stderr, "\r%s: done in %.1f s%30s\n", m_label.c_str(), seconds(), "");
  }

  double seconds() const { return std::chrono::duration<double>(Clock::now() - m_start).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  std::string m_label;
  uint64_t m_total;
  Clock::time_point m_start;
  bool m_tty;
  std::atomic<uint64_t> m_done{0};
  std::atomic<double> m_last{0.0};
  std::mutex m_mutex;
  bool m_printed = false;
};

}  // namespace glint::app
