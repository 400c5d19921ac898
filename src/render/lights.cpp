// src/render/lights.cpp — the emitters of lights.h: sampling, pdfs, emitted radiance, power.
// All pdfs are per steradian at the reference point (see the conventions in lights.h).
#include <glint/core/error.h>
#include <glint/render/lights.h>

#include <cmath>
#include <string>

namespace glint {

namespace {

constexpr float kTwoPiF = 2.0f * kPiF;
constexpr float kFourPiF = 4.0f * kPiF;

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }

bool finite_non_negative(glm::vec3 c) {
  return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && c.x >= 0.0f &&
         c.y >= 0.0f && c.z >= 0.0f;
}

// ---- point & spot ------------------------------------------------------------------------

// Shared by point and spot: direction and distance to a position; nullopt at the position.
std::optional<LightSample> sample_position(glm::vec3 position, glm::vec3 p) {
  const glm::vec3 d = position - p;
  const float d2 = glm::dot(d, d);
  if (!(d2 > 0.0f) || !std::isfinite(d2)) return std::nullopt;
  LightSample s;
  s.dist = std::sqrt(d2);
  s.wi = d / s.dist;
  s.pdf = 1.0f;
  s.is_delta = true;
  return s;
}

// ---- area lights -------------------------------------------------------------------------

struct TrianglePoints {
  glm::vec3 p0, p1, p2;
};
TrianglePoints triangle(const TriangleMesh& mesh, size_t t) {
  return {mesh.positions[mesh.indices[3 * t]], mesh.positions[mesh.indices[3 * t + 1]],
          mesh.positions[mesh.indices[3 * t + 2]]};
}

// Area → solid angle (pbrt-v4 Shape::PDF(ctx, wi)): pdf_A · d² / |cos θ_l| with
// pdf_A = 1 / total_area; 0 for a back-facing point (those are never sampled).
float pdf_area(const AreaLight& l, glm::vec3 p, glm::vec3 wi, glm::vec3 p_light,
               glm::vec3 n_light) {
  const float cos_l = -glm::dot(wi, n_light);
  if (!(cos_l > 0.0f) || !(l.total_area > 0.0f)) return 0.0f;
  const glm::vec3 d = p_light - p;
  return glm::dot(d, d) / (cos_l * l.total_area);
}

std::optional<LightSample> sample_area(const AreaLight& l, glm::vec3 p, glm::vec2 u) {
  const std::optional<AreaLightPoint> q = sample_area_light_point(l, u);
  if (!q) return std::nullopt;
  const glm::vec3 d = q->p - p;
  const float d2 = glm::dot(d, d);
  if (!(d2 > 0.0f)) return std::nullopt;
  LightSample s;
  s.dist = std::sqrt(d2);
  s.wi = d / s.dist;
  const float cos_l = -glm::dot(s.wi, q->n);
  if (!(cos_l > 0.0f)) return std::nullopt;  // back side: no emission
  s.pdf = d2 / (cos_l * l.total_area);
  if (!(s.pdf > 0.0f) || !std::isfinite(s.pdf)) return std::nullopt;
  s.Li = l.radiance;
  return s;
}

// The cone subtended by the analytic sphere seen from p (pbrt-v4 Sphere::Sample(ctx)).
// 1 − cos θ_max = sin²θ_max / (1 + cos θ_max) keeps its precision for tiny cones, where
// 1 − sqrt(1 − sin²) would cancel.
struct SphereCone {
  glm::vec3 axis;           // unit, p → centre
  float dist_centre;        // |centre − p|
  float sin2_max;           // (r / dist_centre)²
  float one_minus_cos_max;  // 1 − cos θ_max
};
// nullopt when p is inside (or on) the sphere: area sampling is used there.
std::optional<SphereCone> sphere_cone(const AreaLight& l, glm::vec3 p) {
  const glm::vec3 d = l.sphere_centre - p;
  const float dc2 = glm::dot(d, d);
  const float r2 = l.sphere_radius * l.sphere_radius;
  if (!(dc2 > r2)) return std::nullopt;
  SphereCone c;
  c.dist_centre = std::sqrt(dc2);
  c.axis = d / c.dist_centre;
  c.sin2_max = r2 / dc2;
  const float cos_max = safe_sqrt(1.0f - c.sin2_max);
  c.one_minus_cos_max = c.sin2_max / (1.0f + cos_max);
  if (!(c.one_minus_cos_max > 0.0f)) return std::nullopt;  // sphere too far: below float
  return c;
}
// Solid-angle density of sample_sphere_cone (uniform in the cone).
float pdf_sphere_cone(const SphereCone& c) { return 1.0f / (kTwoPiF * c.one_minus_cos_max); }

std::optional<LightSample> sample_sphere_cone(const AreaLight& l, const SphereCone& c,
                                              glm::vec2 u) {
  if (!l.sphere_outward) return std::nullopt;  // the outer side does not emit
  // Uniform in the cone: 1 − cos θ uniform in [0, 1 − cos θ_max]; sin θ from
  // (1 − cos θ)(1 + cos θ) (the same as sample_uniform_cone, with 1 − cos θ_max exact).
  const float one_minus_cos = u.x * c.one_minus_cos_max;
  const float cos_theta = 1.0f - one_minus_cos;
  const float sin2_theta = one_minus_cos * (2.0f - one_minus_cos);
  const float sin_theta = safe_sqrt(sin2_theta);
  const float phi = kTwoPiF * u.y;
  const Frame frame = Frame::from_normal(c.axis);
  LightSample s;
  s.wi = glm::normalize(
      frame.to_world({sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta}));
  // Nearest intersection with the analytic sphere: t = dc cos θ − sqrt(r² − dc² sin²θ),
  // with r² − dc² sin²θ = dc² (sin²θ_max − sin²θ).
  s.dist = c.dist_centre * (cos_theta - safe_sqrt(c.sin2_max - sin2_theta));
  s.pdf = pdf_sphere_cone(c);
  s.Li = l.radiance;
  s.first_hit_mesh = l.mesh_id;
  return s;
}

// wi inside the cone, tested through sin² = |wi × axis|² (accurate for tiny cones) with a
// small relative slack for directions that graze the tessellated silhouette.
bool in_cone(const SphereCone& c, glm::vec3 wi) {
  if (!(glm::dot(wi, c.axis) > 0.0f)) return false;
  const glm::vec3 x = glm::cross(wi, c.axis);
  return glm::dot(x, x) <= c.sin2_max * (1.0f + 1e-5f);
}

// ---- environment map ---------------------------------------------------------------------

// Light-space direction of (u, v) (Mitsuba 3's envmap): φ = 2π u, θ = π v,
// d = (sin φ sin θ, cos θ, −cos φ sin θ).
glm::vec3 envmap_direction(glm::vec2 uv) {
  const float phi = kTwoPiF * uv.x, theta = kPiF * uv.y;
  const float st = std::sin(theta);
  return {std::sin(phi) * st, std::cos(theta), -std::cos(phi) * st};
}

// Inverse of envmap_direction for a unit light-space direction; *sin_theta gets sin θ.
glm::vec2 envmap_uv(glm::vec3 d, float* sin_theta) {
  const float st = std::sqrt(d.x * d.x + d.z * d.z);
  *sin_theta = st;
  float phi = std::atan2(d.x, -d.z);
  if (phi < 0.0f) phi += kTwoPiF;
  const float theta = std::atan2(st, d.y);
  glm::vec2 uv(phi / kTwoPiF, theta / kPiF);
  uv.x = uv.x < 1.0f ? uv.x : 0.0f;  // φ = 2π wraps to 0
  uv.y = std::min(uv.y, kOneMinusEpsilon);
  return uv;
}

// Bilinear lookup with pixel centres at ((x + 0.5)/W, (y + 0.5)/H): wraps in u, clamps v.
glm::vec3 envmap_lookup(const Image& img, glm::vec2 uv) {
  const float xf = uv.x * static_cast<float>(img.width) - 0.5f;
  const float yf = std::clamp(uv.y * static_cast<float>(img.height) - 0.5f, 0.0f,
                              static_cast<float>(img.height - 1));
  const float x0f = std::floor(xf), y0f = std::floor(yf);
  const float tx = xf - x0f, ty = yf - y0f;
  const int x0 = wrap_mod(static_cast<int>(x0f), img.width);
  const int x1 = x0 + 1 == img.width ? 0 : x0 + 1;
  const int y0 = std::min(static_cast<int>(y0f), img.height - 1);
  const int y1 = std::min(y0 + 1, img.height - 1);
  auto px = [&](int x, int y) {
    return glm::vec3(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2));
  };
  return (1.0f - ty) * ((1.0f - tx) * px(x0, y0) + tx * px(x1, y0)) +
         ty * ((1.0f - tx) * px(x0, y1) + tx * px(x1, y1));
}

