// `glint ndf`: renders a footprint's filtered slope density P̄ over a window of slope space
// (the kind of picture in Yan et al. 2014), to EXR and a colour-mapped PNG.
#include "commands.h"
#include "paths.h"
#include "progress.h"

#include <glint/core/error.h>
#include <glint/core/rng.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_query.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

namespace glint::app {
namespace {

struct NdfOptions {
  std::string map;
  std::string generate;
  bool green_down = false;
  std::vector<double> uv{0.5, 0.5};
  double sigma = 8.0;
  std::vector<double> alpha{0.005};
  std::string mode = "rough";
  int size = 512;
  double window = 0.0;
  double dhalf = 0.0;
  std::vector<double> window_centre{0.0, 0.0};
  uint64_t seed = 1;
  bool log_scale = false;
  std::string output = "out/ndf.exr";
  std::string cache = "normalmaps/cache";
};

NdfMode parse_mode(const std::string& s) {
  if (s == "rough") return NdfMode::Rough;
  if (s == "conservative") return NdfMode::Conservative;
  if (s == "smooth") return NdfMode::Smooth;
  if (s == "brute") return NdfMode::BruteForce;
  throw Error("--mode: unknown mode '" + s + "' (rough, conservative, smooth, brute)");
}

// A perceptual dark-to-bright colour map (black, violet, red-orange, yellow, white).
glm::vec3 colour_map(float x) {
  static const glm::vec3 stops[] = {{0.0f, 0.0f, 0.02f}, {0.32f, 0.06f, 0.45f},
                                    {0.85f, 0.25f, 0.2f}, {0.99f, 0.75f, 0.1f},
                                    {1.0f, 1.0f, 0.92f}};
  x = std::clamp(x, 0.0f, 1.0f) * 4.0f;
  int i = std::min(int(x), 3);
  return glm::mix(stops[i], stops[i + 1], x - float(i));
}

void run_ndf(const NdfOptions& o) {
  if (o.map.empty() == o.generate.empty())
    throw Error("give exactly one of --map FILE or --generate SPEC");
  if (o.size < 1 || o.size > 8192) throw Error("--size " + std::to_string(o.size) + ": must be in [1, 8192]");
  if (!(o.sigma > 0.0) || !std::isfinite(o.sigma)) throw Error("--sigma must be a positive number of texels");
  if (o.alpha.size() > 2) throw Error("--alpha takes one or two values");
  for (double a : o.alpha)
    if (!(a >= 0.0) || a > 10.0) throw Error("--alpha " + std::to_string(a) + ": must be in [0, 10]");
  if (o.window < 0.0 || !std::isfinite(o.window)) throw Error("--window must be >= 0");
  if (!std::isfinite(o.dhalf) || std::abs(o.dhalf) > 1.0) throw Error("--dhalf must be in [-1, 1]");
  NdfMode mode = parse_mode(o.mode);
  glm::dvec2 alpha(o.alpha[0], o.alpha.size() == 2 ? o.alpha[1] : o.alpha[0]);
  bool smooth = !(alpha.x > 0.0 && alpha.y > 0.0);
  if (smooth && (mode == NdfMode::Rough || mode == NdfMode::Conservative)) mode = NdfMode::Smooth;
  if (!smooth && mode == NdfMode::Smooth)
    throw Error("--mode smooth needs --alpha 0 (got " + std::to_string(alpha.x) + ")");

  auto t0 = std::chrono::steady_clock::now();
  NormalMap map;
  std::string source;
  if (!o.map.empty()) {
    NormalMapLoadOptions lo;
    lo.green_down = o.green_down;
    map = NormalMap::load(o.map, lo);
    source = o.map;
  } else {
    GeneratorSpec spec = parse_generator_spec(o.generate);
    map = cached_normal_map(spec, o.cache);
    source = to_string(spec);
  }
  auto t1 = std::chrono::steady_clock::now();
  SlopeTree tree(map);

  NdfQuery q;
  q.footprint = Footprint::isotropic_texels({o.uv[0], o.uv[1]}, o.sigma, map.width(), map.height());
  q.alpha = alpha;
  q.mode = mode;
  // Half-vector variation over the footprint (Eq. 24), given per texel: what a camera and
  // light at finite distance produce. It spreads the Dirac peaks of flat regions (α = 0).
  q.dhalf_duv = glm::dmat2(o.dhalf * map.width(), 0.0, 0.0, o.dhalf * map.height());
  FootprintKernel kernel(q.footprint, map.width(), map.height());

  // Window: centred on the footprint's mean slope unless given, wide enough for its slopes.
  glm::dvec2 centre(o.window_centre[0], o.window_centre[1]);
  double half = o.window;
  if (half == 0.0) {
    glm::dvec2 lo(1e30), hi(-1e30);
    for (int64_t j = kernel.cell_lo().y; j <= kernel.cell_hi().y; ++j)
      for (int64_t i = kernel.cell_lo().x; i <= kernel.cell_hi().x; ++i) {
        glm::dvec2 s(map.slope(int(i % map.width()), int(j % map.height())));
        lo = glm::min(lo, s);
        hi = glm::max(hi, s);
      }
    centre = 0.5 * (lo + hi);
    half = 0.5 * std::max(hi.x - lo.x, hi.y - lo.y) * 1.1 + 4.0 * std::max(alpha.x, alpha.y) + 1e-3;
  }

  Image img;
  img.width = img.height = o.size;
  img.channels = 1;
  img.pixels.assign(size_t(o.size) * o.size, 0.0f);
  std::atomic<uint64_t> nodes{0}, tested{0}, integrated{0};
  auto t2 = std::chrono::steady_clock::now();
  Progress progress("ndf", uint64_t(o.size));
  tbb::parallel_for(tbb::blocked_range<int>(0, o.size), [&](const tbb::blocked_range<int>& r) {
    uint64_t n = 0, t = 0, ig = 0;
    for (int y = r.begin(); y < r.end(); ++y) {
      Rng rng(o.seed, uint64_t(y));
      for (int x = 0; x < o.size; ++x) {
        NdfQuery pq = q;
        // Row 0 at the top = largest slope y.
        pq.half_slope = centre + half * glm::dvec2(2.0 * (x + 0.5) / o.size - 1.0,
                                                   1.0 - 2.0 * (y + 0.5) / o.size);
        pq.residual_u = {rng.next_double(), rng.next_double(), rng.next_double()};
        NdfResult res = evaluate_ndf(tree, kernel, pq);
        img.pixels[size_t(y) * o.size + x] = float(res.value);
        n += res.stats.nodes_visited;
        t += res.stats.triangles_tested;
        ig += res.stats.triangles_integrated;
      }
      progress.advance();
    }
    nodes += n;
    tested += t;
    integrated += ig;
  });
  progress.finish();
  auto t3 = std::chrono::steady_clock::now();

  double pixel_area = sqr(2.0 * half / o.size), integral = 0.0;
  float peak = 0.0f;
  for (float v : img.pixels) {
    integral += double(v) * pixel_area;
    peak = std::max(peak, v);
  }
  double queries = double(o.size) * o.size;
  double query_seconds = std::chrono::duration<double>(t3 - t2).count();

  std::map<std::string, std::string> meta = {
      {"glint:map", source}, {"glint:mode", to_string(mode)},
      {"glint:uv", std::to_string(o.uv[0]) + " " + std::to_string(o.uv[1])},
      {"glint:sigma_texels", std::to_string(o.sigma)},
      {"glint:dhalf_per_texel", std::to_string(o.dhalf)},
      {"glint:alpha", std::to_string(alpha.x) + " " + std::to_string(alpha.y)},
      {"glint:window", std::to_string(centre.x) + " " + std::to_string(centre.y) + " +- " +
                           std::to_string(half)}};
  write_exr(o.output, img, meta);
  Image png;
  png.width = png.height = o.size;
  png.channels = 3;
  png.pixels.resize(size_t(o.size) * o.size * 3);
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    float v = peak > 0 ? img.pixels[i] / peak : 0.0f;
    if (o.log_scale) v = img.pixels[i] > 0 ? std::max(0.0f, 1.0f + std::log10(v) / 4.0f) : 0.0f;
    glm::vec3 c = colour_map(o.log_scale ? v : std::sqrt(v));
    for (int ch = 0; ch < 3; ++ch) png.pixels[i * 3 + ch] = c[ch];
  }
  std::string png_path = replace_extension(o.output, ".png");
  write_png_raw(png_path, png);

