// src/render/cutout.h — a shape with holes: Mitsuba's mask bsdf, made where pbrt-v4 makes
// its alpha textures, in the ray intersector (accel_embree.cpp calls keeps() from an
// Embree filter function). Camera, indirect and shadow rays all pass through the holes,
// so light through a leaf's gaps is sampled like any other light, and a pass is not a
// bounce (Mitsuba counts it as one: the images agree where max_depth does not cut paths).
//
// Opacity α(uv) is the luminance of the mask's texture, clamped to [0, 1]. α = 1 keeps a
// hit and α = 0 skips it; in between a ray keeps it with probability α, decided by a hash
// of the ray and the triangle, so that the expected image is Mitsuba's α f + (1 − α) pass.
#pragma once

#include <glint/core/rng.h>
#include <glint/render/texture.h>
#include <glint/scene_io/mesh.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace glint {

class Cutout {
 public:
  // The mesh must outlive the cut-out (the scene keeps both).
  Cutout(ColorTexture opacity, const TriangleMesh& mesh) : m_opacity(std::move(opacity)), m_mesh(&mesh) {}

  // Opacity at barycentrics (b1, b2) of triangle prim; a mesh without uvs has (0,0),
  // (1,0), (0,1) at its corners, as Scene::interaction gives it.
  float opacity(uint32_t prim, float b1, float b2) const {
    glm::vec2 uv(b1, b2);
    if (m_mesh->has_uvs()) {
      const uint32_t* i = &m_mesh->indices[3 * size_t(prim)];
      uv = (1.0f - b1 - b2) * m_mesh->uvs[i[0]] + b1 * m_mesh->uvs[i[1]] + b2 * m_mesh->uvs[i[2]];
    }
    const glm::vec3 c = m_opacity.eval(uv);
    return std::clamp(0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z, 0.0f, 1.0f);
  }

  // Whether a ray (origin o, direction d) keeps its hit on triangle prim at (b1, b2).
  bool keeps(uint32_t prim, float b1, float b2, const float o[3], const float d[3]) const {
    const float a = opacity(prim, b1, b2);
    if (a >= 1.0f) return true;
    if (!(a > 0.0f)) return false;
    return ray_uniform(prim, o, d) < a;
  }

  // A uniform number in [0, 1) from the ray's and the triangle's bits.
  static float ray_uniform(uint32_t prim, const float o[3], const float d[3]) {
    uint64_t h = mix_bits(prim + 0x9e3779b97f4a7c15ULL);
    for (int k = 0; k < 3; ++k) {
      uint32_t bo, bd;
      std::memcpy(&bo, &o[k], 4);
      std::memcpy(&bd, &d[k], 4);
      h = mix_bits(h ^ (uint64_t(bo) << 32 | bd));
    }
    return float(h >> 40) * 0x1p-24f;
  }

 private:
  ColorTexture m_opacity;
  const TriangleMesh* m_mesh;
};

}  // namespace glint
