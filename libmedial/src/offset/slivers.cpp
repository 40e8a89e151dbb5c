// Local repairs of the offset mesh that move no vertex: sliver flips and fold repairs
// (docs/offset.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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

namespace {

/// The triangle a, b, c faces the surface's way: not degenerate, and within 90 deg of the exact
/// normal at its centroid, with its edges at most `max_edge` long.
bool faces_right(const OpenMesh::Vec3d& a, const OpenMesh::Vec3d& b, const OpenMesh::Vec3d& c,
                 const ExactNormal& exact, double max_edge) {
  if ((b - a).norm() > max_edge || (c - b).norm() > max_edge || (a - c).norm() > max_edge) {
    return false;
  }
  const OpenMesh::Vec3d n = OpenMesh::cross(b - a, c - a);
  if (!(n.sqrnorm() > 0.0)) return false;
  const OpenMesh::Vec3d g = (a + b + c) / 3.0;
  voronoi::Vec3 e;
  if (!exact(voronoi::Vec3(g[0], g[1], g[2]), e)) return false;
  return n[0] * e.x() + n[1] * e.y() + n[2] * e.z() > 0.0;
}

/// Flips the edge of h when both new triangles face right (so the diamond's edges are at most
/// `max_edge` long); true when it did.
bool flip_unfolds(TriMesh& mesh, TriMesh::HalfedgeHandle h, const ExactNormal& exact,
                  double max_edge) {
  const auto e = mesh.edge_handle(h);
  if (mesh.is_boundary(e) || !mesh.is_flip_ok(e)) return false;
  const auto& a = mesh.point(mesh.from_vertex_handle(h));
  const auto& b = mesh.point(mesh.to_vertex_handle(h));
  const auto& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  const auto& d = mesh.point(
      mesh.to_vertex_handle(mesh.next_halfedge_handle(mesh.opposite_halfedge_handle(h))));
  // a -> b -> c and b -> a -> d become c -> a -> d and d -> b -> c.
  if (!faces_right(c, a, d, exact, max_edge) || !faces_right(d, b, c, exact, max_edge)) {
    return false;
  }
  mesh.flip(e);
  return true;
}

/// Collapses h (its from-vertex, not on a boundary, onto its to-vertex) when the from-vertex's
/// edges are at most `max_edge` long and every triangle the collapse leaves around the
/// to-vertex faces right; true when it did.
bool collapse_unfolds(TriMesh& mesh, TriMesh::HalfedgeHandle h, const ExactNormal& exact,
                      double max_edge) {
  const auto from = mesh.from_vertex_handle(h), to = mesh.to_vertex_handle(h);
  if (mesh.is_boundary(from) || !mesh.is_collapse_ok(h)) return false;
  for (auto out : mesh.voh_range(from)) {
    if (mesh.calc_edge_length(out) > max_edge) return false;
  }
  const auto f0 = mesh.face_handle(h), f1 = mesh.face_handle(mesh.opposite_halfedge_handle(h));
  for (auto f : mesh.vf_range(from)) {
    if (f == f0 || f == f1) continue;
    std::array<OpenMesh::Vec3d, 3> p;
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = mesh.point(v == from ? to : v);
    if (!faces_right(p[0], p[1], p[2], exact, max_edge)) return false;
  }
  mesh.collapse(h);
  return true;
}

}  // namespace

FoldRepairs unfold(TriMesh& mesh, std::span<const TriMesh::FaceHandle> suspects,
                   const ExactNormal& exact, double max_edge) {
  FoldRepairs out;
  if (suspects.empty()) return out;
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_halfedge_status();
  mesh.request_face_status();
  auto turned = [&](TriMesh::FaceHandle f) {
    if (mesh.status(f).deleted()) return false;
    std::array<OpenMesh::Vec3d, 3> p;
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = mesh.point(v);
    return !faces_right(p[0], p[1], p[2], exact, std::numeric_limits<double>::infinity());
  };
  std::vector<TriMesh::FaceHandle> left;
  for (auto f : suspects) {
    if (turned(f)) left.push_back(f);
  }
  out.found = left.size();
  bool collapsed = false;
  for (int pass = 0; pass < 3 && !left.empty(); ++pass) {
    std::vector<TriMesh::FaceHandle> still;
    for (auto f : left) {
      if (!turned(f)) continue;  // repaired with a neighbour
      std::array<TriMesh::HalfedgeHandle, 3> hs;
      int k = 0;
      for (auto h : mesh.fh_range(f)) hs[k++] = h;
      bool done = false;
      for (int i = 0; i < 3 && !done; ++i) done = flip_unfolds(mesh, hs[i], exact, max_edge);
      // Collapses, shortest edge first (each direction).
      std::sort(hs.begin(), hs.end(), [&](auto x, auto y) {
        const double lx = mesh.calc_edge_sqr_length(x), ly = mesh.calc_edge_sqr_length(y);
        return lx != ly ? lx < ly : x.idx() < y.idx();
      });
      for (int i = 0; i < 3 && !done; ++i) {
        done = collapse_unfolds(mesh, hs[i], exact, max_edge) ||
               collapse_unfolds(mesh, mesh.opposite_halfedge_handle(hs[i]), exact, max_edge);
        collapsed = collapsed || done;
      }
      if (!done) still.push_back(f);
    }
    left.swap(still);
  }
  out.left = left.size();
  if (collapsed) mesh.garbage_collection();
  return out;
}

}  // namespace medial::detail
