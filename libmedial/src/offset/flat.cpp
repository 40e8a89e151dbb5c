// Flat regions of the offset mesh re-triangulated from their corners (docs/offset.md,
// "Simplification", flat regions): no new vertex, the same surface as a point set.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <list>
#include <numbers>
#include <vector>

#include "offset/mesh_stages.h"

namespace medial::detail {

namespace {

using Point = OpenMesh::Vec3d;
using VH = TriMesh::VertexHandle;
using FH = TriMesh::FaceHandle;
using HH = TriMesh::HalfedgeHandle;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb0 = CGAL::Constrained_triangulation_face_base_2<K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<int, K, Fb0>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

constexpr double kGoodAngle = 20.0 * std::numbers::pi / 180.0;
constexpr double kNeedleAngle = 5.0 * std::numbers::pi / 180.0;

double min_angle(const Point& a, const Point& b, const Point& c) {
  auto angle = [](const Point& p, const Point& q, const Point& r) {
    const Point u = q - p, v = r - p;
    return std::atan2(OpenMesh::cross(u, v).norm(), OpenMesh::dot(u, v));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

Point face_area_normal(const TriMesh& mesh, FH f) {
  std::array<Point, 3> q;
  int n = 0;
  for (auto v : mesh.fv_range(f)) q[n++] = mesh.point(v);
  return OpenMesh::cross(q[1] - q[0], q[2] - q[0]);
}

/// Whether triangle (a, b, c) turns more than 1 deg away from its plane's unit normal n: a
/// sliver across points a round-off off the plane may face anywhere (the pipe at -5% got one
/// facing into the offset).
bool tilted(const Point& a, const Point& b, const Point& c, const Point& n) {
  const Point m = OpenMesh::cross(b - a, c - a);
  const double len = m.norm();
  return !(len > 0.0) || OpenMesh::dot(m, n) < 0.9998476951563913 * len;  // cos(1 deg)
}

/// The shape of a set of triangles, as the flat merge judges it: the smallest angle and the
/// triangles with an angle under 5 and under 20 deg.
struct Quality {
  double smallest = std::numeric_limits<double>::infinity();
  std::size_t needles = 0, bad = 0;  // angle under 5 deg, under 20 deg
  void add(const Point& a, const Point& b, const Point& c) {
    const double m = min_angle(a, b, c);
    smallest = std::min(smallest, m);
    needles += m < kNeedleAngle;
    bad += m < kGoodAngle;
  }
  void add(const TriMesh& mesh, const std::array<VH, 3>& t) {
    add(mesh.point(t[0]), mesh.point(t[1]), mesh.point(t[2]));
  }
  void add(const TriMesh& mesh, FH f) {
    std::array<VH, 3> t;
    int n = 0;
    for (auto v : mesh.fv_range(f)) t[n++] = v;
    add(mesh, t);
  }
  /// No new triangle worse than the worst old one (unless fine), and no more needles or bad
  /// triangles.
  bool no_worse_than(const Quality& old) const {
    return smallest >= std::min(old.smallest, kGoodAngle) && needles <= old.needles &&
           bad <= old.bad;
  }
};

/// Planar regions of a mesh (planar_regions).
struct Regions {
  std::vector<int> of_face;   // region per face
  std::vector<Point> normal;  // unit, per region
  std::vector<Point> origin;  // a point of the plane, per region
  std::vector<std::vector<FH>> faces;
};

/// What a vertex's exact normals (`normal`: two at a crease point, the same two at a smooth
/// point, none at a junction) say about a plane of unit normal n: a smooth point's is n (the
/// plane is the offset of its nearest site there) or not; a crease point's labels come from the
/// sites its cell's corners saw, which in a fallback cell need not be its own, so they tell
/// nothing.
enum class OnPlane { kYes, kNo, kUnknown };
OnPlane on_plane(const TriMesh& mesh, OpenMesh::VPropHandleT<std::array<Point, 2>> normal, VH v,
                 const Point& n) {
  const auto& m = mesh.property(normal, v);
  if (m[0].sqrnorm() == 0.0 || m[0] != m[1]) return OnPlane::kUnknown;
  constexpr double kParallel = 1.0 - 1e-12;
  return OpenMesh::dot(m[0], n) >= kParallel ? OnPlane::kYes : OnPlane::kNo;
}

/// The mesh's maximal planar regions: faces joined across an edge when the neighbour's corners
/// lie within `eps` of the region's plane, it faces the same way, and none of its smooth
/// corners has another normal. Coplanar points do not make a plane of the offset (at a thin
/// spike's tip three crease points are coplanar with any fourth): a region is re-triangulated
/// only when some smooth corner of it has the plane's normal, else its normal is left zero.
Regions planar_regions(const TriMesh& mesh, OpenMesh::VPropHandleT<std::array<Point, 2>> normal,
                       double eps) {
  Regions r;
  r.of_face.assign(mesh.n_faces(), -1);
  std::vector<FH> stack;
  for (auto seed : mesh.faces()) {
    if (r.of_face[seed.idx()] >= 0) continue;
    const int id = static_cast<int>(r.faces.size());
    Point n = face_area_normal(mesh, seed);
    const double len = n.norm();
    n = len > 0.0 ? n / len : Point(0, 0, 0);
    const Point o = mesh.point(*mesh.fv_range(seed).begin());
    bool fits = len > 0.0, supported = false;
    for (auto w : mesh.fv_range(seed)) {
      const OnPlane on = on_plane(mesh, normal, w, n);
      fits = fits && on != OnPlane::kNo;
      supported = supported || on == OnPlane::kYes;
    }
    r.origin.push_back(o);
    r.faces.emplace_back();
    r.of_face[seed.idx()] = id;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const FH f = stack.back();
      stack.pop_back();
      r.faces[id].push_back(f);
      if (!fits) continue;  // a region of its own
      for (auto g : mesh.ff_range(f)) {
        if (r.of_face[g.idx()] >= 0) continue;
        bool in = OpenMesh::dot(face_area_normal(mesh, g), n) > 0.0;
        bool yes = false;
        for (auto w : mesh.fv_range(g)) {
          const OnPlane on = on_plane(mesh, normal, w, n);
          in = in && std::abs(OpenMesh::dot(n, mesh.point(w) - o)) <= eps && on != OnPlane::kNo;
          yes = yes || on == OnPlane::kYes;
        }
        if (!in) continue;
        supported = supported || yes;
        r.of_face[g.idx()] = id;
        stack.push_back(g);
      }
    }
    r.normal.push_back(fits && supported ? n : Point(0, 0, 0));
  }
  return r;
}

/// Whether vertex v can go: inside one planar region, or on a straight crease between two
/// (its two crease neighbours collinear with it, v between them). Locked and boundary vertices
/// stay.
bool removable(const TriMesh& mesh, const Regions& r, VH v, double eps) {
  if (mesh.status(v).locked() || mesh.is_boundary(v)) return false;
  // Around v: where the region changes from one face to the next.
  std::vector<VH> crease;
  std::vector<int> seen;
  for (auto h : mesh.voh_range(v)) {
    const int a = r.of_face[mesh.face_handle(h).idx()];
    const int b = r.of_face[mesh.opposite_face_handle(h).idx()];
    if (!(r.normal[a].sqrnorm() > 0.0)) return false;  // not a plane of the offset
    if (std::find(seen.begin(), seen.end(), a) == seen.end()) seen.push_back(a);
    if (a != b) crease.push_back(mesh.to_vertex_handle(h));
  }
  if (crease.empty()) return seen.size() == 1;
  if (crease.size() != 2 || seen.size() != 2) return false;
  const Point x = mesh.point(v), pa = mesh.point(crease[0]), pb = mesh.point(crease[1]);
  const Point ab = pb - pa;
  return ab.sqrnorm() > 0.0 && OpenMesh::dot(x - pa, ab) > 0.0 && OpenMesh::dot(pb - x, ab) > 0.0 &&
         OpenMesh::cross(x - pa, ab).norm() <= eps * ab.norm();
}

/// A region's new triangles: the constrained Delaunay triangulation of its boundary loops
/// without the vertices that go, and its kept inner vertices. Empty when it cannot be made
/// (a loop that touches itself, crossing constraints) or the mesh already has one of its new
/// edges elsewhere.
std::vector<std::array<VH, 3>> retriangulate(const TriMesh& mesh, const Regions& r, int id,
                                             const std::vector<char>& gone) {
  std::vector<std::array<VH, 3>> out;
  const Point n = r.normal[id];
  if (!(n.sqrnorm() > 0.0)) return out;
  // (u, w, n) right-handed: counter-clockwise in (u, w) is the faces' orientation.
  Point u = std::abs(n[0]) < 0.6 ? OpenMesh::cross(n, Point(1, 0, 0))
                                 : OpenMesh::cross(n, Point(0, 1, 0));
  u /= u.norm();
  const Point w = OpenMesh::cross(n, u);
  auto plane = [&](VH v) {
    const Point d = mesh.point(v) - r.origin[id];
    return K::Point_2(OpenMesh::dot(d, u), OpenMesh::dot(d, w));
  };
  auto in_region = [&](FH f) { return f.is_valid() && r.of_face[f.idx()] == id; };
  // The boundary halfedges (the region's face on their side), by their start vertex.
  std::vector<HH> boundary;
  std::vector<VH> inner;  // kept vertices off the boundary
  std::vector<char> on_boundary(mesh.n_vertices(), 0), listed(mesh.n_vertices(), 0);
  for (FH f : r.faces[id]) {
    for (auto h : mesh.fh_range(f)) {
      if (in_region(mesh.opposite_face_handle(h))) continue;
      boundary.push_back(h);
      const VH s = mesh.from_vertex_handle(h);
      if (on_boundary[s.idx()]) return out;  // the region's border touches itself
      on_boundary[s.idx()] = 1;
    }
  }
  for (FH f : r.faces[id]) {
    for (auto v : mesh.fv_range(f)) {
      if (!on_boundary[v.idx()] && !gone[v.idx()] && !listed[v.idx()]) inner.push_back(v);
      listed[v.idx()] = 1;
    }
  }
  CDT cdt;
  std::vector<CDT::Vertex_handle> at(mesh.n_vertices());
  std::size_t inserted = 0;
  auto insert = [&](VH v) {
    if (at[v.idx()] == CDT::Vertex_handle()) {
      const std::size_t count = cdt.number_of_vertices();
      at[v.idx()] = cdt.insert(plane(v));
      if (cdt.number_of_vertices() != count + 1) return false;  // two vertices at one point
      at[v.idx()]->info() = v.idx() + 1;
      ++inserted;
    }
    return true;
  };
  // Each loop: from a boundary halfedge, follow to the next kept vertex.
  std::vector<HH> next_of(mesh.n_vertices());
  for (HH h : boundary) next_of[mesh.from_vertex_handle(h).idx()] = h;
  for (HH h : boundary) {
    const VH s = mesh.from_vertex_handle(h);
    if (gone[s.idx()]) continue;
    VH t = mesh.to_vertex_handle(h);
    for (int guard = 0; gone[t.idx()]; ++guard) {
      if (guard > 1 << 20 || !next_of[t.idx()].is_valid()) return out;
      t = mesh.to_vertex_handle(next_of[t.idx()]);
    }
    if (!insert(s) || !insert(t)) return out;
    cdt.insert_constraint(at[s.idx()], at[t.idx()]);
  }
  for (VH v : inner) {
    if (!insert(v)) return out;
  }
  if (cdt.number_of_vertices() != inserted) return out;  // crossing constraints made a point
  // Inside: odd nesting across constrained edges from the infinite face.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::list<CDT::Face_handle> queue{cdt.infinite_face()};
  cdt.infinite_face()->info() = 0;
  std::list<CDT::Face_handle> next_level;
  for (int level = 0; !queue.empty(); ++level) {
    while (!queue.empty()) {
      const CDT::Face_handle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        const CDT::Face_handle g = f->neighbor(i);
        if (g->info() != -1) continue;
        if (cdt.is_constrained({f, i})) {
          next_level.push_back(g);
        } else {
          g->info() = level;
          queue.push_back(g);
        }
      }
    }
    for (auto g : next_level) {
      if (g->info() == -1) {
        g->info() = level + 1;
        queue.push_back(g);
      }
    }
    next_level.clear();
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() % 2 != 1) continue;
    std::array<VH, 3> t;
    for (int i = 0; i < 3; ++i) t[i] = VH(f->vertex(i)->info() - 1);
    out.push_back(t);
  }
  // A new edge the mesh has outside the region would be shared by three faces.
  for (const auto& t : out) {
    for (int i = 0; i < 3; ++i) {
      const HH h = mesh.find_halfedge(t[i], t[(i + 1) % 3]);
      if (!h.is_valid()) continue;
      if (!in_region(mesh.face_handle(h)) && !in_region(mesh.opposite_face_handle(h))) {
        out.clear();
        return out;
      }
    }
  }
  return out;
}

/// Ear clipping of the planar polygon `poly` (counter-clockwise seen along `normal`), each ear
/// the one whose smallest angle is largest, none whose new edge the mesh already has. Appends
/// the triangles to `out`; false when no such triangulation was found.
bool ear_clip(const TriMesh& mesh, std::vector<VH> poly, const Point& normal, double eps,
              std::vector<std::array<VH, 3>>& out) {
  auto p = [&](VH v) { return mesh.point(v); };
  // Twice the signed area of (a, b, c) along the normal, against the scale of its edges.
  auto convex = [&](const Point& a, const Point& b, const Point& c) {
    const double area = OpenMesh::dot(OpenMesh::cross(b - a, c - a), normal);
    const double longest = std::max({(b - a).sqrnorm(), (c - b).sqrnorm(), (a - c).sqrnorm()});
    return area > 1e-9 * longest;
  };
  auto inside = [&](const Point& a, const Point& b, const Point& c, const Point& q) {
    auto side = [&](const Point& u, const Point& v) {
      return OpenMesh::dot(OpenMesh::cross(v - u, q - u), normal) / std::max((v - u).norm(), eps);
    };
    return side(a, b) >= -eps && side(b, c) >= -eps && side(c, a) >= -eps;
  };
  while (poly.size() > 3) {
    const std::size_t n = poly.size();
    std::size_t best = n;
    double best_score = -1.0;
    for (std::size_t j = 0; j < n; ++j) {
      const VH a = poly[(j + n - 1) % n], b = poly[j], c = poly[(j + 1) % n];
      if (!convex(p(a), p(b), p(c))) continue;
      if (mesh.find_halfedge(a, c).is_valid()) continue;
      bool empty = true;
      for (std::size_t k = 0; k < n && empty; ++k) {
        const VH q = poly[k];
        if (q != a && q != b && q != c) empty = !inside(p(a), p(b), p(c), p(q));
      }
      if (!empty) continue;
      const double score = min_angle(p(a), p(b), p(c));
      if (score > best_score) {
        best_score = score;
        best = j;
      }
    }
    if (best == n) return false;
    out.push_back({poly[(best + n - 1) % n], poly[best], poly[(best + 1) % n]});
    poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(best));
  }
  if (!convex(p(poly[0]), p(poly[1]), p(poly[2]))) return false;
  out.push_back({poly[0], poly[1], poly[2]});
  return true;
}

