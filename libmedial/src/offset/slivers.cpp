// Local changes of the offset mesh that move no vertex: flips for shape and fold repairs
// (docs/offset.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mesh_flips.h"
#include "offset/mesh_stages.h"
#include "voronoi/geometry.h"

namespace medial::detail {

namespace {

/// The cosine between the normal of the triangle a, b, c and the exact normal at its centroid;
/// -infinity when the triangle has no area or `exact` cannot tell.
double facing(const OpenMesh::Vec3d& a, const OpenMesh::Vec3d& b, const OpenMesh::Vec3d& c,
              const ExactNormal& exact) {
  const OpenMesh::Vec3d n = OpenMesh::cross(b - a, c - a);
  const double len = n.norm();
  const OpenMesh::Vec3d g = (a + b + c) / 3.0;
  voronoi::Vec3 e;
  if (!(len > 0.0) || !exact(voronoi::Vec3(g[0], g[1], g[2]), e)) {
    return -std::numeric_limits<double>::infinity();
  }
  return (n[0] * e.x() + n[1] * e.y() + n[2] * e.z()) / len;
}

}  // namespace

std::uint64_t flip_for_shape(TriMesh& mesh, OpenMesh::VPropHandleT<std::uint64_t> feature,
                             const ExactNormal& exact,
                             const std::function<double(const voronoi::Vec3&)>& error,
                             double deviation, double min_cos) {
  auto vec = [](const TriMesh::Point& p) { return voronoi::Vec3(p[0], p[1], p[2]); };
  // The new triangle p q r faces within acos(min_cos) of the exact normal at its centroid.
  auto faces_well = [&](const TriMesh::Point& p, const TriMesh::Point& q, const TriMesh::Point& r) {
    return facing(p, q, r, exact) >= min_cos;
  };
  return delaunay_flips(mesh, [&](const Diamond& d) {
    // Never across a sharp crease: its edges join two of its points.
    const std::uint64_t fa = mesh.property(feature, d.va), fb = mesh.property(feature, d.vb);
    if (fa != 0 && fb != 0 && (fa == fb || fa == kLocked || fb == kLocked)) return false;
    if (!faces_well(d.c, d.d, d.a) || !faces_well(d.d, d.c, d.b)) return false;
    for (const TriMesh::Point& x :
         {(d.c + d.d) / 2.0, (d.c + d.d + d.a) / 3.0, (d.d + d.c + d.b) / 3.0}) {
      if (error(vec(x)) > deviation) return false;
    }
    // The old edge's midpoint (on the surface as far as the old faces are) stays near the new
    // faces.
    const voronoi::Vec3 m = vec((d.a + d.b) / 2.0);
    const double near =
        std::min((m - voronoi::closest_on_triangle(m, vec(d.c), vec(d.d), vec(d.a)).point).norm(),
                 (m - voronoi::closest_on_triangle(m, vec(d.d), vec(d.c), vec(d.b)).point).norm());
    return near <= deviation;
  });
}

namespace {

/// The triangle a, b, c faces the surface's way: not degenerate, and within 90 deg of the exact
/// normal at its centroid, with its edges at most `max_edge` long.
bool faces_right(const OpenMesh::Vec3d& a, const OpenMesh::Vec3d& b, const OpenMesh::Vec3d& c,
                 const ExactNormal& exact, double max_edge) {
  if ((b - a).norm() > max_edge || (c - b).norm() > max_edge || (a - c).norm() > max_edge) {
    return false;
  }
  return facing(a, b, c, exact) > 0.0;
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

using Corners = std::array<OpenMesh::Vec3d, 3>;

/// Whether `ok` holds for every triangle collapsing h (its from-vertex onto its to-vertex)
/// would leave around the to-vertex (the from-vertex's faces but the two on h, moved).
bool all_left(const TriMesh& mesh, TriMesh::HalfedgeHandle h,
              const std::function<bool(const Corners&)>& ok) {
  const auto from = mesh.from_vertex_handle(h), to = mesh.to_vertex_handle(h);
  const auto f0 = mesh.face_handle(h), f1 = mesh.face_handle(mesh.opposite_halfedge_handle(h));
  for (auto f : mesh.vf_range(from)) {
    if (f == f0 || f == f1) continue;
    Corners p;
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = mesh.point(v == from ? to : v);
    if (!ok(p)) return false;
  }
  return true;
}

/// Collapses h (its from-vertex, not on a boundary, onto its to-vertex) when the from-vertex's
/// edges are at most `max_edge` long and every triangle the collapse leaves around the
/// to-vertex faces right; true when it did.
bool collapse_unfolds(TriMesh& mesh, TriMesh::HalfedgeHandle h, const ExactNormal& exact,
                      double max_edge) {
  const auto from = mesh.from_vertex_handle(h);
  if (mesh.is_boundary(from) || !mesh.is_collapse_ok(h)) return false;
  for (auto out : mesh.voh_range(from)) {
    if (mesh.calc_edge_length(out) > max_edge) return false;
  }
  if (!all_left(mesh, h,
                [&](const Corners& p) { return faces_right(p[0], p[1], p[2], exact, max_edge); })) {
    return false;
  }
  mesh.collapse(h);
  return true;
}

}  // namespace

std::uint64_t collapse_needles(TriMesh& mesh, OpenMesh::VPropHandleT<std::uint64_t> feature,
                               const ExactNormal& exact, double max_move, double min_angle) {
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_halfedge_status();
  mesh.request_face_status();
  const double inf = std::numeric_limits<double>::infinity();
  auto corners = [&](TriMesh::FaceHandle f) {
    std::array<OpenMesh::Vec3d, 3> p;
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = mesh.point(v);
    return p;
  };
  // Collapses h when its from-vertex may go (smooth, or on the to-vertex's own crease) and
  // every triangle left around the to-vertex faces right with no angle under `floor`.
  auto try_collapse = [&](TriMesh::HalfedgeHandle h, double floor) {
    const auto from = mesh.from_vertex_handle(h), to = mesh.to_vertex_handle(h);
    const std::uint64_t ff = mesh.property(feature, from), ft = mesh.property(feature, to);
    if (ff != 0 && (ff != ft || ff == kLocked)) return false;
    if (mesh.is_boundary(from) || !mesh.is_collapse_ok(h)) return false;
    if (!all_left(mesh, h, [&](const Corners& p) {
          return faces_right(p[0], p[1], p[2], exact, inf) &&
                 smallest_angle(p[0], p[1], p[2]) >= floor;
        })) {
      return false;
    }
    mesh.collapse(h);
    return true;
  };
  std::uint64_t collapses = 0;
  for (int pass = 0; pass < 4; ++pass) {
    std::uint64_t now = 0;
    for (auto f : mesh.faces()) {
      if (mesh.status(f).deleted()) continue;
      const auto p = corners(f);
      const double angle = smallest_angle(p[0], p[1], p[2]);
      if (!(angle < min_angle)) continue;
      TriMesh::HalfedgeHandle shortest;
      double len = inf;
      for (auto h : mesh.fh_range(f)) {
        const double l = mesh.calc_edge_length(h);
        if (l < len) {
          len = l;
          shortest = h;
        }
      }
      if (!(len <= max_move)) continue;
      if (try_collapse(shortest, angle) ||
          try_collapse(mesh.opposite_halfedge_handle(shortest), angle)) {
        ++now;
      }
    }
    collapses += now;
    if (now == 0) break;
  }
  if (collapses > 0) mesh.garbage_collection();
  return collapses;
}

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
