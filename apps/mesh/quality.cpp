// Shape measures of tetrahedra (quality.h).
#include "quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace vorotet_mesh {

TetShape tet_shape(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TetShape s;
  const Vec3 u = b - a, v = c - a, w = d - a;
  s.volume = u.cross(v).dot(w) / 6.0;
  // Dihedral angle at edge (p, q) between the faces (p, q, r) and (p, q, o): the angle between
  // the components of r - p and o - p orthogonal to the edge.
  const std::array<Vec3, 4> x{a, b, c, d};
  const int edges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                           {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  s.min_dihedral = 180.0;
  s.max_dihedral = 0.0;
  double shortest = std::numeric_limits<double>::infinity();
  for (const auto& e : edges) {
    const Vec3 t = (x[e[1]] - x[e[0]]).normalized();
    Vec3 r = x[e[2]] - x[e[0]], o = x[e[3]] - x[e[0]];
    r -= r.dot(t) * t;
    o -= o.dot(t) * t;
    const double angle = std::atan2(r.cross(o).norm(), r.dot(o)) * 180.0 / std::numbers::pi;
    s.min_dihedral = std::min(s.min_dihedral, angle);
    s.max_dihedral = std::max(s.max_dihedral, angle);
    shortest = std::min(shortest, (x[e[1]] - x[e[0]]).norm());
  }
  // Circumcentre a + m: 2 m . u = |u|^2 (and for v, w), by Cramer's rule.
  const double det = 2.0 * u.cross(v).dot(w);
  const Vec3 m =
      (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v)) /
      det;
  s.radius_edge = det != 0.0 ? m.norm() / shortest : std::numeric_limits<double>::infinity();
  return s;
}

MeshQuality mesh_quality(const TetMesh& mesh) {
  MeshQuality q;
  q.tets = mesh.tets.size();
  if (q.tets == 0) return q;
  q.min_dihedral = 180.0;
  std::size_t small_angle = 0, long_ratio = 0;
  for (const auto& t : mesh.tets) {
    const TetShape s =
        tet_shape(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]);
    q.volume += s.volume;
    q.min_dihedral = std::min(q.min_dihedral, s.min_dihedral);
    q.max_dihedral = std::max(q.max_dihedral, s.max_dihedral);
    q.max_radius_edge = std::max(q.max_radius_edge, s.radius_edge);
    const auto bin =
        std::upper_bound(kRadiusEdgeBins.begin(), kRadiusEdgeBins.end(), s.radius_edge) -
        kRadiusEdgeBins.begin();
    ++q.radius_edge_histogram[bin];
    small_angle += s.min_dihedral < 10.0;
    long_ratio += s.radius_edge > 2.0;
  }
  q.share_dihedral_under_10 = static_cast<double>(small_angle) / q.tets;
  q.share_radius_edge_over_2 = static_cast<double>(long_ratio) / q.tets;
  return q;
}

}  // namespace vorotet_mesh
