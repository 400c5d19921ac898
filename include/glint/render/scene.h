// glint/render/scene.h — a loaded scene: world-space meshes in an Embree BVH, their
// materials and emitters, the lights, the camera. Built once from a SceneDesc, then
// immutable and shared by all render threads.
#pragma once

#include <glint/render/camera.h>
#include <glint/render/caster_geometry.h>
#include <glint/render/interaction.h>
#include <glint/render/lights.h>
#include <glint/render/material.h>
#include <glint/render/ray.h>
#include <glint/scene_io/mesh.h>
#include <glint/scene_io/scene_desc.h>

#include <memory>
#include <string>
#include <vector>

namespace glint {

class Accel;
class Cutout;

struct SceneLoadOptions {
  bool glints = true;            // false: glint BSDFs as plain normal-mapped microfacets
  std::string map_cache_dir = default_map_cache_dir();  // generated glint maps
  int sphere_subdivisions = 64;  // θ bands of a tessellated `sphere` (area short by ~0.05%)
  int disk_segments = 128;
  int cylinder_segments = 128;   // around a `cylinder` (rings along it: quads about square)
};

class Scene {
 public:
  // Loads meshes, textures, environment maps; builds materials, lights and the BVH.
  // Throws glint::Error "file:line: ..." naming the scene element at fault (a missing or
  // corrupt mesh/texture names the path looked for).
  static std::unique_ptr<Scene> load(const SceneDesc& desc, const SceneLoadOptions& options = {});

  // Closest hit along rd.ray, with its differential geometry (computed from the ray
  // differentials when rd has them). False on a miss.
  bool intersect(const RayDifferential& rd, SurfaceInteraction* si) const;
  bool intersect(const Ray& ray, Hit* hit) const;
  bool occluded(const Ray& ray) const;
  // The SurfaceInteraction of a hit (rd supplies the direction and differentials).
  SurfaceInteraction interaction(const RayDifferential& rd, const Hit& hit) const;

  const SceneDesc& desc() const { return m_desc; }
  const PerspectiveCamera& camera() const { return m_camera; }
  const std::vector<TriangleMesh>& meshes() const { return m_meshes; }
  const Material& material_of(uint32_t mesh_id) const { return m_materials[m_mesh_material[mesh_id]]; }
  // The base frame of triangle prim_id of a mesh whose material is a caster
  // (Material::is_caster; computed at load), or nullptr for any other mesh.
  const TriangleSlopeFrame* caster_frame(uint32_t mesh_id, uint32_t prim_id) const {
    const std::vector<TriangleSlopeFrame>& f = m_caster_frames[mesh_id];
    return f.empty() ? nullptr : &f[prim_id];
  }
  // Whether some material renders glints (Material::has_glints).
  bool has_glint_materials() const {
    return std::any_of(m_materials.begin(), m_materials.end(), [](const Material& m) { return m.has_glints(); });
  }
  // Index into lights() of the area light on a mesh, or −1.
  int light_of(uint32_t mesh_id) const { return m_mesh_light[mesh_id]; }
  const std::vector<Light>& lights() const { return m_lights; }
  const std::vector<uint32_t>& infinite_lights() const { return m_infinite_lights; }
  // Whether a ray can find emission at all (an area light or an infinite light): without,
  // a path's last vertex need not sample a continuation that could only look for emission.
  bool has_hittable_emitters() const { return m_has_area_lights || !m_infinite_lights.empty(); }
  const LightSampler& light_sampler() const { return m_light_sampler; }
  SceneSphere bounding_sphere() const { return m_sphere; }
  size_t triangle_count() const;
  ~Scene();

 private:
  Scene() = default;
  // The steps of load(), in order: meshes are final after the first, so that the cut-outs,
  // area lights and the BVH may point into them.
  void load_meshes(const SceneLoadOptions& options, MaterialResources& resources);
  void load_cutouts();
  void load_lights();
  void build_accel();

  SceneDesc m_desc;
  PerspectiveCamera m_camera{39.5978, FovAxis::X, 1, 1, 0.01, 1e4, glm::mat4(1.0f)};
  std::vector<TriangleMesh> m_meshes;   // Embree shares their index arrays: never resized after build
  std::vector<Material> m_materials;
  std::vector<int> m_mesh_material;     // per mesh: index into m_materials
  std::vector<int> m_mesh_light;        // per mesh: index into m_lights or −1
  std::vector<std::vector<TriangleSlopeFrame>> m_caster_frames;  // per mesh: per triangle, casters only
  std::vector<Light> m_lights;          // area lights point into m_meshes
  std::vector<uint32_t> m_infinite_lights;
  bool m_has_area_lights = false;
  LightSampler m_light_sampler;
  SceneSphere m_sphere;
  // Embree's BVH over m_meshes (src/render/accel.h). Declared last: destroyed before the
  // meshes, whose index arrays it shares.
  std::vector<std::unique_ptr<const Cutout>> m_cutouts;  // per mesh: its holes (a mask bsdf) or null
  std::unique_ptr<const Accel> m_accel;
};

// Ray origin offset off the surface at p with unit geometric normal ng, to the side of
// `towards` (Wächter & Binder 2019, "A fast and robust method for avoiding
// self-intersection", Ray Tracing Gems ch. 6: a few float ulps along ng, scaled with |p|).
glm::vec3 offset_ray_origin(glm::vec3 p, glm::vec3 ng, glm::vec3 towards);

}  // namespace glint
