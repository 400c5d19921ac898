// glint/transport/scene_render.h — the steps `glint render` takes between loading a scene
// and rendering it, for every front end (the CLI, the Python module): the caustic NEE
// choice, and caustic NEE's precomputation folded into the render options.
#pragma once

#include <glint/render/scene.h>
#include <glint/scene_io/scene_desc.h>
#include <glint/snee/caustic_map.h>
#include <glint/transport/renderer.h>

#include <functional>
#include <string>
#include <vector>

namespace glint {

// Sets the scene's caustic NEE from a mode name: "on" (stochastic pruning), "walter"
// (Walter et al. 2009 pruning) or "off"; "" keeps the scene's `snee` setting. Throws
// glint::Error "<label>: expected on, off or walter, got '<mode>'".
void set_snee_mode(SceneDesc& desc, const std::string& mode, const std::string& label = "snee");

// Per scene mesh: whether its shape casts caustics (the shape's `caustics` flag).
std::vector<bool> caster_flags(const SceneDesc& desc);

// With caustic NEE on in `desc`: precomputes the boxes of every caustic light into
// *caustics and points `options` at them (options.caustics, options.snee). A time limit is
// the whole job's budget, so the precomputation's time is taken from it (at least 1 ms is
// left). progress(fraction) is called from worker threads. With caustic NEE off, nothing
// changes. *caustics must outlive the render.
void prepare_caustics(const Scene& scene, const SceneDesc& desc, RenderOptions& options,
                      CausticMap* caustics, const std::function<void(double)>& progress = {});

}  // namespace glint
