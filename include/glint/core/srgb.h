// glint/core/srgb.h — the sRGB transfer curve (IEC 61966-2-1).
#pragma once

#include <cmath>

namespace glint {

// An sRGB-encoded value in [0, 1] to linear (the exact EOTF, in double).
inline double srgb_to_linear(double e) { return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4); }

}  // namespace glint
