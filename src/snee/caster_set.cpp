// src/snee/caster_set.cpp — the caster triangles of a scene (caster_set.h).
#include <glint/snee/caster_set.h>

#include <glint/render/caster_geometry.h>

namespace glint {

CasterSet CasterSet::collect(const Scene& scene, const std::vector<bool>& casts) {
  CasterSet set;
  const std::vector<TriangleMesh>& meshes = scene.meshes();
  set.m_first_of_mesh.assign(meshes.size(), -1);
  for (uint32_t id = 0; id < meshes.size(); ++id) {
    if (!casts.empty() && !casts[id]) continue;
    if (scene.light_of(id) >= 0) continue;  // an emitter is not a caster
    const std::optional<CasterLobeParams> params = scene.material_of(id).caster_params();
    if (!params) continue;
    Entry e;
    e.mesh_id = id;
    e.first = static_cast<uint32_t>(set.m_triangles.size());
    e.reflect.alpha = params->alpha;
    e.reflect.dielectric = params->dielectric;
    e.reflect.eta = params->eta;
    e.reflect.eta_c = params->conductor_eta;
    e.reflect.k_c = params->conductor_k;
    e.refract = e.reflect;
    e.refract.refract = true;
    const TriangleMesh& mesh = meshes[id];
    set.m_first_of_mesh[id] = e.first;
    const auto entry = static_cast<uint32_t>(set.m_meshes.size());
    for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
      const TriangleSlopeFrame& f = *scene.caster_frame(id, t);  // computed at scene load
      CasterTriangle tri;
      for (int j = 0; j < 3; ++j) {
        tri.p[j] = mesh.positions[mesh.indices[3 * t + j]];
        tri.slope[j] = f.slope[j];
      }
      tri.frame = f.frame;
      set.m_triangles.push_back(tri);
      set.m_mesh_of.push_back(entry);
    }
    set.m_meshes.push_back(e);
  }
  return set;
}

}  // namespace glint