/// The triangles that replace vertex v (removable: one planar region around it, or two along a
/// straight crease), each with its region: its ring's sectors, each ear-clipped; empty when one
/// cannot be.
std::vector<std::pair<std::array<VH, 3>, int>> vertex_replacement(const TriMesh& mesh,
                                                                  const Regions& r, VH v,
                                                                  double eps) {
  std::vector<std::pair<std::array<VH, 3>, int>> out;
  // The ring, counter-clockwise: faces (v, ring[i], ring[i + 1]), with their regions.
  std::vector<VH> ring;
  std::vector<int> region;
  const HH h0 = mesh.halfedge_handle(v);
  for (HH h = h0;;) {
    ring.push_back(mesh.to_vertex_handle(h));
    region.push_back(r.of_face[mesh.face_handle(h).idx()]);
    h = mesh.ccw_rotated_halfedge_handle(h);
    if (h == h0 || ring.size() > 64) break;
  }
  const std::size_t k = ring.size();
  if (k < 3 || k > 64) return out;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j) {
      if (ring[i] == ring[j]) return out;  // not a disc
    }
  }
  // Sectors start where the region changes between consecutive faces.
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < k; ++i) {
    if (region[i] != region[(i + k - 1) % k]) starts.push_back(i);
  }
  const bool whole = starts.empty();
  if (whole) starts.push_back(0);
  std::vector<std::array<VH, 3>> tris;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    const std::size_t from = starts[s];
    const std::size_t to =
        whole ? from + k - 1 : (s + 1 < starts.size() ? starts[s + 1] : starts[0] + k);
    std::vector<VH> poly;
    for (std::size_t i = from; i <= to; ++i) poly.push_back(ring[i % k]);
    tris.clear();
    if (!ear_clip(mesh, poly, r.normal[region[from]], eps, tris)) {
      out.clear();
      return out;
    }
    for (const auto& t : tris) out.push_back({t, region[from]});
  }
  return out;
}

