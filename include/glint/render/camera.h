// glint/render/camera.h — Mitsuba 3's `perspective` sensor: a pinhole camera generating
// primary rays with one-pixel ray differentials.
#pragma once

#include <glint/core/math.h>
#include <glint/render/ray_differentials.h>
#include <glint/scene_io/scene_desc.h>

namespace glint {

// Conventions (Mitsuba 3, perspective.cpp / perspective_projection): camera space looks
// along +z, +y is up in the image, and +x points to the image's LEFT (right-handed frame;
// lookat builds columns left = cross(up, dir), up', dir, origin). So a world point in
// direction cross(dir, up) from the view axis lands right of the image centre.
// Film positions are in pixels: x in [0, width] to the right, y in [0, height] downwards;
// pixel (i, j) covers [i, i+1] × [j, j+1], its centre is (i + 0.5, j + 0.5).
// Square pixels: with s = 2 tan(fov_x/2)/width, the camera-space direction through film
// position f is (s (width/2 − f.x), s (height/2 − f.y), 1).
class PerspectiveCamera {
 public:
  // fov_deg along fov_axis (converted to the x field of view as Mitsuba's parse_fov does);
  // to_world maps camera space to world: its columns must be orthogonal (rotation, mirror
  // and per-axis sign flips as Mitsuba scenes use); their lengths (a scale) are ignored.
  PerspectiveCamera(double fov_deg, FovAxis fov_axis, int width, int height, double near_clip,
                    double far_clip, const glm::mat4& to_world);
  static PerspectiveCamera from_desc(const SensorDesc& s);

  // The unit-direction ray through film_pos (pixels), tmin/tmax at the near/far clip planes
  // (measured along the camera's z axis, as Mitsuba does), with offset rays through
  // film_pos + (1, 0) and film_pos + (0, 1).
  RayDifferential generate_ray(glm::vec2 film_pos) const;
  // The film position (pixels) a world point projects to (it must lie in front: z > 0).
  glm::vec2 project(glm::vec3 world) const;

  double fov_x_deg() const { return m_fov_x_deg; }
  glm::vec3 position() const { return m_origin; }
  glm::vec3 forward() const { return m_axis_z; }
  int width() const { return m_width; }
  int height() const { return m_height; }

 private:
  glm::vec3 local_direction(glm::vec2 film_pos) const;   // unnormalized, z = 1
  glm::vec3 to_world_dir(glm::vec3 local) const;

  double m_fov_x_deg;
  int m_width, m_height;
  float m_near, m_far;
  float m_scale;          // s: camera-space extent of one pixel at z = 1
  glm::vec3 m_origin;
  glm::vec3 m_axis_x, m_axis_y, m_axis_z;  // unit columns of to_world
};

// Mitsuba's parse_fov: the x field of view (degrees) for fov_deg along `axis`, aspect = w/h.
double fov_x_degrees(double fov_deg, FovAxis axis, double aspect);

}  // namespace glint
