// src/render/scene.cpp — SceneDesc → meshes, materials, lights, BVH; hit → interaction.
#include <glint/render/scene.h>

#include <glint/scene_io/gltf_io.h>
#include <glint/scene_io/obj_materials.h>

#include <algorithm>

#include "core/text.h"
#include "render/accel.h"
#include "render/cutout.h"

#include <glint/core/error.h>
#include <glint/io/image.h>
#include <glint/scene_io/mesh_io.h>
#include <glint/render/shapes.h>

#include <cstring>

namespace glint {

namespace {

std::string where(const std::string& file, int line) { return file_line(file, line) + ": "; }

// Whether some triangle has an area > 0 (a mesh of points or lines is nothing to render).
bool has_positive_area(const TriangleMesh& m) {
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                    c = m.positions[m.indices[3 * t + 2]];
    if (glm::length(glm::cross(b - a, c - a)) > 0.0f) return true;
  }
  return false;
}

TriangleMesh build_shape_mesh(const ShapeDesc& s, const SceneLoadOptions& options) {
  switch (s.type) {
    case ShapeType::Obj:
    case ShapeType::Ply:
    case ShapeType::Serialized: {
      TriangleMesh m = s.type == ShapeType::Serialized
                           ? load_serialized_mesh(s.filename, s.shape_index, s.to_world, s.flip_normals)
                           : load_mesh(s.filename, s.to_world, s.flip_normals);
      if (s.face_normals) m.normals.clear();
      if (s.smooth_normals && !m.has_normals()) compute_smooth_normals(m);
      return m;
    }
    case ShapeType::Mesh: return *s.mesh;
    case ShapeType::Gltf: throw Error("a gltf shape must be expanded first (expand_gltf_shapes)");
    case ShapeType::Rectangle: return make_rectangle(s.to_world, s.flip_normals);
    case ShapeType::Cube: return make_cube(s.to_world, s.flip_normals);
    case ShapeType::Disk: return make_disk(s.to_world, options.disk_segments, s.flip_normals);
    case ShapeType::Sphere:
      return make_sphere(s.centre, static_cast<float>(s.radius), s.to_world,
                         options.sphere_subdivisions, s.flip_normals);
    case ShapeType::Cylinder:
      return make_cylinder(s.p0, s.p1, static_cast<float>(s.radius), s.to_world, options.cylinder_segments,
                           0, s.flip_normals);
    case ShapeType::Waves: return make_waves(s.waves, s.to_world, s.flip_normals);
    case ShapeType::Lathe: return make_lathe(s.lathe, s.to_world, s.flip_normals);
  }
  return {};
}

// World centre and radius of a sphere shape if to_world is a similarity (rotation,
// uniform scale, translation): then the analytic sphere can be cone-sampled.
bool analytic_sphere(const ShapeDesc& s, glm::vec3* centre, float* radius) {
  const glm::mat3 m(s.to_world);
  const float l0 = glm::length(m[0]), l1 = glm::length(m[1]), l2 = glm::length(m[2]);
  const float tol = 1e-4f * l0;
  if (std::abs(l0 - l1) > tol || std::abs(l0 - l2) > tol) return false;
  if (std::abs(glm::dot(m[0], m[1])) > tol * l0 || std::abs(glm::dot(m[0], m[2])) > tol * l0 ||
      std::abs(glm::dot(m[1], m[2])) > tol * l0)
    return false;
  *centre = glm::vec3(s.to_world * glm::vec4(s.centre, 1.0f));
  *radius = static_cast<float>(s.radius) * l0;
  return true;
}

Light build_emitter(const EmitterDesc& e) {
  switch (e.type) {
    case EmitterType::Point: return PointLight{e.position, e.intensity};
    case EmitterType::Spot: {
      SpotLight l;
      l.position = glm::vec3(e.to_world * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
      const glm::vec3 axis = glm::normalize(glm::vec3(e.to_world * glm::vec4(0.0f, 0.0f, 1.0f, 0.0f)));
      const glm::vec3 up = glm::vec3(e.to_world * glm::vec4(0.0f, 1.0f, 0.0f, 0.0f));
      l.frame = Frame::from_normal_tangent(axis, glm::cross(up, axis));
      l.intensity = e.intensity;
      l.cutoff_angle = static_cast<float>(e.cutoff_angle * kPi / 180.0);
      l.beam_width = static_cast<float>(e.beam_width * kPi / 180.0);
      return l;
    }
    case EmitterType::Directional:
      return DirectionalLight{glm::normalize(e.direction), e.irradiance};
    case EmitterType::Constant: return ConstantLight{e.radiance};
    case EmitterType::Envmap: {
      try {
        // And what the light builds per pixel: its RGB copy, luminance and sampling density,
        // and the 2D distribution's function and CDF (lights.cpp), ~36 bytes.
        Image image = read_image(e.filename, nullptr, 40.0);
        return make_envmap_light(std::move(image), e.to_world, static_cast<float>(e.scale), e.filename);
      } catch (const Error& err) {
        throw Error(where(e.file, e.line) + err.what());
      }
    }
    case EmitterType::Area: break;
  }
  throw Error(where(e.file, e.line) + "an area emitter must sit inside a shape");
}

}  // namespace

glm::vec3 offset_ray_origin(glm::vec3 p, glm::vec3 ng, glm::vec3 towards) {
  // Ray Tracing Gems ch. 6, Listing 6-1: integer ulp offsets away from the origin of the
  // float grid, a plain float offset near zero where ulps are tiny.
  constexpr float kOrigin = 1.0f / 32.0f, kFloatScale = 1.0f / 65536.0f, kIntScale = 256.0f;
  const glm::vec3 n = glm::dot(ng, towards) < 0.0f ? -ng : ng;
  glm::vec3 out;
  for (int i = 0; i < 3; ++i) {
    const auto of = static_cast<int32_t>(kIntScale * n[i]);
    int32_t bits;
    std::memcpy(&bits, &p[i], 4);
    bits += p[i] < 0.0f ? -of : of;
    float pi;
    std::memcpy(&pi, &bits, 4);
    out[i] = std::abs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : pi;
  }
  return out;
}

std::unique_ptr<Scene> Scene::load(const SceneDesc& desc, const SceneLoadOptions& options) {
  // Assets whose files carry materials become one mesh shape per material first.
  const auto expands = [](const ShapeDesc& s) {
    return s.type == ShapeType::Gltf || (s.type == ShapeType::Obj && s.load_materials && s.bsdf < 0);
  };
  if (std::any_of(desc.shapes.begin(), desc.shapes.end(), expands)) {
    SceneDesc expanded = desc;
    expand_gltf_shapes(expanded, gltf_texture_dir(options.map_cache_dir));
    expand_obj_materials(expanded);
    return load(expanded, options);
  }
  std::unique_ptr<Scene> scene(new Scene());
  scene->m_desc = desc;
  scene->m_camera = PerspectiveCamera::from_desc(desc.sensor);
  MaterialResources resources(options.map_cache_dir);
  resources.glints = options.glints;
  scene->load_meshes(options, resources);
  scene->load_cutouts();
  scene->load_lights();
  *resources.light_extents = LightExtents::of(scene->m_lights);
  scene->build_accel();
  return scene;
}

// One mesh per shape with its material (one per scene BSDF, built when first used, plus the
// default diffuse at the end) and, for caustic casters, its triangles' slope frames.
void Scene::load_meshes(const SceneLoadOptions& options, MaterialResources& resources) {
  const SceneDesc& desc = m_desc;
  std::vector<bool> built(desc.bsdfs.size(), false);
  const int default_index = static_cast<int>(desc.bsdfs.size());
  m_materials.resize(desc.bsdfs.size() + 1);
  m_materials[default_index] = default_material();

  m_meshes.reserve(desc.shapes.size());
  for (const ShapeDesc& s : desc.shapes) {
    TriangleMesh mesh;
    try {
      mesh = build_shape_mesh(s, options);
    } catch (const Error& err) {
      throw Error(where(s.file, s.line) + err.what());
    }
    if (mesh.triangle_count() == 0) throw Error(where(s.file, s.line) + "shape has no triangles");
    if (!has_positive_area(mesh))
      throw Error(where(s.file, s.line) + "every triangle of '" + mesh.name +
                  "' has zero area (a degenerate mesh: points or lines)");
    int mat = default_index;
    if (s.bsdf >= 0) {
      if (!built[s.bsdf]) {
        m_materials[s.bsdf] = build_material(desc, s.bsdf, resources);
        built[s.bsdf] = true;
      }
      mat = s.bsdf;
    }
    m_mesh_material.push_back(mat);
    m_mesh_light.push_back(-1);
    std::vector<TriangleSlopeFrame> frames;
    if (m_materials[mat].is_caster()) {
      frames.resize(mesh.triangle_count());
      for (size_t t = 0; t < frames.size(); ++t) frames[t] = triangle_slope_frame(mesh, static_cast<uint32_t>(t));
    }
    m_caster_frames.push_back(std::move(frames));
    m_meshes.push_back(std::move(mesh));
  }
}

// The holes of every mesh whose material has a mask.
void Scene::load_cutouts() {
  m_cutouts.resize(m_meshes.size());
  for (size_t i = 0; i < m_meshes.size(); ++i)
    if (const ColorTexture* opacity = m_materials[m_mesh_material[i]].cutout()) {
      const ShapeDesc& s = m_desc.shapes[i];
      if (s.emitter)
        throw Error(where(s.file, s.line) +
                    "an area emitter on a shape with a mask is not supported (light sampling would not see the holes)");
      m_cutouts[i] = std::make_unique<const Cutout>(*opacity, m_meshes[i]);
    }
}

// Area lights (pointing into m_meshes) first, then the scene's emitters.
void Scene::load_lights() {
  for (size_t i = 0; i < m_desc.shapes.size(); ++i) {
    const ShapeDesc& s = m_desc.shapes[i];
    if (!s.emitter) continue;
    AreaLight light;
    try {
      light = make_area_light(&m_meshes[i], static_cast<uint32_t>(i), s.emitter->radiance);
    } catch (const Error& err) {
      throw Error(where(s.file, s.line) + err.what());
    }
    if (s.type == ShapeType::Sphere && !s.flip_normals) {
      light.sphere = analytic_sphere(s, &light.sphere_centre, &light.sphere_radius);
    }
    m_mesh_light[i] = static_cast<int>(m_lights.size());
    m_lights.push_back(std::move(light));
    m_has_area_lights = true;
  }
  for (const EmitterDesc& e : m_desc.emitters) {
    m_lights.push_back(build_emitter(e));
    if (light_is_infinite(m_lights.back()))
      m_infinite_lights.push_back(static_cast<uint32_t>(m_lights.size() - 1));
  }
}

// The BVH (cut-outs in its filter), the bounding sphere and the light sampler over it.
void Scene::build_accel() {
  std::vector<const Cutout*> cutouts;
  for (const auto& c : m_cutouts) cutouts.push_back(c.get());
  m_accel = std::make_unique<const Accel>(m_meshes, AccelOptions{}, cutouts);
  const Accel::Bounds b = m_accel->bounds();
  if (!b.empty()) {
    m_sphere.centre = 0.5f * (b.lower + b.upper);
    m_sphere.radius = std::max(0.5f * glm::length(b.upper - b.lower), 1e-3f);
  }
  m_light_sampler = LightSampler(m_lights, m_sphere);
}

SurfaceInteraction Scene::interaction(const RayDifferential& rd, const Hit& hit) const {
  const TriangleMesh& m = m_meshes[hit.mesh_id];
  const uint32_t i0 = m.indices[3 * hit.prim_id], i1 = m.indices[3 * hit.prim_id + 1],
                 i2 = m.indices[3 * hit.prim_id + 2];
  const float b1 = hit.u, b2 = hit.v, b0 = 1.0f - b1 - b2;
  const glm::vec3 p0 = m.positions[i0], p1 = m.positions[i1], p2 = m.positions[i2];

  SurfaceInteraction si;
  si.mesh_id = hit.mesh_id;
  si.prim_id = hit.prim_id;
  si.t = hit.t;
  si.p = b0 * p0 + b1 * p1 + b2 * p2;  // barycentric: more accurate than o + t d
  const glm::vec3 ng = glm::cross(p1 - p0, p2 - p0);
  const float ng_len = glm::length(ng);
  si.ng = ng_len > 0.0f ? ng / ng_len : glm::vec3(0.0f, 0.0f, 1.0f);
  si.ns = si.ng;
  if (m.has_normals()) {
    const glm::vec3 n = b0 * m.normals[i0] + b1 * m.normals[i1] + b2 * m.normals[i2];
    const float len = glm::length(n);
    if (len > 0.0f) si.ns = n / len;
  }
  glm::vec2 uv0(0.0f, 0.0f), uv1(1.0f, 0.0f), uv2(0.0f, 1.0f);
  if (m.has_uvs()) {
    uv0 = m.uvs[i0];
    uv1 = m.uvs[i1];
    uv2 = m.uvs[i2];
  }
  si.uv = b0 * uv0 + b1 * uv1 + b2 * uv2;
  if (m.has_colors()) si.vertex_color = b0 * m.colors[i0] + b1 * m.colors[i1] + b2 * m.colors[i2];
  triangle_dpduv(p0, p1, p2, uv0, uv1, uv2, &si.dpdu, &si.dpdv);
  // Flat faces (all three normals equal: quads, cubes, planes) have dn/du = dn/dv = 0.
  if (m.has_normals() && !(m.normals[i0] == m.normals[i1] && m.normals[i0] == m.normals[i2]))
    triangle_dnduv(m.normals[i0], m.normals[i1], m.normals[i2], uv0, uv1, uv2, {b1, b2},
                   &si.dndu, &si.dndv);
  if (const TriangleSlopeFrame* f = caster_frame(hit.mesh_id, hit.prim_id)) {
    si.has_base = true;
    si.base = f->frame;
    si.base_slope = f->slope_at({b1, b2});
  }
  const float dlen = glm::length(rd.ray.d);
  si.wo = -rd.ray.d / dlen;
  if (rd.has_differentials) si.diff = compute_surface_differentials(rd, si.p, si.ng, si.dpdu, si.dpdv);
  return si;
}

bool Scene::intersect(const RayDifferential& rd, SurfaceInteraction* si) const {
  Hit hit;
  if (!m_accel->intersect(rd.ray, &hit)) return false;
  *si = interaction(rd, hit);
  return true;
}

Scene::~Scene() = default;
bool Scene::intersect(const Ray& ray, Hit* hit) const { return m_accel->intersect(ray, hit); }
bool Scene::occluded(const Ray& ray) const { return m_accel->occluded(ray); }
size_t Scene::triangle_count() const { return m_accel->triangle_count(); }

}  // namespace glint
