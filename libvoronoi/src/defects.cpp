#include "voronoi/defects.h"

#include <algorithm>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include "voronoi/union_find.h"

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
    return CGAL::do_intersect(K::Segment_3(a, b), K::Triangle_3(v, c, d)) ||
           CGAL::do_intersect(K::Segment_3(c, d), K::Triangle_3(v, a, b));
  }
  if (shared == 2) {
    const P3& p = X[f[fi[0]]];
    const P3& q = X[f[fi[1]]];
    const P3& r = X[f[3 - fi[0] - fi[1]]];
    const P3& s = X[g[3 - gi[0] - gi[1]]];
    return CGAL::coplanar(p, q, r, s) && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
  }
  return true;  // the same vertex set: not possible for distinct face sites
}

// One pass over edges and vertices. Every vertex, edge and face has one owner object (the
// reader welds per object), so per-object counts partition the scene's counts.
void count_topology(const SiteSet& sites, Topology& scene, std::vector<Topology>& objects) {
  auto bump = [&](SiteId s, std::uint64_t Topology::*field) {
    ++(scene.*field);
    if (sites.owner(s) < objects.size()) ++(objects[sites.owner(s)].*field);
  };
  for (SiteId e = sites.first_edge(); e < sites.first_face(); ++e) {
    const auto& ev = sites.site(e).v;
    std::uint32_t count = 0, forward = 0;
    for (SiteId f : sites.edge_faces(e)) {
      ++count;
      const auto& v = sites.site(f).v;
      for (int i = 0; i < 3; ++i) forward += v[i] == ev[0] && v[(i + 1) % 3] == ev[1];
    }
    if (count == 1) bump(e, &Topology::boundary_edges);
    if (count >= 3) bump(e, &Topology::non_manifold_edges);
    if (count == 2 && forward != 1) bump(e, &Topology::inconsistent_edges);
  }
  // Components: faces joined through shared edges.
  UnionFind uf(sites.num_faces());
  for (SiteId e = sites.first_edge(); e < sites.first_face(); ++e) {
    const auto ef = sites.edge_faces(e);
    for (std::size_t i = 1; i < ef.size(); ++i) {
      uf.unite(ef[0] - sites.first_face(), ef[i] - sites.first_face());
    }
  }
  for (SiteId f = sites.first_face(); f < sites.size(); ++f) {
    if (uf.find(f - sites.first_face()) == f - sites.first_face()) bump(f, &Topology::components);
  }
  // Non-manifold vertices: the link (the opposite edges of the incident faces) must be connected.
  std::vector<std::uint32_t> link;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> link_edges;
  for (SiteId v = 0; v < sites.num_vertices(); ++v) {
    link.clear();
    link_edges.clear();
    for (SiteId f : sites.vertex_faces(v)) {
      std::uint32_t other[2], k = 0;
      for (std::uint32_t w : sites.site(f).v) {
        if (w != v && k < 2) other[k++] = w;
      }
      link.push_back(other[0]);
      link.push_back(other[1]);
      link_edges.push_back({other[0], other[1]});
    }
    if (link_edges.size() < 2) continue;
    std::sort(link.begin(), link.end());
    link.erase(std::unique(link.begin(), link.end()), link.end());
    UnionFind luf(link.size());
    auto idx = [&](std::uint32_t w) {
      return static_cast<std::uint32_t>(std::lower_bound(link.begin(), link.end(), w) -
                                        link.begin());
    };
    for (const auto& [a, b] : link_edges) luf.unite(idx(a), idx(b));
    std::size_t roots = 0;
    for (std::uint32_t i = 0; i < link.size(); ++i) roots += luf.find(i) == i;
    if (roots > 1) bump(v, &Topology::non_manifold_vertices);
  }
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

  r.objects.resize(scene.objects.size());
  count_topology(sites, r.scene, r.objects);

  if (options.check_self_intersections) {
    r.self_intersections_checked = true;
    std::vector<P3> X;
    X.reserve(scene.vertices.size());
    for (const Vec3& v : scene.vertices) X.emplace_back(v.x(), v.y(), v.z());
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, SiteId>;
    std::vector<Box> boxes;
    boxes.reserve(sites.num_faces());
    for (SiteId f = sites.first_face(); f < sites.size(); ++f) {
      const auto& v = sites.site(f).v;
      const auto bb = X[v[0]].bbox() + X[v[1]].bbox() + X[v[2]].bbox();
      boxes.emplace_back(bb, f);
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
      if (faces_intersect(sites.site(a.info()).v, sites.site(b.info()).v, X)) {
        const std::uint32_t ta = sites.site(a.info()).triangle, tb = sites.site(b.info()).triangle;
        pairs.push_back({std::min(ta, tb), std::max(ta, tb)});
      }
    });
    std::sort(pairs.begin(), pairs.end());  // the box sweep's order is not ours to rely on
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