/// Removes removable vertices one at a time where that makes no triangle around them worse
/// (Quality), in index order, until none goes. Returns how many went.
template <class FacesRight>
std::size_t merge_vertices(TriMesh& mesh, Regions& r, double eps, const FacesRight& faces_right) {
  std::size_t removed = 0;
  for (int pass = 0; pass < 16; ++pass) {
    std::size_t now = 0;
    for (auto v : mesh.vertices()) {
      if (mesh.status(v).deleted() || !removable(mesh, r, v, eps)) continue;
      const auto tris = vertex_replacement(mesh, r, v, eps);
      if (tris.empty()) continue;
      Quality before, after;
      for (auto f : mesh.vf_range(v)) before.add(mesh, f);
      bool flat = true;
      for (const auto& [t, id] : tris) {
        after.add(mesh, t);
        flat = flat && faces_right(t, r.normal[id]);
      }
      if (!flat || !after.no_worse_than(before)) continue;
      mesh.delete_vertex(v, false);
      for (const auto& [t, id] : tris) {
        const FH f = mesh.add_face(t[0], t[1], t[2]);
        if (!f.is_valid()) continue;  // not expected: ear_clip refused existing edges
        if (r.of_face.size() <= static_cast<std::size_t>(f.idx()))
          r.of_face.resize(f.idx() + 1, -1);
        r.of_face[f.idx()] = id;
      }
      ++now;
    }
    removed += now;
    if (now == 0) break;
  }
  return removed;
}

}  // namespace

