// glint/snee/caustic_envmap.h — an environment map as a caustic light (docs/method.md §11,
// "Environment maps"): its bright cells are caustic NEE's light, every other direction of
// the sphere stays with the path tracer.
//
// Cells are the lat-long texels' footprints: cell (x, y) of a W × H map holds the directions
// with φ ∈ [2πx/W, 2π(x+1)/W), θ ∈ [πy/H, π(y+1)/H), as envmap_world_to_uv (lights.h)
// decides. A texel is bright when its luminance is at least `fraction` × the map's largest
// (SneeSettings::env_fraction). Radiance is the bilinear reconstruction of the texels, so a
// texel lights the directions of the 3×3 cells around its own: the bright set is the bright
// texels' cells dilated by one cell (x wraps, y clamps), less the cells whose radiance is 0.
//
// Directions are drawn over the bright set only: a cell with probability ∝ ∫_cell L dω (taken
// as the bilinear reconstruction's mean over the cell in (u, v) — texels x−1, x, x+1 weigh
// 1/8, 6/8, 1/8 per axis — times the cell's solid angle), then uniformly in solid angle
// within it; the density p_ω is P(cell)/Ω(cell), constant over a cell, 0 outside the set.
// contains(), pdf() and sample() decide membership through the same cell_of(), so the
// directions caustic NEE samples are exactly the ones CausticMap::owns gives it.
#pragma once

#include <glint/core/sampling.h>
#include <glint/render/lights.h>
#include <glint/snee/caustic_light.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace glint {

class EnvmapBrightSet {
 public:
  EnvmapBrightSet() = default;
  // fraction in [0, 1]: 0 takes every cell with radiance.
  EnvmapBrightSet(const EnvmapLight& light, float fraction);

  bool empty() const { return m_cells.empty(); }
  size_t cell_count() const { return m_cells.size(); }
  // The cell (y·W + x) of a unit world direction.
  uint32_t cell_of(glm::vec3 d) const;
  // Whether the unit world direction d (from the scene towards the sky) is caustic NEE's.
  bool contains(glm::vec3 d) const { return slot_of(d) >= 0; }
  // Solid-angle density of sample() at d; 0 outside the bright set.
  float pdf(glm::vec3 d) const;
  // A unit world direction of the bright set with its density (pdf(dir) exactly); nullopt
  // for an empty set or a direction rounding into a cell outside it. u: two uniforms.
  struct Direction {
    glm::vec3 dir{0.0f};
    float pdf = 0.0f;
  };
  std::optional<Direction> sample(glm::vec2 u) const;
  // The light end of a caustic path through a direction drawn with sample() (ok = false when
  // it gives none): at infinity, with CausticLightPoint::pdf_dir its density.
  CausticLightPoint light_point(glm::vec2 u) const;

  double solid_angle() const { return m_solid_angle; }  // of the bright set, sr
  double power_share() const { return m_power_share; }  // its share of ∫ L dω over the sphere

 private:
  int32_t slot_of(glm::vec3 d) const;  // index into m_cells, or −1

  int m_width = 0, m_height = 0;
  glm::mat3 m_to_world{1.0f};
  std::vector<uint32_t> m_cells;  // the bright cells, ascending
  std::vector<float> m_density;   // per bright cell: p_ω = P(cell)/Ω(cell)
  Distribution1D m_choice;        // over m_cells ∝ ∫_cell L dω
  double m_solid_angle = 0.0, m_power_share = 0.0;
};

}  // namespace glint
