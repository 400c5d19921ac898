// glint/ndf.h — the NDF library (target glint::ndf) in one include: slope space and GGX,
// the closed-form triangle integral and its sampling, the smooth solve, normal maps and
// their generators, slope histograms, footprints, the slope quad-tree and NDF queries, and
// the core utilities and image reading they stand on. Depends on GLM, oneTBB, OpenImageIO.
#pragma once

#include <glint/core/error.h>
#include <glint/core/frame.h>
#include <glint/core/math.h>
#include <glint/core/rng.h>
#include <glint/core/sampling.h>
#include <glint/io/image.h>
#include <glint/ndf/footprint.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_image.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/normal_map.h>
#include <glint/ndf/normal_map_tools.h>
#include <glint/ndf/slope.h>
#include <glint/ndf/slope_histogram.h>
#include <glint/ndf/slope_tree.h>
#include <glint/ndf/smooth_solve.h>
#include <glint/ndf/triangle_integral.h>
#include <glint/ndf/triangle_sampling.h>
