// Error measures between images, and parsing of the film-window metadata.
#include <glint/core/error.h>
#include "image/compare.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace glint {
namespace {

std::string size_text(const Image& im) {
  return std::to_string(im.width) + "x" + std::to_string(im.height) + " with " +
         std::to_string(im.channels) + (im.channels == 1 ? " channel" : " channels");
}

// Exactly `n` integers separated by white space, or nullopt.
std::optional<std::vector<int>> parse_ints(const std::string& text, size_t n) {
  std::istringstream in(text);
  std::vector<int> v;
  long long x = 0;
  while (in >> x) {
    if (x < -(1LL << 30) || x > (1LL << 30)) return std::nullopt;
    v.push_back(int(x));
  }
  if (!in.eof() || v.size() != n) return std::nullopt;
  return v;
}

// Running sums of one channel (or of all).
struct Accum {
  double sa = 0, sr = 0, se = 0, srel = 0, max_abs = 0;
  double sv = 0, srelv = 0;  // the reference's variance estimate v, plain and relative
  bool has_variance = false;
  int64_t n = 0;

  void add(double a, double r, double v) {
    const double d = a - r, rel = 1.0 / (r * r + rel_mse_epsilon);
    sa += a;
    sr += r;
    se += d * d;
    srel += d * d * rel;
    sv += v;
    srelv += v * rel;
    max_abs = std::max(max_abs, std::abs(d));
    ++n;
  }
  void finish(ChannelStats& s) const {
    const double nan = std::nan("");
    s.count = n;
    s.mean = n ? sa / double(n) : nan;
    s.mean_ref = n ? sr / double(n) : nan;
    s.rmse = n ? std::sqrt(se / double(n)) : nan;
    s.rel_mse = n ? srel / double(n) : nan;
    s.max_abs = n ? max_abs : nan;
    if (!has_variance || !n) return;
    s.rmse_corrected = std::sqrt(std::max(0.0, se - sv) / double(n));
    s.rel_mse_corrected = std::max(0.0, srel - srelv) / double(n);
    s.ref_noise_rms = std::sqrt(sv / double(n));
  }
};

}  // namespace

std::string to_string(const PixelWindow& w) {
  return std::to_string(w.x) + " " + std::to_string(w.y) + " " + std::to_string(w.w) + " " +
         std::to_string(w.h);
}

FilmPlacement film_placement(const Image& image, const std::map<std::string, std::string>& metadata,
                             const std::string& name, bool lenient) {
  FilmPlacement p;
  p.film_w = image.width;
  p.film_h = image.height;
  if (auto it = metadata.find("glint:film"); it != metadata.end()) {
    auto v = parse_ints(it->second, 2);
    if (!v || (*v)[0] < 1 || (*v)[1] < 1)
      throw Error(name + ": glint:film '" + it->second + "' is not 'W H' (positive integers)");
    p.film_w = (*v)[0];
    p.film_h = (*v)[1];
  }
  p.crop = {0, 0, p.film_w, p.film_h};
  if (auto it = metadata.find("glint:crop"); it != metadata.end()) {
    if (!metadata.count("glint:film"))
      throw Error(name + ": has glint:crop '" + it->second + "' but no glint:film");
    auto v = parse_ints(it->second, 4);
    if (!v) throw Error(name + ": glint:crop '" + it->second + "' is not 'x y w h' (integers)");
    p.crop = {(*v)[0], (*v)[1], (*v)[2], (*v)[3]};
    p.has_crop = true;
    if (p.crop.empty() || !PixelWindow{0, 0, p.film_w, p.film_h}.contains(p.crop))
      throw Error(name + ": glint:crop '" + it->second + "' is not a window of the " +
                  std::to_string(p.film_w) + "x" + std::to_string(p.film_h) + " film");
  }
  if (lenient && !p.has_crop && (p.crop.w != image.width || p.crop.h != image.height)) {
    p.film_w = image.width;
    p.film_h = image.height;
    p.crop = {0, 0, image.width, image.height};
  }
  if (p.crop.w != image.width || p.crop.h != image.height)
    throw Error(name + ": the image is " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " but its window of the film (" + to_string(p.crop) +
                ") is " + std::to_string(p.crop.w) + "x" + std::to_string(p.crop.h));
  return p;
}

std::vector<std::string> channel_names(int channels) {
  switch (channels) {
    case 1: return {"Y"};
    case 2: return {"Y", "A"};
    case 3: return {"R", "G", "B"};
    case 4: return {"R", "G", "B", "A"};
    default: break;
  }
  std::vector<std::string> names;
  for (int c = 0; c < channels; ++c) {
    std::string n = std::to_string(c);
    n.insert(n.begin(), 'C');  // (not "C" + ...: a false -Wrestrict in GCC 12)
    names.push_back(n);
  }
  return names;
}

