// src/render/material.cpp — scene BSDFs (Mitsuba 3 plugins, docs/scene-format.md) built
// into an immutable tree and resolved at a hit into a world-space ShadingBsdf.
//
// Choices (see also material.h):
//  * twosided picks the side with the shading frame it receives (Mitsuba 3's twosided tests
//    cos θ of wo in si.sh_frame): dot(wo, frame.n) < 0 is the back. The back frame is
//    (s, −t, −n): n flipped, right-handed, s still along dp/du.
//  * normalmap (Mitsuba 3's normalmap): c ∈ [0,1]³ → n_t = normalize(2c − 1) in the tangent
//    frame it receives; n' = frame.to_world(n_t); the new frame is
//    from_normal_tangent(n', dp/du). Under a twosided back face the map is decoded in the
//    unflipped frame and n' negated, so the back sees the same bumps as the front. A zero
//    (or non-finite) n_t keeps the incoming frame. Directions on different sides of the
//    perturbed and unperturbed normal are cut (ShadingBsdf::unperturbed_n).
//  * roughconductor/roughdielectric with GgxDistribution(alpha_u, alpha_v)
//    .effectively_smooth() become the smooth Conductor/Dielectric (delta lobes).
//  * plastic, roughplastic, thindielectric (Kind::Lobe) and blendbsdf (Kind::Blend) are never
//    casters. A blendbsdf is resolved into one BlendBsdf value (bsdfs.h), nested blends
//    flattened with their weights multiplied: the hit's BSDF stays a single variant without
//    indirection, at the price that blended BSDFs share the shading frame (their children
//    are closed-form BSDFs, not twosided, normalmap or glint). A roughplastic builds its
//    coating's tables (RoughPlasticTables) once; its lobes point to them.
//  * casters (Material::is_caster) are resolved in the base frame, not the shading frame:
//    the front/back test of a twosided caster is against the base normal, and a back that
//    is not a conductor gets the flipped shading frame as in any twosided.
#include "core/text.h"

#include <glint/core/error.h>
#include <glint/render/caster_geometry.h>
#include <glint/render/fresnel.h>
#include <glint/render/material.h>
#include <glint/render/microfacet.h>
#include <glint/ndf/slope.h>

#include <string>
#include <type_traits>
#include <utility>

