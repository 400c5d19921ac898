// A program outside the glint tree, built against the installed renderer library (which
// brings the NDF library with it): the filtered NDF of a flat map, brute force, must equal
// the GGX slope density at the half-vector slope; and a white furnace rendered from a scene
// string must come out white.
#include <glint/render.h>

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
  const double expected = glint::pdf_ggx_slope(glm::dvec2(0.05, 0.0), glm::dvec2(0.1));
  const double rel = std::abs(got - expected) / std::abs(expected);
  const bool ok = std::isfinite(got) && rel <= 1e-6;

  std::printf("evaluate_ndf (flat 64x64, brute force) = %.12g\n", got);
  std::printf("pdf_ggx_slope((0.05, 0), 0.1)          = %.12g\n", expected);
  std::printf("relative difference = %.3g (tolerance 1e-6): %s\n", rel, ok ? "OK" : "MISMATCH");

  // A glass sphere under constant radiance 1 is lossless: the image is 1 everywhere.
  const glint::SceneDesc desc = glint::parse_scene_string(R"(<scene version="3.0.0">
    <sensor type="perspective"><float name="fov" value="10"/>
      <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0"/></transform>
      <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <emitter type="constant"/>
    <shape type="sphere"><bsdf type="dielectric"/></shape>
  </scene>)", ".");
  const auto scene = glint::Scene::load(desc);
  glint::RenderOptions options;
  options.spp = 64;
  const glint::Image image = glint::render(*scene, options).film.develop();
  double mean = 0.0;
  for (float v : image.pixels) mean += v / double(image.pixels.size());
  const bool furnace_ok = std::abs(mean - 1.0) < 0.02;
  std::printf("furnace render mean = %.4f (expected 1 within 0.02): %s\n", mean,
              furnace_ok ? "OK" : "MISMATCH");
  return ok && furnace_ok ? 0 : 1;
}
