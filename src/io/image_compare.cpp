// Error measures between images, and parsing of the film-window metadata.
#include <glint/core/error.h>
#include <glint/io/image_compare.h>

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
  int64_t n = 0;

  void add(double a, double r) {
    const double d = a - r;
    sa += a;
    sr += r;
    se += d * d;
    srel += d * d / (r * r + rel_mse_epsilon);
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

ImageStats compare_images(const Image& a, const Image& ref, std::optional<PixelWindow> window) {
  if (a.width != ref.width || a.height != ref.height || a.channels != ref.channels)
    throw Error("images differ in size: " + size_text(a) + " against a reference of " + size_text(ref));
  const PixelWindow w = window.value_or(PixelWindow{0, 0, a.width, a.height});
  if (w.empty() || !PixelWindow{0, 0, a.width, a.height}.contains(w))
    throw Error("window " + to_string(w) + " is not inside the " + std::to_string(a.width) + "x" +
                std::to_string(a.height) + " image");

  const int nc = a.channels;
  std::vector<Accum> acc(static_cast<size_t>(nc));
  Accum all;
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
          acc[size_t(c)].add(va, vr);
          all.add(va, vr);
        }
      }
      s.overall.nonfinite += bad_a;
      s.overall.nonfinite_ref += bad_r;
    }
  for (int c = 0; c < nc; ++c) acc[size_t(c)].finish(s.channel[size_t(c)]);
  all.finish(s.overall);
  return s;
}

ImageStats compare_inputs(const CompareInput& a, const CompareInput& ref,
                          std::optional<PixelWindow> film_window) {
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
  return compare_images(a.image, ref.image, window);
}

}  // namespace glint