// Solid-angle density of sample_envmap at wi_world:
// pdf_uv / (2π² sin θ): the lat-long Jacobian dω = 2π² sin θ du dv (pbrt-v3's
// InfiniteAreaLight::Pdf_Li).
float pdf_envmap(const EnvmapLight& l, glm::vec3 wi_world) {
  if (l.image.width <= 0) return 0.0f;
  float sin_theta = 0.0f;
  const glm::vec2 uv = envmap_uv(glm::transpose(l.to_world) * wi_world, &sin_theta);
  if (!(sin_theta > 0.0f)) return 0.0f;
  return l.distribution.pdf(uv) / (2.0f * kPiF * kPiF * sin_theta);
}

glm::vec3 envmap_Le(const EnvmapLight& l, glm::vec3 dir_world) {
  if (l.image.width <= 0) return glm::vec3(0.0f);
  float sin_theta = 0.0f;
  return envmap_lookup(l.image, envmap_uv(glm::transpose(l.to_world) * dir_world, &sin_theta));
}

std::optional<LightSample> sample_envmap(const EnvmapLight& l, glm::vec2 u) {
  if (l.image.width <= 0) return std::nullopt;
  float pdf_uv = 0.0f;
  const glm::vec2 uv = l.distribution.sample(u, &pdf_uv);
  if (!(pdf_uv > 0.0f)) return std::nullopt;
  LightSample s;
  s.wi = glm::normalize(l.to_world * envmap_direction(uv));
  // Li and pdf from the direction itself, so that they equal light_Le / light_pdf_li
  // exactly (MIS weights of both strategies then agree bit for bit).
  s.pdf = pdf_envmap(l, s.wi);
  if (!(s.pdf > 0.0f) || !std::isfinite(s.pdf)) return std::nullopt;
  s.Li = envmap_Le(l, s.wi);
  return s;
}

}  // namespace

