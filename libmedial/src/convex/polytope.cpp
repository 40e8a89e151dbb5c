// The convex polytope: validation, exact facet merging, exact convexity test.
#include "convex/polytope.h"

#include <algorithm>
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "voronoi/detail/union_find.h"

namespace medial::convex {

using voronoi::Error;
using voronoi::Scene;
using voronoi::Status;
using voronoi::UnionFind;
using voronoi::Vec3;

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Epick::Point_3;

std::uint64_t edge_key(std::uint32_t u, std::uint32_t v) {
  return (static_cast<std::uint64_t>(u) << 32) | v;
}

}  // namespace

std::string scene_files(const Scene& scene) {
  std::string out;
  for (const std::string& f : scene.files) out += (out.empty() ? "" : ", ") + f;
  return out;
}

Error scene_error(const Scene& scene, Status status, std::string message) {
  return voronoi::make_error(status, scene_files(scene), 0, std::move(message));
}

Error triangle_error(const Scene& scene, Status status, std::uint32_t t, std::string message) {
  Error e = scene_error(scene, status, std::move(message));
  if (t < scene.triangle_source.size()) {
    const voronoi::TriangleSource& src = scene.triangle_source[t];
    if (src.file < scene.files.size()) e.file = scene.files[src.file];
    e.line = src.line;
    e.element = src.face;
    e.element_kind = "face";
  } else {
    e.element = t;
    e.element_kind = "triangle";
  }
  return e;
}

