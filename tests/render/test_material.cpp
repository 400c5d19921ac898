// tests/render/test_material.cpp — scene BSDFs built into materials: parameters, texture
// lookups, twosided sides, normal-map frames, scales, errors, white furnace and reciprocity
// through ShadingBsdf; casters (their kinds, lobes, back sides, reciprocity and energy).
#include <glint/core/rng.h>
#include <glint/image/exr.h>
#include <glint/io/image.h>
#include <glint/ndf/slope.h>
#include <glint/render/caster_geometry.h>
#include <glint/render/fresnel.h>
#include <glint/render/material.h>
#include <glint/scene_io/scene_desc.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "support/chi2.h"
#include "support/directions.h"
#include "support/estimate.h"
#include "support/expect_vec.h"
#include "support/scene_xml.h"
#include "support/scratch.h"

namespace glint {
namespace {

using test::wrap_scene;

// The last bsdf of the scene (a parent is stored after its inline children).
Material build_last(const std::string& body, const std::string& dir = ".") {
  const SceneDesc s = parse_scene_string(wrap_scene(body), dir, {}, "mat.xml");
  TextureCache cache;
  return build_material(s, static_cast<int>(s.bsdfs.size()) - 1, cache);
}
Material build_last(const std::string& body, MaterialResources& resources) {
  const SceneDesc s = parse_scene_string(wrap_scene(body), ".", {}, "mat.xml");
  return build_material(s, static_cast<int>(s.bsdfs.size()) - 1, resources);
}

std::string build_error(const std::string& body, const std::string& dir = ".") {
  return test::error_of([&] { build_last(body, dir); });
}

SurfaceInteraction hit(glm::vec3 wo, glm::vec2 uv = glm::vec2(0.5f)) {
  SurfaceInteraction si;
  si.wo = glm::normalize(wo);
  si.uv = uv;
  return si;
}

using test::expect_vec;

// A 1×1 float image (linear, so raw or not it reads back as written).
std::string constant_exr(const std::string& dir, const std::string& name, glm::vec3 c) {
  Image img;
  img.width = img.height = 1;
  img.channels = 3;
  img.pixels = {c.x, c.y, c.z};
  write_exr(dir + "/" + name, img);
  return name;
}
// A constant normal map encoding the unit normal n (c = (n + 1) / 2).
std::string normal_exr(const std::string& dir, glm::vec3 n) {
  return constant_exr(dir, "n.exr", 0.5f * (n + 1.0f));
}
std::string normalmap_xml(const std::string& file, const std::string& inner) {
  return "<bsdf type=\"normalmap\">\n<texture type=\"bitmap\" name=\"normalmap\">\n"
         "<string name=\"filename\" value=\"" + file + "\"/>\n<boolean name=\"raw\" value=\"true\"/>\n"
         "</texture>\n" + inner + "</bsdf>\n";
}

const float kInvPiF = static_cast<float>(kInvPi);
const glm::vec3 kUp(0.0f, 0.0f, 1.0f);

TEST(Material, DiffuseRgbAndDefault) {
  const Material m = build_last("<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.2, 0.4, 0.6\"/></bsdf>\n");
  const ShadingBsdf b = m.at(hit({0.3f, 0.1f, 1.0f}));
  EXPECT_FALSE(b.black);
  EXPECT_FALSE(b.is_delta());
  expect_vec(b.eval(glm::normalize(glm::vec3(0.3f, 0.1f, 1.0f)), glm::normalize(glm::vec3(-0.5f, 0.2f, 0.7f))),
             glm::vec3(0.2f, 0.4f, 0.6f) * kInvPiF);
  EXPECT_NEAR(b.pdf(kUp, kUp), kInvPiF, 1e-6f);
  expect_vec(std::get<Lambert>(default_material().at(hit(kUp)).bsdf).albedo, glm::vec3(0.5f));
  expect_vec(std::get<Lambert>(build_last("<bsdf type=\"diffuse\"/>\n").at(hit(kUp)).bsdf).albedo, glm::vec3(0.5f));
  EXPECT_TRUE(Material().at(hit(kUp)).black);
}

TEST(Material, DiffuseTexturedPerHit) {
  const std::string dir = test::scratch_dir("material");
  Image img;
  img.width = 2;
  img.height = 1;
  img.channels = 3;
  img.pixels = {0.1f, 0.2f, 0.3f, 0.7f, 0.8f, 0.9f};
  write_exr(dir + "/tex.exr", img);
  const Material m = build_last(
      "<bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"reflectance\">"
      "<string name=\"filename\" value=\"tex.exr\"/><string name=\"filter_type\" value=\"nearest\"/>"
      "</texture></bsdf>\n", dir);
  expect_vec(std::get<Lambert>(m.at(hit(kUp, {0.25f, 0.5f})).bsdf).albedo, {0.1f, 0.2f, 0.3f});
  expect_vec(std::get<Lambert>(m.at(hit(kUp, {0.75f, 0.5f})).bsdf).albedo, {0.7f, 0.8f, 0.9f});
  // A top-level texture used by <ref>.
  const Material r = build_last(
      "<texture type=\"bitmap\" id=\"t\"><string name=\"filename\" value=\"tex.exr\"/></texture>\n"
      "<bsdf type=\"diffuse\"><ref name=\"reflectance\" id=\"t\"/></bsdf>\n", dir);
  expect_vec(std::get<Lambert>(r.at(hit(kUp, {0.5f, 0.5f})).bsdf).albedo, {0.4f, 0.5f, 0.6f});
}

// Weight f cos / pdf of the specular sample at wo (normal incidence by default).
glm::vec3 specular_weight(const ShadingBsdf& b, glm::vec3 wo = kUp, float u_lobe = 0.5f) {
  const auto s = b.sample(wo, u_lobe, {0.5f, 0.5f});
  if (!s) return glm::vec3(-1.0f);
  return s->f * std::abs(glm::dot(s->wi, b.frame.n)) / s->pdf;
}

TEST(Material, ConductorNamedAndEtaK) {
  const ConductorIor au = *conductor_ior("Au");
  const ShadingBsdf named = build_last("<bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/></bsdf>\n").at(hit(kUp));
  EXPECT_TRUE(named.is_delta());
  expect_vec(specular_weight(named), fresnel_conductor(1.0f, au.eta, au.k), 1e-5f);
  const glm::vec3 eta(0.2f, 0.9f, 1.1f), k(3.9f, 2.4f, 2.1f);
  const ShadingBsdf ek = build_last(
      "<bsdf type=\"conductor\"><rgb name=\"eta\" value=\"0.2, 0.9, 1.1\"/><rgb name=\"k\" value=\"3.9, 2.4, 2.1\"/></bsdf>\n")
                             .at(hit(kUp));
  expect_vec(specular_weight(ek), fresnel_conductor(1.0f, eta, k), 1e-5f);
  // Default: material none, a perfect mirror.
  expect_vec(specular_weight(build_last("<bsdf type=\"conductor\"/>\n").at(hit(kUp))), glm::vec3(1.0f), 1e-5f);
  // specular_reflectance scales the reflection.
  const ShadingBsdf sc = build_last(
      "<bsdf type=\"conductor\"><string name=\"material\" value=\"Cu\"/><rgb name=\"specular_reflectance\" value=\"0.5, 0.25, 1\"/></bsdf>\n")
                             .at(hit(kUp));
  const ConductorIor cu = *conductor_ior("Cu");
  expect_vec(specular_weight(sc), fresnel_conductor(1.0f, cu.eta, cu.k) * glm::vec3(0.5f, 0.25f, 1.0f), 1e-5f);
}

// Conductors and dielectrics on their own are casters: the slope-translated lobes over the
// base frame (at hit(): ng = ns, slope 0), α from the rough BSDFs, 0 for the smooth ones.
TEST(Material, RoughParameters) {
  const ShadingBsdf a = build_last(
      "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.3\"/><string name=\"material\" value=\"Al\"/></bsdf>\n")
                            .at(hit(kUp));
  const auto& rc = std::get<SlopeTranslatedConductor>(a.bsdf);
  EXPECT_FLOAT_EQ(rc.alpha_x, 0.3f);
  EXPECT_FLOAT_EQ(rc.alpha_y, 0.3f);
  expect_vec(rc.k, conductor_ior("Al")->k);
  const SlopeTranslatedConductor uv = std::get<SlopeTranslatedConductor>(
      build_last("<bsdf type=\"roughconductor\"><float name=\"alpha_u\" value=\"0.1\"/><float name=\"alpha_v\" value=\"0.4\"/></bsdf>\n")
          .at(hit(kUp))
          .bsdf);
  EXPECT_FLOAT_EQ(uv.alpha_x, 0.1f);
  EXPECT_FLOAT_EQ(uv.alpha_y, 0.4f);
  EXPECT_FLOAT_EQ(std::get<SlopeTranslatedConductor>(build_last("<bsdf type=\"roughconductor\"/>\n").at(hit(kUp)).bsdf).alpha_x, 0.1f);
  // alpha 0 is smooth: the delta limit of the lobe.
  const ShadingBsdf smooth = build_last("<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0\"/></bsdf>\n").at(hit(kUp));
  EXPECT_TRUE(std::get<SlopeTranslatedConductor>(smooth.bsdf).is_smooth());
  EXPECT_TRUE(smooth.is_delta());
  // Dielectrics: eta = int / ext, named IORs, Mitsuba's defaults (bk7 in air).
  EXPECT_FLOAT_EQ(std::get<SlopeTranslatedDielectric>(build_last("<bsdf type=\"dielectric\"/>\n").at(hit(kUp)).bsdf).eta,
                  static_cast<float>(1.5046 / 1.00028));
  EXPECT_FLOAT_EQ(std::get<SlopeTranslatedDielectric>(build_last("<bsdf type=\"dielectric\"><string name=\"int_ior\" value=\"water\"/>"
                                                                 "<float name=\"ext_ior\" value=\"1.0\"/></bsdf>\n")
                                                          .at(hit(kUp))
                                                          .bsdf)
                      .eta,
                  1.333f);
  const SlopeTranslatedDielectric rd = std::get<SlopeTranslatedDielectric>(
      build_last("<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.2\"/><float name=\"int_ior\" value=\"1.5\"/>"
                 "<float name=\"ext_ior\" value=\"1.25\"/></bsdf>\n")
          .at(hit(kUp))
          .bsdf);
  EXPECT_FLOAT_EQ(rd.alpha_x, 0.2f);
  EXPECT_FLOAT_EQ(rd.eta, 1.2f);
  EXPECT_TRUE(std::get<SlopeTranslatedDielectric>(build_last("<bsdf type=\"dielectric\"/>\n").at(hit(kUp)).bsdf).is_smooth());
  // A dielectric seen from inside (wo below the normal) still scatters.
  EXPECT_FALSE(build_last("<bsdf type=\"dielectric\"/>\n").at(hit(-kUp)).black);
  // Under a normal map the rough conductor keeps its shading frame and visible-normal sampling.
  const std::string dir = test::scratch_dir("material");
  const Material mapped = build_last(normalmap_xml(normal_exr(dir, kUp), "<bsdf type=\"roughconductor\"/>"), dir);
  EXPECT_TRUE(std::holds_alternative<RoughConductor>(mapped.at(hit(kUp)).bsdf));
}

TEST(Material, DielectricReflectAndTransmitScales) {
  const ShadingBsdf b = build_last(
      "<bsdf type=\"dielectric\"><float name=\"int_ior\" value=\"1.5\"/><float name=\"ext_ior\" value=\"1\"/>"
      "<rgb name=\"specular_reflectance\" value=\"0.5\"/><rgb name=\"specular_transmittance\" value=\"0.25, 0.5, 0.75\"/></bsdf>\n")
                            .at(hit(kUp));
  expect_vec(b.reflect_scale, glm::vec3(0.5f));
  expect_vec(b.transmit_scale, {0.25f, 0.5f, 0.75f});
  const Dielectric plain{1.5f};
  const glm::vec3 wo = glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f));
  for (float u_lobe : {0.01f, 0.99f}) {
    const auto s = b.sample(wo, u_lobe, {0.3f, 0.7f});
    const auto r = plain.sample(wo, u_lobe, {0.3f, 0.7f});
    ASSERT_TRUE(s && r);
    EXPECT_EQ(s->is_transmission, r->is_transmission);
    EXPECT_EQ(s->is_transmission, u_lobe > 0.5f);
    expect_vec(s->wi, r->wi);
    expect_vec(s->f, r->f * (s->is_transmission ? b.transmit_scale : b.reflect_scale), 1e-5f);
  }
  // A rough dielectric: eval picks the scale by the side of wi.
  const ShadingBsdf rough = build_last(
      "<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.3\"/>"
      "<rgb name=\"specular_reflectance\" value=\"0.5\"/><rgb name=\"specular_transmittance\" value=\"0.25\"/></bsdf>\n")
                                .at(hit(wo));
  const SlopeTranslatedDielectric& rd = std::get<SlopeTranslatedDielectric>(rough.bsdf);
  const glm::vec3 wr = glm::normalize(glm::vec3(-0.2f, 0.3f, 0.8f)), wt = glm::normalize(glm::vec3(-0.2f, 0.3f, -0.8f));
  expect_vec(rough.eval(wo, wr), rd.eval(wo, wr) * 0.5f, 1e-6f);
  expect_vec(rough.eval(wo, wt), rd.eval(wo, wt) * 0.25f, 1e-6f);
  EXPECT_FLOAT_EQ(rough.pdf(wo, wt), rd.pdf(wo, wt));
}

