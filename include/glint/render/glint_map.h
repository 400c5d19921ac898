// glint/render/glint_map.h — the normal maps of glint materials, loaded or generated once
// and shared (with their slope trees) by every material that names the same map.
#pragma once

#include <glint/ndf/normal_map.h>
#include <glint/ndf/slope_histogram.h>
#include <glint/ndf/slope_tree.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace glint {

// A normal map and its quad-tree; the tree refers to the map, so neither moves.
class GlintMap {
 public:
  GlintMap(NormalMap map, std::string name);
  GlintMap(const GlintMap&) = delete;
  GlintMap& operator=(const GlintMap&) = delete;

  const NormalMap& map() const { return m_map; }
  const SlopeTree& tree() const { return *m_tree; }
  const std::string& name() const { return m_name; }
  // The slope at texel-space point t (unwrapped; texel centres at integers), interpolated
  // over the texel triangle holding t exactly as the NDF queries interpolate (footprint.h's
  // triangulation): what a point sample of the map sees.
  glm::dvec2 slope_at(glm::dvec2 t) const;
  // How the texel slopes are spread (the pixel footprint's lattice density, glint_bsdf.h).
  const SlopeHistogram& histogram() const { return m_histogram; }

 private:
  NormalMap m_map;
  SlopeHistogram m_histogram;
  std::unique_ptr<SlopeTree> m_tree;
  std::string m_name;
};

// Maps by (source, green_down). `source` is a file path or a generator spec
// ("scratches:8192:seed=3", generated into cache_dir on first use: generators.h).
class GlintMapCache {
 public:
  explicit GlintMapCache(std::string cache_dir) : m_cache_dir(std::move(cache_dir)) {}
  // Throws glint::Error naming the file or spec.
  std::shared_ptr<const GlintMap> get(const std::string& source, bool green_down);

 private:
  std::string m_cache_dir;
  std::mutex m_mutex;
  std::map<std::string, std::shared_ptr<const GlintMap>> m_maps;
};

// The generator cache directory: $GLINT_MAP_CACHE if set, else "normalmaps/cache".
std::string default_map_cache_dir();

}  // namespace glint
