// src/render/glint_map.cpp — shared normal maps and trees for glint materials.
#include <glint/render/glint_map.h>

#include <glint/core/error.h>
#include <glint/ndf/footprint.h>
#include <glint/ndf/generators.h>

#include <cstdlib>
#include <filesystem>

namespace glint {

GlintMap::GlintMap(NormalMap map, std::string name)
    : m_map(std::move(map)), m_histogram(m_map), m_tree(std::make_unique<SlopeTree>(m_map)),
      m_name(std::move(name)) {
}

glm::dvec2 GlintMap::slope_at(glm::dvec2 t) const {
  const TexelTriangle tri = FootprintKernel::triangle_at(t);
  const double fx = t.x - double(tri.i), fy = t.y - double(tri.j);
  auto s = [&](int64_t dx, int64_t dy) {
    return glm::dvec2(m_map.slope(static_cast<int>(tri.i + dx), static_cast<int>(tri.j + dy)));
  };
  // k = 0: (i,j), (i+1,j), (i+1,j+1); k = 1: (i,j), (i+1,j+1), (i,j+1) (footprint.h).
  if (tri.k == 0) return s(0, 0) + fx * (s(1, 0) - s(0, 0)) + fy * (s(1, 1) - s(1, 0));
  return s(0, 0) + fx * (s(1, 1) - s(0, 1)) + fy * (s(0, 1) - s(0, 0));
}

std::string default_map_cache_dir() {
  const char* env = std::getenv("GLINT_MAP_CACHE");
  return env && *env ? std::string(env) : std::string("normalmaps/cache");
}

std::shared_ptr<const GlintMap> GlintMapCache::get(const std::string& source, bool green_down) {
  const std::string key = source + (green_down ? "|green_down" : "");
  std::lock_guard lock(m_mutex);
  if (auto it = m_maps.find(key); it != m_maps.end()) return it->second;
  NormalMap map;
  if (!std::filesystem::exists(source) && source.find(':') != std::string::npos) {
    const GeneratorSpec spec = parse_generator_spec(source);
    map = cached_normal_map(spec, m_cache_dir);
  } else {
    NormalMapLoadOptions options;
    options.green_down = green_down;
    map = NormalMap::load(source, options);
  }
  auto shared = std::make_shared<const GlintMap>(std::move(map), source);
  m_maps[key] = shared;
  return shared;
}

}  // namespace glint
