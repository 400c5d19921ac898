// tests/support/snee_agreement.h — PT + caustic NEE against PT on a whole image (the check
// that caustic NEE's partition with the path tracer keeps the expectation), and the caster
// vertex of a path through a box, for the partition's weights.
#pragma once

#include <glint/snee/caustic_map.h>
#include <glint/transport/renderer.h>
#include <glint/transport/strategy.h>

#include "support/estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace glint::test {

// PT + caustic NEE against PT on the scene's image over `seeds` independent renders of each:
// 4 × 4 block sums and the total agree (z-tests, each mean's standard error over the seeds),
// the total within energy_tol. Returns the path tracer's mean image sum (RGB). The path tracer takes spp_pt samples, many more than caustic
// NEE's spp_snee: caustic paths from a small light are rare and heavy-tailed for it, and
// with too few its typical mean falls short and its spread is underestimated.
inline double expect_snee_agrees_with_pt(const Scene& scene, const CausticMap& map, const SneeSettings& s, int seeds,
                                int spp_pt, int spp_snee, double energy_tol) {
  constexpr int kBlocks = 4;
  // [0] PT, [1] PT + caustic NEE: per seed, the RGB sums of each block and of the image.
  test::MeanEstimator<> blocks[2][kBlocks * kBlocks], totals[2];
  for (int seed = 0; seed < seeds; ++seed) {
    RenderOptions o;
    o.spp = spp_pt;
    o.seed = uint64_t(seed) + 1;
    const Image pt = render(scene, o).film.develop();
    o.spp = spp_snee;
    o.caustics = &map;
    o.snee = s;
    o.seed = uint64_t(seed) + 1001;
    const Image sn = render(scene, o).film.develop();
    double block[2][kBlocks * kBlocks] = {};
    for (int y = 0; y < pt.height; ++y)
      for (int x = 0; x < pt.width; ++x) {
        const int b = (y * kBlocks / pt.height) * kBlocks + x * kBlocks / pt.width;
        for (int c = 0; c < 3; ++c) {
          block[0][b] += pt.at(x, y, c);
          block[1][b] += sn.at(x, y, c);
        }
      }
    for (int k = 0; k < 2; ++k) {
      double total = 0.0;
      for (int b = 0; b < kBlocks * kBlocks; ++b) {
        blocks[k][b].add(block[k][b]);
        total += block[k][b];
      }
      totals[k].add(total);
    }
  }
  // z of PT + caustic NEE against PT, each mean's standard error over the seeds.
  auto z_of = [](const test::MeanEstimator<>& pt, const test::MeanEstimator<>& sn) {
    const test::Estimate<> a = pt.estimate(test::StderrDivisor::NMinus1), b = sn.estimate(test::StderrDivisor::NMinus1);
    return (b.mean - a.mean) / std::sqrt(a.stderr_ * a.stderr_ + b.stderr_ * b.stderr_);
  };
  double max_z = 0.0, mean_z2 = 0.0;
  for (int b = 0; b < kBlocks * kBlocks; ++b) {
    const double z = z_of(blocks[0][b], blocks[1][b]);
    EXPECT_LT(std::abs(z), 4.5) << "block " << b;  // t with 15 degrees of freedom (16 seeds): p ≈ 4e-4
    max_z = std::max(max_z, std::abs(z));
    mean_z2 += z * z / (kBlocks * kBlocks);
  }
  const test::Estimate<> pt = totals[0].estimate(test::StderrDivisor::NMinus1),
                         sn = totals[1].estimate(test::StderrDivisor::NMinus1);
  const double z_total = z_of(totals[0], totals[1]);
  std::printf("blocks: max |z| %.2f, mean z² %.2f; total PT %.6g ± %.3f%%, PT + SNEE %.6g ± %.3f%%, "
              "ratio %.5f (z %.2f)\n", max_z, mean_z2, pt.mean, 100.0 * pt.stderr_ / pt.mean, sn.mean,
              100.0 * sn.stderr_ / sn.mean, sn.mean / pt.mean, z_total);
  EXPECT_LT(mean_z2, 2.5);
  EXPECT_LT(std::abs(z_total), 4.0);
  EXPECT_NEAR(sn.mean / pt.mean, 1.0, energy_tol);
  return pt.mean;
}

// The vertex a BSDF sample left caster point p_s of box's triangle from, reached from
// p_before on mesh `receiver_mesh` (a non-delta sample of density 1).
inline PrevVertex caster_vertex(const CausticMap& map, const CausticBox& box, uint32_t receiver_mesh, glm::vec3 p_s,
                                glm::vec3 p_before) {
  PrevVertex prev;
  prev.is_camera = false;
  prev.is_delta = false;
  prev.depth = 2;
  prev.mesh_id = map.casters().mesh_of(box.triangle);
  prev.prim_id = map.casters().prim_of(box.triangle);
  prev.is_transmission = box.refracted;
  prev.mesh_before = receiver_mesh;
  prev.p = p_s;
  prev.p_before = p_before;
  prev.pdf = 1.0f;
  return prev;
}

}  // namespace glint::test
