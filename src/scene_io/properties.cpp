// properties.cpp — the typed property store the scene parser fills and consumers query:
// typed getters that name file:line on a type mismatch, and the parameters nobody asked for.
#include <glint/core/error.h>
#include <glint/scene_io/scene_desc.h>

#include "core/text.h"
#include "scene_io/scene_parser_internal.h"

namespace glint {

// ---- Properties ------------------------------------------------------------------

const char* scene_detail::value_kind_name(const PropertyValue& v) {
  switch (v.index()) {
    case 0: return "float";
    case 1: return "boolean";
    case 2: return "integer";
    case 3: return "string";
    case 4: return "rgb";
    case 5: return "point/vector";
    case 6: return "texture";
    case 7: return "bsdf";
    default: return "transform";
  }
}

namespace {

[[noreturn]] void wrong_type(const std::string& name, const Properties::Entry& e, const char* want) {
  throw Error(file_line(e.file, e.line) + ": parameter '" + name + "' must be " + want + ", got " +
              scene_detail::value_kind_name(e.value));
}

// The entry's value as a T (a Stored in the variant, projected to T), def when there is no
// entry, or the wrong-type error.
template <class Stored, class T = Stored, class Project>
T stored_as(const Properties::Entry* e, const std::string& name, T def, const char* want, Project project) {
  if (!e) return def;
  if (auto* v = std::get_if<Stored>(&e->value)) return project(*v);
  wrong_type(name, *e, want);
}

template <class Stored>
Stored stored_as(const Properties::Entry* e, const std::string& name, Stored def, const char* want) {
  return stored_as<Stored>(e, name, std::move(def), want, [](const Stored& v) { return v; });
}

}  // namespace

void Properties::set(const std::string& name, PropertyValue value, const std::string& file, int line) {
  auto it = m_entries.find(name);
  if (it != m_entries.end())
    throw Error(file_line(file, line) + ": duplicate parameter '" + name + "' (first set at " +
                file_line(it->second.file, it->second.line) + ")");
  m_entries.emplace(name, Entry{std::move(value), file, line, false});
}

const Properties::Entry* Properties::find(const std::string& name) const {
  auto it = m_entries.find(name);
  if (it == m_entries.end()) return nullptr;
  it->second.queried = true;
  return &it->second;
}

double Properties::get_float(const std::string& name, double def) const {
  const Entry* e = find(name);
  if (!e) return def;
  if (auto* d = std::get_if<double>(&e->value)) return *d;
  if (auto* i = std::get_if<int64_t>(&e->value)) return static_cast<double>(*i);
  wrong_type(name, *e, "a float");
}

int64_t Properties::get_int(const std::string& name, int64_t def) const {
  return stored_as<int64_t>(find(name), name, def, "an integer");
}

bool Properties::get_bool(const std::string& name, bool def) const {
  return stored_as<bool>(find(name), name, def, "a boolean");
}

std::string Properties::get_string(const std::string& name, const std::string& def) const {
  return stored_as<std::string>(find(name), name, def, "a string");
}

glm::vec3 Properties::get_rgb(const std::string& name, glm::vec3 def) const {
  return stored_as<Rgb, glm::vec3>(find(name), name, def, "an rgb colour", [](const Rgb& c) { return c.value; });
}

glm::vec3 Properties::get_vec3(const std::string& name, glm::vec3 def) const {
  return stored_as<glm::vec3>(find(name), name, def, "a point or vector");
}

glm::mat4 Properties::get_transform(const std::string& name, const glm::mat4& def) const {
  return stored_as<glm::mat4>(find(name), name, def, "a transform");
}

std::vector<std::string> Properties::unqueried() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : m_entries)
    if (!e.queried) out.push_back(name);
  return out;
}

}  // namespace glint
