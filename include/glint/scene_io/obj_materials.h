// glint/scene_io/obj_materials.h — OBJ files with their .mtl materials, read the way
// Mitsuba 0.6's obj plugin reads them (its loadMaterials, on by default in 0.6 files;
// `load_materials` true in glint's own).
#pragma once

#include <glint/scene_io/scene_desc.h>

namespace glint {

// Replaces every obj shape with load_materials and no bsdf by one preloaded mesh shape per
// material of the file (face_normals, smooth_normals applied), with the bsdfs Mitsuba 0.6
// makes of the .mtl entries (docs/scene-format.md "OBJ materials"):
//  * illum 5 or 8: conductor Al; illum 4, 6, 7 or 9: dielectric; illum 2 with Ks and Ns
//    nonzero: Mitsuba's phong, which glint renders as roughplastic (diffuse Kd, specular
//    Ks, α = √(2 / (Ns + 2)), a note says so); otherwise diffuse, reflectance Kd or map_Kd;
//  * `bump` (or map_bump): a bumpmap over it (scale 1, the file read raw);
//  * map_d, or d ≠ 1: a mask over that.
// Kd and Ks are sRGB-decoded, as Mitsuba does. A texture file that cannot be found (also
// under its bare name beside the OBJ) is left out with a note, as Mitsuba warns. Throws
// glint::Error "file:line: ..." when the mesh cannot be read.
void expand_obj_materials(SceneDesc& desc);

}  // namespace glint
