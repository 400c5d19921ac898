// NaN, ±Inf and overflowing numbers in every numeric parameter of every plugin the parser
// accepts (the plugin table drives the cases, so a new parameter is covered when it is
// added): each is an error naming the file and line, never a value that reaches a render.
#include "support/scratch.h"

#include <glint/scene_io/scene_desc.h>
#include "scene_io/plugin_schema.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace glint {
namespace {

using scene_detail::Kind;
using scene_detail::ParamSpec;
using scene_detail::PluginSpec;

// The element of parameter `p` holding `value` where a number goes; "" for kinds that hold
// no number.
std::string param_element(const ParamSpec& p, const std::string& value) {
  const std::string n = std::string("name=\"") + p.name + "\"";
  switch (p.kind) {
    case Kind::Float:
    case Kind::Ior: return "<float " + n + " value=\"" + value + "\"/>";
    case Kind::Int: return "<integer " + n + " value=\"" + value + "\"/>";
    case Kind::Color:
    case Kind::ColorOrTexture: return "<rgb " + n + " value=\"0.5, " + value + ", 0.5\"/>";
    case Kind::Point: return "<point " + n + " x=\"0\" y=\"" + value + "\" z=\"0\"/>";
    case Kind::Vector: return "<vector " + n + " x=\"0\" y=\"0\" z=\"" + value + "\"/>";
    case Kind::Transform: return "<transform " + n + "><translate x=\"" + value + "\"/></transform>";
    default: return "";
  }
}

// The plugin with `inner` as its first child, where a scene holds that category.
std::string in_context(const PluginSpec& plugin, const std::string& inner) {
  const std::string cat = plugin.category, open = "<" + cat + " type=\"" + plugin.type + "\">",
                    element = open + "\n" + inner + "\n</" + cat + ">";
  if (cat == "sensor" || cat == "integrator" || cat == "shape") return element;
  if (cat == "film" || cat == "sampler") return "<sensor type=\"perspective\">\n" + element + "\n</sensor>";
  if (cat == "rfilter")
    return "<sensor type=\"perspective\"><film type=\"hdrfilm\">\n" + element + "\n</film></sensor>";
  if (cat == "bsdf") return "<bsdf type=\"" + std::string(plugin.type) + "\" id=\"b\">\n" + inner + "\n</bsdf>";
  if (cat == "emitter")
    return std::string(plugin.type) == "area" ? "<shape type=\"sphere\">\n" + element + "\n</shape>" : element;
  if (cat == "texture")
    return "<bsdf type=\"diffuse\"><texture type=\"" + std::string(plugin.type) + "\" name=\"reflectance\">\n" +
           inner + "\n</texture></bsdf>";
  return "";
}

TEST(SceneParserNonFinite, EveryNumericParameterOfEveryPluginRefusesNanAndInf) {
  size_t cases = 0;
  std::map<std::string, int> per_kind;
  for (const PluginSpec& plugin : scene_detail::plugin_table()) {
    for (const ParamSpec& p : plugin.params) {
      for (const char* value : {"nan", "inf", "-inf", "1e400", "NaN"}) {
        const std::string inner = param_element(p, value);
        if (inner.empty()) continue;
        const std::string element = in_context(plugin, inner);
        ASSERT_FALSE(element.empty()) << "category '" << plugin.category << "' has no context in this test";
        const std::string xml = "<scene version=\"3.0.0\">\n" + element + "\n</scene>\n";
        const std::string what = std::string(plugin.category) + " " + plugin.type + " " + p.name + "=" + value;
        const std::string msg = test::error_of([&] { parse_scene_string(xml, ".", {}, "nonfinite.xml"); });
        EXPECT_NE(msg.find("nonfinite.xml:"), std::string::npos) << what << ": " << msg;
        EXPECT_NE(msg.find(value), std::string::npos) << what << ": " << msg;
        ++cases;
        ++per_kind[std::to_string(int(p.kind))];
      }
    }
  }
  EXPECT_GE(cases, 300u);          // ~80 numeric parameters × 5 values
  EXPECT_GE(per_kind.size(), 6u);  // float, int, ior, colour, point/vector, transform
}

}  // namespace
}  // namespace glint
