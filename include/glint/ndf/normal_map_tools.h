// glint/ndf/normal_map_tools.h — summaries and previews of a normal map.
#pragma once

#include <glint/io/image.h>
#include <glint/ndf/normal_map.h>

namespace glint {

struct SlopeStats {
  double sum = 0;  // of |slope|
  double max = 0;
};

// Sum and maximum of |slope| over the texels (in parallel; the sum's rounding may depend
// on the thread count).
SlopeStats slope_stats(const NormalMap& map);

// The (n + 1) / 2 colour encoding of 8-bit normal maps, as an RGB image in [0, 1].
Image normal_colours(const NormalMap& map);

}  // namespace glint
