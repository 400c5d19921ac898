// glint/render/material.h — a scene BSDF (Mitsuba's diffuse, conductor, roughconductor,
// dielectric, roughdielectric, plastic, roughplastic, thindielectric, blendbsdf, twosided,
// normalmap, bumpmap, mask; principled is lowered onto these on reading) resolved at a
// hit into a world-space BSDF: the closed-form Bsdf variant in a shading frame, with
// textures looked up; casters (specular triangle meshes) in the triangle's base frame
// (render/caster_geometry.h).
#pragma once

#include <glint/core/frame.h>
#include <glint/core/inline_optional.h>
#include <glint/render/bsdfs.h>
#include <glint/render/glint_bsdf.h>
#include <glint/render/glint_map.h>
#include <glint/render/interaction.h>
#include <glint/scene_io/scene_desc.h>
#include <glint/render/texture.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace glint {

// The BSDF at one hit, in world space. Directions point away from the surface; wo
// towards the viewer. eval returns f without the cosine (bsdfs.h conventions); pdf is per
// steradian; sample returns the world-space wi.
struct ShadingBsdf {
  Frame frame;                      // z = shading normal (normal-mapped, flipped for the back of a twosided; a caster's base normal)
  Bsdf bsdf = Lambert{};
  glm::vec3 reflect_scale{1.0f};    // specular_reflectance (and the like): weights on reflection
  glm::vec3 transmit_scale{1.0f};   // specular_transmittance: weight on transmission
  bool black = false;               // nothing scatters (the back of a one-sided opaque BSDF ...)
  // Normal maps: the normal before perturbation (zero = no normal map). wo and wi must lie
  // on the same side of it as of frame.n, else f = pdf = 0 (Mitsuba 3's normalmap checks
  // the light direction; glint checks both so that f stays reciprocal).
  glm::vec3 unperturbed_n{0.0f};
  // A glint material (glint_bsdf.h): when set it replaces `bsdf`. eval is then the filtered
  // BRDF at fixed h (residual uniforms 0.5), pdf the MIS density, sample the footprint
  // sampler; glint light sampling (transport/glint_nee.h) calls it directly.
  InlineOptional<GlintBsdf> glint;

  glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const;
  // Solid-angle density of sample() at wi; for a sample without a density
  // (BsdfSample::has_density false) the density MIS weights use in its place.
  float pdf(glm::vec3 wo, glm::vec3 wi) const;
  // The density MIS weights use against infinite emitters: pdf, or where computing it costs
  // a query, a query-free stand-in shared by both techniques (GlintBsdf::pdf_mis_proxy).
  float pdf_mis_infinite(glm::vec3 wo, glm::vec3 wi) const;
  // u_lobe, u2: the closed-form BSDFs' numbers; u2b: two more (glint materials use 5);
  // u_lobe2: a second lobe choice, for BSDFs with sample_uniform_count() == 6.
  std::optional<BsdfSample> sample(glm::vec3 wo, float u_lobe, glm::vec2 u2,
                                   glm::vec2 u2b = glm::vec2(0.5f), float u_lobe2 = 0.5f) const;
  // How many uniforms sample() reads: 5 (u_lobe, u2, u2b), or 6 with u_lobe2 (a glint
  // dielectric's reflect/refract choice).
  int sample_uniform_count() const { return glint && glint->is_dielectric() ? 6 : 5; }
  bool is_delta() const { return !glint && bsdf_is_delta(bsdf); }
};

// A caster's lobe without a hit (Material::caster_params): the parameters of
// SlopeTranslatedConductor / SlopeTranslatedDielectric (slope_lobe.h) but the slope.
struct CasterLobeParams {
  glm::vec2 alpha{0.0f};      // GGX roughness along the base frame's s, t; (0, 0): smooth
  bool dielectric = false;
  float eta = 1.5f;           // dielectric: η_int / η_ext, the interior below the base normal
  glm::vec3 conductor_eta{0.0f}, conductor_k{1.0f};  // conductor: complex IOR per RGB
};

// One scene BSDF, built once; at() is const, allocation-free and thread-safe.
class Material {
 public:
  Material() = default;
  // The BSDF at a hit with outgoing direction si.wo. u_glint: two uniforms for a glint
  // material's footprint lattice (GlintBsdf; ignored by the other BSDFs). pixel: the camera
  // sample of a first hit, for a glint material's pixel footprint (glint_bsdf.h).
  // A caster gets the slope-translated lobe (is_caster) in the base frame si.base at the
  // slope si.base_slope; an interaction without them (si.has_base false: not made by
  // Scene) stands in ng turned to the side of ns for the base normal and the slope of ns.
  ShadingBsdf at(const SurfaceInteraction& si, glm::vec2 u_glint = glm::vec2(0.5f),
                 const PixelSample* pixel = nullptr) const;
  // Whether at() can return a glint BSDF (a `glint` node rendered with glints on).
  bool has_glints() const;

