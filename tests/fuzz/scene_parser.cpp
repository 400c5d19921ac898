// tests/fuzz/scene_parser.cpp — the Mitsuba 3 XML reader (parse_scene_string).
//
// Input: optional leading lines "-D name=value" (the command line's defines), then the XML.
// The XML is read with the scratch directory as its base, which holds a few files to
// <include> and refer to: inc/bsdfs.xml (two bsdfs with ids), inc/defaults.xml (a
// <default> and a shape using it), inc/self.xml (includes itself: a cycle), inc/outer.xml
// (includes inc/bsdfs.xml), tri.obj and map.png (paths that exist).
#include "entry_points.h"
#include "fuzz_support.h"

#include <glint/core/error.h>
#include <glint/scene_io/scene_desc.h>

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

namespace glint::fuzz {
namespace {

void write_text(const std::string& name, std::string_view text) {
  write_scratch_file(name, reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

// The in-directory file set, written once per process.
const std::string& include_dir() {
  static const std::string dir = [] {
    std::filesystem::create_directories(scratch_dir() + "/inc");
    write_text("inc/bsdfs.xml",
               "<scene version=\"3.0.0\">\n"
               "  <bsdf type=\"diffuse\" id=\"white\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf>\n"
               "  <bsdf type=\"roughconductor\" id=\"metal\"><float name=\"alpha\" value=\"$alpha\"/></bsdf>\n"
               "</scene>\n");
    write_text("inc/defaults.xml",
               "<scene version=\"3.0.0\">\n"
               "  <default name=\"alpha\" value=\"0.1\"/>\n"
               "  <shape type=\"rectangle\"><ref id=\"white\"/>\n"
               "    <transform name=\"to_world\"><scale value=\"2\"/><rotate x=\"1\" angle=\"-90\"/></transform>\n"
               "  </shape>\n"
               "</scene>\n");
    write_text("inc/self.xml", "<scene version=\"3.0.0\"><include filename=\"self.xml\"/></scene>\n");
    write_text("inc/outer.xml", "<scene version=\"3.0.0\"><include filename=\"bsdfs.xml\"/></scene>\n");
    write_text("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write_text("map.png", "only its existence is checked by the parser");
    return scratch_dir();
  }();
  return dir;
}

}  // namespace

int scene_parser(const uint8_t* data, size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::map<std::string, std::string> defines;
  while (text.substr(0, 3) == "-D ") {
    const size_t end = std::min(text.find('\n'), text.size());
    const std::string_view line = text.substr(3, end - 3);
    const size_t eq = line.find('=');
    if (eq != std::string_view::npos) defines[std::string(line.substr(0, eq))] = std::string(line.substr(eq + 1));
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  try {
    const SceneDesc scene = parse_scene_string(std::string(text), include_dir(), defines, "<fuzz>");
    (void)scene;
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace glint::fuzz
