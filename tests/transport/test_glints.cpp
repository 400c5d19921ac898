// tests/transport/test_glints.cpp — glint materials through the whole renderer: a flat map
// renders as the rough conductor, and glint images converge to the plain normal-mapped
// baseline (`--glints off`) for rough and smooth microfacets (DESIGN §6).
#include "render_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace glint::test {
namespace {

constexpr int kRes = 32, kGrid = 8;

// The plate fills the view: a footprint straddling a geometric edge would integrate texels
// where the surface is not (the map wraps), which the plain baseline never sees. Tiling 4:
// ~6 texels per pixel, so the footprint (σ/√2 px) is not clamped to its 1-texel minimum,
// which blurs close-ups on purpose (measured: block means up to 50% off at 0.7 texel/px).
std::string plate_scene(const std::string& bsdf) {
  return scene_xml("<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/>"
                   "<rotate x=\"1\" angle=\"-90\"/></transform>" + bsdf + "</shape>\n"
                   "<shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"2.2\" z=\"-2\"/>"
                   "<float name=\"radius\" value=\"0.3\"/><emitter type=\"area\"><rgb name=\"radiance\" "
                   "value=\"20\"/></emitter></shape>\n",
                   "0, 3, 3", "0, 0, 0", kRes, kRes, 30.0, 2, "gaussian");
}

std::string glint_bsdf(const std::string& map, double alpha) {
  return "<bsdf type=\"glint\"><string name=\"normalmap\" value=\"" + map + "\"/><float name=\"alpha\" value=\"" +
         std::to_string(alpha) + "\"/><float name=\"tiling\" value=\"4\"/><string name=\"material\" "
         "value=\"Cu\"/></bsdf>";
}

std::unique_ptr<Scene> load(const std::string& xml, bool glints) {
  SceneLoadOptions options;
  options.glints = glints;
  options.map_cache_dir = GLINT_TEST_TMP_DIR "/glint-maps";
  return Scene::load(parse_scene_string(xml, GLINT_SOURCE_DIR "/tests/data/scenes", {}, "glints.xml"), options);
}

// Block means (kGrid × kGrid blocks, then the whole image last) of the red+green+blue sum,
// over independent seeds: mean and standard error per block.
struct BlockStats {
  std::vector<double> mean, se;
};

BlockStats block_stats(const Scene& scene, int seeds, int64_t spp, uint64_t seed0) {
  const int n = kGrid * kGrid + 1, bw = kRes / kGrid;
  std::vector<double> s1(n, 0.0), s2(n, 0.0);
  for (int k = 0; k < seeds; ++k) {
    const Image img = render_image(scene, spp, seed0 + uint64_t(k));
    std::vector<double> v(n, 0.0);
    for (int y = 0; y < kRes; ++y)
      for (int x = 0; x < kRes; ++x) {
        const double c = double(img.at(x, y, 0)) + img.at(x, y, 1) + img.at(x, y, 2);
        v[(y / bw) * kGrid + x / bw] += c / (bw * bw);
        v[n - 1] += c / (kRes * kRes);
      }
    for (int b = 0; b < n; ++b) {
      s1[b] += v[b];
      s2[b] += v[b] * v[b];
    }
  }
  BlockStats st{std::vector<double>(n), std::vector<double>(n)};
  for (int b = 0; b < n; ++b) {
    st.mean[b] = s1[b] / seeds;
    st.se[b] = std::sqrt(std::max(0.0, (s2[b] / seeds - sqr(st.mean[b])) / (seeds - 1)));
  }
  return st;
}

// The whole image's mean within 3 standard errors (the criterion); each of the 64
// blocks within 4.5 (64 comparisons of t statistics with 15 degrees of freedom: 4.5 keeps a
// false alarm below ~2% for the family, 3 would fail ~10% of correct runs).
void expect_agree(const BlockStats& a, const BlockStats& b, const std::string& what) {
  const int n = static_cast<int>(a.mean.size());
  int nonzero = 0;
  // An absolute floor of 1% of the image mean per block: the footprint's truncation (3σ_fp)
  // reaches about a pixel beyond the jitter's (4σ = 2 px), so glints leak a trace of light
  // into blocks the baseline never lights (seen: 0.0013 where the image mean is 0.3).
  const double floor = 0.01 * b.mean[n - 1];
  for (int i = 0; i < n; ++i) {
    const double se = std::hypot(a.se[i], b.se[i]) + (i == n - 1 ? 0.0 : floor);
    const double z = std::abs(a.mean[i] - b.mean[i]) / (se + 1e-9);
    if (a.mean[i] > 1e-3) ++nonzero;
    if (i == n - 1) {
      EXPECT_LT(z, 3.0) << what << ": image mean " << a.mean[i] << " vs " << b.mean[i] << " ± " << se;
    } else {
      EXPECT_LT(z, 4.5) << what << ": block " << i << " " << a.mean[i] << " vs " << b.mean[i] << " ± " << se;
    }
  }
  EXPECT_GT(nonzero, 16) << what << ": the light must reach a good part of the image";
}

TEST(Glints, FlatMapRendersAsTheRoughConductor) {
  const auto glint = load(plate_scene(glint_bsdf("flat:64", 0.15)), true);
  const auto rough = load(plate_scene("<bsdf type=\"roughconductor\"><string name=\"material\" value=\"Cu\"/>"
                                      "<float name=\"alpha\" value=\"0.15\"/></bsdf>"), true);
  expect_agree(block_stats(*glint, 16, 8, 100), block_stats(*rough, 16, 8, 200), "flat glint vs roughconductor");
}

TEST(Glints, RoughGlintsConvergeToGlintsOff) {
  const std::string xml = plate_scene(glint_bsdf("bumps:128:seed=2", 0.03));
  expect_agree(block_stats(*load(xml, true), 16, 8, 300), block_stats(*load(xml, false), 16, 64, 400),
               "rough glints on vs off");
}

TEST(Glints, SmoothGlintsConvergeToGlintsOff) {
  // α = 0: the plain baseline is a mirror microfacet per point (only BSDF sampling finds the
  // light); the glint material evaluates the smooth Jacobian (§5.4) by light sampling.
  // Smooth glints take area lights by light sampling alone (no MIS: glint_bsdf.h), which is
  // noisy where flat facets mirror a large light: more samples than the rough case.
  const std::string xml = plate_scene(glint_bsdf("bumps:128:seed=2", 0.0));
  expect_agree(block_stats(*load(xml, true), 16, 48, 500), block_stats(*load(xml, false), 16, 64, 600),
               "smooth glints on vs off");
}

}  // namespace
}  // namespace glint::test
