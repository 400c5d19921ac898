// A program outside the glint tree, built against the installed package: the filtered NDF
// of a flat map, brute force, must equal the GGX slope density at the half-vector slope.
#include <glint/glint.h>

#include <cmath>
#include <cstdio>

int main() {
  glint::NormalMap map(64, 64);
  glint::SlopeTree tree(map);

  glint::NdfQuery q;
  q.footprint = glint::Footprint::isotropic_texels({0.5, 0.5}, 2.0, 64, 64);
  q.alpha = {0.1, 0.1};
  q.mode = glint::NdfMode::BruteForce;
  q.half_slope = {0.05, 0.0};

  const double got = glint::evaluate_ndf(tree, q).value;
  const double expected = glint::ggx_slope_pdf(glm::dvec2(0.05, 0.0), glm::dvec2(0.1));
  const double rel = std::abs(got - expected) / std::abs(expected);
  const bool ok = std::isfinite(got) && rel <= 1e-6;

  std::printf("evaluate_ndf (flat 64x64, brute force) = %.12g\n", got);
  std::printf("ggx_slope_pdf((0.05, 0), 0.1)          = %.12g\n", expected);
  std::printf("relative difference = %.3g (tolerance 1e-6): %s\n", rel, ok ? "OK" : "MISMATCH");
  return ok ? 0 : 1;
}
