// glint/transport/strategy.h — how light reaches a path vertex: the light-transport
// strategy concept of the path tracer (trace_path, path_tracer.h).
//
// trace_path is a template over a strategy, chosen once per render (renderer.cpp) and
// inlined: no virtual call per vertex. It makes the BSDF-sampling technique itself (the
// continuation ray, and the emission that ray finds) and asks the strategy for everything
// else: the light its own techniques bring to a vertex (next event estimation, glint NEE,
// caustic NEE…), and the MIS weight that BSDF sampling keeps for emission it found.
//
// The rule every strategy keeps: for each path, the weights of all techniques that can
// produce it — the strategy's own and BSDF sampling's emission_weight — sum to 1. A strategy
// that takes some paths from BSDF sampling altogether (a technique that alone covers them)
// gives those paths emission_weight 0. The MIS agreement tests (tests/transport) check it
// by rendering the same scene with each technique alone and combined.
#pragma once

#include <glint/core/math.h>
#include <glint/render/interaction.h>
#include <glint/render/lights.h>
#include <glint/render/material.h>
#include <glint/render/scene.h>
#include <glint/transport/sampler.h>

#include <concepts>
#include <cstdint>

namespace glint {

// The vertex a BSDF-sampled ray left from (the camera for camera rays).
struct PrevVertex {
  glm::vec3 p{0.0f};         // shading point (the camera position for camera rays)
  glm::vec3 wo{0.0f};        // unit, from p towards the vertex before it
  float pdf = 0.0f;          // solid-angle density of the sampled direction (has_density)
  bool is_delta = true;      // sampled a Dirac lobe (or the camera): emission weight 1
  bool is_camera = false;    // the camera: the ray is a camera ray, its hit the first
  bool has_density = true;   // false: pdf is not a density; ask bsdf->pdf (BsdfSample)
  bool is_transmission = false;  // the sampled direction crossed the surface
  int depth = 0;             // the vertex's path depth (the camera: 0; its first hit: 1)
  uint32_t mesh_id = 0, prim_id = 0;  // the surface p lies on (not the camera)
  // Where the ray that reached p came from (the vertex before this one): with p, mesh_id,
  // prim_id and is_transmission what a strategy needs to recognise a path
  // … → p_before → p → emitter as one of its own (a caustic through the triangle at p).
  glm::vec3 p_before{0.0f};
  uint32_t mesh_before = 0xffffffffu;  // the surface p_before lies on (Hit::kInvalidId: the camera)
  // The solid-angle density p_before drew the direction towards p with (0 where it is not a
  // density: the camera, a Dirac lobe, a BSDF without one — PrevVertex::has_density).
  float pdf_before = 0.0f;
  // The vertex's BSDF (null for the camera): trace_path keeps it alive while the ray it
  // sampled is traced and its emission weighted.
  const ShadingBsdf* bsdf = nullptr;

  // The vertex at si after its BSDF sample bs, reached from `before` (trace_path's next
  // PrevVertex); bsdf: si's BSDF, which must outlive it.
  static PrevVertex after_sample(const SurfaceInteraction& si, const BsdfSample& bs, int depth,
                                 const PrevVertex& before, const ShadingBsdf* bsdf) {
    return PrevVertex{si.p, si.wo, bs.pdf, bs.is_delta, false, bs.has_density, bs.is_transmission, depth,
                      si.mesh_id, si.prim_id, before.p, before.is_camera ? Hit::kInvalidId : before.mesh_id,
                      before.is_camera || before.is_delta || !before.has_density ? 0.0f : before.pdf, bsdf};
  }

  // The density MIS weights use for the unit direction dir sampled at this vertex, towards
  // a finite emitter or an infinite one (ShadingBsdf::pdf_mis_infinite).
  float pdf_mis(glm::vec3 dir) const { return has_density ? pdf : bsdf->pdf(wo, dir); }
  float pdf_mis_infinite(glm::vec3 dir) const { return has_density ? pdf : bsdf->pdf_mis_infinite(wo, dir); }
};

// What trace_path asks of a strategy. Both calls are const and thread-safe.
//   direct(scene, si, bsdf, prev, sampler, rays): light arriving at the non-delta vertex si
//     (its BSDF bsdf, reached from prev) by the strategy's techniques, already MIS-weighted
//     against BSDF sampling, WITHOUT the path throughput: L += β · direct(...). *rays
//     counts the rays it traced; its random numbers come from sampler.
//   emission_weight(scene, prev, light_index, dir, p_light, n_light): the weight BSDF
//     sampling keeps for emission of light `light_index` found by the ray that left prev
//     along the unit direction dir, hitting it at p_light with unit geometric normal
//     n_light (infinite lights: p_light, n_light unused).
//   light_weight(scene, si, bsdf, prev, light_index, ls): the weight direct() gives its light sample
//     ls (chosen with probability pmf) at si when ls is visible. For the path that ends
//     with the segment si → ls, light_weight + emission_weight (at PrevVertex::after_sample
//     for that direction) = 1 — tests/transport/test_mis_weights.cpp checks it
//     deterministically at every vertex kind.
template <class S>
concept LightTransportStrategy =
    requires(const S& s, const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
             const PrevVertex& prev, PathSampler& sampler, uint64_t* rays, int light_index, glm::vec3 v,
             const LightSample& ls) {
      { s.direct(scene, si, bsdf, prev, sampler, rays) } -> std::same_as<glm::vec3>;
      { s.emission_weight(scene, prev, light_index, v, v, v) } -> std::same_as<float>;
      { s.light_weight(scene, si, bsdf, prev, light_index, ls) } -> std::same_as<float>;
    };

}  // namespace glint
