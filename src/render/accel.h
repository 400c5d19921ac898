// src/render/accel.h — ray/triangle intersection over Embree 3, behind our own interface.
//
// Embree stays out of this header (Mitsuba 3's accel_embree.h does the same): only
// src/render/accel_embree.cpp includes <embree3/rtcore.h>; here its handles are opaque.
#pragma once

#include <glint/scene_io/mesh.h>
#include <glint/render/ray.h>

#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

struct RTCDeviceTy;  // Embree's device and scene objects (RTCDevice, RTCScene are pointers to these)
struct RTCSceneTy;

namespace glint {

class Cutout;

struct AccelOptions {
  // RTC_SCENE_FLAG_ROBUST: watertight traversal, so rays through an edge shared by two
  // triangles never slip through (light leaks, speckles on tessellated shapes). Costs a few
  // percent of ray throughput (bench/bench_accel.cpp measures it); off only for benchmarks.
  bool robust = true;
};

// A static bounding-volume hierarchy over a list of triangle meshes. Built once
// (RTC_BUILD_QUALITY_HIGH, multi-threaded inside Embree), then immutable: intersect() and
// occluded() are const and safe to call from any number of threads at once, allocate
// nothing and never throw.
//
// Lifetime: the meshes' index arrays are shared with Embree without a copy, so the meshes
// (the vector's elements) must outlive the Accel and must not be modified or moved
// meanwhile. Positions are copied into Embree-owned buffers, because Embree reads vertex
// buffers with 16-byte loads and needs padding after the last vertex that a
// std::vector<glm::vec3> does not provide.
class Accel {
 public:
  // An empty scene: every query misses.
  Accel();
  // Throws glint::Error for a malformed mesh (index count not a multiple of 3, index out
  // of range, more than 2^32 − 1 triangles) or an Embree error during the build. Meshes
  // with no triangles are allowed and keep their id.
  // cutouts: per mesh, its holes (cutout.h) or nullptr; shorter than meshes = none for
  // the rest. Like the meshes, they must outlive the Accel.
  explicit Accel(const std::vector<TriangleMesh>& meshes, const AccelOptions& options = {},
                 const std::vector<const Cutout*>& cutouts = {});
  ~Accel();

  Accel(Accel&& other) noexcept;
  Accel& operator=(Accel&& other) noexcept;
  Accel(const Accel&) = delete;
  Accel& operator=(const Accel&) = delete;

  // The closest hit with t in [ray.tmin, ray.tmax]; fills *hit and returns true, or returns
  // false and leaves *hit unchanged. Rays with a NaN, infinite or huge (> 1.8e18, Embree's
  // limit) origin or direction component, a zero direction, a NaN bound or tmin > tmax
  // miss; a negative tmin is taken as 0.
  bool intersect(const Ray& ray, Hit* hit) const;
  // Whether any triangle is hit with t in [ray.tmin, ray.tmax] (shadow rays): cheaper than
  // intersect because traversal stops at the first hit. Same rules for invalid rays.
  // Embree does not promise hits exactly at tmin or tmax either way: shorten the segment by
  // a relative ε at the ends that must not count.
  bool occluded(const Ray& ray) const;

  struct Bounds {
    glm::vec3 lower{std::numeric_limits<float>::infinity()};
    glm::vec3 upper{-std::numeric_limits<float>::infinity()};
    bool empty() const { return !(lower.x <= upper.x); }
  };
  // Axis-aligned box of all triangles; empty (lower > upper) for an empty scene.
  Bounds bounds() const { return m_bounds; }
  size_t mesh_count() const { return m_mesh_count; }
  size_t triangle_count() const { return m_triangle_count; }

  struct ErrorSink;  // collects messages from Embree's error callback (defined in the .cpp)

 private:
  void release();

  RTCDeviceTy* m_device = nullptr;
  RTCSceneTy* m_scene = nullptr;
  std::unique_ptr<ErrorSink> m_errors;  // heap-held: its address is the callback's payload
  Bounds m_bounds;
  size_t m_mesh_count = 0;
  size_t m_triangle_count = 0;
};

}  // namespace glint
