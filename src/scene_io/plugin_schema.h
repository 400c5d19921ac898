// plugin_schema.h — the parameters every supported plugin accepts (name, kind, range,
// required, choices): one table the scene parser checks each element against.
#pragma once

#include <string>
#include <vector>

namespace glint::scene_detail {

enum class Kind {
  Float, Int, Bool, String,
  Choice,          // a string from ParamSpec::choices ("a|b|c")
  Path,            // a string: a file, resolved against the XML's directory, must exist
  MapSpec,         // a Path or a normal-map generator spec ("scratches:8192:seed=3")
  Conductor,       // a string: a Mitsuba conductor name
  Ior,             // a float or a named IOR, stored as a float
  Color,           // rgb, grey spectrum or float
  ColorOrTexture,  // Color or a bitmap texture
  Texture,         // a bitmap texture
  Point, Vector, Transform,
};

enum class Range { Any, Positive, NonNegative, AtLeast };

struct ParamSpec {
  const char* name;
  Kind kind;
  Range range = Range::Any;
  bool required = false;
  const char* choices = nullptr;
  double at_least = 0.0;  // the minimum of Range::AtLeast
};

struct PluginSpec {
  const char* category;
  const char* type;
  std::vector<ParamSpec> params;
};

const std::vector<PluginSpec>& plugin_table();
// The plugin `type` of `category` ("bsdf", "shape", ...), or nullptr.
const PluginSpec* find_plugin(const std::string& category, const std::string& type);
// The types of `category`, ", "-separated (for messages).
std::string plugin_types(const std::string& category);
// True if v is one of choices ("a|b|c").
bool choice_ok(const char* choices, const std::string& v);
// True if s starts with a normal-map generator kind ("scratches:8192:seed=3").
bool is_generator_spec(const std::string& s);

}  // namespace glint::scene_detail
