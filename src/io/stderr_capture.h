// src/io/stderr_capture.h — holds back what a third-party reader prints to stderr itself.
// libpng, as Debian 12's OpenImageIO 2.4 calls it, prints "libpng error: ..." straight to
// stderr before OpenImageIO reports the same error; glint's one-line error already names
// it. While a StderrCapture lives, file descriptor 2 goes to a temporary file; release()
// restores it and returns the text, which the caller drops (the read failed: its error
// says it) or passes on (warnings of a read that succeeded). Scopes are serialized by a
// mutex; other threads' stderr output in the meantime is held back and passed on too.
#pragma once

#include <mutex>
#include <string>

namespace glint {

class StderrCapture {
 public:
  StderrCapture();
  ~StderrCapture();  // restores stderr and passes the held text on, unless released
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  // Restores stderr; returns what was written to it meanwhile.
  std::string release();

 private:
  std::unique_lock<std::mutex> m_lock;  // one capture at a time: fd 2 is process-wide
  int m_saved = -1;  // the original fd 2 (-1: capture not active)
  int m_file = -1;   // the temporary file holding the text
};

}  // namespace glint
