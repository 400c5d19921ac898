// glint/render/texture.h — Mitsuba 3's bitmap texture (and constant colours) as materials
// read them.
#pragma once

#include <glint/core/math.h>
#include <glint/scene_io/scene_desc.h>

#include <cmath>
#include <memory>
#include <vector>

namespace glint {

// An RGB image looked up by uv. Convention (Mitsuba 3's bitmap): u to the right, v down
// the image — texel (x, y) (row 0 = the file's first row) covers uv [x/W, (x+1)/W] ×
// [y/H, (y+1)/H], its centre at ((x + 0.5)/W, (y + 0.5)/H). Colour images are decoded
// from sRGB to linear unless raw (8-bit and 16-bit integer files; float files are linear
// already). One or two channels are grey; alpha is dropped.
class BitmapTexture {
 public:
  // Throws glint::Error naming the file (missing, unreadable, corrupt, NaN/Inf texels).
  explicit BitmapTexture(const TextureRef& ref);
  glm::vec3 eval(glm::vec2 uv) const;  // filtered (bilinear or nearest) and wrapped
  // d/du, d/dv of the Rec. 709 luminance of eval (per unit of uv): the bilinear
  // interpolant's derivative (Mitsuba 0.6's evalGradientBilinear); 0 with nearest filtering.
  glm::vec2 luminance_gradient(glm::vec2 uv) const;
  int width() const { return m_width; }
  int height() const { return m_height; }
  glm::vec3 mean() const { return m_mean; }

 private:
  glm::vec3 texel(int x, int y) const;  // wrapped by m_wrap
  int m_width = 0, m_height = 0;
  std::vector<glm::vec3> m_texels;
  bool m_nearest = false;
  int m_wrap = 0;  // 0 repeat, 1 mirror, 2 clamp
  glm::vec3 m_mean{0.0f};
};

// Mitsuba 3's checkerboard: color0 where u and v (mod 1) are in the same half of [0, 1),
// color1 elsewhere.
struct CheckerboardTexture {
  glm::vec3 color0{0.4f}, color1{0.2f};
  glm::vec3 eval(glm::vec2 uv) const {
    const float u = uv.x - std::floor(uv.x), v = uv.y - std::floor(uv.y);
    return (u > 0.5f) == (v > 0.5f) ? color0 : color1;
  }
  glm::vec3 mean() const { return 0.5f * (color0 + color1); }
};

// Where a texture is looked up: the hit's uv and its interpolated vertex colour.
struct TextureLookup {
  glm::vec2 uv{0.0f};
  glm::vec3 vertex_color{0.0f};
};

// A colour parameter: a constant, a shared bitmap, a checkerboard (looked up at to_uv
// (u, v): Mitsuba's to_uv, the identity unless given), or Mitsuba 3's mesh_attribute
// `vertex_color` times its scale (zero on a mesh without colours).
struct ColorTexture {
  glm::vec3 value{1.0f};
  std::shared_ptr<const BitmapTexture> bitmap;  // when set, replaces value
  bool checkerboard = false;                    // when set, replaces value
  CheckerboardTexture checker;
  bool vertex_color = false;                    // when set, replaces value: vertex_color · value
  bool has_to_uv = false;
  glm::mat4 to_uv{1.0f};

  glm::vec3 eval(const TextureLookup& at) const {
    if (vertex_color) return value * at.vertex_color;
    return eval(at.uv);
  }
  // The lookup without a vertex colour (zero for a mesh attribute).
  glm::vec3 eval(glm::vec2 uv) const {
    if (vertex_color) return glm::vec3(0.0f);
    if (!bitmap && !checkerboard) return value;
    if (has_to_uv) uv = glm::vec2(to_uv * glm::vec4(uv, 0.0f, 1.0f));
    return bitmap ? bitmap->eval(uv) : checker.eval(uv);
  }
  // d/du, d/dv of eval's Rec. 709 luminance: a bitmap's through to_uv (chain rule); 0 for
  // constants and the piecewise-constant checkerboard.
  glm::vec2 luminance_gradient(glm::vec2 uv) const {
    if (!bitmap) return glm::vec2(0.0f);
    if (!has_to_uv) return bitmap->luminance_gradient(uv);
    const glm::vec2 g = bitmap->luminance_gradient(glm::vec2(to_uv * glm::vec4(uv, 0.0f, 1.0f)));
    return glm::vec2(g.x * to_uv[0][0] + g.y * to_uv[0][1], g.x * to_uv[1][0] + g.y * to_uv[1][1]);
  }
  bool is_texture() const { return bitmap || checkerboard || vertex_color; }
  // The mean over uv (a mesh attribute's is not known here: its scale stands in).
  glm::vec3 mean() const { return bitmap ? bitmap->mean() : checkerboard ? checker.mean() : value; }
};

}  // namespace glint
