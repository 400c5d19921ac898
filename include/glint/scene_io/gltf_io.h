// glint/scene_io/gltf_io.h — glTF 2.0 assets (through Assimp): their meshes, placed by the
// node hierarchy, and their metallic-roughness materials mapped onto glint's BSDFs.
#pragma once

#include <glint/scene_io/mesh.h>
#include <glint/scene_io/scene_desc.h>

#include <string>
#include <vector>

namespace glint {

// A glTF material as glint uses it (linear colours; texture paths absolute, embedded
// textures written out to files first).
struct GltfMaterial {
  std::string name;
  glm::vec3 base_color{1.0f};
  std::string base_color_texture;  // "" if none
  float metallic = 1.0f, roughness = 1.0f;
  std::string normal_texture;      // "" if none
  bool double_sided = false;
  glm::vec3 emissive{0.0f};
  std::string alpha_mode = "OPAQUE";  // OPAQUE, MASK or BLEND
  float alpha = 1.0f;                 // the base colour factor's alpha
  float alpha_cutoff = 0.5f;          // MASK
};

struct GltfAsset {
  std::vector<TriangleMesh> meshes;     // world space (to_world times the node transforms)
  std::vector<int> mesh_material;       // per mesh, into materials
  std::vector<GltfMaterial> materials;
  glm::vec3 lower{0.0f}, upper{0.0f};   // bounds of all meshes
};

// Loads a .gltf or .glb file. Embedded textures are written once into texture_dir
// (named by the asset and texture index). Throws glint::Error naming the file.
GltfAsset load_gltf(const std::string& path, const glm::mat4& to_world, const std::string& texture_dir);

// Replaces every `gltf` shape of desc by one preloaded mesh shape per glTF mesh, with the
// BSDFs of its material added to desc.bsdfs: metals (metallic >= 0.5) are conductors whose
// η and k give the base colour at normal incidence (Gulbrandsen 2014), rough with
// α = roughness² (the glTF convention) — glint BSDFs over the normal texture when the shape
// asks for glints —; others are rough plastics (GGX, the same α, IOR 1.5: glTF's F0 of
// 0.04) over the base colour; a normal texture wraps the
// BSDF in `normalmap`; double-sided materials in `twosided`; emissive ones get an area
// emitter. Notes (what was approximated) go to desc.notes.
void expand_gltf_shapes(SceneDesc& desc, const std::string& texture_dir);
// Where the renderer writes glTF assets' embedded textures: <map cache>/gltf-textures.
inline std::string gltf_texture_dir(const std::string& map_cache_dir) { return map_cache_dir + "/gltf-textures"; }

// A scene around a glTF asset alone (`glint render asset.glb`): the asset with `glints`,
// a camera looking at its bounds from the front, 20° above (+z, +y), a point light beyond
// the asset near the mirror direction of the view (where a horizontal metal shows its
// highlight), a dim constant environment, a width × height film, spp samples.
SceneDesc gltf_scene(const std::string& path, bool glints, const std::string& texture_dir, int width = 640,
                     int height = 480, int64_t spp = 64);

// The conductor of reflectivity r at normal incidence and edge tint g, per channel
// (Gulbrandsen 2014, "Artist Friendly Metallic Fresnel", Eqs. 4-5): η and k.
void artist_friendly_conductor(glm::vec3 r, glm::vec3 g, glm::vec3* eta, glm::vec3* k);

}  // namespace glint
