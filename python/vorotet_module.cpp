// The Python module `vorotet` (docs/python.md): numpy arrays in, the library's jobs, numpy arrays
// and dicts out; library errors raised as vorotet.Error, a ValueError.
#include <string>

#include "bindings.h"
#include "convert.h"
#include "medial/version.h"

namespace {

namespace py = pybind11;

// vorotet.Error, created once at import and never freed (its module lives until exit).
PyObject* error_type = nullptr;

void register_error(py::module_& m) {
  error_type = PyErr_NewExceptionWithDoc(
      "vorotet.Error",
      "A bad input or option (or an internal failure): the library's message, naming the "
      "file or array and the line, vertex or triangle. Attributes: status (e.g. 'bad-index'), "
      "file, line (0 when none), element (-1 when none), element_kind.",
      PyExc_ValueError, nullptr);
  if (error_type == nullptr) throw py::error_already_set();
  m.attr("Error") = py::handle(error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const vorotet_python::LibraryError& e) {
      const voronoi::Error& err = e.error;
      // An error of the options names no input: no "<input>: " before the sentence.
      std::string text = err.describe();
      const std::string unnamed = "<input>: ";
      if (err.file.empty() && text.starts_with(unnamed)) text.erase(0, unnamed.size());
      py::object instance = py::handle(error_type)(text);
      instance.attr("status") = std::string(voronoi::to_string(err.status));
      instance.attr("file") = err.file;
      instance.attr("line") = err.line;
      instance.attr("element") = err.element;
      instance.attr("element_kind") = err.element_kind;
      PyErr_SetObject(error_type, instance.ptr());
    }
  });
}

}  // namespace

PYBIND11_MODULE(vorotet, m) {
  m.doc() =
      "Vorotet: the Voronoi diagram of triangles in 3D, exact distance fields and nearest "
      "features, offsets, medial axes. Meshes are V, an (n, 3) float64 array, and F, an (m, 3) "
      "integer array (or a list of (V, F) tuples for several objects). docs/python.md.";
  m.attr("__version__") = std::string(medial::version());
  register_error(m);
  vorotet_python::bind_queries(m);
  vorotet_python::bind_jobs(m);
}
