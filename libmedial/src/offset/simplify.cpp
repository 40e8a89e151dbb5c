// The offset's simplification: half-edge collapses that keep every remaining vertex exact
// (docs/offset.md, "Simplification").
#include <OpenMesh/Tools/Decimater/CollapseInfoT.hh>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

#include "offset/mesh_stages.h"
#include "offset/pieces.h"

namespace medial::detail {

namespace {

/// A min-heap of collapse candidates (squared length, vertex, halfedge), at most one per
/// halfedge, which can be updated or removed in place.
class Candidates {
 public:
  struct Entry {
    float length;
    int vertex;
    int halfedge;
    bool operator<(const Entry& o) const {
      if (length != o.length) return length < o.length;
      return vertex != o.vertex ? vertex < o.vertex : halfedge < o.halfedge;
    }
  };
  explicit Candidates(std::size_t halfedges) : at_(halfedges, -1) {}
  bool empty() const { return heap_.empty(); }
  /// Inserts e, or moves its halfedge's entry to e.
  void set(const Entry& e) {
    int i = at_[e.halfedge];
    if (i < 0) {
      i = static_cast<int>(heap_.size());
      heap_.push_back(e);
    } else {
      const Entry old = heap_[i];
      if (!(old < e) && !(e < old)) return;
      heap_[i] = e;
      if (old < e) return down(i);
    }
    up(i);
  }
  /// Removes the entry of `halfedge` when `vertex` holds it.
  void erase(int halfedge, int vertex) {
    const int i = at_[halfedge];
    if (i < 0 || heap_[i].vertex != vertex) return;
    at_[halfedge] = -1;
    const Entry last = heap_.back();
    heap_.pop_back();
    if (i == static_cast<int>(heap_.size())) return;
    heap_[i] = last;
    at_[last.halfedge] = i;
    up(i);
    down(at_[last.halfedge]);
  }
  Entry pop() {
    const Entry top = heap_.front();
    erase(top.halfedge, top.vertex);
    return top;
  }

 private:
  void place(int i, const Entry& e) {
    heap_[i] = e;
    at_[e.halfedge] = i;
  }
  void up(int i) {
    const Entry e = heap_[i];
    while (i > 0) {
      const int p = (i - 1) / 2;
      if (!(e < heap_[p])) break;
      place(i, heap_[p]);
      i = p;
    }
    place(i, e);
  }
  void down(int i) {
    const Entry e = heap_[i];
    const int n = static_cast<int>(heap_.size());
    for (;;) {
      int c = 2 * i + 1;
      if (c >= n) break;
      if (c + 1 < n && heap_[c + 1] < heap_[c]) ++c;
      if (!(heap_[c] < e)) break;
      place(i, heap_[c]);
      i = c;
    }
    place(i, e);
  }
  std::vector<Entry> heap_;
  std::vector<int> at_;  ///< halfedge -> its entry's index, -1 when none
};

/// The offset's simplification: greedy half-edge collapses, shortest first; every kept vertex
/// keeps its exact position. Every vertex lies exactly on the offset and knows the offset's
/// exact normals there (two at a crease point, one per side; zero where unknown: a junction).
/// A collapse v0 -> v1 is legal when, after it:
/// (1) v0 and every vertex removed before from the faces around v0 (kept per face with its
///     normals, as OpenMesh's ModHausdorffT keeps points) lie within `deviation` of a new face
///     that is within acos(`min_cos`) of an exact normal there;
/// (2) every new face is within that angle of an exact normal at its corners, does not turn
///     over and is not a sliver (exact predicates see a sliver cross its neighbours). With (1)
///     the offset is then a graph of bounded slope over the face through points within
///     `deviation` of it, so the face stays close to it between the points too; (1) alone let
///     faces bridge curved parts (fandisk +1% at 0.5 tolerance: face samples 7.8 tolerances
///     off);
/// (3) v0 is not a sharp crease point, unless it is a plain point of one (two neighbours on
///     the same crease), v1 is its neighbour on it, and v0 is within `deviation` of the new
///     crease edge: creases lose vertices only along themselves.
/// With `min_cos` = -1 and a round-off `deviation` only flat regions merge.
class Simplifier {
 public:
  using Mesh = TriMesh;
  using Point = OpenMesh::Vec3d;
  using Normals = std::array<Point, 2>;
  using CollapseInfo = OpenMesh::Decimater::CollapseInfoT<TriMesh>;
  Simplifier(TriMesh& mesh, double deviation, double min_cos,
             OpenMesh::VPropHandleT<std::uint64_t> feature, OpenMesh::VPropHandleT<Normals> normal,
             const SideNormal& side)
      : mesh_(mesh),
        deviation_(deviation),
        min_cos_(min_cos),
        feature_(feature),
        normal_(normal),
        side_(side) {
    mesh_.add_property(points_);
  }
  ~Simplifier() { mesh_.remove_property(points_); }
  Simplifier(const Simplifier&) = delete;
  Simplifier& operator=(const Simplifier&) = delete;

