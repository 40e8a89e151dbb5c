#include "voronoi/defects.h"

#include <algorithm>
#include <tuple>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include "detail/exact.h"
#include "voronoi/detail/union_find.h"

namespace voronoi {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = K::Point_3;

// Do two faces meet anywhere but in the features they share? Exact.
bool faces_intersect(const std::array<std::uint32_t, 3>& f, const std::array<std::uint32_t, 3>& g,
                     const std::vector<P3>& X) {
  int shared = 0;
  int fi[3], gi[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (f[i] == g[j]) {
        fi[shared] = i;
        gi[shared] = j;
        ++shared;
      }
    }
  }
  if (shared == 0) {
    return CGAL::do_intersect(K::Triangle_3(X[f[0]], X[f[1]], X[f[2]]),
                              K::Triangle_3(X[g[0]], X[g[1]], X[g[2]]));
  }
  if (shared == 1) {
    const P3& v = X[f[fi[0]]];
    const P3& a = X[f[(fi[0] + 1) % 3]];
    const P3& b = X[f[(fi[0] + 2) % 3]];
    const P3& c = X[g[(gi[0] + 1) % 3]];
    const P3& d = X[g[(gi[0] + 2) % 3]];
    // Beyond v, they meet only where one's opposite edge meets the other. The boxes of the
    // (double) coordinates are exact, so disjoint boxes rule a test out: around a vertex of n
    // triangles (a fan) every pair's triangle boxes overlap at v, which made this n^2 / 2
    // exact tests, but an opposite edge's box meets few of the other triangles' boxes.
    const CGAL::Bbox_3 ab = a.bbox() + b.bbox(), cd = c.bbox() + d.bbox();
    const CGAL::Bbox_3 vab = ab + v.bbox(), vcd = cd + v.bbox();
    return (CGAL::do_overlap(ab, vcd) &&
            CGAL::do_intersect(K::Segment_3(a, b), K::Triangle_3(v, c, d))) ||
           (CGAL::do_overlap(cd, vab) &&
            CGAL::do_intersect(K::Segment_3(c, d), K::Triangle_3(v, a, b)));
  }
  if (shared == 2) {
    const P3& p = X[f[fi[0]]];
    const P3& q = X[f[fi[1]]];
    const P3& r = X[f[3 - fi[0] - fi[1]]];
    const P3& s = X[g[3 - gi[0] - gi[1]]];
    return CGAL::coplanar(p, q, r, s) && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
  }
  return true;  // the same vertex set: distinct face sites never do; in a mesh, a duplicate
}

// Exactly intersecting pairs among `faces` (vertex triples into X; none repeats an index),
// as indices into `faces`, sorted.
std::vector<std::pair<std::uint32_t, std::uint32_t>> intersecting_pairs(std::span<const Tri> faces,
                                                                        const std::vector<P3>& X) {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;
  std::vector<Box> boxes;
  boxes.reserve(faces.size());
  for (std::uint32_t f = 0; f < faces.size(); ++f) {
    const Tri& v = faces[f];
    boxes.emplace_back(X[v[0]].bbox() + X[v[1]].bbox() + X[v[2]].bbox(), f);
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
    if (faces_intersect(faces[a.info()], faces[b.info()], X)) {
      pairs.push_back(std::minmax(a.info(), b.info()));
    }
  });
  std::sort(pairs.begin(), pairs.end());  // the box sweep's order is not ours to rely on
  return pairs;
}

std::vector<P3> points_of(std::span<const Vec3> vertices) {
  std::vector<P3> X;
  X.reserve(vertices.size());
  for (const Vec3& v : vertices) X.emplace_back(v.x(), v.y(), v.z());
  return X;
}

void add(Topology& into, const Topology& t) {
  into.boundary_edges += t.boundary_edges;
  into.non_manifold_edges += t.non_manifold_edges;
  into.non_manifold_vertices += t.non_manifold_vertices;
  into.inconsistent_edges += t.inconsistent_edges;
  into.components += t.components;
}

}  // namespace

