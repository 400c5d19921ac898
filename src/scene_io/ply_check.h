// src/scene_io/ply_check.h — the PLY structure check run before Assimp reads a PLY file
// (why: ply_check.cpp).
#pragma once

#include <string>

namespace glint {

// Checks that every element the header of the PLY file at `path` declares fits in the file.
// Throws glint::Error "<what>: corrupt PLY file: ..."; files not starting with "ply" are
// left to Assimp, which rejects them itself.
void check_ply_structure(const std::string& path, const std::string& what);

}  // namespace glint
