// src/scene_io/principled.h — Mitsuba 3's principled bsdf, as the documented subset glint
// renders: lowered after parsing onto the bsdfs glint has (docs/scene-format.md
// "Principled").
#pragma once

#include <glint/scene_io/scene_desc.h>

namespace glint::scene_detail {

// Replaces each principled bsdf of desc, in place (its index and the references to it
// stay), by a blend of a roughplastic (the dielectric base: base_color, eta), a
// roughconductor (the metal: metallic) and a roughdielectric (the transmission:
// spec_trans). Lobes it cannot render (sheen, clearcoat, spec_tint, flatness) add one note;
// metallic or spec_trans outside [0, 1] throw glint::Error "file:line: ...".
void lower_principled(SceneDesc& desc);

}  // namespace glint::scene_detail