  /// Collapses until no legal collapse is left, shortest first. Every outgoing halfedge of a
  /// vertex is a candidate in a heap ordered by (squared length, vertex, halfedge); a candidate
  /// is judged (priority(), then OpenMesh's topological test) only when it reaches the top, and
  /// a collapse re-queues every candidate of the vertices whose faces or points it changed (the
  /// one-ring of the removed vertex). A candidate judged illegal waits for such a change.
  /// Judging at the top, not when queued, skips the candidates a shorter legal one makes moot
  /// (fandisk +1%: the same mesh in half the time of keeping each vertex's best judged).
  /// The heap holds one entry per halfedge, updated in place (a lazy heap of stale entries
  /// grew to millions, and its sifting was most of the simplification's time).
  void run() {
    Mesh& m = mesh_;
    Candidates heap(m.n_halfedges());
    // The halfedges each vertex holds candidates for (its outgoing ones when last queued).
    std::vector<std::vector<int>> held(m.n_vertices());
    auto drop_all = [&](Mesh::VertexHandle v) {
      for (int h : held[v.idx()]) heap.erase(h, v.idx());
      held[v.idx()].clear();
    };
    std::vector<int> before;
    auto queue = [&](Mesh::VertexHandle v) {
      if (m.status(v).deleted() || m.status(v).locked()) return drop_all(v);
      before.swap(held[v.idx()]);
      auto& now = held[v.idx()];
      now.clear();
      const Point p0 = m.point(v);
      for (auto h : m.voh_range(v)) {
        const auto length = static_cast<float>((m.point(m.to_vertex_handle(h)) - p0).sqrnorm());
        heap.set({length, v.idx(), h.idx()});
        now.push_back(h.idx());
      }
      for (int h : before) {  // no longer outgoing: removed or moved by a collapse
        if (std::find(now.begin(), now.end(), h) == now.end()) heap.erase(h, v.idx());
      }
    };
    for (auto v : m.vertices()) queue(v);
    std::vector<Mesh::VertexHandle> support;
    while (!heap.empty()) {
      const Candidates::Entry e = heap.pop();
      const CollapseInfo ci(m, Mesh::HalfedgeHandle(e.halfedge));
      if (priority(ci) < 0.0f || !topology_ok(ci)) continue;
      support.clear();
      for (auto w : m.vv_range(ci.v0)) support.push_back(w);
      preprocess(ci);
      m.collapse(ci.v0v1);
      postprocess();
      drop_all(ci.v0);
      for (auto w : support) queue(w);
    }
  }

 private:
  /// OpenMesh's decimater's topological test (BaseDecimaterT::is_collapse_legal).
  bool topology_ok(const CollapseInfo& ci) {
    Mesh& m = mesh_;  // is_collapse_ok tags vertices
    if (m.status(ci.v0).locked() || !m.is_collapse_ok(ci.v0v1)) return false;
    if (ci.vl.is_valid() && ci.vr.is_valid() && m.find_halfedge(ci.vl, ci.vr).is_valid() &&
        m.valence(ci.vl) == 3 && m.valence(ci.vr) == 3) {
      return false;
    }
    if (m.is_boundary(ci.v0) && (!m.is_boundary(ci.v1) || (ci.vl.is_valid() && ci.vr.is_valid()))) {
      return false;
    }
    return m.cw_rotated_halfedge_handle(m.cw_rotated_halfedge_handle(ci.v0v1)) != ci.v0v1;
  }