Error build_polytope(const Scene& scene, Polytope& poly) {
  const std::size_t nt = scene.triangles.size();
  const std::size_t nv = scene.vertices.size();
  if (nt == 0) return scene_error(scene, Status::kNoTriangles, "the input has no triangles");
  if (nt >= kNone / 4 || nv >= kNone) {
    return scene_error(scene, Status::kInvalidArgument, "too many triangles");
  }
  std::vector<Point3> pts(nv);
  std::vector<char> used(nv, 0);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const voronoi::Tri& tri = scene.triangles[t];
    for (std::uint32_t v : tri) {
      if (v >= nv) {
        return triangle_error(
            scene, Status::kBadIndex, t,
            "vertex index " + std::to_string(v) + " out of range [0, " + std::to_string(nv) + ")");
      }
      used[v] = 1;
    }
  }
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (!scene.vertices[v].allFinite()) {
      Error e = scene_error(scene, Status::kNonFiniteCoordinate, "non-finite coordinate");
      e.element = v;
      e.element_kind = "vertex";
      return e;
    }
    pts[v] = Point3(scene.vertices[v].x(), scene.vertices[v].y(), scene.vertices[v].z());
  }
  for (std::uint32_t t = 0; t < nt; ++t) {
    const voronoi::Tri& tri = scene.triangles[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] ||
        CGAL::collinear(pts[tri[0]], pts[tri[1]], pts[tri[2]])) {
      return triangle_error(scene, Status::kNotConvex, t,
                            "degenerate triangle (zero area): not the boundary of a convex "
                            "polytope");
    }
  }

  // Closed, consistently oriented, edge-manifold: every directed edge once, its reverse once.
  std::unordered_map<std::uint64_t, std::uint32_t> directed;
  directed.reserve(3 * nt);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const voronoi::Tri& tri = scene.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = tri[k], v = tri[(k + 1) % 3];
      auto [it, inserted] = directed.emplace(edge_key(u, v), t);
      if (!inserted) {
        return triangle_error(scene, Status::kNotConvex, t,
                              "edge (" + std::to_string(u) + ", " + std::to_string(v) +
                                  ") is used twice in the same direction (also by " +
                                  scene.describe_triangle(it->second) +
                                  "): the surface is non-manifold or inconsistently oriented");
      }
    }
  }
  std::vector<std::array<std::uint32_t, 3>> neighbor(nt);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const voronoi::Tri& tri = scene.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = tri[k], v = tri[(k + 1) % 3];
      auto it = directed.find(edge_key(v, u));
      if (it == directed.end()) {
        return triangle_error(scene, Status::kNotConvex, t,
                              "edge (" + std::to_string(u) + ", " + std::to_string(v) +
                                  ") has no opposite triangle: the surface is not closed (or not "
                                  "consistently oriented)");
      }
      neighbor[t][k] = it->second;
    }
  }

  // One component.
  {
    std::vector<char> seen(nt, 0);
    std::vector<std::uint32_t> stack{0};
    seen[0] = 1;
    std::size_t reached = 1;
    while (!stack.empty()) {
      const std::uint32_t t = stack.back();
      stack.pop_back();
      for (std::uint32_t n : neighbor[t]) {
        if (!seen[n]) {
          seen[n] = 1;
          ++reached;
          stack.push_back(n);
        }
      }
    }
    if (reached != nt) {
      for (std::uint32_t t = 0; t < nt; ++t) {
        if (!seen[t]) {
          return triangle_error(scene, Status::kNotConvex, t,
                                "the surface has more than one edge-connected component (this "
                                "face is not connected to the first one)");
        }
      }
    }
  }

  // Exact facet merging: edge-adjacent, exactly coplanar, not folded onto each other.
  UnionFind uf(nt);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const voronoi::Tri& tri = scene.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t n = neighbor[t][k];
      if (n <= t) continue;
      const voronoi::Tri& ntri = scene.triangles[n];
      std::uint32_t d = ntri[0];
      for (std::uint32_t w : ntri) {
        if (w != tri[k] && w != tri[(k + 1) % 3]) d = w;
      }
      const Point3& a = pts[tri[k]];
      const Point3& b = pts[tri[(k + 1) % 3]];
      const Point3& c = pts[tri[(k + 2) % 3]];
      if (CGAL::orientation(a, b, c, pts[d]) != CGAL::COPLANAR) continue;
      if (CGAL::coplanar_orientation(a, b, c, pts[d]) != CGAL::NEGATIVE) {
        return triangle_error(scene, Status::kNotConvex, t,
                              "this face and " + scene.describe_triangle(n) +
                                  " are coplanar and folded onto each other");
      }
      uf.unite(t, n);
    }
  }
  poly.triangle_facet.assign(nt, kNone);
  poly.facet_triangle.clear();
  std::vector<std::uint32_t> root_facet(nt, kNone);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const std::uint32_t r = uf.find(t);
    if (root_facet[r] == kNone) {
      root_facet[r] = static_cast<std::uint32_t>(poly.facet_triangle.size());
      poly.facet_triangle.push_back(t);
    }
    poly.triangle_facet[t] = root_facet[r];
  }

  // Convexity, exactly: every vertex on or below every facet plane (one representative triangle
  // per facet: the facet's triangles are exactly coplanar and equally oriented).
  std::vector<std::uint32_t> used_vertices;
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (used[v]) used_vertices.push_back(v);
  }
  for (std::uint32_t f = 0; f < poly.facet_triangle.size(); ++f) {
    const std::uint32_t t = poly.facet_triangle[f];
    const voronoi::Tri& tri = scene.triangles[t];
    const Point3& a = pts[tri[0]];
    const Point3& b = pts[tri[1]];
    const Point3& c = pts[tri[2]];
    for (std::uint32_t v : used_vertices) {
      const CGAL::Orientation o = CGAL::orientation(a, b, c, pts[v]);
      if (o == CGAL::POSITIVE) {
        return triangle_error(scene, Status::kNotConvex, t,
                              "vertex " + std::to_string(v) +
                                  " lies above the plane of this face: the surface is not convex "
                                  "(or its faces are oriented inwards)");
      }
      if (f == 0 && o == CGAL::NEGATIVE && poly.inside_vertex == kNone) poly.inside_vertex = v;
    }
  }
  if (poly.inside_vertex == kNone) {
    return scene_error(scene, Status::kNotConvex,
                       "all vertices lie in one plane: the surface bounds no volume");
  }

  // Wrapping number around an interior point (sum of solid angles / 4 pi). Every triangle faces
  // the point, so each solid angle is in [0, 2 pi] and the sum is 4 pi times the number of times
  // the surface wraps the polytope; closed, manifold and locally supporting surfaces that wrap
  // twice (a branched double cover) exist and must be refused.
  {
    const voronoi::Tri& tri = scene.triangles[poly.facet_triangle[0]];
    const Vec3 x0 = 0.25 * scene.vertices[tri[0]] + 0.25 * scene.vertices[tri[1]] +
                    0.25 * scene.vertices[tri[2]] + 0.25 * scene.vertices[poly.inside_vertex];
    double total = 0.0;
    for (const voronoi::Tri& t : scene.triangles) {
      // Van Oosterom and Strackee on unit vectors (the solid angle is scale-free; dividing by
      // the largest component first avoids under- and overflow in the norm).
      auto unit = [&](const Vec3& p) {
        const Vec3 d = p - x0;
        return (d / d.cwiseAbs().maxCoeff()).normalized();
      };
      const Vec3 a = unit(scene.vertices[t[0]]);
      const Vec3 b = unit(scene.vertices[t[1]]);
      const Vec3 c = unit(scene.vertices[t[2]]);
      const double num = a.dot(b.cross(c));
      const double den = 1.0 + a.dot(b) + a.dot(c) + b.dot(c);
      total += 2.0 * std::atan2(num, den);
    }
    const double wraps = total / (4.0 * std::numbers::pi);
    if (!(std::abs(wraps - 1.0) < 0.25)) {
      return scene_error(scene, Status::kNotConvex,
                         "the surface wraps around its interior " + std::to_string(wraps) +
                             " times instead of once: not the boundary of a convex polytope");
    }
  }
  return Error{};
}

}  // namespace medial::convex
