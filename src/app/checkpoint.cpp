// src/app/checkpoint.cpp — the resume state file: a text header, then the film's pixels.
//
//   glint checkpoint 1\n
//   key=value\n ...            (values with '\\' and '\n' escaped)
//   \n
//   x0 y0 width height\n
//   width × height × (3 doubles, 1 uint32, native byte order (little-endian on x86-64 and ARM64)): sums and counts, row by row
#include "checkpoint.h"

#include <glint/core/error.h>
#include "io/atomic_write.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace glint::app {
namespace {

const char* const kMagic = "glint checkpoint 1";

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}

std::string unescape(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      ++i;
      out += s[i] == 'n' ? '\n' : s[i];
    } else {
      out += s[i];
    }
  }
  return out;
}

constexpr size_t kPixelBytes = 3 * sizeof(double) + sizeof(uint32_t);

}  // namespace

std::string checkpoint_path(const std::string& output) { return output + ".checkpoint"; }

std::string file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read");
  uint64_t h = 0xcbf29ce484222325ULL;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 0x100000001b3ULL;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

void write_checkpoint(const std::string& path, const std::map<std::string, std::string>& fields,
                      const Film& film) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw WriteFailure("cannot create " + tmp);
    out << kMagic << '\n';
    for (const auto& [k, v] : fields) out << k << '=' << escape(v) << '\n';
    out << '\n' << film.x0() << ' ' << film.y0() << ' ' << film.width() << ' ' << film.height() << '\n';
    std::vector<char> row(size_t(film.width()) * kPixelBytes);
    for (int y = 0; y < film.height(); ++y) {
      char* p = row.data();
      for (int x = 0; x < film.width(); ++x) {
        const glm::dvec3 s = film.sum(x, y);
        const uint32_t n = film.count(x, y);
        std::memcpy(p, &s.x, 8), std::memcpy(p + 8, &s.y, 8), std::memcpy(p + 16, &s.z, 8);
        std::memcpy(p + 24, &n, 4);
        p += kPixelBytes;
      }
      out.write(row.data(), std::streamsize(row.size()));
    }
    out.flush();
    if (!out) throw WriteFailure("write failed (disk full?)");
  });
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read (a checkpoint is written when a render is stopped "
                       "or every --checkpoint SECONDS)");
  std::string line;
  if (!std::getline(in, line) || line != kMagic) throw Error(path + ": not a glint checkpoint");
  Checkpoint c;
  while (std::getline(in, line) && !line.empty()) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) throw Error(path + ": bad header line '" + line + "'");
    c.fields[line.substr(0, eq)] = unescape(line.substr(eq + 1));
  }
  int x0 = 0, y0 = 0, w = 0, h = 0;
  if (!std::getline(in, line) || std::sscanf(line.c_str(), "%d %d %d %d", &x0, &y0, &w, &h) != 4 ||
      x0 < 0 || y0 < 0 || w <= 0 || h <= 0 || w > 1 << 20 || h > 1 << 20)
    throw Error(path + ": bad film window");
  const std::streamoff header = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff expected = header + std::streamoff(size_t(w) * size_t(h) * kPixelBytes);
  if (in.tellg() != expected)
    throw Error(path + ": truncated or padded (" + std::to_string(in.tellg()) + " bytes, expected " +
                std::to_string(expected) + ")");
  in.seekg(header);
  c.film = Film(x0, y0, w, h);
  std::vector<char> row(size_t(w) * kPixelBytes);
  for (int y = 0; y < h; ++y) {
    if (!in.read(row.data(), std::streamsize(row.size()))) throw Error(path + ": read failed");
    const char* p = row.data();
    for (int x = 0; x < w; ++x) {
      glm::dvec3 s;
      uint32_t n;
      std::memcpy(&s.x, p, 8), std::memcpy(&s.y, p + 8, 8), std::memcpy(&s.z, p + 16, 8);
      std::memcpy(&n, p + 24, 4);
      c.film.set(x, y, s, n);
      p += kPixelBytes;
    }
  }
  return c;
}

void check_checkpoint_matches(const std::string& path, const Checkpoint& c,
                              const std::map<std::string, std::string>& expected) {
  for (const auto& [k, v] : expected) {
    const auto it = c.fields.find(k);
    const std::string have = it == c.fields.end() ? "(none)" : it->second;
    if (have != v)
      throw Error("--resume: " + path + " does not match this render: " + k + " is '" + have +
                  "' there, '" + v + "' here");
  }
}

}  // namespace glint::app
