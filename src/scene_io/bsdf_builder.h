// src/scene_io/bsdf_builder.h — appending BSDF descriptions to a SceneDesc from code (the
// materials of glTF assets and of OBJ .mtl files), as the parser would have read them.
#pragma once

#include <glint/scene_io/scene_desc.h>

#include <string>
#include <utility>
#include <vector>

namespace glint {

// Appends a bsdf of `type` with `params` and the nested bsdfs `children`; returns its index.
inline int add_bsdf(SceneDesc& desc, const std::string& type,
                    std::vector<std::pair<std::string, PropertyValue>> params, std::vector<int> children,
                    const std::string& file) {
  BsdfDesc b;
  b.type = type;
  b.file = file;
  for (auto& [name, value] : params) b.params.set(name, std::move(value), file, 0);
  b.children = std::move(children);
  desc.bsdfs.push_back(std::move(b));
  return int(desc.bsdfs.size()) - 1;
}

}  // namespace glint
