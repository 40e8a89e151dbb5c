// Planar sheets as few triangles: see planar_sheets.h and docs/polygonize.md ("Planar sheets").
// The only CGAL unit of diagram/ (the 2D constrained Delaunay triangulation).
#include "diagram/planar_sheets.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace voronoi::diagram {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Constraints meet only at their end points, or the region is refused (no constructed points).
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<
    K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

constexpr std::uint32_t kNone = 0xFFFFFFFFu;

using Tri = VoronoiSurface::Triangle;

// Exact triangle of a pair whose bisector is a plane: two faces (facets) or two vertices.
bool planar_candidate(const VoronoiSurface& s, const SiteSet& sites, const Tri& T) {
  if (T.fallback || T.a == kNoSite || T.b == kNoSite) return false;
  if (!s.points[T.v[0]].exact || !s.points[T.v[1]].exact || !s.points[T.v[2]].exact) return false;
  return planar_bisector(sites, T.a, T.b);
}

Vec3 normal_of(const VoronoiSurface& s, const Tri& t) {
  const Vec3& p = s.points[t.v[0]].position;
  return (s.points[t.v[1]].position - p).cross(s.points[t.v[2]].position - p);
}

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// One planar region: the triangles of one generator pair on one of its bisector planes.
struct Region {
  SiteId a = kNoSite, b = kNoSite;
  std::vector<std::uint32_t> triangles;
  std::vector<std::uint32_t> points;                              // sorted
  std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;  // undirected, used once
  Vec3 normal = Vec3::Zero();                                     // unit, from a to b
  bool refused = false;
  std::vector<Tri> out;
};

// The regions: triangles eligible to merge, grouped by (pair, plane). Two face sites have two
// bisector planes (normals n_a - n_b and n_a + n_b, orthogonal; one when the faces are
// parallel); a triangle takes the plane its points lie on within tol. One on both (a sliver
// along their common line, whose normal is noise) stays as the grid gave it: assigned by its
// normal it made a region of its own over its neighbour's. Vertex sites have one plane.
std::vector<Region> find_regions(const VoronoiSurface& s, const SiteSet& sites, double tol,
                                 std::vector<char>& eligible) {
  std::vector<Region> regions;
  std::map<std::tuple<SiteId, SiteId, int>, std::uint32_t> index;
  eligible.assign(s.triangles.size(), 0);
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    const Tri& T = s.triangles[t];
    if (!planar_candidate(s, sites, T)) continue;
    if (!(normal_of(s, T).squaredNorm() > 0)) continue;
    int side = 0;
    if (sites.kind(T.a) == SiteKind::kFace) {
      const Vec3& na = sites.pseudonormal(T.a);
      const Vec3& nb = sites.pseudonormal(T.b);
      const double ca = na.dot(sites.point(sites.site(T.a).v[0]));
      const double cb = nb.dot(sites.point(sites.site(T.b).v[0]));
      // Largest distance of the triangle's points from the plane (na -+ nb).x = ca -+ cb.
      auto off = [&](double sign) {
        const Vec3 m = na - sign * nb;
        const double len = m.norm();
        if (!(len > 1e-12)) return double(INFINITY);  // parallel faces: no such plane
        double worst = 0;
        for (auto v : T.v) {
          worst = std::max(worst, std::abs(m.dot(s.points[v].position) - (ca - sign * cb)) / len);
        }
        return worst;
      };
      const double d0 = off(1.0), d1 = off(-1.0);
      if (d0 <= tol && d1 <= tol) continue;
      side = d0 <= d1 ? 0 : 1;
    }
    auto [it, inserted] =
        index.try_emplace({T.a, T.b, side}, static_cast<std::uint32_t>(regions.size()));
    if (inserted) {
      regions.emplace_back();
      regions.back().a = T.a;
      regions.back().b = T.b;
    }
    regions[it->second].triangles.push_back(t);
    eligible[t] = 1;
  }
  return regions;
}