TEST(Material, TwosidedFrontAndBack) {
  const glm::vec3 up = glm::normalize(glm::vec3(0.2f, 0.3f, 1.0f)), up2 = glm::normalize(glm::vec3(-0.4f, 0.1f, 0.6f));
  const glm::vec3 down = -up, down2 = -up2;
  // One-sided: the back is black.
  const Material one = build_last("<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.3\"/></bsdf>\n");
  const ShadingBsdf back1 = one.at(hit(down));
  EXPECT_TRUE(back1.black);
  expect_vec(back1.eval(down, down2), glm::vec3(0.0f));
  EXPECT_EQ(back1.pdf(down, down2), 0.0f);
  EXPECT_FALSE(back1.sample(down, 0.5f, {0.3f, 0.3f}));
  // Twosided, one child: the same value on both sides, the back frame flipped.
  const Material two = build_last("<bsdf type=\"twosided\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.3\"/></bsdf></bsdf>\n");
  const ShadingBsdf front = two.at(hit(up)), back = two.at(hit(down));
  EXPECT_FALSE(back.black);
  expect_vec(front.eval(up, up2), glm::vec3(0.3f * kInvPiF));
  expect_vec(back.eval(down, down2), glm::vec3(0.3f * kInvPiF));
  expect_vec(back.frame.n, -kUp);
  expect_vec(glm::cross(back.frame.s, back.frame.t), back.frame.n);  // right-handed
  expect_vec(back.eval(down, up2), glm::vec3(0.0f));                 // no transmission
  const auto s = back.sample(down, 0.5f, {0.3f, 0.6f});
  ASSERT_TRUE(s);
  EXPECT_LT(s->wi.z, 0.0f);  // world space, on the back side
  // Two children: front and back.
  const Material fb = build_last(
      "<bsdf type=\"twosided\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.3\"/></bsdf>"
      "<bsdf type=\"conductor\"/></bsdf>\n");
  EXPECT_TRUE(std::holds_alternative<Lambert>(fb.at(hit(up)).bsdf));
  const ShadingBsdf mirror_back = fb.at(hit(down));
  ASSERT_TRUE(std::holds_alternative<Conductor>(mirror_back.bsdf));
  const auto m = mirror_back.sample(down, 0.5f, {0.5f, 0.5f});
  ASSERT_TRUE(m);
  expect_vec(m->wi, glm::vec3(-down.x, -down.y, down.z), 1e-6f);  // mirror about the plane
}

