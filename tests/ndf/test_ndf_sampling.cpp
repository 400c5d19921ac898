// Sampling from the footprint and the filtered NDF (docs/method.md §7):
// χ² of every sampler against its pdf.
#include "support/chi2.h"

#include <glint/core/rng.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/slope.h>
#include <glint/ndf/triangle_integral.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <tuple>

namespace glint {
namespace {

// Discrete χ² of FootprintKernel::sample over the footprint's triangles: expected counts
// N · W_i · area_i / Z.
TEST(FootprintSampling, TriangleFrequenciesMatchWeights) {
  const int n = 150000;
  // The last footprint has more rows than the kernel caches (its walking path).
  for (auto [sigma, aniso] : {std::tuple{1.0, 1.0}, std::tuple{2.5, 0.3}, std::tuple{30.0, 0.0011}}) {
    Footprint f = Footprint::isotropic_texels({0.501, 0.2}, sigma, 1024, 1024);
    f.covariance[0][0] *= aniso;
    f.covariance[0][1] = f.covariance[1][0] = 0.3 * std::sqrt(f.covariance[0][0] * f.covariance[1][1]);
    FootprintKernel k(f, 1024, 1024);
    Rng rng(17);
    std::map<std::tuple<int64_t, int64_t, int>, int> counts;
    for (int s = 0; s < n; ++s) {
      FootprintSample fs = k.sample({rng.next_double(), rng.next_double(), rng.next_double()});
      TexelTriangle at = FootprintKernel::triangle_at(fs.t);
      ASSERT_EQ(std::tie(at.i, at.j, at.k), std::tie(fs.triangle.i, fs.triangle.j, fs.triangle.k));
      ++counts[{fs.triangle.i, fs.triangle.j, fs.triangle.k}];
    }
    double chi2 = 0.0;
    int cells = 0;
    double expected_total = 0.0;
    for (int64_t j = k.cell_lo().y; j <= k.cell_hi().y; ++j)
      for (int64_t i = k.cell_lo().x; i <= k.cell_hi().x; ++i)
        for (int t = 0; t < 2; ++t) {
          TexelTriangle tri{i, j, t};
          double e = n * 0.5 * k.pdf(tri);
          auto it = counts.find({i, j, t});
          double o = it == counts.end() ? 0.0 : it->second;
          if (e == 0.0) {
            ASSERT_EQ(o, 0.0) << "sample in a zero-weight triangle";
            continue;
          }
          expected_total += e;
          chi2 += (o - e) * (o - e) / e;
          ++cells;
        }
    EXPECT_NEAR(expected_total, n, 1e-6 * n);
    double p = test::chi2_survival(chi2, cells - 1);
    EXPECT_GT(p, 0.005) << "sigma " << sigma << " chi2 " << chi2 << " cells " << cells;
  }
}

struct SmallMap {
  std::unique_ptr<NormalMap> map;
  std::unique_ptr<SlopeTree> tree;
  explicit SmallMap(NormalMapKind kind, int size = 128, uint64_t seed = 2) {
    GeneratorSpec spec;
    spec.kind = kind;
    spec.size = size;
    spec.seed = seed;
    map = std::make_unique<NormalMap>(generate_normal_map(spec));
    tree = std::make_unique<SlopeTree>(*map);
  }
};

// sample_microfacet_slope draws m~ with the density pdf_microfacet_slope (brute force).
TEST(NdfSampling, MicrofacetSlopeChi2) {
  SmallMap m(NormalMapKind::Bumps);
  struct Case {
    glm::dvec2 alpha;
    glm::dmat2 curvature;
  };
  const Case cases[] = {{glm::dvec2(0.05), glm::dmat2(0.0)},
                        {glm::dvec2(0.08, 0.03), glm::dmat2(3.0, 1.0, -2.0, 4.0)}};
  for (const Case& c : cases) {
    NdfQuery q;
    q.footprint = Footprint::isotropic_texels({0.3, 0.77}, 1.5, 128, 128);
    q.alpha = c.alpha;
    q.dnormal_duv = c.curvature;
    q.mode = NdfMode::BruteForce;
    FootprintKernel k(q.footprint, 128, 128);
    Rng rng(5);
    glm::dvec2 mean(0.0);
    const size_t n = 200000;
    std::vector<glm::dvec2> xs(n);
    for (size_t i = 0; i < n; ++i) {
      double u[5] = {rng.next_double(), rng.next_double(), rng.next_double(), rng.next_double(),
                     rng.next_double()};
      xs[i] = sample_microfacet_slope(*m.tree, k, q, u);
      mean += xs[i] / double(n);
    }
    double half = 6.0 * std::max(c.alpha.x, c.alpha.y);
    test::Chi2Domain dom{mean - half, mean + half, 24, 24};
    test::Chi2Options opt;
    opt.test_count = 2;
    opt.resolution = 4;
    test::Chi2Result r = test::chi2_test(
        xs, [&](glm::dvec2 s) { return pdf_microfacet_slope(*m.tree, k, q, s).value; }, dom, opt);
    EXPECT_TRUE(r.passed) << r.report;
  }
}

// sample_ndf_position: triangle frequencies ∝ contributions (χ² against contributions
// recomputed here from docs/method.md §7's formula), the pdf function equals the sampler's pdf,
// and within a triangle the pdf integrates to the triangle's probability.
TEST(NdfSampling, PositionSamplerMatchesPdf) {
  SmallMap m(NormalMapKind::Flakes, 128, 4);
  NdfQuery q;
  q.footprint = Footprint::isotropic_texels({0.61, 0.4}, 2.0, 128, 128);
  q.alpha = glm::dvec2(0.15);
  q.mode = NdfMode::Conservative;
  q.dhalf_duv = glm::dmat2(30.0, 10.0, -20.0, 40.0);  // per uv: 0.23, 0.08 ... per texel
  FootprintKernel k(q.footprint, 128, 128);
  q.half_slope = glm::dvec2(m.map->slope(78, 51));

  // Contributions W_i/Z · area · ⟨P⟩ over s_j = h~ + A (t_j − c) − n~_j.
  std::map<std::tuple<int64_t, int64_t, int>, double> contribution;
  double total = 0.0;
  glm::dmat2 a(q.dhalf_duv[0] / 128.0, q.dhalf_duv[1] / 128.0);
  for (int64_t j = k.cell_lo().y; j <= k.cell_hi().y; ++j)
    for (int64_t i = k.cell_lo().x; i <= k.cell_hi().x; ++i)
      for (int t = 0; t < 2; ++t) {
        TexelTriangle tri{i, j, t};
        if (k.weight(tri) <= 0.0) continue;
        glm::dvec2 v[3] = {{i, j}, t == 0 ? glm::dvec2(i + 1, j) : glm::dvec2(i + 1, j + 1),
                           t == 0 ? glm::dvec2(i + 1, j + 1) : glm::dvec2(i, j + 1)};
        glm::dvec2 sv[3];
        for (int c = 0; c < 3; ++c)
          sv[c] = q.half_slope + a * (v[c] - k.centre()) - glm::dvec2(m.map->slope(int(v[c].x), int(v[c].y)));
        double c = k.pdf(tri) * 0.5 * ggx_triangle_mean_density(sv[0], sv[1], sv[2], q.alpha);
        contribution[{i, j, t}] = c;
        total += c;
      }
  ASSERT_NEAR(evaluate_ndf(*m.tree, k, q).value, total, 1e-9 * total);

  Rng rng(8);
  const int n = 30000;
  std::map<std::tuple<int64_t, int64_t, int>, int> counts;
  for (int s = 0; s < n; ++s) {
    NdfPositionSample ps;
    ASSERT_TRUE(sample_ndf_position(*m.tree, k, q,
                                    {rng.next_double(), rng.next_double(), rng.next_double(), rng.next_double()}, &ps));
    ++counts[{ps.triangle.i, ps.triangle.j, ps.triangle.k}];
    if (s < 1000) {
      double p = pdf_ndf_position(*m.tree, k, q, ps.uv);
      ASSERT_NEAR(p, ps.pdf, 1e-6 * ps.pdf) << "sample " << s;
    }
  }
  double chi2 = 0.0, pooled_e = 0.0, pooled_o = 0.0;
  int cells = 0;
  for (const auto& [key, c] : contribution) {
    double e = n * c / total;
    double o = counts.count(key) ? counts[key] : 0;
    if (e < 5.0) {
      pooled_e += e;
      pooled_o += o;
      continue;
    }
    chi2 += (o - e) * (o - e) / e;
    ++cells;
  }
  if (pooled_e > 0.0) {
    chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
    ++cells;
  }
  ASSERT_GT(cells, 10);
  EXPECT_GT(test::chi2_survival(chi2, cells - 1), 0.005) << "chi2 " << chi2 << " cells " << cells;

  // Inside the three most likely triangles, ∫ pdf dA (uv) = the triangle's probability.
  std::vector<std::pair<double, std::tuple<int64_t, int64_t, int>>> top;
  for (const auto& [key, c] : contribution) top.push_back({c, key});
  std::sort(top.rbegin(), top.rend());
  for (int r = 0; r < 3; ++r) {
    auto [i, j, t] = top[r].second;
    const int g = 60;
    double sum = 0.0;
    for (int a1 = 0; a1 < g; ++a1)
      for (int a2 = 0; a2 < g; ++a2) {
        double u1 = (a1 + 0.5) / g, u2 = (a2 + 0.5) / g;
        glm::dvec2 local = t == 0 ? glm::dvec2(std::max(u1, u2), std::min(u1, u2))
                                  : glm::dvec2(std::min(u1, u2), std::max(u1, u2));
        sum += pdf_ndf_position(*m.tree, k, q, (glm::dvec2(double(i), double(j)) + local + 0.5) / 128.0);
      }
    double p_tri = sum / (g * g) * 0.5 / (128.0 * 128.0);
    EXPECT_NEAR(p_tri, top[r].first / total, 0.01 * top[r].first / total) << "triangle " << r;
  }
}

}  // namespace
}  // namespace glint