// Points, boundary edges and plane of each region; refuses regions that are not planar within
// tol, not consistently oriented, or not a manifold (an edge in three triangles).
void describe(Region& r, const VoronoiSurface& s, double tol) {
  double best = -1;
  for (std::uint32_t t : r.triangles) {
    const Vec3 n = normal_of(s, s.triangles[t]);
    if (n.norm() > best) {
      best = n.norm();
      r.normal = n / best;
    }
    for (auto v : s.triangles[t].v) r.points.push_back(v);
  }
  std::sort(r.points.begin(), r.points.end());
  r.points.erase(std::unique(r.points.begin(), r.points.end()), r.points.end());
  const Vec3 origin = s.points[s.triangles[r.triangles[0]].v[0]].position;
  for (std::uint32_t t : r.triangles) {
    if (normal_of(s, s.triangles[t]).dot(r.normal) <= 0) r.refused = true;
  }
  for (std::uint32_t v : r.points) {
    if (std::abs((s.points[v].position - origin).dot(r.normal)) > tol) r.refused = true;
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::uint32_t t : r.triangles) {
    const auto& v = s.triangles[t].v;
    for (int k = 0; k < 3; ++k) edges.push_back(std::minmax(v[k], v[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) r.boundary.push_back(edges[i]);
    if (j - i > 2) r.refused = true;
    i = j;
  }
}

// Which points may go. A point stays (fixed) when anything but merged regions and straight
// Voronoi-edge chains uses it; it goes when it lies inside one region only, or on a boundary
// run that every region and segment through it shares (the same two neighbours everywhere).
struct Removal {
  std::vector<char> fixed, removed;
  std::vector<std::uint32_t> nb0, nb1;  // the two neighbours of a boundary point
};

Removal decide(const VoronoiSurface& s, const std::vector<Region>& regions,
               const std::vector<char>& eligible, const std::vector<char>& region_fixed_points,
               double tol) {
  const std::size_t n = s.points.size();
  Removal R;
  R.fixed = region_fixed_points;
  R.removed.assign(n, 0);
  R.nb0.assign(n, kNone);
  R.nb1.assign(n, kNone);
  std::vector<std::uint32_t> uses(n, 0), boundary_uses(n, 0);
  std::vector<char> bad(n, 0);
  auto add_neighbour = [&](std::uint32_t v, std::uint32_t u) {
    if (R.nb0[v] == u || R.nb1[v] == u) return;
    if (R.nb0[v] == kNone) {
      R.nb0[v] = u;
    } else if (R.nb1[v] == kNone) {
      R.nb1[v] = u;
    } else {
      bad[v] = 1;
    }
  };
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    if (eligible[t]) continue;
    for (auto v : s.triangles[t].v) R.fixed[v] = 1;
  }
  for (const auto& x : s.vertices) R.fixed[x.v] = 1;
  // Segments: a chain point has exactly two segments of the same generators.
  std::vector<std::uint32_t> segment_degree(n, 0);
  std::vector<std::uint32_t> first_segment(n, kNone);
  for (std::uint32_t i = 0; i < s.segments.size(); ++i) {
    const auto& g = s.segments[i];
    const bool exact = !g.fallback && s.points[g.v[0]].exact && s.points[g.v[1]].exact;
    for (int k = 0; k < 2; ++k) {
      const std::uint32_t v = g.v[k], u = g.v[1 - k];
      if (!exact || u == v) R.fixed[v] = 1;
      ++segment_degree[v];
      if (first_segment[v] == kNone) {
        first_segment[v] = i;
      } else if (s.segments[first_segment[v]].sites != g.sites) {
        R.fixed[v] = 1;
      }
      add_neighbour(v, u);
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (segment_degree[v] != 0 && segment_degree[v] != 2) R.fixed[v] = 1;
    uses[v] = segment_degree[v] ? 1 : 0;
  }
  // Regions: boundary degree exactly 2 in each region that has the point on its boundary.
  std::vector<std::uint32_t> degree(n, 0);
  for (const Region& r : regions) {
    if (r.refused) continue;
    for (const auto& [u, v] : r.boundary) {
      ++degree[u];
      ++degree[v];
      add_neighbour(u, v);
      add_neighbour(v, u);
    }
    for (std::uint32_t v : r.points) {
      ++uses[v];
      if (degree[v] != 0) {
        ++boundary_uses[v];
        if (degree[v] != 2) R.fixed[v] = 1;
      }
    }
    for (const auto& [u, v] : r.boundary) degree[u] = degree[v] = 0;
  }
  // Removable: inside exactly one region and nothing else, or on boundaries / chains only.
  std::vector<std::uint32_t> run;  // boundary points that may go, walked as chains below
  for (std::size_t v = 0; v < n; ++v) {
    if (R.fixed[v] || bad[v] || uses[v] == 0) continue;
    if (boundary_uses[v] == 0 && segment_degree[v] == 0) {
      if (uses[v] == 1) R.removed[v] = 1;  // interior of one region
      continue;
    }
    const bool interior_somewhere = boundary_uses[v] + (segment_degree[v] ? 1 : 0) != uses[v];
    if (interior_somewhere || R.nb1[v] == kNone) continue;
    R.removed[v] = 2;  // candidate boundary point: decided by the chain it is on
  }
  // Chains of candidates between kept points: keep what Douglas-Peucker keeps at tol. A closed
  // chain keeps its first point and the one farthest from it, and at least a third point.
  std::vector<char> seen(n, 0);
  auto next = [&](std::uint32_t prev, std::uint32_t cur) {
    return R.nb0[cur] == prev ? R.nb1[cur] : R.nb0[cur];
  };
  auto pos = [&](std::uint32_t v) -> const Vec3& { return s.points[v].position; };
  std::vector<std::uint32_t> chain;
  std::vector<std::pair<std::size_t, std::size_t>> stack;
  auto simplify = [&](std::size_t first, std::size_t last, bool force) {
    stack.assign(1, {first, last});
    bool forced = force;
    while (!stack.empty()) {
      auto [i, j] = stack.back();
      stack.pop_back();
      if (j <= i + 1) continue;
      std::size_t far = i + 1;
      double d = -1;
      for (std::size_t k = i + 1; k < j; ++k) {
        const double dk = segment_distance(pos(chain[k]), pos(chain[i]), pos(chain[j]));
        if (dk > d) {
          d = dk;
          far = k;
        }
      }
      if (d > tol || forced) {
        forced = false;
        R.removed[chain[far]] = 0;
        stack.push_back({i, far});
        stack.push_back({far, j});
      }
    }
  };
  for (std::size_t v0 = 0; v0 < n; ++v0) {
    if (R.removed[v0] != 2 || seen[v0]) continue;
    // Walk back to a kept end (or around a loop), then forward to the other end.
    std::uint32_t prev = R.nb1[v0], cur = static_cast<std::uint32_t>(v0);
    std::size_t guard = 0;
    while (true) {
      const std::uint32_t p = next(prev, cur);
      prev = cur;
      cur = p;
      if (cur == kNone || R.removed[cur] != 2 || cur == v0 || ++guard > n) break;
    }
    const bool loop = cur == v0;
    chain.clear();
    if (loop) {
      cur = static_cast<std::uint32_t>(v0);
      prev = R.nb1[v0];
      do {
        chain.push_back(cur);
        const std::uint32_t p = next(prev, cur);
        prev = cur;
        cur = p;
      } while (cur != v0 && chain.size() <= n);
      chain.push_back(static_cast<std::uint32_t>(v0));
      for (auto v : chain) seen[v] = 1;
      R.removed[v0] = 0;
      // The farthest point from v0, kept; then each half, the larger one with a forced split.
      std::size_t far = 1;
      for (std::size_t k = 1; k + 1 < chain.size(); ++k) {
        if ((pos(chain[k]) - pos(v0)).norm() > (pos(chain[far]) - pos(v0)).norm()) far = k;
      }
      R.removed[chain[far]] = 0;
      const bool first_larger = far - 0 >= chain.size() - 1 - far;
      simplify(0, far, first_larger);
      simplify(far, chain.size() - 1, !first_larger);
    } else {
      // cur is the kept end behind v0 (or kNone); walk forward from it.
      const std::uint32_t start = cur;
      std::uint32_t from = prev;  // first candidate after start
      chain.push_back(start);
      std::uint32_t back = start;
      cur = from;
      while (cur != kNone && R.removed[cur] == 2 && !seen[cur]) {
        seen[cur] = 1;
        chain.push_back(cur);
        const std::uint32_t p = next(back, cur);
        back = cur;
        cur = p;
      }
      chain.push_back(cur);
      if (chain.front() == kNone || chain.back() == kNone) {
        for (std::size_t k = 1; k + 1 < chain.size(); ++k) R.removed[chain[k]] = 0;
        continue;
      }
      simplify(0, chain.size() - 1, chain.front() == chain.back());
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (R.removed[v] == 2) R.removed[v] = 1;
  }
  return R;
}

// The region's new triangles from its kept points and its boundary runs; false (refused) when
// the constraints cross or pass through a point, two points coincide in the plane, or the area
// changes.
bool retriangulate(Region& r, const VoronoiSurface& s, const Removal& R) {
  const Vec3& n = r.normal;
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(n[k]) > std::abs(n[axis])) axis = k;
  }
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  auto project = [&](std::uint32_t v) {
    const Vec3& p = s.points[v].position;
    return K::Point_2(p[i], p[j]);
  };
  double area_in = 0;
  for (std::uint32_t t : r.triangles) {
    const auto& v = s.triangles[t].v;
    area_in += std::abs(CGAL::area(project(v[0]), project(v[1]), project(v[2])));
  }
  Cdt cdt;
  std::unordered_map<std::uint32_t, Cdt::Vertex_handle> handle;
  std::size_t inserted = 0;
  for (std::uint32_t v : r.points) {
    if (R.removed[v]) continue;
    Cdt::Vertex_handle h = cdt.insert(project(v));
    h->info() = v;
    handle[v] = h;
    ++inserted;
  }
  if (cdt.number_of_vertices() != inserted) return false;
  // Boundary runs: from each kept end through removed points to the next kept point.
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> around;
  for (const auto& [u, v] : r.boundary) {
    around[u].push_back(v);
    around[v].push_back(u);
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> constraints;
  for (const auto& [u, v] : r.boundary) {
    for (auto [x, y] : {std::pair{u, v}, std::pair{v, u}}) {
      if (R.removed[x]) continue;
      std::uint32_t prev = x, cur = y;
      std::size_t guard = 0;
      while (R.removed[cur]) {
        const auto& a = around[cur];
        if (a.size() != 2 || ++guard > r.points.size()) return false;
        const std::uint32_t nxt = a[0] == prev ? a[1] : a[0];
        prev = cur;
        cur = nxt;
      }
      if (cur == x) return false;
      constraints.insert(std::minmax(x, cur));
    }
  }
  try {
    for (const auto& [x, y] : constraints) cdt.insert_constraint(handle.at(x), handle.at(y));
  } catch (...) {
    return false;
  }
  if (cdt.number_of_vertices() != inserted) return false;
  // A constraint through a kept point (three boundary points collinear in the plane) is split
  // there, which the neighbour across it does not see: refused.
  for (const auto& [x, y] : constraints) {
    if (!cdt.is_edge(handle.at(x), handle.at(y))) return false;
  }
  // Inside = odd nesting level, counted by constrained edges crossed from the infinite face.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::vector<std::pair<Cdt::Face_handle, int>> todo{{cdt.infinite_face(), 0}};
  std::vector<Cdt::Face_handle> border;
  for (int level = 0; !todo.empty(); ++level) {
    std::vector<std::pair<Cdt::Face_handle, int>> next_level;
    while (!todo.empty()) {
      auto [f, l] = todo.back();
      todo.pop_back();
      if (f->info() != -1) continue;
      f->info() = l;
      for (int e = 0; e < 3; ++e) {
        Cdt::Face_handle g = f->neighbor(e);
        if (g->info() != -1) continue;
        if (cdt.is_constrained({f, e})) {
          next_level.push_back({g, l + 1});
        } else {
          todo.push_back({g, l});
        }
      }
    }
    todo = std::move(next_level);
  }
  r.out.clear();
  double area_out = 0;
  const bool flip = n[axis] < 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() % 2 != 1) continue;
    Tri T;
    T.a = r.a;
    T.b = r.b;
    for (int k = 0; k < 3; ++k) T.v[k] = f->vertex(k)->info();
    if (flip) std::swap(T.v[1], T.v[2]);
    area_out +=
        std::abs(CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
    r.out.push_back(T);
  }
  return std::abs(area_out - area_in) <= 1e-9 * area_in;
}

// Exact points at the same position become one (the lowest index), and the triangles and
// segments that collapse with them go. The grid gives such points different keys where a
// bisector passes through a lattice corner (symbolic perturbation, docs/polygonize.md), joined by
// zero-area triangles; a region's retriangulation needs each position once.

void weld_coincident(VoronoiSurface& s) {
  // Every exact point, not only the planar sheets' ones: a partial weld leaves fallback
  // triangles half welded, which made duplicate triangles (seen on the L bracket's medial axis).
  std::vector<std::uint32_t> order;
  for (std::uint32_t i = 0; i < s.points.size(); ++i) {
    if (s.points[i].exact) order.push_back(i);
  }
  auto less = [&](std::uint32_t x, std::uint32_t y) {
    const Vec3& p = s.points[x].position;
    const Vec3& q = s.points[y].position;
    return std::tie(p[0], p[1], p[2], x) < std::tie(q[0], q[1], q[2], y);
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<std::uint32_t> rep(s.points.size());
  for (std::uint32_t i = 0; i < rep.size(); ++i) rep[i] = i;
  bool any = false;
  // At one position, only points at one distance: an exact point of a fallback leaf may lie on
  // its own bisector where another site is nearer (a corner-label estimate), at a position an
  // exact neighbour also reaches; welding them would give one of them the other's distance.
  for (std::size_t k = 1; k < order.size(); ++k) {
    const auto& p = s.points[order[k]];
    const auto& q = s.points[order[k - 1]];
    if (p.position == q.position &&
        std::abs(p.distance - q.distance) <= 1e-12 * std::max(1.0, std::abs(q.distance))) {
      rep[order[k]] = rep[order[k - 1]];
      any = true;
    }
  }
  if (!any) return;
  std::vector<Tri> triangles;
  for (Tri t : s.triangles) {
    for (auto& v : t.v) v = rep[v];
    if (t.v[0] != t.v[1] && t.v[1] != t.v[2] && t.v[0] != t.v[2]) triangles.push_back(t);
  }
  s.triangles = std::move(triangles);
  std::vector<VoronoiSurface::Segment> segments;
  for (auto g : s.segments) {
    for (auto& v : g.v) v = rep[v];
    if (g.v[0] != g.v[1]) segments.push_back(g);
  }
  s.segments = std::move(segments);
  for (auto& x : s.vertices) x.v = rep[x.v];
}

}  // namespace

void drop_unused_points(VoronoiSurface& s) {
  std::vector<std::uint32_t> index(s.points.size(), kNone);
  for (const auto& t : s.triangles)
    for (auto v : t.v) index[v] = 0;
  for (const auto& g : s.segments)
    for (auto v : g.v) index[v] = 0;
  for (const auto& x : s.vertices) index[x.v] = 0;
  std::vector<VoronoiSurface::Point> points;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (index[i] == 0) {
      index[i] = static_cast<std::uint32_t>(points.size());
      points.push_back(s.points[i]);
    }
  }
  s.points = std::move(points);
  for (auto& t : s.triangles)
    for (auto& v : t.v) v = index[v];
  for (auto& g : s.segments)
    for (auto& v : g.v) v = index[v];
  for (auto& x : s.vertices) x.v = index[x.v];
}