  // A caster (render/caster_geometry.h, docs/method.md §11): conductor, roughconductor,
  // dielectric or roughdielectric at the top level, or a (rough) conductor as the front of
  // a twosided. At a hit it is SlopeTranslatedConductor / SlopeTranslatedDielectric over
  // the base frame at the interpolated slope, α from the scene BSDF (0 for the smooth and
  // the effectively smooth ones), the textures' scales as for the other BSDFs; the back of
  // a twosided is the lobe in the flipped base frame when the back is a conductor too.
  // Normal-mapped and glint BSDFs are not casters.
  bool is_caster() const;
  // A receiver of caustics: not a caster and no delta lobe anywhere in the tree, so every
  // hit gives a BSDF with a density (diffuse, normal-mapped rough microfacets, glint BSDFs
  // with glints off but smooth ones, twosided of those). Glint materials rendered as glints
  // are not receivers: their light stays with glint NEE.
  bool is_receiver() const;
  // A caster's lobe on the front of the base frame, or (back) on its back: a dielectric's
  // is the same interface, a twosided's the back child if that is a conductor. nullopt
  // for a non-caster, the back of a one-sided conductor, a twosided's non-conductor back.
  std::optional<CasterLobeParams> caster_params(bool back = false) const;

  // Mitsuba's mask: the opacity of a shape with holes, or nullptr. The holes are cut by the
  // ray intersector (render/cutout.h), for camera, indirect and shadow rays alike; at() is
  // the nested BSDF. A masked material is not a caster.
  const ColorTexture* cutout() const { return m_cutout ? &*m_cutout : nullptr; }

  // Building (scene load): see build_material.
  struct Node;  // private representation of the BSDF tree (defined in material.cpp)
  explicit Material(std::shared_ptr<const Node> root, std::optional<ColorTexture> cutout = std::nullopt);

 private:
  std::shared_ptr<const Node> m_root;
  std::optional<ColorTexture> m_cutout;
  bool m_caster = false;
  bool m_receiver = false;  // is_receiver, decided once (caustic NEE asks it per vertex and ray)
};

// Shares bitmap textures between materials that use the same file with the same options.
class TextureCache {
 public:
  std::shared_ptr<const BitmapTexture> get(const TextureRef& ref);

 private:
  std::map<std::string, std::shared_ptr<const BitmapTexture>> m_textures;
};

// What materials load once and share: bitmap textures, glint maps (with their trees), and
// whether glint BSDFs render as glints or, with glints = false (`--glints off`), as plain
// normal-mapped microfacet surfaces: the map's slope at the hit point (interpolated over
// its texel triangle, as the NDF queries interpolate) shifts the GGX lobe in slope space
// (slope_lobe.h), sampled the standard way — what Mitsuba or pbrt would do.
struct MaterialResources {
  explicit MaterialResources(std::string map_cache_dir = default_map_cache_dir())
      : glint_maps(std::move(map_cache_dir)) {}
  TextureCache textures;
  GlintMapCache glint_maps;
  bool glints = true;
  // The scene's lights as glint materials see them: filled by Scene::load once the lights
  // are built, before anything renders.
  std::shared_ptr<LightExtents> light_extents = std::make_shared<LightExtents>();
};

// Builds SceneDesc::bsdfs[index] (and its children). Throws glint::Error "file:line: ..."
// for what the renderer cannot honour (a conductor name without η/k data, the `glint` BSDF
// before the glint materials exist, a nested BSDF type that is invalid where it is used)
// and for texture load failures (naming the file).
// Conventions (details in material.cpp): twosided picks the back when dot(wo, n) < 0 in the
// shading frame it receives (as Mitsuba 3) and flips that frame to (s, −t, −n); normalmap
// decodes n_t = normalize(2c − 1) in the frame it receives, n' = frame.to_world(n_t), new
// frame from_normal_tangent(n', dpdu); rough BSDFs whose GGX distribution is
// effectively_smooth() become the smooth (delta) ones; a mask is the outermost bsdf of a
// shape, or the child of an outermost twosided (both sides the same mask), and becomes
// Material::cutout.
Material build_material(const SceneDesc& scene, int index, TextureCache& textures);
Material build_material(const SceneDesc& scene, int index, MaterialResources& resources);

// The default material of a shape without a BSDF: diffuse, reflectance 0.5 (Mitsuba).
Material default_material();

}  // namespace glint
