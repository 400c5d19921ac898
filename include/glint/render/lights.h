// glint/render/lights.h — the closed set of emitters (Mitsuba 3's point, spot, area,
// directional, envmap, constant), as value types in a std::variant like the BSDFs.
//
// Conventions:
//  * sample_li draws a direction wi (unit, from the reference point p towards the light).
//    LightSample::pdf is the SOLID-ANGLE density of wi at p (per steradian), for delta
//    lights (point, spot, directional) it is 1 and is_delta is set. Li is the radiance
//    arriving at p along −wi for non-delta lights, the delta coefficient for delta lights
//    (point/spot: I(−wi)/d², directional: irradiance), so Li·f·|cos|/pdf is the estimate
//    in every case. Light selection probabilities are NOT included (LightSampler's job).
//  * Visibility is the caller's: a segment test from p to p + wi·dist (shortened by a
//    relative ε), unless `first_hit_mesh` is set (sphere lights sampled by cone: the
//    tessellated sphere lies inside the analytic one, so the caller traces a ray along wi
//    and the sample counts only if the first hit is that mesh; the estimate then covers
//    exactly the radiance of the tessellated surface, the same integral a BSDF-sampled
//    ray hitting the mesh estimates).
//  * pdf_li gives the density sample_li would have had for a direction that a BSDF ray
//    found: for area lights from the hit point and its geometric normal, for infinite
//    lights from the direction alone; 0 for delta lights.
//  * Area lights emit from the front side of their triangles (the side the
//    counter-clockwise geometric normal points to), as Mitsuba's area emitter emits on the
//    side of the normals.
//  * Environment directions: Mitsuba 3's envmap convention in light space (y up): the
//    pixel (x, y) of a W × H lat-long image maps to u = (x + 0.5)/W, v = (y + 0.5)/H,
//    φ = 2π u, θ = π v, local direction d = (sin φ sin θ, cos θ, −cos φ sin θ); to_world
//    rotates light space into the world. Radiance = pixel × scale, bilinearly interpolated.
#pragma once

#include <glint/core/frame.h>
#include <glint/core/math.h>
#include <glint/core/alias_table.h>
#include <glint/core/sampling.h>
#include <glint/io/image.h>
#include <glint/scene_io/mesh.h>
#include <glint/render/ray.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <variant>
#include <vector>

