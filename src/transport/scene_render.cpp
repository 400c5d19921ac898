// The CLI's and the Python module's shared steps before a render (scene_render.h).
#include <glint/transport/scene_render.h>

#include <glint/core/error.h>
#include <glint/snee/caustic_precompute.h>

#include <algorithm>

namespace glint {

void set_snee_mode(SceneDesc& desc, const std::string& mode, const std::string& label) {
  if (mode == "off") {
    desc.integrator.snee.enabled = false;
  } else if (mode == "on" || mode == "walter") {
    desc.integrator.snee.enabled = true;
    desc.integrator.snee.pruning = mode == "on" ? SneePruning::Stochastic : SneePruning::Walter;
  } else if (!mode.empty()) {
    throw Error(label + ": expected on, off or walter, got '" + mode + "'");
  }
}

std::vector<bool> caster_flags(const SceneDesc& desc) {
  std::vector<bool> casts;
  for (const ShapeDesc& s : desc.shapes) casts.push_back(s.caustics);
  return casts;
}

void prepare_caustics(const Scene& scene, const SceneDesc& desc, RenderOptions& options,
                      CausticMap* caustics, const std::function<void(double)>& progress) {
  if (!desc.integrator.snee.enabled) return;
  *caustics = precompute_caustics(scene, desc.integrator.snee, caster_flags(desc), progress);
  options.caustics = caustics;
  options.snee = desc.integrator.snee;
  if (options.time_limit > 0.0)
    options.time_limit = std::max(options.time_limit - caustics->stats().seconds, 1e-3);
}

}  // namespace glint
