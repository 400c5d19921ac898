// material_constants.cpp — the named IORs and conductor names Mitsuba 3 documents.
#include <glint/scene_io/scene_desc.h>

#include <algorithm>
#include <map>

namespace glint {

// ---- named IORs and conductors (Mitsuba 3 documentation) -------------------------------

std::optional<double> lookup_ior(const std::string& name) {
  static const std::map<std::string, double> kIors = {
      {"vacuum", 1.0},          {"helium", 1.00004},         {"hydrogen", 1.00013},
      {"air", 1.00028},         {"carbon dioxide", 1.00045}, {"water", 1.3330},
      {"acetone", 1.36},        {"ethanol", 1.361},          {"carbon tetrachloride", 1.461},
      {"glycerol", 1.4729},     {"benzene", 1.501},          {"silicone oil", 1.52045},
      {"bromine", 1.661},       {"water ice", 1.31},         {"fused quartz", 1.458},
      {"pyrex", 1.470},         {"acrylic glass", 1.49},     {"polypropylene", 1.49},
      {"bk7", 1.5046},          {"sodium chloride", 1.544},  {"amber", 1.55},
      {"pet", 1.5750},          {"diamond", 2.419},
  };
  auto it = kIors.find(name);
  if (it == kIors.end()) return std::nullopt;
  return it->second;
}

const std::vector<std::string>& mitsuba_conductor_names() {
  static const std::vector<std::string> kConductors = {
      "none", "a-C", "Ag", "Al", "AlAs", "AlAs_palik", "AlSb", "AlSb_palik", "Au", "Be",
      "Be_palik", "Cr", "CsI", "CsI_palik", "Cu", "Cu_palik", "Cu2O", "Cu2O_palik", "CuO",
      "CuO_palik", "d-C", "d-C_palik", "Hg", "Hg_palik", "HgTe", "HgTe_palik", "Ir",
      "Ir_palik", "K", "K_palik", "Li", "Li_palik", "MgO", "MgO_palik", "Mo", "Mo_palik",
      "Na_palik", "Nb", "Nb_palik", "Ni_palik", "Rh", "Rh_palik", "Se", "Se_palik", "SiC",
      "SiC_palik", "SnTe", "SnTe_palik", "Ta", "Ta_palik", "Te", "Te_palik", "ThF4",
      "ThF4_palik", "TiC", "TiC_palik", "TiN", "TiN_palik", "TiO2", "TiO2_palik", "VC",
      "VC_palik", "V_palik", "VN", "VN_palik", "W",
  };
  return kConductors;
}

bool is_known_conductor(const std::string& name) {
  const auto& names = mitsuba_conductor_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace glint
