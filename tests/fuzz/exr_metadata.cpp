// tests/fuzz/exr_metadata.cpp — the string attributes of EXR headers that `glint compare`
// and `glint merge` trust (glint:film, glint:crop, glint:spp, glint:seed,
// glint:merged_seeds, glint:interrupted, ...): film placement, comparison and merging of
// images carrying them. The attributes are what read_image hands those commands
// (ImageFileInfo::metadata); the EXR decoding itself is OpenEXR's.
//
// Input, one item a line:
//   image W H C      starts an input image (W, H in 1..32, C in 1..4; pixel values fixed)
//   key=value        an attribute of the current image
//   crop X Y W H     the --crop window of the comparison (film pixels)
//   options WORDS    holes, equal, interrupted: merge's --allow-holes, --equal-weights,
//                    --allow-interrupted
// Attributes before any image line go to an 8 × 8 RGB image.
#include "entry_points.h"
#include "fuzz_support.h"

#include <glint/core/error.h>
#include "image/compare.h"
#include "image/merge.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace glint::fuzz {
namespace {

Image make_image(int w, int h, int c, size_t index) {
  Image im;
  im.width = std::clamp(w, 1, 32);
  im.height = std::clamp(h, 1, 32);
  im.channels = std::clamp(c, 1, 4);
  im.pixels.resize(size_t(im.width) * im.height * im.channels);
  for (size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = float((i * 7 + index * 3) % 13) / 13.0f;
  if (index == 2) im.pixels[0] = std::nanf("");  // a non-finite value to count
  return im;
}

void check_placement(const FilmPlacement& p, const Image& image, const std::string& name) {
  const PixelWindow film{0, 0, p.film_w, p.film_h};
  GLINT_FUZZ_CHECK(p.film_w >= 1 && p.film_h >= 1, name);
  GLINT_FUZZ_CHECK(film.contains(p.crop) && !p.crop.empty(), name + ": crop " + to_string(p.crop));
  GLINT_FUZZ_CHECK(p.crop.w == image.width && p.crop.h == image.height, name + ": crop " + to_string(p.crop));
}

}  // namespace

int exr_metadata(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<MergeInput> inputs;
  std::optional<PixelWindow> crop;
  MergeOptions options;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("image ", 0) == 0) {
      std::istringstream words(line.substr(6));
      int w = 8, h = 8, c = 3;
      words >> w >> h >> c;
      inputs.push_back({"input" + std::to_string(inputs.size()), make_image(w, h, c, inputs.size()), {}});
    } else if (line.rfind("crop ", 0) == 0) {
      std::istringstream words(line.substr(5));
      PixelWindow win;
      if (words >> win.x >> win.y >> win.w >> win.h) crop = win;
    } else if (line.rfind("options", 0) == 0) {
      options.allow_holes = line.find("holes") != std::string::npos;
      options.equal_weights = line.find("equal") != std::string::npos;
      options.allow_interrupted = line.find("interrupted") != std::string::npos;
    } else if (const size_t eq = line.find('='); eq != std::string::npos) {
      if (inputs.empty()) inputs.push_back({"input0", make_image(8, 8, 3, 0), {}});
      inputs.back().metadata[line.substr(0, eq)] = line.substr(eq + 1);
    }
  }
  if (inputs.empty()) return 0;

  for (const MergeInput& input : inputs)
    for (bool lenient : {false, true}) try {
        check_placement(film_placement(input.image, input.metadata, input.name, lenient), input.image,
                        input.name);
      } catch (const Error&) {
      }

  try {
    const MergeResult r = merge_images(inputs, options);
    GLINT_FUZZ_CHECK(r.image.width == r.window.w && r.image.height == r.window.h, to_string(r.window));
    const PixelWindow film{0, 0, r.film_w, r.film_h};
    GLINT_FUZZ_CHECK(film.contains(r.window), to_string(r.window));
    GLINT_FUZZ_CHECK(r.min_spp <= r.max_spp && r.holes >= 0 && r.holes <= r.window.area(), "spp/holes");
    GLINT_FUZZ_CHECK(r.image.pixels.size() == size_t(r.window.area()) * size_t(r.image.channels), "pixels");
  } catch (const Error&) {
  }

  if (inputs.size() >= 2) {
    const CompareInput a{inputs[0].name, inputs[0].image, inputs[0].metadata};
    const CompareInput ref{inputs[1].name, inputs[1].image, inputs[1].metadata};
    try {
      const ImageStats s = compare_inputs(a, ref, crop);
      GLINT_FUZZ_CHECK(s.channel.size() == size_t(s.channels), "channels");
      GLINT_FUZZ_CHECK(!(s.overall.rmse < 0) && !(s.overall.rel_mse < 0), "negative error measure");
    } catch (const Error&) {
    }
    try {
      const HalvesReference h = reference_from_halves(inputs[0].image, inputs[1].image, "a", "b");
      const ImageStats s = compare_inputs(a, {"mean", h.mean, inputs[1].metadata}, crop, &h.variance);
      GLINT_FUZZ_CHECK(!(s.overall.rmse_corrected < 0), "negative corrected rmse");
    } catch (const Error&) {
    }
  }
  return 0;
}

}  // namespace glint::fuzz
