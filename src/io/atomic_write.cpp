// Atomic file writes: temporary file, then rename (atomic_write.h).
#include <glint/core/error.h>
#include "io/atomic_write.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <system_error>

namespace glint {

void write_atomically(const std::string& path,
                      const std::function<void(const std::string& tmp)>& write) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  const auto quoted = [](const std::string& p) { return "'" + p + "'"; };
  fs::path target(path);
  fs::path dir = target.parent_path();
  if (!dir.empty()) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      fs::create_directories(dir, ec);
      if (ec || !fs::is_directory(dir))
        throw Error("cannot write " + quoted(path) + ": cannot create directory " +
                    quoted(dir.string()) + ": " +
                    (ec ? ec.message() : std::string("not a directory")));
    }
  }
  std::string tmp = path + "." + std::to_string(::getpid()) + "-" +
                    std::to_string(counter.fetch_add(1)) + ".tmp";
  auto remove_tmp = [&] {
    std::error_code ec;
    fs::remove(tmp, ec);
  };
  try {
    write(tmp);
  } catch (const std::exception& e) {
    remove_tmp();
    throw Error("cannot write " + quoted(path) + ": " + e.what());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int err = errno;
    remove_tmp();
    throw Error("cannot write " + quoted(path) + ": rename from temporary file failed: " +
                std::strerror(err));
  }
}

}  // namespace glint