double envmap_row_solid_angle(int y, int width, int height) {
  const double t0 = kPi * y / height, t1 = kPi * (y + 1) / height;
  return 2.0 * kPi / width * (std::cos(t0) - std::cos(t1));
}

std::vector<float> image_luminance(const Image& rgb) {
  std::vector<float> lum(size_t(rgb.width) * size_t(rgb.height));
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x)
      lum[size_t(y) * size_t(rgb.width) + size_t(x)] = luminance({rgb.at(x, y, 0), rgb.at(x, y, 1), rgb.at(x, y, 2)});
  return lum;
}

std::optional<AreaLightPoint> area_light_triangle_point(const AreaLight& l, size_t t, glm::vec2 u,
                                                       float pdf_area) {
  const auto [p0, p1, p2] = triangle(*l.mesh, t);
  const glm::vec3 ng = glm::cross(p1 - p0, p2 - p0);
  const float ng_len = glm::length(ng);
  if (!(ng_len > 0.0f)) return std::nullopt;
  const glm::vec2 b = sample_uniform_triangle(u);
  AreaLightPoint q;
  q.p = (1.0f - b.x - b.y) * p0 + b.x * p1 + b.y * p2;
  q.n = ng / ng_len;
  q.pdf_area = pdf_area;
  return q;
}

