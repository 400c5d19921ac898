// camera.cpp — the perspective camera (Mitsuba 3's perspective sensor conventions).
#include <glint/render/camera.h>

#include <cmath>

namespace glint {

double fov_x_degrees(double fov_deg, FovAxis axis, double aspect) {
  // Mitsuba 3 perspective.h parse_fov.
  if (axis == FovAxis::Smaller) axis = aspect > 1.0 ? FovAxis::Y : FovAxis::X;
  if (axis == FovAxis::Larger) axis = aspect > 1.0 ? FovAxis::X : FovAxis::Y;
  const double half = 0.5 * fov_deg * kPi / 180.0;
  switch (axis) {
    case FovAxis::Y:
      return 2.0 * std::atan(std::tan(half) * aspect) * 180.0 / kPi;
    case FovAxis::Diagonal: {
      const double diagonal = 2.0 * std::tan(half);
      const double width = diagonal / std::sqrt(1.0 + 1.0 / (aspect * aspect));
      return 2.0 * std::atan(0.5 * width) * 180.0 / kPi;
    }
    default:
      return fov_deg;
  }
}

PerspectiveCamera::PerspectiveCamera(double fov_deg, FovAxis fov_axis, int width, int height,
                                     double near_clip, double far_clip,
                                     const glm::mat4& to_world)
    : m_fov_x_deg(fov_x_degrees(fov_deg, fov_axis,
                                static_cast<double>(width) / static_cast<double>(height))),
      m_width(width),
      m_height(height),
      m_near(static_cast<float>(near_clip)),
      m_far(static_cast<float>(far_clip)),
      m_scale(static_cast<float>(2.0 * std::tan(0.5 * m_fov_x_deg * kPi / 180.0) /
                                 static_cast<double>(width))),
      m_origin(glm::vec3(to_world[3])),
      m_axis_x(glm::normalize(glm::vec3(to_world[0]))),
      m_axis_y(glm::normalize(glm::vec3(to_world[1]))),
      m_axis_z(glm::normalize(glm::vec3(to_world[2]))) {}

PerspectiveCamera PerspectiveCamera::from_desc(const SensorDesc& s) {
  return PerspectiveCamera(s.fov, s.fov_axis, s.width, s.height, s.near_clip, s.far_clip,
                           s.to_world);
}

glm::vec3 PerspectiveCamera::local_direction(glm::vec2 f) const {
  // Camera +x is the image's left, so x decreases as the film x grows.
  return {m_scale * (0.5f * static_cast<float>(m_width) - f.x),
          m_scale * (0.5f * static_cast<float>(m_height) - f.y), 1.0f};
}

glm::vec3 PerspectiveCamera::to_world_dir(glm::vec3 l) const {
  return l.x * m_axis_x + l.y * m_axis_y + l.z * m_axis_z;
}

RayDifferential PerspectiveCamera::generate_ray(glm::vec2 film_pos) const {
  const glm::vec3 local = local_direction(film_pos);
  const float inv_len = 1.0f / glm::length(local);  // = z of the unit local direction
  RayDifferential rd;
  rd.ray.o = m_origin;
  rd.ray.d = glm::normalize(to_world_dir(local));
  rd.ray.tmin = m_near / inv_len;  // near/far planes are z = const in camera space
  rd.ray.tmax = m_far / inv_len;
  rd.rx_o = m_origin;
  rd.ry_o = m_origin;
  rd.rx_d = glm::normalize(to_world_dir(local_direction(film_pos + glm::vec2(1.0f, 0.0f))));
  rd.ry_d = glm::normalize(to_world_dir(local_direction(film_pos + glm::vec2(0.0f, 1.0f))));
  rd.has_differentials = true;
  return rd;
}

glm::vec2 PerspectiveCamera::project(glm::vec3 world) const {
  const glm::vec3 w = world - m_origin;  // axes are orthonormal: the inverse is Rᵀ
  const glm::vec3 l{glm::dot(w, m_axis_x), glm::dot(w, m_axis_y), glm::dot(w, m_axis_z)};
  return {0.5f * static_cast<float>(m_width) - l.x / (l.z * m_scale),
          0.5f * static_cast<float>(m_height) - l.y / (l.z * m_scale)};
}

}  // namespace glint
