// The glint Python module (glint._glint): the NDF library (bind_ndf.cpp), images
// (bind_image.cpp) and the renderer (bind_render.cpp). glint::Error becomes glint.Error.
#include <glint/core/error.h>

#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace glint::python {
void bind_ndf(py::module_& m);
void bind_image(py::module_& m);
void bind_render(py::module_& m);
}  // namespace glint::python

PYBIND11_MODULE(_glint, m) {
  m.doc() = "glint: filtered NDF queries on high-resolution normal maps and a glint renderer "
            "(Loubet et al. 2020)";
  py::register_exception<glint::Error>(m, "Error", PyExc_RuntimeError);
  glint::python::bind_ndf(m);
  glint::python::bind_image(m);
  glint::python::bind_render(m);
}
