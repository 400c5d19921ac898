// tests/image/test_exr.cpp — EXR writing of normal maps (write_normal_map_exr), read back
// by NormalMap::load.
#include <glint/image/exr.h>
#include <glint/ndf/normal_map.h>

#include "support/scratch.h"

#include <gtest/gtest.h>

#include <string>

namespace glint {
namespace {

TEST(NormalMap, ExrSaveLoadRoundTrip) {
  const std::string dir = test::scratch_dir("exr");
  NormalMap map(17, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 17; ++x) map.set_slope(x, y, {0.1f * float(x - 8), 0.37f * float(y - 4)});
  write_normal_map_exr(dir + "/m.exr", map);
  NormalMapLoadReport report;
  NormalMap back = NormalMap::load(dir + "/m.exr", {}, &report);
  EXPECT_TRUE(report.was_float);
  EXPECT_EQ(report.bits_per_channel, 32);
  ASSERT_EQ(back.width(), 17);
  ASSERT_EQ(back.height(), 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 17; ++x) {
      EXPECT_NEAR(back.slope_at(x, y).x, map.slope_at(x, y).x, 2e-6f);
      EXPECT_NEAR(back.slope_at(x, y).y, map.slope_at(x, y).y, 2e-6f);
    }
}

}  // namespace
}  // namespace glint
