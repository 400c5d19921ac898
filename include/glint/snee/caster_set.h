// glint/snee/caster_set.h — the caster triangles of a scene: every triangle of a mesh whose
// material is a smooth or rough conductor or dielectric (Material::is_caster) and that casts
// caustics (the shape's `caustics` flag), with its base frame and vertex-normal slopes
// (render/caster_geometry.h) and its lobes (docs/method.md §11).
#pragma once

#include <glint/render/scene.h>
#include <glint/snee/specular_triangle.h>

#include <cstdint>
#include <vector>

namespace glint {

class CasterSet {
 public:
  CasterSet() = default;
  // The casters of `scene`; casts[mesh_id] false leaves a caster mesh out (its triangles
  // then stay with the path tracer). casts may be empty: every caster mesh casts.
  static CasterSet collect(const Scene& scene, const std::vector<bool>& casts = {});

  size_t size() const { return m_triangles.size(); }
  bool empty() const { return m_triangles.empty(); }
  const CasterTriangle& triangle(uint32_t c) const { return m_triangles[c]; }
  const std::vector<CasterTriangle>& triangles() const { return m_triangles; }
  uint32_t mesh_of(uint32_t c) const { return m_meshes[m_mesh_of[c]].mesh_id; }
  uint32_t prim_of(uint32_t c) const { return c - m_meshes[m_mesh_of[c]].first; }
  // The lobe of caster c: reflection, or (dielectrics) refraction.
  const CasterLobe& lobe(uint32_t c, bool refract) const {
    const Entry& e = m_meshes[m_mesh_of[c]];
    return refract ? e.refract : e.reflect;
  }
  bool is_dielectric(uint32_t c) const { return m_meshes[m_mesh_of[c]].reflect.dielectric; }
  bool is_rough(uint32_t c) const { return !m_meshes[m_mesh_of[c]].reflect.is_smooth(); }
  // The caster index of a scene triangle, or −1 when it is not a caster.
  int64_t index_of(uint32_t mesh_id, uint32_t prim_id) const {
    if (mesh_id >= m_first_of_mesh.size()) return -1;
    const int64_t first = m_first_of_mesh[mesh_id];
    return first < 0 ? -1 : first + int64_t(prim_id);
  }

 private:
  struct Entry {
    uint32_t mesh_id = 0;
    uint32_t first = 0;  // index of the mesh's first triangle in m_triangles
    CasterLobe reflect, refract;
  };
  std::vector<CasterTriangle> m_triangles;
  std::vector<uint32_t> m_mesh_of;        // per caster: index into m_meshes
  std::vector<Entry> m_meshes;
  std::vector<int64_t> m_first_of_mesh;   // per scene mesh: first caster index or −1
};

}  // namespace glint
