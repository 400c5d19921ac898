// tests/support/render.h — scenes built in code (support/scene_xml.h), loaded and rendered
// in-process.
#pragma once

#include <glint/render/scene.h>
#include <glint/transport/renderer.h>

#include "support/scene_xml.h"

#include <memory>
#include <string>

namespace glint::test {

// The scene of `xml`, relative paths resolved against tests/data/scenes; `name` is the file
// name that messages give.
inline std::unique_ptr<Scene> load_scene_xml(const std::string& xml, const SceneLoadOptions& options = {},
                                             const std::string& name = "test.xml") {
  return Scene::load(parse_scene_string(xml, GLINT_SOURCE_DIR "/tests/data/scenes", {}, name), options);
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
