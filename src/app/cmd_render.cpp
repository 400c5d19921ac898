// `glint render scene.xml`: renders a Mitsuba-format scene to a float EXR (with the render's
// metadata) and an sRGB PNG preview. Ctrl-C, SIGTERM and SIGHUP stop the render and save
// what it has, with the state `--resume` continues (checkpoint.h); `--checkpoint SECONDS`
// saves both periodically.
#include "checkpoint.h"
#include "commands.h"
#include "output_path.h"
#include "paths.h"
#include "progress.h"

#include <glint/core/error.h>
#include <glint/core/memory_limit.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include "core/text.h"
#include "ndf/ndf_counters.h"
#include <glint/render/glint_map.h>
#include <glint/render/scene.h>
#include <glint/scene_io/gltf_io.h>
#include <glint/scene_io/obj_materials.h>
#include <glint/snee/caustic_precompute.h>
#include <glint/transport/renderer.h>
#include <glint/transport/scene_render.h>

#include <sys/resource.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace glint::app {
namespace {

// Set by the signal handler (nothing else happens there): the render's cancel flag and
// which signal stopped it.
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  g_interrupted.store(true);
}

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

const char* signal_name(int sig) {
  return sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "SIGINT";
}

// Installs on_stop_signal for SIGINT, SIGTERM and SIGHUP for the scope's lifetime. Each
// handler is reset to the default on delivery (SA_RESETHAND): a second signal ends the
// process at once.
struct StopSignals {
  struct sigaction previous[3];
  StopSignals() {
    g_interrupted.store(false);
    g_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &sa, &previous[i]);
  }
  ~StopSignals() {
    for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &previous[i], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

struct RenderCliOptions {
  std::string scene;
  std::string output;
  int64_t spp = 0;
  double time = 0.0;
  int threads = 0;
  std::vector<int> crop;
  uint64_t seed = 0;
  bool seed_given = false;
  std::vector<std::string> defines;
  float exposure = 0.0f;
  bool no_png = false;
  std::string direct = "mis";
  std::string heuristic = "power";
  bool quiet = false;
  std::string glints = "on";
  bool glints_given = false;  // --glints on asked for: glTF assets' normal-mapped metals glint
  std::string snee;  // empty: the scene's integrator setting
  std::string map_cache;
  double checkpoint = 0.0;  // seconds between checkpoints; 0 = none
  bool resume = false;
};

std::map<std::string, std::string> parse_defines(const std::vector<std::string>& defs) {
  std::map<std::string, std::string> out;
  for (const std::string& d : defs) {
    const size_t eq = d.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error("-D " + d + ": expected name=value");
    out[d.substr(0, eq)] = d.substr(eq + 1);
  }
  return out;
}

double peak_memory_mib() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;  // Linux: KiB
}

std::string format_number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// The flags' RenderOptions, each flag it reads checked, and --checkpoint/--resume against
// --time (seed, cancel flag and progress are set by run_render).
RenderOptions render_options(const RenderCliOptions& o) {
  RenderOptions ro;
  ro.spp = o.spp;
  ro.time_limit = o.time;
  ro.threads = o.threads;
  if (o.spp < 0) throw Error("--spp must be > 0, got " + std::to_string(o.spp));
  if (o.spp > int64_t(std::numeric_limits<uint32_t>::max()))  // the film's per-pixel sample count
    throw Error("--spp must be at most " + std::to_string(std::numeric_limits<uint32_t>::max()) + ", got " +
                std::to_string(o.spp));
  if (o.time < 0.0) throw Error("--time must be > 0 seconds, got " + format_number(o.time));
  if (o.threads < 0) throw Error("--threads must be >= 0, got " + std::to_string(o.threads));
  if (!o.crop.empty()) ro.crop = {o.crop[0], o.crop[1], o.crop[2], o.crop[3]};
  if (o.direct == "mis") ro.direct_mode = DirectMode::Mis;
  else if (o.direct == "light") ro.direct_mode = DirectMode::LightOnly;
  else if (o.direct == "bsdf") ro.direct_mode = DirectMode::BsdfOnly;
  else throw Error("--direct: unknown '" + o.direct + "' (mis, light, bsdf)");
  if (o.heuristic == "power") ro.heuristic = MisHeuristic::Power;
  else if (o.heuristic == "balance") ro.heuristic = MisHeuristic::Balance;
  else throw Error("--mis: unknown '" + o.heuristic + "' (power, balance)");
  if (o.checkpoint < 0.0 || !std::isfinite(o.checkpoint))
    throw Error("--checkpoint must be > 0 seconds, got " + format_number(o.checkpoint));
  if (o.time > 0.0 && (o.checkpoint > 0.0 || o.resume))
    throw Error(std::string(o.resume ? "--resume" : "--checkpoint") +
                ": not with --time (how many samples a timed render takes depends on the machine); "
                "give --spp");
  return ro;
}