  /// The collapse's squared length when it is legal geometrically, else -1.
  float priority(const CollapseInfo& ci) {
    constexpr float kIllegal = -1.0f;
    // No new face thinner than 3% of its longest edge (twice its area over that edge
    // squared). A sliver's normal is arbitrary, and exact predicates see it cross its
    // neighbours (CGAL star inward); at 1e-4 collapses along creases left needles beside
    // them (bracket -1%: 318 faces > 90 deg from the exact normal, 7 in the grid's mesh).
    constexpr double kSliver = 3e-2;
    const Mesh& m = mesh_;
    const std::uint64_t f0 = m.property(feature_, ci.v0);
    if (f0 != 0) {
      if (f0 == kLocked || m.property(feature_, ci.v1) != f0) return kIllegal;
      int on_crease = 0;
      Mesh::VertexHandle other;
      for (auto vh : m.vv_range(ci.v0)) {
        if (m.property(feature_, vh) != f0) continue;
        ++on_crease;
        if (vh != ci.v1) other = vh;
      }
      if (on_crease != 2 || !other.is_valid()) return kIllegal;
      if (voronoi::squared_distance_segment(vec(ci.p0), vec(ci.p1), vec(m.point(other))) >
          deviation_ * deviation_) {
        return kIllegal;
      }
    }
    faces_.clear();
    for (auto fh : m.vf_range(ci.v0)) {
      if (fh == ci.fl || fh == ci.fr) continue;  // these two vanish
      NewFace t;
      Point p[3];
      int k = 0;
      for (auto vh : m.fv_range(fh)) {
        p[k] = m.point(vh);
        t.q[k] = vh == ci.v0 ? ci.p1 : m.point(vh);
        t.v[k] = vh == ci.v0 ? ci.v1.idx() : vh.idx();
        t.n[k++] = m.property(normal_, vh == ci.v0 ? ci.v1 : vh);
      }
      const Point n = OpenMesh::cross(p[1] - p[0], p[2] - p[0]);
      t.normal = OpenMesh::cross(t.q[1] - t.q[0], t.q[2] - t.q[0]);
      const double len = n.norm(), lenq = t.normal.norm();
      if (len == 0.0 || OpenMesh::dot(t.normal, n) <= 1e-3 * lenq * len) {
        return kIllegal;
      }
      const double longest = std::max(
          {(t.q[1] - t.q[0]).sqrnorm(), (t.q[2] - t.q[1]).sqrnorm(), (t.q[0] - t.q[2]).sqrnorm()});
      if (lenq <= kSliver * longest) return kIllegal;
      t.normal /= lenq;
      for (const Normals& nv : t.n) {
        if (!follows(t.normal, nv)) return kIllegal;
      }
      if (!side_follows(t)) return kIllegal;
      t.fh = fh;
      faces_.push_back(t);
    }
    if (folds(ci)) return kIllegal;
    // The points: each is tried on its own face first (where it mostly stays).
    int home = 0;
    for (auto fh : m.vf_range(ci.v0)) {
      const bool vanishes = fh == ci.fl || fh == ci.fr;
      for (const Sample& x : m.property(points_, fh)) {
        if (place(x, vanishes ? -1 : home) < 0) return kIllegal;
      }
      home += !vanishes;
    }
    if (place({ci.p0, m.property(normal_, ci.v0)}, -1) < 0) return kIllegal;
    return static_cast<float>((ci.p1 - ci.p0).sqrnorm());
  }

  /// The points of v0's faces (and v0) are re-placed on the faces that change (v0's, but the
  /// two that vanish): only the faces of vertices looked at again after it.
  void preprocess(const CollapseInfo& ci) {
    Mesh& m = mesh_;
    moving_.clear();
    changed_.clear();
    int home = 0;
    for (auto fh : m.vf_range(ci.v0)) {
      const bool vanishes = fh == ci.fl || fh == ci.fr;
      auto& pts = m.property(points_, fh);
      for (const Sample& x : pts) moving_.push_back({x, vanishes ? -1 : home});
      pts.clear();
      if (!vanishes) {
        changed_.push_back(fh);
        ++home;
      }
    }
    moving_.push_back({{ci.p0, m.property(normal_, ci.v0)}, -1});
  }

