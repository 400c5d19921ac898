// scene_parser.cpp — the Mitsuba 3 XML subset of docs/scene-format.md -> SceneDesc.
// Every plugin's parameters are checked against one table (kPlugins) when read, so an
// unknown element, attribute, plugin type or parameter is an error naming file:line.
#include <glint/core/error.h>
#include <glint/scene_io/scene_desc.h>

#include "core/text.h"
#include "scene_io/legacy_upgrade.h"
#include "scene_io/plugin_schema.h"
#include "scene_io/principled.h"
#include "scene_io/scene_parser_internal.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <climits>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace glint {

namespace fs = std::filesystem;
using namespace scene_detail;

namespace {

glm::vec3 to_vec3(glm::dvec3 v) { return glm::vec3(v); }

// ---- the parser ------------------------------------------------------------------

// One XML file (or string) being read: its name for messages, directory, line table.
struct Source {
  std::string name;
  fs::path dir;
  std::vector<size_t> newlines;  // byte offsets of '\n'

  int line_of(ptrdiff_t offset) const {
    if (offset < 0) return 0;
    auto it = std::lower_bound(newlines.begin(), newlines.end(), static_cast<size_t>(offset));
    return static_cast<int>(it - newlines.begin()) + 1;
  }
};

class Parser {
 public:
  explicit Parser(const std::map<std::string, std::string>& defines) : m_defines(defines) {}

