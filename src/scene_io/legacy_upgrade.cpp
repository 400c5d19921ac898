// Mitsuba 0.4–0.6 scenes, upgraded in place before parsing (legacy_upgrade.h).
#include "scene_io/legacy_upgrade.h"

#include "scene_io/plugin_schema.h"

#include <glint/core/srgb.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

namespace glint::scene_detail {
namespace {

using Node = pugi::xml_node;

// Mitsuba 3's rule: an upper-case run after a lower-case letter becomes "_" + lower case
// ("intIOR" → "int_ior", "toWorld" → "to_world", "sampleCount" → "sample_count").
std::string snake_case(const std::string& name) {
  std::string out;
  bool in_run = false;
  for (size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    const bool starts_run = std::isupper(c) && i > 0 && std::islower(static_cast<unsigned char>(name[i - 1]));
    if (starts_run) out += '_';
    in_run = std::isupper(c) && (starts_run || in_run);
    out += in_run ? char(std::tolower(c)) : char(c);
  }
  return out;
}

bool named(Node n, std::string_view name) { return n.attribute("name") && name == n.attribute("name").value(); }
std::string type_of(Node n) { return n.attribute("type").value(); }
void set_type(Node n, const char* type) { n.attribute("type").set_value(type); }

// The parameter element `name` directly inside plugin `p` (or an empty node).
Node param(Node p, std::string_view name) {
  for (Node c : p.children())
    if (c.type() == pugi::node_element && named(c, name)) return c;
  return {};
}

// Removes the parameters `names` of `p`, with one note naming those it had.
void drop(Node p, std::initializer_list<const char*> names, const std::string& why, const LegacyUpgradeHooks& h) {
  std::string dropped;
  for (const char* n : names) {
    if (Node c = param(p, n)) {
      dropped += (dropped.empty() ? "'" : ", '") + std::string(n) + "'";
      p.remove_child(c);
    }
  }
  if (!dropped.empty())
    h.note(p, "Mitsuba 0.6 " + std::string(p.name()) + " '" + type_of(p) + "': " + dropped + " dropped (" + why + ")");
}

// <srgb value="#rrggbb" | "r, g, b" | "v"> (sRGB-encoded, 0..1) → linear <rgb>.
void srgb_to_rgb(Node n, const LegacyUpgradeHooks& h) {
  const std::string value = n.attribute("value").value();
  std::vector<double> c;
  if (!value.empty() && value[0] == '#' && value.size() == 7) {
    for (int i = 0; i < 3; ++i) {
      char* end = nullptr;
      const std::string hex = value.substr(1 + 2 * size_t(i), 2);
      const long v = std::strtol(hex.c_str(), &end, 16);
      if (*end != '\0') h.fail(n, "bad <srgb> value '" + value + "' (expected #rrggbb or 1 or 3 numbers)");
      c.push_back(double(v) / 255.0);
    }
  } else {
    std::string token;
    for (size_t i = 0; i <= value.size(); ++i) {
      if (i < value.size() && value[i] != ',' && !std::isspace(static_cast<unsigned char>(value[i]))) {
        token += value[i];
        continue;
      }
      if (token.empty()) continue;
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (*end != '\0' || !std::isfinite(v) || v < 0.0)
        h.fail(n, "bad <srgb> value '" + value + "' (expected #rrggbb or 1 or 3 non-negative numbers)");
      c.push_back(v);
      token.clear();
    }
    if (c.size() == 1) c = {c[0], c[0], c[0]};
    if (c.size() != 3) h.fail(n, "bad <srgb> value '" + value + "' (expected #rrggbb or 1 or 3 numbers)");
  }
  std::string rgb;
  for (double v : c) {
    const double lin = srgb_to_linear(v);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", lin);
    rgb += (rgb.empty() ? "" : ", ") + std::string(buf);
  }
  n.set_name("rgb");
  n.attribute("value").set_value(rgb.c_str());
}

void upgrade_sampler(Node s, const LegacyUpgradeHooks& h) {
  const std::string t = type_of(s);
  if (t == "halton" || t == "hammersley" || t == "sobol") {
    h.note(s, "Mitsuba 0.6 sampler '" + t + "' rendered with glint's low-discrepancy 'ldsampler'");
    set_type(s, "ldsampler");
  }
  drop(s, {"scramble", "dimension"}, "glint's samplers need no dimension count or scrambling choice", h);
}

void upgrade_integrator(Node s, const LegacyUpgradeHooks& h) {
  const std::string t = type_of(s);
  drop(s, {"strict_normals"}, "glint's shading normals are always strict", h);
  if (t == "volpath" || t == "volpath_simple") {
    h.note(s, "Mitsuba 0.6 integrator '" + t + "' rendered as 'path' (glint has no participating media)");
    set_type(s, "path");
  } else if (t == "direct") {
    // Direct illumination = paths of at most two segments, emitter + BSDF sampling with MIS.
    for (const char* n : {"emitter_samples", "bsdf_samples", "shading_samples"})
      if (Node c = param(s, n); c && std::string_view(c.attribute("value").value()) != "1")
        h.note(s, std::string("Mitsuba 0.6 direct integrator: '") + n +
                      "' taken as 1 (glint takes one emitter and one BSDF sample per path: raise sample_count)");
    drop(s, {"emitter_samples", "bsdf_samples", "shading_samples"}, "one of each per path", h);
    set_type(s, "path");
    if (!param(s, "max_depth")) {
      Node d = s.append_child("integer");
      d.append_attribute("name") = "max_depth";
      d.append_attribute("value") = "2";
    }
  } else if (t != "path") {
    h.fail(s, "Mitsuba 0.6 integrator '" + t + "' has no equivalent in glint (it path traces: type 'path')");
  }
}

void upgrade_rfilter(Node f, const LegacyUpgradeHooks& h) {
  const std::string t = type_of(f);
  if (t == "mitchell" || t == "catmullrom" || t == "lanczos") {
    h.note(f, "Mitsuba 0.6 rfilter '" + t + "' rendered with a Gaussian (stddev 0.5, glint has box, tent, gaussian)");
    drop(f, {"B", "C", "lobes"}, "the Gaussian has none", h);
    set_type(f, "gaussian");
  }
}

void upgrade_film(Node f, const LegacyUpgradeHooks& h) {
  const std::string t = type_of(f);
  drop(f, {"banner", "attach_log", "high_quality_edges"}, "no effect on glint's image", h);
  if (t == "ldrfilm") {
    h.note(f, "Mitsuba 0.6 film 'ldrfilm' rendered as 'hdrfilm' (glint writes an OpenEXR image and a PNG preview)");
    drop(f, {"gamma", "exposure", "tonemap_method", "key", "burn", "file_format", "pixel_format", "component_format"},
         "the preview's exposure is glint render --exposure", h);
    set_type(f, "hdrfilm");
  }
  for (const char* n : {"crop_offset_x", "crop_offset_y", "crop_width", "crop_height"})
    if (param(f, n)) h.fail(param(f, n), "film crop windows ('" + std::string(n) + "'): use glint render --crop X Y W H");
  if (Node c = param(f, "file_format"); c && std::string_view(c.attribute("value").value()) != "openexr")
    drop(f, {"file_format"}, "glint writes OpenEXR", h);
  if (Node c = param(f, "pixel_format")) {
    const std::string_view v = c.attribute("value").value();
    if (v != "rgb" && v != "rgba") drop(f, {"pixel_format"}, "glint writes RGB", h);
  }
  if (Node c = param(f, "component_format")) {
    const std::string_view v = c.attribute("value").value();
    if (v != "float16" && v != "float32") drop(f, {"component_format"}, "glint writes float32 or float16", h);
  }
  for (Node c : f.children("rfilter")) upgrade_rfilter(c, h);
}

void upgrade_sensor(Node s, const LegacyUpgradeHooks& h) {
  if (type_of(s) == "thinlens")
    h.fail(s, "Mitsuba 0.6 sensor 'thinlens': depth of field is not supported (use 'perspective')");
  drop(s, {"focus_distance", "shutter_open", "shutter_close", "shutter_open_time"}, "glint's camera is a pinhole",
       h);
  for (Node c : s.children("film")) upgrade_film(c, h);
  for (Node c : s.children("sampler")) upgrade_sampler(c, h);
}

// Mitsuba 0.6's microfacet BSDFs default to Beckmann; glint's are GGX.
void upgrade_distribution(Node b, const LegacyUpgradeHooks& h) {
  const std::string t = type_of(b);
  const PluginSpec* spec = find_plugin("bsdf", t);
  const char* choices = nullptr;
  if (spec)
    for (const ParamSpec& p : spec->params)
      if (std::string_view(p.name) == "distribution") choices = p.choices;
  if (!choices) return;
  Node d = param(b, "distribution");
  const std::string want = d ? d.attribute("value").value() : "beckmann";
  if (want == "ggx") return;  // glint's microfacet BSDFs are GGX
  if (want == "as") h.fail(d, "the anisotropic Ashikhmin-Shirley distribution ('as') is not supported (use 'ggx')");
  if (want != "beckmann" && want != "phong")
    h.fail(d ? d : b, "unknown microfacet distribution '" + want + "'");
  h.note(b, "Mitsuba 0.6 bsdf '" + t + "': the " + want + (d ? "" : " (0.6's default)") +
                " distribution rendered as GGX with the same alpha (the highlights' tails differ)");
  if (d) b.remove_child(d);
}

// Mitsuba 0.6's bumpmap scales its height by nesting the texture in a `scale` texture;
// Mitsuba 3's takes a `scale` parameter: the scale textures are folded into it.
void upgrade_bumpmap(Node b, const LegacyUpgradeHooks& h) {
  double scale = 1.0;
  for (;;) {
    Node t = b.child("texture");
    if (!t || type_of(t) != "scale") break;
    Node s = param(t, "scale"), inner = t.child("texture");
    if (!inner) inner = t.child("ref");
    if (!inner) h.fail(t, "a scale texture without a nested texture");
    if (s) {
      if (std::string_view(s.name()) != "float")
        h.fail(s, "only a float 'scale' of a bump map's scale texture is supported");
      char* end = nullptr;
      const double v = std::strtod(s.attribute("value").value(), &end);
      if (!end || *end != '\0' || !std::isfinite(v))
        h.fail(s, "bad value '" + std::string(s.attribute("value").value()) + "' for scale");
      scale *= v;
    }
    h.note(t, "the scale texture of a bumpmap became its 'scale' parameter");
    b.insert_move_before(inner, t);
    b.remove_child(t);
  }
  if (scale != 1.0) {
    if (param(b, "scale")) h.fail(param(b, "scale"), "both a scale texture and a 'scale' parameter");
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", scale);
    Node f = b.append_child("float");
    f.append_attribute("name") = "scale";
    f.append_attribute("value") = buf;
  }
}

void upgrade_bsdf(Node b, const LegacyUpgradeHooks& h) {
  const std::string t = type_of(b);
  if (t == "diffuse")
    if (Node c = param(b, "diffuse_reflectance")) c.attribute("name").set_value("reflectance");
  upgrade_distribution(b, h);
  drop(b, {"ext_eta"}, "glint's conductors sit in air", h);
}

// Mitsuba 0.6's uoffset, voffset, uscale, vscale (its Texture2D: uv' = uv · scale + offset)
// as the to_uv transform (scale, then translate).
void uv_transform(Node t, const LegacyUpgradeHooks& h) {
  double value[4] = {0.0, 0.0, 1.0, 1.0};
  const char* names[4] = {"uoffset", "voffset", "uscale", "vscale"};
  bool any = false;
  for (int i = 0; i < 4; ++i) {
    Node c = param(t, names[i]);
    if (!c) continue;
    char* end = nullptr;
    value[i] = std::strtod(c.attribute("value").value(), &end);
    if (!end || *end != '\0' || !std::isfinite(value[i]))
      h.fail(c, "bad value '" + std::string(c.attribute("value").value()) + "' for " + names[i]);
    t.remove_child(c);
    any = true;
  }
  if (!any) return;
  if (param(t, "to_uv")) h.fail(t, "both uoffset/uscale and to_uv");
  Node tr = t.append_child("transform");
  tr.append_attribute("name") = "to_uv";
  char buf[64];
  Node s = tr.append_child("scale");
  std::snprintf(buf, sizeof buf, "%.17g", value[2]);
  s.append_attribute("x") = buf;
  std::snprintf(buf, sizeof buf, "%.17g", value[3]);
  s.append_attribute("y") = buf;
  Node o = tr.append_child("translate");
  std::snprintf(buf, sizeof buf, "%.17g", value[0]);
  o.append_attribute("x") = buf;
  std::snprintf(buf, sizeof buf, "%.17g", value[1]);
  o.append_attribute("y") = buf;
}

void upgrade_texture(Node t, const LegacyUpgradeHooks& h) {
  uv_transform(t, h);
  if (type_of(t) != "bitmap") return;
  Node u = param(t, "wrap_mode_u"), v = param(t, "wrap_mode_v");
  if (u || v) {
    const std::string wu = u ? u.attribute("value").value() : "repeat", wv = v ? v.attribute("value").value() : "repeat";
    if (wu != wv) h.fail(u ? u : v, "different wrap modes along u and v are not supported");
    if (u) t.remove_child(u);
    if (v) t.remove_child(v);
    if (!param(t, "wrap_mode")) {
      Node w = t.append_child("string");
      w.append_attribute("name") = "wrap_mode";
      w.append_attribute("value") = wu.c_str();
    }
  }
  if (Node f = param(t, "filter_type")) {
    const std::string_view ft = f.attribute("value").value();
    if (ft == "ewa" || ft == "trilinear") f.attribute("value").set_value("bilinear");
  }
  // gamma 1 is Mitsuba 0.6's way to read a file's values as they are (bump and data maps).
  if (Node g = param(t, "gamma")) {
    const std::string_view gamma = g.attribute("value").value();
    if ((gamma == "1" || gamma == "1.0") && !param(t, "raw")) {
      Node r = t.append_child("boolean");
      r.append_attribute("name") = "raw";
      r.append_attribute("value") = "true";
      t.remove_child(g);
      h.note(t, "gamma 1 became raw true");
    }
  }
  drop(t, {"gamma", "max_anisotropy", "cache"}, "glint reads the file's own encoding", h);
}

void upgrade_shape(Node s, const LegacyUpgradeHooks& h) {
  if (Node f = param(s, "flip_tex_coords"); f && std::string_view(f.attribute("value").value()) == "false")
    h.fail(f, "flip_tex_coords false is not supported (glint flips OBJ texture coordinates as Mitsuba does)");
  drop(s, {"flip_tex_coords", "collapse", "max_smooth_angle"}, "no equivalent needed", h);
  // Mitsuba gives a mesh without normals smooth vertex normals unless faceNormals is set;
  // glint's own default is flat shading (scene-format.md), so a 0.6 mesh says it.
  const std::string t = type_of(s);
  // Mitsuba 0.6 reads an OBJ's .mtl materials unless told not to (loadMaterials).
  if (t == "obj" && !param(s, "load_materials")) {
    Node b = s.prepend_child("boolean");
    b.append_attribute("name") = "load_materials";
    b.append_attribute("value") = "true";
  }
  Node face = param(s, "face_normals");
  if ((t == "obj" || t == "ply" || t == "serialized") && !param(s, "smooth_normals") &&
      !(face && std::string_view(face.attribute("value").value()) == "true")) {
    Node b = s.prepend_child("boolean");
    b.append_attribute("name") = "smooth_normals";
    b.append_attribute("value") = "true";
  }
}

}  // namespace

bool is_legacy_version(const std::string& version) {
  return version.size() >= 2 && (version[0] == '0' || version[0] == '1') && version[1] == '.';
}

void upgrade_legacy_scene(Node root, const LegacyUpgradeHooks& h) {
  // First, as it removes elements: the bump maps' scale textures.
  for (pugi::xpath_node x : root.select_nodes("descendant::bsdf[@type='bumpmap']")) upgrade_bumpmap(x.node(), h);
  std::vector<Node> all;
  for (pugi::xpath_node x : root.select_nodes("descendant::*")) all.push_back(x.node());
  for (Node n : all) {
    const std::string tag = n.name();
    if (tag != "default")
      if (pugi::xml_attribute a = n.attribute("name")) a.set_value(snake_case(a.value()).c_str());
    if (tag == "lookAt") n.set_name("lookat");
    if (tag == "srgb") srgb_to_rgb(n, h);
  }
  for (Node n : all) {
    const std::string tag = n.name();
    if (tag == "sensor") upgrade_sensor(n, h);
    else if (tag == "integrator") upgrade_integrator(n, h);
    else if (tag == "bsdf") upgrade_bsdf(n, h);
    else if (tag == "texture") upgrade_texture(n, h);
    else if (tag == "shape") upgrade_shape(n, h);
    else if (tag == "emitter") drop(n, {"sampling_weight", "gamma", "cache"}, "no equivalent in glint", h);
  }
}

}  // namespace glint::scene_detail
