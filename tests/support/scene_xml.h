// tests/support/scene_xml.h — scene descriptions (Mitsuba 3 XML) built as strings in tests.
#pragma once

#include <string>

namespace glint::test {

// `body` inside a <scene version="3.0.0"> element.
inline std::string wrap_scene(const std::string& body) {
  return "<scene version=\"3.0.0\">\n" + body + "</scene>\n";
}

// A <scene> around `body` with a perspective sensor looking from `origin` at `target`.
inline std::string scene_xml(const std::string& body, const std::string& origin,
                             const std::string& target, int width, int height, double fov,
                             int max_depth, const std::string& filter = "box",
                             const std::string& up = "0, 1, 0",
                             const std::string& sampler = "independent") {
  return "<scene version=\"3.0.0\">\n"
         "<integrator type=\"path\"><integer name=\"max_depth\" value=\"" +
         std::to_string(max_depth) +
         "\"/></integrator>\n"
         "<sensor type=\"perspective\"><float name=\"fov\" value=\"" + std::to_string(fov) +
         "\"/>\n<transform name=\"to_world\"><lookat origin=\"" + origin + "\" target=\"" +
         target + "\" up=\"" + up +
         "\"/></transform>\n"
         "<film type=\"hdrfilm\"><integer name=\"width\" value=\"" + std::to_string(width) +
         "\"/><integer name=\"height\" value=\"" + std::to_string(height) +
         "\"/><rfilter type=\"" + filter + "\"/></film><sampler type=\"" + sampler +
         "\"><integer name=\"sample_count\" value=\"64\"/></sampler></sensor>\n" + body +
         "</scene>\n";
}

}  // namespace glint::test
