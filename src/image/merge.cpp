// Merging renders of one film: placement, seed checks, spp-weighted means.
#include <glint/core/error.h>
#include "image/merge.h"

#include <algorithm>
#include <limits>
#include <set>
#include <sstream>

namespace glint {
namespace {

std::string film_text(int w, int h) { return std::to_string(w) + " " + std::to_string(h); }

const std::string* find(const std::map<std::string, std::string>& m, const std::string& key) {
  auto it = m.find(key);
  return it == m.end() ? nullptr : &it->second;
}

// glint:spp as a positive integer.
int64_t parse_spp(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  long long v = 0;
  std::string rest;
  if (!(in >> v) || (in >> rest) || v < 1)
    throw Error(name + ": glint:spp '" + text + "' is not a positive integer");
  return v;
}

// The seeds behind an input's samples: glint:merged_seeds of a merge, else glint:seed.
std::set<std::string> seeds_of(const MergeInput& in) {
  std::set<std::string> seeds;
  if (const std::string* s = find(in.metadata, "glint:merged_seeds")) {
    std::istringstream words(*s);
    for (std::string w; words >> w;) seeds.insert(w);
  } else if (const std::string* seed = find(in.metadata, "glint:seed")) {
    seeds.insert(*seed);
  }
  return seeds;
}

struct Placed {
  const MergeInput* input;
  FilmPlacement place;
  int64_t spp = 0;   // samples (0 = unknown, only with equal_weights)
  double weight = 1;
  std::set<std::string> seeds;
};

// Placement, weights and seeds of every input; they must share the film and channels.
std::vector<Placed> place_inputs(const std::vector<MergeInput>& inputs, const MergeOptions& options) {
  std::vector<Placed> placed;
  for (const MergeInput& in : inputs) {
    Placed p{&in, film_placement(in.image, in.metadata, in.name), 0, 1.0, seeds_of(in)};
    if (const std::string* spp = find(in.metadata, "glint:spp"))
      p.spp = parse_spp(*spp, in.name);
    else if (!options.equal_weights)
      throw Error(in.name + ": no glint:spp attribute, so its weight is unknown "
                  "(--equal-weights merges such files with weight 1 each)");
    if (p.seeds.empty() && !options.equal_weights)
      throw Error(in.name + ": no glint:seed attribute, so its independence from the other inputs "
                  "cannot be checked (--equal-weights accepts it)");
    p.weight = options.equal_weights ? 1.0 : double(p.spp);
    const Placed& first = placed.empty() ? p : placed.front();
    if (p.place.film_w != first.place.film_w || p.place.film_h != first.place.film_h)
      throw Error("inputs are renders of different films: " + first.input->name + " has glint:film " +
                  film_text(first.place.film_w, first.place.film_h) + ", " + in.name + " has " +
                  film_text(p.place.film_w, p.place.film_h));
    if (in.image.channels != first.input->image.channels)
      throw Error("inputs differ in channels: " + first.input->name + " has " +
                  std::to_string(first.input->image.channels) + ", " + in.name + " has " +
                  std::to_string(in.image.channels));
    placed.push_back(std::move(p));
  }
  return placed;
}

// Overlapping windows must come from different sample streams.
void check_seed_independence(const std::vector<Placed>& placed) {
  for (size_t i = 0; i < placed.size(); ++i)
    for (size_t j = i + 1; j < placed.size(); ++j) {
      const Placed &a = placed[i], &b = placed[j];
      if (!a.place.crop.overlaps(b.place.crop)) continue;
      for (const std::string& s : a.seeds)
        if (b.seeds.count(s))
          throw Error(a.input->name + " and " + b.input->name + " were both rendered with seed " + s +
                      " over overlapping windows (" + to_string(a.place.crop) + " and " +
                      to_string(b.place.crop) + "): their samples are identical, not independent; "
                      "render the parts with different --seed values");
    }
}

// Output window: the union bounding box.
PixelWindow union_window(const std::vector<Placed>& placed) {
  PixelWindow box = placed.front().place.crop;
  for (const Placed& p : placed) {
    const PixelWindow& c = p.place.crop;
    const int x1 = std::max(box.x + box.w, c.x + c.w), y1 = std::max(box.y + box.h, c.y + c.h);
    box.x = std::min(box.x, c.x);
    box.y = std::min(box.y, c.y);
    box.w = x1 - box.x;
    box.h = y1 - box.y;
  }
  return box;
}

// Weighted sums per pixel of the output window.
struct WeightedSums {
  std::vector<double> sum, wsum;
  std::vector<int64_t> spp;
};

WeightedSums accumulate(const std::vector<Placed>& placed, const PixelWindow& box, int nc) {
  const size_t npix = size_t(box.w) * size_t(box.h);
  WeightedSums ws{std::vector<double>(npix * size_t(nc), 0.0), std::vector<double>(npix, 0.0),
                  std::vector<int64_t>(npix, 0)};
  std::vector<double>& sum = ws.sum;
  std::vector<double>& wsum = ws.wsum;
  std::vector<int64_t>& spp = ws.spp;
  for (const Placed& p : placed) {
    const Image& im = p.input->image;
    const int ox = p.place.crop.x - box.x, oy = p.place.crop.y - box.y;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const size_t o = size_t(y + oy) * size_t(box.w) + size_t(x + ox);
        for (int c = 0; c < nc; ++c) sum[o * size_t(nc) + size_t(c)] += p.weight * double(im.at(x, y, c));
        wsum[o] += p.weight;
        spp[o] += p.spp;
      }
  }
  return ws;
}

// The means into r.image, the per-pixel sample range and the uncovered pixels (an error
// unless allow_holes).
void resolve_pixels(const WeightedSums& ws, const PixelWindow& box, int nc, const MergeOptions& options,
                    MergeResult& r) {
  const std::vector<double>& sum = ws.sum;
  const std::vector<double>& wsum = ws.wsum;
  const std::vector<int64_t>& spp = ws.spp;
  const size_t npix = size_t(box.w) * size_t(box.h);
  r.image.width = box.w;
  r.image.height = box.h;
  r.image.channels = nc;
  r.image.pixels.assign(npix * size_t(nc), 0.0f);
  PixelWindow holes_box{};
  int hx0 = std::numeric_limits<int>::max(), hy0 = hx0, hx1 = -1, hy1 = -1;
  r.min_spp = std::numeric_limits<int64_t>::max();
  r.max_spp = 0;
  for (size_t o = 0; o < npix; ++o) {
    if (wsum[o] == 0.0) {
      ++r.holes;
      const int x = int(o % size_t(box.w)) + box.x, y = int(o / size_t(box.w)) + box.y;
      hx0 = std::min(hx0, x), hy0 = std::min(hy0, y), hx1 = std::max(hx1, x), hy1 = std::max(hy1, y);
      continue;
    }
    for (int c = 0; c < nc; ++c)
      r.image.pixels[o * size_t(nc) + size_t(c)] = float(sum[o * size_t(nc) + size_t(c)] / wsum[o]);
    r.min_spp = std::min(r.min_spp, spp[o]);
    r.max_spp = std::max(r.max_spp, spp[o]);
  }
  if (r.holes > 0) {
    holes_box = {hx0, hy0, hx1 - hx0 + 1, hy1 - hy0 + 1};
    const std::string what = std::to_string(r.holes) + " of " + std::to_string(npix) +
                             " pixels of the merged window " + to_string(box) +
                             " are covered by no input (uncovered pixels lie within the window " +
                             to_string(holes_box) + ")";
    if (!options.allow_holes) throw Error(what + "; render that window too, or pass --allow-holes");
    r.warnings.push_back(what + "; filled with 0");
  }
}

// Inputs should be renders of one configuration; paths may differ between machines, so
// a difference is only a warning.
void warn_configuration_differences(const std::vector<MergeInput>& inputs, std::vector<std::string>& warnings) {
  for (const char* key : {"glint:scene", "glint:defines", "glint:integrator"}) {
    const std::string* v0 = find(inputs.front().metadata, key);
    for (const MergeInput& in : inputs) {
      const std::string* v = find(in.metadata, key);
      if ((v == nullptr) != (v0 == nullptr) || (v && *v != *v0)) {
        warnings.push_back(std::string("inputs differ in ") + key + ": " + inputs.front().name + " has '" +
                           (v0 ? *v0 : "") + "', " + in.name + " has '" + (v ? *v : "") + "'");
        break;
      }
    }
  }
}

// Metadata.
void write_merged_metadata(const std::vector<Placed>& placed, const PixelWindow& box, const MergeOptions& options,
                           MergeResult& r) {
  bool all_spp = true, interrupted = false;
  std::set<std::string> seeds, scenes;
  std::string from;
  for (const Placed& p : placed) {
    all_spp &= p.spp > 0;
    seeds.insert(p.seeds.begin(), p.seeds.end());
    const std::string* scene = find(p.input->metadata, "glint:scene");
    scenes.insert(scene ? *scene : std::string());
    if (const std::string* s = find(p.input->metadata, "glint:interrupted"); s && *s == "true")
      interrupted = true;
    from += (from.empty() ? "" : ", ") + p.input->name;
  }
  auto& m = r.metadata;
  m["glint:film"] = film_text(r.film_w, r.film_h);
  if (box != PixelWindow{0, 0, r.film_w, r.film_h}) m["glint:crop"] = to_string(box);
  if (all_spp) m["glint:spp"] = std::to_string(r.min_spp);
  m["glint:seed"] = "merged";
  std::string seed_list;
  for (const std::string& s : seeds) seed_list += (seed_list.empty() ? "" : " ") + s;
  if (!seed_list.empty()) m["glint:merged_seeds"] = seed_list;
  m["glint:merged_from"] = from;
  if (interrupted) m["glint:interrupted"] = "true";
  if (scenes.size() == 1 && !scenes.begin()->empty()) m["glint:scene"] = *scenes.begin();
  if (options.equal_weights) m["glint:merge_weights"] = "equal";
  if (r.holes > 0) m["glint:holes"] = std::to_string(r.holes);
}

}  // namespace

MergeResult merge_images(const std::vector<MergeInput>& inputs, const MergeOptions& options) {
  if (inputs.empty()) throw Error("merge: no input images");
  if (!options.allow_interrupted)
    for (const MergeInput& in : inputs)
      if (const auto it = in.metadata.find("glint:interrupted"); it != in.metadata.end() && it->second == "true")
        throw Error(in.name + " is an interrupted render (glint:interrupted): finish it with glint render "
                    "--resume, or merge it anyway with --allow-interrupted");
  const std::vector<Placed> placed = place_inputs(inputs, options);
  check_seed_independence(placed);
  const PixelWindow box = union_window(placed);
  const int nc = inputs.front().image.channels;

  MergeResult r;
  r.window = box;
  r.film_w = placed.front().place.film_w;
  r.film_h = placed.front().place.film_h;
  resolve_pixels(accumulate(placed, box, nc), box, nc, options, r);
  warn_configuration_differences(inputs, r.warnings);
  write_merged_metadata(placed, box, options, r);
  if (r.min_spp == std::numeric_limits<int64_t>::max()) r.min_spp = 0;
  return r;
}

}  // namespace glint