TEST(Material, NormalMapTiltsTheFrame) {
  const std::string dir = test::scratch_dir("material");
  const glm::vec3 n(0.6f, 0.0f, 0.8f);
  const std::string diffuse = "<bsdf type=\"diffuse\"/>\n";
  const Material m = build_last(normalmap_xml(normal_exr(dir, n), diffuse), dir);
  const ShadingBsdf b = m.at(hit(kUp));
  expect_vec(b.frame.n, n);
  expect_vec(b.frame.s, {0.8f, 0.0f, -0.6f});
  expect_vec(b.frame.t, {0.0f, 1.0f, 0.0f});
  expect_vec(b.unperturbed_n, kUp);
  // f = albedo / π in the tilted frame: zero for wi below the tilted plane.
  expect_vec(b.eval(kUp, glm::normalize(glm::vec3(0.9f, 0.0f, 0.1f))), glm::vec3(0.5f * kInvPiF));
  expect_vec(b.eval(kUp, glm::normalize(glm::vec3(-0.9f, 0.0f, 0.2f))), glm::vec3(0.0f));
  // Off-axis geometry: n' = F.to_world(n_t) in F = from_normal_tangent(ns, dpdu).
  SurfaceInteraction si = hit(kUp);
  si.ns = glm::normalize(glm::vec3(0.2f, -0.3f, 0.9f));
  si.dpdu = glm::vec3(1.0f, 0.5f, 0.0f);
  si.wo = si.ns;
  const Frame f = Frame::from_normal_tangent(si.ns, si.dpdu);
  const ShadingBsdf o = m.at(si);
  expect_vec(o.frame.n, f.to_world(n), 1e-5f);
  EXPECT_NEAR(glm::dot(o.frame.n, si.ns), 0.8f, 1e-5f);
  EXPECT_NEAR(glm::dot(o.frame.s, o.frame.n), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(o.frame.s, glm::cross(si.dpdu, o.frame.n)), 0.0f, 1e-5f);  // s in the (dpdu, n') plane
  expect_vec(glm::cross(o.frame.s, o.frame.t), o.frame.n, 1e-5f);
  // (0.5, 0.5, 1) leaves the frame alone; (0.5, 0.5, 0.5) decodes to zero: fallback.
  for (glm::vec3 c : {glm::vec3(0.5f, 0.5f, 1.0f), glm::vec3(0.5f)}) {
    const std::string file = constant_exr(dir, c.z == 1.0f ? "flat.exr" : "zero.exr", c);
    const ShadingBsdf u = build_last(normalmap_xml(file, diffuse), dir).at(si);
    expect_vec(u.frame.n, f.n);
    expect_vec(u.frame.s, f.s);
    expect_vec(u.frame.t, f.t);
  }
}

TEST(Material, NormalMapNestedWithTwosided) {
  const std::string dir = test::scratch_dir("material");
  const glm::vec3 n(0.6f, 0.0f, 0.8f);
  const std::string file = normal_exr(dir, n);
  // twosided(normalmap(diffuse)): the back sees the same bumps, n' → −n'.
  const Material tn = build_last("<bsdf type=\"twosided\">" + normalmap_xml(file, "<bsdf type=\"diffuse\"/>") + "</bsdf>\n", dir);
  expect_vec(tn.at(hit(kUp)).frame.n, n);
  const ShadingBsdf back = tn.at(hit(-kUp));
  expect_vec(back.frame.n, -n);
  expect_vec(back.unperturbed_n, -kUp);
  expect_vec(glm::cross(back.frame.s, back.frame.t), back.frame.n, 1e-6f);
  expect_vec(back.eval(-kUp, -kUp), glm::vec3(0.5f * kInvPiF));
  // normalmap(twosided(diffuse)): the side is decided against the perturbed normal.
  const Material nt = build_last(normalmap_xml(file, "<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf>"), dir);
  expect_vec(nt.at(hit(kUp)).frame.n, n);
  const ShadingBsdf b2 = nt.at(hit(-kUp));
  expect_vec(b2.frame.n, -n);
  EXPECT_FALSE(b2.black);
}

TEST(Material, Errors) {
  const std::string dir = test::scratch_dir("material");
  // Glint dielectric base: not with a conductor base, IORs > 0 (the parser, naming the line).
  EXPECT_CONTAINS(build_error("<bsdf type=\"glint\">\n<string name=\"normalmap\" value=\"flat:64\"/>\n"
                              "<float name=\"int_ior\" value=\"1.5\"/>\n<string name=\"material\" value=\"Al\"/>\n</bsdf>\n"),
                  "mat.xml:2:");
  EXPECT_CONTAINS(build_error("<bsdf type=\"glint\">\n<string name=\"normalmap\" value=\"flat:64\"/>\n"
                              "<float name=\"int_ior\" value=\"1.5\"/>\n<string name=\"material\" value=\"Al\"/>\n</bsdf>\n"),
                  "exclude each other");
  for (const char* ior : {"0", "-1.5"}) {
    const std::string e = build_error("<bsdf type=\"glint\">\n<string name=\"normalmap\" value=\"flat:64\"/>\n"
                                      "<float name=\"ext_ior\" value=\"" + std::string(ior) + "\"/>\n</bsdf>\n");
    EXPECT_CONTAINS(e, "mat.xml:4");  // the ext_ior line
    EXPECT_CONTAINS(e, "ext_ior");
  }
  EXPECT_CONTAINS(build_error("<bsdf type=\"twosided\">\n<bsdf type=\"glint\">\n<string name=\"normalmap\" value=\"scratches:0\"/>\n</bsdf></bsdf>\n"),
                  "mat.xml:3: glint BSDF: ");
  const std::string ni = build_error("<bsdf type=\"conductor\">\n<string name=\"material\" value=\"Ni_palik\"/>\n</bsdf>\n");
  EXPECT_CONTAINS(ni, "mat.xml:3");
  EXPECT_CONTAINS(ni, "'Ni_palik'");
  for (const char* name : {"none", "Au", "Ag", "Cu", "Al", "Cr"}) EXPECT_CONTAINS(ni, std::string(" ") + name);
  EXPECT_CONTAINS(build_error("<bsdf type=\"roughconductor\">\n<string name=\"material\" value=\"W\"/>\n</bsdf>\n"), "'W'");
  for (const char* inner : {"<bsdf type=\"dielectric\"/>", "<bsdf type=\"roughdielectric\"/>"}) {
    const std::string e = build_error("<bsdf type=\"twosided\">\n" + std::string(inner) + "\n</bsdf>\n");
    EXPECT_CONTAINS(e, "mat.xml:2:");
    EXPECT_CONTAINS(e, "twosided");
  }
  // Also through a normal map.
  const std::string file = normal_exr(dir, kUp);
  EXPECT_CONTAINS(build_error("<bsdf type=\"twosided\">\n" + normalmap_xml(file, "<bsdf type=\"dielectric\"/>") + "</bsdf>\n", dir),
                  "'normalmap'");
  // A texture that fails to load names the file (here: NaN texels).
  Image bad;
  bad.width = bad.height = 1;
  bad.channels = 3;
  bad.pixels = {0.5f, std::numeric_limits<float>::quiet_NaN(), 0.5f};
  write_exr(dir + "/bad.exr", bad);
  const std::string e = build_error("<bsdf type=\"diffuse\">\n<texture type=\"bitmap\" name=\"reflectance\">"
                                    "<string name=\"filename\" value=\"bad.exr\"/></texture></bsdf>\n", dir);
  EXPECT_CONTAINS(e, "mat.xml:2:");
  EXPECT_CONTAINS(e, dir + "/bad.exr");
}

// Monte-Carlo albedo ∫ f |cos θ| dω via sample(), with its standard error; `weights`
// receives every sample's weight (0 for a failed sample).
struct Albedo {
  double mean = 0.0, sigma = 0.0;
};
Albedo albedo(const ShadingBsdf& b, glm::vec3 wo, int n, uint64_t seed, std::vector<double>* weights = nullptr) {
  Rng rng(seed);
  test::MeanEstimator<> acc;
  for (int i = 0; i < n; ++i) {
    const float u_lobe = rng.next_float();
    const glm::vec2 u2(rng.next_float(), rng.next_float());
    double w = 0.0;
    if (auto s = b.sample(wo, u_lobe, u2); s && s->pdf > 0.0f)
      w = double(s->f.x) * std::abs(double(glm::dot(s->wi, b.frame.n))) / double(s->pdf);
    if (weights) weights->push_back(w);
    acc.add(w);
  }
  const test::Estimate<> e = acc.estimate();
  return {e.mean, e.stderr_};
}

