// `glint merge`: combines renders of one film (different seeds and/or crops) into one EXR.
#include "commands.h"
#include "output_path.h"
#include "paths.h"

#include <glint/core/error.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include "image/merge.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace glint::app {
namespace {

struct MergeCliOptions {
  std::vector<std::string> inputs;
  std::string output;
  bool no_png = false;
  bool allow_holes = false;
  bool equal_weights = false;
  bool allow_interrupted = false;
  float exposure = 0.0f;
};

void run_merge(const MergeCliOptions& o) {
  if (o.inputs.empty()) throw Error("merge: give one or more input images");
  check_output_path(o.output, ".exr", "-o");
  std::vector<MergeInput> inputs;
  for (const std::string& path : o.inputs) {
    if (path == o.output) throw Error("-o " + o.output + " is also an input; write the merge to a new file");
    MergeInput in;
    in.name = path;
    ImageFileInfo info;
    in.image = read_image(path, &info);
    in.metadata = std::move(info.metadata);
    inputs.push_back(std::move(in));
  }
  MergeOptions mo;
  mo.allow_holes = o.allow_holes;
  mo.equal_weights = o.equal_weights;
  mo.allow_interrupted = o.allow_interrupted;
  const MergeResult r = merge_images(inputs, mo);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "glint: warning: %s\n", w.c_str());

  write_exr(o.output, r.image, r.metadata);
  std::string png;
  if (!o.no_png) {
    png = replace_extension(o.output, ".png");
    write_png_preview(png, r.image, o.exposure);
  }
  std::printf("merged %zu images: window %s of the %dx%d film, spp per pixel %lld", inputs.size(),
              to_string(r.window).c_str(), r.film_w, r.film_h, static_cast<long long>(r.min_spp));
  if (r.max_spp != r.min_spp) std::printf(" to %lld", static_cast<long long>(r.max_spp));
  std::printf("%s\n", o.equal_weights ? " (equal weights)" : "");
  std::printf("wrote %s%s%s\n", o.output.c_str(), png.empty() ? "" : " and ", png.c_str());
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto opts = std::make_shared<MergeCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Merge renders of one film (different seeds and/or crop windows) into one image, "
               "each pixel the spp-weighted mean of the inputs covering it");
  cmd->add_option("inputs", opts->inputs, "EXRs written by glint render (glint:spp, glint:seed, glint:crop)")
      ->required();
  cmd->add_option("-o,--output", opts->output, "Output EXR (a PNG preview is written beside it)")->required();
  cmd->add_flag("--no-png", opts->no_png, "Do not write the PNG preview");
  cmd->add_option("--exposure", opts->exposure, "PNG preview exposure in stops")->capture_default_str();
  cmd->add_flag("--allow-holes", opts->allow_holes,
                "Fill pixels of the merged window that no input covers with 0 (a warning) instead of failing");
  cmd->add_flag("--equal-weights", opts->equal_weights,
                "Weigh every input 1 and accept EXRs without glint:spp/glint:seed (not written by glint)");
  cmd->add_flag("--allow-interrupted", opts->allow_interrupted,
                "Accept renders stopped before their spp (glint:interrupted; checkpoints) instead of failing");
  cmd->callback([opts]() { run_merge(*opts); });
}

}  // namespace glint::app
