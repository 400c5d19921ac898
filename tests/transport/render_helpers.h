// tests/transport/render_helpers.h — small scenes built in code and rendered in-process.
#pragma once

#include <glint/render/scene.h>
#include <glint/transport/renderer.h>

#include <memory>
#include <string>

namespace glint::test {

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

inline std::unique_ptr<Scene> load_scene_xml(const std::string& xml) {
  return Scene::load(parse_scene_string(xml, GLINT_SOURCE_DIR "/tests/data/scenes", {}, "test.xml"));
}

inline Image render_image(const Scene& scene, int64_t spp, uint64_t seed = 1,
                          DirectMode mode = DirectMode::Mis, int threads = 0) {
  RenderOptions o;
  o.spp = spp;
  o.seed = seed;
  o.direct_mode = mode;
  o.threads = threads;
  return render(scene, o).film.develop();
}

}  // namespace glint::test