std::size_t merge_flat(TriMesh& mesh, OpenMesh::VPropHandleT<std::array<Point, 2>> normal,
                       const ExactNormal& exact, double min_cos) {
  // A new face must face as the surface does at its centroid: a plane of the offset need not be
  // the offset all over the polygon its vertices bound (the pipe at -5%: one sheet of a wall
  // about 2|r| thick, where the other sheet's site is nearer; a face there faced into the
  // offset).
  const double least_cos = std::max(min_cos, 0.0);
  auto faces_right = [&](const std::array<VH, 3>& t, const Point& n) {
    const Point &a = mesh.point(t[0]), &b = mesh.point(t[1]), &c = mesh.point(t[2]);
    if (tilted(a, b, c, n)) return false;
    if (!exact) return true;
    const Point m = (a + b + c) / 3.0;
    voronoi::Vec3 g;
    if (!exact(voronoi::Vec3(m[0], m[1], m[2]), g)) return false;
    return g.x() * n[0] + g.y() * n[1] + g.z() * n[2] > least_cos;
  };
  if (mesh.n_faces() == 0) return 0;
  mesh.garbage_collection();
  Eigen::AlignedBox3d box;
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    box.extend(voronoi::Vec3(p[0], p[1], p[2]));
  }
  // Offset vertices are exact to about 1e-11 L: points of one plane are within this of it.
  const double eps = 1e-10 * box.diagonal().norm();
  const Regions r = planar_regions(mesh, normal, eps);
  std::vector<char> gone(mesh.n_vertices(), 0);
  for (auto v : mesh.vertices()) gone[v.idx()] = removable(mesh, r, v, eps);
  // Regions with a vertex to remove, re-triangulated until every one is accepted: a region
  // whose triangles would be worse (Quality) or face wrong (faces_right), or that cannot be
  // made, keeps its faces, and its vertices stay (a crease vertex for both sides).
  const std::size_t nr = r.faces.size();
  std::vector<std::vector<std::array<VH, 3>>> made(nr);
  std::vector<char> wanted(nr, 0), kept(nr, 0);
  for (auto v : mesh.vertices()) {
    if (!gone[v.idx()]) continue;
    for (auto f : mesh.vf_range(v)) wanted[r.of_face[f.idx()]] = 1;
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t id = 0; id < nr; ++id) {
      if (!wanted[id] || kept[id]) continue;
      made[id] = retriangulate(mesh, r, static_cast<int>(id), gone);
      Quality before, after;
      for (FH f : r.faces[id]) before.add(mesh, f);
      bool flat = true;
      for (const auto& t : made[id]) {
        after.add(mesh, t);
        flat = flat && faces_right(t, r.normal[id]);
      }
      if (!made[id].empty() && flat && after.no_worse_than(before)) continue;
      kept[id] = 1;
      made[id].clear();
      for (FH f : r.faces[id]) {
        for (auto v : mesh.fv_range(f)) {
          if (!gone[v.idx()]) continue;
          gone[v.idx()] = 0;  // and every region around it again
          for (auto g : mesh.vf_range(v)) {
            const int other = r.of_face[g.idx()];
            if (other != static_cast<int>(id) && wanted[other] && !kept[other]) changed = true;
          }
        }
      }
    }
  }
  // Commit: every old face of the accepted regions goes, then the new ones come (on a copy's
  // back: a failed face restores it).
  const TriMesh before = mesh;
  std::size_t removed = 0;
  for (std::size_t id = 0; id < nr; ++id) {
    if (!wanted[id] || kept[id]) continue;
    for (FH f : r.faces[id]) mesh.delete_face(f, false);
  }
  for (auto v : mesh.vertices()) {
    if (gone[v.idx()] && !mesh.status(v).deleted()) {
      mesh.delete_vertex(v, false);
      ++removed;
    }
  }
  for (std::size_t id = 0; id < nr; ++id) {
    for (const auto& t : made[id]) {
      if (!mesh.add_face(t[0], t[1], t[2]).is_valid()) {
        mesh = before;  // not expected: the holes are discs and annuli the regions bounded
        return 0;
      }
    }
  }
  mesh.garbage_collection();
  // Then vertex by vertex where a whole region would have been worse.
  Regions after = planar_regions(mesh, normal, eps);
  removed += merge_vertices(mesh, after, eps, faces_right);
  mesh.garbage_collection();
  return removed;
}

}  // namespace medial::detail