std::optional<AreaLightPoint> sample_area_light_point(const AreaLight& l, glm::vec2 u) {
  if (!l.mesh || !(l.total_area > 0.0f)) return std::nullopt;
  float pmf = 0.0f, u_tri = 0.0f;
  const size_t t = l.triangle_areas.sample(u.x, &pmf, &u_tri);
  if (!(pmf > 0.0f)) return std::nullopt;
  return area_light_triangle_point(l, t, {u_tri, u.y}, 1.0f / l.total_area);
}

// ---- SpotLight::falloff ---------------------------------------------------------------
// Mitsuba 3 (src/emitters/spot.cpp, falloff_curve): 1 for θ ≤ beam_width, linear ramp
// (cutoff_angle − θ)/(cutoff_angle − beam_width) for beam_width < θ < cutoff_angle, 0 for
// θ ≥ cutoff_angle. Mitsuba documents it as "a spot light with a linear falloff".
float SpotLight::falloff(float cos_theta) const {
  const float theta = std::acos(std::clamp(cos_theta, -1.0f, 1.0f));
  if (theta >= cutoff_angle) return 0.0f;
  if (theta <= beam_width) return 1.0f;
  return std::clamp((cutoff_angle - theta) / (cutoff_angle - beam_width), 0.0f, 1.0f);
}

// ---- construction ------------------------------------------------------------------------

namespace {

// Two triangles sharing a diagonal whose midpoint is the other diagonal's, facing the same
// way: a parallelogram (AreaLight::parallelogram), within a relative 1e-5.
void set_parallelogram(AreaLight* l) {
  const TriangleMesh& m = *l->mesh;
  if (m.triangle_count() != 2) return;
  const uint32_t* t0 = &m.indices[0];
  const uint32_t* t1 = &m.indices[3];
  uint32_t shared[2], own[2];
  int ns = 0, no = 0;
  for (int k = 0; k < 3; ++k) {
    const bool in_t1 = t0[k] == t1[0] || t0[k] == t1[1] || t0[k] == t1[2];
    if (in_t1 && ns < 2) shared[ns++] = t0[k];
    else if (!in_t1) own[no++] = t0[k];
  }
  if (ns != 2 || no != 1) return;
  for (int k = 0; k < 3; ++k)
    if (t1[k] != shared[0] && t1[k] != shared[1]) own[no++] = t1[k];
  if (no != 2) return;
  const glm::dvec3 d0(m.positions[shared[0]]), d1(m.positions[shared[1]]);
  const glm::dvec3 o0(m.positions[own[0]]), o1(m.positions[own[1]]);
  const glm::dvec3 c = 0.5 * (d0 + d1);
  const double size = glm::length(d0 - d1);
  if (!(size > 0.0) || glm::length(0.5 * (o0 + o1) - c) > 1e-5 * size) return;
  const auto [p0, p1, p2] = triangle(m, 0);
  const auto [q0, q1, q2] = triangle(m, 1);
  const glm::dvec3 n0 = glm::cross(glm::dvec3(p1 - p0), glm::dvec3(p2 - p0));
  const glm::dvec3 n1 = glm::cross(glm::dvec3(q1 - q0), glm::dvec3(q2 - q0));
  if (!(glm::dot(n0, n1) > 0.0)) return;
  // Corners c ± a ± b: d0 = c + a + b, o0 = c + a − b.
  l->parallelogram = true;
  l->parallelogram_centre = glm::vec3(c);
  l->parallelogram_a = glm::vec3(0.5 * (d0 + o0) - c);
  l->parallelogram_b = glm::vec3(0.5 * (d0 - o0));
  l->parallelogram_normal = glm::vec3(glm::normalize(n0));
}

}  // namespace

