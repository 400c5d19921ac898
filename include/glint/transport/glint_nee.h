// glint/transport/glint_nee.h — light sampling for glint materials (docs/method.md,
// "Glints in the path tracer"), built on the standard strategy: at a glint vertex it shades
// each light sample with the filtered BSDF — h~ linearized over the footprint, or at fixed
// h combined with BSDF sampling by MIS — and every other vertex it leaves to StandardNee.
//
// Which technique takes which emitter at a glint vertex (GlintBsdf::light_alone):
//  * delta lights: light sampling, linearized;
//  * sphere and parallelogram lights up to sin θ = 0.2, 4× wider than the lobe: light
//    sampling alone, the whole light at once (GlintBsdf::eval_whole_light), whatever the base;
//  * smooth glints: other finite emitters by light sampling alone (linearized), infinite
//    ones by BSDF sampling alone (their fixed-h density is a Dirac peak on flat facets);
//  * rough conductors: finite emitters by light sampling alone (linearized: the footprint
//    spreads a highlight over the pixel as the pixel filter does); infinite ones by MIS
//    (with the pixel footprint: linearized light sampling and the pixel footprint's BSDF
//    sampling, GlintBsdf::samples_pixel);
//  * rough dielectrics: MIS at fixed h for every non-delta emitter (the linearized h~ of
//    refraction is ill-conditioned near the critical angle), with the query's density for
//    finite ones.
// Against infinite emitters the weights come from the query-free proxy density
// (GlintBsdf::pdf_mis_proxy), so they are known before the NDF query, and light sampling is
// a technique of evaluation probability q: a sample is evaluated with probability
// q = min(1, p_light / (kLightCost · p_proxy)) and weighted 1/q, and the MIS weights take
// q·p_light as light sampling's density (a sample count of q), on both sides. Where BSDF
// sampling is much the better technique (the broad sky), light sampling's query, several
// times a BSDF sample's cost, is then mostly not made; where light sampling is (a sun,
// p_light ≥ kLightCost · p_proxy) nothing changes.
// The weights of emitters a technique takes alone are 1 there and 0 in the other, so the
// weights of every path still sum to 1.
#pragma once

#include <glint/transport/standard_nee.h>

namespace glint {

class GlintNee {
 public:
  explicit GlintNee(const StandardNee& standard) : m_standard(standard) {}

  glm::vec3 direct(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                   const PrevVertex& prev, PathSampler& sampler, uint64_t* rays) const;
  float emission_weight(const Scene& scene, const PrevVertex& prev, int light_index,
                        glm::vec3 dir, glm::vec3 p_light, glm::vec3 n_light) const;
  float light_weight(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                     const PrevVertex& prev, int light_index, const LightSample& ls) const;

  // The light `light` (a sphere or a parallelogram) taken whole at a glint vertex whose wo
  // comes from wo_source (GlintBsdf::*_light_region): by light sampling alone, whatever the
  // share of its samples (below).
  static std::optional<GlintBsdf::WholeLight> whole_light(const GlintBsdf& glint, glm::vec3 wo,
                                                          glm::vec3 wo_source, const Light& light);
 private:
  // How much more a light sample's NDF query costs than a BSDF sample from the footprint
  // (which needs none): light sampling's evaluation probability (see above).
  static constexpr float kLightCost = 4.0f;
  // Light sampling under proxy weights: its evaluation probability q and MIS weight, for a
  // light point of density pdf_light (selection included) and the proxy density pdf_proxy.
  struct ProxyShare {
    float q = 1.0f, w_light = 1.0f, w_bsdf = 0.0f;
  };
  ProxyShare proxy_share(float pdf_light, float pdf_proxy) const;
  ProxyShare light_proxy_share(const GlintBsdf& glint, const SurfaceInteraction& si, const LightSample& ls,
                               float pmf) const {
    return proxy_share(pmf * ls.pdf, glint.pdf_mis_proxy(si.wo, ls.wi));
  }
  // Which techniques take the light sample ls at this vertex (see above).
  enum class Share { LightAlone, BsdfAlone, ProxyMis, QueryMis };
  Share share(const GlintBsdf& glint, const LightSample& ls) const;
  // What a light sample that light sampling takes (how ≠ BsdfAlone) is shaded with: f (no
  // cosine, weights w(x) included) and, for QueryMis (rough dielectrics' finite emitters),
  // BSDF sampling's density from the same query.
  struct LightTerm {
    glm::vec3 f{0.0f};
    float pdf_query = 0.0f;
  };
  LightTerm light_term(Share how, const SurfaceInteraction& si, const GlintBsdf& glint, const PrevVertex& prev,
                       const LightSample& ls, glm::dvec3 residual_u) const;
  // One light sample at a glint vertex: f from the filtered BSDF, then StandardNee::shade.
  glm::vec3 shade_glint(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                        const PrevVertex& prev, const Light& light, const LightSample& ls, float pmf,
                        PathSampler& sampler, uint64_t* rays) const;
  StandardNee m_standard;
};

static_assert(LightTransportStrategy<GlintNee>);

}  // namespace glint
