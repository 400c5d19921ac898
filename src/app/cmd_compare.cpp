// `glint compare`: error measures of images against a reference, as a table or JSON.
#include "commands.h"

#include <glint/core/error.h>
#include <glint/io/image.h>
#include "image/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace glint::app {
namespace {

struct CompareOptions {
  std::vector<std::string> files;
  std::string ref;
  std::vector<std::string> ref_halves;  // A B: the reference is their mean (image_compare.h)
  std::vector<int> crop;
  bool json = false;
};

CompareInput load(const std::string& path) {
  CompareInput in;
  in.name = path;
  ImageFileInfo info;
  in.image = read_image(path, &info);
  in.metadata = std::move(info.metadata);
  return in;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string json_stats(const ChannelStats& s) {
  return "{\"mean\": " + json_number(s.mean) + ", \"mean_ref\": " + json_number(s.mean_ref) +
         ", \"rmse\": " + json_number(s.rmse) + ", \"rel_mse\": " + json_number(s.rel_mse) +
         ", \"max_abs\": " + json_number(s.max_abs) + ", \"rmse_corrected\": " + json_number(s.rmse_corrected) +
         ", \"rel_mse_corrected\": " + json_number(s.rel_mse_corrected) +
         ", \"ref_noise_rms\": " + json_number(s.ref_noise_rms) + ", \"count\": " + std::to_string(s.count) +
         ", \"nonfinite\": " + std::to_string(s.nonfinite) +
         ", \"nonfinite_ref\": " + std::to_string(s.nonfinite_ref) + "}";
}

// One object: {"ref", "rel_mse_epsilon", "crop", "images": [{"file", size, "channels": {...},
// "overall": {...}}]}.
void print_json(const std::string& ref, const std::vector<std::string>& files,
                const std::vector<ImageStats>& stats, const std::optional<PixelWindow>& crop) {
  std::printf("{\"ref\": %s, \"rel_mse_epsilon\": %s, \"crop\": %s, \"images\": [", json_string(ref).c_str(),
              json_number(rel_mse_epsilon).c_str(),
              crop ? ("[" + std::to_string(crop->x) + ", " + std::to_string(crop->y) + ", " +
                      std::to_string(crop->w) + ", " + std::to_string(crop->h) + "]").c_str()
                   : "null");
  for (size_t i = 0; i < files.size(); ++i) {
    const ImageStats& s = stats[i];
    const auto names = channel_names(s.channels);
    std::printf("%s\n  {\"file\": %s, \"width\": %d, \"height\": %d, \"channels\": {", i ? "," : "",
                json_string(files[i]).c_str(), s.width, s.height);
    for (size_t c = 0; c < s.channel.size(); ++c)
      std::printf("%s\n    %s: %s", c ? "," : "", json_string(names[c]).c_str(), json_stats(s.channel[c]).c_str());
    std::printf("},\n    \"overall\": %s}", json_stats(s.overall).c_str());
  }
  std::printf("\n]}\n");
}

void row(const char* label, int label_width, const ChannelStats& s, bool with_ref_mean, bool corrected) {
  std::printf("%-*s %11.6g", label_width, label, s.mean);
  if (with_ref_mean) std::printf(" %11.6g", s.mean_ref);
  std::printf(" %11.4e %11.4e", s.rmse, s.rel_mse);
  if (corrected) std::printf(" %11.4e %11.4e", s.rmse_corrected, s.rel_mse_corrected);
  std::printf(" %11.4e %11lld %11lld\n", s.max_abs, static_cast<long long>(s.nonfinite),
              static_cast<long long>(s.nonfinite_ref));
}

// The reference of --ref-halves: the halves' mean, placed on the film as they are (they
// must cover the same window), and their variance estimate.
struct HalvesInput {
  CompareInput mean;
  Image variance;
};
HalvesInput load_halves(const std::string& path_a, const std::string& path_b) {
  const CompareInput a = load(path_a), b = load(path_b);
  const FilmPlacement pa = film_placement(a.image, a.metadata, a.name, true);
  const FilmPlacement pb = film_placement(b.image, b.metadata, b.name, true);
  if (pa.has_crop != pb.has_crop || (pa.has_crop && pa.crop != pb.crop))
    throw Error("reference halves " + path_a + " and " + path_b + " cover different windows of the film");
  HalvesReference h = reference_from_halves(a.image, b.image, path_a, path_b);
  HalvesInput in;
  in.mean.name = "mean of " + path_a + " and " + path_b;
  in.mean.image = std::move(h.mean);
  in.mean.metadata = a.metadata;
  in.variance = std::move(h.variance);
  return in;
}

void run_compare(const CompareOptions& o) {
  const bool halves = !o.ref_halves.empty();
  if (halves && !o.ref.empty()) throw Error("give either --ref or --ref-halves, not both");
  const bool ref_mode = !o.ref.empty() || halves;
  if (!ref_mode && o.files.size() != 2)
    throw Error("give two images (A B, B the reference) or --ref R and one or more images; got " +
                std::to_string(o.files.size()) + " image" + (o.files.size() == 1 ? "" : "s"));
  if (ref_mode && o.files.empty()) throw Error("--ref: give one or more images to compare with it");
  std::optional<PixelWindow> crop;
  if (!o.crop.empty()) crop = PixelWindow{o.crop[0], o.crop[1], o.crop[2], o.crop[3]};

  std::vector<std::string> files = ref_mode ? o.files : std::vector<std::string>{o.files[0]};
  HalvesInput ref;
  if (halves) ref = load_halves(o.ref_halves[0], o.ref_halves[1]);
  else ref.mean = load(ref_mode ? o.ref : o.files[1]);
  const std::string ref_path = ref.mean.name;
  std::vector<ImageStats> stats;
  for (const std::string& f : files)
    stats.push_back(compare_inputs(load(f), ref.mean, crop, halves ? &ref.variance : nullptr));

  if (o.json) return print_json(ref_path, files, stats, crop);

  const ImageStats& s0 = stats.front();
  std::printf("reference %s: %dx%d%s, %d channel%s; relMSE = mean((A-B)^2 / (B^2 + %g))\n",
              ref_path.c_str(), s0.width, s0.height, crop ? (" window " + to_string(*crop)).c_str() : "",
              s0.channels, s0.channels == 1 ? "" : "s", rel_mse_epsilon);
  if (!ref_mode) {
    std::printf("A = %s, B = %s (reference)\n", files[0].c_str(), ref_path.c_str());
    std::printf("%-8s %11s %11s %11s %11s %11s %11s %11s\n", "channel", "mean A", "mean B", "RMSE", "relMSE",
                "max|A-B|", "NaN/Inf A", "NaN/Inf B");
    const auto names = channel_names(s0.channels);
    for (size_t c = 0; c < s0.channel.size(); ++c) row(names[c].c_str(), 8, s0.channel[c], true, false);
    row("overall", 8, s0.overall, true, false);
    return;
  }
  int width = 5;
  for (const std::string& f : files) width = std::max(width, int(f.size()));
  std::printf("mean of the reference: %.6g (all channels); NaN/Inf counts are pixels\n",
              stats.front().overall.mean_ref);
  if (halves)
    std::printf("the reference's own RMS noise, (A-B)^2/4 per value: %.4e; \"corrected\" subtracts it "
                "from the squared errors\n",
                stats.front().overall.ref_noise_rms);
  std::printf("%-*s %11s %11s %11s", width, "image", "mean", "RMSE", "relMSE");
  if (halves) std::printf(" %11s %11s", "RMSE corr.", "relMSE corr.");
  std::printf(" %11s %11s %11s\n", "max|A-R|", "NaN/Inf", "ref NaN/Inf");
  for (size_t i = 0; i < files.size(); ++i) row(files[i].c_str(), width, stats[i].overall, false, halves);
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto opts = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Error of images against a reference: means, RMSE, relMSE, max difference, NaN/Inf counts");
  cmd->add_option("images", opts->files,
                  "A B (B is the reference), or with --ref: the images to compare with it");
  cmd->add_option("--ref", opts->ref, "Reference image; one table row per image");
  cmd->add_option("--ref-halves", opts->ref_halves,
                  "A B: two independent renders of the reference (equal spp, different seeds); the "
                  "reference is their mean, and the corrected measures subtract its own noise, "
                  "(A-B)^2/4 per value")
      ->expected(2)
      ->allow_extra_args(false);
  cmd->add_option("--crop", opts->crop, "Compare only the film window X Y W H")
      ->expected(4)
      ->allow_extra_args(false);  // not greedy: images may follow
  cmd->add_flag("--json", opts->json, "Print one JSON object instead of a table");
  cmd->footer("relMSE = mean((A-B)^2 / (B^2 + 0.01)); pixels with NaN/Inf in either image are left out of "
              "every measure and counted. Images carrying glint:crop must cover the same window; --crop "
              "is in film pixels.");
  cmd->callback([opts]() { run_compare(*opts); });
}

}  // namespace glint::app