  std::printf("map %s (%dx%d): load %.2f s, tree %.3f s (%.1f MiB, %.1f%% of the slope map)\n",
              source.c_str(), map.width(), map.height(),
              std::chrono::duration<double>(t1 - t0).count(), tree.build_seconds(),
              double(tree.bytes()) / (1 << 20), 100.0 * double(tree.bytes()) / double(map.bytes()));
  std::printf("footprint uv (%.4f, %.4f), sigma %.2f texels (%.0f cells in it%s), alpha (%g, %g), mode %s\n",
              o.uv[0], o.uv[1], o.sigma, kernel.cell_count(), kernel.was_clamped() ? ", clamped to 1 texel" : "",
              alpha.x, alpha.y, to_string(mode));
  std::printf("window: slopes (%.4f, %.4f) +- %.4f, %dx%d queries\n", centre.x, centre.y, half, o.size, o.size);
  std::printf("integral of P-bar over the window: %.6f\n", integral);
  std::printf("query: %.3f s total, %.2f us per query per thread (%.0f queries/s), "
              "nodes %.1f, triangles tested %.1f, integrated %.1f per query\n",
              query_seconds, 1e6 * query_seconds / queries * double(tbb::this_task_arena::max_concurrency()),
              queries / query_seconds, double(nodes) / queries, double(tested) / queries,
              double(integrated) / queries);
  std::printf("wrote %s and %s\n", o.output.c_str(), png_path.c_str());
}

}  // namespace

