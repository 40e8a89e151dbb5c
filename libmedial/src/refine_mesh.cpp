// Refining a triangle mesh to a largest edge length (medial/refine.h).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

#include "medial/refine.h"

namespace medial {

namespace {

double angle_at(const TriMesh::Point& p, const TriMesh::Point& q, const TriMesh::Point& r) {
  const TriMesh::Point u = q - p, v = r - p;
  return std::atan2(OpenMesh::cross(u, v).norm(), OpenMesh::dot(u, v));
}

/// Distance from x to the plane of (a, b, c); infinite for a degenerate triangle.
double height(const TriMesh::Point& a, const TriMesh::Point& b, const TriMesh::Point& c,
              const TriMesh::Point& x) {
  const TriMesh::Point n = OpenMesh::cross(b - a, c - a);
  const double len = n.norm();
  return len > 0.0 ? std::abs(OpenMesh::dot(n, x - a)) / len
                   : std::numeric_limits<double>::infinity();
}

/// Delaunay flips of coplanar diamonds, in passes; returns the flips.
std::uint64_t flip_coplanar(TriMesh& mesh) {
  std::uint64_t flips = 0;
  for (int pass = 0; pass < 16; ++pass) {
    std::uint64_t now = 0;
    for (auto e : mesh.edges()) {
      if (mesh.is_boundary(e) || !mesh.is_flip_ok(e)) continue;
      const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
      const auto& a = mesh.point(mesh.to_vertex_handle(h0));
      const auto& b = mesh.point(mesh.to_vertex_handle(h1));
      const auto& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h0)));
      const auto& d = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h1)));
      if (angle_at(c, a, b) + angle_at(d, a, b) <= std::numbers::pi + 1e-12) continue;
      const double len = (a - b).norm();
      if (height(a, b, c, d) > 1e-9 * len || height(a, b, d, c) > 1e-9 * len) continue;
      // The new triangles keep the old orientation and have area. The old ones are (b, a, c)
      // (h0 runs b -> a) and (a, b, d).
      const TriMesh::Point n_old = OpenMesh::cross(a - b, c - b) + OpenMesh::cross(b - a, d - a);
      const TriMesh::Point n1 = OpenMesh::cross(d - c, a - c), n2 = OpenMesh::cross(c - d, b - d);
      if (OpenMesh::dot(n1, n_old) <= 0.0 || OpenMesh::dot(n2, n_old) <= 0.0) continue;
      mesh.flip(e);
      ++now;
    }
    flips += now;
    if (now == 0) break;
  }
  return flips;
}

}  // namespace

RefineStats refine_edges(TriMesh& mesh, double max_edge, const PlaceVertex& place) {
  RefineStats stats;
  if (!(max_edge > 0.0)) return stats;
  mesh.request_edge_status();
  mesh.request_face_status();
  mesh.request_vertex_status();
  const bool has_exact = [&] {
    OpenMesh::VPropHandleT<int> h;
    return mesh.get_property_handle(h, "exact");
  }();
  OpenMesh::VPropHandleT<int> exact_prop;
  if (has_exact) mesh.get_property_handle(exact_prop, "exact");
  for (int pass = 0; pass < 64; ++pass) {
    // This pass's long edges, longest first (ties by index: the same order on every run).
    std::vector<std::pair<double, int>> longs;
    for (auto e : mesh.edges()) {
      const double l = mesh.calc_edge_length(e);
      if (l > max_edge) longs.emplace_back(-l, e.idx());
    }
    if (longs.empty()) break;
    std::sort(longs.begin(), longs.end());
    for (const auto& [neg, idx] : longs) {
      const auto e = mesh.edge_handle(idx);
      if (mesh.calc_edge_length(e) <= max_edge) continue;
      const auto h = mesh.halfedge_handle(e, 0);
      const auto& p = mesh.point(mesh.from_vertex_handle(h));
      const auto& q = mesh.point(mesh.to_vertex_handle(h));
      const voronoi::Vec3 m(0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2]));
      bool exact = true;
      const voronoi::Vec3 x = place(m, exact);
      const auto v = mesh.add_vertex(TriMesh::Point(x.x(), x.y(), x.z()));
      if (has_exact) mesh.property(exact_prop, v) = exact ? 1 : 0;
      mesh.split(e, v);
      ++stats.splits;
      stats.inexact += !exact;
    }
  }
  stats.flips = flip_coplanar(mesh);
  return stats;
}

}  // namespace medial
