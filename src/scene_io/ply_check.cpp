// ply_check.cpp — a walk over a PLY file's header and elements that rejects corrupt
// files before Assimp reads them.
#include "scene_io/ply_check.h"

#include <glint/core/error.h>

#include "core/parse_number.h"

#include <cctype>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <string_view>
#include <vector>

namespace glint {
namespace {

// ---- PLY structure check -------------------------------------------------------
// Assimp's PLY reader sizes its buffers from the header's element counts and each list's
// count without comparing them to the file size, so a corrupt file can make it allocate
// gigabytes. This walk checks that every element fits in the file first (values are not
// decoded, only list counts).

// For echoing file content in a one-line message: at most 32 characters, non-printable as '?'.
std::string printable(std::string_view s) {
  std::string out(s.substr(0, 32));
  for (char& c : out)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return out;
}

struct PlyType {
  int size = 0;  // bytes in binary files; 0 = unknown type
  bool is_signed = false;
  bool is_integer = false;
};

PlyType ply_type(std::string_view t) {
  if (t == "char" || t == "int8") return {1, true, true};
  if (t == "uchar" || t == "uint8") return {1, false, true};
  if (t == "short" || t == "int16") return {2, true, true};
  if (t == "ushort" || t == "uint16") return {2, false, true};
  if (t == "int" || t == "int32") return {4, true, true};
  if (t == "uint" || t == "uint32") return {4, false, true};
  if (t == "float" || t == "float32") return {4, true, false};
  if (t == "double" || t == "float64") return {8, true, false};
  return {};
}

struct PlyProperty {
  bool list = false;
  PlyType count;  // list length type
  PlyType item;   // value type (list items)
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// Reads an unsigned list length of type `t` at data[pos] (binary); false if negative.
bool read_binary_count(const std::string& data, size_t pos, PlyType t, bool big_endian, uint64_t& n) {
  uint64_t v = 0;
  for (int b = 0; b < t.size; ++b) {
    const auto byte = static_cast<unsigned char>(data[pos + size_t(big_endian ? b : t.size - 1 - b)]);
    v = (v << 8) | byte;
  }
  if (t.is_signed && (v >> (8 * t.size - 1)) != 0) return false;
  n = v;
  return true;
}

enum class PlyFormat { ascii, binary_le, binary_be };

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  size_t data_start = 0;  // offset of the first byte after end_header
};

using Fail = std::function<void(const std::string&)>;  // throws

// Header: "ply", "format ...", then element/property lines up to "end_header". nullopt for
// a file not starting with "ply" (Assimp takes any file starting with "ply" as PLY; others
// it rejects itself).
std::optional<PlyHeader> read_ply_header(const std::string& data, const Fail& fail) {
  PlyHeader h;
  size_t pos = 0, line_no = 0;
  bool header_done = false;
  while (pos < data.size() && !header_done) {
    size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    const auto words = split_words(std::string_view(data).substr(pos, eol - pos));
    pos = std::min(eol + 1, data.size());
    ++line_no;
    const std::string at = "header line " + std::to_string(line_no);
    if (line_no == 1) {
      if (data.compare(0, 3, "ply") != 0 && data.compare(0, 3, "PLY") != 0) return std::nullopt;
      if (words.size() != 1 || words[0].size() != 3) fail("first line is not 'ply'");
      continue;
    }
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "end_header") {
      header_done = true;
    } else if (words[0] == "format" && words.size() >= 2) {
      if (words[1] == "ascii") h.format = PlyFormat::ascii;
      else if (words[1] == "binary_little_endian") h.format = PlyFormat::binary_le;
      else if (words[1] == "binary_big_endian") h.format = PlyFormat::binary_be;
      else fail(at + ": unknown format '" + printable(words[1]) + "'");
    } else if (words[0] == "element" && words.size() == 3) {
      PlyElement e;
      e.name = printable(words[1]);
      const std::optional<uint64_t> count = parse_exact<uint64_t>(words[2]);
      if (!count) fail(at + ": bad element count '" + printable(words[2]) + "'");
      e.count = count.value_or(0);
      h.elements.push_back(std::move(e));
    } else if (words[0] == "property" && !h.elements.empty()) {
      PlyProperty prop;
      if (words.size() == 5 && words[1] == "list") {
        prop.list = true;
        prop.count = ply_type(words[2]);
        prop.item = ply_type(words[3]);
        if (prop.count.size == 0 || prop.item.size == 0 || !prop.count.is_integer)
          fail(at + ": unsupported list types");
      } else if (words.size() == 3) {
        prop.item = ply_type(words[1]);
        if (prop.item.size == 0) fail(at + ": unknown property type '" + printable(words[1]) + "'");
      } else {
        fail(at + ": malformed property");
      }
      h.elements.back().properties.push_back(prop);
    } else {
      // Assimp's header parser can loop forever on garbage, so it never sees any.
      fail(at + ": unexpected '" + printable(words[0]) + "'");
    }
  }
  if (!header_done) fail("no end_header");
  h.data_start = pos;
  return h;
}

// Walks the binary element e from data[pos], advancing pos past it.
void skip_binary_element(const std::string& data, const PlyElement& e, bool big_endian, bool fixed,
                         uint64_t min_bytes, size_t& pos, const Fail& fail) {
  const size_t size = data.size();
  const std::string past = "element '" + e.name + "' runs past the end of the file (truncated?)";
  if (fixed) {
    pos += size_t(e.count * min_bytes);
    return;
  }
  for (uint64_t i = 0; i < e.count; ++i) {
    for (const PlyProperty& p : e.properties) {
      if (!p.list) {
        if (size - pos < size_t(p.item.size)) fail(past);
        pos += size_t(p.item.size);
        continue;
      }
      uint64_t n = 0;
      if (size - pos < size_t(p.count.size)) fail(past);
      if (!read_binary_count(data, pos, p.count, big_endian, n))
        fail("negative list length in element '" + e.name + "'");
      pos += size_t(p.count.size);
      if (n > (size - pos) / size_t(p.item.size)) fail(past);
      pos += size_t(n * uint64_t(p.item.size));
    }
  }
}

// Walks the ASCII element e from data[pos] token by token, advancing pos past it.
void skip_ascii_element(const std::string& data, const PlyElement& e, size_t& pos, const Fail& fail) {
  const size_t size = data.size();
  const std::string past = "element '" + e.name + "' runs past the end of the file (truncated?)";
  auto skip_token = [&]() -> std::string_view {
    while (pos < size && std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
    const size_t start = pos;
    while (pos < size && !std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
    if (pos == start) fail(past);
    return std::string_view(data).substr(start, pos - start);
  };
  for (uint64_t i = 0; i < e.count; ++i) {
    for (const PlyProperty& p : e.properties) {
      if (!p.list) {
        skip_token();
        continue;
      }
      const std::string_view t = skip_token();
      const std::optional<uint64_t> count = parse_exact<uint64_t>(t);
      if (!count) fail("bad list length '" + printable(t) + "' in element '" + printable(e.name) + "'");
      const uint64_t n = count.value_or(0);
      if (n > (size - pos) / 2 + 1) fail(past);
      for (uint64_t k = 0; k < n; ++k) skip_token();
    }
  }
}

}  // namespace

void check_ply_structure(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Fail fail = [&](const std::string& why) { throw Error(what + ": corrupt PLY file: " + why); };

  const std::optional<PlyHeader> header = read_ply_header(data, fail);
  if (!header) return;
  const size_t size = data.size();
  size_t pos = header->data_start;
  for (const PlyElement& e : header->elements) {
    // Fast bound first: a binary element takes at least the bytes of its scalars and list
    // lengths, an ASCII one two characters per property (value and separator).
    uint64_t min_bytes = 0;
    bool fixed = true;
    for (const PlyProperty& p : e.properties) {
      min_bytes += header->format == PlyFormat::ascii ? 2u : uint64_t(p.list ? p.count.size : p.item.size);
      fixed = fixed && !p.list;
    }
    const uint64_t left = size - pos;
    if (e.count > left || (min_bytes > 0 && e.count > left / min_bytes))
      fail("the header declares " + std::to_string(e.count) + " " + e.name + " elements but only " +
           std::to_string(left) + " bytes follow");
    if (header->format != PlyFormat::ascii)
      skip_binary_element(data, e, header->format == PlyFormat::binary_be, fixed, min_bytes, pos, fail);
    else
      skip_ascii_element(data, e, pos, fail);
  }
}

}  // namespace glint
