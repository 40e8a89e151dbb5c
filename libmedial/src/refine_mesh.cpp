// Refining a triangle mesh to a largest edge length (medial/refine.h).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

#include "medial/refine.h"
#include "mesh_flips.h"

namespace medial {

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
  // Coplanar diamonds only: their flips move nothing.
  stats.flips = detail::delaunay_flips(
      mesh, [](const detail::Diamond& d) { return detail::nearly_flat(d, 1e-9); });
  return stats;
}

}  // namespace medial
