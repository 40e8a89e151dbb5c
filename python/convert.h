// The Python module's conversions between numpy arrays and the library's types, shared by the
// binding files. Every check of a Python argument happens here, before any library call; the
// library's own checks (finite coordinates, indices in range) come from read_scene_from_arrays.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "voronoi/ply_writer.h"
#include "voronoi/read_scene.h"
#include "voronoi/scene.h"
#include "voronoi/status.h"

namespace vorotet_python {

namespace py = pybind11;

/// A library error on its way to Python: raised as vorotet.Error (a ValueError) with
/// error.describe() as its message and status, file, line, element as attributes.
struct LibraryError {
  voronoi::Error error;
};

/// Throws LibraryError when `error` is not ok.
void check(const voronoi::Error& error);
/// Throws LibraryError(kInvalidArgument) naming the argument `what`.
[[noreturn]] void bad_argument(const std::string& what, const std::string& message);

/// A progress callback for the library's long calls (run with the GIL released): false, which
/// cancels the call, once a signal handler raised (Ctrl-C: KeyboardInterrupt). Signals are seen
/// when the callback runs on the calling thread.
std::function<bool(double)> interruptible();
/// After a call given interruptible(): rethrows the handler's exception if it cancelled the call.
void rethrow_interrupt(const voronoi::Error& error);

/// The scene of one (V, F) pair: V an (n, 3) array of numbers, F an (m, 3) array of integers,
/// both anything numpy.asarray takes. The object is named `name`.
voronoi::ReadResult scene_of(py::handle V, py::handle F, const std::string& name = "mesh");
/// The scene of a list of (V, F) or (V, F, name) tuples, one object each ("mesh 0", ... when
/// unnamed). vorotet.load's objects are such tuples.
voronoi::ReadResult scene_of(py::handle objects);

/// (k, 3) array of finite numbers as points; `what` names the argument in messages.
std::vector<voronoi::Vec3> points_of(py::handle points, const std::string& what);

/// Copies of library arrays as numpy arrays.
py::array_t<double> points_array(std::span<const voronoi::Vec3> points);
py::array_t<std::int64_t> triangles_array(std::span<const voronoi::Tri> triangles);

/// A labeled PLY soup (what the CLI writes as PLY) as a dict: "vertices" (n, 3) float64,
/// "faces" (m, 3) int64 when every face is a triangle, else a list of int64 arrays, "edges"
/// (e, 2) int64, and "vertex", "face", "edge": dicts of the named properties' arrays (dtypes as
/// in the PLY: int32, uint32, float32, float64). Elements the soup lacks are left out.
py::dict soup_dict(const voronoi::PlySoup& soup);

/// Registers a function over meshes twice, as fn(V, F, rest...) and as fn(objects, rest...)
/// (a list of (V, F) or (V, F, name) tuples): `job` gets the scene read from either. `extra`
/// are the py::arg of `rest` (after py::kw_only() for the options).
template <typename... Rest, typename... Extra>
void def_over_meshes(py::module_& m, const char* name,
                     py::object (*job)(voronoi::ReadResult, Rest...), const char* doc,
                     const Extra&... extra) {
  m.def(
      name,
      [job](py::object V, py::object F, Rest... rest) { return job(scene_of(V, F), rest...); },
      py::arg("V"), py::arg("F"), extra..., doc);
  m.def(
      name, [job](py::object objects, Rest... rest) { return job(scene_of(objects), rest...); },
      py::arg("objects"), extra...,
      "The same over several objects: a list of (V, F) or (V, F, name) tuples.");
}

}  // namespace vorotet_python
