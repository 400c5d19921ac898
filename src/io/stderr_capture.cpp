// Holding back third-party stderr output during image reads (stderr_capture.h).
#include "io/stderr_capture.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace glint {
namespace {
std::mutex g_mutex;
}  // namespace

StderrCapture::StderrCapture() : m_lock(g_mutex) {
  std::fflush(stderr);
  char name[] = "/tmp/glint-stderr-XXXXXX";
  m_file = ::mkstemp(name);
  if (m_file < 0) return;  // no capture: output goes through as usual
  ::unlink(name);
  m_saved = ::dup(2);
  if (m_saved >= 0 && ::dup2(m_file, 2) >= 0) return;
  if (m_saved >= 0) ::close(m_saved);
  m_saved = -1;
}

std::string StderrCapture::release() {
  std::string text;
  if (m_saved >= 0) {
    std::fflush(stderr);
    ::dup2(m_saved, 2);
    ::close(m_saved);
    m_saved = -1;
    char buf[4096];
    ::lseek(m_file, 0, SEEK_SET);
    for (ssize_t n; (n = ::read(m_file, buf, sizeof buf)) > 0;) text.append(buf, size_t(n));
  }
  if (m_file >= 0) ::close(m_file);
  m_file = -1;
  if (m_lock.owns_lock()) m_lock.unlock();
  return text;
}

StderrCapture::~StderrCapture() {
  const std::string text = release();
  if (!text.empty()) std::fwrite(text.data(), 1, text.size(), stderr);
}

}  // namespace glint