TEST(Material, WhiteFurnaceNormalMapped) {
  const std::string dir = test::scratch_dir("material");
  const glm::vec3 n(0.6f, 0.0f, 0.8f);
  const std::string file = normal_exr(dir, n);
  constexpr int kN = 200000;
  // White diffuse in the tilted frame: every sample weighs 1, except those below the
  // unperturbed surface (cut): a lune holding (1 − cos θ_tilt) / 2 = 0.1 of the
  // cosine-weighted hemisphere, whatever wo.
  const Material d = build_last(normalmap_xml(file, "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1\"/></bsdf>"), dir);
  for (glm::vec3 wo : {kUp, glm::normalize(glm::vec3(0.5f, 0.2f, 0.8f)), glm::normalize(glm::vec3(-0.1f, -0.6f, 0.5f))}) {
    const ShadingBsdf b = d.at(hit(wo));
    std::vector<double> w;
    const Albedo a = albedo(b, glm::normalize(wo), kN, 7, &w);
    EXPECT_LE(a.mean, 1.0 + 3.0 * a.sigma);
    EXPECT_NEAR(a.mean, 0.9, 3.0 * a.sigma + 1e-4);
    for (double x : w) {
      if (x != 0.0) {
        ASSERT_NEAR(x, 1.0, 1e-4);  // float cosines
      }
    }
  }
  // A perfect-mirror rough conductor: the mapped BSDF at wo is the un-mapped one at the
  // same local wo (here the tilted normal, i.e. local (0, 0, 1)); the only difference is
  // the cut of wi below the unperturbed surface.
  const std::string rc = "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.05\"/>"
                         "<string name=\"material\" value=\"none\"/></bsdf>";
  const ShadingBsdf mapped = build_last(normalmap_xml(file, rc), dir).at(hit(n));
  const ShadingBsdf plain = build_last(rc + "\n").at(hit(kUp));
  std::vector<double> wm, wp;
  const Albedo am = albedo(mapped, n, kN, 11, &wm);
  const Albedo ap = albedo(plain, kUp, kN, 11, &wp);
  EXPECT_LE(am.mean, 1.0 + 3.0 * am.sigma);
  EXPECT_LE(ap.mean, 1.0 + 3.0 * ap.sigma);
  EXPECT_GT(ap.mean, 0.95);
  int cut = 0;
  for (size_t i = 0; i < wm.size(); ++i) {
    if (wm[i] == 0.0 && wp[i] != 0.0) ++cut;
    else ASSERT_NEAR(wm[i], wp[i], 1e-3 * std::max(1.0, wp[i])) << i;
  }
  EXPECT_LT(cut, kN / 100);
  EXPECT_NEAR(am.mean, ap.mean, 0.01);
}

// f(a, b) = f(b, a) of the material at si (wo set to each direction in turn) over 4000
// random pairs of directions, at a random uv for each pair when random_uv. Counts the
// nonzero f and the hits whose shading normal is tilted away from si.ns.
struct Reciprocity {
  int nonzero = 0, tilted = 0;
};
Reciprocity expect_reciprocal(const Material& m, SurfaceInteraction si, uint64_t seed, bool random_uv) {
  Rng rng(seed);
  auto sphere = [&] { return test::dir_from(1.0 - 2.0 * rng.next_double(), 2.0 * kPi * rng.next_double()); };
  Reciprocity r;
  for (int i = 0; i < 4000; ++i) {
    if (random_uv) si.uv = glm::vec2(rng.next_float(), rng.next_float());
    const glm::vec3 a = sphere(), b = sphere();
    si.wo = a;
    const ShadingBsdf sa = m.at(si);
    si.wo = b;
    const ShadingBsdf sb = m.at(si);
    const glm::vec3 fab = sa.eval(a, b), fba = sb.eval(b, a);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(fab[c], fba[c], 1e-4f * std::max(1.0f, fab[c])) << i;
      if (std::abs(fab[c] - fba[c]) > 1e-4f * std::max(1.0f, fab[c])) return r;
    }
    r.nonzero += fab.x > 0.0f;
    r.tilted += glm::dot(sa.frame.n, si.ns) < 0.999f;
  }
  return r;
}

TEST(Material, ReciprocityNormalMappedRoughConductor) {
  const std::string dir = test::scratch_dir("material");
  const std::string file = normal_exr(dir, glm::normalize(glm::vec3(0.3f, -0.4f, 0.8f)));
  const Material m = build_last(normalmap_xml(file, "<bsdf type=\"roughconductor\"><float name=\"alpha_u\" value=\"0.2\"/>"
                                                    "<float name=\"alpha_v\" value=\"0.5\"/><string name=\"material\" value=\"Cu\"/></bsdf>"),
                                dir);
  SurfaceInteraction si = hit(kUp);
  si.ns = glm::normalize(glm::vec3(0.1f, 0.2f, 0.9f));
  si.dpdu = glm::vec3(0.8f, 0.1f, 0.3f);
  EXPECT_GT(expect_reciprocal(m, si, 3, false).nonzero, 400);
}

// A 2×1 grey height texture (0, 1), clamped: between the texel centres, u ∈ [0.25, 0.75],
// H = 2 (u − 0.25), so dH/du = 2 and dH/dv = 0.
std::string ramp_height_exr(const std::string& dir) {
  write_exr(dir + "/ramp.exr", Image{2, 1, 3, {0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f}});
  return "ramp.exr";
}
std::string bumpmap_xml(const std::string& file, float scale, const std::string& inner,
                        const std::string& wrap = "clamp") {
  return "<bsdf type=\"bumpmap\">\n<texture type=\"bitmap\">\n<string name=\"filename\" value=\"" + file +
         "\"/>\n<boolean name=\"raw\" value=\"true\"/><string name=\"wrap_mode\" value=\"" + wrap +
         "\"/>\n</texture>\n<float name=\"scale\" value=\"" + std::to_string(scale) + "\"/>\n" + inner + "</bsdf>\n";
}

// h = 0.1 H: dp/du = (2, 0, 0) → (2, 0, 0.2), dp/dv = (0, 3, 0); n' ∝ (−0.6, 0, 6).
TEST(Material, BumpMapTiltsTheFrameByTheHeightsGradient) {
  const std::string dir = test::scratch_dir("material");
  const Material m = build_last(bumpmap_xml(ramp_height_exr(dir), 0.1f, "<bsdf type=\"diffuse\"/>"), dir);
  SurfaceInteraction si = hit(kUp, {0.5f, 0.5f});
  si.dpdu = glm::vec3(2.0f, 0.0f, 0.0f);
  si.dpdv = glm::vec3(0.0f, 3.0f, 0.0f);
  const ShadingBsdf b = m.at(si);
  const glm::vec3 expected = glm::normalize(glm::vec3(-0.6f, 0.0f, 6.0f));
  expect_vec(b.frame.n, expected, 1e-5f);
  expect_vec(b.frame.s, glm::normalize(glm::vec3(2.0f, 0.0f, 0.2f)), 1e-5f);  // along dp/du', as Mitsuba
  expect_vec(glm::cross(b.frame.s, b.frame.t), b.frame.n, 1e-5f);
  expect_vec(b.unperturbed_n, kUp);
  // The slope doubles with the scale, and flips with its sign.
  const Material m2 = build_last(bumpmap_xml(ramp_height_exr(dir), -0.2f, "<bsdf type=\"diffuse\"/>"), dir);
  expect_vec(m2.at(si).frame.n, glm::normalize(glm::vec3(1.2f, 0.0f, 6.0f)), 1e-5f);
  // A flat region (past the last texel centre, clamped) leaves the frame as it is.
  SurfaceInteraction flat = si;
  flat.uv = {0.9f, 0.5f};
  expect_vec(m.at(flat).frame.n, kUp, 1e-6f);
  // twosided(bumpmap(diffuse)): the back sees the same bumps, n' → −n'.
  const Material t =
      build_last("<bsdf type=\"twosided\">" + bumpmap_xml(ramp_height_exr(dir), 0.1f, "<bsdf type=\"diffuse\"/>") + "</bsdf>\n", dir);
  SurfaceInteraction back = si;
  back.wo = -kUp;
  const ShadingBsdf bb = t.at(back);
  expect_vec(bb.frame.n, -expected, 1e-5f);
  expect_vec(glm::cross(bb.frame.s, bb.frame.t), bb.frame.n, 1e-5f);
  expect_vec(bb.eval(-kUp, -kUp), glm::vec3(0.5f * kInvPiF), 1e-6f);
}

// A 4×4 height noise under repeat: reciprocity of the bumped rough conductor, and a white
// diffuse whose sampled weights are 1 or 0 (cut below the unperturbed surface).
std::string noise_height_exr(const std::string& dir) {
  write_exr(dir + "/noise.exr",
            Image{4, 4, 1, {0.1f, 0.7f, 0.3f, 0.9f, 0.5f, 0.2f, 0.8f, 0.4f, 0.6f, 0.0f, 1.0f, 0.3f, 0.2f, 0.9f, 0.4f, 0.7f}});
  return "noise.exr";
}