PlanarMergeStats merge_planar_sheets(VoronoiSurface& s, const SiteSet& sites, double tol) {
  PlanarMergeStats st;
  weld_coincident(s);
  std::vector<char> eligible;
  std::vector<Region> regions = find_regions(s, sites, tol, eligible);
  if (regions.empty()) return st;
  for (Region& r : regions) describe(r, s, tol);

  // A refused region keeps its triangles, so its points stay; its neighbours are decided again.
  std::vector<char> fixed(s.points.size(), 0);
  Removal R;
  while (true) {
    for (const Region& r : regions) {
      if (!r.refused) continue;
      for (std::uint32_t t : r.triangles)
        for (auto v : s.triangles[t].v) fixed[v] = 1;
    }
    std::vector<char> merge = eligible;
    for (const Region& r : regions) {
      if (r.refused)
        for (std::uint32_t t : r.triangles) merge[t] = 0;
    }
    R = decide(s, regions, merge, fixed, tol);
    bool all = true;
    for (Region& r : regions) {
      if (!r.refused && !retriangulate(r, s, R)) {
        r.refused = true;
        all = false;
      }
    }
    if (all) break;
  }
  // New triangles in place of each merged region's first triangle, others in their order.
  std::vector<std::uint32_t> region_of(s.triangles.size(), kNone);
  for (std::uint32_t k = 0; k < regions.size(); ++k) {
    const Region& r = regions[k];
    if (r.refused) {
      ++st.refused;
      continue;
    }
    ++st.sheets;
    st.triangles_in += r.triangles.size();
    st.triangles_out += r.out.size();
    for (std::uint32_t t : r.triangles) region_of[t] = k;
  }
  std::vector<Tri> triangles;
  std::vector<char> emitted(regions.size(), 0);
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    const std::uint32_t k = region_of[t];
    if (k == kNone) {
      triangles.push_back(s.triangles[t]);
    } else if (!emitted[k]) {
      emitted[k] = 1;
      triangles.insert(triangles.end(), regions[k].out.begin(), regions[k].out.end());
    }
  }
  s.triangles = std::move(triangles);
  // Segments: each run through removed points becomes one segment, emitted from its lower end
  // segment (the run's two end segments see each other).
  std::vector<std::array<std::uint32_t, 2>> at(s.points.size(), {kNone, kNone});
  for (std::uint32_t i = 0; i < s.segments.size(); ++i) {
    for (auto v : s.segments[i].v) (at[v][0] == kNone ? at[v][0] : at[v][1]) = i;
  }
  std::vector<VoronoiSurface::Segment> segments;
  for (std::uint32_t i = 0; i < s.segments.size(); ++i) {
    VoronoiSurface::Segment g = s.segments[i];
    const bool r0 = R.removed[g.v[0]], r1 = R.removed[g.v[1]];
    if (r0 && r1) continue;
    if (!r0 && !r1) {
      segments.push_back(g);
      continue;
    }
    const int k = r0 ? 0 : 1;  // walk through g.v[k]
    std::uint32_t seg = i, cur = g.v[k];
    while (R.removed[cur]) {
      seg = at[cur][0] == seg ? at[cur][1] : at[cur][0];
      const auto& h = s.segments[seg].v;
      cur = h[0] == cur ? h[1] : h[0];
    }
    if (seg < i) continue;
    g.v[k] = cur;
    segments.push_back(g);
  }
  s.segments = std::move(segments);
  const std::size_t before = s.points.size();
  drop_unused_points(s);
  st.points_removed = before - s.points.size();
  return st;
}

}  // namespace voronoi::diagram
