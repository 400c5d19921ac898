// src/scene_io/legacy_upgrade.h — reading Mitsuba 0.4–0.6 scenes (version < 2.0): the
// document is upgraded in place before it is parsed, as Mitsuba 3 does (its xml.cpp,
// upgrade_tree), then mapped onto what glint offers (docs/scene-format.md, "Mitsuba 0.6
// scenes"). Internal to scene_io.
#pragma once

#include <pugixml.hpp>

#include <functional>
#include <string>

namespace glint::scene_detail {

struct LegacyUpgradeHooks {
  // A change the user should know of (a parameter dropped, a plugin mapped): node, text.
  std::function<void(pugi::xml_node, const std::string&)> note;
  // Something without an equivalent: throws (glint::Error naming the file and line).
  std::function<void(pugi::xml_node, const std::string&)> fail;
};

// True for the versions this upgrade reads ("0.5.0", "0.6.0", "1.x.y").
bool is_legacy_version(const std::string& version);

// Upgrades `root` (a <scene>) and every element below it:
//  * Mitsuba 3's rules: parameter names camelCase → snake_case ("intIOR" → "int_ior",
//    "sampleCount" → "sample_count"; <default> names are the user's and stay), <lookAt> →
//    <lookat>, diffuse's "diffuse_reflectance" → "reflectance";
//  * <srgb> (sRGB-encoded: "#rrggbb", one or three values) → linear <rgb>;
//  * plugins glint has under another name or in another form: samplers, integrators,
//    films, reconstruction filters, microfacet distributions (see the .cpp);
//  * parameters without effect on a glint render are dropped with a note; plugins and
//    values without an equivalent fail.
void upgrade_legacy_scene(pugi::xml_node root, const LegacyUpgradeHooks& hooks);

}  // namespace glint::scene_detail
