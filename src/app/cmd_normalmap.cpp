// `glint normalmap`: generate a procedural normal map, write it as EXR (and optionally a
// PNG preview), print one summary line.
#include "commands.h"
#include "output_path.h"

#include <glint/core/error.h>
#include <glint/core/memory_limit.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/normal_map_tools.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace glint::app {
namespace {

struct NormalmapOptions {
  std::string kind;
  int size = 1024;
  uint64_t seed = 1;
  double strength = 0;
  double feature = 0;
  int count = 0;
  std::string output;
  std::string png;
};

void run(const NormalmapOptions& o, const CLI::App& cmd) {
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  // <= 0 means "default" in GeneratorSpec: a negative flag is a mistake, not a request.
  if (o.strength < 0 || !std::isfinite(o.strength))
    throw Error("--strength must be a number >= 0 (0 = the kind's default), got " + num(o.strength));
  if (o.feature < 0 || !std::isfinite(o.feature))
    throw Error("--feature must be a number >= 0 (0 = the kind's default), got " + num(o.feature));
  if (o.count < 0) throw Error("--count must be >= 0 (0 = default), got " + std::to_string(o.count));

  // The positional argument is a kind, or a whole spec that the flags then override.
  GeneratorSpec spec;
  if (o.kind.find(':') != std::string::npos) {
    spec = parse_generator_spec(o.kind);
    if (cmd.count("--size")) spec.size = o.size;
    if (cmd.count("--seed")) spec.seed = o.seed;
    if (cmd.count("--strength")) spec.strength = o.strength;
    if (cmd.count("--feature")) spec.feature = o.feature;
    if (cmd.count("--count")) spec.count = o.count;
  } else {
    spec.kind = parse_normal_map_kind(o.kind);
    spec.size = o.size;
    spec.seed = o.seed;
    spec.strength = o.strength;
    spec.feature = o.feature;
    spec.count = o.count;
  }
  const std::string canonical = to_string(spec);  // validates before any work
  check_output_path(o.output, ".exr", "-o");
  if (!o.png.empty()) check_output_path(o.png, ".png", "--png");

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  // The slopes (8 bytes a texel) and the EXR writer's float normals (12).
  ensure_memory_fits(double(spec.size) * double(spec.size) * 20.0,
                     "a " + std::to_string(spec.size) + "x" + std::to_string(spec.size) + " normal map and its EXR");
  const NormalMap map = generate_normal_map(spec);
  const auto t1 = Clock::now();
  write_normal_map_exr(o.output, map);
  if (!o.png.empty()) {
    try {
      write_png_raw(o.png, normal_colours(map));
    } catch (const Error&) {
      std::error_code ec;
      std::filesystem::remove(o.output, ec);  // all outputs or none
      throw;
    }
  }
  const auto t2 = Clock::now();

  const SlopeStats stats = slope_stats(map);
  const double gen_s = std::chrono::duration<double>(t1 - t0).count();
  const double write_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf("%s: %dx%d, generated in %.3f s, written in %.3f s, mean |slope| %.4f, "
              "max |slope| %.4f -> %s%s%s\n",
              canonical.c_str(), map.width(), map.height(), gen_s, write_s,
              stats.sum / double(map.texel_count()), stats.max, o.output.c_str(),
              o.png.empty() ? "" : ", ", o.png.c_str());
}

}  // namespace

void add_normalmap_command(CLI::App& app) {
  auto opts = std::make_shared<NormalmapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "normalmap", "Generate a procedural tangent-space normal map (tiling, seeded) as EXR");
  cmd->add_option("kind", opts->kind,
                  "scratches, brushed, flakes, bumps, waves or flat; or a full spec "
                  "kind:size[:seed=S:strength=X:feature=X:count=N] (flags override it)")
      ->required();
  cmd->add_option("--size", opts->size, "Width and height in texels, 1..16384")
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Random seed (same seed, same map on any machine)")
      ->capture_default_str();
  cmd->add_option("--strength", opts->strength,
                  "Slope scale: groove slope (scratches), RMS slope (brushed, bumps, waves), "
                  "slope std. dev. (flakes); 0 = the kind's default")
;
  cmd->add_option("--feature", opts->feature,
                  "Feature size in texels: groove width, correlation length along x, flake "
                  "cell, bump period, peak wavelength; 0 = the kind's default");
  cmd->add_option("--count", opts->count, "Scratches: number of segments; 0 = 2 x size");
  cmd->add_option("-o,--output", opts->output, "Output EXR (float RGB unit normals), written atomically")
      ->required();
  cmd->add_option("--png", opts->png, "Also write an 8-bit PNG preview, colour = (n + 1) / 2");
  cmd->callback([opts, cmd] { run(*opts, *cmd); });
}

}  // namespace glint::app
