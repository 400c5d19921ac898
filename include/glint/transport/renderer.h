// glint/transport/renderer.h — renders a Scene into a Film: tiles in parallel on oneTBB,
// samples in passes (so progress, --time budgets and Ctrl-C all see every pixel advance
// evenly), deterministic per-pixel sample streams (sampler.h).
#pragma once

#include <glint/render/film.h>
#include <glint/render/scene.h>
#include <glint/snee/caustic_map.h>
#include <glint/scene_io/snee_settings.h>
#include <glint/transport/path_tracer.h>
#include <glint/transport/standard_nee.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>

namespace glint {

struct CropWindow {
  int x = 0, y = 0, width = 0, height = 0;  // width = 0: the whole film
};

struct RenderOptions {
  int64_t spp = 0;             // samples per pixel; 0 = the scene's sample_count
  double time_limit = 0.0;     // seconds; > 0: stop before the budget runs out (spp caps)
  int threads = 0;             // 0 = all hardware threads
  CropWindow crop;
  uint64_t seed = 0;
  DirectMode direct_mode = DirectMode::Mis;
  MisHeuristic heuristic = MisHeuristic::Power;
  int tile_size = 16;
  std::optional<int> max_depth;  // overrides the scene integrator's max_depth
  int64_t pass_spp = 0;        // samples per pixel per pass; 0 = spp/16 (fixed spp) or adaptive (--time)
  // Caustic NEE (transport/caustic_nee.h): the precomputed boxes (caustic_precompute.h),
  // null or empty for none, and the query parameters.
  const CausticMap* caustics = nullptr;
  SneeSettings snee;
  // Polled between pixels: set → stop early and return what was rendered.
  const std::atomic<bool>* cancel = nullptr;
  // A film to continue (a stopped render's, same crop window): each pixel resumes at its
  // own sample count, and since pixel sums add samples in order, the result is
  // bit-identical to an uninterrupted render with the same seed and spp.
  const Film* resume = nullptr;
  // Called between passes (no worker running) with the film so far and the samples every
  // pixel has, at most every checkpoint_interval seconds; passes are kept short enough
  // (by the measured rate) that one is written about that often.
  double checkpoint_interval = 0.0;
  std::function<void(const Film& film, int64_t spp_done)> checkpoint;
  // Called from worker threads (serialize yourself) with the fraction done in [0, 1].
  std::function<void(double fraction)> progress;
};

struct RenderStats {
  int64_t spp = 0;             // samples every pixel received
  double seconds = 0.0;
  uint64_t rays = 0;           // camera + continuation + shadow rays
  uint64_t samples = 0;        // camera samples taken
  bool interrupted = false;    // cancel was set before the target was reached
};

struct RenderResult {
  Film film{0, 0, 0, 0};
  RenderStats stats;
};

// Throws glint::Error for a crop outside the film or absurd options (spp < 0 ...).
RenderResult render(const Scene& scene, const RenderOptions& options);

}  // namespace glint
