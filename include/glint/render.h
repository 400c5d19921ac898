// glint/render.h — the renderer library (target glint::render, on top of glint::ndf) in one
// include: EXR output, scene files and meshes, the runtime scene (camera, BSDFs, materials,
// lights, film), and light transport (strategies, the path tracer, the renderer).
#pragma once

#include <glint/ndf.h>

#include <glint/image/exr.h>
#include <glint/scene_io/mesh.h>
#include <glint/scene_io/mesh_io.h>
#include <glint/scene_io/scene_desc.h>
#include <glint/scene_io/snee_settings.h>
#include <glint/render/bsdf_sample.h>
#include <glint/render/bsdfs.h>
#include <glint/render/camera.h>
#include <glint/render/caster_geometry.h>
#include <glint/render/film.h>
#include <glint/render/fresnel.h>
#include <glint/render/glint_bsdf.h>
#include <glint/render/glint_map.h>
#include <glint/render/interaction.h>
#include <glint/render/lights.h>
#include <glint/render/material.h>
#include <glint/render/microfacet.h>
#include <glint/render/pixel_sample.h>
#include <glint/render/ray.h>
#include <glint/render/ray_differentials.h>
#include <glint/render/scene.h>
#include <glint/render/shapes.h>
#include <glint/render/slope_lobe.h>
#include <glint/render/texture.h>
#include <glint/snee/caster_set.h>
#include <glint/snee/caustic_bvh.h>
#include <glint/snee/caustic_map.h>
#include <glint/snee/caustic_precompute.h>
#include <glint/snee/specular_triangle.h>
#include <glint/snee/walter_bvh.h>
#include <glint/transport/caustic_nee.h>
#include <glint/transport/glint_nee.h>
#include <glint/transport/path_tracer.h>
#include <glint/transport/renderer.h>
#include <glint/transport/scene_render.h>
#include <glint/transport/sampler.h>
#include <glint/transport/standard_nee.h>
#include <glint/transport/strategy.h>