TEST(Material, BumpMapReciprocityAndFurnace) {
  const std::string dir = test::scratch_dir("material");
  const std::string file = noise_height_exr(dir);
  const Material m = build_last(bumpmap_xml(file, 0.05f, "<bsdf type=\"roughconductor\"><float name=\"alpha_u\" value=\"0.2\"/>"
                                                          "<float name=\"alpha_v\" value=\"0.4\"/><string name=\"material\" value=\"Au\"/></bsdf>",
                                            "repeat"),
                                dir);
  SurfaceInteraction si = hit(kUp);
  si.ns = glm::normalize(glm::vec3(0.1f, -0.2f, 0.9f));
  si.dpdu = glm::vec3(0.9f, 0.2f, 0.1f);
  si.dpdv = glm::vec3(-0.1f, 1.1f, 0.2f);
  const Reciprocity r = expect_reciprocal(m, si, 5, true);
  EXPECT_GT(r.nonzero, 400);
  EXPECT_GT(r.tilted, 3000);

  const Material d =
      build_last(bumpmap_xml(file, 0.05f, "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1\"/></bsdf>", "repeat"), dir);
  for (glm::vec3 wo : {kUp, glm::normalize(glm::vec3(0.5f, 0.2f, 0.8f))}) {
    std::vector<double> w;
    const Albedo a = albedo(d.at(hit(wo, {0.31f, 0.62f})), glm::normalize(wo), 100000, 9, &w);
    EXPECT_LE(a.mean, 1.0 + 3.0 * a.sigma);
    EXPECT_GT(a.mean, 0.8);
    for (double x : w) {
      if (x != 0.0) {
        ASSERT_NEAR(x, 1.0, 1e-4);
      }
    }
  }
}

// The bumped rough conductor's samples against its density, as world directions: the
// nested lobe sampled in the bumped frame, directions below the unbumped surface cut from
// both (they count outside the density, where the test expects N (1 − ∫ pdf)).
TEST(Material, BumpMapSamplerChi2) {
  const std::string dir = test::scratch_dir("material");
  const Material m = build_last(bumpmap_xml(noise_height_exr(dir), 0.08f,
                                            "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.3\"/></bsdf>",
                                            "repeat"),
                                dir);
  const std::vector<glm::vec3> wos = {test::dir_theta(0.2, 0.4), test::dir_theta(1.1, 2.5)};
  for (glm::vec3 wo : wos) {
    const ShadingBsdf b = m.at(hit(wo, {0.31f, 0.62f}));
    ASSERT_LT(glm::dot(b.frame.n, kUp), 0.999f);  // the bump tilts this hit's frame
    Rng rng(21, static_cast<uint64_t>(1e4 * (wo.z + 2.0f)));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    test::Chi2Options opt;
    opt.test_count = int(wos.size());
    opt.resolution = 12;
    const test::Chi2Result r = test::chi2_test(
        [&](size_t) {
          const auto s = b.sample(glm::normalize(wo), rng.next_float(), {rng.next_float(), rng.next_float()});
          if (!s || s->pdf <= 0.0f || s->is_delta) return glm::dvec2(nan, nan);
          return glm::dvec2(s->wi.z, test::phi_of(s->wi));
        },
        250000, [&](glm::dvec2 p) { return double(b.pdf(glm::normalize(wo), test::dir_from(p.x, p.y))); },
        test::Chi2Domain{{-1.0, 0.0}, {1.0, 2.0 * kPi}, 40, 40}, opt);
    EXPECT_TRUE(r.passed) << "wo.z=" << wo.z << "\n" << r.report;
    EXPECT_GT(r.pdf_integral, 0.5);
  }
}

TEST(Material, BumpMapTextureNamesAndErrors) {
  const std::string dir = test::scratch_dir("material");
  const std::string file = ramp_height_exr(dir);
  // Mitsuba 3 names the texture freely; a <ref> to a texture works as well.
  const std::string named = "<bsdf type=\"bumpmap\"><texture type=\"bitmap\" name=\"arbitrary\"><string name=\"filename\" value=\"" +
                            file + "\"/></texture><bsdf type=\"diffuse\"/></bsdf>\n";
  EXPECT_NO_THROW(build_last(named, dir));
  EXPECT_CONTAINS(build_error("<bsdf type=\"bumpmap\"><bsdf type=\"diffuse\"/></bsdf>\n", dir), "needs the parameter 'texture'");
  EXPECT_CONTAINS(build_error("<bsdf type=\"bumpmap\"><texture type=\"checkerboard\"/></bsdf>\n", dir), "exactly one nested bsdf");
}

// ---- casters ---------------------------------------------------------------------------------

TEST(Material, CasterAndReceiverKinds) {
  struct Case {
    std::string xml;
    bool caster, receiver, back;  // back: caster_params(true) exists
  };
  const std::string dir = test::scratch_dir("material");
  const std::string file = normal_exr(dir, glm::normalize(glm::vec3(0.2f, 0.0f, 1.0f)));
  const std::string diffuse = "<bsdf type=\"diffuse\"/>", mirror = "<bsdf type=\"conductor\"/>";
  const std::string rough = "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.2\"/></bsdf>";
  const std::vector<Case> cases = {
      {mirror, true, false, false},
      {rough, true, false, false},
      {"<bsdf type=\"dielectric\"/>", true, false, true},
      {"<bsdf type=\"roughdielectric\"/>", true, false, true},
      {"<bsdf type=\"twosided\">" + mirror + "</bsdf>", true, false, true},
      {"<bsdf type=\"twosided\">" + rough + diffuse + "</bsdf>", true, false, false},
      {"<bsdf type=\"twosided\">" + diffuse + mirror + "</bsdf>", false, false, false},
      {normalmap_xml(file, rough), false, true, false},
      {normalmap_xml(file, mirror), false, false, false},
      {"<bsdf type=\"twosided\">" + normalmap_xml(file, rough) + "</bsdf>", false, true, false},
      {diffuse, false, true, false},
      {"<bsdf type=\"twosided\">" + diffuse + "</bsdf>", false, true, false},
      // plastic has a delta lobe, roughplastic none; neither is a caster, nor is a sheet.
      {"<bsdf type=\"plastic\"/>", false, false, false},
      {"<bsdf type=\"roughplastic\"/>", false, true, false},
      {"<bsdf type=\"twosided\"><bsdf type=\"roughplastic\"/></bsdf>", false, true, false},
      {"<bsdf type=\"thindielectric\"/>", false, false, false},
      {"<bsdf type=\"blendbsdf\">" + diffuse + rough + "</bsdf>", false, true, false},
      {"<bsdf type=\"blendbsdf\">" + diffuse + mirror + "</bsdf>", false, false, false},
  };
  for (const Case& c : cases) {
    const Material m = build_last(c.xml + "\n", dir);
    EXPECT_EQ(m.is_caster(), c.caster) << c.xml;
    EXPECT_EQ(m.is_receiver(), c.receiver) << c.xml;
    EXPECT_EQ(m.caster_params().has_value(), c.caster) << c.xml;
    EXPECT_EQ(m.caster_params(true).has_value(), c.back) << c.xml;
  }
  EXPECT_TRUE(default_material().is_receiver());
  EXPECT_FALSE(Material().is_receiver());
  EXPECT_FALSE(Material().is_caster());
  // Glint BSDFs rendered as glints are not receivers (their light is glint NEE's); with
  // glints off a rough one is (a rough lobe), a smooth one not (a tilted mirror).
  for (bool glints : {true, false}) {
    MaterialResources res(dir);
    res.glints = glints;
    const std::string g = "<bsdf type=\"glint\"><string name=\"normalmap\" value=\"flat:64\"/>";
    const Material smooth = build_last(g + "</bsdf>\n", res);
    const Material rough_glint = build_last(g + "<float name=\"alpha\" value=\"0.1\"/></bsdf>\n", res);
    EXPECT_FALSE(smooth.is_caster());
    EXPECT_FALSE(smooth.is_receiver());
    EXPECT_EQ(rough_glint.is_receiver(), !glints);
  }
}