  void parse_file(const fs::path& path, const std::string& name, const Source* from,
                  pugi::xml_node from_node) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      const std::string msg = "cannot open scene file '" + path.string() + "'";
      if (from) fail(*from, from_node, msg);
      throw Error(msg);
    }
    std::stringstream ss;
    ss << in.rdbuf();
    parse_buffer(ss.str(), path.parent_path(), name);
  }

  void parse_buffer(const std::string& xml, const fs::path& dir, const std::string& name) {
    Source src{name, dir, {}};
    for (size_t i = 0; i < xml.size(); ++i)
      if (xml[i] == '\n') src.newlines.push_back(i);
    pugi::xml_document doc;
    pugi::xml_parse_result res = doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!res)
      throw Error(file_line(name, src.line_of(res.offset)) + ": malformed XML: " + res.description());
    pugi::xml_node root = doc.document_element();
    if (std::string(root.name()) != "scene")
      fail(src, root, "the root element must be <scene>, got <" + std::string(root.name()) + ">");
    check_attrs(src, root, {"version"});
    const std::string version = attr(src, root, "version", true);
    if (is_legacy_version(version)) {
      LegacyUpgradeHooks hooks;
      hooks.note = [&](pugi::xml_node n, const std::string& text) {
        m_scene.notes.push_back(file_line(src.name, line(src, n)) + ": " + text);
      };
      hooks.fail = [&](pugi::xml_node n, const std::string& text) { fail(src, n, text); };
      upgrade_legacy_scene(root, hooks);
    } else if (version.rfind("2.", 0) != 0 && version.rfind("3.", 0) != 0) {
      fail(src, root, "unsupported scene version '" + version + "' (expected 3.x, 2.x, or Mitsuba 0.x)");
    }
    for (pugi::xml_node c : root.children()) {
      if (!element(src, c)) continue;
      top_level(src, c);
    }
  }

  SceneDesc& scene() { return m_scene; }
  std::vector<std::string>& include_stack() { return m_stack; }

 private:
  // ---- helpers ----

  [[noreturn]] void fail(const Source& src, pugi::xml_node node, const std::string& msg) const {
    throw Error(file_line(src.name, src.line_of(node.offset_debug())) + ": " + msg);
  }

  int line(const Source& src, pugi::xml_node node) const { return src.line_of(node.offset_debug()); }

  // True for elements; comments, PIs are skipped; stray text is an error.
  bool element(const Source& src, pugi::xml_node c) const {
    if (c.type() == pugi::node_element) return true;
    if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
      std::string t = c.value();
      if (t.find_first_not_of(" \t\r\n") != std::string::npos)
        fail(src, c.parent(), "unexpected text inside <" + std::string(c.parent().name()) + ">");
    }
    return false;
  }

  void check_attrs(const Source& src, pugi::xml_node node, std::initializer_list<const char*> allowed) const {
    for (pugi::xml_attribute a : node.attributes()) {
      bool ok = false;
      for (const char* n : allowed) ok = ok || std::string(a.name()) == n;
      if (!ok)
        fail(src, node, "unknown attribute '" + std::string(a.name()) + "' on <" + node.name() + ">");
    }
  }

  // $name substitution: -D definitions win over <default>.
  std::string substitute(const Source& src, pugi::xml_node node, const std::string& v) const {
    std::string out;
    for (size_t i = 0; i < v.size();) {
      if (v[i] != '$') {
        out += v[i++];
        continue;
      }
      size_t j = i + 1;
      while (j < v.size() && (std::isalnum(static_cast<unsigned char>(v[j])) || v[j] == '_')) ++j;
      if (j == i + 1) {
        out += v[i++];
        continue;
      }
      const std::string key = v.substr(i + 1, j - i - 1);
      auto d = m_defines.find(key);
      if (d != m_defines.end()) {
        out += d->second;
      } else {
        auto f = m_defaults.find(key);
        if (f == m_defaults.end()) fail(src, node, "undefined parameter '$" + key + "'");
        out += f->second;
      }
      i = j;
    }
    return out;
  }

  std::string attr(const Source& src, pugi::xml_node node, const char* name, bool required) const {
    pugi::xml_attribute a = node.attribute(name);
    if (!a) {
      if (required) fail(src, node, "<" + std::string(node.name()) + "> needs the attribute '" + name + "'");
      return {};
    }
    return substitute(src, node, a.value());
  }

  bool has_attr(pugi::xml_node node, const char* name) const { return bool(node.attribute(name)); }

  // `of` names the owner in messages (" of shape 'sphere'"), or is empty.
  double number(const Source& src, pugi::xml_node node, const char* name, const std::string& v,
                const std::string& of = "") const {
    auto d = parse_number(v);
    if (!d) fail(src, node, "bad value '" + v + "' for '" + name + "'" + of + " (expected a finite number)");
    return *d;
  }

  glm::dvec3 triple(const Source& src, pugi::xml_node node, const char* name, const std::string& v,
                    const std::string& of = "") const {
    auto l = parse_number_list(v);
    if (!l || l->size() != 3)
      fail(src, node, "bad value '" + v + "' for '" + name + "'" + of + " (expected 3 numbers)");
    return {(*l)[0], (*l)[1], (*l)[2]};
  }

  // Fails the element with `missing` when path names no file, and with the system's reason
  // when it cannot even be looked up (a name longer than the file system allows, a
  // symbolic-link loop, ...), which std::filesystem would otherwise throw as its own error.
  void require_exists(const Source& src, pugi::xml_node node, const fs::path& path,
                      const std::string& missing) const {
    std::error_code ec;
    const bool found = fs::exists(path, ec);
    if (ec) fail(src, node, "cannot look up '" + path.string() + "': " + ec.message());
    if (!found) fail(src, node, missing);
  }

  fs::path resolve(const Source& src, const std::string& p) const {
    fs::path path(p);
    if (path.is_relative()) path = src.dir / path;
    return fs::absolute(path).lexically_normal();
  }

  // ---- top level ----

  void top_level(const Source& src, pugi::xml_node c) {
    const std::string tag = c.name();
    if (tag == "default") {
      check_attrs(src, c, {"name", "value"});
      const std::string name = attr(src, c, "name", true);
      const std::string value = attr(src, c, "value", true);
      if (!m_defines.count(name)) m_defaults[name] = value;
    } else if (tag == "include") {
      check_attrs(src, c, {"filename"});
      include(src, c, attr(src, c, "filename", true));
    } else if (tag == "sensor") {
      if (m_scene.has_sensor) fail(src, c, "only one <sensor> is supported");
      sensor(src, c);
    } else if (tag == "integrator") {
      if (m_have_integrator) fail(src, c, "only one <integrator> is supported");
      m_have_integrator = true;
      integrator(src, c);
    } else if (tag == "shape") {
      shape(src, c);
    } else if (tag == "bsdf") {
      bsdf(src, c);
    } else if (tag == "texture") {
      if (!has_attr(c, "id")) fail(src, c, "a top-level <texture> needs an 'id'");
      texture(src, c);
    } else if (tag == "emitter") {
      EmitterDesc e = emitter(src, c);
      if (e.type == EmitterType::Area) fail(src, c, "an area emitter must be inside a <shape>");
      m_scene.emitters.push_back(e);
    } else {
      fail(src, c, "unknown element <" + tag + "> in <scene>");
    }
  }

  void include(const Source& src, pugi::xml_node c, const std::string& filename) {
    const fs::path path = resolve(src, filename);
    std::error_code ec;
    const fs::path canon = fs::weakly_canonical(path, ec);
    const std::string key = ec ? path.string() : canon.string();
    if (std::find(m_stack.begin(), m_stack.end(), key) != m_stack.end())
      fail(src, c, "include cycle: '" + path.string() + "' is already being read");
    require_exists(src, c, path, "included file not found: '" + path.string() + "'");
    // Each level holds a parsed document and a stack frame: a chain deeper than any
    // hand-written scene is a generated mistake, refused before it exhausts the stack.
    constexpr size_t kMaxIncludeDepth = 64;
    if (m_stack.size() > kMaxIncludeDepth)
      fail(src, c, "includes nested deeper than " + std::to_string(kMaxIncludeDepth) + " files");
    m_stack.push_back(key);
    parse_file(path, path.string(), &src, c);
    m_stack.pop_back();
  }

  // ---- ids ----

  void register_id(const Source& src, pugi::xml_node node, const std::string& id) {
    if (id.empty()) return;
    if (!m_ids.insert(id).second) fail(src, node, "duplicate id '" + id + "'");
  }

  // ---- generic plugin reading ----

  struct Plugin {
    const PluginSpec* spec = nullptr;
    std::string category;
    std::string type;
    std::string id;
    Properties props;
    std::vector<pugi::xml_node> children;  // nested plugin elements (not bsdfs) for the caller
    std::vector<std::pair<pugi::xml_node, int>> nested;  // nested bsdfs: (node, index if a <ref>, -1 if inline)
    std::string label() const { return category + " '" + type + "'"; }
  };

  // Reads the element's attributes and parameters; nested plugin elements whose tag is in
  // `child_tags` are left in `children` (and <ref> to bsdfs in `nested`) for the caller.
  Plugin read_plugin(const Source& src, pugi::xml_node node, const std::string& category,
                     std::initializer_list<const char*> child_tags) {
    check_attrs(src, node, {"type", "id", "name"});
    Plugin p;
    p.category = category;
    p.type = attr(src, node, "type", true);
    p.id = attr(src, node, "id", false);
    p.spec = find_plugin(category, p.type);
    if (!p.spec)
      fail(src, node, "unknown " + category + " type '" + p.type + "' (supported: " + plugin_types(category) + ")");
    auto allowed_child = [&](const std::string& tag) {
      for (const char* t : child_tags)
        if (tag == t) return true;
      return false;
    };
    for (pugi::xml_node c : node.children()) {
      if (!element(src, c)) continue;
      const std::string tag = c.name();
      if (tag == "ref") {
        check_attrs(src, c, {"id", "name"});
        const std::string id = attr(src, c, "id", true);
        if (auto t = m_textures.find(id); t != m_textures.end()) {
          add_param(src, c, p, category == "bsdf" && p.type == "bumpmap" ? "texture" : attr(src, c, "name", true),
                    t->second);
        } else if (auto b = m_bsdf_ids.find(id); b != m_bsdf_ids.end()) {
          if (!allowed_child("bsdf")) fail(src, c, "a bsdf cannot be referenced inside " + p.label());
          p.nested.emplace_back(c, b->second);
        } else {
          fail(src, c, "unknown id '" + id + "' in <ref> (bsdfs and textures must be defined before use)");
        }
      } else if (tag == "texture" && category != "texture") {
        const bool bump = category == "bsdf" && p.type == "bumpmap";  // Mitsuba 3: any name, or none
        if (!bump && !has_attr(c, "name")) fail(src, c, "a nested <texture> needs a 'name'");
        const std::string name = bump ? "texture" : attr(src, c, "name", true);
        add_param(src, c, p, name, texture(src, c));
      } else if (allowed_child(tag)) {
        if (tag == "bsdf")
          p.nested.emplace_back(c, -1);
        else
          p.children.push_back(c);
      } else if (is_property_tag(tag)) {
        read_property(src, c, p);
      } else {
        fail(src, c, "unknown element <" + tag + "> in " + p.label());
      }
    }
    for (const ParamSpec& s : p.spec->params)
      if (s.required && !p.props.has(s.name))
        fail(src, node, p.label() + " needs the parameter '" + std::string(s.name) + "'");
    return p;
  }

  static bool is_property_tag(const std::string& tag) {
    return tag == "float" || tag == "integer" || tag == "boolean" || tag == "string" || tag == "rgb" ||
           tag == "spectrum" || tag == "point" || tag == "vector" || tag == "transform";
  }

  void read_property(const Source& src, pugi::xml_node c, Plugin& p) {
    const std::string tag = c.name();
    if (tag == "transform") {
      check_attrs(src, c, {"name"});
      const std::string name = attr(src, c, "name", true);
      check_known(src, c, p, name);
      add_param(src, c, p, name, transform(src, c));
      return;
    }
    if (tag == "point" || tag == "vector") {
      check_attrs(src, c, {"name", "value", "x", "y", "z"});
    } else {
      check_attrs(src, c, {"name", "value"});
    }
    const std::string name = attr(src, c, "name", true);
    const std::string of = " of " + p.label();
    check_known(src, c, p, name);
    for (pugi::xml_node g : c.children())
      if (element(src, g)) fail(src, g, "unknown element <" + std::string(g.name()) + "> in <" + tag + ">");
    PropertyValue v;
    if (tag == "float") {
      v = number(src, c, name.c_str(), attr(src, c, "value", true), of);
    } else if (tag == "integer") {
      const std::string s = attr(src, c, "value", true);
      auto i = parse_integer(s);
      if (!i) fail(src, c, "bad value '" + s + "' for '" + name + "'" + of + " (expected an integer)");
      v = *i;
    } else if (tag == "boolean") {
      const std::string s = attr(src, c, "value", true);
      if (s == "true") v = true;
      else if (s == "false") v = false;
      else fail(src, c, "bad value '" + s + "' for '" + name + "'" + of + " (expected true or false)");
    } else if (tag == "string") {
      v = attr(src, c, "value", true);
    } else if (tag == "rgb" || tag == "spectrum") {
      const std::string s = attr(src, c, "value", true);
      auto l = parse_number_list(s);
      if (tag == "spectrum" && (!l || l->size() != 1))
        fail(src, c, "bad value '" + s + "' for '" + name +
                         "': spectra are not supported, only a single grey value (use <rgb>)");
      if (!l || (l->size() != 1 && l->size() != 3))
        fail(src, c, "bad value '" + s + "' for '" + name + "'" + of + " (expected 1 or 3 numbers)");
      glm::dvec3 rgb = l->size() == 1 ? glm::dvec3((*l)[0]) : glm::dvec3((*l)[0], (*l)[1], (*l)[2]);
      if (rgb.x < 0 || rgb.y < 0 || rgb.z < 0)
        fail(src, c, "bad value '" + s + "' for '" + name + "'" + of + " (a colour cannot be negative)");
      v = Rgb{to_vec3(rgb)};
    } else {  // point, vector
      glm::dvec3 xyz(0.0);
      if (has_attr(c, "value")) {
        if (has_attr(c, "x") || has_attr(c, "y") || has_attr(c, "z"))
          fail(src, c, "<" + tag + "> takes either 'value' or 'x', 'y', 'z'");
        xyz = triple(src, c, name.c_str(), attr(src, c, "value", true), of);
      } else {
        if (has_attr(c, "x")) xyz.x = number(src, c, "x", attr(src, c, "x", true), of);
        if (has_attr(c, "y")) xyz.y = number(src, c, "y", attr(src, c, "y", true), of);
        if (has_attr(c, "z")) xyz.z = number(src, c, "z", attr(src, c, "z", true), of);
      }
      v = to_vec3(xyz);
    }
    add_param(src, c, p, name, std::move(v), tag);
  }

  // Unknown names are reported before their values are looked at.
  void check_known(const Source& src, pugi::xml_node c, const Plugin& p, const std::string& name) const {
    for (const ParamSpec& s : p.spec->params)
      if (name == s.name) return;
    fail(src, c, "unknown parameter '" + name + "' of " + p.label());
  }

  // Checks a value against the plugin's table entry, converts it, and stores it.
  void add_param(const Source& src, pugi::xml_node c, Plugin& p, const std::string& name, PropertyValue v,
                 const std::string& tag = "") {
    const ParamSpec& spec = param_spec(src, c, p, name);
    convert_to_kind(src, c, p, name, spec, v, tag);
    check_range(src, c, p, name, spec, v);
    p.props.set(name, std::move(v), src.name, line(src, c));
  }

  // The table's entry for parameter `name` of p; unknown parameters are an error.
  const ParamSpec& param_spec(const Source& src, pugi::xml_node c, const Plugin& p, const std::string& name) const {
    const ParamSpec* spec = nullptr;
    for (const ParamSpec& s : p.spec->params)
      if (name == s.name) spec = &s;
    if (!spec) fail(src, c, "unknown parameter '" + name + "' of " + p.label());
    return *spec;
  }

  // Checks v against the parameter's kind and converts it to the stored form (integers to
  // floats, names to IORs, greys to rgb, paths resolved).
  void convert_to_kind(const Source& src, pugi::xml_node c, const Plugin& p, const std::string& name,
                       const ParamSpec& spec, PropertyValue& v, const std::string& tag) const {
    auto bad_type = [&](const char* want) {
      fail(src, c, "parameter '" + name + "' of " + p.label() + " must be " + want + ", got <" +
                       (tag.empty() ? std::string(value_kind_name(v)) : tag) + ">");
    };
    auto* d = std::get_if<double>(&v);
    auto* i = std::get_if<int64_t>(&v);
    auto* s = std::get_if<std::string>(&v);
    switch (spec.kind) {
      case Kind::Float:
        if (i) v = static_cast<double>(*i);
        else if (!d) bad_type("a <float>");
        break;
      case Kind::Int:
        if (!i) bad_type("an <integer>");
        break;
      case Kind::Bool:
        if (!std::holds_alternative<bool>(v)) bad_type("a <boolean>");
        break;
      case Kind::String:
        if (!s) bad_type("a <string>");
        break;
      case Kind::Choice:
        if (!s) bad_type("a <string>");
        if (!choice_ok(spec.choices, *s))
          fail(src, c, "bad value '" + *s + "' for '" + name + "' of " + p.label() + " (expected one of " +
                           spec.choices + ")");
        break;
      case Kind::Path:
      case Kind::MapSpec: {
        if (!s) bad_type("a <string>");
        if (s->empty()) fail(src, c, "empty file name for '" + name + "' of " + p.label());
        if (spec.kind == Kind::MapSpec && is_generator_spec(*s)) break;
        const fs::path path = resolve(src, *s);
        require_exists(src, c, path,
                       p.label() + ": file not found: '" + path.string() + "'" +
                           (spec.kind == Kind::MapSpec && s->find(':') != std::string::npos
                                ? " (nor a generator spec: scratches, brushed, flakes, bumps, waves or flat)"
                                : ""));
        v = path.string();
        break;
      }
      case Kind::Conductor:
        if (!s) bad_type("a <string>");
        if (!is_known_conductor(*s))
          fail(src, c, "unknown conductor material '" + *s + "' of " + p.label() +
                           " (expected a Mitsuba name such as Au, Ag, Cu, Al, Cr, or none)");
        break;
      case Kind::Ior:
        if (i) v = static_cast<double>(*i);
        else if (s) {
          auto ior = lookup_ior(*s);
          if (!ior) fail(src, c, "unknown IOR name '" + *s + "' for '" + name + "' of " + p.label());
          v = *ior;
        } else if (!d) bad_type("a <float> or a named IOR <string>");
        break;
      case Kind::Color:
      case Kind::ColorOrTexture:
        if (d) v = Rgb{glm::vec3(static_cast<float>(*d))};
        else if (i) v = Rgb{glm::vec3(static_cast<float>(*i))};
        else if (spec.kind == Kind::ColorOrTexture && std::holds_alternative<TextureRef>(v)) break;
        else if (!std::holds_alternative<Rgb>(v))
          bad_type(spec.kind == Kind::Color ? "an <rgb>" : "an <rgb> or a <texture>");
        break;
      case Kind::Texture:
        if (!std::holds_alternative<TextureRef>(v)) bad_type("a <texture>");
        break;
      case Kind::Point:
      case Kind::Vector:
        if (!std::holds_alternative<glm::vec3>(v) || (spec.kind == Kind::Point && tag == "vector") ||
            (spec.kind == Kind::Vector && tag == "point"))
          bad_type(spec.kind == Kind::Point ? "a <point>" : "a <vector>");
        break;
      case Kind::Transform:
        if (!std::holds_alternative<glm::mat4>(v)) bad_type("a <transform>");
        break;
    }
  }

  // Positive / NonNegative / AtLeast parameters.
  void check_range(const Source& src, pugi::xml_node c, const Plugin& p, const std::string& name,
                   const ParamSpec& spec, const PropertyValue& v) const {
    if (spec.range != Range::Any) {
      double x = 0.0;
      if (auto* dd = std::get_if<double>(&v)) x = *dd;
      else if (auto* ii = std::get_if<int64_t>(&v)) x = static_cast<double>(*ii);
      const double min = spec.range == Range::AtLeast ? spec.at_least : 0.0;
      const bool ok = spec.range == Range::Positive ? x > 0.0 : x >= min;
      if (!ok) {
        std::ostringstream os;
        os << "bad value " << x << " for '" << name << "' of " << p.label();
        if (spec.range == Range::Positive) os << " (must be > 0)";
        else os << " (must be >= " << min << ")";
        fail(src, c, os.str());
      }
    }
  }

  // Reports parameters the builder did not consume (the table and builders disagree).
  void check_unused(const Plugin& p) const {
    for (const std::string& n : p.props.unqueried()) {
      const Properties::Entry* e = p.props.find(n);
      throw Error(file_line(e->file, e->line) + ": unknown parameter '" + n + "' of " + p.label());
    }
  }

  // ---- transforms ----

  glm::mat4 transform(const Source& src, pugi::xml_node node) {
    glm::dmat4 m(1.0);
    for (pugi::xml_node c : node.children()) {
      if (!element(src, c)) continue;
      const std::string tag = c.name();
      glm::dmat4 op(1.0);
      if (tag == "translate" || tag == "scale") {
        check_attrs(src, c, {"x", "y", "z", "value"});
        const double def = tag == "scale" ? 1.0 : 0.0;
        glm::dvec3 v(def);
        if (has_attr(c, "value")) {
          if (has_attr(c, "x") || has_attr(c, "y") || has_attr(c, "z"))
            fail(src, c, "<" + tag + "> takes either 'value' or 'x', 'y', 'z'");
          const std::string s = attr(src, c, "value", true);
          auto l = parse_number_list(s);
          if (!l || (l->size() != 3 && !(tag == "scale" && l->size() == 1)))
            fail(src, c, "bad value '" + s + "' for <" + tag + "> (expected " +
                             (tag == "scale" ? "1 or 3 numbers)" : "3 numbers)"));
          v = l->size() == 1 ? glm::dvec3((*l)[0]) : glm::dvec3((*l)[0], (*l)[1], (*l)[2]);
        } else {
          if (has_attr(c, "x")) v.x = number(src, c, "x", attr(src, c, "x", true));
          if (has_attr(c, "y")) v.y = number(src, c, "y", attr(src, c, "y", true));
          if (has_attr(c, "z")) v.z = number(src, c, "z", attr(src, c, "z", true));
        }
        if (tag == "scale" && (v.x == 0.0 || v.y == 0.0 || v.z == 0.0))
          fail(src, c, "bad <scale>: a zero factor makes the transform singular");
        op = tag == "scale" ? scale_matrix(v) : translate_matrix(v);
      } else if (tag == "rotate") {
        check_attrs(src, c, {"x", "y", "z", "value", "angle"});
        glm::dvec3 axis(0.0);
        if (has_attr(c, "value")) {
          if (has_attr(c, "x") || has_attr(c, "y") || has_attr(c, "z"))
            fail(src, c, "<rotate> takes either 'value' or 'x', 'y', 'z'");
          axis = triple(src, c, "value", attr(src, c, "value", true));
        } else {
          if (has_attr(c, "x")) axis.x = number(src, c, "x", attr(src, c, "x", true));
          if (has_attr(c, "y")) axis.y = number(src, c, "y", attr(src, c, "y", true));
          if (has_attr(c, "z")) axis.z = number(src, c, "z", attr(src, c, "z", true));
        }
        if (glm::length(axis) == 0.0) fail(src, c, "bad <rotate>: the axis is zero");
        const double angle = number(src, c, "angle", attr(src, c, "angle", true));
        op = rotate_matrix(axis, angle);
      } else if (tag == "matrix") {
        check_attrs(src, c, {"value"});
        const std::string s = attr(src, c, "value", true);
        auto l = parse_number_list(s);
        if (!l || (l->size() != 16 && l->size() != 9))
          fail(src, c, "bad value for <matrix> (expected 16 or 9 numbers, row by row)");
        op = matrix_from_row_major(*l);
        if (std::abs(glm::determinant(op)) < 1e-12) fail(src, c, "bad <matrix>: it is singular");
      } else if (tag == "lookat") {
        check_attrs(src, c, {"origin", "target", "up"});
        const glm::dvec3 o = triple(src, c, "origin", attr(src, c, "origin", true));
        const glm::dvec3 t = triple(src, c, "target", attr(src, c, "target", true));
        const glm::dvec3 up = has_attr(c, "up") ? triple(src, c, "up", attr(src, c, "up", true))
                                                : glm::dvec3(0.0, 1.0, 0.0);
        auto la = lookat_matrix(o, t, up);
        if (!la) fail(src, c, "bad <lookat>: target equals origin or up is parallel to the view direction");
        op = *la;
      } else {
        fail(src, c, "unknown element <" + tag + "> in <transform>");
      }
      for (pugi::xml_node g : c.children())
        if (element(src, g)) fail(src, g, "unknown element <" + std::string(g.name()) + "> in <" + tag + ">");
      m = op * m;  // Mitsuba: each operation left-multiplies
    }
    return glm::mat4(m);
  }

  // ---- plugins ----

  void sensor(const Source& src, pugi::xml_node node) {
    Plugin p = read_plugin(src, node, "sensor", {"film", "sampler"});
    SensorDesc& s = m_scene.sensor;
    s.fov = p.props.get_float("fov", s.fov);
    if (s.fov >= 180.0) fail(src, node, "bad value " + std::to_string(s.fov) + " for 'fov' (must be < 180)");
    const std::string axis = p.props.get_string("fov_axis", "x");
    s.fov_axis = axis == "x" ? FovAxis::X : axis == "y" ? FovAxis::Y : axis == "diagonal" ? FovAxis::Diagonal
                 : axis == "smaller" ? FovAxis::Smaller : FovAxis::Larger;
    s.near_clip = p.props.get_float("near_clip", s.near_clip);
    s.far_clip = p.props.get_float("far_clip", s.far_clip);
    if (s.far_clip <= s.near_clip) fail(src, node, "far_clip must be greater than near_clip");
    s.to_world = p.props.get_transform("to_world", glm::mat4(1.0f));
    check_unused(p);
    bool film = false, sampler = false;
    for (pugi::xml_node c : p.children) {
      const std::string tag = c.name();
      if (tag == "film") {
        if (film) fail(src, c, "only one <film> per sensor");
        film = true;
        read_film(src, c);
      } else {
        if (sampler) fail(src, c, "only one <sampler> per sensor");
        sampler = true;
        Plugin q = read_plugin(src, c, "sampler", {});
        s.sampler = q.type == "stratified"                              ? SamplerType::Stratified
                    : q.type == "multijitter"                           ? SamplerType::Multijitter
                    : q.type == "orthogonal"                            ? SamplerType::Orthogonal
                    : q.type == "zsobol"                                ? SamplerType::ZSobol
                    : q.type == "ldsampler" || q.type == "paddedsobol" ? SamplerType::LowDiscrepancy
                                                                       : SamplerType::Independent;
        s.requested_sample_count = q.props.get_int("sample_count", 4);
        const int64_t max_count = sampler_max_sample_count(s.sampler);
        if (max_count > 0 && s.requested_sample_count > max_count)
          fail(src, c, "sample_count " + std::to_string(s.requested_sample_count) + " of the " + q.type +
                           " sampler is above its limit " + std::to_string(max_count));
        s.sample_count = sampler_sample_count(s.sampler, s.requested_sample_count);
        s.seed = q.props.get_int("seed", 0);
        // Only the orthogonal array of strength 2 (Jarosz et al. 2019's Bush construction).
        if (q.type == "orthogonal" && q.props.get_int("strength", 2) != 2)
          fail(src, c, "the orthogonal sampler supports strength 2 only");
        s.jitter = q.props.get_bool("jitter", true);
        check_unused(q);
      }
    }
    m_scene.has_sensor = true;
  }

  void read_film(const Source& src, pugi::xml_node node) {
    Plugin p = read_plugin(src, node, "film", {"rfilter"});
    SensorDesc& s = m_scene.sensor;
    const int64_t w = p.props.get_int("width", 768), h = p.props.get_int("height", 576);
    if (w > (1 << 16) || h > (1 << 16)) fail(src, node, "film width/height above 65536");
    s.width = static_cast<int>(w);
    s.height = static_cast<int>(h);
    p.props.get_string("pixel_format", "rgb");
    p.props.get_string("file_format", "openexr");
    p.props.get_string("component_format", "float32");
    check_unused(p);
    bool have = false;
    for (pugi::xml_node c : p.children) {
      if (have) fail(src, c, "only one <rfilter> per film");
      have = true;
      Plugin f = read_plugin(src, c, "rfilter", {});
      if (f.type == "box") {
        s.rfilter = FilterType::Box;
        s.rfilter_radius = 0.5;
      } else if (f.type == "tent") {
        s.rfilter = FilterType::Tent;
        s.rfilter_radius = f.props.get_float("radius", 1.0);
      } else {
        s.rfilter = FilterType::Gaussian;
        s.rfilter_stddev = f.props.get_float("stddev", 0.5);
        s.rfilter_radius = 4.0 * s.rfilter_stddev;
      }
      check_unused(f);
    }
  }

  void integrator(const Source& src, pugi::xml_node node) {
    Plugin p = read_plugin(src, node, "integrator", {});
    IntegratorDesc& d = m_scene.integrator;
    d.type = p.type;
    d.max_depth = p.props.get_int("max_depth", -1);
    if (d.max_depth < -1) fail(src, node, "bad value " + std::to_string(d.max_depth) + " for 'max_depth' (>= -1)");
    d.rr_depth = p.props.get_int("rr_depth", 5);
    d.hide_emitters = p.props.get_bool("hide_emitters", false);
    SneeSettings& snee = d.snee;
    // A caustic path (camera, receiver, caster, light) has three segments at least.
    snee.enabled = p.props.get_bool("snee", snee.enabled) && (d.max_depth < 0 || d.max_depth >= 3);
    snee.pruning = p.props.get_string("snee_pruning", "stochastic") == "walter" ? SneePruning::Walter
                                                                              : SneePruning::Stochastic;
    snee.prune_threshold = static_cast<float>(p.props.get_float("snee_threshold", snee.prune_threshold));
    snee.activation = static_cast<float>(p.props.get_float("snee_activation", snee.activation));
    snee.rays_smooth = static_cast<int>(p.props.get_int("snee_rays", snee.rays_smooth));
    snee.rays_rough = static_cast<int>(p.props.get_int("snee_rays_rough", snee.rays_rough));
    snee.subdivision = static_cast<float>(p.props.get_float("snee_subdivision", snee.subdivision));
    snee.max_subdivision = static_cast<int>(p.props.get_int("snee_max_subdivision", snee.max_subdivision));
    if (snee.max_subdivision > 20)
      fail(src, node, "bad value " + std::to_string(snee.max_subdivision) + " for 'snee_max_subdivision' (0 to 20)");
    if (snee.rays_smooth > 1000000 || snee.rays_rough > 1000000)
      fail(src, node, "bad value for 'snee_rays'/'snee_rays_rough' (at most 1000000 per triangle)");
    snee.box_margin = static_cast<float>(p.props.get_float("snee_margin", snee.box_margin));
    snee.seed = static_cast<uint64_t>(p.props.get_int("snee_seed", 0));
    snee.indirect_probability = static_cast<float>(p.props.get_float("snee_indirect", snee.indirect_probability));
    if (snee.indirect_probability > 1.0f)
      fail(src, node, "bad value " + std::to_string(snee.indirect_probability) + " for 'snee_indirect' (a probability, 0 < p <= 1)");
    snee.env_fraction = static_cast<float>(p.props.get_float("snee_env_fraction", snee.env_fraction));
    if (snee.env_fraction > 1.0f)
      fail(src, node, "bad value " + std::to_string(snee.env_fraction) + " for 'snee_env_fraction' (0 to 1)");
    check_unused(p);
  }

  TextureRef texture(const Source& src, pugi::xml_node node) {
    Plugin p = read_plugin(src, node, "texture", {});
    TextureRef t;
    t.type = p.type;
    t.filename = p.props.get_string("filename", "");
    t.color0 = p.props.get_rgb("color0", t.color0);
    t.color1 = p.props.get_rgb("color1", t.color1);
    t.to_uv = p.props.get_transform("to_uv", t.to_uv);
    t.raw = p.props.get_bool("raw", false);
    t.filter_type = p.props.get_string("filter_type", "bilinear");
    t.wrap_mode = p.props.get_string("wrap_mode", "repeat");
    t.channel = p.props.get_string("channel", "");
    if (t.type == "mesh_attribute") {
      p.props.get_string("name", "vertex_color");  // the one the schema allows
      t.scale = p.props.get_float("scale", 1.0);
    }
    check_unused(p);
    if (!p.id.empty()) {
      register_id(src, node, p.id);
      m_textures[p.id] = t;
    }
    return t;
  }

  int bsdf(const Source& src, pugi::xml_node node) {
    Plugin p = read_plugin(src, node, "bsdf", {"bsdf"});
    BsdfDesc b;
    b.type = p.type;
    b.id = p.id;
    b.file = src.name;
    b.line = line(src, node);
    for (auto& [c, index] : p.nested) b.children.push_back(index >= 0 ? index : bsdf(src, c));
    const size_t want_min = p.type == "blendbsdf" ? 2 : p.type == "twosided" || p.type == "normalmap" || p.type == "mask" ||
                                                                 p.type == "bumpmap"
                                 ? 1
                                 : 0;
    const size_t want_max = p.type == "twosided" ? 2 : want_min;
    if (b.children.size() < want_min || b.children.size() > want_max)
      fail(src, node, p.label() + " takes " +
                          (want_max == 0 ? std::string("no nested bsdf")
                           : want_min == want_max ? "exactly " + std::string(want_min == 1 ? "one nested bsdf" : "two nested bsdfs")
                                                  : std::string("one or two nested bsdfs")) +
                          ", got " + std::to_string(b.children.size()));
    for (size_t k = 0; k < b.children.size(); ++k)
      p.props.set(k == 0 ? "bsdf" : "bsdf_" + std::to_string(k), BsdfRef{b.children[k]}, src.name,
                  line(src, p.nested[k].first));
    if ((p.type == "roughconductor" || p.type == "roughdielectric" || p.type == "glint") &&
        p.props.has("alpha") && (p.props.has("alpha_u") || p.props.has("alpha_v")))
      fail(src, node, p.label() + ": give either 'alpha' or 'alpha_u'/'alpha_v'");
    // Mitsuba's other distribution: accepted by name so that the message can say why not.
    if (const Properties::Entry* e = p.props.find("distribution");
        e && std::get<std::string>(e->value) == "beckmann")
      throw Error(file_line(e->file, e->line) + ": distribution 'beckmann' of " + p.label() +
                  " is not supported: glint implements GGX only (give 'ggx', the same alpha)");
    if (p.type == "blendbsdf" || p.type == "mask")
      if (const Properties::Entry* e = p.props.find(p.type == "mask" ? "opacity" : "weight");
          e && std::holds_alternative<Rgb>(e->value)) {
        const glm::vec3 w = std::get<Rgb>(e->value).value;
        if (!(glm::all(glm::greaterThanEqual(w, glm::vec3(0.0f))) && glm::all(glm::lessThanEqual(w, glm::vec3(1.0f)))))
        {
          std::ostringstream os;
          os << file_line(e->file, e->line) << ": bad value " << (w.x == w.y && w.y == w.z ? "" : "rgb ")
             << w.x;
          if (!(w.x == w.y && w.y == w.z)) os << ", " << w.y << ", " << w.z;
          os << " for '" << (p.type == "mask" ? "opacity" : "weight") << "' of " << p.label() << " (must be in [0, 1])";
          throw Error(os.str());
        }
      }
    if (p.props.has("alpha_u") != p.props.has("alpha_v"))
      fail(src, node, p.label() + ": 'alpha_u' and 'alpha_v' go together");
    if (p.props.has("material") && (p.props.has("eta") || p.props.has("k")))
      fail(src, node, p.label() + ": give either 'material' or 'eta'/'k'");
    if (p.type == "glint" && (p.props.has("int_ior") || p.props.has("ext_ior")) &&
        (p.props.has("material") || p.props.has("eta") || p.props.has("k")))
      fail(src, node, p.label() + ": a conductor base (material, eta, k) and a dielectric base "
                                  "(int_ior, ext_ior) exclude each other");
    b.params = p.props;  // consumers query it; the table has already vetted every name
    const int index = static_cast<int>(m_scene.bsdfs.size());
    if (!b.id.empty()) {
      register_id(src, node, b.id);
      m_bsdf_ids[b.id] = index;
    }
    m_scene.bsdfs.push_back(std::move(b));
    return index;
  }

  EmitterDesc emitter(const Source& src, pugi::xml_node node) {
    Plugin p = read_plugin(src, node, "emitter", {});
    register_id(src, node, p.id);
    EmitterDesc e;
    e.file = src.name;
    e.line = line(src, node);
    const glm::vec3 one(1.0f);
    const std::string& t = p.type;
    e.to_world = p.props.get_transform("to_world", glm::mat4(1.0f));
    if (t == "point") {
      e.type = EmitterType::Point;
      e.intensity = p.props.get_rgb("intensity", one);
      if (p.props.has("position") && p.props.has("to_world"))
        fail(src, node, "emitter 'point': give either 'position' or 'to_world'");
      if (p.props.has("position")) {
        e.position = p.props.get_vec3("position", glm::vec3(0.0f));
        e.to_world = glm::mat4(translate_matrix(glm::dvec3(e.position)));
      } else {
        e.position = glm::vec3(e.to_world[3]);
      }
    } else if (t == "spot") {
      e.type = EmitterType::Spot;
      e.intensity = p.props.get_rgb("intensity", one);
      e.cutoff_angle = p.props.get_float("cutoff_angle", 20.0);
      e.beam_width = p.props.get_float("beam_width", e.cutoff_angle * 0.75);
      if (e.cutoff_angle > 90.0) fail(src, node, "emitter 'spot': cutoff_angle above 90 degrees");
      if (e.beam_width > e.cutoff_angle) fail(src, node, "emitter 'spot': beam_width above cutoff_angle");
      e.position = glm::vec3(e.to_world[3]);
    } else if (t == "area") {
      e.type = EmitterType::Area;
      e.radiance = p.props.get_rgb("radiance", one);
    } else if (t == "directional") {
      e.type = EmitterType::Directional;
      e.irradiance = p.props.get_rgb("irradiance", one);
      if (p.props.has("direction") && p.props.has("to_world"))
        fail(src, node, "emitter 'directional': give either 'direction' or 'to_world'");
      glm::dvec3 d = p.props.has("direction") ? glm::dvec3(p.props.get_vec3("direction", glm::vec3(0.0f)))
                                              : glm::dvec3(glm::dmat4(e.to_world) * glm::dvec4(0, 0, 1, 0));
      if (glm::length(d) == 0.0) fail(src, node, "emitter 'directional': zero direction");
      e.direction = to_vec3(glm::normalize(d));
    } else if (t == "envmap") {
      e.type = EmitterType::Envmap;
      e.filename = p.props.get_string("filename", "");
      e.scale = p.props.get_float("scale", 1.0);
    } else {
      e.type = EmitterType::Constant;
      e.radiance = p.props.get_rgb("radiance", one);
    }
    check_unused(p);
    return e;
  }

  void shape(const Source& src, pugi::xml_node node) {
    Plugin p = read_plugin(src, node, "shape", {"bsdf", "emitter"});
    register_id(src, node, p.id);
    ShapeDesc s;
    s.id = p.id;
    s.file = src.name;
    s.line = line(src, node);
    const std::string& t = p.type;
    s.type = t == "obj" ? ShapeType::Obj : t == "ply" ? ShapeType::Ply : t == "serialized" ? ShapeType::Serialized
             : t == "gltf" ? ShapeType::Gltf
             : t == "rectangle" ? ShapeType::Rectangle
             : t == "cube" ? ShapeType::Cube : t == "sphere" ? ShapeType::Sphere : t == "disk" ? ShapeType::Disk
             : t == "cylinder" ? ShapeType::Cylinder : t == "waves" ? ShapeType::Waves : ShapeType::Lathe;
    s.filename = p.props.get_string("filename", "");
    s.shape_index = static_cast<int>(std::min<int64_t>(p.props.get_int("shape_index", 0), INT32_MAX));
    s.glints = p.props.get_bool("glints", false);
    s.to_world = p.props.get_transform("to_world", glm::mat4(1.0f));
    s.flip_normals = p.props.get_bool("flip_normals", false);
    s.face_normals = p.props.get_bool("face_normals", false);
    s.caustics = p.props.get_bool("caustics", true);
    s.smooth_normals = p.props.get_bool("smooth_normals", false);
    s.load_materials = p.props.get_bool("load_materials", false);
    if (s.face_normals && s.smooth_normals)
      fail(src, node, p.label() + ": give either 'face_normals' or 'smooth_normals'");
    s.centre = p.props.get_vec3("center", glm::vec3(0.0f));
    s.radius = p.props.get_float("radius", 1.0);
    s.p0 = p.props.get_vec3("p0", s.p0);
    s.p1 = p.props.get_vec3("p1", s.p1);
    if (s.type == ShapeType::Cylinder && s.p0 == s.p1)
      fail(src, node, p.label() + ": 'p0' and 'p1' coincide");
    WavesDesc& w = s.waves;
    w.resolution = static_cast<int>(std::min<int64_t>(p.props.get_int("resolution", w.resolution), INT32_MAX));
    w.wavelength = p.props.get_float("wavelength", w.wavelength);
    w.slope = p.props.get_float("slope", w.slope);
    w.count = static_cast<int>(std::min<int64_t>(p.props.get_int("waves", w.count), INT32_MAX));
    w.seed = p.props.get_int("seed", w.seed);
    LatheDesc& l = s.lathe;
    if (const Properties::Entry* e = p.props.find("profile"))
      l.profile = profile(p, *e, std::get<std::string>(e->value));
    l.segments = static_cast<int>(std::min<int64_t>(p.props.get_int("segments", l.segments), INT32_MAX));
    l.subdivisions = static_cast<int>(std::min<int64_t>(p.props.get_int("subdivisions", l.subdivisions), INT32_MAX));
    check_unused(p);
    if (p.nested.size() > 1) fail(src, p.nested[1].first, "a shape takes one bsdf");
    if (!p.nested.empty()) s.bsdf = p.nested[0].second >= 0 ? p.nested[0].second : bsdf(src, p.nested[0].first);
    for (pugi::xml_node c : p.children) {
      if (s.emitter) fail(src, c, "a shape takes one emitter");
      EmitterDesc e = emitter(src, c);
      if (e.type != EmitterType::Area) fail(src, c, "a shape can only carry an 'area' emitter");
      s.emitter = e;
    }
    m_scene.shapes.push_back(std::move(s));
  }

  // A lathe profile: "r z" pairs separated by commas, r >= 0, at least two points, no two
  // consecutive points equal.
  std::vector<glm::dvec2> profile(const Plugin& p, const Properties::Entry& e, const std::string& v) const {
    const std::string where = file_line(e.file, e.line) + ": bad value '" + v + "' for 'profile' of " + p.label();
    std::vector<glm::dvec2> points;
    size_t i = 0;
    while (i <= v.size()) {
      size_t j = v.find(',', i);
      if (j == std::string::npos) j = v.size();
      auto pair = parse_number_list(std::string_view(v).substr(i, j - i));
      const std::string n = std::to_string(points.size() + 1);
      if (!pair || pair->size() != 2)
        throw Error(where + " (point " + n + ": expected 'r z'; points are separated by commas)");
      if ((*pair)[0] < 0.0) throw Error(where + " (point " + n + ": r must be >= 0)");
      points.emplace_back((*pair)[0], (*pair)[1]);
      if (points.size() > 1 && points.back() == points[points.size() - 2])
        throw Error(where + " (points " + std::to_string(points.size() - 1) + " and " + n + " coincide)");
      i = j + 1;
    }
    if (points.size() < 2) throw Error(where + " (at least 2 points)");
    return points;
  }

  std::map<std::string, std::string> m_defines;
  std::map<std::string, std::string> m_defaults;
  std::vector<std::string> m_stack;         // files being read, for cycle detection
  std::set<std::string> m_ids;
  std::map<std::string, int> m_bsdf_ids;
  std::map<std::string, TextureRef> m_textures;
  bool m_have_integrator = false;
  SceneDesc m_scene;
};

}  // namespace

SceneDesc parse_scene_file(const std::string& path, const std::map<std::string, std::string>& defines) {
  Parser parser(defines);
  const fs::path p = fs::absolute(fs::path(path)).lexically_normal();
  std::error_code ec;
  const fs::path canon = fs::weakly_canonical(p, ec);
  parser.include_stack().push_back(ec ? p.string() : canon.string());
  parser.parse_file(p, path, nullptr, {});
  parser.scene().source = path;
  scene_detail::lower_principled(parser.scene());
  return std::move(parser.scene());
}

SceneDesc parse_scene_string(const std::string& xml, const std::string& base_dir,
                             const std::map<std::string, std::string>& defines, const std::string& name) {
  Parser parser(defines);
  parser.parse_buffer(xml, fs::absolute(fs::path(base_dir)), name);
  parser.scene().source = name;
  scene_detail::lower_principled(parser.scene());
  return std::move(parser.scene());
}

}  // namespace glint