// The glint:* attributes of the output EXR (what merge and compare read back).
std::map<std::string, std::string> render_metadata(const RenderCliOptions& o, const SceneDesc& desc,
                                                   const RenderOptions& ro, const RenderStats& st) {
  std::map<std::string, std::string> meta{
      {"glint:scene", o.scene},
      {"glint:spp", std::to_string(st.spp)},
      {"glint:seed", std::to_string(ro.seed)},
      {"glint:render_time", format_number(st.seconds)},
      {"glint:film", std::to_string(desc.sensor.width) + " " + std::to_string(desc.sensor.height)},
      {"glint:integrator", "path max_depth=" + std::to_string(desc.integrator.max_depth) +
                               " rr_depth=" + std::to_string(desc.integrator.rr_depth) +
                               " direct=" + o.direct + " mis=" + o.heuristic},
      {"glint:rays", std::to_string(st.rays)},
      {"glint:glints", o.glints},
      {"glint:snee", !desc.integrator.snee.enabled ? "off"
                     : desc.integrator.snee.pruning == SneePruning::Walter ? "walter" : "on"}};
  if (!o.crop.empty())
    meta["glint:crop"] = std::to_string(o.crop[0]) + " " + std::to_string(o.crop[1]) + " " +
                         std::to_string(o.crop[2]) + " " + std::to_string(o.crop[3]);
  if (!o.defines.empty()) {
    std::string d;
    for (const std::string& s : o.defines) d += (d.empty() ? "" : " ") + s;
    meta["glint:defines"] = d;
  }
  if (st.interrupted) meta["glint:interrupted"] = "true";
  return meta;
}

// What a checkpoint must agree on with the run that resumes it (--threads, --exposure,
// --no-png, -q and --map-cache may differ).
std::map<std::string, std::string> resume_fields(const RenderCliOptions& o, const SceneDesc& desc,
                                                 const RenderOptions& ro) {
  std::string defines, crop;
  for (const std::string& d : o.defines) defines += (defines.empty() ? "" : " ") + d;
  for (int c : o.crop) crop += (crop.empty() ? "" : " ") + std::to_string(c);
  return {{"scene", o.scene},
          {"scene_hash", file_hash(o.scene)},
          {"defines", defines},
          {"seed", std::to_string(ro.seed)},
          {"spp", std::to_string(o.spp > 0 ? o.spp : desc.sensor.sample_count)},
          {"film", std::to_string(desc.sensor.width) + " " + std::to_string(desc.sensor.height)},
          {"crop", crop},
          {"direct", o.direct},
          {"mis", o.heuristic},
          {"glints", o.glints},
          {"snee", o.snee.empty() ? "scene" : o.snee}};
}

// The summary lines on stderr: throughput, memory, and the NDF query counters.
// `stopped_by`: the signal that stopped the render (0: it finished); `resume_state`: the
// checkpoint written beside the output, if any.
void print_render_summary(const std::string& output, const Image& image, const RenderStats& st,
                          const NdfCounters& ndf, int stopped_by, const std::string& resume_state) {
  const double mrays = st.seconds > 0.0 ? double(st.rays) / st.seconds * 1e-6 : 0.0;
  const double msamples = st.seconds > 0.0 ? double(st.samples) / st.seconds * 1e-6 : 0.0;
  std::string what = "wrote " + output;
  if (st.interrupted) {
    what = std::string("interrupted by ") + signal_name(stopped_by) + ", saved the partial image " + output;
    if (!resume_state.empty()) what += " and " + resume_state + " (continue with --resume)";
  }
  std::fprintf(stderr, "glint: %s: %dx%d, %lld spp in %.2f s (%.2f Msamples/s, %.1f Mrays/s), "
               "peak memory %.0f MiB\n",
               what.c_str(), image.width, image.height, static_cast<long long>(st.spp), st.seconds,
               msamples, mrays, peak_memory_mib());
  if (ndf.queries > 0) {
    const double q = double(ndf.queries);
    std::fprintf(stderr, "glint: ndf queries: %.4g (%.3g M/s, %.1f per sample), %.1f nodes/query, "
                 "%.1f triangles tested/query, %.1f integrated/query\n",
                 q, st.seconds > 0.0 ? q / st.seconds * 1e-6 : 0.0,
                 st.samples > 0 ? q / double(st.samples) : 0.0, double(ndf.nodes_visited) / q,
                 double(ndf.triangles_tested) / q, double(ndf.triangles_integrated) / q);
  }
}

