// `glint ndf`: renders a footprint's filtered slope density P̄ over a window of slope space
// (the kind of picture in Yan et al. 2014), to EXR and a colour-mapped PNG.
#include "commands.h"
#include "output_path.h"
#include "paths.h"
#include "progress.h"

#include <glint/core/error.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_image.h>

#include <tbb/task_arena.h>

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
  NdfMode mode = NdfMode::Rough;
  if (parse_ndf_mode(s, &mode)) return mode;
  throw Error("--mode: unknown mode '" + s + "' (rough, conservative, smooth, brute)");
}

// Flags to a query mode: α = 0 selects the smooth solve for rough/conservative.
NdfMode resolve_mode(const NdfOptions& o, glm::dvec2 alpha) {
  NdfMode mode = parse_mode(o.mode);
  bool smooth = !(alpha.x > 0.0 && alpha.y > 0.0);
  if (smooth && (mode == NdfMode::Rough || mode == NdfMode::Conservative)) mode = NdfMode::Smooth;
  if (!smooth && mode == NdfMode::Smooth)
    throw Error("--mode smooth needs --alpha 0 (got " + std::to_string(alpha.x) + ")");
  return mode;
}

void check_options(const NdfOptions& o) {
  if (o.map.empty() == o.generate.empty())
    throw Error("give exactly one of --map FILE or --generate SPEC");
  if (o.size < 1 || o.size > 8192) throw Error("--size " + std::to_string(o.size) + ": must be in [1, 8192]");
  if (!(o.sigma > 0.0) || !std::isfinite(o.sigma)) throw Error("--sigma must be a positive number of texels");
  if (o.alpha.size() > 2) throw Error("--alpha takes one or two values");
  for (double a : o.alpha)
    if (!(a >= 0.0) || a > 10.0) throw Error("--alpha " + std::to_string(a) + ": must be in [0, 10]");
  if (o.window < 0.0 || !std::isfinite(o.window)) throw Error("--window must be >= 0");
  if (!std::isfinite(o.dhalf) || std::abs(o.dhalf) > 1.0) throw Error("--dhalf must be in [-1, 1]");
}

void run_ndf(const NdfOptions& o) {
  check_options(o);
  check_output_path(o.output, ".exr", "-o");
  glm::dvec2 alpha(o.alpha[0], o.alpha.size() == 2 ? o.alpha[1] : o.alpha[0]);
  const NdfMode mode = resolve_mode(o, alpha);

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

  NdfImageSettings settings;
  settings.uv = {o.uv[0], o.uv[1]};
  settings.sigma = o.sigma;
  settings.alpha = alpha;
  settings.mode = mode;
  settings.dhalf = o.dhalf;
  settings.size = o.size;
  settings.window = o.window;
  settings.window_centre = {o.window_centre[0], o.window_centre[1]};
  settings.seed = o.seed;
  Progress progress("ndf", uint64_t(o.size));
  const NdfImage ndf = render_ndf_image(map, tree, settings, [&] { progress.advance(); });
  progress.finish();
  const glm::dvec2 centre = ndf.centre;
  const double half = ndf.half;

  std::map<std::string, std::string> meta = {
      {"glint:map", source}, {"glint:mode", to_string(mode)},
      {"glint:uv", std::to_string(o.uv[0]) + " " + std::to_string(o.uv[1])},
      {"glint:sigma_texels", std::to_string(o.sigma)},
      {"glint:dhalf_per_texel", std::to_string(o.dhalf)},
      {"glint:alpha", std::to_string(alpha.x) + " " + std::to_string(alpha.y)},
      {"glint:window", std::to_string(centre.x) + " " + std::to_string(centre.y) + " +- " +
                           std::to_string(half)}};
  write_exr(o.output, ndf.image, meta);
  std::string png_path = replace_extension(o.output, ".png");
  write_png_raw(png_path, ndf_preview(ndf.image, ndf.peak, o.log_scale));

  const double queries = double(o.size) * o.size;
  const double query_seconds = ndf.query_seconds;
  std::printf("map %s (%dx%d): load %.2f s, tree %.3f s (%.1f MiB, %.1f%% of the slope map)\n",
              source.c_str(), map.width(), map.height(),
              std::chrono::duration<double>(t1 - t0).count(), tree.build_seconds(),
              double(tree.bytes()) / (1 << 20), 100.0 * double(tree.bytes()) / double(map.bytes()));
  std::printf("footprint uv (%.4f, %.4f), sigma %.2f texels (%.0f cells in it%s), alpha (%g, %g), mode %s\n",
              o.uv[0], o.uv[1], o.sigma, ndf.cell_count, ndf.clamped ? ", clamped to 1 texel" : "",
              alpha.x, alpha.y, to_string(mode));
  std::printf("window: slopes (%.4f, %.4f) +- %.4f, %dx%d queries\n", centre.x, centre.y, half, o.size, o.size);
  std::printf("integral of P-bar over the window: %.6f\n", ndf.integral);
  std::printf("query: %.3f s total, %.2f us per query per thread (%.0f queries/s), "
              "nodes %.1f, triangles tested %.1f, integrated %.1f per query\n",
              query_seconds, 1e6 * query_seconds / queries * double(tbb::this_task_arena::max_concurrency()),
              queries / query_seconds, double(ndf.nodes_visited) / queries, double(ndf.triangles_tested) / queries,
              double(ndf.triangles_integrated) / queries);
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
