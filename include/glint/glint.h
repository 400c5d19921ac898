// glint/glint.h — the public API in one include.
#pragma once

#include <glint/core/error.h>
#include <glint/core/math.h>
#include <glint/core/rng.h>
#include <glint/io/image.h>
#include <glint/ndf/footprint.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/normal_map.h>
#include <glint/ndf/slope.h>
#include <glint/ndf/slope_tree.h>
#include <glint/ndf/smooth_solve.h>
#include <glint/ndf/triangle_integral.h>
#include <glint/ndf/triangle_sampling.h>
#include <glint/render/accel.h>
#include <glint/render/bsdfs.h>
#include <glint/render/camera.h>
#include <glint/render/fresnel.h>
#include <glint/render/mesh.h>
#include <glint/render/mesh_io.h>
#include <glint/render/microfacet.h>
#include <glint/render/ray.h>
#include <glint/render/ray_differentials.h>
#include <glint/render/scene_desc.h>
#include <glint/render/shapes.h>
