// A program outside the glint tree, built against the installed NDF library alone: the
// filtered NDF of a flat map, brute force, must equal the GGX slope density at the
// half-vector slope, and the tree's pruned query must agree with it.
#include <glint/ndf.h>

#include <cmath>
#include <cstdio>

int main() {
  glint::NormalMap map(64, 64);
  glint::SlopeTree tree(map);

  glint::NdfQuery q;
  q.footprint = glint::Footprint::isotropic_texels({0.5, 0.5}, 2.0, 64, 64);
  q.alpha = {0.1, 0.1};
  q.half_slope = {0.05, 0.0};
  const double expected = glint::pdf_ggx_slope(glm::dvec2(0.05, 0.0), glm::dvec2(0.1));

  bool ok = true;
  for (glint::NdfMode mode : {glint::NdfMode::BruteForce, glint::NdfMode::Conservative}) {
    q.mode = mode;
    const double got = glint::evaluate_ndf(tree, q).value;
    const double rel = std::abs(got - expected) / std::abs(expected);
    const bool good = std::isfinite(got) && rel <= 1e-6;
    std::printf("evaluate_ndf (flat 64x64, mode %d) = %.12g, pdf_ggx_slope = %.12g, "
                "relative difference %.3g (tolerance 1e-6): %s\n",
                int(mode), got, expected, rel, good ? "OK" : "MISMATCH");
    ok = ok && good;
  }
  return ok ? 0 : 1;
}
