// Sliver flips on the offset mesh (docs/offset.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include "offset/mesh_stages.h"

namespace medial::detail {

/// Delaunay flips on nearly flat diamonds: an interior edge (a, b) with far corners c, d is
/// flipped to (c, d) when the two triangles' opposite angles sum to more than pi (the flip raises
/// the smallest angle) and the diamond is nearly planar (each far corner within 1/10 of the
/// edge's length of the other triangle's plane), so true creases (planar pieces at an angle)
/// are never flipped. Vertices do not move. Marching tetrahedra leaves slivers whose normals
/// are arbitrary; this gives them back the surface's.
void flip_slivers(TriMesh& mesh) {
  mesh.request_edge_status();
  auto angle = [](const OpenMesh::Vec3d& p, const OpenMesh::Vec3d& q, const OpenMesh::Vec3d& r) {
    const OpenMesh::Vec3d u = q - p, v = r - p;
    return std::atan2(OpenMesh::cross(u, v).norm(), OpenMesh::dot(u, v));
  };
  auto height = [](const OpenMesh::Vec3d& a, const OpenMesh::Vec3d& b, const OpenMesh::Vec3d& c,
                   const OpenMesh::Vec3d& x) {
    const OpenMesh::Vec3d n = OpenMesh::cross(b - a, c - a);
    const double len = n.norm();
    return len > 0.0 ? std::abs(OpenMesh::dot(n, x - a)) / len
                     : std::numeric_limits<double>::infinity();
  };
  for (int pass = 0; pass < 8; ++pass) {
    std::size_t flips = 0;
    for (auto e : mesh.edges()) {
      if (mesh.is_boundary(e) || !mesh.is_flip_ok(e)) continue;
      const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
      const auto& a = mesh.point(mesh.to_vertex_handle(h0));
      const auto& b = mesh.point(mesh.to_vertex_handle(h1));
      const auto& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h0)));
      const auto& d = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h1)));
      const double pi = std::acos(-1.0);
      if (angle(c, a, b) + angle(d, a, b) <= pi + 1e-9) continue;  // already Delaunay
      const double len = (a - b).norm();
      if (height(a, b, c, d) > 0.1 * len || height(a, b, d, c) > 0.1 * len) continue;
      // The new triangles keep the old orientation and are not degenerate.
      const OpenMesh::Vec3d n_old = OpenMesh::cross(b - a, c - a) + OpenMesh::cross(a - b, d - b);
      const OpenMesh::Vec3d n1 = OpenMesh::cross(d - c, a - c), n2 = OpenMesh::cross(c - d, b - d);
      if (OpenMesh::dot(n1, n_old) <= 0.0 || OpenMesh::dot(n2, n_old) <= 0.0) continue;
      mesh.flip(e);
      ++flips;
    }
    if (flips == 0) break;
  }
  mesh.release_edge_status();
}

}  // namespace medial::detail
