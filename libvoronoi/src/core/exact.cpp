#include "detail/exact.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace voronoi::detail {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_3 pt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  return CGAL::collinear(pt(a), pt(b), pt(c));
}

int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return static_cast<int>(CGAL::orientation(pt(a), pt(b), pt(c), pt(d)));
}

}  // namespace voronoi::detail
