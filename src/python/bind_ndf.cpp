// The NDF library in Python: normal maps (files, generators, arrays), the slope tree,
// queries, sampling, NDF images, the triangle integral and the query counters. Vectorized
// calls loop over NumPy batches in C++ without the GIL, with the same library calls one
// scalar call makes, so a batch equals the loop bit for bit.
#include "arrays.h"

#include <glint/core/error.h>
#include <glint/ndf/footprint.h>
#include <glint/ndf/generators.h>
#include <glint/ndf/ndf_image.h>
#include <glint/ndf/ndf_query.h>
#include <glint/ndf/normal_map.h>
#include <glint/ndf/slope_tree.h>
#include <glint/ndf/triangle_integral.h>
#include "ndf/ndf_counters.h"

#include <pybind11/stl.h>

#include <optional>

namespace glint::python {
namespace {

using namespace pybind11::literals;

// ---- normal maps ----------------------------------------------------------------------

NormalMapLoadOptions load_options(bool green_down, bool repair, double min_z) {
  NormalMapLoadOptions o;
  o.green_down = green_down;
  o.repair = repair;
  o.min_z = min_z;
  return o;
}

py::dict report_dict(const NormalMapLoadReport& r) {
  return py::dict("repaired_texels"_a = r.repaired_texels, "bits_per_channel"_a = r.bits_per_channel,
                  "was_float"_a = r.was_float);
}

py::object with_report(NormalMap&& map, const NormalMapLoadReport& report, bool want_report) {
  py::object m = py::cast(std::move(map));
  if (!want_report) return m;
  return py::make_tuple(m, report_dict(report));
}

// H×W×3 normals or H×W×2 slopes; copied once into the map's slope planes.
py::object map_from_array(const py::handle& value, bool green_down, bool repair, double min_z,
                          const std::string& name, bool want_report) {
  FloatArray a = FloatArray::ensure(value);
  if (!a || a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 2))
    throw py::value_error("NormalMap.from_array: expected an H×W×3 array of normals or an H×W×2 array of "
                          "slopes");
  const int h = int(a.shape(0)), w = int(a.shape(1));
  const NormalMapLoadOptions o = load_options(green_down, repair, min_z);
  NormalMapLoadReport report;
  NormalMap map;
  {
    py::gil_scoped_release release;
    map = a.shape(2) == 3 ? NormalMap::from_normals(w, h, a.data(), name, o, &report)
                          : NormalMap::from_slopes(w, h, a.data(), name, o, &report);
  }
  return with_report(std::move(map), report, want_report);
}

// A read-only H×W view of one slope plane, kept alive by the map.
py::array plane_view(const NormalMap& map, const float* plane, py::handle owner) {
  py::array_t<float> view({py::ssize_t(map.height()), py::ssize_t(map.width())}, plane, owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

// ---- query parameters -------------------------------------------------------------------

glm::dvec2 to_alpha(const py::handle& alpha) {
  Batch b = to_batch(alpha, {}, "alpha");
  if (b.broadcast()) return glm::dvec2(b[0][0]);
  b = to_batch(alpha, {2}, "alpha");
  if (!b.broadcast()) throw py::value_error("alpha: one number or a pair (alpha_x, alpha_y)");
  return {b[0][0], b[0][1]};
}

glm::dmat2 to_mat2(const py::handle& value, const char* name) {
  if (value.is_none()) return glm::dmat2(0.0);
  Batch b = to_batch(value, {}, name);
  if (b.broadcast()) return glm::dmat2(b[0][0]);  // a number: that multiple of the identity
  b = to_batch(value, {2, 2}, name);
  if (!b.broadcast()) throw py::value_error(std::string(name) + ": one number or a 2×2 matrix");
  // Rows of the NumPy matrix are rows of the math: M[r][c] → glm's column c, row r.
  const double* p = b[0];
  return glm::dmat2(p[0], p[2], p[1], p[3]);
}

NdfMode to_mode(const py::handle& mode, glm::dvec2 alpha) {
  if (mode.is_none()) return alpha.x > 0.0 && alpha.y > 0.0 ? NdfMode::Rough : NdfMode::Smooth;
  if (py::isinstance<NdfMode>(mode)) return mode.cast<NdfMode>();
  const std::string name = py::str(mode);
  NdfMode m = NdfMode::Rough;
  if (!parse_ndf_mode(name, &m))
    throw py::value_error("mode: unknown mode '" + name + "' (rough, conservative, smooth, brute)");
  return m;
}

// The footprint arguments: centre uv and one of sigma (texels, isotropic) or covariance (uv²).
struct FootprintArgs {
  Batch uv, sigma, covariance;
  bool has_sigma = false;
  double truncation = 3.0;
  int width = 0, height = 0;

  FootprintArgs(const SlopeTree& tree, const py::handle& uv_, const py::handle& sigma_,
                const py::handle& covariance_, double truncation_)
      : truncation(truncation_), width(tree.map().width()), height(tree.map().height()) {
    if (sigma_.is_none() == covariance_.is_none())
      throw py::value_error("give exactly one of sigma (texels) or covariance (uv², 2×2)");
    uv = to_batch(uv_, {2}, "uv");
    has_sigma = !sigma_.is_none();
    if (has_sigma) sigma = to_batch(sigma_, {}, "sigma");
    else covariance = to_batch(covariance_, {2, 2}, "covariance");
  }
  const Batch& size() const { return has_sigma ? sigma : covariance; }
  bool broadcast() const { return uv.broadcast() && size().broadcast(); }

  Footprint at(size_t i) const {
    const glm::dvec2 c(uv[i][0], uv[i][1]);
    if (has_sigma) return Footprint::isotropic_texels(c, sigma[i][0], width, height, truncation);
    const double* m = covariance[i];
    Footprint f;
    f.centre = c;
    f.covariance = glm::dmat2(m[0], m[2], m[1], m[3]);
    f.truncation = truncation;
    return f;
  }
};

// ---- results ----------------------------------------------------------------------------

// The arrays of a batch of NdfResult, allocated with the GIL held, filled without it.
struct ResultArrays {
  py::array_t<double> value, deterministic, residual, offset;
  py::array_t<uint32_t> nodes, tested, integrated;
  double *v, *d, *r, *o;
  uint32_t *n, *t, *g;

  explicit ResultArrays(const std::vector<py::ssize_t>& shape)
      : value(shape), deterministic(shape), residual(shape), offset(concat(shape, {2})),
        nodes(shape), tested(shape), integrated(shape), v(value.mutable_data()),
        d(deterministic.mutable_data()), r(residual.mutable_data()), o(offset.mutable_data()),
        n(nodes.mutable_data()), t(tested.mutable_data()), g(integrated.mutable_data()) {}

  void set(size_t i, const NdfResult& res) {
    v[i] = res.value;
    d[i] = res.deterministic;
    r[i] = res.residual;
    o[2 * i] = res.offset.x;
    o[2 * i + 1] = res.offset.y;
    n[i] = res.stats.nodes_visited;
    t[i] = res.stats.triangles_tested;
    g[i] = res.stats.triangles_integrated;
  }
  py::dict to_dict() const {
    return py::dict("value"_a = value, "deterministic"_a = deterministic, "residual"_a = residual,
                    "offset"_a = offset, "nodes_visited"_a = nodes, "triangles_tested"_a = tested,
                    "triangles_integrated"_a = integrated);
  }
};

py::dict result_dict(const NdfResult& r) {
  return py::dict("value"_a = r.value, "deterministic"_a = r.deterministic, "residual"_a = r.residual,
                  "offset"_a = py::make_tuple(r.offset.x, r.offset.y),
                  "nodes_visited"_a = r.stats.nodes_visited, "triangles_tested"_a = r.stats.triangles_tested,
                  "triangles_integrated"_a = r.stats.triangles_integrated);
}

// The fixed part of a query (everything but footprint, half vector and residual uniforms).
NdfQuery base_query(const py::handle& alpha, const py::handle& mode, const py::handle& dhalf_duv,
                    const py::handle& dnormal_duv, bool no_tree) {
  NdfQuery q;
  q.alpha = to_alpha(alpha);
  q.mode = to_mode(mode, q.alpha);
  q.dhalf_duv = to_mat2(dhalf_duv, "dhalf_duv");
  q.dnormal_duv = to_mat2(dnormal_duv, "dnormal_duv");
  q.no_tree = no_tree;
  return q;
}

// Runs per_item(kernel, query, i) over a batch: one kernel per chunk when the footprint is
// shared (a kernel is used by one thread), else one per item.
template <class F>
void for_each_query(const SlopeTree& tree, const FootprintArgs& fp, const NdfQuery& base, size_t n,
                    int threads, F&& per_item) {
  const int w = tree.map().width(), h = tree.map().height();
  parallel_chunks(n, threads, [&](size_t begin, size_t end) {
    NdfQuery q = base;
    if (fp.broadcast()) {
      q.footprint = fp.at(0);
      const FootprintKernel kernel(q.footprint, w, h);
      for (size_t i = begin; i < end; ++i) per_item(kernel, q, i);
    } else {
      for (size_t i = begin; i < end; ++i) {
        q.footprint = fp.at(i);
        const FootprintKernel kernel(q.footprint, w, h);
        per_item(kernel, q, i);
      }
    }
  });
}

py::object query(const SlopeTree& tree, const py::handle& h, const py::handle& uv, const py::handle& sigma,
                 const py::handle& covariance, const py::handle& alpha, const py::handle& mode,
                 const py::handle& dhalf_duv, const py::handle& dnormal_duv, const py::handle& residual_u,
                 double truncation, bool no_tree, int threads) {
  const FootprintArgs fp(tree, uv, sigma, covariance, truncation);
  const Batch hb = to_batch(h, {2}, "h");
  const Batch ub = to_batch(residual_u.is_none() ? py::cast(std::vector<double>{0.5, 0.5, 0.5}) : residual_u,
                            {3}, "residual_u");
  NdfQuery q = base_query(alpha, mode, dhalf_duv, dnormal_duv, no_tree);
  const std::vector<py::ssize_t> shape = batch_shape({&hb, &ub, &fp.uv, &fp.size()});
  if (hb.broadcast() && ub.broadcast() && fp.broadcast()) {  // one query: exactly evaluate_ndf(tree, q)
    q.footprint = fp.at(0);
    q.half_slope = {hb[0][0], hb[0][1]};
    q.residual_u = {ub[0][0], ub[0][1], ub[0][2]};
    NdfResult r;
    {
      py::gil_scoped_release release;
      r = evaluate_ndf(tree, q);
    }
    return result_dict(r);
  }
  ResultArrays out(shape);
  {
    py::gil_scoped_release release;
    for_each_query(tree, fp, q, shape_count(shape), threads,
                   [&](const FootprintKernel& kernel, NdfQuery& qi, size_t i) {
                     qi.half_slope = {hb[i][0], hb[i][1]};
                     qi.residual_u = {ub[i][0], ub[i][1], ub[i][2]};
                     out.set(i, evaluate_ndf(tree, kernel, qi));
                   });
  }
  return out.to_dict();
}

py::tuple sample_slopes(const SlopeTree& tree, const py::handle& u, const py::handle& uv, const py::handle& sigma,
                        const py::handle& covariance, const py::handle& alpha, const py::handle& mode,
                        const py::handle& dnormal_duv, double truncation, int threads) {
  const FootprintArgs fp(tree, uv, sigma, covariance, truncation);
  const Batch ub = to_batch(u, {5}, "u");
  const NdfQuery q = base_query(alpha, mode, py::none(), dnormal_duv, false);
  const std::vector<py::ssize_t> shape = batch_shape({&ub, &fp.uv, &fp.size()});
  py::array_t<double> slopes(concat(shape, {2})), texels(concat(shape, {2}));
  double* s = slopes.mutable_data();
  double* t = texels.mutable_data();
  {
    py::gil_scoped_release release;
    for_each_query(tree, fp, q, shape_count(shape), threads,
                   [&](const FootprintKernel& kernel, NdfQuery& qi, size_t i) {
                     glm::dvec2 texel;
                     const glm::dvec2 m = sample_microfacet_slope(tree, kernel, qi, ub[i], &texel);
                     s[2 * i] = m.x;
                     s[2 * i + 1] = m.y;
                     t[2 * i] = texel.x;
                     t[2 * i + 1] = texel.y;
                   });
  }
  return py::make_tuple(slopes, texels);
}

py::object pdf_slopes(const SlopeTree& tree, const py::handle& slope, const py::handle& uv, const py::handle& sigma,
                      const py::handle& covariance, const py::handle& alpha, const py::handle& mode,
                      const py::handle& dnormal_duv, const py::handle& residual_u, double truncation,
                      int threads) {
  const FootprintArgs fp(tree, uv, sigma, covariance, truncation);
  const Batch sb = to_batch(slope, {2}, "slope");
  const Batch ub = to_batch(residual_u.is_none() ? py::cast(std::vector<double>{0.5, 0.5, 0.5}) : residual_u,
                            {3}, "residual_u");
  const NdfQuery q = base_query(alpha, mode, py::none(), dnormal_duv, false);
  const std::vector<py::ssize_t> shape = batch_shape({&sb, &ub, &fp.uv, &fp.size()});
  const bool one = shape.empty();
  ResultArrays out(shape);
  {
    py::gil_scoped_release release;
    for_each_query(tree, fp, q, shape_count(shape), threads,
                   [&](const FootprintKernel& kernel, NdfQuery& qi, size_t i) {
                     qi.residual_u = {ub[i][0], ub[i][1], ub[i][2]};
                     out.set(i, pdf_microfacet_slope(tree, kernel, qi, {sb[i][0], sb[i][1]}));
                   });
  }
  if (!one) return out.to_dict();
  NdfResult r;
  r.value = out.v[0];
  r.deterministic = out.d[0];
  r.residual = out.r[0];
  r.offset = {out.o[0], out.o[1]};
  r.stats = {out.n[0], out.t[0], out.g[0]};
  return result_dict(r);
}

// ggx_triangle_integral / ggx_triangle_mean_density over batches of triangles.
template <double (*F)(glm::dvec2, glm::dvec2, glm::dvec2, glm::dvec2)>
py::object triangle_function(const py::handle& s0, const py::handle& s1, const py::handle& s2,
                             const py::handle& alpha) {
  const Batch a = to_batch(s0, {2}, "s0"), b = to_batch(s1, {2}, "s1"), c = to_batch(s2, {2}, "s2");
  // alpha: one number (isotropic, for every triangle), or pairs (alpha_x, alpha_y).
  const bool scalar_alpha = DoubleArray::ensure(alpha).ndim() == 0;
  const Batch al = scalar_alpha ? to_batch(alpha, {}, "alpha") : to_batch(alpha, {2}, "alpha");
  const std::vector<py::ssize_t> shape = batch_shape({&a, &b, &c, &al});
  auto alpha_at = [&](size_t i) {
    return scalar_alpha ? glm::dvec2(al[i][0]) : glm::dvec2(al[i][0], al[i][1]);
  };
  auto v2 = [](const double* p) { return glm::dvec2(p[0], p[1]); };
  if (shape.empty()) return py::float_(F(v2(a[0]), v2(b[0]), v2(c[0]), alpha_at(0)));
  py::array_t<double> out(shape);
  double* o = out.mutable_data();
  const size_t n = shape_count(shape);
  py::gil_scoped_release release;
  for (size_t i = 0; i < n; ++i) o[i] = F(v2(a[i]), v2(b[i]), v2(c[i]), alpha_at(i));
  return out;
}

py::object ndf_image(const SlopeTree& tree, std::pair<double, double> uv, double sigma, const py::handle& alpha,
                     const py::handle& mode, double dhalf, int size, double window,
                     std::pair<double, double> window_centre, uint64_t seed) {
  if (size < 1 || size > 8192) throw py::value_error("size " + std::to_string(size) + ": must be in [1, 8192]");
  NdfImageSettings s;
  s.uv = {uv.first, uv.second};
  s.sigma = sigma;
  s.alpha = to_alpha(alpha);
  s.mode = to_mode(mode, s.alpha);
  s.dhalf = dhalf;
  s.size = size;
  s.window = window;
  s.window_centre = {window_centre.first, window_centre.second};
  s.seed = seed;
  NdfImage img;
  {
    py::gil_scoped_release release;
    img = render_ndf_image(tree.map(), tree, s);
  }
  return py::dict("image"_a = image_to_array(std::move(img.image)),
                  "centre"_a = py::make_tuple(img.centre.x, img.centre.y), "half"_a = img.half,
                  "cell_count"_a = img.cell_count, "clamped"_a = img.clamped, "integral"_a = img.integral,
                  "peak"_a = img.peak, "nodes_visited"_a = img.nodes_visited,
                  "triangles_tested"_a = img.triangles_tested,
                  "triangles_integrated"_a = img.triangles_integrated, "query_seconds"_a = img.query_seconds,
                  "mode"_a = to_string(s.mode));
}

}  // namespace

void bind_ndf(py::module_& m) {
  py::enum_<NdfMode>(m, "NdfMode", "Estimator of a filtered NDF query (glint/ndf/ndf_query.h)")
      .value("Rough", NdfMode::Rough, "alpha > 0: 95% clamp plus the unbiased one-sample residual")
      .value("Conservative", NdfMode::Conservative, "alpha > 0: 99.9% clamp, no residual")
      .value("Smooth", NdfMode::Smooth, "alpha = 0: the 2×2 solve per triangle")
      .value("BruteForce", NdfMode::BruteForce, "every triangle of the footprint, no tree, no clamp");

  py::class_<NormalMap>(m, "NormalMap",
                        "A tangent-space normal map stored as slopes m~ = (-n.x/n.z, -n.y/n.z) in two float "
                        "planes; texel (x, y) at uv ((x + 0.5)/W, (y + 0.5)/H), row 0 first; tiles.")
      .def(py::init<int, int>(), "width"_a, "height"_a, "An all-flat map (slope 0).")
      .def_static(
          "load",
          [](const std::string& path, bool green_down, bool repair, double min_z, bool report) {
            NormalMapLoadReport r;
            NormalMap map;
            {
              py::gil_scoped_release release;
              map = NormalMap::load(path, load_options(green_down, repair, min_z), &r);
            }
            return with_report(std::move(map), r, report);
          },
          "path"_a, py::kw_only(), "green_down"_a = false, "repair"_a = false, "min_z"_a = 1e-3,
          "report"_a = false, "Loads an 8/16-bit PNG/TIFF/JPEG or float EXR/TIFF normal map (NormalMap::load).")
      .def_static(
          "generate",
          [](const std::string& spec, const std::optional<std::string>& cache_dir) {
            const GeneratorSpec g = parse_generator_spec(spec);
            py::gil_scoped_release release;
            return cache_dir ? cached_normal_map(g, *cache_dir) : generate_normal_map(g);
          },
          "spec"_a, "cache_dir"_a = py::none(),
          "A generated map from a spec such as scratches:2048:seed=3; with cache_dir, cached there.")
      .def_static("from_array", &map_from_array, "array"_a, py::kw_only(), "green_down"_a = false,
                  "repair"_a = false, "min_z"_a = 1e-3, "name"_a = "array", "report"_a = false,
                  "From an H×W×3 array of normals or an H×W×2 array of slopes, validated as the loader does.")
      .def_property_readonly("width", &NormalMap::width)
      .def_property_readonly("height", &NormalMap::height)
      .def_property_readonly("shape", [](const NormalMap& n) { return py::make_tuple(n.height(), n.width()); })
      .def_property_readonly("bytes", &NormalMap::bytes)
      .def_property_readonly("slopes_x",
                             [](py::object self) {
                               const NormalMap& n = self.cast<const NormalMap&>();
                               return plane_view(n, n.slopes_x(), self);
                             })
      .def_property_readonly("slopes_y",
                             [](py::object self) {
                               const NormalMap& n = self.cast<const NormalMap&>();
                               return plane_view(n, n.slopes_y(), self);
                             })
      .def("slope", [](const NormalMap& n, int x, int y) {
        const glm::vec2 s = n.slope(x, y);
        return py::make_tuple(s.x, s.y);
      }, "x"_a, "y"_a)
      .def("normal", [](const NormalMap& n, int x, int y) {
        const glm::vec3 v = n.normal(x, y);
        return py::make_tuple(v.x, v.y, v.z);
      }, "x"_a, "y"_a)
      .def("slopes", [](const NormalMap& n) {
        py::array_t<float> a({py::ssize_t(n.height()), py::ssize_t(n.width()), py::ssize_t(2)});
        float* p = a.mutable_data();
        for (size_t i = 0; i < n.texel_count(); ++i) {
          p[2 * i] = n.slopes_x()[i];
          p[2 * i + 1] = n.slopes_y()[i];
        }
        return a;
      })
      .def("normals", [](const NormalMap& n) {
        py::array_t<float> a({py::ssize_t(n.height()), py::ssize_t(n.width()), py::ssize_t(3)});
        float* p = a.mutable_data();
        for (int y = 0; y < n.height(); ++y)
          for (int x = 0; x < n.width(); ++x, p += 3) {
            const glm::vec3 v = n.normal(x, y);
            p[0] = v.x, p[1] = v.y, p[2] = v.z;
          }
        return a;
      })
      .def("__repr__", [](const NormalMap& n) {
        return "<glint.NormalMap " + std::to_string(n.width()) + "x" + std::to_string(n.height()) + ">";
      });

  py::class_<SlopeTree>(m, "SlopeTree", "The quad-tree of slope bounds over a map (keeps the map alive).")
      .def(py::init<const NormalMap&>(), "map"_a, py::keep_alive<1, 2>(), py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("map", &SlopeTree::map, py::return_value_policy::reference_internal)
      .def_property_readonly_static("leaf_level", [](py::object) { return SlopeTree::kLeafLevel; })
      .def_property_readonly("top_level", &SlopeTree::top_level)
      .def_property_readonly("bytes", &SlopeTree::bytes)
      .def_property_readonly("build_seconds", &SlopeTree::build_seconds)
      .def("level_shape", [](const SlopeTree& t, int level) {
        if (level < SlopeTree::kLeafLevel || level > t.top_level())
          throw py::index_error("level " + std::to_string(level) + " outside [" +
                                std::to_string(SlopeTree::kLeafLevel) + ", " + std::to_string(t.top_level()) + "]");
        return py::make_tuple(t.level_height(level), t.level_width(level));
      }, "level"_a)
      .def("boxes", [](py::object self, int level) {
        const SlopeTree& t = self.cast<const SlopeTree&>();
        if (level < SlopeTree::kLeafLevel || level > t.top_level())
          throw py::index_error("level " + std::to_string(level) + " outside [" +
                                std::to_string(SlopeTree::kLeafLevel) + ", " + std::to_string(t.top_level()) + "]");
        static_assert(sizeof(SlopeBox) == 4 * sizeof(float));
        py::array_t<float> view({py::ssize_t(t.level_height(level)), py::ssize_t(t.level_width(level)), py::ssize_t(4)},
                                &t.node(level, 0, 0).lo_x, self);
        py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
        return view;
      }, "level"_a);

  m.def("query", &query,
        "P-bar at half-vector slope(s) h over a Gaussian footprint (evaluate_ndf), for one query or "
        "NumPy batches; returns value, deterministic, residual, offset and per-query counts.",
        "tree"_a, "h"_a, py::kw_only(), "uv"_a = std::make_pair(0.5, 0.5), "sigma"_a = py::none(),
        "covariance"_a = py::none(), "alpha"_a = 0.005, "mode"_a = py::none(), "dhalf_duv"_a = py::none(),
        "dnormal_duv"_a = py::none(), "residual_u"_a = py::none(), "truncation"_a = 3.0, "no_tree"_a = false,
        "threads"_a = 0);
  m.def("sample_microfacet_slope", &sample_slopes,
        "Microfacet slopes drawn from the footprint, from five uniforms each; returns (slopes, texels).",
        "tree"_a, "u"_a, py::kw_only(), "uv"_a = std::make_pair(0.5, 0.5), "sigma"_a = py::none(),
        "covariance"_a = py::none(), "alpha"_a = 0.005, "mode"_a = py::none(), "dnormal_duv"_a = py::none(),
        "truncation"_a = 3.0, "threads"_a = 0);
  m.def("pdf_microfacet_slope", &pdf_slopes,
        "The density of sample_microfacet_slope at slope(s): P-bar at fixed half vector, as query returns it.",
        "tree"_a, "slope"_a, py::kw_only(), "uv"_a = std::make_pair(0.5, 0.5), "sigma"_a = py::none(),
        "covariance"_a = py::none(), "alpha"_a = 0.005, "mode"_a = py::none(), "dnormal_duv"_a = py::none(),
        "residual_u"_a = py::none(), "truncation"_a = 3.0, "threads"_a = 0);
  m.def("ggx_triangle_integral", &triangle_function<&ggx_triangle_integral>,
        "Integral of the centred GGX slope density over slope triangles (Eq. 13-14), vectorized.", "s0"_a,
        "s1"_a, "s2"_a, "alpha"_a);
  m.def("ggx_triangle_mean_density", &triangle_function<&ggx_triangle_mean_density>,
        "Mean GGX slope density over slope triangles (defined for degenerate ones), vectorized.", "s0"_a,
        "s1"_a, "s2"_a, "alpha"_a);
  m.def("ndf_image", &ndf_image,
        "What glint ndf draws: P-bar of one footprint over a window of half-vector slopes, as an array.",
        "tree"_a, py::kw_only(), "uv"_a = std::make_pair(0.5, 0.5), "sigma"_a = 8.0, "alpha"_a = 0.005,
        "mode"_a = py::none(), "dhalf"_a = 0.0, "size"_a = 512, "window"_a = 0.0,
        "window_centre"_a = std::make_pair(0.0, 0.0), "seed"_a = 1);
  m.def("ndf_preview", [](const py::handle& image, float peak, bool log_scale) {
    return image_to_array(ndf_preview(array_to_image(image, "image"), peak, log_scale));
  }, "image"_a, "peak"_a, "log_scale"_a = false, "The colour-mapped RGB preview glint ndf writes as PNG.");
  m.def("ndf_counters", [] {
    const NdfCounters c = ndf_counters_total();
    return py::dict("queries"_a = c.queries, "nodes_visited"_a = c.nodes_visited,
                    "triangles_tested"_a = c.triangles_tested, "triangles_integrated"_a = c.triangles_integrated);
  }, "Totals of the NDF queries made in this process so far.");
  m.def("generator_spec", [](const std::string& spec) { return to_string(parse_generator_spec(spec)); }, "spec"_a,
        "The canonical form of a generator spec.");
}

}  // namespace glint::python