void print_caustic_summary(const CausticMap& map) {
  const CausticPrecomputeStats& s = map.stats();
  std::fprintf(stderr, "glint: caustic boxes: %zu caster triangles, %zu lights, %llu boxes, BVH %.1f MiB, "
               "%.2f s (%.1f Mrays/s)", map.casters().size(), map.lights().size(),
               static_cast<unsigned long long>(s.boxes), double(s.bvh_bytes) / 1048576.0, s.seconds,
               s.seconds > 0.0 ? double(s.rays + s.coverage_rays) / s.seconds * 1e-6 : 0.0);
  if (s.outside_share >= 0.0) std::fprintf(stderr, ", %.2f%% of test rays outside their box", 100.0 * s.outside_share);
  if (s.triangles_skipped > 0)
    std::fprintf(stderr, ", %llu pairs below the activation threshold", static_cast<unsigned long long>(s.triangles_skipped));
  std::fprintf(stderr, "\n");
  for (const CausticLight& l : map.lights()) {
    std::vector<float> e;
    for (const CausticBox& b : l.bvh.boxes()) e.push_back(b.irradiance);
    std::sort(e.begin(), e.end());
    std::fprintf(stderr, "glint:   light %u: %zu boxes, irradiance median %.4g, max %.4g W/m², pruning threshold T = %.4g W/m²\n",
                 l.light, e.size(), double(e[e.size() / 2]), double(e.back()), double(l.threshold));
    if (!l.envmap.empty())
      std::fprintf(stderr, "glint:   light %u (envmap): %zu bright cells, %.4g sr, %.1f%% of its power\n", l.light,
                   l.envmap.cell_count(), l.envmap.solid_angle(), 100.0 * l.envmap.power_share());
  }
}

// The scene description of an XML file or a glTF asset (a glTF asset alone gets a camera and
// lights: gltf_io.h). A scene's glTF shapes and OBJ materials are expanded here so that their
// notes are printed with the scene's.
SceneDesc read_scene_desc(const RenderCliOptions& o) {
  const std::string map_cache = o.map_cache.empty() ? default_map_cache_dir() : o.map_cache;
  const std::string ext = lower_extension(o.scene);
  const bool gltf = ext == ".gltf" || ext == ".glb";
  if (gltf && !o.defines.empty()) throw Error("-D sets variables of XML scenes, not of glTF assets");
  SceneDesc desc = gltf ? gltf_scene(o.scene, o.glints_given && o.glints == "on", gltf_texture_dir(map_cache))
                        : parse_scene_file(o.scene, parse_defines(o.defines));
  expand_gltf_shapes(desc, gltf_texture_dir(map_cache));
  expand_obj_materials(desc);
  set_snee_mode(desc, o.snee, "--snee");
  if (!o.quiet)
    for (const std::string& note : desc.notes) std::fprintf(stderr, "glint: note: %s\n", note.c_str());
  return desc;
}

// The runtime scene, once the film it renders into is known to fit.
std::unique_ptr<Scene> load_scene(const RenderCliOptions& o, const SceneDesc& desc) {
  const int film_w = o.crop.empty() ? desc.sensor.width : o.crop[2];
  const int film_h = o.crop.empty() ? desc.sensor.height : o.crop[3];
  ensure_memory_fits(Film::peak_bytes(film_w, film_h),
                     "a " + std::to_string(film_w) + "x" + std::to_string(film_h) + " film");
  if (!o.quiet && o.spp == 0 && desc.sensor.sample_count != desc.sensor.requested_sample_count)
    std::fprintf(stderr, "glint: note: sample_count %lld rounded to %lld for this sampler type\n",
                 static_cast<long long>(desc.sensor.requested_sample_count),
                 static_cast<long long>(desc.sensor.sample_count));
  SceneLoadOptions load_options;
  if (o.glints == "on") load_options.glints = true;
  else if (o.glints == "off") load_options.glints = false;
  else throw Error("--glints: expected on or off, got '" + o.glints + "'");
  if (!o.map_cache.empty()) load_options.map_cache_dir = o.map_cache;
  return Scene::load(desc, load_options);
}