namespace glint {

// ---- ShadingBsdf -------------------------------------------------------------------------

namespace {

// Normal-map side test (material.h): w on the same side of the unperturbed normal as of
// the shading normal (local_z = w · frame.n). Always true without a normal map.
bool same_side(glm::vec3 unperturbed_n, glm::vec3 w, float local_z) {
  if (unperturbed_n == glm::vec3(0.0f)) return true;
  return glm::dot(w, unperturbed_n) * local_z > 0.0f;
}

}  // namespace

glm::vec3 ShadingBsdf::eval(glm::vec3 wo, glm::vec3 wi) const {
  if (black) return glm::vec3(0.0f);
  if (glint) return glint->eval(wo, wi, glm::dvec3(0.5)).f;
  const glm::vec3 lo = frame.to_local(wo), li = frame.to_local(wi);
  if (!same_side(unperturbed_n, wo, lo.z) || !same_side(unperturbed_n, wi, li.z))
    return glm::vec3(0.0f);
  const glm::vec3 scale = lo.z * li.z > 0.0f ? reflect_scale : transmit_scale;
  return bsdf_eval(bsdf, lo, li) * scale;
}

float ShadingBsdf::pdf(glm::vec3 wo, glm::vec3 wi) const {
  if (black) return 0.0f;
  if (glint) return glint->pdf_mis(wo, wi);
  const glm::vec3 lo = frame.to_local(wo), li = frame.to_local(wi);
  if (!same_side(unperturbed_n, wo, lo.z) || !same_side(unperturbed_n, wi, li.z)) return 0.0f;
  return bsdf_pdf(bsdf, lo, li);
}

float ShadingBsdf::pdf_mis_infinite(glm::vec3 wo, glm::vec3 wi) const {
  if (glint && !black) return glint->pdf_mis_proxy(wo, wi);
  return pdf(wo, wi);
}

std::optional<BsdfSample> ShadingBsdf::sample(glm::vec3 wo, float u_lobe, glm::vec2 u2,
                                              glm::vec2 u2b, float u_lobe2) const {
  if (black) return std::nullopt;
  if (glint) {
    const double u[5] = {u_lobe, u2.x, u2.y, u2b.x, u2b.y};
    std::optional<BsdfSample> s = glint->sample(wo, u, u_lobe2);
    if (s) s->filter_weight = glint->sample_weight();
    return s;
  }
  const glm::vec3 lo = frame.to_local(wo);
  if (!same_side(unperturbed_n, wo, lo.z)) return std::nullopt;
  std::optional<BsdfSample> s = bsdf_sample(bsdf, lo, u_lobe, u2);
  if (!s) return std::nullopt;
  const glm::vec3 wi = frame.to_world(s->wi);
  if (!same_side(unperturbed_n, wi, s->wi.z)) return std::nullopt;
  s->f *= lo.z * s->wi.z > 0.0f ? reflect_scale : transmit_scale;
  s->wi = wi;
  return s;
}

// ---- the tree ------------------------------------------------------------------------------

struct Material::Node {
  enum class Kind { Diffuse, Scatter, Lobe, Blend, TwoSided, NormalMap, BumpMap, Glint };
  Kind kind = Kind::Diffuse;
  Bsdf bsdf = Lambert{};        // Scatter, Lobe: the closed-form BSDF
  CasterLobeParams caster;      // Scatter: the same BSDF as a caster's lobe
  ColorTexture reflectance;     // Diffuse: reflectance; Scatter, Lobe: specular_reflectance
  ColorTexture transmittance;   // Scatter, Lobe: specular_transmittance
  ColorTexture diffuse;         // Lobe (plastics): diffuse_reflectance
  ColorTexture weight;          // Blend: weight (its luminance) of the second BSDF
  std::shared_ptr<const RoughPlasticTables> plastic_tables;  // Lobe (roughplastic)
  int lobe_count = 1;           // Blend: closed-form BSDFs after flattening
  bool transmits = false;       // a dielectric (here or below): not allowed in twosided
  std::string type;             // the scene's bsdf type, for messages
  std::shared_ptr<const BitmapTexture> normalmap;
  ColorTexture height;          // BumpMap: the height texture (its luminance), times bump_scale
  float bump_scale = 1.0f;
  std::shared_ptr<const Node> front, back;  // twosided: both sides; normalmap: front = nested;
                                            // blendbsdf: front, back = its first, second BSDF
  GlintParams glint;            // Glint: map, tiling, roughness, conductor
  bool glints = true;           // Glint: false = the plain normal-mapped baseline
};

namespace {

using Node = Material::Node;

Frame flipped(const Frame& f) { return Frame{f.s, -f.t, -f.n}; }

// A glint conductor or dielectric: the filtered BSDF, or (glints off) the map's slope at the
// hit point shifting the GGX lobe (α > 0) or tilting a mirror / smooth interface (α = 0).
ShadingBsdf resolve_glint(const Node& node, const SurfaceInteraction& si, const Frame& frame,
                          glm::vec2 u_glint, const PixelSample* pixel) {
  ShadingBsdf out;
  out.frame = frame;
  const GlintParams& g = node.glint;
  // A dielectric scatters from both sides (the camera may be inside); a conductor only above.
  out.black = !g.is_dielectric() && !(glm::dot(si.wo, frame.n) > 0.0f);
  if (node.glints) {
    // Far below a texel, under lights all wider than the footprint's lobe, or with a lobe
    // wider than the footprint's slopes (GlintBsdf::choose), the slope at the
    // hit (the baseline's estimator) is as good and cheaper; the choice depends on the
    // footprint and the lights only (at a first hit, the pixel centre's), so both estimate
    // the same pixel integral. A pixel's samples on one triangle share it (PixelSample).
    const bool known = pixel && pixel->glint_choice.holds(&node, si.mesh_id, si.prim_id, pixel->centre.ray.d);
    bool plain = known && pixel->glint_choice.plain;
    if (!known) {
      const GlintBsdf::Choice c = GlintBsdf::choose(g, si, pixel);
      plain = c.how != GlintBsdf::Estimator::Filter;
      if (c.per_pixel) pixel->glint_choice = {&node, si.mesh_id, si.prim_id, pixel->centre.ray.d, plain};
    }
    if (!plain) {
      out.glint.emplace(g, si, frame, glm::dvec2(u_glint), pixel);
      return out;
    }
  }
  const NormalMap& map = g.map->map();
  const glm::dvec2 uv = glm::dvec2(si.uv) * g.tiling;
  const glm::dvec2 t(uv.x * map.width() - 0.5, uv.y * map.height() - 0.5);
  const glm::vec2 slope = glm::vec2(g.map->slope_at(t));  // wraps: the map tiles
  // α = 0 gives the lobe's mirror limit (slope_lobe.h), in the same base frame: the glint
  // integrals are the footprint average of exactly these per-point BSDFs.
  if (g.is_dielectric()) {
    out.bsdf = SlopeTranslatedDielectric{slope, static_cast<float>(g.alpha.x), static_cast<float>(g.alpha.y),
                                         g.dielectric_eta};
    return out;
  }
  out.bsdf = SlopeTranslatedConductor{slope, static_cast<float>(g.alpha.x), static_cast<float>(g.alpha.y),
                                      g.eta, g.k};
  return out;
}

// A Scatter node as a caster's lobe at slope n~ in `frame` (a base frame or its flip).
TextureLookup lookup(const SurfaceInteraction& si) { return {si.uv, si.vertex_color}; }

ShadingBsdf resolve_caster_lobe(const Node& node, const SurfaceInteraction& si, const Frame& frame,
                                glm::vec2 slope) {
  const CasterLobeParams& c = node.caster;
  ShadingBsdf out;
  out.frame = frame;
  if (c.dielectric)
    out.bsdf = SlopeTranslatedDielectric{slope, c.alpha.x, c.alpha.y, c.eta};
  else
    out.bsdf = SlopeTranslatedConductor{slope, c.alpha.x, c.alpha.y, c.conductor_eta, c.conductor_k};
  out.reflect_scale = node.reflectance.eval(lookup(si));
  out.transmit_scale = node.transmittance.eval(lookup(si));
  out.black = !c.dielectric && !(glm::dot(si.wo, frame.n) > 0.0f);
  return out;
}

// A Diffuse, Scatter or Lobe node's BSDF at uv, its textures looked up, with the scales
// ShadingBsdf (or a blend) applies to its reflection and transmission.
template <class Out>
Out leaf_at(const Node& node, const TextureLookup& uv, glm::vec3* reflect, glm::vec3* transmit) {
  *reflect = *transmit = glm::vec3(1.0f);
  if (node.kind == Node::Kind::Diffuse) return Lambert{node.reflectance.eval(uv)};
  if (const auto* p = std::get_if<Plastic>(&node.bsdf)) {
    Plastic out = *p;
    out.diffuse = node.diffuse.eval(uv);
    out.specular = node.reflectance.eval(uv);
    return out;
  }
  if (const auto* p = std::get_if<RoughPlastic>(&node.bsdf)) {
    RoughPlastic out = *p;
    out.diffuse = node.diffuse.eval(uv);
    out.specular = node.reflectance.eval(uv);
    return out;
  }
  *reflect = node.reflectance.eval(uv);
  *transmit = node.transmittance.eval(uv);
  return std::visit([](const auto& x) -> Out {
    if constexpr (std::is_constructible_v<Out, decltype(x)>) return x;
    else return Lambert{};  // not reached: Scatter and Lobe nodes hold scene-plugin BSDFs
  }, node.bsdf);
}

// Rec. 709 luminance of a blend weight, clamped to [0, 1] (Mitsuba reads a weight texture
// as a single value).
float blend_weight(const Node& node, const TextureLookup& uv) {
  const glm::vec3 c = node.weight.eval(uv);
  return std::clamp(0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z, 0.0f, 1.0f);
}

// Appends the closed-form BSDFs of `node` (a blend's flattened tree) with weight w.
void add_lobes(const Node& node, const TextureLookup& uv, float w, BlendBsdf* out) {
  if (node.kind == Node::Kind::Blend) {
    const float t = blend_weight(node, uv);
    add_lobes(*node.front, uv, w * (1.0f - t), out);
    add_lobes(*node.back, uv, w * t, out);
    return;
  }
  if (out->count >= BlendBsdf::kMaxLobes) return;  // not reached: checked when built
  BlendBsdf::Lobe& l = out->lobes[size_t(out->count++)];
  l.bsdf = leaf_at<BsdfLobe>(node, uv, &l.reflect_scale, &l.transmit_scale);
  l.weight = w;
}

// `is_back`: frame is a twosided back frame (flipped(...) of the front one).
ShadingBsdf resolve(const Node& node, const SurfaceInteraction& si, const Frame& frame,
                    glm::vec3 unperturbed_n, bool is_back, glm::vec2 u_glint,
                    const PixelSample* pixel) {
  switch (node.kind) {
    case Node::Kind::Diffuse:
    case Node::Kind::Scatter: {
      ShadingBsdf out;
      out.frame = frame;
      out.unperturbed_n = unperturbed_n;
      if (node.kind == Node::Kind::Diffuse) {
        out.bsdf = Lambert{node.reflectance.eval(lookup(si))};
      } else {
        out.bsdf = node.bsdf;
        out.reflect_scale = node.reflectance.eval(lookup(si));
        out.transmit_scale = node.transmittance.eval(lookup(si));
      }
      // Opaque BSDFs reflect only for wo above the shading normal (bsdfs.h).
      out.black = !node.transmits && !(glm::dot(si.wo, frame.n) > 0.0f);
      return out;
    }
    case Node::Kind::Lobe:
    case Node::Kind::Blend: {
      ShadingBsdf out;
      out.frame = frame;
      out.unperturbed_n = unperturbed_n;
      if (node.kind == Node::Kind::Lobe) {
        out.bsdf = leaf_at<Bsdf>(node, lookup(si), &out.reflect_scale, &out.transmit_scale);
      } else {
        BlendBsdf blend;
        add_lobes(node, lookup(si), 1.0f, &blend);
        out.bsdf = blend;
      }
      out.black = !node.transmits && !(glm::dot(si.wo, frame.n) > 0.0f);
      return out;
    }
    case Node::Kind::TwoSided:
      if (glm::dot(si.wo, frame.n) < 0.0f)
        return resolve(*node.back, si, flipped(frame), -unperturbed_n, !is_back, u_glint, pixel);
      return resolve(*node.front, si, frame, unperturbed_n, is_back, u_glint, pixel);
    case Node::Kind::NormalMap: {
      glm::vec3 nt = 2.0f * node.normalmap->eval(si.uv) - 1.0f;
      const float len2 = glm::dot(nt, nt);
      if (!(len2 > 1e-12f) || !std::isfinite(len2))
        return resolve(*node.front, si, frame, unperturbed_n, is_back, u_glint, pixel);
      nt /= std::sqrt(len2);
      const Frame tangent = is_back ? flipped(frame) : frame;  // flipped() is an involution
      glm::vec3 np = glm::normalize(tangent.to_world(nt));
      if (is_back) np = -np;
      return resolve(*node.front, si, Frame::from_normal_tangent(np, si.dpdu), frame.n, is_back, u_glint, pixel);
    }
    case Node::Kind::BumpMap: {
      // Mitsuba's bumpmap (Blinn 1978, without the normal's derivative): the height
      // h = scale · H(uv) along the shading normal moves dp/du, dp/dv to
      // dp/du + n (dh/du − n·dp/du) (the same for v); n' = normalize(dp/du' × dp/dv'), turned
      // to the geometric normal's side. Decoded in the unflipped frame, as normalmap.
      const glm::vec2 g = node.bump_scale * node.height.luminance_gradient(si.uv);
      const Frame tangent = is_back ? flipped(frame) : frame;
      const glm::vec3 n = tangent.n;
      const glm::vec3 dpdu = si.dpdu + n * (g.x - glm::dot(n, si.dpdu));
      const glm::vec3 dpdv = si.dpdv + n * (g.y - glm::dot(n, si.dpdv));
      glm::vec3 np = glm::cross(dpdu, dpdv);
      const float len2 = glm::dot(np, np);
      if (!(len2 > 0.0f) || !std::isfinite(len2))
        return resolve(*node.front, si, frame, unperturbed_n, is_back, u_glint, pixel);
      np /= std::sqrt(len2);
      if (glm::dot(np, si.ng) * glm::dot(n, si.ng) < 0.0f) np = -np;
      if (is_back) np = -np;
      return resolve(*node.front, si, Frame::from_normal_tangent(np, dpdu), frame.n, is_back, u_glint, pixel);
    }
    case Node::Kind::Glint:
      return resolve_glint(node, si, frame, u_glint, pixel);
  }
  ShadingBsdf black;
  black.frame = frame;
  black.black = true;
  return black;
}

// ---- building ------------------------------------------------------------------------------


std::string where(const BsdfDesc& d) { return file_line(d.file, d.line); }

std::shared_ptr<const BitmapTexture> load_texture(const BsdfDesc& d, const TextureRef& ref,
                                                  TextureCache& textures) {
  try {
    return textures.get(ref);
  } catch (const Error& e) {
    throw Error(where(d) + ": " + e.what());
  }
}

// A colour parameter that may be a texture (Properties stores Rgb or TextureRef).
ColorTexture color_param(const BsdfDesc& d, const std::string& name, glm::vec3 def,
                         TextureCache& textures) {
  ColorTexture c;
  c.value = def;
  const Properties::Entry* e = d.params.find(name);
  if (!e) return c;
  if (const auto* ref = std::get_if<TextureRef>(&e->value)) {
    if (ref->type == "checkerboard") {
      c.checkerboard = true;
      c.checker = CheckerboardTexture{ref->color0, ref->color1};
    } else if (ref->type == "mesh_attribute") {
      c.vertex_color = true;
      c.value = glm::vec3(float(ref->scale));
      return c;
    } else {
      c.bitmap = load_texture(d, *ref, textures);
    }
    c.has_to_uv = ref->to_uv != glm::mat4(1.0f);
    c.to_uv = ref->to_uv;
    return c;
  }
  c.value = d.params.get_rgb(name, def);  // throws "file:line: ..." on a wrong type
  return c;
}

ConductorIor conductor_param(const BsdfDesc& d) {
  const Properties& p = d.params;
  // Mitsuba 3's conductor: (eta, k) when given (defaults 0, 1), else the named material.
  if (p.has("eta") || p.has("k")) return {p.get_rgb("eta", glm::vec3(0.0f)), p.get_rgb("k", glm::vec3(1.0f))};
  const std::string name = p.get_string("material", "none");
  if (auto ior = conductor_ior(name)) return *ior;
  std::string known;
  for (const std::string& n : mitsuba_conductor_names())
    if (conductor_ior(n)) known += (known.empty() ? "" : ", ") + n;
  const Properties::Entry* e = p.find("material");
  const std::string loc = e ? e->file + ":" + std::to_string(e->line) : where(d);
  throw Error(loc + ": conductor material '" + name + "' of bsdf '" + d.type +
              "' has no eta/k data in glint yet (materials with data: " + known +
              "; or give eta and k)");
}

glm::vec2 alpha_param(const BsdfDesc& d) {
  const Properties& p = d.params;
  p.get_string("distribution", "ggx");   // ggx only (validated by the parser)
  p.get_bool("sample_visible", true);    // glint always samples visible normals
  if (p.has("alpha")) return glm::vec2(static_cast<float>(p.get_float("alpha", 0.1)));
  return {static_cast<float>(p.get_float("alpha_u", 0.1)), static_cast<float>(p.get_float("alpha_v", 0.1))};
}

float eta_param(const BsdfDesc& d, double default_int_ior = 1.5046) {
  // Mitsuba's defaults: int_ior bk7 (plastics: polypropylene), ext_ior air; named IORs
  // arrive as numbers.
  const double int_ior = d.params.get_float("int_ior", default_int_ior);
  const double ext_ior = d.params.get_float("ext_ior", 1.00028);
  return static_cast<float>(int_ior / ext_ior);
}

struct BuildContext {
  TextureCache& textures;
  GlintMapCache* glint_maps;  // nullptr: a glint BSDF is an error
  bool glints;
  std::shared_ptr<const LightExtents> lights = nullptr;  // GlintParams::lights
  // Mitsuba's mask: allowed for the node built next (the top, or an outermost twosided's
  // child); the mask found, and its opacity, which becomes Material::cutout.
  bool mask_allowed = false;
  const BsdfDesc* mask = nullptr;
  std::optional<ColorTexture> opacity;
};

GlintParams glint_param(const BsdfDesc& d, BuildContext& ctx) {
  const Properties& p = d.params;
  const bool dielectric = p.has("int_ior") || p.has("ext_ior");
  // The parser rejects both (scene_parser.cpp); a SceneDesc built in code might not.
  if (dielectric && (p.has("material") || p.has("eta") || p.has("k")))
    throw Error(where(d) + ": glint BSDF: a conductor base (material, eta, k) and a dielectric base "
                           "(int_ior, ext_ior) exclude each other");
  if (!ctx.glint_maps) throw Error(where(d) + ": glint BSDF: no normal-map cache available");
  GlintParams g;
  const std::string source = p.get_string("normalmap", "");
  try {
    g.map = ctx.glint_maps->get(source, p.get_bool("green_down", false));
  } catch (const Error& e) {
    throw Error(where(d) + ": glint BSDF: " + e.what());
  }
  g.tiling = p.get_float("tiling", 1.0);
  const glm::vec2 a = p.has("alpha") || p.has("alpha_u") ? alpha_param(d) : glm::vec2(0.0f);
  g.alpha = glm::dvec2(a);
  if ((g.alpha.x > 0.0) != (g.alpha.y > 0.0))
    throw Error(where(d) + ": glint BSDF: alpha_u and alpha_v must both be 0 (smooth) or both > 0");
  g.mode = p.get_string("mode", "rough") == "conservative" ? NdfMode::Conservative : NdfMode::Rough;
  g.lattice_sigma = p.get_float("lattice_sigma", g.lattice_sigma);
  g.highlight_cells = p.get_float("highlight_cells", g.highlight_cells);
  if (dielectric) {
    const float eta = eta_param(d);  // η_int/η_ext, Mitsuba's defaults (bk7 in air)
    if (!(eta > 0.0f) || !std::isfinite(eta))
      throw Error(where(d) + ": glint BSDF: int_ior and ext_ior must be positive");
    g.dielectric_eta = eta;
    return g;
  }
  const ConductorIor ior = conductor_param(d);
  g.eta = ior.eta;
  g.k = ior.k;
  return g;
}

std::shared_ptr<const Node> build_node(const SceneDesc& scene, int index, BuildContext& ctx,
                                       int depth) {
  TextureCache& textures = ctx.textures;
  if (index < 0 || index >= static_cast<int>(scene.bsdfs.size()))
    throw Error(scene.source + ": bsdf index " + std::to_string(index) + " out of range");
  const BsdfDesc& d = scene.bsdfs[static_cast<size_t>(index)];
  if (depth > 64) throw Error(where(d) + ": bsdfs nested too deeply");
  const bool mask_allowed = std::exchange(ctx.mask_allowed, false);
  const std::string& t = d.type;
  if (t == "mask") {
    // The cut-out goes to the intersector (Material::cutout); the material is the nested bsdf.
    if (!mask_allowed)
      throw Error(where(d) + ": a mask must be a shape's outermost bsdf or the child of its outermost twosided");
    if (d.children.size() != 1) throw Error(where(d) + ": mask takes exactly one nested bsdf");
    ColorTexture opacity = color_param(d, "opacity", glm::vec3(0.5f), textures);
    if (opacity.vertex_color)
      throw Error(where(d) + ": mask: a mesh_attribute opacity is not supported (the intersector looks up uv only)");
    if (!opacity.is_texture() && !(glm::all(glm::greaterThanEqual(opacity.value, glm::vec3(0.0f))) &&
                                   glm::all(glm::lessThanEqual(opacity.value, glm::vec3(1.0f)))))
      throw Error(where(d) + ": mask: 'opacity' must lie in [0, 1]");
    ctx.mask = &d;
    ctx.opacity = std::move(opacity);
    return build_node(scene, d.children[0], ctx, depth + 1);
  }
  auto node = std::make_shared<Node>();
  node->type = d.type;
  if (t == "diffuse") {
    node->kind = Node::Kind::Diffuse;
    node->reflectance = color_param(d, "reflectance", glm::vec3(0.5f), textures);
  } else if (t == "conductor" || t == "roughconductor") {
    node->kind = Node::Kind::Scatter;
    const ConductorIor ior = conductor_param(d);
    node->reflectance = color_param(d, "specular_reflectance", glm::vec3(1.0f), textures);
    node->bsdf = Conductor{ior.eta, ior.k};
    if (t == "roughconductor") {
      const glm::vec2 a = alpha_param(d);
      if (!GgxDistribution(a.x, a.y).effectively_smooth()) {
        node->bsdf = RoughConductor{a.x, a.y, ior.eta, ior.k};
        node->caster.alpha = a;
      }
    }
    node->caster.conductor_eta = ior.eta;
    node->caster.conductor_k = ior.k;
  } else if (t == "dielectric" || t == "roughdielectric") {
    node->kind = Node::Kind::Scatter;
    node->transmits = true;
    const float eta = eta_param(d);
    node->reflectance = color_param(d, "specular_reflectance", glm::vec3(1.0f), textures);
    node->transmittance = color_param(d, "specular_transmittance", glm::vec3(1.0f), textures);
    node->bsdf = Dielectric{eta};
    if (t == "roughdielectric") {
      const glm::vec2 a = alpha_param(d);
      if (!GgxDistribution(a.x, a.y).effectively_smooth()) {
        node->bsdf = RoughDielectric{a.x, a.y, eta};
        node->caster.alpha = a;
      }
    }
    node->caster.dielectric = true;
    node->caster.eta = eta;
  } else if (t == "plastic" || t == "roughplastic") {
    node->kind = Node::Kind::Lobe;
    const float eta = eta_param(d, 1.49);  // Mitsuba: int_ior polypropylene
    node->diffuse = color_param(d, "diffuse_reflectance", glm::vec3(0.5f), textures);
    node->reflectance = color_param(d, "specular_reflectance", glm::vec3(1.0f), textures);
    const bool nonlinear = d.params.get_bool("nonlinear", false);
    // Mitsuba's specular sampling weight takes the textures' means.
    const glm::vec3 dm = node->diffuse.mean(), sm = node->reflectance.mean();
    node->bsdf = Plastic::make(dm, sm, eta, nonlinear);
    if (t == "roughplastic") {
      d.params.get_string("distribution", "ggx");  // ggx only (validated by the parser)
      d.params.get_bool("sample_visible", true);   // glint always samples visible normals
      const float alpha = static_cast<float>(d.params.get_float("alpha", 0.1));
      if (!GgxDistribution(alpha, alpha).effectively_smooth()) {
        node->plastic_tables = std::make_shared<const RoughPlasticTables>(RoughPlasticTables::compute(alpha, eta));
        node->bsdf = RoughPlastic::make(dm, sm, nonlinear, node->plastic_tables.get());
      }
    }
  } else if (t == "thindielectric") {
    node->kind = Node::Kind::Lobe;
    node->transmits = true;
    node->bsdf = ThinDielectric{eta_param(d)};
    node->reflectance = color_param(d, "specular_reflectance", glm::vec3(1.0f), textures);
    node->transmittance = color_param(d, "specular_transmittance", glm::vec3(1.0f), textures);
  } else if (t == "blendbsdf") {
    node->kind = Node::Kind::Blend;
    if (d.children.size() != 2) throw Error(where(d) + ": blendbsdf takes exactly two nested bsdfs");
    node->weight = color_param(d, "weight", glm::vec3(0.5f), textures);
    if (!node->weight.is_texture()) {
      const glm::vec3 w = node->weight.value;
      if (!(glm::all(glm::greaterThanEqual(w, glm::vec3(0.0f))) && glm::all(glm::lessThanEqual(w, glm::vec3(1.0f)))))
        throw Error(where(d) + ": blendbsdf: 'weight' must lie in [0, 1]");
    }
    node->front = build_node(scene, d.children[0], ctx, depth + 1);
    node->back = build_node(scene, d.children[1], ctx, depth + 1);
    node->lobe_count = 0;
    for (const auto* child : {node->front.get(), node->back.get()}) {
      using K = Node::Kind;
      if (child->kind != K::Diffuse && child->kind != K::Scatter && child->kind != K::Lobe && child->kind != K::Blend)
        throw Error(where(d) + ": blendbsdf cannot blend the bsdf '" + child->type +
                    "' (glint blends diffuse, conductors, dielectrics, plastics, thindielectric and blendbsdf; "
                    "put twosided and normalmap around the blend)");
      node->lobe_count += child->kind == K::Blend ? child->lobe_count : 1;
      node->transmits = node->transmits || child->transmits;
    }
    if (node->lobe_count > BlendBsdf::kMaxLobes)
      throw Error(where(d) + ": blendbsdf blends " + std::to_string(node->lobe_count) +
                  " bsdfs after flattening nested blends; glint blends at most " +
                  std::to_string(BlendBsdf::kMaxLobes));
  } else if (t == "twosided") {
    node->kind = Node::Kind::TwoSided;
    if (d.children.empty() || d.children.size() > 2)
      throw Error(where(d) + ": twosided takes one or two nested bsdfs");
    ctx.mask_allowed = mask_allowed && depth == 0;
    node->front = build_node(scene, d.children[0], ctx, depth + 1);
    if (d.children.size() == 2) {
      const BsdfDesc* front_mask = std::exchange(ctx.mask, nullptr);
      ctx.mask_allowed = mask_allowed && depth == 0;
      node->back = build_node(scene, d.children[1], ctx, depth + 1);
      if ((front_mask == nullptr) != (ctx.mask == nullptr))
        throw Error(where(d) + ": only one side of the twosided carries a mask (a shape has one cut-out: mask both "
                               "sides with the same mask, or put the mask around the twosided)");
      if (front_mask && front_mask != ctx.mask)
        throw Error(where(d) + ": the two sides of the twosided carry different masks (a shape has one cut-out: "
                               "give both sides the same mask by <ref>, or put the mask around the twosided)");
    } else {
      node->back = node->front;
    }
    ctx.mask_allowed = false;
    for (const auto* side : {node->front.get(), node->back.get()})
      if (side->transmits)
        throw Error(where(d) + ": twosided cannot hold the transmitting bsdf '" + side->type +
                    "' (only reflecting bsdfs can be nested, as in Mitsuba)");
  } else if (t == "normalmap") {
    node->kind = Node::Kind::NormalMap;
    const Properties::Entry* e = d.params.find("normalmap");
    const auto* ref = e ? std::get_if<TextureRef>(&e->value) : nullptr;
    if (!ref || ref->type != "bitmap") throw Error(where(d) + ": normalmap needs a bitmap texture 'normalmap'");
    if (ref->to_uv != glm::mat4(1.0f)) throw Error(where(d) + ": normalmap: a to_uv transform is not supported");
    node->normalmap = load_texture(d, *ref, textures);
    if (d.children.size() != 1) throw Error(where(d) + ": normalmap takes exactly one nested bsdf");
    node->front = build_node(scene, d.children[0], ctx, depth + 1);
    node->transmits = node->front->transmits;
  } else if (t == "bumpmap") {
    node->kind = Node::Kind::BumpMap;
    const Properties::Entry* e = d.params.find("texture");
    if (!e || !std::holds_alternative<TextureRef>(e->value)) throw Error(where(d) + ": bumpmap needs a nested texture");
    node->height = color_param(d, "texture", glm::vec3(0.0f), textures);
    if (node->height.vertex_color) throw Error(where(d) + ": bumpmap: a mesh_attribute height is not supported");
    node->bump_scale = static_cast<float>(d.params.get_float("scale", 1.0));
    if (d.children.size() != 1) throw Error(where(d) + ": bumpmap takes exactly one nested bsdf");
    node->front = build_node(scene, d.children[0], ctx, depth + 1);
    node->transmits = node->front->transmits;
  } else if (t == "glint") {
    node->kind = Node::Kind::Glint;
    node->glint = glint_param(d, ctx);
    node->glint.lights = ctx.lights;
    node->transmits = node->glint.is_dielectric();  // not allowed in twosided
    node->glints = ctx.glints;
    // Footprint σ (docs/method.md §5): half the pixel filter's σ² goes to the jitter, half to the
    // footprint (σ/√2); box and tent filters have no exact split: 0.5/√2 px, a little blur.
    const SensorDesc& sensor = scene.sensor;
    node->glint.footprint_sigma =
        (sensor.rfilter == FilterType::Gaussian ? sensor.rfilter_stddev : 0.5) / std::sqrt(2.0);
  } else {
    throw Error(where(d) + ": bsdf type '" + t + "' is not supported by the renderer");
  }
  return node;
}

}  // namespace

namespace {

bool has_glint_node(const Node* node) {
  if (!node) return false;
  if (node->kind == Node::Kind::Glint) return node->glints;
  return has_glint_node(node->front.get()) || has_glint_node(node->back.get());
}

}  // namespace

bool Material::has_glints() const { return has_glint_node(m_root.get()); }

namespace {

bool has_delta_node(const Node* node) {
  if (!node) return false;
  switch (node->kind) {
    case Node::Kind::Diffuse: return false;
    case Node::Kind::Scatter: return bsdf_is_delta(node->bsdf);
    case Node::Kind::Lobe: return !std::holds_alternative<RoughPlastic>(node->bsdf);  // plastic: its coating
    case Node::Kind::Glint: return !node->glints && !(node->glint.alpha.x > 0.0);
    case Node::Kind::Blend:
    case Node::Kind::TwoSided:
    case Node::Kind::NormalMap:
    case Node::Kind::BumpMap: break;
  }
  return has_delta_node(node->front.get()) || has_delta_node(node->back.get());
}

// Scatter at the top, or as the front of a twosided (which holds no dielectrics).
bool is_caster_node(const Node* node) {
  if (!node) return false;
  if (node->kind == Node::Kind::TwoSided) return node->front->kind == Node::Kind::Scatter;
  return node->kind == Node::Kind::Scatter;
}

// The base frame and the slope at the hit (Material::at: the stand-in without si.has_base).
Frame base_frame(const SurfaceInteraction& si, glm::vec2* slope) {
  if (si.has_base) {
    *slope = si.base_slope;
    return si.base;
  }
  const Frame f = Frame::from_normal_tangent(glm::dot(si.ng, si.ns) < 0.0f ? -si.ng : si.ng, si.dpdu);
  *slope = clamped_slope(f, si.ns);
  return f;
}

}  // namespace

// Glint materials (rendered as glints) are not receivers: their light stays with glint NEE.
Material::Material(std::shared_ptr<const Node> root, std::optional<ColorTexture> cutout)
    : m_root(std::move(root)), m_cutout(std::move(cutout)), m_caster(!m_cutout && is_caster_node(m_root.get())),
      m_receiver(m_root && !m_caster && !has_delta_node(m_root.get()) && !has_glint_node(m_root.get())) {}

bool Material::is_caster() const { return m_caster; }
bool Material::is_receiver() const { return m_receiver; }

std::optional<CasterLobeParams> Material::caster_params(bool back) const {
  if (!m_caster) return std::nullopt;
  const Node& root = *m_root;
  if (root.kind != Node::Kind::TwoSided) {
    if (back && !root.caster.dielectric) return std::nullopt;
    return root.caster;
  }
  const Node& side = back ? *root.back : *root.front;
  if (side.kind != Node::Kind::Scatter) return std::nullopt;
  return side.caster;
}

ShadingBsdf Material::at(const SurfaceInteraction& si, glm::vec2 u_glint, const PixelSample* pixel) const {
  const Frame frame = Frame::from_normal_tangent(si.ns, si.dpdu);
  if (!m_root) {
    ShadingBsdf black;
    black.frame = frame;
    black.black = true;
    return black;
  }
  if (!m_caster) return resolve(*m_root, si, frame, glm::vec3(0.0f), false, u_glint, pixel);
  glm::vec2 slope;
  const Frame base = base_frame(si, &slope);
  const Node& root = *m_root;
  if (root.kind != Node::Kind::TwoSided) return resolve_caster_lobe(root, si, base, slope);
  if (!(glm::dot(si.wo, base.n) < 0.0f)) return resolve_caster_lobe(*root.front, si, base, slope);
  // The back: the surface's normals −n~ seen in flipped(base) = (s, −t, −n) have the slope
  // (−n~x, n~y).
  if (root.back->kind == Node::Kind::Scatter)
    return resolve_caster_lobe(*root.back, si, flipped(base), glm::vec2(-slope.x, slope.y));
  return resolve(*root.back, si, flipped(frame), glm::vec3(0.0f), true, u_glint, pixel);
}

std::shared_ptr<const BitmapTexture> TextureCache::get(const TextureRef& ref) {
  const std::string key = ref.filename + '\n' + (ref.raw ? "raw" : "srgb") + '\n' + ref.filter_type +
                          '\n' + ref.wrap_mode + '\n' + ref.channel;
  auto it = m_textures.find(key);
  if (it != m_textures.end()) return it->second;
  auto tex = std::make_shared<const BitmapTexture>(ref);
  m_textures.emplace(key, tex);
  return tex;
}

namespace {

Material build_root(const SceneDesc& scene, int index, BuildContext& ctx) {
  ctx.mask_allowed = true;
  std::shared_ptr<const Node> root = build_node(scene, index, ctx, 0);
  return Material(std::move(root), std::move(ctx.opacity));
}

}  // namespace

Material build_material(const SceneDesc& scene, int index, TextureCache& textures) {
  GlintMapCache maps(default_map_cache_dir());  // materials keep the maps they use alive
  BuildContext ctx{textures, &maps, true, nullptr, false, nullptr, std::nullopt};
  return build_root(scene, index, ctx);
}

Material build_material(const SceneDesc& scene, int index, MaterialResources& resources) {
  BuildContext ctx{resources.textures, &resources.glint_maps, resources.glints, resources.light_extents, false, nullptr,
                   std::nullopt};
  return build_root(scene, index, ctx);
}

Material default_material() {
  auto node = std::make_shared<Node>();
  node->kind = Node::Kind::Diffuse;
  node->type = "diffuse";
  node->reflectance.value = glm::vec3(0.5f);
  return Material(std::move(node));
}

}  // namespace glint