TEST(Material, CasterParams) {
  const CasterLobeParams a = *build_last(
      "<bsdf type=\"roughconductor\"><float name=\"alpha_u\" value=\"0.1\"/><float name=\"alpha_v\" value=\"0.3\"/>"
      "<string name=\"material\" value=\"Cu\"/></bsdf>\n").caster_params();
  EXPECT_FALSE(a.dielectric);
  EXPECT_EQ(a.alpha, glm::vec2(0.1f, 0.3f));
  expect_vec(a.conductor_eta, conductor_ior("Cu")->eta);
  expect_vec(a.conductor_k, conductor_ior("Cu")->k);
  // Effectively smooth roughness is smooth.
  EXPECT_EQ(build_last("<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"1e-4\"/></bsdf>\n").caster_params()->alpha,
            glm::vec2(0.0f));
  const CasterLobeParams d = *build_last(
      "<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.2\"/><float name=\"int_ior\" value=\"1.5\"/>"
      "<float name=\"ext_ior\" value=\"1.25\"/></bsdf>\n").caster_params();
  EXPECT_TRUE(d.dielectric);
  EXPECT_FLOAT_EQ(d.eta, 1.2f);
  EXPECT_EQ(d.alpha, glm::vec2(0.2f));
  // A twosided's sides.
  const Material two = build_last("<bsdf type=\"twosided\"><bsdf type=\"conductor\"/><bsdf type=\"roughconductor\">"
                                  "<float name=\"alpha\" value=\"0.4\"/></bsdf></bsdf>\n");
  EXPECT_EQ(two.caster_params()->alpha, glm::vec2(0.0f));
  EXPECT_EQ(two.caster_params(true)->alpha, glm::vec2(0.4f));
}

// A hit on a caster triangle as Scene::interaction makes it: a tilted base frame, a mean
// slope in it, the shading normal near the slope's facet normal.
SurfaceInteraction caster_hit(glm::vec3 wo, glm::vec2 slope = glm::vec2(0.25f, -0.15f)) {
  SurfaceInteraction si;
  si.has_base = true;
  si.base = Frame::from_normal_tangent(glm::normalize(glm::vec3(0.2f, -0.3f, 0.9f)), glm::vec3(1.0f, 0.4f, 0.0f));
  si.base_slope = slope;
  si.ng = si.base.n;
  si.ns = si.base.to_world(slope_to_normal(slope));
  si.dpdu = glm::vec3(1.0f, 0.4f, 0.0f);
  si.wo = glm::normalize(wo);
  si.uv = glm::vec2(0.5f);
  return si;
}
glm::vec3 facet_normal(const SurfaceInteraction& si) { return si.base.to_world(slope_to_normal(si.base_slope)); }

void expect_frame(const Frame& a, const Frame& b, float tol = 1e-6f) {
  expect_vec(a.s, b.s, tol);
  expect_vec(a.t, b.t, tol);
  expect_vec(a.n, b.n, tol);
}

TEST(Material, CasterIsTheSlopeTranslatedLobeInTheBaseFrame) {
  const Material m = build_last(
      "<bsdf type=\"roughconductor\"><float name=\"alpha_u\" value=\"0.2\"/><float name=\"alpha_v\" value=\"0.4\"/>"
      "<string name=\"material\" value=\"Cu\"/><rgb name=\"specular_reflectance\" value=\"0.5, 0.25, 1\"/></bsdf>\n");
  const SurfaceInteraction si = caster_hit({0.3f, 0.1f, 1.0f});
  const ShadingBsdf b = m.at(si);
  EXPECT_FALSE(b.black);
  EXPECT_FALSE(b.is_delta());
  expect_frame(b.frame, si.base);
  const auto& lobe = std::get<SlopeTranslatedConductor>(b.bsdf);
  EXPECT_EQ(lobe.slope, si.base_slope);
  EXPECT_EQ(lobe.alpha_x, 0.2f);
  EXPECT_EQ(lobe.alpha_y, 0.4f);
  const SlopeTranslatedConductor ref{si.base_slope, 0.2f, 0.4f, conductor_ior("Cu")->eta, conductor_ior("Cu")->k};
  const glm::vec3 scale(0.5f, 0.25f, 1.0f);
  Rng rng(17);
  int nonzero = 0;
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 wi = si.base.to_world(test::dir_from(rng.next_double(), 2.0 * kPi * rng.next_double()));
    const glm::vec3 lo = si.base.to_local(si.wo), li = si.base.to_local(wi);
    expect_vec(b.eval(si.wo, wi), ref.eval(lo, li) * scale, 1e-5f);
    EXPECT_NEAR(b.pdf(si.wo, wi), ref.pdf(lo, li), 1e-5f * std::max(1.0f, ref.pdf(lo, li)));
    nonzero += ref.eval(lo, li).x > 0.0f;
    const glm::vec2 u(rng.next_float(), rng.next_float());
    const auto s = b.sample(si.wo, 0.5f, u);
    const auto r = ref.sample(lo, 0.5f, u);
    ASSERT_EQ(s.has_value(), r.has_value());
    if (!s) continue;
    expect_vec(s->wi, si.base.to_world(r->wi), 1e-5f);
    expect_vec(s->f, r->f * scale, 1e-5f * std::max(1.0f, r->f.x));
  }
  EXPECT_GT(nonzero, 100);
  // wo below the base normal is black even where it is above the shading normal.
  const glm::vec3 grazing = glm::normalize(si.ns - 1.05f * glm::dot(si.ns, si.base.n) * si.base.n);
  ASSERT_LT(glm::dot(grazing, si.base.n), 0.0f);
  ASSERT_GT(glm::dot(grazing, si.ns), 0.0f);
  EXPECT_TRUE(m.at(caster_hit(grazing)).black);
  // Smooth: a mirror facet of the slope's normal m, weight F (wo·m) / ((wo·n)(m·n)) (slope_lobe.h).
  const ShadingBsdf mirror = build_last("<bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/></bsdf>\n").at(si);
  ASSERT_TRUE(mirror.is_delta());
  const glm::vec3 mn = facet_normal(si);
  const auto s = mirror.sample(si.wo, 0.5f, {0.5f, 0.5f});
  ASSERT_TRUE(s);
  expect_vec(s->wi, reflect_dir(si.wo, mn), 1e-5f);
  const float cos_om = glm::dot(si.wo, mn);
  expect_vec(s->f * glm::dot(s->wi, si.base.n) / s->pdf,
             fresnel_conductor(cos_om, conductor_ior("Au")->eta, conductor_ior("Au")->k) * cos_om /
                 (glm::dot(si.wo, si.base.n) * glm::dot(mn, si.base.n)),
             1e-5f);
  // A dielectric: both sides, the textures' scales by the side of wi.
  const ShadingBsdf glass = build_last(
      "<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.3\"/><float name=\"int_ior\" value=\"1.5\"/>"
      "<float name=\"ext_ior\" value=\"1\"/><rgb name=\"specular_transmittance\" value=\"0.25\"/></bsdf>\n").at(si);
  const SlopeTranslatedDielectric gref{si.base_slope, 0.3f, 0.3f, 1.5f};
  const glm::vec3 wt = si.base.to_world(glm::normalize(glm::vec3(-0.2f, 0.1f, -0.8f)));
  const glm::vec3 lo = si.base.to_local(si.wo);
  expect_vec(glass.eval(si.wo, wt), gref.eval(lo, si.base.to_local(wt)) * 0.25f, 1e-6f);
  EXPECT_GT(glass.eval(si.wo, wt).x, 0.0f);
  EXPECT_FALSE(build_last("<bsdf type=\"dielectric\"/>\n").at(caster_hit(-si.wo)).black);
  // Without the base frame (an interaction not made by Scene): ng turned to ns, the slope of ns.
  SurfaceInteraction plain = si;
  plain.has_base = false;
  plain.ng = -si.base.n;
  const ShadingBsdf stand_in = m.at(plain);
  expect_vec(stand_in.frame.n, si.base.n, 1e-6f);
  const glm::vec2 slope = std::get<SlopeTranslatedConductor>(stand_in.bsdf).slope;
  EXPECT_NEAR(slope.x, si.base_slope.x, 1e-5f);
  EXPECT_NEAR(slope.y, si.base_slope.y, 1e-5f);
}

