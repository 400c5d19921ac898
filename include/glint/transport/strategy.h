// glint/transport/strategy.h — how light reaches a path vertex: the light-transport
// strategy interface of the path tracer (DESIGN §7).
//
// The core loop (path_tracer.h) is a template over a Strategy, so strategies are chosen
// once per render and inlined — no virtual call per vertex. A Strategy provides:
//
//   // Light arriving at vertex v by the strategy's own techniques (next event estimation,
//   // glint NEE, SNEE …), already MIS-weighted against BSDF sampling, WITHOUT the path
//   // throughput: L += β · direct(...). *rays counts the rays it traced.
//   glm::vec3 direct(const Scene&, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
//                    const PrevVertex& prev, PathSampler& sampler, uint64_t* rays) const;
//   (prev: the vertex the ray to si came from — the camera at the first hit —, which glint
//   materials need for the half vector's change over the footprint)
//
//   // The MIS weight the BSDF-sampling technique keeps for emission it found: the ray
//   // left `prev` (sampled with solid-angle density prev.bsdf_pdf, not a delta lobe) and
//   // hit light `light_index` at p_light with unit geometric normal n_light (infinite
//   // lights: p_light/n_light unused) travelling along the unit direction dir.
//   float emission_weight(const Scene&, const PrevVertex& prev, int light_index,
//                         glm::vec3 dir, glm::vec3 p_light, glm::vec3 n_light) const;
//
// For every path the weights of all techniques that can produce it must sum to 1: that is
// each strategy's contract, checked by the MIS agreement tests (tests/transport).
#pragma once

#include <glint/core/math.h>
#include <glint/render/glint_bsdf.h>

namespace glint {

// The vertex a BSDF-sampled ray left from.
struct PrevVertex {
  glm::vec3 p{0.0f};        // shading point (the camera position for camera rays)
  float bsdf_pdf = 0.0f;    // solid-angle density of the sampled direction
  bool is_delta = true;     // sampled a Dirac lobe (or the camera): emission weight 1
  // A glint vertex: its MIS density costs an NDF query, computed only when asked
  // (pdf_towards) from the vertex's BSDF, which the path tracer keeps alive meanwhile.
  const GlintBsdf* glint = nullptr;
  glm::vec3 wo{0.0f};
  bool is_camera = false;   // the camera: the ray is a camera ray, its hit the first

  // The density MIS weights use for the direction `dir` (unit) sampled at this vertex.
  float pdf_towards(glm::vec3 dir) const { return glint ? glint->pdf_mis(wo, dir) : bsdf_pdf; }
  // The same towards an infinite emitter (a glint vertex: its query-free stand-in,
  // GlintBsdf::pdf_mis_infinite).
  float pdf_towards_infinite(glm::vec3 dir) const {
    return glint ? glint->pdf_mis_infinite(wo, dir) : bsdf_pdf;
  }
};

enum class MisHeuristic { Balance, Power };

// Which techniques the standard strategy combines: both with MIS (the default), or one
// alone — light sampling only (BSDF-sampled rays count no emission from lights NEE can
// sample) or BSDF sampling only (NEE only for delta lights, which BSDF rays never hit).
enum class DirectMode { Mis, LightOnly, BsdfOnly };

}  // namespace glint
