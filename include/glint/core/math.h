// glint/core/math.h — GLM and the small math helpers every glint header uses. GLM's
// configuration (GLM_FORCE_XYZW_ONLY, GLM_FORCE_SIZE_T_LENGTH) is a compile definition of
// the glint::ndf target, so consumers compile GLM exactly as the library does.
#pragma once

#if !defined(GLM_FORCE_XYZW_ONLY) || !defined(GLM_FORCE_SIZE_T_LENGTH)
#error "glint needs GLM_FORCE_XYZW_ONLY and GLM_FORCE_SIZE_T_LENGTH: link the glint::ndf target"
#endif
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>

namespace glint {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInvPi = 0.31830988618379067154;
inline constexpr float kPiF = 3.14159265358979323846f;
// The largest float below 1: where uniforms in [0, 1) are clamped.
inline constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

template <class T>
constexpr T sqr(T x) { return x * x; }

// 2D cross product (signed parallelogram area).
template <class T>
constexpr T cross2(glm::vec<2, T> a, glm::vec<2, T> b) { return a.x * b.y - a.y * b.x; }

// i mod n in [0, n) for n > 0 and i of either sign (the built-in % truncates towards
// zero): the one integer wrap of tiling maps, textures and periodic tables. Computed in
// T, so the int and int64_t versions give the same value wherever both are defined.
template <std::integral T>
constexpr T wrap_mod(T i, T n) {
  const T r = i % n;
  return r < 0 ? r + n : r;
}

// A 2x2 matrix stored by columns: m[0] = first column. GLM's mat2 is column-major too.
using Mat2 = glm::dmat2;

}  // namespace glint
