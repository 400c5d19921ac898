// The renderer in Python: scene files (with -D overrides), render() with spp, time, seed,
// crop and threads, progress callbacks, and Ctrl-C stopping the render with the partial
// image returned — the steps of `glint render` (src/app/cmd_render.cpp) through the same
// library calls (Scene::load, prepare_caustics, render).
#include "arrays.h"

#include <glint/core/error.h>
#include <glint/render/scene.h>
#include <glint/scene_io/scene_desc.h>
#include <glint/transport/renderer.h>
#include <glint/transport/scene_render.h>
#include "ndf/ndf_counters.h"

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>

namespace glint::python {
namespace {

using namespace pybind11::literals;
using Defines = std::map<std::string, std::string>;

// A loaded scene with the description and settings it was loaded from.
struct PyScene {
  std::string path;
  Defines defines;
  bool glints = true;
  SceneDesc desc;
  std::unique_ptr<Scene> scene;
};

PyScene load_scene(const std::string& path, const Defines& defines, bool glints, const std::string& snee,
                   const std::optional<std::string>& map_cache) {
  PyScene s;
  s.path = path;
  s.defines = defines;
  s.glints = glints;
  py::gil_scoped_release release;
  s.desc = parse_scene_file(path, defines);
  set_snee_mode(s.desc, snee);
  SceneLoadOptions o;
  o.glints = glints;
  if (map_cache) o.map_cache_dir = *map_cache;
  s.scene = Scene::load(s.desc, o);
  return s;
}

struct PyRenderResult {
  py::array image;  // H×W×3 float32
  py::dict stats;
  Defines metadata;  // the glint:* attributes `glint render` writes (what merge reads)
};

// Ctrl-C during a render on the main thread: the C handler sets the running render's
// cancel flag (lock-free atomics are async-signal-safe); Python's handler is put back after.
std::atomic<std::atomic<bool>*> g_sigint_target{nullptr};
extern "C" void on_sigint(int) {
  if (std::atomic<bool>* c = g_sigint_target.load()) c->store(true);
}

bool on_main_thread() {
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

// Calls the Python progress callback from worker threads at most every 0.1 s (and at the
// end), one at a time; an exception in it cancels the render and is re-raised after.
struct ProgressRelay {
  py::object callback;
  std::atomic<bool>* cancel;
  std::mutex mutex;
  std::chrono::steady_clock::time_point last{};
  double last_fraction = -1.0;
  std::optional<py::error_already_set> error;

  void operator()(double fraction) {
    std::unique_lock lock(mutex, std::try_to_lock);
    if (!lock.owns_lock() || error) return;
    const auto now = std::chrono::steady_clock::now();
    if (fraction < 1.0 && (now - last < std::chrono::milliseconds(100) || fraction <= last_fraction)) return;
    last = now;
    last_fraction = fraction;
    py::gil_scoped_acquire gil;
    try {
      callback(fraction);
    } catch (py::error_already_set& e) {
      error = std::move(e);
      cancel->store(true);
    }
  }
};

PyRenderResult render_scene(const PyScene& s, int64_t spp, double time, std::optional<uint64_t> seed,
                            const std::optional<std::vector<int>>& crop, int threads, const std::string& direct,
                            const std::string& mis, const py::object& progress) {
  RenderOptions ro;
  ro.spp = spp;
  ro.time_limit = time;
  ro.threads = threads;
  if (spp < 0) throw py::value_error("spp must be >= 0 (0: the scene's), got " + std::to_string(spp));
  if (time < 0.0) throw py::value_error("time must be >= 0 seconds");
  if (threads < 0) throw py::value_error("threads must be >= 0, got " + std::to_string(threads));
  if (crop) {
    if (crop->size() != 4) throw py::value_error("crop: expected (x, y, w, h)");
    ro.crop = {(*crop)[0], (*crop)[1], (*crop)[2], (*crop)[3]};
  }
  if (direct == "mis") ro.direct_mode = DirectMode::Mis;
  else if (direct == "light") ro.direct_mode = DirectMode::LightOnly;
  else if (direct == "bsdf") ro.direct_mode = DirectMode::BsdfOnly;
  else throw py::value_error("direct: unknown '" + direct + "' (mis, light, bsdf)");
  if (mis == "power") ro.heuristic = MisHeuristic::Power;
  else if (mis == "balance") ro.heuristic = MisHeuristic::Balance;
  else throw py::value_error("mis: unknown '" + mis + "' (power, balance)");
  ro.seed = seed ? *seed : static_cast<uint64_t>(s.desc.sensor.seed);

  std::atomic<bool> cancel{false};
  ro.cancel = &cancel;
  std::unique_ptr<ProgressRelay> relay;
  if (!progress.is_none()) {
    relay.reset(new ProgressRelay{progress, &cancel, {}, {}, -1.0, std::nullopt});
    ro.progress = [r = relay.get()](double f) { (*r)(f); };
  }
  const bool handle_sigint = on_main_thread();

  CausticMap caustics;
  RenderResult result;
  NdfCounters ndf;
  {
    py::gil_scoped_release release;
    void (*previous)(int) = SIG_DFL;
    if (handle_sigint) {
      g_sigint_target.store(&cancel);
      previous = std::signal(SIGINT, on_sigint);
    }
    struct Restore {
      bool active;
      void (*handler)(int);
      ~Restore() {
        if (!active) return;
        std::signal(SIGINT, handler);
        g_sigint_target.store(nullptr);
      }
    } restore{handle_sigint, previous};
    prepare_caustics(*s.scene, s.desc, ro, &caustics);
    const NdfCounters before = ndf_counters_total();
    result = render(*s.scene, ro);
    ndf = ndf_counters_total() - before;
  }
  if (relay && relay->error) throw std::move(*relay->error);

  const RenderStats& st = result.stats;
  PyRenderResult out;
  out.image = image_to_array(result.film.develop());
  out.stats = py::dict("spp"_a = st.spp, "seconds"_a = st.seconds, "rays"_a = st.rays, "samples"_a = st.samples,
                       "interrupted"_a = st.interrupted,
                       "ndf"_a = py::dict("queries"_a = ndf.queries, "nodes_visited"_a = ndf.nodes_visited,
                                          "triangles_tested"_a = ndf.triangles_tested,
                                          "triangles_integrated"_a = ndf.triangles_integrated));
  Defines& meta = out.metadata;
  meta["glint:scene"] = s.path;
  meta["glint:spp"] = std::to_string(st.spp);
  meta["glint:seed"] = std::to_string(ro.seed);
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.6g", st.seconds);
  meta["glint:render_time"] = seconds;
  meta["glint:integrator"] = "path max_depth=" + std::to_string(s.desc.integrator.max_depth) +
                             " rr_depth=" + std::to_string(s.desc.integrator.rr_depth) + " direct=" + direct +
                             " mis=" + mis;
  meta["glint:film"] = std::to_string(s.desc.sensor.width) + " " + std::to_string(s.desc.sensor.height);
  meta["glint:rays"] = std::to_string(st.rays);
  meta["glint:glints"] = s.glints ? "on" : "off";
  meta["glint:snee"] = !s.desc.integrator.snee.enabled ? "off"
                       : s.desc.integrator.snee.pruning == SneePruning::Walter ? "walter" : "on";
  if (crop)
    meta["glint:crop"] = std::to_string(ro.crop.x) + " " + std::to_string(ro.crop.y) + " " +
                         std::to_string(ro.crop.width) + " " + std::to_string(ro.crop.height);
  if (!s.defines.empty()) {
    std::string d;
    for (const auto& [k, v] : s.defines) d += (d.empty() ? "" : " ") + k + "=" + v;
    meta["glint:defines"] = d;
  }
  if (st.interrupted) meta["glint:interrupted"] = "true";
  return out;
}

}  // namespace

void bind_render(py::module_& m) {
  py::class_<PyScene>(m, "Scene", "A scene loaded from a Mitsuba 3 XML file (docs/scene-format.md).")
      .def_readonly("path", &PyScene::path)
      .def_readonly("defines", &PyScene::defines)
      .def_readonly("glints", &PyScene::glints)
      .def_property_readonly("width", [](const PyScene& s) { return s.desc.sensor.width; })
      .def_property_readonly("height", [](const PyScene& s) { return s.desc.sensor.height; })
      .def_property_readonly("spp", [](const PyScene& s) { return s.desc.sensor.sample_count; })
      .def_property_readonly("seed", [](const PyScene& s) { return s.desc.sensor.seed; })
      .def_property_readonly("snee", [](const PyScene& s) { return s.desc.integrator.snee.enabled; })
      .def_property_readonly("triangle_count", [](const PyScene& s) { return s.scene->triangle_count(); })
      .def_property_readonly("light_count", [](const PyScene& s) { return s.scene->lights().size(); })
      .def("__repr__", [](const PyScene& s) {
        return "<glint.Scene " + s.path + ": " + std::to_string(s.desc.sensor.width) + "x" +
               std::to_string(s.desc.sensor.height) + ">";
      });
  py::class_<PyRenderResult>(m, "RenderResult", "An image (H×W×3 float32), its stats and its glint:* metadata.")
      .def_readonly("image", &PyRenderResult::image)
      .def_readonly("stats", &PyRenderResult::stats)
      .def_readonly("metadata", &PyRenderResult::metadata);
  m.def("_load_scene", &load_scene, "path"_a, "defines"_a, "glints"_a, "snee"_a, "map_cache"_a);
  m.def("_render", &render_scene, "scene"_a, "spp"_a, "time"_a, "seed"_a, "crop"_a, "threads"_a, "direct"_a,
        "mis"_a, "progress"_a);
}

}  // namespace glint::python