// The resume state of a render: what a checkpoint must match, and (with --resume) the one
// it continues from.
struct ResumeState {
  std::string path;  // <output>.checkpoint
  bool resumable = false;  // not a --time render
  std::map<std::string, std::string> fields;
  Checkpoint resumed;
  double seconds_before = 0.0;  // render time of the runs before this one

  // The fields to write with a film rendered for `seconds` in this run.
  std::map<std::string, std::string> fields_after(double seconds) const {
    std::map<std::string, std::string> f = fields;
    f["seconds"] = format_number(seconds_before + seconds);
    return f;
  }
};

ResumeState open_resume_state(const RenderCliOptions& o, const SceneDesc& desc, const RenderOptions& ro,
                              const std::string& output) {
  ResumeState state;
  state.path = checkpoint_path(output);
  state.resumable = o.time <= 0.0;
  if (state.resumable) state.fields = resume_fields(o, desc, ro);
  if (o.resume) {
    state.resumed = read_checkpoint(state.path);
    check_checkpoint_matches(state.path, state.resumed, state.fields);
    state.seconds_before = std::atof(state.resumed.fields["seconds"].c_str());
    if (!o.quiet)
      std::fprintf(stderr, "glint: resuming %s at %u spp\n", state.path.c_str(), state.resumed.film.min_count());
  }
  return state;
}

// The --checkpoint callback: the state first, then the image it came from, each atomic
// (--resume reads only the state). A checkpoint that cannot be written (disk full) is a
// warning: the render goes on and the next one tries again.
std::function<void(const Film&, int64_t)> checkpoint_writer(const RenderCliOptions& o, const SceneDesc& desc,
                                                            const RenderOptions& ro, const ResumeState& state,
                                                            const std::string& output,
                                                            std::chrono::steady_clock::time_point t_render) {
  return [&o, &desc, &ro, &state, output, t_render](const Film& film, int64_t spp_done) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_render).count();
    try {
      write_checkpoint(state.path, state.fields_after(t), film);
      RenderStats st;
      st.spp = spp_done;
      st.seconds = state.seconds_before + t;
      st.interrupted = true;
      std::map<std::string, std::string> meta = render_metadata(o, desc, ro, st);
      meta["glint:checkpoint"] = state.path;
      write_exr(output, film.develop(), meta);
    } catch (const Error& e) {
      std::fprintf(stderr, "glint: warning: checkpoint not saved: %s\n", e.what());
    }
  };
}

// The outputs of a finished or stopped render: a stopped one's resume state first (the film
// is whole again: no worker runs), then the EXR and its preview; a finished render's resume
// state is spent. Returns the image written.
Image write_render_outputs(const RenderCliOptions& o, const SceneDesc& desc, const RenderOptions& ro,
                           const ResumeState& state, const RenderResult& result, const std::string& output) {
  const RenderStats& st = result.stats;
  RenderStats total = st;  // glint:render_time: the runs' seconds together
  total.seconds += state.seconds_before;
  std::map<std::string, std::string> meta = render_metadata(o, desc, ro, total);
  if (st.interrupted && state.resumable) {
    write_checkpoint(state.path, state.fields_after(st.seconds), result.film);
    meta["glint:checkpoint"] = state.path;
  }
  if (o.resume) meta["glint:resumed_at_spp"] = std::to_string(state.resumed.film.min_count());
  Image image = result.film.develop();
  write_exr(output, image, meta);
  if (!o.no_png) write_png_preview(replace_extension(output, ".png"), image, o.exposure);
  if (!st.interrupted && state.resumable) {
    std::error_code ec;
    std::filesystem::remove(state.path, ec);
  }
  return image;
}