ImageStats compare_images(const Image& a, const Image& ref, std::optional<PixelWindow> window,
                          const Image* ref_variance) {
  if (a.width != ref.width || a.height != ref.height || a.channels != ref.channels)
    throw Error("images differ in size: " + size_text(a) + " against a reference of " + size_text(ref));
  if (ref_variance && (ref_variance->width != ref.width || ref_variance->height != ref.height ||
                       ref_variance->channels != ref.channels))
    throw Error("the reference's variance image is " + size_text(*ref_variance) + ", the reference " +
                size_text(ref));
  const PixelWindow w = window.value_or(PixelWindow{0, 0, a.width, a.height});
  if (w.empty() || !PixelWindow{0, 0, a.width, a.height}.contains(w))
    throw Error("window " + to_string(w) + " is not inside the " + std::to_string(a.width) + "x" +
                std::to_string(a.height) + " image");

  const int nc = a.channels;
  std::vector<Accum> acc(static_cast<size_t>(nc));
  Accum all;
  all.has_variance = ref_variance != nullptr;
  for (Accum& c : acc) c.has_variance = all.has_variance;
  ImageStats s;
  s.width = w.w;
  s.height = w.h;
  s.channels = nc;
  s.channel.resize(size_t(nc));
  for (int y = w.y; y < w.y + w.h; ++y)
    for (int x = w.x; x < w.x + w.w; ++x) {
      bool bad_a = false, bad_r = false;
      for (int c = 0; c < nc; ++c) {
        const float va = a.at(x, y, c), vr = ref.at(x, y, c);
        const bool fa = std::isfinite(va), fr = std::isfinite(vr);
        s.channel[size_t(c)].nonfinite += !fa;
        s.channel[size_t(c)].nonfinite_ref += !fr;
        bad_a |= !fa;
        bad_r |= !fr;
        if (fa && fr) {
          const double v = ref_variance ? ref_variance->at(x, y, c) : 0.0;
          acc[size_t(c)].add(va, vr, v);
          all.add(va, vr, v);
        }
      }
      s.overall.nonfinite += bad_a;
      s.overall.nonfinite_ref += bad_r;
    }
  for (int c = 0; c < nc; ++c) acc[size_t(c)].finish(s.channel[size_t(c)]);
  all.finish(s.overall);
  return s;
}

HalvesReference reference_from_halves(const Image& a, const Image& b, const std::string& name_a,
                                      const std::string& name_b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw Error("reference halves " + name_a + " (" + size_text(a) + ") and " + name_b + " (" +
                size_text(b) + ") differ in size");
  HalvesReference h;
  h.mean = a;
  h.variance = a;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const double va = a.pixels[i], vb = b.pixels[i];
    const bool finite = std::isfinite(va) && std::isfinite(vb);
    h.mean.pixels[i] = finite ? static_cast<float>(0.5 * (va + vb)) : std::nanf("");
    h.variance.pixels[i] = finite ? static_cast<float>(0.25 * (va - vb) * (va - vb)) : 0.0f;
  }
  return h;
}

ImageStats compare_inputs(const CompareInput& a, const CompareInput& ref,
                          std::optional<PixelWindow> film_window, const Image* ref_variance) {
  if (a.image.width != ref.image.width || a.image.height != ref.image.height ||
      a.image.channels != ref.image.channels)
    throw Error("cannot compare " + a.name + " (" + size_text(a.image) + ") with " + ref.name + " (" +
                size_text(ref.image) + "): sizes differ");
  const FilmPlacement pa = film_placement(a.image, a.metadata, a.name, true);
  const FilmPlacement pr = film_placement(ref.image, ref.metadata, ref.name, true);
  if (pa.has_crop && pr.has_crop && pa.crop != pr.crop)
    throw Error("cannot compare " + a.name + " (glint:crop " + to_string(pa.crop) + ") with " + ref.name +
                " (glint:crop " + to_string(pr.crop) + "): they cover different windows of the film");
  // The images' window of the film: from whichever carries a crop.
  const PixelWindow placed = pa.has_crop ? pa.crop : pr.crop;
  std::optional<PixelWindow> window;
  if (film_window) {
    if (film_window->empty() || !placed.contains(*film_window))
      throw Error("--crop " + to_string(*film_window) + " is not inside the window " + to_string(placed) +
                  " of the film that " + a.name + " and " + ref.name + " cover");
    window = PixelWindow{film_window->x - placed.x, film_window->y - placed.y, film_window->w,
                         film_window->h};
  }
  return compare_images(a.image, ref.image, window, ref_variance);
}

}  // namespace glint