namespace glint {

// The point being lit.
struct LightSampleContext {
  glm::vec3 p{0.0f};
};

struct LightSample {
  glm::vec3 wi{0.0f};  // unit, from p towards the light
  glm::vec3 Li{0.0f};  // incident radiance (delta lights: delta coefficient), see above
  float pdf = 0.0f;    // solid angle of wi at p; 1 for delta lights
  float dist = std::numeric_limits<float>::infinity();  // p to the light point; ∞ at infinity
  bool is_delta = false;
  uint32_t first_hit_mesh = Hit::kInvalidId;  // set: visibility = first hit along wi is this mesh
};

// Bounding sphere of the scene, for lights at infinity (power estimates).
struct SceneSphere {
  glm::vec3 centre{0.0f};
  float radius = 1.0f;
};

struct PointLight {
  glm::vec3 position{0.0f};
  glm::vec3 intensity{1.0f};  // W/sr
};

// Mitsuba 3's spot: intensity × falloff(θ) with θ the angle to the +z axis of `frame`:
// 1 inside beam_width, 0 beyond cutoff_angle, linear in θ in between (Mitsuba 3's
// spot.cpp falloff_curve: (cutoff_angle − θ)/(cutoff_angle − beam_width); documented in
// lights.cpp).
struct SpotLight {
  glm::vec3 position{0.0f};
  Frame frame;                      // frame.n = beam axis (world)
  glm::vec3 intensity{1.0f};
  float cutoff_angle = 0.349066f;   // radians
  float beam_width = 0.261799f;     // radians, ≤ cutoff_angle
  float falloff(float cos_theta) const;
};

// A triangle mesh emitting constant radiance from its front side. Sampled by area
// (triangle ∝ area, then uniform in it) converted to solid angle, or — when `sphere` is set
// (a sphere shape with a uniform scale) — by the cone of directions subtended by the
// analytic sphere (pbrt-v4 Sphere::Sample(ctx), Mitsuba's sphere::sample_direction).
struct AreaLight {
  const TriangleMesh* mesh = nullptr;  // world-space; owned by the Scene, outlives the light
  uint32_t mesh_id = Hit::kInvalidId;  // the mesh's id in the Accel
  glm::vec3 radiance{1.0f};
  AliasTable triangle_areas;           // built by make_area_light
  float total_area = 0.0f;
  bool sphere = false;
  glm::vec3 sphere_centre{0.0f};
  float sphere_radius = 0.0f;
  // Addition: the side the sphere's normals face (false: flip_normals, emits inwards).
  // Cone sampling from outside only sees the outer side, so an inward-emitting sphere gives
  // nullopt (and pdf 0) from outside; from inside both cases use area sampling.
  bool sphere_outward = true;
  // A parallelogram (two triangles sharing a diagonal, as Mitsuba's rectangle): its points
  // c + u a + v b, u, v ∈ [−1, 1], and the unit normal of its emitting side. Set by
  // make_area_light.
  bool parallelogram = false;
  glm::vec3 parallelogram_centre{0.0f}, parallelogram_a{0.0f}, parallelogram_b{0.0f};
  glm::vec3 parallelogram_normal{0.0f, 0.0f, 1.0f};
};
// Builds the area distribution. Throws glint::Error if the mesh is null, has an index out
// of range, has zero (or non-finite) area, or the radiance is negative or not finite.
AreaLight make_area_light(const TriangleMesh* mesh, uint32_t mesh_id, glm::vec3 radiance);

// A point of an area light drawn uniformly by area (triangle ∝ area, then uniform in it):
// the position, the unit geometric normal of its triangle (the emitting side) and the area
// density 1/total_area. nullopt for a light without area. u: two uniforms.
struct AreaLightPoint {
  glm::vec3 p{0.0f}, n{0.0f, 0.0f, 1.0f};
  float pdf_area = 0.0f;
};
std::optional<AreaLightPoint> sample_area_light_point(const AreaLight& light, glm::vec2 u);
// A uniform point of the light's triangle t (u: two uniforms), its normal, and the area
// density the caller's choice of t gives it; nullopt for a degenerate triangle.
std::optional<AreaLightPoint> area_light_triangle_point(const AreaLight& light, size_t t, glm::vec2 u,
                                                       float pdf_area);

// Parallel light arriving from −direction (direction = the direction light travels).
struct DirectionalLight {
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // unit, direction of travel
  glm::vec3 irradiance{1.0f};              // W/m² on a surface facing the light
};

// Constant radiance from every direction at infinity. Sampled uniformly on the sphere.
struct ConstantLight {
  glm::vec3 radiance{1.0f};
};

// Lat-long environment map, importance sampled ∝ luminance × sin θ (pbrt's
// ImageInfiniteLight / Mitsuba's envmap warp), bilinear lookups.
struct EnvmapLight {
  Image image;                 // RGB radiance (3 channels), scale already applied
  glm::mat3 to_world{1.0f};    // light space → world (rotation)
  Distribution2D distribution; // over [0,1)² (u = φ/2π, v = θ/π)
};
// Builds the sampling distribution. Throws glint::Error (naming `what`) for an image with
// no finite positive value or fewer than 3 channels; negative/NaN pixels are rejected too,
// as are a scale that is not finite and positive and a to_world whose upper 3×3 is not a
// rotation (times a uniform scale, which is removed). Channels beyond RGB are dropped.
EnvmapLight make_envmap_light(Image image, const glm::mat4& to_world, float scale,
                              const std::string& what);
// The lat-long coordinates (u, v) ∈ [0,1)² of the unit world direction d of an environment
// map with rotation to_world (the convention above; light_Le and light_pdf_li look d up at
// exactly these), *sin_theta its sin θ; and the unit world direction of (u, v).
glm::vec2 envmap_world_to_uv(const glm::mat3& to_world, glm::vec3 d, float* sin_theta);
glm::vec3 envmap_uv_to_world(const glm::mat3& to_world, glm::vec2 uv);
// The solid angle of a pixel of row y in a width × height lat-long map:
// (2π/width)(cos θ_top − cos θ_bottom).
double envmap_row_solid_angle(int y, int width, int height);
// The luminance of each pixel of an RGB image, row by row.
std::vector<float> image_luminance(const Image& rgb);

using Light = std::variant<PointLight, SpotLight, AreaLight, DirectionalLight, ConstantLight,
                           EnvmapLight>;

// nullopt when the light contributes nothing at p for this u (behind a spot's cone,
// a back-facing area point, p inside a sphere light with cone sampling is handled by
// falling back to area sampling, zero pdf …).
std::optional<LightSample> light_sample_li(const Light& light, const LightSampleContext& ctx,
                                           glm::vec2 u);
// Solid-angle density of light_sample_li producing wi (unit) at ctx.p. For area lights
// p_light / n_light are the hit point and its unit geometric normal (front side as the
// triangle's winding); ignored by infinite lights. 0 for delta lights.
float light_pdf_li(const Light& light, const LightSampleContext& ctx, glm::vec3 wi,
                   glm::vec3 p_light, glm::vec3 n_light);
// Area lights: radiance leaving the point with unit geometric normal n_light towards the
// unit direction w (w points away from the surface): radiance if dot(w, n_light) > 0.
glm::vec3 area_light_L(const AreaLight& light, glm::vec3 n_light, glm::vec3 w);
// Infinite lights (constant, envmap): radiance arriving along a ray that escapes in the
// unit direction dir (i.e. coming from dir). 0 for other lights.
glm::vec3 light_Le(const Light& light, glm::vec3 dir);
// True for constant and envmap lights (hit by escaping rays).
bool light_is_infinite(const Light& light);
// Emitted power estimate (luminance of W), for light selection: point 4π I, spot ≈ 2π(1 −
// cos((cutoff+beam)/2)) I, area π L A, directional/constant/envmap via the scene's
// bounding disk π r².
float light_power(const Light& light, const SceneSphere& scene);

// Chooses one light per NEE sample ∝ light_power (pbrt's PowerLightSampler). With no
// positive power anywhere, uniform.
class LightSampler {
 public:
  LightSampler() = default;
  LightSampler(const std::vector<Light>& lights, const SceneSphere& scene);
  bool empty() const { return m_count == 0; }
  // Index of a light and its probability.
  size_t sample(float u, float* pmf) const;
  float pmf(size_t light_index) const;

 private:
  Distribution1D m_distribution;
  size_t m_count = 0;
};

// Rec. 709 luminance.
inline float luminance(glm::vec3 c) { return 0.212671f * c.x + 0.715160f * c.y + 0.072169f * c.z; }

}  // namespace glint