  void postprocess() {
    Mesh& m = mesh_;
    if (changed_.empty()) return;
    faces_.clear();
    for (auto fh : changed_) {
      NewFace t;
      int k = 0;
      for (auto vh : m.fv_range(fh)) t.q[k++] = m.point(vh);
      t.normal = OpenMesh::cross(t.q[1] - t.q[0], t.q[2] - t.q[0]);
      const double len = t.normal.norm();
      if (len > 0.0) t.normal /= len;
      t.fh = fh;
      faces_.push_back(t);
    }
    for (const auto& [x, home] : moving_) {
      int at = place(x, home);
      if (at < 0) {  // not expected (collapse_priority placed it); keep it on the nearest
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < faces_.size(); ++i) {
          const double e = sq_distance(x.p, faces_[i].q);
          if (e < best) {
            best = e;
            at = static_cast<int>(i);
          }
        }
      }
      m.property(points_, faces_[at].fh).push_back(x);
    }
  }

 private:
  struct Sample {
    Point p;    ///< a removed vertex
    Normals n;  ///< the offset's exact normals there
  };
  /// True when a new face and a face it shares an edge with after the collapse lie back to
  /// back (unit normals within 5 deg of opposite): on a knife-edge crease (an inward offset
  /// where the part is about 2|r| thick) the two sheets meet at almost 180 deg, both normals
  /// are exact at the crease points, and a face of one sheet stretched over a sliver of the
  /// other made them overlap (fandisk -5%: 33 self-intersecting pairs).
  bool folds(const CollapseInfo& ci) {
    const Mesh& m = mesh_;
    constexpr double kBackToBack = -0.9961946980917455;  // -cos(5 deg)
    around_.clear();
    auto add = [&](Mesh::FaceHandle fh) {
      if (!fh.is_valid() || fh == ci.fl || fh == ci.fr) return;
      Nearby f;
      Point q[3];
      int k = 0;
      for (auto vh : m.fv_range(fh)) {
        q[k] = m.point(vh);
        f.v[k++] = vh.idx();
      }
      f.normal = OpenMesh::cross(q[1] - q[0], q[2] - q[0]);
      const double len = f.normal.norm();
      if (len == 0.0) return;
      f.normal /= len;
      around_.push_back(f);
    };
    for (auto fh : m.vf_range(ci.v1)) add(fh);
    for (auto fh : m.vf_range(ci.v0)) {
      if (fh == ci.fl || fh == ci.fr) continue;
      for (auto h : m.fh_range(fh)) {
        if (m.from_vertex_handle(h) != ci.v0 && m.to_vertex_handle(h) != ci.v0) {
          add(m.opposite_face_handle(h));
        }
      }
    }
    auto shares_edge = [](const std::array<int, 3>& a, const std::array<int, 3>& b) {
      int n = 0;
      for (int x : a) n += (x == b[0]) + (x == b[1]) + (x == b[2]);
      return n == 2;
    };
    for (std::size_t i = 0; i < faces_.size(); ++i) {
      for (std::size_t j = i + 1; j < faces_.size(); ++j) {
        if (shares_edge(faces_[i].v, faces_[j].v) &&
            OpenMesh::dot(faces_[i].normal, faces_[j].normal) < kBackToBack) {
          return true;
        }
      }
      for (const Nearby& f : around_) {
        if (shares_edge(faces_[i].v, f.v) &&
            OpenMesh::dot(faces_[i].normal, f.normal) < kBackToBack) {
          return true;
        }
      }
    }
    return false;
  }

