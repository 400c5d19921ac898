// transform_parser.cpp — Mitsuba's transform operations (lookat, translate, rotate, scale,
// matrix) as 4x4 matrices, and strict number parsing shared with the scene parser.
#include "core/parse_number.h"
#include "scene_io/scene_parser_internal.h"

#include <cctype>
#include <cmath>

namespace glint::scene_detail {

namespace {

// The scene format's number syntax around parse_exact's: surrounding blanks and one
// leading '+' are allowed.
std::string_view strip_blanks_and_plus(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  return s;
}

}  // namespace

std::optional<double> parse_number(std::string_view s) {
  const std::optional<double> v = parse_exact<double>(strip_blanks_and_plus(s));
  if (!v || !std::isfinite(*v)) return std::nullopt;
  return v;
}

std::optional<int64_t> parse_integer(std::string_view s) { return parse_exact<int64_t>(strip_blanks_and_plus(s)); }

std::optional<std::vector<double>> parse_number_list(std::string_view s) {
  // Mitsuba separates list items by commas and/or whitespace.
  std::vector<double> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ',' || std::isspace(static_cast<unsigned char>(s[i])))) ++i;
    if (i == s.size()) break;
    size_t j = i;
    while (j < s.size() && s[j] != ',' && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
    auto v = parse_number(s.substr(i, j - i));
    if (!v) return std::nullopt;
    out.push_back(*v);
    i = j;
  }
  return out;
}

glm::dmat4 translate_matrix(glm::dvec3 t) {
  glm::dmat4 m(1.0);
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

glm::dmat4 scale_matrix(glm::dvec3 s) {
  glm::dmat4 m(1.0);
  m[0][0] = s.x;
  m[1][1] = s.y;
  m[2][2] = s.z;
  return m;
}

glm::dmat4 rotate_matrix(glm::dvec3 axis, double angle_deg) {
  // Rodrigues: R = cos I + sin [a]x + (1 - cos) a a^T, right-handed as in Mitsuba.
  const glm::dvec3 a = glm::normalize(axis);
  const double th = angle_deg * kPi / 180.0;
  const double c = std::cos(th), s = std::sin(th), t = 1.0 - c;
  glm::dmat4 m(1.0);
  // m[col][row]
  m[0][0] = c + t * a.x * a.x;
  m[0][1] = t * a.x * a.y + s * a.z;
  m[0][2] = t * a.x * a.z - s * a.y;
  m[1][0] = t * a.x * a.y - s * a.z;
  m[1][1] = c + t * a.y * a.y;
  m[1][2] = t * a.y * a.z + s * a.x;
  m[2][0] = t * a.x * a.z + s * a.y;
  m[2][1] = t * a.y * a.z - s * a.x;
  m[2][2] = c + t * a.z * a.z;
  return m;
}

std::optional<glm::dmat4> lookat_matrix(glm::dvec3 origin, glm::dvec3 target, glm::dvec3 up) {
  // Mitsuba's Transform::look_at: columns left, up', dir, origin (camera looks along +z).
  const glm::dvec3 d = target - origin;
  if (glm::length(d) == 0.0) return std::nullopt;
  const glm::dvec3 dir = glm::normalize(d);
  const glm::dvec3 l = glm::cross(up, dir);
  if (glm::length(l) < 1e-12 * glm::length(up)) return std::nullopt;
  const glm::dvec3 left = glm::normalize(l);
  const glm::dvec3 new_up = glm::cross(dir, left);
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(left, 0.0);
  m[1] = glm::dvec4(new_up, 0.0);
  m[2] = glm::dvec4(dir, 0.0);
  m[3] = glm::dvec4(origin, 1.0);
  return m;
}

glm::dmat4 matrix_from_row_major(const std::vector<double>& v) {
  glm::dmat4 m(1.0);
  const size_t n = v.size() == 9 ? 3 : 4;
  for (size_t r = 0; r < n; ++r)
    for (size_t c = 0; c < n; ++c) m[static_cast<glm::length_t>(c)][static_cast<glm::length_t>(r)] = v[r * n + c];
  return m;
}

}  // namespace glint::scene_detail
