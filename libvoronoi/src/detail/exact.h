// Exact geometric predicates (CGAL's filtered exact predicates behind a small header, so that
// only exact.cpp pays for CGAL's compile time).
#pragma once

#include "voronoi/scene.h"

namespace voronoi::detail {

/// True when a, b, c are collinear (exactly, on the double inputs).
bool collinear(const Vec3& a, const Vec3& b, const Vec3& c);

/// Sign of the orientation determinant of (a, b, c, d): +1, 0, -1 (CGAL::orientation).
int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace voronoi::detail
