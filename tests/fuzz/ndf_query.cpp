// tests/fuzz/ndf_query.cpp — one filtered NDF query (evaluate_ndf) on a small generated map,
// with the footprint, half vector, derivatives, roughness, mode, lattice, refinement and
// light region all read off the input; then a microfacet slope sampled from the footprint
// and its density, and a highlight position with its density. Every result must be finite
// and non-negative (an area light's fraction at most 1), and the call must return.
//
// Input: bytes (ByteReader); no structure beyond the order the fields are read in.
#include "entry_points.h"
#include "fuzz_support.h"

#include <glint/ndf/footprint.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/slope_tree.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

namespace glint::fuzz {
namespace {

struct Map {
  NormalMap map;
  std::unique_ptr<SlopeTree> tree;
  explicit Map(const char* spec) : map(generate_normal_map(parse_generator_spec(spec))) {
    tree = std::make_unique<SlopeTree>(map);
  }
};

const Map& map_for(uint8_t b) {
  static const Map maps[] = {Map("scratches:64:seed=3"), Map("flakes:32:seed=2"), Map("bumps:16:seed=5"),
                             Map("flat:8")};
  return maps[b % 4];
}

// ± 10^[lo_exp, hi_exp], or 0 for a quarter of the inputs.
double signed_log(ByteReader& in, double lo_exp, double hi_exp) {
  const uint8_t b = in.byte();
  if (b % 4 == 0) return 0.0;
  const double v = std::pow(10.0, in.range(lo_exp, hi_exp));
  return b & 0x80 ? -v : v;
}

bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }

std::string describe(const NdfQuery& q, const NdfResult& r) {
  return std::string(to_string(q.mode)) + " alpha " + std::to_string(q.alpha.x) + "," + std::to_string(q.alpha.y) +
         " h " + std::to_string(q.half_slope.x) + "," + std::to_string(q.half_slope.y) + ": value " +
         std::to_string(r.value) + " deterministic " + std::to_string(r.deterministic) + " residual " +
         std::to_string(r.residual);
}

}  // namespace

int ndf_query(const uint8_t* data, size_t size) {
  ByteReader in(data, size);
  const Map& m = map_for(in.byte());
  const int w = m.map.width(), h = m.map.height();

  NdfQuery q;
  const uint8_t mode = in.byte();
  q.mode = NdfMode(mode % 4);
  const bool smooth = q.mode == NdfMode::Smooth || (q.mode == NdfMode::BruteForce && (mode & 0x10));
  if (!smooth) {  // the rough modes take α > 0, the smooth solve α = 0
    q.alpha.x = std::pow(10.0, in.range(-4.0, 0.3));
    q.alpha.y = in.byte() & 1 ? q.alpha.x : std::pow(10.0, in.range(-4.0, 0.3));
  }
  q.no_tree = (mode & 0x20) != 0;

  const glm::dvec2 uv(in.range(-2.0, 3.0), in.range(-2.0, 3.0));
  const glm::dvec2 dx(signed_log(in, -7.0, -0.6), signed_log(in, -7.0, -0.6));
  const glm::dvec2 dy(signed_log(in, -7.0, -0.6), signed_log(in, -7.0, -0.6));
  q.footprint = Footprint::from_differentials(uv, dx, dy, std::pow(10.0, in.range(-1.5, 0.3)));

  q.half_slope = glm::dvec2(signed_log(in, -4.0, 1.5), signed_log(in, -4.0, 1.5));
  for (int c = 0; c < 2; ++c)
    for (int r = 0; r < 2; ++r) {
      q.dhalf_duv[c][r] = signed_log(in, -3.0, 3.0);
      q.dnormal_duv[c][r] = signed_log(in, -3.0, 3.0);
    }
  q.residual_u = glm::dvec3(in.unit(), in.unit(), in.unit());

  const uint8_t light = in.byte();
  if (q.mode == NdfMode::Smooth && light % 3 == 1) {  // an ellipse: any invertible map to the disc
    for (int c = 0; c < 2; ++c)
      for (int r = 0; r < 2; ++r) q.light_ellipse[c][r] = signed_log(in, -1.0, 4.0);
    if (!(std::abs(glm::determinant(q.light_ellipse)) > 1e-12)) q.light_ellipse = glm::dmat2(0.0);
  } else if (q.mode == NdfMode::Smooth && light % 3 == 2) {  // a polygon star-shaped about 0
    q.light_polygon_count = 3 + in.byte() % (NdfQuery::kMaxLightPolygon - 2);
    for (int k = 0; k < q.light_polygon_count; ++k) {
      const double angle = 2.0 * std::numbers::pi * (k + 0.8 * in.unit()) / q.light_polygon_count;
      const double radius = std::pow(10.0, in.range(-4.0, 1.0));
      q.light_polygon[k] = radius * glm::dvec2(std::cos(angle), std::sin(angle));
    }
  }
  const bool area_light = q.light_polygon_count >= 3 || q.light_ellipse != glm::dmat2(0.0);

  FootprintLattice lattice;
  const uint8_t lb = in.byte();
  lattice.sigma_per_stride = lb & 1 ? 1.0 : 0.0;
  lattice.u = glm::dvec2(in.unit(), in.unit());
  lattice.max_refinement = 1 + (lb >> 1) % FootprintKernel::kMaxRefinement;
  const FootprintKernel kernel(q.footprint, w, h, lattice);

  const NdfResult r = evaluate_ndf(*m.tree, kernel, q);
  GLINT_FUZZ_CHECK(finite_nonnegative(r.value) && finite_nonnegative(r.deterministic) &&
                       finite_nonnegative(r.residual),
                   describe(q, r));
  GLINT_FUZZ_CHECK(std::isfinite(r.offset.x) && std::isfinite(r.offset.y), describe(q, r));
  if (area_light) GLINT_FUZZ_CHECK(r.value <= 1.0 + 1e-6, "an area light's fraction above 1: " + describe(q, r));

  if (!area_light) {
    NdfQuery fixed = q;  // sampling and densities are at fixed h (dhalf_duv = 0)
    fixed.dhalf_duv = glm::dmat2(0.0);
    const double u[5] = {in.unit(), in.unit(), in.unit(), in.unit(), in.unit()};
    const glm::dvec2 slope = sample_microfacet_slope(*m.tree, kernel, fixed, u);
    GLINT_FUZZ_CHECK(std::isfinite(slope.x) && std::isfinite(slope.y), "sampled slope");
    const NdfResult p = pdf_microfacet_slope(*m.tree, kernel, fixed, slope);
    GLINT_FUZZ_CHECK(finite_nonnegative(p.value) && finite_nonnegative(p.deterministic), describe(fixed, p));

    NdfPositionSample pos;
    if (sample_ndf_position(*m.tree, kernel, q, glm::dvec4(in.unit(), in.unit(), in.unit(), in.unit()), &pos)) {
      GLINT_FUZZ_CHECK(finite_nonnegative(pos.pdf), "position pdf " + std::to_string(pos.pdf));
      GLINT_FUZZ_CHECK(pos.uv.x >= 0.0 && pos.uv.x < 1.0 && pos.uv.y >= 0.0 && pos.uv.y < 1.0,
                       "position uv " + std::to_string(pos.uv.x) + "," + std::to_string(pos.uv.y));
      const double pdf = pdf_ndf_position(*m.tree, kernel, q, pos.uv);
      GLINT_FUZZ_CHECK(finite_nonnegative(pdf), "pdf_ndf_position " + std::to_string(pdf));
    }
  }
  return 0;
}

}  // namespace glint::fuzz
