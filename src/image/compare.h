// src/image/compare.h — error measures between a rendered image and a reference, and
// the film-window metadata ("glint:film", "glint:crop") that compare and merge share.
//
// Measures, per channel c over the pixels p of the compared window where both values are
// finite (NaN/Inf values are counted, never averaged):
//   mean      = Σ a / n,  mean_ref = Σ r / n
//   rmse      = sqrt(Σ (a − r)² / n)
//   rel_mse   = Σ (a − r)² / (r² + ε) / n,  ε = rel_mse_epsilon = 1e-2 (keeps black
//               reference pixels from dominating; the convention of Rousselle et al. 2011)
//   max_abs   = max |a − r|
// "overall" applies the same formulas to every (pixel, channel) value together.
//
// A reference rendered as two independent halves A and B (equal sample counts, different
// seeds) is their mean r = (A + B)/2, and v = (A − B)²/4 estimates its variance without
// bias: E[(A − B)²] = 2 Var A = 4 Var r. Subtracting it removes the reference's own noise
// from the squared errors, in expectation, so a test image is measured against the
// converged image rather than against a noisy one:
//   rmse_corrected    = sqrt(max(0, Σ ((a − r)² − v) / n))
//   rel_mse_corrected = max(0, Σ ((a − r)² − v) / (r² + ε) / n)
// (NaN when the reference has no halves). The estimate is only as good as the number of
// pixels carrying the reference's noise: where a few pixels hold it, it scatters.
#pragma once

#include <glint/io/image.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace glint {

inline constexpr double rel_mse_epsilon = 1e-2;

// A pixel rectangle: [x, x + w) × [y, y + h).
struct PixelWindow {
  int x = 0, y = 0, w = 0, h = 0;

  int64_t area() const { return int64_t(w) * h; }
  bool empty() const { return w <= 0 || h <= 0; }
  bool contains(const PixelWindow& o) const {
    return o.x >= x && o.y >= y && o.x + o.w <= x + w && o.y + o.h <= y + h;
  }
  bool overlaps(const PixelWindow& o) const {
    return o.x < x + w && x < o.x + o.w && o.y < y + h && y < o.y + o.h;
  }
  bool operator==(const PixelWindow&) const = default;
};

std::string to_string(const PixelWindow& w);  // "x y w h"

// Where an image sits on its film, from its metadata. Without "glint:film" the film is the
// image itself; without "glint:crop" the image covers the whole film. Throws glint::Error
// naming `name` when an attribute is malformed, the crop does not match the image size or
// the crop leaves the film. lenient: an image without glint:crop whose size differs from
// glint:film (cut by another tool) is taken as a film of its own, not an error.
struct FilmPlacement {
  int film_w = 0, film_h = 0;
  PixelWindow crop;       // in film pixels; the whole film when the file has no glint:crop
  bool has_crop = false;  // the file carried glint:crop
};
FilmPlacement film_placement(const Image& image, const std::map<std::string, std::string>& metadata,
                             const std::string& name, bool lenient = false);

struct ChannelStats {
  double mean = 0, mean_ref = 0, rmse = 0, rel_mse = 0, max_abs = 0;
  double rmse_corrected = std::nan(""), rel_mse_corrected = std::nan("");  // with halves
  double ref_noise_rms = std::nan("");  // sqrt(Σ v / n): the reference's own RMS noise
  int64_t count = 0;             // finite value pairs the measures are over
  int64_t nonfinite = 0;         // NaN/Inf values in the image (pixels, per channel)
  int64_t nonfinite_ref = 0;     // ... in the reference
};

struct ImageStats {
  int width = 0, height = 0, channels = 0;  // of the compared window
  std::vector<ChannelStats> channel;        // one per channel
  ChannelStats overall;  // all values; nonfinite counts here are pixels with any NaN/Inf
};

// Compares `a` against the reference `ref` over `window` (image pixels; nullopt = the
// whole image). Throws glint::Error when the sizes or channel counts differ or the window
// leaves the image.
// ref_variance (optional, the size of ref): v per value, for the corrected measures.
ImageStats compare_images(const Image& a, const Image& ref,
                          std::optional<PixelWindow> window = std::nullopt,
                          const Image* ref_variance = nullptr);

// A reference from two independent halves: r = (A + B)/2 and v = (A − B)²/4 per value
// (NaN/Inf in either half make r's value NaN: left out and counted). Throws glint::Error
// naming the files when their sizes or channels differ.
struct HalvesReference {
  Image mean, variance;
};
HalvesReference reference_from_halves(const Image& a, const Image& b, const std::string& name_a,
                                      const std::string& name_b);

// Channel names in write_exr's convention: Y; Y,A; R,G,B; R,G,B,A; else C0, C1, ...
std::vector<std::string> channel_names(int channels);

// A file read for comparison: image, metadata and placement on the film.
struct CompareInput {
  std::string name;
  Image image;
  std::map<std::string, std::string> metadata;
};

// Files `a` against `ref` with the checks of `glint compare`: same size and channels
// (the error names both files and sizes), and the same glint:crop window when both carry
// one. `film_window` (film pixels, as --crop) restricts the comparison; it must lie inside
// the images' window of the film. Placement is read leniently (see film_placement).
ImageStats compare_inputs(const CompareInput& a, const CompareInput& ref,
                          std::optional<PixelWindow> film_window = std::nullopt,
                          const Image* ref_variance = nullptr);

}  // namespace glint
