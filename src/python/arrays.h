// src/python/arrays.h — NumPy arrays in and out of the glint module: batches of fixed-size
// items (the vectorized calls), images, and parallel loops over a batch without the GIL.
#pragma once

#include <glint/io/image.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace glint::python {

namespace py = pybind11;

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// Items of shape `item` (e.g. {2} for a slope, {2, 2} for a matrix, {} for a number): an
// array of shape leading + item holds prod(leading) of them; an array of shape item alone is
// one item, broadcast over any batch. The data is the array's own (contiguous, float64).
struct Batch {
  DoubleArray array;
  std::vector<py::ssize_t> leading;  // empty: one item, broadcast
  size_t item_size = 1;              // doubles per item

  bool broadcast() const { return leading.empty(); }
  size_t count() const;
  const double* operator[](size_t i) const { return array.data() + (broadcast() ? 0 : i * item_size); }
};

// Reads `value` as a batch of items of shape `item`; throws ValueError naming `name`.
Batch to_batch(const py::handle& value, std::vector<py::ssize_t> item, const char* name);

// The common leading shape of the batches (ignoring broadcast ones); throws ValueError when
// two differ. Empty when every batch is a single item.
std::vector<py::ssize_t> batch_shape(std::initializer_list<const Batch*> batches);
size_t shape_count(const std::vector<py::ssize_t>& shape);
std::vector<py::ssize_t> concat(std::vector<py::ssize_t> a, std::initializer_list<py::ssize_t> b);

// An image as an H×W×C float32 array (H×W for one channel) owning the pixels (no copy).
py::array image_to_array(Image&& image);
// An H×W×C or H×W array (any real dtype) as an Image (copied to float32).
Image array_to_image(const py::handle& value, const char* name);

// Runs body(begin, end) over [0, n) in chunks on `threads` threads (0 = all, 1 = this
// thread alone, in order). Called without the GIL.
void parallel_chunks(size_t n, int threads, const std::function<void(size_t, size_t)>& body);

}  // namespace glint::python