TEST(Material, TwosidedCasterBackIsTheFlippedSurface) {
  // The back of the surface has the normals −m: the mirror about −(facet normal).
  const Material two = build_last("<bsdf type=\"twosided\"><bsdf type=\"conductor\"/></bsdf>\n");
  const glm::vec3 wo = -glm::normalize(glm::vec3(0.3f, 0.1f, 1.0f));
  for (glm::vec2 slope : {glm::vec2(0.0f), glm::vec2(0.25f, -0.15f)}) {
    const SurfaceInteraction si = caster_hit(wo, slope);
    ASSERT_LT(glm::dot(si.wo, si.base.n), 0.0f);
    const ShadingBsdf back = two.at(si);
    EXPECT_FALSE(back.black);
    expect_frame(back.frame, Frame{si.base.s, -si.base.t, -si.base.n});
    EXPECT_EQ(std::get<SlopeTranslatedConductor>(back.bsdf).slope, glm::vec2(-slope.x, slope.y));
    const auto s = back.sample(si.wo, 0.5f, {0.5f, 0.5f});
    ASSERT_TRUE(s);
    expect_vec(s->wi, reflect_dir(si.wo, -facet_normal(si)), 1e-5f);
    if (slope == glm::vec2(0.0f)) {
      expect_vec(s->wi, reflect_dir(si.wo, si.base.n), 1e-6f);  // flat: the plane's mirror
      EXPECT_NEAR(s->f.x * std::abs(glm::dot(s->wi, back.frame.n)) / s->pdf, 1.0f, 1e-5f);
    }
  }
  // A non-conductor back: the twosided's flipped shading frame.
  const Material fb = build_last("<bsdf type=\"twosided\"><bsdf type=\"conductor\"/><bsdf type=\"diffuse\"/></bsdf>\n");
  const SurfaceInteraction si = caster_hit(wo);
  const ShadingBsdf back = fb.at(si);
  ASSERT_TRUE(std::holds_alternative<Lambert>(back.bsdf));
  expect_vec(back.frame.n, -si.ns, 1e-6f);
  EXPECT_TRUE(std::holds_alternative<SlopeTranslatedConductor>(fb.at(caster_hit(-wo)).bsdf));
}

// ∫ f |cos θi| dωi by cosine-weighted wi about b.frame.n (weight f π), wi.z > 0 only.
Albedo albedo_cosine(const ShadingBsdf& b, glm::vec3 wo, int n, uint64_t seed) {
  Rng rng(seed);
  test::MeanEstimator<> acc;
  for (int i = 0; i < n; ++i) {
    const double r = std::sqrt(rng.next_double()), phi = 2.0 * kPi * rng.next_double();
    const glm::vec3 wi = b.frame.to_world(test::dir_from(std::sqrt(std::max(0.0, 1.0 - r * r)), phi));
    acc.add(double(b.eval(wo, wi).x) * kPi);
  }
  const test::Estimate<> e = acc.estimate();
  return {e.mean, e.stderr_};
}

TEST(Material, CasterReciprocityAndFurnace) {
  // Reciprocity in world space, front and (twosided) back of a tilted lobe; a dielectric with
  // the radiance factor, f(a, b) / η_a² = f(b, a) / η_b² (η on each direction's side).
  const std::vector<std::pair<std::string, float>> materials = {
      {"<bsdf type=\"roughconductor\"><float name=\"alpha_u\" value=\"0.2\"/><float name=\"alpha_v\" value=\"0.4\"/>"
       "<string name=\"material\" value=\"Cu\"/></bsdf>", 0.0f},
      {"<bsdf type=\"twosided\"><bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.3\"/></bsdf></bsdf>", 0.0f},
      {"<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.3\"/><float name=\"int_ior\" value=\"1.5\"/>"
       "<float name=\"ext_ior\" value=\"1\"/></bsdf>", 1.5f},
  };
  Rng rng(5);
  auto sphere = [&] { return test::dir_from(1.0 - 2.0 * rng.next_double(), 2.0 * kPi * rng.next_double()); };
  for (const auto& [xml, eta] : materials) {
    const Material m = build_last(xml + "\n");
    int nonzero = 0;
    for (int i = 0; i < 4000; ++i) {
      const glm::vec3 a = sphere(), b = sphere();
      SurfaceInteraction si = caster_hit(a);
      if (std::abs(glm::dot(a, si.base.n)) < 1e-2f || std::abs(glm::dot(b, si.base.n)) < 1e-2f) continue;
      const ShadingBsdf sa = m.at(si);
      si.wo = b;
      const ShadingBsdf sb = m.at(si);
      // eta by copy: clang before 16 cannot capture a structured binding.
      const auto side = [&, eta = eta](glm::vec3 w) { return eta > 0.0f && glm::dot(w, si.base.n) < 0.0f ? eta * eta : 1.0f; };
      const glm::vec3 fab = sa.eval(a, b) / side(a), fba = sb.eval(b, a) / side(b);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(fab[c], fba[c], 1e-3f * std::max(fab[c], fba[c]) + 1e-5f) << xml << " " << i;
      if (fab.x > 0.0f) ++nonzero;
    }
    EXPECT_GT(nonzero, 400) << xml;
  }
  // Energy: a smooth mirror facet of normal m reflects (wo·m)/((wo·n)(m·n)) of the base
  // plane's irradiance — 1 at slope 0, the facet's projected area otherwise (slope_lobe.h);
  // a smooth glass facet the same in R + T (T counted as energy, × η²). A narrow rough
  // mirror lobe: its own sampling agrees with cosine sampling of eval, at most that bound.
  for (glm::vec3 wo_local : {glm::vec3(0.5f, -0.3f, 0.8f), glm::vec3(-0.6f, 0.4f, 0.5f)}) {
    SurfaceInteraction si = caster_hit(kUp);
    si.wo = si.base.to_world(glm::normalize(wo_local));
    const glm::vec3 m = facet_normal(si);
    const double bound = double(glm::dot(si.wo, m)) / (double(glm::dot(si.wo, si.base.n)) * glm::dot(m, si.base.n));
    const ShadingBsdf mirror = build_last("<bsdf type=\"conductor\"/>\n").at(si);
    const Albedo smooth = albedo(mirror, si.wo, 16, 3);
    EXPECT_NEAR(smooth.mean, bound, 1e-5 * bound);
    const ShadingBsdf glass = build_last("<bsdf type=\"dielectric\"><float name=\"int_ior\" value=\"1.5\"/>"
                                         "<float name=\"ext_ior\" value=\"1\"/></bsdf>\n").at(si);
    double energy = 0.0;
    for (float u : {0.0f, 0.99999f}) {
      const auto s = glass.sample(si.wo, u, {0.5f, 0.5f});
      ASSERT_TRUE(s);
      energy += s->f.x * std::abs(glm::dot(s->wi, glass.frame.n)) * (s->is_transmission ? sqr(s->eta) : 1.0f);
    }
    EXPECT_NEAR(energy, bound, 1e-4 * bound);
    const ShadingBsdf rough = build_last("<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.1\"/></bsdf>\n").at(si);
    const Albedo own = albedo(rough, si.wo, 100000, 7), cosine = albedo_cosine(rough, si.wo, 200000, 8);
    std::printf("caster furnace wo.n=%.3f: bound %.4f, own %.4f±%.4f, cosine %.4f±%.4f\n",
                glm::dot(si.wo, si.base.n), bound, own.mean, own.sigma, cosine.mean, cosine.sigma);
    EXPECT_NEAR(own.mean, cosine.mean, 5.0 * std::hypot(own.sigma, cosine.sigma) + 2e-3);
    EXPECT_LE(own.mean, bound + 4.0 * own.sigma);
    EXPECT_GT(own.mean, 0.9 * bound);
    EXPECT_GT(std::abs(bound - 1.0), 0.05);  // the slope matters here
  }
}

// ---- plastic, roughplastic, thindielectric, blendbsdf -------------------------------------

