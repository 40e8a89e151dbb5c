// Small convex polytopes cut by halfspaces (internal to libvoronoi's diagram/): what the in-cell
// model (diagram/cell_model.h) clips a tetrahedron with. A polytope is the list of its faces,
// each a convex polygon of points; clipping keeps the faces' parts on the kept side and closes
// the cut with a cap face. Sizes are a few dozen points, so nothing is shared or indexed; a
// polytope is three flat arrays, and clips work in per-thread scratch space.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "voronoi/geometry.h"

namespace voronoi::diagram {

/// The halfspace n.x + c >= 0 (n need not be unit; tolerances are in units of n.x + c).
struct Halfspace {
  Vec3 n = Vec3::Zero();
  double c = 0.0;
  double at(const Vec3& x) const { return n.dot(x) + c; }
};

/// A convex polygon in 3D (points in order around it).
using Polygon3 = std::vector<Vec3>;

/// Clips a convex polygon to h.at(x) >= -eps; appends the points where its boundary crosses
/// h.at = 0 to `crossings` when given.
Polygon3 clip_polygon(const Polygon3& poly, const Halfspace& h, double eps,
                      std::vector<Vec3>* crossings = nullptr);

class ConvexPolytope {
 public:
  ConvexPolytope() = default;
  /// The tetrahedron with these corners.
  static ConvexPolytope tetrahedron(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

  bool empty() const { return ends_.empty(); }
  std::size_t num_faces() const { return ends_.size(); }
  /// Face f's points, in order around it.
  std::span<const Vec3> face(std::size_t f) const {
    const std::uint32_t begin = f == 0 ? 0 : ends_[f - 1];
    return {points_.data() + begin, points_.data() + ends_[f]};
  }
  /// The vertices, each once (within the clips' eps).
  const std::vector<Vec3>& vertices() const { return vertices_; }

  /// Keeps the part with h.at(x) >= -eps. A polytope with every point within eps of the plane
  /// on the cut side becomes empty.
  void clip(const Halfspace& h, double eps);

  /// Smallest and largest h.at over the polytope's vertices.
  void range(const Halfspace& h, double& lo, double& hi) const;

  /// The polygon where the plane h.at = 0 cuts the polytope (empty when it misses).
  Polygon3 section(const Halfspace& h, double eps) const;

 private:
  // The faces' points, face after face (flat: a clip allocates nothing once warm).
  std::vector<Vec3> points_;
  std::vector<std::uint32_t> ends_;  // per face, the end of its points
  std::vector<Vec3> vertices_;
};

/// An orthonormal basis (u, v) of the plane with normal n, u x v along n: u is n crossed with
/// the axis of n's smallest component.
void plane_basis(const Vec3& n, Vec3& u, Vec3& v);

}  // namespace voronoi::diagram