std::string_view to_string(SignMethod m) {
  return m == SignMethod::kPseudonormal ? "pseudonormal" : "winding-number";
}

DefectReport analyze_defects(const Scene& scene, const SiteSet& sites,
                             const DefectOptions& options) {
  DefectReport r;
  const auto nt = static_cast<std::uint32_t>(scene.triangles.size());
  std::vector<char> seen_face(sites.num_faces(), 0);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const SiteId f = sites.triangle_sites(t)[6];
    if (f == kNoSite) {
      ++r.degenerate_faces;
      continue;
    }
    if (seen_face[f - sites.first_face()]) ++r.duplicate_faces;
    seen_face[f - sites.first_face()] = 1;
  }

  // Every vertex, edge and face has one owner object (the reader welds per object), so the
  // objects' counts add up to the scene's.
  std::vector<std::vector<Tri>> faces(scene.objects.size());
  for (SiteId f = sites.first_face(); f < sites.size(); ++f) {
    const SiteId o = sites.owner(f);
    if (o < faces.size()) faces[o].push_back(sites.site(f).v);
  }
  r.objects.resize(scene.objects.size());
  for (std::size_t o = 0; o < faces.size(); ++o) {
    r.objects[o] = mesh_topology(faces[o]);
    add(r.scene, r.objects[o]);
  }

  if (options.check_self_intersections) {
    r.self_intersections_checked = true;
    std::vector<Tri> all;
    std::vector<std::uint32_t> triangle;  // the scene triangle of each face site
    all.reserve(sites.num_faces());
    for (SiteId f = sites.first_face(); f < sites.size(); ++f) {
      all.push_back(sites.site(f).v);
      triangle.push_back(sites.site(f).triangle);
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs =
        intersecting_pairs(all, points_of(scene.vertices));
    for (auto& [a, b] : pairs) std::tie(a, b) = std::minmax(triangle[a], triangle[b]);
    std::sort(pairs.begin(), pairs.end());
    r.self_intersecting_pairs = pairs.size();
    if (pairs.size() > options.max_reported_pairs) pairs.resize(options.max_reported_pairs);
    r.intersecting_triangles = std::move(pairs);
  }

  bool sound = r.scene.manifold() && r.scene.consistently_oriented() && r.scene.closed() &&
               r.self_intersections_checked && r.self_intersecting_pairs == 0 &&
               sites.num_faces() > 0;
  r.sign_method = sound ? SignMethod::kPseudonormal : SignMethod::kWindingNumber;
  return r;
}

}  // namespace voronoi