AreaLight make_area_light(const TriangleMesh* mesh, uint32_t mesh_id, glm::vec3 radiance) {
  if (!mesh) throw Error("area light: no mesh");
  const std::string name = "area light on mesh '" + mesh->name + "'";
  if (!finite_non_negative(radiance))
    throw Error(name + ": radiance must be finite and non-negative");
  const size_t n = mesh->triangle_count();
  std::vector<float> areas(n);
  double total = 0.0;
  for (size_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k)
      if (mesh->indices[3 * t + k] >= mesh->positions.size())
        throw Error(name + ": vertex index out of range in triangle " + std::to_string(t));
    const auto [p0, p1, p2] = triangle(*mesh, t);
    const glm::dvec3 c = glm::cross(glm::dvec3(p1 - p0), glm::dvec3(p2 - p0));
    const double a = 0.5 * glm::length(c);
    areas[t] = static_cast<float>(a);
    total += a;
  }
  if (!(total > 0.0) || !std::isfinite(total)) throw Error(name + ": the mesh has zero area");
  AreaLight l;
  l.mesh = mesh;
  l.mesh_id = mesh_id;
  l.radiance = radiance;
  l.triangle_areas = AliasTable(areas);
  l.total_area = static_cast<float>(total);
  set_parallelogram(&l);
  return l;
}

namespace {

// to_world without its uniform scale; anything but a rotation times a uniform scale is an error.
glm::mat3 envmap_rotation(const glm::mat4& to_world, const std::string& name) {
  glm::mat3 m(to_world);
  const float len0 = glm::length(m[0]), len1 = glm::length(m[1]), len2 = glm::length(m[2]);
  if (!(len0 > 0.0f && len1 > 0.0f && len2 > 0.0f))
    throw Error(name + ": to_world is singular");
  m[0] /= len0;
  m[1] /= len1;
  m[2] /= len2;
  const float tol = 1e-3f;
  if (std::abs(len0 - len1) > tol * len0 || std::abs(len0 - len2) > tol * len0 ||
      std::abs(glm::dot(m[0], m[1])) > tol || std::abs(glm::dot(m[0], m[2])) > tol ||
      std::abs(glm::dot(m[1], m[2])) > tol)
    throw Error(name + ": to_world must be a rotation (shear and non-uniform scale are not "
                       "supported for environment maps)");
  return m;
}

// The image's RGB times scale; a pixel that is negative, not finite or overflows, or an
// image without a positive value, is an error.
Image scaled_envmap_rgb(const Image& image, float scale, const std::string& name) {
  const int w = image.width, h = image.height;
  Image rgb;
  rgb.width = w;
  rgb.height = h;
  rgb.channels = 3;
  rgb.pixels.resize(size_t(w) * size_t(h) * 3);
  bool any_positive = false;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        const float v = image.at(x, y, c);
        if (!std::isfinite(v) || v < 0.0f)
          throw Error(name + ": pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                      ") channel " + std::to_string(c) + " is " + std::to_string(v) +
                      " (must be finite and non-negative)");
        const float sv = v * scale;
        if (!std::isfinite(sv)) throw Error(name + ": pixel × scale overflows");
        any_positive = any_positive || sv > 0.0f;
        rgb.at(x, y, c) = sv;
      }
    }
  }
  if (!any_positive) throw Error(name + ": the image has no positive value");
  return rgb;
}

