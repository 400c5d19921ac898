// src/transport/renderer.cpp — tiles × passes on oneTBB.
#include <glint/transport/renderer.h>

#include <glint/core/error.h>
#include <glint/transport/caustic_nee.h>
#include <glint/transport/glint_nee.h>
#include <glint/transport/standard_nee.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <vector>

namespace glint {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Samples [s0, s1) of every pixel of the tile, added to the film one by one onto the
// pixel's stored sum (pixels that already have some of them, from a resumed film, take
// the rest); returns rays traced. Stops between pixels when cancelled (those pixels keep
// fewer samples).
template <class Strategy>
uint64_t render_tile(const Scene& scene, const Strategy& strategy, const PathSettings& path,
                     const PixelFilter& filter, const SamplerSettings& sampling, const RenderOptions& opt,
                     Film& film, int tx0, int ty0, int tx1, int ty1, int64_t s0, int64_t s1,
                     bool* cancelled) {
  const SensorDesc& sensor = scene.desc().sensor;
  const int film_width = sensor.width;
  uint64_t rays = 0;
  for (int y = ty0; y < ty1; ++y) {
    for (int x = tx0; x < tx1; ++x) {
      if (opt.cancel && opt.cancel->load(std::memory_order_relaxed)) {
        *cancelled = true;
        return rays;
      }
      const int fx = film.x0() + x, fy = film.y0() + y;  // film pixel
      const uint64_t pixel_index = uint64_t(fy) * uint64_t(film_width) + uint64_t(fx);
      const int64_t first = std::max<int64_t>(s0, film.count(x, y));
      if (first >= s1) continue;
      glm::dvec3 sum = film.sum(x, y);
      // The pixel centre's ray, for materials that filter the whole pixel (PixelSample).
      PixelSample pixel;
      pixel.filter_sigma = filter.gaussian_sigma();
      pixel.filter_radius = filter.radius;
      if (pixel.filter_sigma > 0.0f)
        pixel.centre = scene.camera().generate_ray(glm::vec2(float(fx) + 0.5f, float(fy) + 0.5f));
      for (int64_t s = first; s < s1; ++s) {
        PathSampler sampler(opt.seed, pixel_index, uint64_t(s), sampling);
        const glm::vec2 offset = filter.sample(sampler.pixel2d(), [&] { return sampler.next2d(); });
        const glm::vec2 film_pos(static_cast<float>(fx) + 0.5f + offset.x,
                                 static_cast<float>(fy) + 0.5f + offset.y);
        const RayDifferential rd = scene.camera().generate_ray(film_pos);
        pixel.offset = offset;
        const glm::vec3 L = trace_path(scene, strategy, path, rd, sampler, &rays, pixel);
        // A sample that is not finite is dropped as zero (counted): never poison a pixel.
        if (std::isfinite(L.x) && std::isfinite(L.y) && std::isfinite(L.z)) sum += glm::dvec3(L);
      }
      film.set(x, y, sum, static_cast<uint32_t>(s1));
    }
  }
  return rays;
}

struct Tile {
  int x0, y0, x1, y1;
};

// The film's pixels in tiles of tile_size², row by row.
std::vector<Tile> make_tiles(int width, int height, int tile_size) {
  std::vector<Tile> tiles;
  for (int y = 0; y < height; y += tile_size)
    for (int x = 0; x < width; x += tile_size)
      tiles.push_back({x, y, std::min(x + tile_size, width), std::min(y + tile_size, height)});
  return tiles;
}

CropWindow checked_crop(const CropWindow& requested, const SensorDesc& sensor) {
  CropWindow crop = requested;
  if (crop.width == 0 && crop.height == 0) crop = {0, 0, sensor.width, sensor.height};
  if (crop.x < 0 || crop.y < 0 || crop.width <= 0 || crop.height <= 0 ||
      crop.x + crop.width > sensor.width || crop.y + crop.height > sensor.height)
    throw Error("crop window " + std::to_string(crop.x) + " " + std::to_string(crop.y) + " " +
                std::to_string(crop.width) + " " + std::to_string(crop.height) +
                " is not inside the " + std::to_string(sensor.width) + "x" +
                std::to_string(sensor.height) + " film");
  return crop;
}

// How many samples per pixel the next pass takes, `done` of `target` taken so far: about
// 16 passes for a fixed spp (even progress, graceful Ctrl-C); with a time budget, passes
// grow geometrically, never beyond what the time left affords at the measured rate
// (0: the budget is spent).
// With checkpoints, no pass is planned to take longer than their interval (`start`: the
// samples a resumed film began with, not timed here).
int64_t next_pass(const RenderOptions& opt, int64_t target, int64_t start, int64_t done, double elapsed) {
  const int64_t fixed_pass = opt.pass_spp > 0 ? opt.pass_spp : std::max<int64_t>(1, target / 16);
  if (opt.time_limit <= 0.0) {
    int64_t pass = std::min(fixed_pass, target - done);
    if (opt.checkpoint_interval > 0.0 && done > start && elapsed > 0.0) {
      const double seconds_per_spp = elapsed / double(done - start);
      pass = std::min(pass, std::max<int64_t>(1, int64_t(opt.checkpoint_interval / seconds_per_spp)));
    }
    return pass;
  }
  if (done == start) return 1;
  const double seconds_per_spp = elapsed / double(done - start);
  const auto affordable = static_cast<int64_t>((opt.time_limit - elapsed) / (seconds_per_spp * 1.02));
  if (affordable <= 0) return 0;
  return std::min({target - done, affordable, std::max<int64_t>(1, done)});
}

// Renders passes of samples over all tiles until `target` spp, the time budget or a cancel.
template <class Strategy>
void render_passes(const Scene& scene, const Strategy& strategy, const RenderOptions& opt,
                   int64_t target, RenderResult* result) {
  const SensorDesc& sensor = scene.desc().sensor;
  PathSettings path = PathSettings::from_desc(scene.desc().integrator);
  if (opt.max_depth) path.max_depth = *opt.max_depth;
  const PixelFilter filter = PixelFilter::from_desc(sensor);
  const SamplerSettings sampling = SamplerSettings::from_sensor(sensor);
  Film& film = result->film;
  const std::vector<Tile> tiles = make_tiles(film.width(), film.height(), opt.tile_size);

  const int threads = opt.threads > 0 ? opt.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  const auto t0 = Clock::now();
  const double pixels = double(film.width()) * double(film.height());
  std::atomic<uint64_t> rays{0}, pixel_samples_done{0};
  std::atomic<bool> cancelled{false};
  const int64_t start = film.min_count();  // > 0 for a resumed film
  if (opt.resume) {
    uint64_t resumed = 0;
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x) resumed += std::min<uint64_t>(film.count(x, y), uint64_t(target));
    pixel_samples_done.store(resumed);
  }
  int64_t done = start;
  auto last_checkpoint = t0;
  while (done < target && !cancelled.load()) {
    const int64_t pass = next_pass(opt, target, start, done, seconds_since(t0));
    if (pass <= 0) break;
    const int64_t s0 = done, s1 = done + pass;
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 1),
                        [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
          const Tile& t = tiles[i];
          bool tile_cancelled = false;
          const uint64_t n = render_tile(scene, strategy, path, filter, sampling, opt, film,
                                         t.x0, t.y0, t.x1, t.y1, s0, s1, &tile_cancelled);
          rays.fetch_add(n, std::memory_order_relaxed);
          if (tile_cancelled) cancelled.store(true);
          const uint64_t tile_samples =
              uint64_t(t.x1 - t.x0) * uint64_t(t.y1 - t.y0) * uint64_t(s1 - s0);
          const uint64_t ps = pixel_samples_done.fetch_add(tile_samples) + tile_samples;
          if (opt.progress) {
            double frac = double(ps) / (pixels * double(target));
            if (opt.time_limit > 0.0) frac = std::max(frac, seconds_since(t0) / opt.time_limit);
            opt.progress(std::min(frac, 1.0));
          }
        }
      }, tbb::simple_partitioner());
    });
    if (!cancelled.load()) done = s1;
    if (opt.checkpoint && !cancelled.load() && done < target &&
        seconds_since(last_checkpoint) >= opt.checkpoint_interval) {
      opt.checkpoint(film, done);
      last_checkpoint = Clock::now();
    }
  }
  result->stats.seconds = seconds_since(t0);
  result->stats.rays = rays.load();
  result->stats.interrupted = cancelled.load();
}

}  // namespace

