// glint/transport/glint_nee.h — light sampling for glint materials (docs/method.md,
// "Glints in the path tracer"), built on the standard strategy: at a glint vertex it shades
// each light sample with the filtered BSDF — h~ linearized over the footprint, or at fixed
// h combined with BSDF sampling by MIS — and every other vertex it leaves to StandardNee.
//
// Which technique takes which emitter at a glint vertex (GlintBsdf::light_alone):
//  * delta lights: light sampling, linearized;
//  * smooth glints: finite emitters by light sampling alone (linearized), infinite ones by
//    BSDF sampling alone (their fixed-h density is a Dirac peak on flat facets);
//  * rough conductors: finite emitters by light sampling alone (linearized: the footprint
//    spreads a highlight over the pixel as the pixel filter does); infinite ones by MIS;
//  * rough dielectrics: MIS at fixed h for every non-delta emitter (the linearized h~ of
//    refraction is ill-conditioned near the critical angle);
//  * with a pixel footprint (GlintBsdf::samples_pixel) linearized light sampling, combined
//    with the pixel footprint's BSDF sampling by MIS for infinite emitters.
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

 private:
  // What a light sample at a glint vertex is shaded with: f (no cosine, weights w(x)
  // included), whether it is combined with BSDF sampling by MIS and the density BSDF
  // sampling's weight takes (< 0: bsdf.pdf); none: the sample is left to BSDF sampling.
  struct LightTerm {
    glm::vec3 f{0.0f};
    bool combine = false, none = false;
    float pdf_mis = -1.0f;
    float mis_density(const ShadingBsdf& bsdf, glm::vec3 wo, glm::vec3 wi) const {
      return pdf_mis >= 0.0f ? pdf_mis : bsdf.pdf(wo, wi);
    }
  };
  LightTerm light_term(const SurfaceInteraction& si, const GlintBsdf& glint, const PrevVertex& prev,
                       const LightSample& ls, glm::dvec3 residual_u) const;
  // One light sample at a glint vertex: f from the filtered BSDF, then StandardNee::shade.
  glm::vec3 shade_glint(const Scene& scene, const SurfaceInteraction& si, const ShadingBsdf& bsdf,
                        const PrevVertex& prev, const LightSample& ls, float pmf,
                        PathSampler& sampler, uint64_t* rays) const;
  StandardNee m_standard;
};

static_assert(LightTransportStrategy<GlintNee>);

}  // namespace glint
