// scene_parser_internal.h — helpers shared by the scene parser's sources (scene_parser.cpp,
// properties.cpp, transform_parser.cpp).
#pragma once

#include <glint/core/math.h>
#include <glint/scene_io/scene_desc.h>

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace glint::scene_detail {

// The XML element name of a value's type ("float", "rgb", ...), for messages.
const char* value_kind_name(const PropertyValue& v);

// Strict: the whole string (surrounding blanks allowed) must be one finite number.
std::optional<double> parse_number(std::string_view s);
std::optional<int64_t> parse_integer(std::string_view s);
// Items separated by commas and/or whitespace; nullopt if any item is not a number.
std::optional<std::vector<double>> parse_number_list(std::string_view s);

glm::dmat4 translate_matrix(glm::dvec3 t);
glm::dmat4 scale_matrix(glm::dvec3 s);
glm::dmat4 rotate_matrix(glm::dvec3 axis, double angle_deg);  // axis non-zero
// nullopt if target == origin or up is parallel to the view direction.
std::optional<glm::dmat4> lookat_matrix(glm::dvec3 origin, glm::dvec3 target, glm::dvec3 up);
// 16 (4x4) or 9 (3x3) numbers, row by row, as written in Mitsuba's <matrix value>.
glm::dmat4 matrix_from_row_major(const std::vector<double>& v);

}  // namespace glint::scene_detail