// Sampling density over pixels ∝ (luminance + floor) × sin θ (pbrt-v3 InfiniteAreaLight,
// Mitsuba's envmap warp). The floor (1e-3 of the mean luminance) makes every direction
// sampleable, including the half-pixel rims where bilinear filtering bleeds radiance of a
// bright pixel into black neighbours, so the estimator stays unbiased.
std::vector<float> envmap_sampling_density(const Image& rgb) {
  const int w = rgb.width, h = rgb.height;
  std::vector<float> lum = image_luminance(rgb);
  double lum_sum = 0.0;
  for (const float v : lum) lum_sum += v;
  const float floor_value =
      std::max(1e-3f * static_cast<float>(lum_sum / (double(w) * double(h))),
               std::numeric_limits<float>::min());
  for (int y = 0; y < h; ++y) {
    const float sin_theta = std::sin(kPiF * (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
    for (int x = 0; x < w; ++x) {
      float& v = lum[size_t(y) * size_t(w) + size_t(x)];
      v = (v + floor_value) * sin_theta;
    }
  }
  return lum;
}

}  // namespace

EnvmapLight make_envmap_light(Image image, const glm::mat4& to_world, float scale,
                              const std::string& what) {
  const std::string name = "envmap '" + what + "'";
  if (image.channels < 3)
    throw Error(name + ": needs at least 3 (RGB) channels, the image has " +
                std::to_string(image.channels));
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != size_t(image.width) * size_t(image.height) * size_t(image.channels))
    throw Error(name + ": empty or inconsistent image");
  if (!(scale > 0.0f) || !std::isfinite(scale))
    throw Error(name + ": scale must be finite and positive, got " + std::to_string(scale));

  // to_world: a rotation, possibly times a uniform scale (removed).
  const glm::mat3 m = envmap_rotation(to_world, name);
  Image rgb = scaled_envmap_rgb(image, scale, name);
  const int w = rgb.width, h = rgb.height;
  std::vector<float> lum = envmap_sampling_density(rgb);

  EnvmapLight l;
  l.image = std::move(rgb);
  l.to_world = m;
  l.distribution = Distribution2D(lum, w, h);
  return l;
}

glm::vec2 envmap_world_to_uv(const glm::mat3& to_world, glm::vec3 d, float* sin_theta) {
  return envmap_uv(glm::transpose(to_world) * d, sin_theta);
}

glm::vec3 envmap_uv_to_world(const glm::mat3& to_world, glm::vec2 uv) {
  return glm::normalize(to_world * envmap_direction(uv));
}

// ---- sampling & evaluation ---------------------------------------------------------------

std::optional<LightSample> light_sample_li(const Light& light, const LightSampleContext& ctx,
                                           glm::vec2 u) {
  return std::visit(
      Overloaded{
          [&](const PointLight& l) -> std::optional<LightSample> {
            auto s = sample_position(l.position, ctx.p);
            if (!s) return std::nullopt;
            s->Li = l.intensity / (s->dist * s->dist);  // I / d²
            return s;
          },
          [&](const SpotLight& l) -> std::optional<LightSample> {
            auto s = sample_position(l.position, ctx.p);
            if (!s) return std::nullopt;
            const float f = l.falloff(glm::dot(-s->wi, l.frame.n));
            if (!(f > 0.0f)) return std::nullopt;
            s->Li = l.intensity * (f / (s->dist * s->dist));
            return s;
          },
          [&](const AreaLight& l) -> std::optional<LightSample> {
            if (l.sphere) {
              if (const auto c = sphere_cone(l, ctx.p)) return sample_sphere_cone(l, *c, u);
            }
            return sample_area(l, ctx.p, u);
          },
          [&](const DirectionalLight& l) -> std::optional<LightSample> {
            LightSample s;
            s.wi = -glm::normalize(l.direction);
            s.Li = l.irradiance;
            s.pdf = 1.0f;
            s.is_delta = true;
            return s;
          },
          [&](const ConstantLight& l) -> std::optional<LightSample> {
            LightSample s;
            s.wi = sample_uniform_sphere(u);
            s.Li = l.radiance;
            s.pdf = pdf_uniform_sphere();
            return s;
          },
          [&](const EnvmapLight& l) -> std::optional<LightSample> { return sample_envmap(l, u); },
      },
      light);
}