  struct Nearby {
    std::array<int, 3> v;
    Point normal;  ///< unit
  };
  struct NewFace {
    std::array<int, 3> v;  ///< vertex indices after the collapse
    std::array<Point, 3> q;
    std::array<Normals, 3> n;
    Point normal;  ///< unit
    Mesh::FaceHandle fh;
  };
  /// The first face of faces_ (`home` first) within the deviation of x whose normal follows
  /// x's; -1 when none.
  int place(const Sample& x, int home) const {
    const double limit = deviation_ * deviation_;
    auto fits = [&](const NewFace& t) {
      // The plane's distance first; when x projects into the face that is its distance.
      const double h = OpenMesh::dot(t.normal, x.p - t.q[0]);
      if (std::abs(h) > deviation_ || !follows(t.normal, x.n)) return false;
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k) {
        const Point e = t.q[(k + 1) % 3] - t.q[k];
        inside = OpenMesh::dot(OpenMesh::cross(e, x.p - t.q[k]), t.normal) >= 0.0;
      }
      return inside || sq_distance(x.p, t.q) <= limit;
    };
    if (home >= 0 && fits(faces_[home])) return home;
    for (std::size_t i = 0; i < faces_.size(); ++i) {
      if (static_cast<int>(i) != home && fits(faces_[i])) return static_cast<int>(i);
    }
    return -1;
  }
  static Vec3 vec(const Point& p) { return Vec3(p[0], p[1], p[2]); }
  static double sq_distance(const Point& x, const std::array<Point, 3>& t) {
    return voronoi::closest_on_triangle(vec(x), vec(t[0]), vec(t[1]), vec(t[2])).sq_distance;
  }
  /// The face's unit normal is within the allowed angle of an exact normal (or they are unknown).
  bool follows(const Point& face_normal, const Normals& n) const {
    return n[0].sqrnorm() == 0.0 || OpenMesh::dot(face_normal, n[0]) >= min_cos_ ||
           OpenMesh::dot(face_normal, n[1]) >= min_cos_;
  }
  /// A new face with at most one smooth corner (the others sharp crease points or junctions)
  /// lies along a crease: a crease point's two normals allow every turn about the crease, so
  /// they do not tell the face's side (bracket -1%: faces of three crease points, or two and a
  /// smooth point, at 90 deg to the exact normal at their centroids, within the deviation). The
  /// side is where its centroid is: the nearest of the corners' crease sites there, whose exact
  /// normal the face must follow (`side_`). True for every other face.
  bool side_follows(const NewFace& t) const {
    std::uint32_t candidates[6];
    int n = 0, smooth = 0;
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t f = mesh_.property(feature_, Mesh::VertexHandle(t.v[k]));
      if (f == 0) ++smooth;
      if (f == 0 || f == kLocked) continue;
      candidates[n++] = static_cast<std::uint32_t>(f >> 32);
      candidates[n++] = static_cast<std::uint32_t>(f & 0xFFFFFFFFu);
    }
    if (smooth > 1) return true;
    if (n == 0) return smooth > 0;  // junctions only: no side known
    const Vec3 c = (vec(t.q[0]) + vec(t.q[1]) + vec(t.q[2])) / 3.0;
    Vec3 g;
    if (!side_(c, std::span<const std::uint32_t>(candidates, n), g)) return false;
    return OpenMesh::dot(t.normal, Point(g.x(), g.y(), g.z())) >= min_cos_;
  }

  Mesh& mesh_;
  const double deviation_;
  const double min_cos_;
  OpenMesh::VPropHandleT<std::uint64_t> feature_;
  OpenMesh::VPropHandleT<Normals> normal_;
  const SideNormal& side_;
  OpenMesh::FPropHandleT<std::vector<Sample>> points_;
  std::vector<NewFace> faces_;
  std::vector<Nearby> around_;
  std::vector<std::pair<Sample, int>> moving_;  ///< points of a collapse and their home face
  std::vector<Mesh::FaceHandle> changed_;
};

}  // namespace

/// Simplifies the offset mesh (every remaining vertex keeps its exact position): removed
/// vertices within `deviation` of the result, sharp creases kept (Simplifier).
void simplify(TriMesh& mesh, double deviation, double min_cos,
              OpenMesh::VPropHandleT<std::uint64_t> feature,
              OpenMesh::VPropHandleT<std::array<OpenMesh::Vec3d, 2>> normal, const SideNormal& side,
              const ExactNormal& exact, const std::vector<char>& frozen) {
  if (mesh.n_faces() == 0) return;
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_halfedge_status();
  mesh.request_face_status();
  for (auto vh : mesh.vertices()) {
    const bool keep = vh.idx() < static_cast<int>(frozen.size()) && frozen[vh.idx()];
    if (keep || mesh.property(feature, vh) == kLocked) mesh.status(vh).set_locked(true);
  }
  Simplifier(mesh, deviation, min_cos, feature, normal, side).run();
  merge_flat(mesh, normal, exact, min_cos);
  mesh.garbage_collection();
  mesh.release_face_status();
  mesh.release_halfedge_status();
  mesh.release_edge_status();
  mesh.release_vertex_status();
}

}  // namespace medial::detail