RenderResult render(const Scene& scene, const RenderOptions& opt) {
  const SensorDesc& sensor = scene.desc().sensor;
  const CropWindow crop = checked_crop(opt.crop, sensor);
  const bool timed = opt.time_limit > 0.0;
  // With a time budget and no explicit spp, samples are added until the time is up.
  const int64_t spp_target = opt.spp > 0 ? opt.spp : timed ? (int64_t(1) << 40) : sensor.sample_count;
  if (opt.spp < 0) throw Error("spp must be > 0, got " + std::to_string(opt.spp));
  if (opt.time_limit < 0.0 || !std::isfinite(opt.time_limit))
    throw Error("time limit must be ≥ 0 seconds");
  if (opt.tile_size <= 0) throw Error("tile size must be > 0");

  RenderResult result;
  result.film = Film(crop.x, crop.y, crop.width, crop.height);
  if (opt.resume) {
    const Film& r = *opt.resume;
    if (r.x0() != crop.x || r.y0() != crop.y || r.width() != crop.width || r.height() != crop.height)
      throw Error("the film to resume is not the render's window");
    result.film = r;
  }
  // The strategies the scene needs: glint light sampling only where a material renders
  // glints (it defers every other vertex to the standard strategy).
  // Caustic NEE, where the scene has caustic boxes, layered on either.
  const StandardNee standard(opt.direct_mode, opt.heuristic);
  const bool caustics = opt.caustics && !opt.caustics->empty();
  const int max_depth = opt.max_depth ? *opt.max_depth : static_cast<int>(scene.desc().integrator.max_depth);
  if (scene.has_glint_materials()) {
    const GlintNee glint(standard);
    if (caustics)
      render_passes(scene, CausticNee(glint, standard, *opt.caustics, opt.snee, max_depth), opt, spp_target, &result);
    else
      render_passes(scene, glint, opt, spp_target, &result);
  } else if (caustics) {
    render_passes(scene, CausticNee(standard, standard, *opt.caustics, opt.snee, max_depth), opt, spp_target, &result);
  } else {
    render_passes(scene, standard, opt, spp_target, &result);
  }

  result.stats.spp = result.film.min_count();
  uint64_t samples = 0;  // taken by this call: a resumed film's are not counted
  for (int y = 0; y < crop.height; ++y)
    for (int x = 0; x < crop.width; ++x)
      samples += result.film.count(x, y) - (opt.resume ? opt.resume->count(x, y) : 0u);
  result.stats.samples = samples;
  return result;
}

}  // namespace glint