float light_pdf_li(const Light& light, const LightSampleContext& ctx, glm::vec3 wi,
                   glm::vec3 p_light, glm::vec3 n_light) {
  return std::visit(
      Overloaded{
          [&](const AreaLight& l) -> float {
            if (l.sphere) {
              if (const auto c = sphere_cone(l, ctx.p))
                return l.sphere_outward && in_cone(*c, wi) ? pdf_sphere_cone(*c) : 0.0f;
            }
            return pdf_area(l, ctx.p, wi, p_light, n_light);
          },
          [&](const ConstantLight&) -> float { return pdf_uniform_sphere(); },
          [&](const EnvmapLight& l) -> float { return pdf_envmap(l, wi); },
          [&](const auto&) -> float { return 0.0f; },  // delta lights
      },
      light);
}

glm::vec3 area_light_L(const AreaLight& light, glm::vec3 n_light, glm::vec3 w) {
  return glm::dot(w, n_light) > 0.0f ? light.radiance : glm::vec3(0.0f);
}

glm::vec3 light_Le(const Light& light, glm::vec3 dir) {
  return std::visit(Overloaded{
                        [&](const ConstantLight& l) { return l.radiance; },
                        [&](const EnvmapLight& l) { return envmap_Le(l, dir); },
                        [&](const auto&) { return glm::vec3(0.0f); },
                    },
                    light);
}

bool light_is_infinite(const Light& light) {
  return std::holds_alternative<ConstantLight>(light) ||
         std::holds_alternative<EnvmapLight>(light);
}

float light_power(const Light& light, const SceneSphere& scene) {
  const float disk = kPiF * scene.radius * scene.radius;  // π r², the scene's cross-section
  return std::visit(
      Overloaded{
          [&](const PointLight& l) { return kFourPiF * luminance(l.intensity); },
          [&](const SpotLight& l) {
            return kTwoPiF * (1.0f - std::cos(0.5f * (l.cutoff_angle + l.beam_width))) *
                   luminance(l.intensity);
          },
          [&](const AreaLight& l) { return kPiF * luminance(l.radiance) * l.total_area; },
          [&](const DirectionalLight& l) { return disk * luminance(l.irradiance); },
          [&](const ConstantLight& l) { return disk * kFourPiF * luminance(l.radiance); },
          [&](const EnvmapLight& l) {
            // π r² ∫ L dω, with ∫ L dω ≈ Σ pixel luminance × pixel solid angle.
            const Image& img = l.image;
            double sum = 0.0;
            for (int y = 0; y < img.height; ++y) {
              const double sa = envmap_row_solid_angle(y, img.width, img.height);
              for (int x = 0; x < img.width; ++x)
                sum += sa * luminance({img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)});
            }
            return disk * static_cast<float>(sum);
          },
      },
      light);
}

// ---- LightSampler (pbrt-v4 PowerLightSampler) -------------------------------------------

LightSampler::LightSampler(const std::vector<Light>& lights, const SceneSphere& scene)
    : m_count(lights.size()) {
  if (lights.empty()) return;
  std::vector<float> power(lights.size());
  for (size_t i = 0; i < lights.size(); ++i) {
    const float p = light_power(lights[i], scene);
    power[i] = std::isfinite(p) && p > 0.0f ? p : 0.0f;
  }
  m_distribution = Distribution1D(power);  // all zero → uniform
}

size_t LightSampler::sample(float u, float* pmf) const {
  if (m_count == 0) {
    if (pmf) *pmf = 0.0f;
    return 0;
  }
  return m_distribution.sample_discrete(u, pmf);
}

float LightSampler::pmf(size_t light_index) const { return m_distribution.pmf(light_index); }

}  // namespace glint