TEST(Material, PlasticParametersAndTextures) {
  const std::string dir = test::scratch_dir("material");
  const std::string tex = constant_exr(dir, "rho.exr", glm::vec3(0.6f, 0.3f, 0.0f));
  const ShadingBsdf b = build_last("<bsdf type=\"plastic\"><texture type=\"bitmap\" name=\"diffuse_reflectance\">"
                                   "<string name=\"filename\" value=\"" + tex + "\"/></texture>"
                                   "<float name=\"specular_reflectance\" value=\"0.6\"/></bsdf>\n", dir)
                            .at(hit({0.2f, 0.1f, 1.0f}));
  const auto* p = std::get_if<Plastic>(&b.bsdf);
  ASSERT_TRUE(p);
  expect_vec(p->diffuse, glm::vec3(0.6f, 0.3f, 0.0f));
  expect_vec(p->specular, glm::vec3(0.6f));
  expect_vec(b.reflect_scale, glm::vec3(1.0f));               // ks is the plastic's own
  EXPECT_NEAR(p->eta, 1.49f / 1.00028f, 1e-6f);               // Mitsuba: polypropylene in air
  EXPECT_NEAR(p->specular_weight, 0.6f / (0.3f + 0.6f), 1e-6f);  // mean ρ 0.3 (the image's), ks 0.6
  EXPECT_NEAR(p->f_dr, fresnel_diffuse_reflectance(1.00028f / 1.49f), 1e-4f);
  EXPECT_FALSE(p->nonlinear);
  EXPECT_FALSE(b.is_delta());
  // Defaults: ρ 0.5, ks 1; from below, black.
  const Material m = build_last("<bsdf type=\"plastic\"><boolean name=\"nonlinear\" value=\"true\"/></bsdf>\n");
  const ShadingBsdf up = m.at(hit(kUp));
  const auto* d = std::get_if<Plastic>(&up.bsdf);
  ASSERT_TRUE(d);
  expect_vec(d->diffuse, glm::vec3(0.5f));
  expect_vec(d->specular, glm::vec3(1.0f));
  EXPECT_TRUE(d->nonlinear);
  EXPECT_TRUE(m.at(hit(-kUp)).black);
}

TEST(Material, RoughPlasticTablesAndSmoothLimit) {
  // The material owns the tables its hits' lobes point to: it outlives them.
  const Material m = build_last("<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.25\"/>"
                                "<float name=\"int_ior\" value=\"1.6\"/><float name=\"ext_ior\" value=\"1\"/>"
                                "<rgb name=\"diffuse_reflectance\" value=\"0.1, 0.2, 0.3\"/></bsdf>\n");
  const ShadingBsdf b = m.at(hit(kUp));
  const auto* r = std::get_if<RoughPlastic>(&b.bsdf);
  ASSERT_TRUE(r && r->tables);
  EXPECT_FLOAT_EQ(r->alpha, 0.25f);
  EXPECT_FLOAT_EQ(r->eta, 1.6f);
  EXPECT_FLOAT_EQ(r->tables->alpha, 0.25f);
  expect_vec(r->diffuse, glm::vec3(0.1f, 0.2f, 0.3f));
  EXPECT_NEAR(r->tables->transmittance_at(0.5f), RoughPlasticTables::transmittance_of(0.25f, 1.6f, 0.5f), 2e-3);
  // Mitsuba's default α is 0.1; α = 0 is the smooth plastic.
  EXPECT_FLOAT_EQ(std::get<RoughPlastic>(build_last("<bsdf type=\"roughplastic\"/>\n").at(hit(kUp)).bsdf).alpha, 0.1f);
  EXPECT_TRUE(std::holds_alternative<Plastic>(
      build_last("<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0\"/></bsdf>\n").at(hit(kUp)).bsdf));
}

TEST(Material, ThinDielectricScalesAndBothSides) {
  const Material m = build_last("<bsdf type=\"thindielectric\"><float name=\"int_ior\" value=\"1.33\"/>"
                                "<rgb name=\"specular_reflectance\" value=\"0.5, 0.6, 0.7\"/>"
                                "<float name=\"specular_transmittance\" value=\"0.25\"/></bsdf>\n");
  for (glm::vec3 wo : {glm::vec3(0.3f, 0.2f, 1.0f), glm::vec3(0.3f, 0.2f, -1.0f)}) {
    const ShadingBsdf b = m.at(hit(wo));
    EXPECT_FALSE(b.black);
    EXPECT_TRUE(b.is_delta());
    const auto* t = std::get_if<ThinDielectric>(&b.bsdf);
    ASSERT_TRUE(t);
    EXPECT_NEAR(t->eta, 1.33f / 1.00028f, 1e-6f);
    const auto r = b.sample(glm::normalize(wo), 0.0f, {0.5f, 0.5f});
    const auto p = b.sample(glm::normalize(wo), 0.9999f, {0.5f, 0.5f});
    ASSERT_TRUE(r && p);
    EXPECT_NEAR(r->f.x * std::abs(glm::dot(r->wi, b.frame.n)) / r->pdf, 0.5f, 1e-5f);
    EXPECT_NEAR(p->f.y * std::abs(glm::dot(p->wi, b.frame.n)) / p->pdf, 0.25f, 1e-5f);
    expect_vec(p->wi, -glm::normalize(wo), 1e-6f);
  }
  EXPECT_CONTAINS(build_error("<bsdf type=\"twosided\">\n<bsdf type=\"thindielectric\"/>\n</bsdf>\n"),
                  "twosided cannot hold the transmitting bsdf 'thindielectric'");
}

TEST(Material, BlendBsdfWeightsNestingAndErrors) {
  const std::string dir = test::scratch_dir("material");
  const std::string diffuse = "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.2\"/></bsdf>";
  const std::string cu = "<bsdf type=\"conductor\"><string name=\"material\" value=\"Cu\"/>"
                         "<rgb name=\"specular_reflectance\" value=\"0.5, 1, 1\"/></bsdf>";
  // weight 0.3: 0.7 of the first, 0.3 of the second; the second a blend itself (0.5 / 0.5).
  const Material m = build_last("<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"0.3\"/>" + diffuse +
                                "<bsdf type=\"blendbsdf\">" + cu + "<bsdf type=\"plastic\"/></bsdf></bsdf>\n");
  const ShadingBsdf b = m.at(hit({0.1f, 0.0f, 1.0f}));
  const auto* bl = std::get_if<BlendBsdf>(&b.bsdf);
  ASSERT_TRUE(bl);
  ASSERT_EQ(bl->count, 3);
  EXPECT_FLOAT_EQ(bl->lobes[0].weight, 0.7f);
  EXPECT_FLOAT_EQ(bl->lobes[1].weight, 0.15f);
  EXPECT_FLOAT_EQ(bl->lobes[2].weight, 0.15f);
  EXPECT_TRUE(std::holds_alternative<Lambert>(bl->lobes[0].bsdf));
  EXPECT_TRUE(std::holds_alternative<Conductor>(bl->lobes[1].bsdf));
  EXPECT_TRUE(std::holds_alternative<Plastic>(bl->lobes[2].bsdf));
  expect_vec(bl->lobes[1].reflect_scale, glm::vec3(0.5f, 1.0f, 1.0f));  // the conductor's own scale
  expect_vec(b.reflect_scale, glm::vec3(1.0f));
  EXPECT_TRUE(m.at(hit(-kUp)).black);  // opaque children: black from below
  // A weight texture: its luminance (Rec. 709) per hit.
  const std::string tex = constant_exr(dir, "w.exr", glm::vec3(1.0f, 0.0f, 0.0f));
  const ShadingBsdf t = build_last("<bsdf type=\"blendbsdf\"><texture type=\"bitmap\" name=\"weight\">"
                                   "<string name=\"filename\" value=\"" + tex + "\"/></texture>" + diffuse + cu +
                                   "</bsdf>\n", dir).at(hit(kUp));
  EXPECT_NEAR(std::get<BlendBsdf>(t.bsdf).lobes[1].weight, 0.2126f, 1e-5f);
  // Errors: a child that is not a closed-form BSDF; more than kMaxLobes after flattening.
  EXPECT_CONTAINS(build_error("<bsdf type=\"blendbsdf\">\n" + diffuse + "<bsdf type=\"twosided\">" + diffuse +
                              "</bsdf></bsdf>\n"),
                  "blendbsdf cannot blend the bsdf 'twosided'");
  const std::string two = "<bsdf type=\"blendbsdf\">" + diffuse + diffuse + "</bsdf>";
  const std::string five = "<bsdf type=\"blendbsdf\">" + two + "<bsdf type=\"blendbsdf\">" + two + diffuse + "</bsdf></bsdf>";
  EXPECT_CONTAINS(build_error(five + "\n"), "blends 5 bsdfs after flattening nested blends; glint blends at most 4");
  EXPECT_CONTAINS(build_error("<bsdf type=\"twosided\"><bsdf type=\"blendbsdf\">" + diffuse +
                              "<bsdf type=\"dielectric\"/></bsdf></bsdf>\n"),
                  "twosided cannot hold the transmitting bsdf 'blendbsdf'");
}

}  // namespace
}  // namespace glint
