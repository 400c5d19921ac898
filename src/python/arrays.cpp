// NumPy batches, images and parallel loops for the glint module (arrays.h).
#include "arrays.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstring>

namespace glint::python {
namespace {

std::string shape_string(const std::vector<py::ssize_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

size_t Batch::count() const { return shape_count(leading); }

size_t shape_count(const std::vector<py::ssize_t>& shape) {
  size_t n = 1;
  for (py::ssize_t d : shape) n *= size_t(d);
  return n;
}

std::vector<py::ssize_t> concat(std::vector<py::ssize_t> a, std::initializer_list<py::ssize_t> b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Batch to_batch(const py::handle& value, std::vector<py::ssize_t> item, const char* name) {
  Batch b;
  b.array = DoubleArray::ensure(value);
  if (!b.array) throw py::value_error(std::string(name) + ": expected an array of numbers");
  const py::ssize_t nd = b.array.ndim(), ni = py::ssize_t(item.size());
  bool ok = nd >= ni;
  for (py::ssize_t k = 0; ok && k < ni; ++k) ok = b.array.shape(nd - ni + k) == item[size_t(k)];
  if (!ok) {
    std::vector<py::ssize_t> got(b.array.shape(), b.array.shape() + nd);
    throw py::value_error(std::string(name) + ": expected shape " + shape_string(item) + " or (N, " +
                          shape_string(item).substr(1) + ", got " + shape_string(got));
  }
  b.leading.assign(b.array.shape(), b.array.shape() + (nd - ni));
  for (py::ssize_t d : item) b.item_size *= size_t(d);
  return b;
}

std::vector<py::ssize_t> batch_shape(std::initializer_list<const Batch*> batches) {
  std::vector<py::ssize_t> shape;
  bool found = false;
  for (const Batch* b : batches) {
    if (!b || b->broadcast()) continue;
    if (found && b->leading != shape)
      throw py::value_error("batch shapes differ: " + shape_string(shape) + " and " + shape_string(b->leading));
    shape = b->leading;
    found = true;
  }
  return shape;
}

py::array image_to_array(Image&& image) {
  auto* pixels = new std::vector<float>(std::move(image.pixels));
  py::capsule owner(pixels, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  const py::ssize_t h = image.height, w = image.width, c = image.channels;
  if (c == 1) return py::array_t<float>({h, w}, pixels->data(), owner);
  return py::array_t<float>({h, w, c}, pixels->data(), owner);
}

Image array_to_image(const py::handle& value, const char* name) {
  FloatArray a = FloatArray::ensure(value);
  if (!a || (a.ndim() != 2 && a.ndim() != 3))
    throw py::value_error(std::string(name) + ": expected an H×W or H×W×C array of numbers");
  Image img;
  img.height = int(a.shape(0));
  img.width = int(a.shape(1));
  img.channels = a.ndim() == 3 ? int(a.shape(2)) : 1;
  img.pixels.resize(size_t(a.size()));
  if (a.size() > 0) std::memcpy(img.pixels.data(), a.data(), size_t(a.size()) * sizeof(float));
  return img;
}

void parallel_chunks(size_t n, int threads, const std::function<void(size_t, size_t)>& body) {
  if (n == 0) return;
  if (threads == 1) return body(0, n);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256),
                      [&](const tbb::blocked_range<size_t>& r) { body(r.begin(), r.end()); });
  });
}

}  // namespace glint::python
