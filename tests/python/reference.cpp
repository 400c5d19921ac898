// tests/python/reference.cpp — glint_py_reference: the C++ API's results for the Python
// module's tests, on inputs the tests write as raw float64 files.
//
//   glint_py_reference query  MAP U V SIGMA ALPHA MODE DHALF IN OUT  IN: N×5 (h, residual u)
//                                                                  OUT: N×3 (value, det., residual)
//   glint_py_reference sample MAP U V SIGMA ALPHA MODE IN OUT     IN: N×5 uniforms; OUT: N×4 (m~, texel)
//   glint_py_reference pdf    MAP U V SIGMA ALPHA MODE IN OUT     IN: N×5 (m~, residual u); OUT: N×3
//   glint_py_reference triangle IN OUT                            IN: N×8 (s0, s1, s2, alpha); OUT: N
//
// MAP: a file, or gen:SPEC for a generated map. Each query is one scalar call of the
// library as a C++ user makes it (evaluate_ndf(tree, query) builds its own footprint kernel).
#include <glint/core/error.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/normal_map.h>
#include <glint/ndf/slope_tree.h>
#include <glint/ndf/triangle_integral.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace glint;

std::vector<double> read_doubles(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error("cannot read " + path);
  std::vector<double> v(size_t(in.tellg()) / sizeof(double));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
  return v;
}

void write_doubles(const std::string& path, const std::vector<double>& v) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
  if (!out) throw Error("cannot write " + path);
}

NormalMap load_map(const std::string& source) {
  if (source.rfind("gen:", 0) == 0) return generate_normal_map(parse_generator_spec(source.substr(4)));
  return NormalMap::load(source);
}

int run(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "triangle" && argc == 4) {
    const std::vector<double> in = read_doubles(argv[2]);
    std::vector<double> out;
    for (size_t i = 0; i + 8 <= in.size(); i += 8)
      out.push_back(ggx_triangle_integral(glm::dvec2(in[i], in[i + 1]), glm::dvec2(in[i + 2], in[i + 3]),
                                          glm::dvec2(in[i + 4], in[i + 5]), glm::dvec2(in[i + 6], in[i + 7])));
    write_doubles(argv[3], out);
    return 0;
  }
  const bool query = cmd == "query";
  if (!((query && argc == 11) || ((cmd == "sample" || cmd == "pdf") && argc == 10))) {
    std::fprintf(stderr, "usage: see tests/python/reference.cpp\n");
    return 2;
  }
  const NormalMap map = load_map(argv[2]);
  const SlopeTree tree(map);
  NdfQuery q;
  q.footprint = Footprint::isotropic_texels({std::stod(argv[3]), std::stod(argv[4])}, std::stod(argv[5]),
                                            map.width(), map.height());
  q.alpha = glm::dvec2(std::stod(argv[6]));
  if (!parse_ndf_mode(argv[7], &q.mode)) throw Error(std::string("unknown mode ") + argv[7]);
  const int in_arg = query ? 9 : 8;
  if (query) {
    const double dhalf = std::stod(argv[8]);
    q.dhalf_duv = glm::dmat2(dhalf, 0.0, 0.0, dhalf);
  }
  const std::vector<double> in = read_doubles(argv[in_arg]);
  std::vector<double> out;
  const FootprintKernel kernel(q.footprint, map.width(), map.height());
  for (size_t i = 0; i + 5 <= in.size(); i += 5) {
    const double* p = &in[i];
    if (cmd == "sample") {
      glm::dvec2 texel;
      const glm::dvec2 m = sample_microfacet_slope(tree, kernel, q, p, &texel);
      out.insert(out.end(), {m.x, m.y, texel.x, texel.y});
      continue;
    }
    q.residual_u = {p[2], p[3], p[4]};
    NdfResult r;
    if (query) {
      q.half_slope = {p[0], p[1]};
      r = evaluate_ndf(tree, q);
    } else {
      r = pdf_microfacet_slope(tree, kernel, q, {p[0], p[1]});
    }
    out.insert(out.end(), {r.value, r.deterministic, r.residual});
  }
  write_doubles(argv[in_arg + 1], out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glint_py_reference: %s\n", e.what());
    return 1;
  }
}
