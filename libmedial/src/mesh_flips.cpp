// Delaunay edge flips allowed by the caller (mesh_flips.h).
#include "mesh_flips.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace medial::detail {

namespace {

using P = TriMesh::Point;

double angle_at(const P& p, const P& q, const P& r) {
  const P u = q - p, v = r - p;
  return std::atan2(OpenMesh::cross(u, v).norm(), OpenMesh::dot(u, v));
}

/// Distance from x to the plane of (a, b, c); infinite for a degenerate triangle.
double height(const P& a, const P& b, const P& c, const P& x) {
  const P n = OpenMesh::cross(b - a, c - a);
  const double len = n.norm();
  return len > 0.0 ? std::abs(OpenMesh::dot(n, x - a)) / len
                   : std::numeric_limits<double>::infinity();
}

}  // namespace

double smallest_angle(const P& p, const P& q, const P& r) {
  return std::min({angle_at(p, q, r), angle_at(q, r, p), angle_at(r, p, q)});
}

bool nearly_flat(const Diamond& d, double share) {
  const double len = (d.a - d.b).norm();
  return height(d.a, d.b, d.c, d.d) <= share * len && height(d.a, d.b, d.d, d.c) <= share * len;
}

std::uint64_t delaunay_flips(TriMesh& mesh, const std::function<bool(const Diamond&)>& accept,
                             int passes) {
  const bool had_status = mesh.has_edge_status();
  if (!had_status) mesh.request_edge_status();
  std::uint64_t flips = 0;
  for (int pass = 0; pass < passes; ++pass) {
    std::uint64_t now = 0;
    for (auto e : mesh.edges()) {
      if (mesh.is_boundary(e) || !mesh.is_flip_ok(e)) continue;
      const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
      Diamond d;
      d.va = mesh.to_vertex_handle(h0);
      d.vb = mesh.to_vertex_handle(h1);
      d.vc = mesh.to_vertex_handle(mesh.next_halfedge_handle(h0));
      d.vd = mesh.to_vertex_handle(mesh.next_halfedge_handle(h1));
      d.a = mesh.point(d.va);
      d.b = mesh.point(d.vb);
      d.c = mesh.point(d.vc);
      d.d = mesh.point(d.vd);
      if (angle_at(d.c, d.a, d.b) + angle_at(d.d, d.a, d.b) <= std::numbers::pi + 1e-12) continue;
      // The old triangles (b, a, c) and (a, b, d); the new ones keep their orientation.
      const P n_old = OpenMesh::cross(d.a - d.b, d.c - d.b) + OpenMesh::cross(d.b - d.a, d.d - d.a);
      const P n1 = OpenMesh::cross(d.d - d.c, d.a - d.c),
              n2 = OpenMesh::cross(d.c - d.d, d.b - d.d);
      if (OpenMesh::dot(n1, n_old) <= 0.0 || OpenMesh::dot(n2, n_old) <= 0.0) continue;
      const double before = std::min(smallest_angle(d.b, d.a, d.c), smallest_angle(d.a, d.b, d.d));
      const double after = std::min(smallest_angle(d.c, d.d, d.a), smallest_angle(d.d, d.c, d.b));
      if (!(after > before) || !accept(d)) continue;
      mesh.flip(e);
      ++now;
    }
    flips += now;
    if (now == 0) break;
  }
  if (!had_status) mesh.release_edge_status();
  return flips;
}

}  // namespace medial::detail