void add_ndf_command(CLI::App& app) {
  auto opts = std::make_shared<NdfOptions>();
  CLI::App* cmd = app.add_subcommand(
      "ndf", "Render the filtered NDF (P-bar over half-vector slopes) of one footprint");
  cmd->add_option("--map", opts->map, "Tangent-space normal map (PNG/TIFF/JPEG 8/16-bit, or float EXR)");
  cmd->add_option("--generate", opts->generate,
                  "Use a generated map instead, e.g. scratches:2048:seed=3 (cached in --cache)");
  cmd->add_option("--cache", opts->cache, "Directory for generated maps")->capture_default_str();
  cmd->add_flag("--green-down", opts->green_down, "The map stores -y in green (DirectX convention)");
  cmd->add_option("--uv", opts->uv, "Footprint centre in texture space (u v)")->expected(2)->capture_default_str();
  cmd->add_option("--sigma", opts->sigma, "Footprint standard deviation in texels (clamped to >= 1)")
      ->capture_default_str();
  cmd->add_option("--alpha", opts->alpha, "GGX roughness: one value, or two (alpha_u alpha_v); 0 = smooth")
      ->expected(1, 2)->capture_default_str();
  cmd->add_option("--mode", opts->mode, "rough (95% clamp + residual), conservative (99.9% clamp), "
                                        "smooth (alpha = 0), brute (no clamp, no tree)")
      ->capture_default_str();
  cmd->add_option("--size", opts->size, "Image size in pixels (square)")->capture_default_str();
  cmd->add_option("--window", opts->window,
                  "Half-width of the slope window; 0 = fit the footprint's slopes")->capture_default_str();
  cmd->add_option("--window-center", opts->window_centre, "Centre of the slope window (with --window)")
      ->expected(2);
  cmd->add_option("--dhalf", opts->dhalf,
                  "Half-vector slope change per texel across the footprint (Eq. 24); spreads the "
                  "Dirac peaks of flat texels when --alpha 0")->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the residual estimator's random numbers")->capture_default_str();
  cmd->add_flag("--log", opts->log_scale, "Logarithmic colour scale in the PNG (4 decades)");
  cmd->add_option("-o,--output", opts->output, "Output EXR (a colour-mapped PNG is written beside it)")
      ->capture_default_str();
  cmd->callback([opts]() { run_ndf(*opts); });
}

}  // namespace glint::app
