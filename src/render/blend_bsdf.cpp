// src/render/blend_bsdf.cpp — Mitsuba's blendbsdf as a flat mixture (bsdfs.h, BlendBsdf).
#include <glint/render/bsdfs.h>

namespace glint {

namespace {
glm::vec3 scale_of(const BlendBsdf::Lobe& l, glm::vec3 wo, glm::vec3 wi) {
  return wo.z * wi.z > 0.0f ? l.reflect_scale : l.transmit_scale;
}
}  // namespace

glm::vec3 BlendBsdf::eval(glm::vec3 wo, glm::vec3 wi) const {
  glm::vec3 f(0.0f);
  for (int k = 0; k < count; ++k) {
    const Lobe& l = lobes[size_t(k)];
    if (l.weight > 0.0f) f += l.weight * scale_of(l, wo, wi) * bsdf_eval(l.bsdf, wo, wi);
  }
  return f;
}

float BlendBsdf::pdf(glm::vec3 wo, glm::vec3 wi) const {
  float p = 0.0f;
  for (int k = 0; k < count; ++k) {
    const Lobe& l = lobes[size_t(k)];
    if (l.weight > 0.0f) p += l.weight * bsdf_pdf(l.bsdf, wo, wi);
  }
  return p;
}

bool BlendBsdf::is_delta() const {
  for (int k = 0; k < count; ++k)
    if (lobes[size_t(k)].weight > 0.0f && !bsdf_is_delta(lobes[size_t(k)].bsdf)) return false;
  return true;
}

std::optional<BsdfSample> BlendBsdf::sample(glm::vec3 wo, float u_lobe, glm::vec2 u2) const {
  // Lobe k for u_lobe in [c_k, c_k + w_k); u_lobe rescaled to [0, 1) for the lobe's own choice.
  int k = -1;
  float c = 0.0f;
  for (int j = 0; j < count; ++j) {
    const float w = lobes[size_t(j)].weight;
    if (!(w > 0.0f)) continue;
    k = j;
    if (u_lobe < c + w) break;
    c += w;
  }
  if (k < 0) return std::nullopt;
  const Lobe& l = lobes[size_t(k)];
  const float u = std::clamp((u_lobe - c) / l.weight, 0.0f, 0x1.fffffep-1f);
  std::optional<BsdfSample> s = bsdf_sample(l.bsdf, wo, u, u2);
  if (!s) return std::nullopt;
  if (s->is_delta) {
    s->f *= scale_of(l, wo, s->wi) * l.weight;
    s->pdf *= l.weight;
    return s;
  }
  s->f = eval(wo, s->wi);
  s->pdf = pdf(wo, s->wi);
  if (!(s->pdf > 0.0f)) return std::nullopt;
  return s;
}

}  // namespace glint
