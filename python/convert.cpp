// numpy arrays <-> the library's types (python/convert.h).
#include "convert.h"

#include <cmath>
#include <variant>

namespace vorotet_python {

using voronoi::Error;
using voronoi::Status;

void check(const Error& error) {
  if (!error.ok()) throw LibraryError{error};
}

void bad_argument(const std::string& what, const std::string& message) {
  throw LibraryError{voronoi::make_error(Status::kInvalidArgument, what, 0, message)};
}

std::function<bool(double)> interruptible() {
  return [](double) {
    py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() == 0;
  };
}

void rethrow_interrupt(const Error& error) {
  if (error.status == Status::kCancelled && PyErr_Occurred()) throw py::error_already_set();
}

namespace {

std::string shape_of(const py::array& a) {
  std::string out = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    if (k > 0) out += ", ";
    out += std::to_string(a.shape(k));
  }
  return out + (a.ndim() == 1 ? ",)" : ")");
}

// `h` as an array of `columns` columns of numbers (integers only when `integers`), converted to
// a C-contiguous array of T. Errors name `where` (the mesh) and `what` (the argument).
template <typename T>
py::array_t<T, py::array::c_style | py::array::forcecast> table(py::handle h, py::ssize_t columns,
                                                                bool integers,
                                                                const std::string& where,
                                                                const std::string& what) {
  const py::array a = py::array::ensure(h);
  const std::string want = what + " must be a (k, " + std::to_string(columns) + ") array of " +
                           (integers ? std::string("integers") : std::string("numbers"));
  if (!a) bad_argument(where, want + ", got a " + std::string(py::str(h.get_type())));
  if (a.ndim() != 2 || a.shape(1) != columns) {
    bad_argument(where, want + ", got shape " + shape_of(a));
  }
  const char kind = a.dtype().kind();
  if (!(kind == 'i' || kind == 'u' || (!integers && kind == 'f'))) {
    bad_argument(where, want + ", got dtype " + std::string(py::str(a.dtype())));
  }
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
}

}  // namespace

voronoi::ReadResult scene_of(py::handle V, py::handle F, const std::string& name) {
  const auto v = table<double>(V, 3, false, name, "V");
  const auto f = table<std::int64_t>(F, 3, true, name, "F");
  const voronoi::MeshArrays mesh{name,
                                 {v.data(), static_cast<std::size_t>(v.size())},
                                 {f.data(), static_cast<std::size_t>(f.size())}};
  voronoi::ReadResult r = voronoi::read_scene_from_arrays(std::span(&mesh, 1));
  check(r.error);
  return r;
}

voronoi::ReadResult scene_of(py::handle objects) {
  if (py::isinstance<py::array>(objects)) {
    bad_argument("objects",
                 "must be a list of (V, F) or (V, F, name) tuples, got one array "
                 "(V without F?)");
  }
  if (!py::isinstance<py::sequence>(objects) || py::isinstance<py::str>(objects)) {
    bad_argument("objects", "must be a list of (V, F) or (V, F, name) tuples");
  }
  const py::sequence list = py::reinterpret_borrow<py::sequence>(objects);
  if (list.size() == 0) bad_argument("objects", "the list is empty");
  // The arrays stay alive (and contiguous) until the scene is read.
  std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> vs;
  std::vector<py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>> fs;
  std::vector<voronoi::MeshArrays> meshes;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const py::object item = list[i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    if (!py::isinstance<py::sequence>(item) || py::isinstance<py::str>(item) ||
        (py::len(item) != 2 && py::len(item) != 3)) {
      bad_argument(where, "must be a (V, F) or (V, F, name) tuple");
    }
    const py::sequence t = py::reinterpret_borrow<py::sequence>(item);
    std::string name = "mesh " + std::to_string(i);
    if (t.size() == 3) {
      if (!py::isinstance<py::str>(t[2])) bad_argument(where, "the name must be a str");
      name = t[2].cast<std::string>();
    }
    vs.push_back(table<double>(t[0], 3, false, name, "V"));
    fs.push_back(table<std::int64_t>(t[1], 3, true, name, "F"));
    meshes.push_back({name,
                      {vs.back().data(), static_cast<std::size_t>(vs.back().size())},
                      {fs.back().data(), static_cast<std::size_t>(fs.back().size())}});
  }
  voronoi::ReadResult r = voronoi::read_scene_from_arrays(meshes);
  check(r.error);
  return r;
}

std::vector<voronoi::Vec3> points_of(py::handle points, const std::string& what) {
  const auto p = table<double>(points, 3, false, what, what);
  std::vector<voronoi::Vec3> out(static_cast<std::size_t>(p.shape(0)));
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double x = p.data()[3 * i + k];
      if (!std::isfinite(x)) {
        bad_argument(what, "point " + std::to_string(i) + " has a non-finite coordinate");
      }
      out[i][k] = x;
    }
  }
  return out;
}

py::array_t<double> points_array(std::span<const voronoi::Vec3> points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  double* out = a.mutable_data();
  for (const voronoi::Vec3& p : points) {
    for (int k = 0; k < 3; ++k) *out++ = p[k];
  }
  return a;
}

py::array_t<std::int64_t> triangles_array(std::span<const voronoi::Tri> triangles) {
  py::array_t<std::int64_t> a({static_cast<py::ssize_t>(triangles.size()), py::ssize_t{3}});
  std::int64_t* out = a.mutable_data();
  for (const voronoi::Tri& t : triangles) {
    for (int k = 0; k < 3; ++k) *out++ = t[k];
  }
  return a;
}

namespace {

template <typename T>
py::array vector_array(const std::vector<T>& values) {
  py::array_t<T> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::dict properties(const std::vector<voronoi::PlyProperty>& props) {
  py::dict d;
  for (const voronoi::PlyProperty& p : props) {
    d[py::str(p.name)] = std::visit([](const auto& v) { return vector_array(v); }, p.values);
  }
  return d;
}

}  // namespace

py::dict soup_dict(const voronoi::PlySoup& soup) {
  py::dict d;
  d["vertices"] = points_array(soup.vertices);
  d["vertex"] = properties(soup.vertex_properties);
  if (!soup.face_offsets.empty()) {
    const std::size_t nf = soup.face_offsets.size() - 1;
    bool triangles = true;
    for (std::size_t f = 0; f < nf; ++f) {
      triangles = triangles && soup.face_offsets[f + 1] - soup.face_offsets[f] == 3;
    }
    if (triangles) {
      py::array_t<std::int64_t> a({static_cast<py::ssize_t>(nf), py::ssize_t{3}});
      std::copy(soup.face_indices.begin(), soup.face_indices.end(), a.mutable_data());
      d["faces"] = a;
    } else {
      py::list faces;
      for (std::size_t f = 0; f < nf; ++f) {
        faces.append(vector_array(
            std::vector<std::int64_t>(soup.face_indices.begin() + soup.face_offsets[f],
                                      soup.face_indices.begin() + soup.face_offsets[f + 1])));
      }
      d["faces"] = faces;
    }
    d["face"] = properties(soup.face_properties);
  }
  if (!soup.edges.empty()) {
    py::array_t<std::int64_t> a({static_cast<py::ssize_t>(soup.edges.size()), py::ssize_t{2}});
    std::int64_t* out = a.mutable_data();
    for (const auto& e : soup.edges) {
      *out++ = e[0];
      *out++ = e[1];
    }
    d["edges"] = a;
    d["edge"] = properties(soup.edge_properties);
  }
  return d;
}

}  // namespace vorotet_python
