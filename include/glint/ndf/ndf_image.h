// glint/ndf/ndf_image.h — a picture of one footprint's filtered slope density P̄ over a
// square window of half-vector slopes (the kind of picture in Yan et al. 2014).
//
// Pixel (x, y) of a size × size image holds P̄ at the half-vector slope
//   centre + half · (2 (x + 0.5) / size − 1, 1 − 2 (y + 0.5) / size)
// (row 0 at the top = largest slope y). Rows are evaluated in parallel (oneTBB); the
// residual estimator's uniforms of row y come from Rng(seed, y), so the image does not
// depend on the thread count.
#pragma once

#include <glint/io/image.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/normal_map.h>
#include <glint/ndf/slope_tree.h>

#include <cstdint>
#include <functional>

namespace glint {

struct NdfImageSettings {
  glm::dvec2 uv{0.5};        // footprint centre in texture space
  double sigma = 8.0;        // footprint standard deviation in texels
  glm::dvec2 alpha{0.005};   // GGX roughness; (0, 0) with NdfMode::Smooth
  NdfMode mode = NdfMode::Rough;
  // Half-vector slope change per texel across the footprint (Eq. 24, isotropic): what a
  // camera and light at finite distance produce. It spreads the Dirac peaks of flat
  // regions (α = 0).
  double dhalf = 0.0;
  int size = 512;                    // pixels per side
  double window = 0.0;               // half-width of the slope window; 0 = fit the footprint
  glm::dvec2 window_centre{0.0};     // centre of the window (with window > 0)
  uint64_t seed = 1;                 // of the residual estimator's random numbers
};

struct NdfImage {
  Image image;                 // size × size, 1 channel: P̄
  glm::dvec2 centre{0.0};      // of the slope window actually used
  double half = 0.0;           // its half-width
  double cell_count = 0.0;     // cells in the footprint (FootprintKernel::cell_count)
  bool clamped = false;        // footprint clamped to 1 texel (FootprintKernel::was_clamped)
  double integral = 0.0;       // ∫ P̄ over the window (pixel sum × pixel area)
  float peak = 0.0f;           // largest pixel
  uint64_t nodes_visited = 0, triangles_tested = 0, triangles_integrated = 0;  // summed NdfStats
  double query_seconds = 0.0;  // wall time of the queries
};

// Evaluates the image. `row_done`, if set, is called (from worker threads) after each row.
NdfImage render_ndf_image(const NormalMap& map, const SlopeTree& tree, const NdfImageSettings& settings,
                          const std::function<void()>& row_done = {});

// A colour-mapped RGB preview of P̄ (a perceptual black-violet-orange-yellow-white map):
// sqrt(P̄ / peak), or with log_scale four decades below the peak.
Image ndf_preview(const Image& ndf, float peak, bool log_scale);

}  // namespace glint
