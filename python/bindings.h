// The binding files of the Python module, one registration function each.
#pragma once

#include <pybind11/pybind11.h>

namespace vorotet_python {

/// load, info, nearest, distance_field (python/bind_queries.cpp).
void bind_queries(pybind11::module_& m);
/// offset, shell, voronoi, equidistant, convex_medial_axis (python/bind_jobs.cpp).
void bind_jobs(pybind11::module_& m);

}  // namespace vorotet_python