void run_render(const RenderCliOptions& o) {
  RenderOptions ro = render_options(o);
  const std::string output = o.output.empty() ? stem(o.scene) + ".exr" : o.output;
  check_output_path(output, ".exr", "-o");
  const StopSignals stop_signals;
  ro.cancel = &g_interrupted;

  const auto t_load = std::chrono::steady_clock::now();
  const SceneDesc desc = read_scene_desc(o);
  ro.seed = o.seed_given ? o.seed : static_cast<uint64_t>(desc.sensor.seed);
  const std::unique_ptr<Scene> scene = load_scene(o, desc);
  const double load_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load).count();
  const ResumeState state = open_resume_state(o, desc, ro, output);
  if (o.resume) ro.resume = &state.resumed.film;
  if (!o.quiet)
    std::fprintf(stderr, "glint: %s: %zu triangles, %zu lights, %dx%d, loaded in %.2f s\n",
                 o.scene.c_str(), scene->triangle_count(), scene->lights().size(),
                 desc.sensor.width, desc.sensor.height, load_seconds);

  // Caustic NEE: the boxes of every caustic light, before the first sample.
  CausticMap caustics;
  if (desc.integrator.snee.enabled) {
    Progress pre("caustic boxes", 1);
    prepare_caustics(*scene, desc, ro, &caustics,
                     o.quiet ? std::function<void(double)>() : [&](double f) { pre.update(f); });
    if (!o.quiet) pre.finish();
    if (!o.quiet && !caustics.casters().empty()) print_caustic_summary(caustics);
  }

  Progress progress("rendering", 1);
  if (!o.quiet) ro.progress = [&](double f) { progress.update(f); };
  const auto t_render = std::chrono::steady_clock::now();
  if (o.checkpoint > 0.0) {
    ro.checkpoint_interval = o.checkpoint;
    ro.checkpoint = checkpoint_writer(o, desc, ro, state, output, t_render);
  }
  const NdfCounters ndf_before = ndf_counters_total();
  const RenderResult result = render(*scene, ro);
  const NdfCounters ndf = ndf_counters_total() - ndf_before;
  if (!o.quiet) progress.finish();

  const Image image = write_render_outputs(o, desc, ro, state, result, output);
  const bool saved_state = result.stats.interrupted && state.resumable;
  const int sig = g_signal.load();
  print_render_summary(output, image, result.stats, ndf, sig, saved_state ? state.path : std::string());
  if (result.stats.interrupted) throw Interrupted{sig != 0 ? sig : SIGINT};
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto opts = std::make_shared<RenderCliOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene (Mitsuba 3 XML subset, docs/scene-format.md)");
  cmd->add_option("scene", opts->scene, "Scene file")->required();
  cmd->add_option("-o,--output", opts->output,
                  "Output EXR (a PNG preview is written beside it); default <scene name>.exr");
  cmd->add_option("--spp", opts->spp, "Samples per pixel (default: the scene's sample_count; "
                                      "with --time: the most to take)");
  cmd->add_option("--time", opts->time, "Render for about this many seconds, caustic precomputation included "
                                        "(equal-time comparisons)");
  cmd->add_option("--threads", opts->threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--crop", opts->crop, "Render only the window X Y W H of the film")
      ->expected(4)
      ->allow_extra_args(false);  // not greedy: the scene may follow
  cmd->add_option("--seed", opts->seed, "Seed of the sample streams (default: the sampler's seed)")
      ->each([opts](const std::string&) { opts->seed_given = true; });
  cmd->add_option("-D,--define", opts->defines, "Set a scene variable: name=value (overrides <default>)");
  cmd->add_option("--exposure", opts->exposure, "PNG preview exposure in stops")->capture_default_str();
  cmd->add_flag("--no-png", opts->no_png, "Do not write the PNG preview");
  cmd->add_option("--direct", opts->direct,
                  "Direct lighting: mis (NEE + BSDF sampling), light (NEE only), bsdf (BSDF sampling only)")
      ->capture_default_str();
  cmd->add_option("--mis", opts->heuristic, "MIS heuristic: power or balance")->capture_default_str();
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress line");
  cmd->add_option("--glints", opts->glints,
                  "on: glint BSDFs filter the normal map over each pixel's footprint; off: plain "
                  "normal-mapped microfacets (the baseline). For a glTF asset, --glints on makes its "
                  "normal-mapped metals glint BSDFs")
      ->capture_default_str()
      ->each([opts](const std::string&) { opts->glints_given = true; });
  cmd->add_option("--snee", opts->snee,
                  "Caustic NEE: on (stochastic pruning), walter (Walter et al. 2009 pruning) or off "
                  "(default: the scene's `snee` integrator parameter, on)");
  cmd->add_option("--map-cache", opts->map_cache,
                  "Directory for generated glint normal maps (default $GLINT_MAP_CACHE or normalmaps/cache)");
  cmd->add_option("--checkpoint", opts->checkpoint,
                  "Every SECONDS, save the image so far to the output and the state --resume continues "
                  "to <output>.checkpoint (both atomically); not with --time");
  cmd->add_flag("--resume", opts->resume,
                "Continue the render stopped (signal, kill after a checkpoint) with these same arguments "
                "from <output>.checkpoint: the same image as an uninterrupted render");
  cmd->callback([opts]() { run_render(*opts); });
}

}  // namespace glint::app