namespace voronoi {

Topology mesh_topology(std::span<const Tri> triangles) {
  Topology t;
  const auto n = static_cast<std::uint32_t>(triangles.size());
  // Edges: (low vertex, high vertex, face), sorted; a face traverses its edge forward when it
  // goes from low to high.
  struct Half {
    std::uint32_t lo, hi, face;
    bool forward;
  };
  std::vector<Half> halves;
  halves.reserve(3 * std::size_t(n));
  for (std::uint32_t f = 0; f < n; ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = triangles[f][k], b = triangles[f][(k + 1) % 3];
      halves.push_back({std::min(a, b), std::max(a, b), f, a < b});
    }
  }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face);
  });
  UnionFind components(n);
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    std::uint32_t forward = 0;
    for (; j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi; ++j) {
      forward += halves[j].forward;
      components.unite(halves[i].face, halves[j].face);
    }
    const std::size_t count = j - i;
    if (count == 1) ++t.boundary_edges;
    if (count >= 3) ++t.non_manifold_edges;
    if (count == 2 && forward != 1) ++t.inconsistent_edges;
    i = j;
  }
  for (std::uint32_t f = 0; f < n; ++f) t.components += components.find(f) == f;
  // Non-manifold vertices: the link (the opposite edges of the incident faces) must be connected.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> incident;  // (vertex, face)
  incident.reserve(3 * std::size_t(n));
  for (std::uint32_t f = 0; f < n; ++f) {
    for (std::uint32_t v : triangles[f]) incident.push_back({v, f});
  }
  std::sort(incident.begin(), incident.end());
  std::vector<std::uint32_t> link;
  for (std::size_t i = 0; i < incident.size();) {
    std::size_t j = i;
    while (j < incident.size() && incident[j].first == incident[i].first) ++j;
    const std::uint32_t v = incident[i].first;
    if (j - i >= 2) {
      link.clear();
      for (std::size_t k = i; k < j; ++k) {
        for (std::uint32_t w : triangles[incident[k].second]) {
          if (w != v) link.push_back(w);
        }
      }
      std::sort(link.begin(), link.end());
      link.erase(std::unique(link.begin(), link.end()), link.end());
      UnionFind luf(link.size());
      auto idx = [&](std::uint32_t w) {
        return static_cast<std::uint32_t>(std::lower_bound(link.begin(), link.end(), w) -
                                          link.begin());
      };
      for (std::size_t k = i; k < j; ++k) {
        std::uint32_t other[2], m = 0;
        for (std::uint32_t w : triangles[incident[k].second]) {
          if (w != v && m < 2) other[m++] = w;
        }
        if (m == 2) luf.unite(idx(other[0]), idx(other[1]));
      }
      std::size_t roots = 0;
      for (std::uint32_t k = 0; k < link.size(); ++k) roots += luf.find(k) == k;
      if (roots > 1) ++t.non_manifold_vertices;
    }
    i = j;
  }
  return t;
}

bool MeshCheck::valid() const {
  return topology.closed() && topology.manifold() && topology.consistently_oriented() &&
         repeated_corners == 0 && self_intersecting_pairs == 0;
}

std::string MeshCheck::describe() const {
  std::string s;
  auto item = [&](std::uint64_t count, const char* what) {
    if (count == 0) return;
    if (!s.empty()) s += ", ";
    s += std::to_string(count) + " " + what;
  };
  item(topology.boundary_edges, "boundary edges");
  item(topology.non_manifold_edges, "non-manifold edges");
  item(topology.non_manifold_vertices, "non-manifold vertices");
  item(topology.inconsistent_edges, "inconsistently oriented edges");
  item(repeated_corners, "triangles with a repeated corner");
  item(self_intersecting_pairs, "self-intersecting triangle pairs");
  return s.empty() ? "valid" : s;
}

MeshCheck check_closed_mesh(std::span<const Vec3> vertices, std::span<const Tri> triangles,
                            std::size_t max_reported_pairs) {
  MeshCheck c;
  std::vector<Tri> proper;  // without repeated corners: mesh_topology's precondition
  std::vector<Tri> faces;   // proper and of positive area; `index` maps back to `triangles`
  std::vector<std::uint32_t> index;
  proper.reserve(triangles.size());
  faces.reserve(triangles.size());
  for (std::uint32_t t = 0; t < triangles.size(); ++t) {
    const Tri& v = triangles[t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
      ++c.repeated_corners;
      continue;
    }
    proper.push_back(v);
    if (detail::collinear(vertices[v[0]], vertices[v[1]], vertices[v[2]])) {
      ++c.zero_area;  // its intersections are not tested: CGAL's need a proper triangle
      continue;
    }
    faces.push_back(v);
    index.push_back(t);
  }
  c.topology = mesh_topology(proper);
  auto pairs = intersecting_pairs(faces, points_of(vertices));
  c.self_intersecting_pairs = pairs.size();
  if (pairs.size() > max_reported_pairs) pairs.resize(max_reported_pairs);
  for (auto& [a, b] : pairs) c.intersecting_triangles.push_back({index[a], index[b]});
  return c;
}

}  // namespace voronoi
