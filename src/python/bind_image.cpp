// Images in Python: reading and writing files, and `glint compare` / `glint merge` on
// arrays (src/image/compare.h, merge.h). Arrays are H×W×C float32 (H×W for one channel).
#include "arrays.h"

#include <glint/core/error.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include "image/compare.h"
#include "image/merge.h"

#include <pybind11/stl.h>

#include <optional>

namespace glint::python {
namespace {

using namespace pybind11::literals;
using Metadata = std::map<std::string, std::string>;

py::dict stats_dict(const ChannelStats& s) {
  return py::dict("mean"_a = s.mean, "mean_ref"_a = s.mean_ref, "rmse"_a = s.rmse, "rel_mse"_a = s.rel_mse,
                  "max_abs"_a = s.max_abs, "rmse_corrected"_a = s.rmse_corrected,
                  "rel_mse_corrected"_a = s.rel_mse_corrected, "ref_noise_rms"_a = s.ref_noise_rms,
                  "count"_a = s.count, "nonfinite"_a = s.nonfinite, "nonfinite_ref"_a = s.nonfinite_ref);
}

std::optional<PixelWindow> to_window(const std::optional<std::vector<int>>& w, const char* name) {
  if (!w) return std::nullopt;
  if (w->size() != 4) throw py::value_error(std::string(name) + ": expected (x, y, w, h)");
  return PixelWindow{(*w)[0], (*w)[1], (*w)[2], (*w)[3]};
}

// compare_images over arrays; with ref_halves the reference is their mean and the
// corrected measures subtract its own noise (as `glint compare --ref-halves`).
py::dict compare(const py::handle& image, const py::handle& ref, const std::optional<std::vector<int>>& window,
                 const py::handle& ref_variance) {
  const Image a = array_to_image(image, "image"), r = array_to_image(ref, "ref");
  std::optional<Image> v;
  if (!ref_variance.is_none()) v = array_to_image(ref_variance, "ref_variance");
  ImageStats s;
  {
    py::gil_scoped_release release;
    s = compare_images(a, r, to_window(window, "window"), v ? &*v : nullptr);
  }
  py::list channels;
  for (const ChannelStats& c : s.channel) channels.append(stats_dict(c));
  return py::dict("width"_a = s.width, "height"_a = s.height, "channel_names"_a = channel_names(s.channels),
                  "channels"_a = channels, "overall"_a = stats_dict(s.overall));
}

// One merge input: a (image, metadata) pair or an object with .image and .metadata (a
// render result).
MergeInput merge_input(const py::handle& item, size_t index) {
  MergeInput in;
  in.name = "input " + std::to_string(index);
  py::object image, metadata;
  if (py::hasattr(item, "image") && py::hasattr(item, "metadata")) {
    image = item.attr("image");
    metadata = item.attr("metadata");
  } else {
    const py::tuple t = py::cast<py::tuple>(item);
    if (t.size() != 2) throw py::value_error("merge: each input is (image, metadata) or a render result");
    image = t[0];
    metadata = t[1];
  }
  in.image = array_to_image(image, in.name.c_str());
  in.metadata = metadata.cast<Metadata>();
  const auto scene = in.metadata.find("glint:scene");
  if (scene != in.metadata.end()) in.name += " (" + scene->second + ")";
  return in;
}

py::dict merge(const py::sequence& items, bool allow_holes, bool equal_weights, bool allow_interrupted) {
  std::vector<MergeInput> inputs;
  for (size_t i = 0; i < items.size(); ++i) inputs.push_back(merge_input(items[i], i));
  MergeOptions o;
  o.allow_holes = allow_holes;
  o.equal_weights = equal_weights;
  o.allow_interrupted = allow_interrupted;
  MergeResult r;
  {
    py::gil_scoped_release release;
    r = merge_images(inputs, o);
  }
  return py::dict("image"_a = image_to_array(std::move(r.image)), "metadata"_a = r.metadata,
                  "window"_a = py::make_tuple(r.window.x, r.window.y, r.window.w, r.window.h),
                  "film"_a = py::make_tuple(r.film_w, r.film_h), "holes"_a = r.holes, "min_spp"_a = r.min_spp,
                  "max_spp"_a = r.max_spp, "warnings"_a = r.warnings);
}

}  // namespace

void bind_image(py::module_& m) {
  m.def("read_image", [](const std::string& path) {
    ImageFileInfo info;
    Image img;
    {
      py::gil_scoped_release release;
      img = read_image(path, &info);
    }
    return py::make_tuple(image_to_array(std::move(img)), info.metadata);
  }, "path"_a, "An image file as a float32 array and its string metadata.");
  m.def("write_exr", [](const std::string& path, const py::handle& image, const Metadata& metadata, bool half) {
    const Image img = array_to_image(image, "image");
    py::gil_scoped_release release;
    write_exr(path, img, metadata, half);
  }, "path"_a, "image"_a, "metadata"_a = Metadata{}, "half"_a = false,
        "A float EXR with string metadata (written atomically).");
  m.def("write_png_preview", [](const std::string& path, const py::handle& image, float exposure) {
    const Image img = array_to_image(image, "image");
    py::gil_scoped_release release;
    write_png_preview(path, img, exposure);
  }, "path"_a, "image"_a, "exposure"_a = 0.0f, "An 8-bit sRGB PNG preview of linear values.");
  m.def("compare", &compare,
        "glint compare on arrays: means, RMSE, relMSE, max difference per channel and overall.", "image"_a,
        "ref"_a, py::kw_only(), "window"_a = py::none(), "ref_variance"_a = py::none());
  m.def("reference_from_halves", [](const py::handle& a, const py::handle& b) {
    HalvesReference h = reference_from_halves(array_to_image(a, "a"), array_to_image(b, "b"), "a", "b");
    return py::make_tuple(image_to_array(std::move(h.mean)), image_to_array(std::move(h.variance)));
  }, "a"_a, "b"_a, "(mean, variance) of a reference rendered as two independent halves.");
  m.def("merge", &merge, "glint merge on arrays: renders of one film as spp-weighted means.", "inputs"_a,
        py::kw_only(), "allow_holes"_a = false, "equal_weights"_a = false, "allow_interrupted"_a = false);
}

}  // namespace glint::python
