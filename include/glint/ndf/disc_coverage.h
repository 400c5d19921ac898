// glint/ndf/disc_coverage.h — the area of a triangle inside the unit disc or a convex
// polygon: what a smooth normal map's texel triangle contributes to the fraction of a
// footprint that sees an area light (NdfQuery::light_ellipse, light_polygon), the light's
// region of half-vector slopes being an ellipse (mapped to the unit disc) or a polygon.
#pragma once

#include <glint/core/math.h>

namespace glint {

// Area of triangle (a, b, c) ∩ {|x| ≤ 1}; vertex order is free; 0 for a degenerate triangle.
// Exact up to rounding: the triangle is split into the fans (0, p, q) of its edges, each the
// sum of straight pieces (inside the disc: a triangle's area) and arcs (a sector's).
double triangle_unit_disc_area(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c);

// The fraction of the triangle (a, b, c) inside the unit disc, in [0, 1]; for a triangle too
// thin to have an area (a flat facet of the map, whose slopes are all alike) whether its
// centroid is inside (the limit of the fraction as the triangle shrinks to a point).
double triangle_unit_disc_fraction(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c);

// The area of triangle (a, b, c) inside the convex polygon q[0..n) (n ≤ 8, either
// orientation): the triangle clipped by the polygon's sides (Sutherland–Hodgman), its area
// by the shoelace formula.
double triangle_convex_polygon_area(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, const glm::dvec2* q, int n);
// The fraction of the triangle inside the polygon q[0..n) that is star-shaped about the
// origin (every fan triangle (0, q_k, q_k+1) turning the same way): the sum over the fan,
// with the disc's rule for point-sized triangles.
double triangle_star_polygon_fraction(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, const glm::dvec2* q, int n);

}  // namespace glint
