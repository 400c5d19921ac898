// src/scene_io/principled.cpp — see principled.h. The parameters are Mitsuba 3's
// (its principled.cpp): α = roughness², made anisotropic by aspect = √(1 − 0.9 anisotropic)
// (α_u = α / aspect, α_v = α · aspect, both at least 10⁻⁴); eta from `specular` when eta is
// not given, eta = 2 / (1 − √(0.08 specular)) − 1; weights (1 − metallic)(1 − spec_trans)
// for the dielectric base, metallic for the metal, (1 − metallic) spec_trans for the
// transmission.
#include "scene_io/principled.h"

#include "core/text.h"
#include "scene_io/bsdf_builder.h"

#include <glint/core/error.h>
#include <glint/scene_io/gltf_io.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace glint::scene_detail {
namespace {

double unit_param(const BsdfDesc& d, const char* name, double def) {
  const double v = d.params.get_float(name, def);
  if (!(v >= 0.0 && v <= 1.0))
    throw Error(file_line(d.file, d.line) + ": bad value " + std::to_string(v) + " for '" + name +
                "' of bsdf 'principled' (must be in [0, 1])");
  return v;
}

void lower(SceneDesc& desc, size_t index) {
  const BsdfDesc d = desc.bsdfs[index];
  const std::string where = file_line(d.file, d.line);
  const std::string& file = d.file;
  const Properties::Entry* base_entry = d.params.find("base_color");
  const PropertyValue base = base_entry ? base_entry->value : PropertyValue(Rgb{glm::vec3(0.5f)});
  const double roughness = unit_param(d, "roughness", 0.5), anisotropic = unit_param(d, "anisotropic", 0.0);
  const double metallic = unit_param(d, "metallic", 0.0), spec_trans = unit_param(d, "spec_trans", 0.0);
  double eta = 1.5;
  if (d.params.has("eta")) {
    eta = d.params.get_float("eta", 1.5);
  } else if (d.params.has("specular")) {
    const double s = unit_param(d, "specular", 0.5);
    eta = s > 0.0 ? 2.0 / (1.0 - std::sqrt(0.08 * s)) - 1.0 : 1.0;
  }
  const double alpha = roughness * roughness, aspect = std::sqrt(1.0 - 0.9 * anisotropic);
  const double alpha_u = std::max(1e-4, alpha / aspect), alpha_v = std::max(1e-4, alpha * aspect);

  std::vector<std::string> unrendered;
  for (const char* lobe : {"sheen", "clearcoat", "spec_tint", "flatness"})
    if (d.params.get_float(lobe, 0.0) != 0.0) unrendered.push_back(lobe);
  if (!unrendered.empty()) {
    std::string names;
    for (const std::string& n : unrendered) names += (names.empty() ? "'" : ", '") + n + "'";
    desc.notes.push_back(where + ": principled: " + names + " not rendered (glint renders its dielectric base, " +
                         "metal and transmission)");
  }

  // The parts, with their weights; the base's only when it weighs anything.
  int dielectric_base = -1, metal = -1, transmission = -1;
  if ((1.0 - metallic) * (1.0 - spec_trans) > 0.0) {
    dielectric_base = add_bsdf(desc, "roughplastic",
                               {{"diffuse_reflectance", base}, {"int_ior", eta}, {"alpha", alpha},
                                {"distribution", std::string("ggx")}},
                               {}, file);
    if (anisotropic > 0.0)
      desc.notes.push_back(where + ": principled: the dielectric base is isotropic (roughplastic, alpha " +
                           std::to_string(alpha) + "); the metal and the transmission are anisotropic");
  }
  if (metallic > 0.0) {
    if (const auto* rgb = std::get_if<Rgb>(&base)) {
      glm::vec3 e, k;
      artist_friendly_conductor(rgb->value, rgb->value, &e, &k);
      metal = add_bsdf(desc, "roughconductor",
                       {{"eta", Rgb{e}}, {"k", Rgb{k}}, {"alpha_u", alpha_u}, {"alpha_v", alpha_v},
                        {"distribution", std::string("ggx")}},
                       {}, file);
    } else {
      // A textured colour: a perfect mirror weighted by it (the reflectance at normal
      // incidence, without the metal's brightening towards grazing).
      metal = add_bsdf(desc, "roughconductor",
                       {{"material", std::string("none")}, {"specular_reflectance", base}, {"alpha_u", alpha_u},
                        {"alpha_v", alpha_v}, {"distribution", std::string("ggx")}},
                       {}, file);
      desc.notes.push_back(where + ": principled: a textured base_color on the metal weighs a mirror (no edge tint)");
    }
  }
  if ((1.0 - metallic) * spec_trans > 0.0)
    transmission = add_bsdf(desc, "roughdielectric",
                            {{"int_ior", eta}, {"alpha_u", alpha_u}, {"alpha_v", alpha_v},
                             {"distribution", std::string("ggx")}},
                            {}, file);

  // blendbsdf(weight w, first, second) = (1 − w) first + w second.
  int dielectric = dielectric_base;
  if (transmission >= 0)
    dielectric = dielectric_base < 0 ? transmission
                                     : add_bsdf(desc, "blendbsdf", {{"weight", Rgb{glm::vec3(float(spec_trans))}}},
                                                {dielectric_base, transmission}, file);
  BsdfDesc top;
  if (metal >= 0 && dielectric >= 0) {
    top.type = "blendbsdf";
    top.params.set("weight", Rgb{glm::vec3(float(metallic))}, file, d.line);
    top.children = {dielectric, metal};
  } else {
    top = desc.bsdfs[size_t(metal >= 0 ? metal : dielectric)];
  }
  top.id = d.id;
  top.file = d.file;
  top.line = d.line;
  desc.bsdfs[index] = std::move(top);
}

}  // namespace

void lower_principled(SceneDesc& desc) {
  const size_t n = desc.bsdfs.size();
  for (size_t i = 0; i < n; ++i)
    if (desc.bsdfs[i].type == "principled") lower(desc, i);
}

}  // namespace glint::scene_detail
