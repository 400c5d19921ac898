// plugin_schema.cpp — the plugin table and its lookups.
#include "scene_io/plugin_schema.h"

#include <string_view>

namespace glint::scene_detail {

const std::vector<PluginSpec>& plugin_table() {
  using K = Kind;
  using R = Range;
  static const std::vector<PluginSpec> kPlugins = {
      {"sensor", "perspective",
       {{"fov", K::Float, R::Positive}, {"fov_axis", K::Choice, R::Any, false, "x|y|diagonal|smaller|larger"},
        {"near_clip", K::Float, R::Positive}, {"far_clip", K::Float, R::Positive},
        {"to_world", K::Transform}}},
      {"film", "hdrfilm",
       {{"width", K::Int, R::Positive}, {"height", K::Int, R::Positive},
        {"pixel_format", K::Choice, R::Any, false, "rgb|rgba"},
        {"file_format", K::Choice, R::Any, false, "openexr|exr"},
        {"component_format", K::Choice, R::Any, false, "float16|float32"}}},
      {"rfilter", "box", {}},
      {"rfilter", "gaussian", {{"stddev", K::Float, R::Positive}}},
      {"rfilter", "tent", {{"radius", K::Float, R::Positive}}},
      {"sampler", "independent",
       {{"sample_count", K::Int, R::Positive}, {"seed", K::Int, R::NonNegative}}},
      {"sampler", "stratified",
       {{"sample_count", K::Int, R::Positive}, {"seed", K::Int, R::NonNegative},
        {"jitter", K::Bool}}},
      {"sampler", "ldsampler",
       {{"sample_count", K::Int, R::Positive}, {"seed", K::Int, R::NonNegative}}},
      {"sampler", "paddedsobol",
       {{"sample_count", K::Int, R::Positive}, {"seed", K::Int, R::NonNegative}}},
      {"sampler", "multijitter",
       {{"sample_count", K::Int, R::Positive}, {"seed", K::Int, R::NonNegative},
        {"jitter", K::Bool}}},
      {"sampler", "orthogonal",
       {{"sample_count", K::Int, R::Positive}, {"seed", K::Int, R::NonNegative},
        {"jitter", K::Bool}, {"strength", K::Int, R::Positive}}},
      {"sampler", "zsobol",
       {{"sample_count", K::Int, R::Positive}, {"seed", K::Int, R::NonNegative}}},
      {"integrator", "path",
       {{"max_depth", K::Int}, {"rr_depth", K::Int, R::Positive}, {"hide_emitters", K::Bool},
        {"snee", K::Bool}, {"snee_pruning", K::Choice, R::Any, false, "stochastic|walter"},
        {"snee_threshold", K::Float, R::NonNegative}, {"snee_activation", K::Float, R::NonNegative},
        {"snee_rays", K::Int, R::Positive}, {"snee_rays_rough", K::Int, R::Positive},
        {"snee_subdivision", K::Float, R::Positive}, {"snee_max_subdivision", K::Int, R::NonNegative},
        {"snee_margin", K::Float, R::NonNegative}, {"snee_seed", K::Int, R::NonNegative},
        {"snee_indirect", K::Float, R::Positive}, {"snee_env_fraction", K::Float, R::NonNegative}}},
      {"shape", "obj",
       {{"filename", K::Path, R::Any, true}, {"to_world", K::Transform}, {"flip_normals", K::Bool}, {"caustics", K::Bool},
        {"face_normals", K::Bool}, {"smooth_normals", K::Bool}, {"load_materials", K::Bool}}},
      {"shape", "ply",
       {{"filename", K::Path, R::Any, true}, {"to_world", K::Transform}, {"flip_normals", K::Bool}, {"caustics", K::Bool},
        {"face_normals", K::Bool}, {"smooth_normals", K::Bool}}},
      {"shape", "serialized",
       {{"filename", K::Path, R::Any, true}, {"shape_index", K::Int, R::NonNegative}, {"to_world", K::Transform},
        {"flip_normals", K::Bool}, {"caustics", K::Bool}, {"face_normals", K::Bool}, {"smooth_normals", K::Bool}}},
      {"shape", "gltf",
       {{"filename", K::Path, R::Any, true}, {"to_world", K::Transform}, {"glints", K::Bool}, {"caustics", K::Bool}}},
      {"shape", "rectangle", {{"to_world", K::Transform}, {"flip_normals", K::Bool}, {"caustics", K::Bool}}},
      {"shape", "cube", {{"to_world", K::Transform}, {"flip_normals", K::Bool}, {"caustics", K::Bool}}},
      {"shape", "disk", {{"to_world", K::Transform}, {"flip_normals", K::Bool}, {"caustics", K::Bool}}},
      {"shape", "sphere",
       {{"center", K::Point}, {"radius", K::Float, R::Positive}, {"to_world", K::Transform},
        {"flip_normals", K::Bool}, {"caustics", K::Bool}}},
      {"shape", "cylinder",
       {{"p0", K::Point}, {"p1", K::Point}, {"radius", K::Float, R::Positive},
        {"to_world", K::Transform}, {"flip_normals", K::Bool}, {"caustics", K::Bool}}},
      // glint's own shapes (render/shapes.h; docs/scene-format.md).
      {"shape", "waves",
       {{"resolution", K::Int, R::AtLeast, false, nullptr, 2}, {"wavelength", K::Float, R::Positive},
        {"slope", K::Float, R::NonNegative}, {"waves", K::Int, R::Positive}, {"seed", K::Int, R::NonNegative},
        {"to_world", K::Transform}, {"flip_normals", K::Bool}, {"caustics", K::Bool}}},
      {"shape", "lathe",
       {{"profile", K::String, R::Any, true}, {"segments", K::Int, R::AtLeast, false, nullptr, 3},
        {"subdivisions", K::Int, R::Positive}, {"to_world", K::Transform}, {"flip_normals", K::Bool}, {"caustics", K::Bool}}},
      {"bsdf", "diffuse", {{"reflectance", K::ColorOrTexture}}},
      {"bsdf", "conductor",
       {{"material", K::Conductor}, {"eta", K::Color}, {"k", K::Color},
        {"specular_reflectance", K::ColorOrTexture}}},
      {"bsdf", "roughconductor",
       {{"material", K::Conductor}, {"eta", K::Color}, {"k", K::Color},
        {"specular_reflectance", K::ColorOrTexture},
        {"distribution", K::Choice, R::Any, false, "ggx|beckmann"}, {"alpha", K::Float, R::NonNegative},
        {"alpha_u", K::Float, R::NonNegative}, {"alpha_v", K::Float, R::NonNegative},
        {"sample_visible", K::Bool}}},
      {"bsdf", "dielectric",
       {{"int_ior", K::Ior, R::Positive}, {"ext_ior", K::Ior, R::Positive},
        {"specular_reflectance", K::ColorOrTexture}, {"specular_transmittance", K::ColorOrTexture}}},
      {"bsdf", "roughdielectric",
       {{"int_ior", K::Ior, R::Positive}, {"ext_ior", K::Ior, R::Positive},
        {"specular_reflectance", K::ColorOrTexture}, {"specular_transmittance", K::ColorOrTexture},
        {"distribution", K::Choice, R::Any, false, "ggx|beckmann"}, {"alpha", K::Float, R::NonNegative},
        {"alpha_u", K::Float, R::NonNegative}, {"alpha_v", K::Float, R::NonNegative},
        {"sample_visible", K::Bool}}},
      {"bsdf", "plastic",
       {{"diffuse_reflectance", K::ColorOrTexture}, {"specular_reflectance", K::ColorOrTexture},
        {"int_ior", K::Ior, R::Positive}, {"ext_ior", K::Ior, R::Positive}, {"nonlinear", K::Bool}}},
      {"bsdf", "roughplastic",
       {{"diffuse_reflectance", K::ColorOrTexture}, {"specular_reflectance", K::ColorOrTexture},
        {"int_ior", K::Ior, R::Positive}, {"ext_ior", K::Ior, R::Positive}, {"nonlinear", K::Bool},
        {"distribution", K::Choice, R::Any, false, "ggx|beckmann"}, {"alpha", K::Float, R::NonNegative},
        {"sample_visible", K::Bool}}},
      {"bsdf", "thindielectric",
       {{"int_ior", K::Ior, R::Positive}, {"ext_ior", K::Ior, R::Positive},
        {"specular_reflectance", K::ColorOrTexture}, {"specular_transmittance", K::ColorOrTexture}}},
      {"bsdf", "blendbsdf", {{"weight", K::ColorOrTexture}}},
      {"bsdf", "twosided", {}},
      {"bsdf", "mask", {{"opacity", K::ColorOrTexture}}},
      // Mitsuba 3's principled: the subset of principled.h; textures for base_color only.
      {"bsdf", "principled",
       {{"base_color", K::ColorOrTexture}, {"roughness", K::Float}, {"anisotropic", K::Float}, {"metallic", K::Float},
        {"spec_trans", K::Float}, {"eta", K::Float, R::Positive}, {"specular", K::Float}, {"spec_tint", K::Float},
        {"sheen", K::Float}, {"sheen_tint", K::Float}, {"flatness", K::Float}, {"clearcoat", K::Float},
        {"clearcoat_gloss", K::Float}, {"main_specular_sampling_rate", K::Float},
        {"clearcoat_sampling_rate", K::Float}, {"diffuse_reflectance_sampling_rate", K::Float}}},
      {"bsdf", "normalmap", {{"normalmap", K::Texture, R::Any, true}}},
      // Mitsuba 3 names bumpmap's texture freely: any nested <texture> is its "texture".
      {"bsdf", "bumpmap", {{"texture", K::Texture, R::Any, true}, {"scale", K::Float}}},
      // The glint material (material.cpp, glint_bsdf.h; docs/scene-format.md).
      {"bsdf", "glint",
       {{"normalmap", K::MapSpec, R::Any, true}, {"tiling", K::Float, R::Positive},
        {"alpha", K::Float, R::NonNegative}, {"alpha_u", K::Float, R::NonNegative},
        {"alpha_v", K::Float, R::NonNegative}, {"material", K::Conductor}, {"eta", K::Color},
        {"k", K::Color}, {"int_ior", K::Ior, R::Positive}, {"ext_ior", K::Ior, R::Positive},
        {"mode", K::Choice, R::Any, false, "rough|conservative"}, {"green_down", K::Bool},
        {"lattice_sigma", K::Float, R::NonNegative}, {"highlight_cells", K::Float, R::NonNegative}}},
      {"emitter", "point",
       {{"intensity", K::Color}, {"position", K::Point}, {"to_world", K::Transform}}},
      {"emitter", "spot",
       {{"intensity", K::Color}, {"cutoff_angle", K::Float, R::Positive},
        {"beam_width", K::Float, R::Positive}, {"to_world", K::Transform}}},
      {"emitter", "area", {{"radiance", K::Color}}},
      {"emitter", "directional",
       {{"irradiance", K::Color}, {"direction", K::Vector}, {"to_world", K::Transform}}},
      {"emitter", "envmap",
       {{"filename", K::Path, R::Any, true}, {"scale", K::Float, R::NonNegative},
        {"to_world", K::Transform}}},
      {"emitter", "constant", {{"radiance", K::Color}}},
      {"texture", "bitmap",
       {{"filename", K::Path, R::Any, true}, {"raw", K::Bool},
        {"filter_type", K::Choice, R::Any, false, "bilinear|nearest"},
        {"wrap_mode", K::Choice, R::Any, false, "repeat|mirror|clamp"}, {"to_uv", K::Transform},
        {"channel", K::Choice, R::Any, false, "r|g|b|a"}}},
      {"texture", "checkerboard",
       {{"color0", K::Color}, {"color1", K::Color}, {"to_uv", K::Transform}}},
      // Mitsuba 3's mesh_attribute: per-vertex colours only (face attributes are not stored).
      {"texture", "mesh_attribute",
       {{"name", K::Choice, R::Any, true, "vertex_color"}, {"scale", K::Float}}},
  };
  return kPlugins;
}

const PluginSpec* find_plugin(const std::string& category, const std::string& type) {
  for (const PluginSpec& p : plugin_table())
    if (category == p.category && type == p.type) return &p;
  return nullptr;
}

std::string plugin_types(const std::string& category) {
  std::string out;
  for (const PluginSpec& p : plugin_table())
    if (category == p.category) out += (out.empty() ? "" : ", ") + std::string(p.type);
  return out;
}

bool choice_ok(const char* choices, const std::string& v) {
  std::string_view c(choices);
  size_t i = 0;
  while (i <= c.size()) {
    size_t j = c.find('|', i);
    if (j == std::string_view::npos) j = c.size();
    if (c.substr(i, j - i) == v) return true;
    i = j + 1;
  }
  return false;
}

bool is_generator_spec(const std::string& s) {
  static const char* kGenerators[] = {"scratches", "brushed", "flakes", "bumps", "waves", "flat"};
  const std::string head = s.substr(0, s.find(':'));
  for (const char* g : kGenerators)
    if (head == g) return true;
  return false;
}

}  // namespace glint::scene_detail
