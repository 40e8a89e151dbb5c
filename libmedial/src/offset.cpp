// Offsets on the labeled tetrahedral grid (docs/offset.md). One mechanism for every case: the
// offset is the zero set of f = s d - r (s the side of the solid, +1 for a tube), polygonized
// leaf by leaf like marching tetrahedra, with the polygon's boundary split on each tet face where
// two non-incident sites take over (a crease) and the polygon triangulated around its crease
// points. Every point is a function of its element (edge, face) alone, so neighbouring leaves
// agree and the mesh is welded by element keys: watertight and the same for any thread count.
#include "medial/offset.h"

#include <tbb/parallel_for.h>
#include <OpenMesh/Core/System/omstream.hh>
#include <OpenMesh/Tools/Decimater/CollapseInfoT.hh>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <span>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "voronoi/defects.h"
#include "voronoi/orient.h"
#include "voronoi/polygonize.h"
#include "voronoi/root_finding.h"
#include "voronoi/solid_union.h"
#include "voronoi/tet_grid.h"
#include "voronoi/threads.h"
#include "voronoi/winding_number.h"

namespace medial {

using voronoi::Corner;
using voronoi::CornerKey;
using voronoi::Error;
using voronoi::SiteCandidate;
using voronoi::SiteId;
using voronoi::SiteKind;
using voronoi::SiteSet;
using voronoi::Status;
using voronoi::Vec3;

namespace {

/// A vertex of a (sub)tetrahedron: a grid corner, id (key, key), or the split point of the grid
/// edge (a, b), id (a, b) with a < b (docs/offset.md: double crossings). Never equal.
struct Vert {
  Vec3 x = Vec3::Zero();
  std::uint64_t id[2] = {0, 0};
  double f = 0.0;  ///< s d - r
  int side = 1;    ///< -1 inside the solid
  SiteId site = voronoi::kNoSite;
};
bool vert_less(const Vert& a, const Vert& b) {
  return std::tie(a.id[0], a.id[1]) < std::tie(b.id[0], b.id[1]);
}

/// Global key of an output point: a tet edge (two vertex ids), a tet face with a site pair
/// (three vertex ids, two sites), a leaf's sub-tet (cell index, sub-tet path), or a grid edge's
/// split point (kind 4, its two corner keys).
struct Key {
  std::uint64_t k[6] = {0, 0, 0, 0, 0, 0};
  std::uint32_t s[2] = {0, 0};
  std::uint8_t kind = 0;
  bool operator==(const Key& o) const {
    return kind == o.kind && std::equal(k, k + 6, o.k) && s[0] == o.s[0] && s[1] == o.s[1];
  }
};
bool key_less(const Key& a, const Key& b) {
  return std::tie(a.kind, a.k[0], a.k[1], a.k[2], a.k[3], a.k[4], a.k[5], a.s[0], a.s[1]) <
         std::tie(b.kind, b.k[0], b.k[1], b.k[2], b.k[3], b.k[4], b.k[5], b.s[0], b.s[1]);
}
struct KeyHash {
  std::size_t operator()(const Key& x) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull * (x.kind + 1);
    auto mix = [&](std::uint64_t v) { h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2); };
    for (std::uint64_t v : x.k) mix(v);
    mix(std::uint64_t(x.s[0]) << 32 | x.s[1]);
    return static_cast<std::size_t>(h);
  }
};

/// A point of a leaf's offset polygon.
struct Item {
  Key key;
  Vec3 x = Vec3::Zero();
  SiteId site = voronoi::kNoSite;  ///< nearest site (a root's; the smaller of a face point's)
  SiteId label[2] = {voronoi::kNoSite, voronoi::kNoSite};  ///< the crease pair, if any
  bool crease = false;                                     ///< on two non-incident sites' sheet
  bool exact = true;
};
/// A map from keys to values each a function of its key alone, shared by threads: lookups and
/// inserts under one of 64 locks (by hash); a value computed twice by racing threads is the
/// same, the first stays.
template <class V>
class SharedMap {
 public:
  bool find(const Key& k, V& out) const {
    const std::size_t h = KeyHash{}(k);
    const Shard& s = shards_[h % kShards];
    std::shared_lock lock(s.mutex);
    auto it = s.map.find(k);
    if (it == s.map.end()) return false;
    out = it->second;
    return true;
  }
  void put(const Key& k, const V& v) {
    const std::size_t h = KeyHash{}(k);
    Shard& s = shards_[h % kShards];
    std::unique_lock lock(s.mutex);
    s.map.emplace(k, v);
  }

 private:
  static constexpr std::size_t kShards = 64;
  struct Shard {
    mutable std::shared_mutex mutex;
    std::unordered_map<Key, V, KeyHash> map;
  };
  std::array<Shard, kShards> shards_;
};
using ItemMap = SharedMap<Item>;

struct BlockOutput {
  std::vector<Item> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::uint64_t surface = 0, crease = 0, fallback = 0;
};

double elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// What every leaf needs: the sites, the crease relation, the target and the side test.
class Context {
 public:
  Context(const SiteSet& sites, const voronoi::PairFilter& creases, double r, bool tube,
          voronoi::SignMethod method, const voronoi::WindingNumber* wn, bool wn_integer, double L)
      : sites(sites),
        creases(creases),
        r(r),
        R(std::abs(r)),
        tube(tube),
        method(method),
        wn(wn),
        wn_integer(wn_integer),
        tol(1e-11 * L),
        snap(1e-10 * L) {}

  const SiteSet& sites;
  const voronoi::PairFilter& creases;
  const double r, R;
  const bool tube;
  const voronoi::SignMethod method;
  const voronoi::WindingNumber* wn;
  /// The winding number is an integer off the surface (closed, consistently oriented input),
  /// so it is constant along any segment that misses the surface.
  const bool wn_integer;
  const double tol;   ///< residual of an accepted solve
  const double snap;  ///< a crease point this close to a root is that root

  /// Side of x (-1 inside the solid), given its nearest site.
  int side(const Vec3& x, SiteId site, const Vec3& closest, double sq) const {
    if (tube || sq == 0.0) return 1;
    if (method == voronoi::SignMethod::kPseudonormal) {
      return (x - closest).dot(sites.pseudonormal(site)) >= 0.0 ? 1 : -1;
    }
    return wn->inside(x) ? -1 : 1;
  }
  int side(const Corner& c) const { return side(c.position, c.site, c.closest, c.sq_distance); }
  /// The same, where points of known side may answer first: when the balls around x and a
  /// point v, radii their distances to the input, cover the segment (|x - v| < d(x) + d(v)),
  /// the segment misses the input, and the winding number of a closed, consistently oriented
  /// input (an integer off the surface) is constant along it, so the answer is the exact one.
  /// Other inputs' winding numbers may cross 1/2 off the surface: there the nearby corner's side
  /// could differ from x's and differ between the cells that share x, so x is always asked.
  /// Only with the winding number (a pseudonormal costs less than this test).
  int side(const Vec3& x, SiteId site, const Vec3& closest, double sq,
           std::span<const Vert> known) const {
    if (wn != nullptr && wn_integer && !tube && sq > 0.0) {
      const double d = std::sqrt(sq);
      for (const Vert& v : known) {
        if ((x - v.x).norm() + tol < d + v.side * (v.f + r)) return v.side;
      }
    }
    return side(x, site, closest, sq);
  }

  bool crease_pair(SiteId a, SiteId b) const {
    return a != b && a != voronoi::kNoSite && b != voronoi::kNoSite && creases.keep(a, b);
  }
};

/// The offset polygon of one tetrahedron (a leaf, or a piece of a leaf split at double
/// crossings) and its triangulation.
class Leaf {
 public:
  /// `v`: the tet's vertices; `cell`, `sub`: the leaf and the piece (for the centre's key).
  Leaf(const Context& cx, const voronoi::CellView& view, const std::array<Vert, 4>& v,
       std::uint64_t cell, std::uint64_t sub)
      : cx_(cx), view_(view), v_(v), cell_(cell), sub_(sub), hint_(v[0].site) {
    for (int i = 0; i < 4; ++i) {
      s_[i] = v[i].side;
      f_[i] = v[i].f;
    }
  }

  /// Builds the polygon; false when the offset does not cross the leaf.
  bool build(ItemMap& cache) {
    int neg = 0;
    for (int i = 0; i < 4; ++i) neg += f_[i] < 0.0;
    if (neg == 0 || neg == 4) return false;
    touching_ = s_[0] != s_[1] || s_[0] != s_[2] || s_[0] != s_[3];
    // Crossing edges in cyclic order (consecutive ones share a tet face).
    std::array<std::array<int, 2>, 4> cyc;
    int m = 0;
    if (neg == 1 || neg == 3) {
      int i = 0;
      while ((f_[i] < 0.0) == (neg == 3)) ++i;  // the corner on its own side
      for (int j = 0; j < 4; ++j) {
        if (j != i) cyc[m++] = {i, j};
      }
    } else {
      int a[2], b[2], na = 0, nb = 0;
      for (int i = 0; i < 4; ++i) (f_[i] < 0.0 ? a[na++] : b[nb++]) = i;
      cyc = {{{a[0], b[0]}, {a[0], b[1]}, {a[1], b[1]}, {a[1], b[0]}}};
      m = 4;
    }
    // Orientation from the midpoint polygon (never degenerate): normal towards f > 0.
    Vec3 n = Vec3::Zero(), dir = Vec3::Zero();
    std::array<Vec3, 4> mid;
    for (int e = 0; e < m; ++e) mid[e] = 0.5 * (pos(cyc[e][0]) + pos(cyc[e][1]));
    for (int e = 0; e < m; ++e) n += (mid[e] - mid[0]).cross(mid[(e + 1) % m] - mid[0]);
    for (int i = 0; i < 4; ++i) dir += (f_[i] < 0.0 ? -1.0 / neg : 1.0 / (4 - neg)) * pos(i);
    if (n.dot(dir) < 0.0) std::reverse(cyc.begin(), cyc.begin() + m);

    std::array<Item, 4> roots;
    for (int e = 0; e < m; ++e) roots[e] = root(cyc[e][0], cyc[e][1], cache);
    // Each boundary segment (roots e, e + 1) lies on one tet face; where the two roots' labels
    // form a crease pair, the crease crosses that face: insert its point, or mark the root it
    // coincides with.
    std::array<std::vector<Item>, 4> between;
    for (int e = 0; e < m; ++e) {
      const int e1 = (e + 1) % m;
      Item& p = roots[e];
      Item& q = roots[e1];
      if (!cx_.crease_pair(p.site, q.site)) continue;
      int corner[3], nc = 0;
      for (int c : {cyc[e][0], cyc[e][1], cyc[e1][0], cyc[e1][1]}) {
        if (std::find(corner, corner + nc, c) == corner + nc) corner[nc++] = c;
      }
      // Solved in the order of the root keys, so both leaves of the face get the same chain.
      std::vector<Item> chain;
      const bool forward = key_less(p.key, q.key);
      const Item& lo = forward ? p : q;
      const Item& hi = forward ? q : p;
      if (!face_chain(corner, lo.site, lo.x, hi.site, hi.x, 2, cache, chain)) {
        fallback_ = true;  // the crease is cut on this face (counted)
      }
      if (!forward) std::reverse(chain.begin(), chain.end());
      for (const Item& fp : chain) {
        if ((fp.x - p.x).norm() <= cx_.snap) {
          mark_crease(p, fp);
        } else if ((fp.x - q.x).norm() <= cx_.snap) {
          mark_crease(q, fp);
        } else {
          between[e].push_back(fp);
        }
      }
    }
    for (int e = 0; e < m; ++e) {
      const int e1 = (e + 1) % m;
      items_.push_back(roots[e]);
      faces_.push_back(static_cast<std::uint8_t>(0xF & ~(1 << cyc[e][0]) & ~(1 << cyc[e][1])));
      // The face of roots e and e + 1 is the one opposite the corner neither edge has.
      int opposite = 0;
      for (int k = 0; k < 4; ++k) {
        if (k != cyc[e][0] && k != cyc[e][1] && k != cyc[e1][0] && k != cyc[e1][1]) opposite = k;
      }
      for (const Item& fp : between[e]) {
        items_.push_back(fp);
        faces_.push_back(static_cast<std::uint8_t>(1 << opposite));
      }
    }
    return true;
  }

  /// Triangles over the polygon's items (indices into items()), oriented like the polygon.
  /// Candidates, in order: for 3+ crease points that pair up by site pair, the polygon split
  /// along the pairs' chords (chord_split); around the crease points (a fan from the one, or
  /// the crease segment splitting the polygon); a fan from a point inside the tet (the offset's
  /// corner d_A = d_B = d_C = |r| when three sites meet, else the offset's point on the distance
  /// gradient through the centroid; first when the polygon has 3+ crease points), fans from each
  /// polygon point. The first without faults is taken, else the one with fewest: a triangle in a
  /// tet face (a fin in the face's plane, which the leaf across the face may build too: a fold
  /// or an edge with three faces; it happens when a face carries a crease chain A -> M -> B),
  /// then a fold: in crease or fallback cells a triangle whose normal is more than 90 degrees
  /// from the exact offset normal at its centroid, elsewhere from the one at a corner
  /// (turned_at_corners), then an inexact centre.
  void triangulate(std::vector<std::array<int, 3>>& out) {
    const int n = static_cast<int>(items_.size());
    std::vector<int> creases;
    for (int i = 0; i < n; ++i) {
      if (items_[i].crease) creases.push_back(i);
    }
    const bool check_normals = !creases.empty() || fallback_ || touching_;
    Item c;
    bool have_centre = false;
    auto point = [&](int i) -> const Vec3& { return i < n ? items_[i].x : c.x; };
    auto faults = [&](const std::vector<std::array<int, 3>>& tris) {
      long flat = 0, folds = 0;
      for (const auto& t : tris) {
        if (t[0] < n && t[1] < n && t[2] < n && (faces_[t[0]] & faces_[t[1]] & faces_[t[2]]) != 0) {
          ++flat;
        }
        const Vec3 &p = point(t[0]), &q = point(t[1]), &r = point(t[2]);
        if (!check_normals) {
          folds += turned_at_corners(t, (q - p).cross(r - p));
          continue;
        }
        const Vec3 m = (p + q + r) / 3.0;
        const SiteCandidate near = nearest(m);
        const int side = touching_ ? cx_.side(m, near.site, near.point, near.sq, v_) : s_[0];
        if ((q - p).cross(r - p).dot(side * (m - near.point)) <= 0.0) ++folds;
      }
      return flat * 1000000 + folds * 2;
    };
    std::vector<std::array<int, 3>> best, cand;
    long best_faults = std::numeric_limits<long>::max();
    bool best_centre = false;
    auto fan = [&](int apex, int from, int count) {  // apex, items from+1 .. from+count
      for (int k = 0; k + 1 < count; ++k) {
        cand.push_back({apex, (from + 1 + k) % n, (from + 2 + k) % n});
      }
    };
    // Scores the candidate; true when it is taken (no faults).
    auto offer = [&](bool centre_fan) {
      long f = faults(cand);
      if (centre_fan && !c.exact) f += 1;
      if (f < best_faults) {
        best_faults = f;
        best.swap(cand);
        best_centre = centre_fan;
      }
      cand.clear();
      return best_faults == 0;
    };
    auto centre_fan = [&]() {
      if (!have_centre) {
        c = centre(creases);
        have_centre = true;
      }
      for (int i = 0; i < n; ++i) cand.push_back({n, i, (i + 1) % n});
      return offer(true);
    };
    bool done = false;
    if (creases.size() >= 3 && chord_split(creases, cand)) done = offer(false);
    if (!done && creases.size() <= 1) {
      const int apex = creases.empty() ? 0 : creases[0];
      fan(apex, apex, n - 1);
      done = offer(false);
    } else if (!done && creases.size() == 2) {
      const int a = creases[0], b = creases[1];
      fan(a, a, b - a);        // a, a+1, ..., b
      fan(b, b, n - (b - a));  // b, b+1, ..., a (wrapping)
      done = offer(false);
    }
    if (!done) done = centre_fan();
    for (int apex = 0; apex < n && !done && n > 3; ++apex) {
      fan(apex, apex, n - 1);
      done = offer(false);
    }
    if (best_centre) {
      items_.push_back(c);
      faces_.push_back(0);
      if (!c.exact) fallback_ = true;
    }
    if (best_faults > 0) fallback_ = true;
    folds_ = (best_faults % 1000000) / 2 > 0;
    out.insert(out.end(), best.begin(), best.end());
  }

  /// In a leaf without creases, fallbacks or input (one side), whether the triangle over polygon
  /// points t (normal n) is turned over against the exact offset normal at one of its corners,
  /// s (x - closest point of x's site): cheaper than a nearest query at its centroid, and enough
  /// where the offset is smooth (flange +1%: a quad on a cylinder with a corner almost on its
  /// diagonal, fanned across it, gave a triangle 112 deg from the normal at its centroid).
  bool turned_at_corners(const std::array<int, 3>& t, const Vec3& n) const {
    for (int i : t) {
      if (i >= static_cast<int>(items_.size())) continue;  // the centre (not yet an item)
      const Item& it = items_[i];
      if (it.site == voronoi::kNoSite) continue;
      if (n.dot(s_[0] * (it.x - cx_.sites.closest_point(it.site, it.x))) <= 0.0) return true;
    }
    return false;
  }

  /// When the crease points come in pairs of the same two sites (parallel creases through the
  /// tet, as on a faceted cylinder) whose chords do not cross: the polygon split along every
  /// chord, each piece fanned from a chord end. False otherwise.
  bool chord_split(const std::vector<int>& creases, std::vector<std::array<int, 3>>& out) const {
    const int n = static_cast<int>(items_.size());
    std::vector<std::array<int, 2>> chords;
    std::vector<char> used(creases.size(), 0);
    for (std::size_t a = 0; a < creases.size(); ++a) {
      if (used[a]) continue;
      const Item& p = items_[creases[a]];
      int match = -1, count = 0;
      for (std::size_t b = a + 1; b < creases.size(); ++b) {
        const Item& q = items_[creases[b]];
        if (std::minmax(p.label[0], p.label[1]) == std::minmax(q.label[0], q.label[1])) {
          match = static_cast<int>(b);
          ++count;
        }
      }
      if (count != 1) return false;
      used[a] = used[match] = 1;
      chords.push_back({creases[a], creases[match]});  // creases are in polygon order
    }
    for (const auto& c : chords) {
      if (c[1] - c[0] == 1 || c[1] - c[0] == n - 1) return false;  // a polygon edge
      for (const auto& d : chords) {
        if (c[0] < d[0] && d[0] < c[1] && c[1] < d[1]) return false;  // crossing chords
      }
    }
    // Pieces: split recursively along the chords inside each piece.
    std::vector<std::vector<int>> pieces{std::vector<int>(n)};
    for (int i = 0; i < n; ++i) pieces[0][i] = i;
    for (const auto& c : chords) {
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        std::vector<int>& P = pieces[k];
        const auto i = std::find(P.begin(), P.end(), c[0]);
        const auto j = std::find(P.begin(), P.end(), c[1]);
        if (i == P.end() || j == P.end()) continue;
        std::vector<int> first(i, j + 1), second(j, P.end());
        second.insert(second.end(), P.begin(), i + 1);
        P = std::move(first);
        pieces.push_back(std::move(second));
        break;
      }
    }
    for (const auto& P : pieces) {
      for (std::size_t k = 1; k + 1 < P.size(); ++k) out.push_back({P[0], P[k], P[k + 1]});
    }
    return true;
  }

  const std::vector<Item>& items() const { return items_; }
  bool crease() const {
    for (const Item& it : items_) {
      if (it.crease) return true;
    }
    return false;
  }
  bool fallback() const { return fallback_ || touching_; }
  /// The triangulation taken has a triangle turned over against the exact offset normal.
  bool folds() const { return folds_; }

 private:
  const Vec3& pos(int i) const { return v_[i].x; }

  /// f = s d - r at x, where the edge's corners have sides si, sj.
  double f_at(const Vec3& x, int si, int sj, SiteCandidate* out = nullptr) const {
    const SiteCandidate best = nearest(x);
    if (out) *out = best;
    const int s = si == sj ? si : cx_.side(x, best.site, best.point, best.sq, v_);
    return s * std::sqrt(best.sq) - cx_.r;
  }

  /// The root of f on edge (i, j): Illinois regula falsi from the lower-key corner, a function
  /// of the edge alone. Kept off the corners by 1e-10 of the edge, so no two points coincide.
  Item root(int i, int j, ItemMap& cache) const {
    if (vert_less(v_[j], v_[i])) std::swap(i, j);
    Item it;
    it.key.kind = 1;
    it.key.k[0] = v_[i].id[0];
    it.key.k[1] = v_[i].id[1];
    it.key.k[2] = v_[j].id[0];
    it.key.k[3] = v_[j].id[1];
    if (Item hit; cache.find(it.key, hit)) return hit;
    const Vec3 p = pos(i), q = pos(j);
    const double sign0 = f_[i] < 0.0 ? 1.0 : -1.0;  // orient so f < 0 at t = 0
    double t =
        voronoi::illinois([&](double u) { return sign0 * f_at(p + u * (q - p), s_[i], s_[j]); },
                          sign0 * f_[i], sign0 * f_[j], 1e-3 * cx_.tol);
    t = std::clamp(t, 1e-10, 1.0 - 1e-10);
    it.x = p + t * (q - p);
    SiteCandidate best;
    f_at(it.x, s_[i], s_[j], &best);
    it.site = best.site;
    cache.put(it.key, it);
    return it;
  }

  /// A root that is also a crease point (the face's crease point coincides with it).
  static void mark_crease(Item& root, const Item& face_point) {
    root.crease = true;
    root.label[0] = face_point.label[0];
    root.label[1] = face_point.label[1];
  }

  /// Distance to the affine carrier of s (its point, line or plane) and its gradient: smooth,
  /// and the same for every face of a flat facet (whose plane is the real site).
  double dist(SiteId s, const Vec3& x, Vec3* grad) const {
    const voronoi::Site& site = cx_.sites.site(s);
    const Vec3& a = cx_.sites.point(site.v[0]);
    Vec3 v = x - a;
    if (site.kind == SiteKind::kEdge) {
      const Vec3 u = (cx_.sites.point(site.v[1]) - a).normalized();
      v -= v.dot(u) * u;
    } else if (site.kind == SiteKind::kFace) {
      const Vec3 n =
          (cx_.sites.point(site.v[1]) - a).cross(cx_.sites.point(site.v[2]) - a).normalized();
      v = v.dot(n) * n;
    }
    const double d = v.norm();
    if (grad) *grad = d > 0.0 ? Vec3(v / d) : Vec3::Zero();
    return d;
  }

  /// Newton with backtracking on d_g[k] = R (k < K) over x = o + E u.
  template <int K>
  bool newton(const std::array<SiteId, K>& g, const Vec3& o, const Eigen::Matrix<double, 3, K>& E,
              Eigen::Matrix<double, K, 1>& u) const {
    using VecK = Eigen::Matrix<double, K, 1>;
    using MatK = Eigen::Matrix<double, K, K>;
    auto eval = [&](const VecK& uu, VecK& F, MatK* J) {
      const Vec3 x = o + E * uu;
      for (int k = 0; k < K; ++k) {
        Vec3 gk;
        F[k] = dist(g[k], x, &gk) - cx_.R;
        if (J) J->row(k) = gk.transpose() * E;
      }
      return F.cwiseAbs().maxCoeff();
    };
    VecK F;
    MatK J;
    double res = eval(u, F, &J);
    for (int it = 0; it < 30 && res > 1e-3 * cx_.tol; ++it) {
      Eigen::FullPivLU<MatK> lu(J);
      if (!lu.isInvertible()) break;
      const VecK step = lu.solve(-F);
      if (!step.allFinite()) break;
      double lambda = 1.0;
      bool moved = false;
      for (int k = 0; k < 10; ++k, lambda *= 0.5) {
        const VecK un = u + lambda * step;
        VecK Fn;
        if (eval(un, Fn, nullptr) < res) {
          u = un;
          moved = true;
          break;
        }
      }
      if (!moved) break;
      if (u.minCoeff() < -1.0 || u.sum() > 2.0) break;  // far outside the element
      res = eval(u, F, &J);
    }
    return res <= cx_.tol;
  }

  /// x lies on the offset: its exact distance to the input (through the leaf's sound label
  /// set) is R.
  bool on_offset(const Vec3& x) const {
    const SiteCandidate best = nearest(x);
    return best.site != voronoi::kNoSite && std::abs(std::sqrt(best.sq) - cx_.R) <= cx_.tol;
  }

  /// Site s itself (not only its carrier plane or line) is at distance R from x: the closure
  /// distance of s, or for a face in a flat facet of any face of that facet. A function of
  /// s and x alone (no label set), so both leaves of a face agree.
  bool attains(SiteId s, const Vec3& x) const {
    const voronoi::Carriers& carriers = cx_.creases.carriers();
    auto at_r = [&](SiteId t) {
      return std::abs(std::sqrt(cx_.sites.squared_distance(t, x)) - cx_.R) <= cx_.tol;
    };
    if (cx_.sites.kind(s) != SiteKind::kFace || !carriers.in_facet(s)) return at_r(s);
    const std::uint32_t facet = carriers.carrier(s) & ~voronoi::Carriers::kFacetBit;
    for (SiteId t : carriers.facet_faces(facet)) {
      if (at_r(t)) return true;
    }
    return false;
  }

  /// The crease points on the face (corners c) from a point of site a (at xa) to one of site b:
  /// none when a = b or the pair is incident (a smooth junction), the sheet point of a and b,
  /// or, when a third site is nearer there, the chains through the site nearest the midpoint
  /// (depth-limited). False when a crease point could not be solved.
  bool face_chain(const int (&c)[3], SiteId a, const Vec3& xa, SiteId b, const Vec3& xb, int depth,
                  ItemMap& cache, std::vector<Item>& out) const {
    if (!cx_.crease_pair(a, b)) return true;
    const Vec3 m = 0.5 * (xa + xb);
    Item fp;
    if (face_point(c, a, b, m, cache, fp)) {
      out.push_back(fp);
      return true;
    }
    if (depth == 0) return false;
    const SiteId mid = nearest(m).site;
    if (mid == a || mid == b || mid == voronoi::kNoSite) return false;
    const std::size_t first = out.size();
    if (!face_chain(c, a, xa, mid, m, depth - 1, cache, out)) return false;
    const std::size_t second = out.size();
    if (!face_chain(c, mid, m, b, xb, depth - 1, cache, out)) return false;
    // The two halves must meet in mid's region: where the sheets of (a, mid) and (mid, b) cross
    // before the face, mid has no region there and the points come in the wrong order (a fold).
    if (second > first && out.size() > second) {
      const Vec3 junction = 0.5 * (out[second - 1].x + out[second].x);
      if (nearest(junction).site != mid) return false;
    }
    return true;
  }

  /// The point of the face (corners c) on the offset and on the sheet of the roots' labels: a
  /// function of the face, the pair and the two roots (all shared by the face's two leaves).
  bool face_point(const int (&c)[3], SiteId a, SiteId b, const Vec3& start, ItemMap& cache,
                  Item& out) const {
    int o[3] = {c[0], c[1], c[2]};
    std::sort(o, o + 3, [&](int a, int b) { return vert_less(v_[a], v_[b]); });
    const SiteId A = std::min(a, b), B = std::max(a, b);
    out.key.kind = 2;
    for (int k = 0; k < 3; ++k) {
      out.key.k[2 * k] = v_[o[k]].id[0];
      out.key.k[2 * k + 1] = v_[o[k]].id[1];
    }
    out.key.s[0] = A;
    out.key.s[1] = B;
    if (cache.find(out.key, out)) return out.exact;
    const Vec3 origin = pos(o[0]);
    Eigen::Matrix<double, 3, 2> E;
    E.col(0) = pos(o[1]) - origin;
    E.col(1) = pos(o[2]) - origin;
    Eigen::Vector2d u = (E.transpose() * E).ldlt().solve(E.transpose() * (start - origin));
    const bool solved = newton<2>({A, B}, origin, E, u);
    const double slack = 1e-9;
    out.x = origin + E * u;
    // On the offset, and both sites (not just their carriers) at distance R: a crease point of
    // two facets' planes where a third facet lies between them (faceted curved surfaces) is
    // on the offset through that third facet alone, and not a crease of A and B.
    out.exact = solved && u.minCoeff() >= -slack && u.sum() <= 1.0 + slack && on_offset(out.x) &&
                attains(A, out.x) && attains(B, out.x);
    out.crease = true;
    out.site = A;
    out.label[0] = A;
    out.label[1] = B;
    cache.put(out.key, out);
    return out.exact;
  }

  /// A point of the offset inside the tet for a fan over the whole polygon: the offset's corner
  /// d_A = d_B = d_C = R when the polygon shows exactly three sites, else the root of f on the
  /// distance gradient's line through the polygon's centroid (within the tet), else the
  /// centroid itself (inexact, counted).
  Item centre(const std::vector<int>& creases) {
    Item c;
    c.key.kind = 3;
    c.key.k[0] = cell_;
    c.key.k[1] = sub_;
    c.crease = !creases.empty();
    Vec3 g = Vec3::Zero();
    for (const Item& it : items_) g += it.x;
    g /= static_cast<double>(items_.size());
    c.x = g;
    c.exact = false;
    const Vec3 origin = pos(0);
    Eigen::Matrix3d E;
    for (int k = 0; k < 3; ++k) E.col(k) = pos(k + 1) - origin;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(E);
    auto inside = [&](const Eigen::Vector3d& u) {
      return u.minCoeff() >= -1e-9 && u.sum() <= 1.0 + 1e-9;
    };
    std::vector<SiteId> ls;
    for (const Item& it : items_) {
      for (SiteId s : {it.site, it.label[0], it.label[1]}) {
        if (s != voronoi::kNoSite && std::find(ls.begin(), ls.end(), s) == ls.end()) {
          ls.push_back(s);
        }
      }
    }
    // Three pairwise crease sites (a flat facet of several triangles shows several sites,
    // whose carriers coincide: Newton fails on such triples), in site order.
    std::sort(ls.begin(), ls.end());
    const std::size_t nl = std::min<std::size_t>(ls.size(), 6);
    for (std::size_t i = 0; i < nl; ++i) {
      for (std::size_t j = i + 1; j < nl; ++j) {
        if (!cx_.crease_pair(ls[i], ls[j])) continue;
        for (std::size_t k = j + 1; k < nl; ++k) {
          if (!cx_.crease_pair(ls[i], ls[k]) || !cx_.crease_pair(ls[j], ls[k])) continue;
          const std::array<SiteId, 3> trip{ls[i], ls[j], ls[k]};
          Eigen::Vector3d u = lu.solve(g - origin);
          if (newton<3>(trip, origin, E, u) && inside(u) && on_offset(origin + E * u)) {
            c.x = origin + E * u;
            c.exact = true;
            return c;
          }
        }
      }
    }
    // The root of f on a segment a -> b whose ends have opposite signs.
    const int si = s_[0], sj = touching_ ? -s_[0] : s_[0];
    auto solve = [&](const Vec3& a, double fa, const Vec3& b, double fb, Vec3& x) {
      if ((fa < 0.0) == (fb < 0.0)) return false;
      const double sign0 = fa < 0.0 ? 1.0 : -1.0;
      const double t =
          voronoi::illinois([&](double v) { return sign0 * f_at(a + v * (b - a), si, sj); },
                            sign0 * fa, sign0 * fb, 1e-3 * cx_.tol);
      x = a + t * (b - a);
      return std::abs(f_at(x, si, sj)) <= cx_.tol;
    };
    const double fg = f_at(g, si, sj);
    if (std::abs(fg) <= cx_.tol) {
      c.exact = true;
      return c;
    }
    // The line g + t w, w the distance gradient at g, clipped to the tet.
    const SiteCandidate best = nearest(g);
    if (best.site != voronoi::kNoSite && best.sq > 0.0) {
      const Vec3 w = (g - best.point).normalized();
      const Eigen::Vector3d u0 = lu.solve(g - origin), du = lu.solve(w);
      double lo = -std::numeric_limits<double>::infinity();
      double hi = std::numeric_limits<double>::infinity();
      auto clip = [&](double a, double b) {  // a + t b >= 0
        if (b > 0.0) lo = std::max(lo, -a / b);
        if (b < 0.0) hi = std::min(hi, -a / b);
      };
      for (int k = 0; k < 3; ++k) clip(u0[k], du[k]);
      clip(1.0 - u0.sum(), -du.sum());
      if (lo < hi && std::isfinite(lo) && std::isfinite(hi)) {
        // From g towards the end where f has the other sign.
        const Vec3 a = g + lo * w, b = g + hi * w;
        const double fb = f_at(b, si, sj);
        if (solve(g, fg, b, fb, c.x) || solve(g, fg, a, f_at(a, si, sj), c.x)) {
          c.exact = true;
          return c;
        }
      }
    }
    // Else towards the nearest corner on the other side (f is continuous: a root exists).
    int k_best = -1;
    for (int k = 0; k < 4; ++k) {
      if ((f_[k] < 0.0) == (fg < 0.0)) continue;
      if (k_best < 0 || (pos(k) - g).squaredNorm() < (pos(k_best) - g).squaredNorm()) k_best = k;
    }
    if (k_best >= 0 && solve(g, fg, pos(k_best), f_[k_best], c.x)) {
      c.exact = true;
      return c;
    }
    c.x = g;  // inexact
    return c;
  }

  /// The nearest site of x in the leaf's set, the last answer offered first: it only tightens
  /// the search's bound sooner (the answer is the same, SiteSet::nearest_among).
  SiteCandidate nearest(const Vec3& x) const {
    const SiteCandidate best = cx_.sites.nearest_among(view_.labels, x, hint_);
    if (best.site != voronoi::kNoSite) hint_ = best.site;
    return best;
  }

  const Context& cx_;
  voronoi::CellView view_;
  std::array<Vert, 4> v_;
  std::uint64_t cell_, sub_;
  mutable SiteId hint_;  ///< the last nearest site found (nearest())
  int s_[4];
  double f_[4];
  std::vector<Item> items_;
  std::vector<std::uint8_t> faces_;  ///< per item, the tet faces (bit: opposite corner) it is on
  bool touching_ = false;
  bool fallback_ = false;
  bool folds_ = false;
};

/// Points by key and grid edges' split points. Each is a function of its key alone (of the
/// grid edge or face it lies on, not of the leaf asking), so one cache serves every leaf on
/// every thread, through the refinement and the extraction, and gives each the same answer.
struct Caches {
  ItemMap items;
  SharedMap<std::pair<bool, Vert>> splits;
  /// Grid corners' sides by corner key (kind 5), kept only when the winding number decides
  /// sides: a corner is shared by ~20 cells, each asked and culled, and a winding-number query
  /// costs about as much as a leaf's whole polygonization.
  SharedMap<std::int8_t> sides;
};

/// The offset pieces of one leaf: the points and triangles of all its pieces' polygons.
struct LeafMesh {
  std::vector<Item> items;
  std::vector<std::array<int, 3>> tris;
  bool crossed = false, crease = false, fallback = false, folds = false;
};

/// Whether the grid edge (a, b) crosses the offset twice: its corners' f have one sign, their
/// nearest sites A, B are a crease pair, and at the edge's point on the sheet of A and B (equal
/// closure distances: the maximum of min(d_A, d_B) along the edge) f has the other sign. That
/// point is then `p`, a function of the edge alone, so every leaf around the edge splits it
/// alike. This is the tip of a crease wedge poking through the edge (docs/offset.md).
bool split_point(const Context& cx, const voronoi::CellView& view, Vert a, Vert b, Caches& caches,
                 Vert& p) {
  if (vert_less(b, a)) std::swap(a, b);
  Key key;
  key.kind = 4;
  key.k[0] = a.id[0];
  key.k[1] = b.id[0];
  if (std::pair<bool, Vert> hit; caches.splits.find(key, hit)) {
    p = hit.second;
    return hit.first;
  }
  auto at = [&](double t) { return Vec3(a.x + t * (b.x - a.x)); };
  auto dist = [&](SiteId s, const Vec3& x) { return std::sqrt(cx.sites.squared_distance(s, x)); };
  auto gap = [&](double t) {
    const Vec3 x = at(t);
    return dist(a.site, x) - dist(b.site, x);
  };
  bool split = false;
  const Vec3 x0 = at(0.0), x1 = at(1.0);
  const double dA0 = dist(a.site, x0), dB0 = dist(b.site, x0);
  const double dA1 = dist(a.site, x1), dB1 = dist(b.site, x1);
  const double g0 = dA0 - dB0, g1 = dA1 - dB1;  // gap(0), gap(1)
  // Bounds on d along the edge: d >= (d(a) + d(b) - |ab|) / 2 (1-Lipschitz), and d <= min(d_A,
  // d_B), each convex, so below their chords, whose crossing bounds it above. Where the edge
  // misses the input (one side) and f's sign at every distance they allow is the corners',
  // the edge is not split: the same answer without the solve.
  const double lowest = 0.5 * (dA0 + dB1 - (b.x - a.x).norm()) - cx.tol;
  if (g0 < 0.0 && g1 > 0.0 && lowest > 0.0 && a.side == b.side) {
    const double highest = dA0 + g0 / (g0 - g1) * (dA1 - dA0) + cx.tol;
    const double f_lo = a.side > 0 ? lowest - cx.r : -highest - cx.r;
    const double f_hi = a.side > 0 ? highest - cx.r : -lowest - cx.r;
    if (a.f < 0.0 ? f_hi < 0.0 : f_lo > 0.0) {
      caches.splits.put(key, std::make_pair(false, p));
      return false;
    }
  }
  if (g0 < 0.0 && g1 > 0.0) {
    const double t = voronoi::illinois(gap, g0, g1, 1e-3 * cx.tol);
    if (t > 1e-9 && t < 1.0 - 1e-9) {
      p.x = a.x + t * (b.x - a.x);
      const SiteCandidate best = cx.sites.nearest_among(view.labels, p.x, a.site);
      p.id[0] = a.id[0];
      p.id[1] = b.id[0];
      p.site = best.site;
      const Vert ends[2] = {a, b};
      p.side = cx.side(p.x, best.site, best.point, best.sq, ends);
      p.f = p.side * std::sqrt(best.sq) - cx.r;
      split = (p.f < 0.0) != (a.f < 0.0);
    }
  }
  caches.splits.put(key, std::make_pair(split, p));
  return split;
}

/// Polygonizes the piece `v` of a leaf: split at the first of `splits` (from k on) that is one
/// of its edges (the two halves get paths 2 sub, 2 sub + 1), else as one tet.
void polygonize_piece(const Context& cx, const voronoi::CellView& view, std::uint32_t cell,
                      const std::array<Vert, 4>& v, const std::vector<Vert>& splits, std::size_t k,
                      std::uint64_t sub, Caches& caches, LeafMesh& out) {
  for (; k < splits.size(); ++k) {
    int ia = -1, ib = -1;
    for (int m = 0; m < 4; ++m) {
      if (v[m].id[0] != v[m].id[1]) continue;  // a split point
      if (v[m].id[0] == splits[k].id[0]) ia = m;
      if (v[m].id[0] == splits[k].id[1]) ib = m;
    }
    if (ia < 0 || ib < 0) continue;
    std::array<Vert, 4> half = v;
    half[ia] = splits[k];
    polygonize_piece(cx, view, cell, half, splits, k + 1, 2 * sub, caches, out);
    half = v;
    half[ib] = splits[k];
    polygonize_piece(cx, view, cell, half, splits, k + 1, 2 * sub + 1, caches, out);
    return;
  }
  Leaf leaf(cx, view, v, cell, sub);
  if (!leaf.build(caches.items)) return;
  std::vector<std::array<int, 3>> tris;
  leaf.triangulate(tris);
  const int base = static_cast<int>(out.items.size());
  out.items.insert(out.items.end(), leaf.items().begin(), leaf.items().end());
  for (const auto& t : tris) out.tris.push_back({t[0] + base, t[1] + base, t[2] + base});
  out.crossed = true;
  out.crease = out.crease || leaf.crease();
  out.fallback = out.fallback || leaf.fallback();
  out.folds = out.folds || leaf.folds();
}

/// The offset in one leaf (corner sides `sides`): its edges that cross the offset twice are
/// split at their crease tips (in key order, the same in every leaf around an edge), and each
/// piece is polygonized.
void polygonize_leaf(const Context& cx, const voronoi::CellView& view, std::uint32_t cell,
                     const std::array<int, 4>& sides, Caches& caches, LeafMesh& out) {
  std::array<Vert, 4> v;
  for (int i = 0; i < 4; ++i) {
    const Corner& c = *view.corners[i];
    v[i].x = c.position;
    v[i].id[0] = v[i].id[1] = c.key;
    v[i].side = sides[i];
    v[i].f = sides[i] * std::sqrt(c.sq_distance) - cx.r;
    v[i].site = c.site;
  }
  std::vector<Vert> splits;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      Vert p;
      if ((v[i].f < 0.0) == (v[j].f < 0.0) && cx.crease_pair(v[i].site, v[j].site) &&
          split_point(cx, view, v[i], v[j], caches, p)) {
        splits.push_back(p);
      }
    }
  }
  std::sort(splits.begin(), splits.end(), vert_less);
  polygonize_piece(cx, view, cell, v, splits, 0, 1, caches, out);
}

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

/// What the simplification may not blur: 0 for a smooth vertex, else the crease pair (A, B) a
/// sharp crease point lies on (A < B, packed), or kLocked (a crease junction or a crease point
/// whose pair is unknown).
constexpr std::uint64_t kLocked = ~std::uint64_t(0);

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
             const SiteSet& sites, double outward)
      : mesh_(mesh),
        deviation_(deviation),
        min_cos_(min_cos),
        feature_(feature),
        normal_(normal),
        sites_(sites),
        outward_(outward) {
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
  /// normal the face must follow. True for every other face.
  bool side_follows(const NewFace& t) const {
    SiteId candidates[6];
    int n = 0, smooth = 0;
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t f = mesh_.property(feature_, Mesh::VertexHandle(t.v[k]));
      if (f == 0) ++smooth;
      if (f == 0 || f == kLocked) continue;
      candidates[n++] = static_cast<SiteId>(f >> 32);
      candidates[n++] = static_cast<SiteId>(f & 0xFFFFFFFFu);
    }
    if (smooth > 1) return true;
    if (n == 0) return smooth > 0;  // junctions only: no side known
    const Vec3 c = (vec(t.q[0]) + vec(t.q[1]) + vec(t.q[2])) / 3.0;
    SiteId best = candidates[0];
    double best_sq = sites_.squared_distance(best, c);
    for (int k = 1; k < n; ++k) {
      const double sq = sites_.squared_distance(candidates[k], c);
      if (voronoi::label_less(sq, sites_.kind(candidates[k]), candidates[k], best_sq,
                              sites_.kind(best), best)) {
        best = candidates[k];
        best_sq = sq;
      }
    }
    if (!(best_sq > 0.0)) return false;
    const Vec3 g = outward_ * (c - sites_.closest_point(best, c)).normalized();
    return OpenMesh::dot(t.normal, Point(g.x(), g.y(), g.z())) >= min_cos_;
  }

  Mesh& mesh_;
  const double deviation_;
  const double min_cos_;
  OpenMesh::VPropHandleT<std::uint64_t> feature_;
  OpenMesh::VPropHandleT<Normals> normal_;
  const SiteSet& sites_;
  const double outward_;  ///< -1 when the offset solid's outside is towards the input
  OpenMesh::FPropHandleT<std::vector<Sample>> points_;
  std::vector<NewFace> faces_;
  std::vector<Nearby> around_;
  std::vector<std::pair<Sample, int>> moving_;  ///< points of a collapse and their home face
  std::vector<Mesh::FaceHandle> changed_;
};

/// Simplifies the offset mesh (every remaining vertex keeps its exact position): removed
/// vertices within `deviation` of the result, sharp creases kept (Simplifier).
void simplify(TriMesh& mesh, double deviation, double min_cos,
              OpenMesh::VPropHandleT<std::uint64_t> feature,
              OpenMesh::VPropHandleT<std::array<OpenMesh::Vec3d, 2>> normal, const SiteSet& sites,
              double outward, const std::vector<char>& frozen) {
  if (mesh.n_faces() == 0) return;
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_halfedge_status();
  mesh.request_face_status();
  for (auto vh : mesh.vertices()) {
    const bool keep = vh.idx() < static_cast<int>(frozen.size()) && frozen[vh.idx()];
    if (keep || mesh.property(feature, vh) == kLocked) mesh.status(vh).set_locked(true);
  }
  Simplifier(mesh, deviation, min_cos, feature, normal, sites, outward).run();
  mesh.garbage_collection();
  mesh.release_face_status();
  mesh.release_halfedge_status();
  mesh.release_edge_status();
  mesh.release_vertex_status();
}

/// The exact validity check of an offset mesh (closed, manifold, oriented, no self-intersection),
/// keeping up to `max_pairs` intersecting triangle pairs (face indices).
voronoi::MeshCheck check_mesh(const TriMesh& mesh, std::size_t max_pairs) {
  std::vector<Vec3> V;
  std::vector<voronoi::Tri> T;
  V.reserve(mesh.n_vertices());
  T.reserve(mesh.n_faces());
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    V.emplace_back(p[0], p[1], p[2]);
  }
  for (auto f : mesh.faces()) {
    voronoi::Tri t{};
    int k = 0;
    for (auto fv : mesh.fv_range(f)) t[k++] = static_cast<std::uint32_t>(fv.idx());
    T.push_back(t);
  }
  return voronoi::check_closed_mesh(V, T, max_pairs);
}

/// Marks the vertices of `mesh` inside any of `boxes`: a sweep along x over boxes sorted by
/// their lower x.
void mark_inside(const TriMesh& mesh, std::vector<Eigen::AlignedBox3d> boxes,
                 std::vector<char>& marked) {
  std::sort(boxes.begin(), boxes.end(),
            [](const auto& a, const auto& b) { return a.min().x() < b.min().x(); });
  std::vector<std::pair<double, int>> order;  // vertices by x
  order.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) order.push_back({mesh.point(v)[0], v.idx()});
  std::sort(order.begin(), order.end());
  marked.resize(mesh.n_vertices(), 0);
  std::vector<const Eigen::AlignedBox3d*> active;
  std::size_t next = 0;
  for (const auto& [x, i] : order) {
    while (next < boxes.size() && boxes[next].min().x() <= x) active.push_back(&boxes[next++]);
    std::erase_if(active, [x](const Eigen::AlignedBox3d* b) { return b->max().x() < x; });
    const auto& p = mesh.point(TriMesh::VertexHandle(i));
    for (const Eigen::AlignedBox3d* b : active) {
      if (b->contains(Vec3(p[0], p[1], p[2]))) {
        marked[i] = 1;
        break;
      }
    }
  }
}

/// Several objects are one union: where closed solids overlap, their surfaces inside each
/// other are no part of it, and distances must not see them (an inward offset would wrap
/// them). The union's boundary replaces them, unless the options keep the input as given.
voronoi::SolidUnionResult merge_overlapping(const voronoi::Scene& input,
                                            const OffsetOptions& options) {
  return options.merge_overlapping ? voronoi::solid_union(input) : voronoi::SolidUnionResult{};
}

}  // namespace

OffsetResult offset(const voronoi::Scene& input, double distance, const OffsetOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  OffsetResult result;
  auto fail = [&](const std::string& message) {
    result.error.status = Status::kInvalidArgument;
    result.error.message = message;
    return std::move(result);
  };
  if (!std::isfinite(distance) || distance == 0.0) {
    return fail("the offset distance must be a finite non-zero number");
  }
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    return fail("the tolerance must be a finite number > 0 (relative to L)");
  }
  if (options.resolution < 1 || options.max_depth < 0 || options.max_depth > 60) {
    return fail("resolution must be >= 1 and max_depth in [0, 60]");
  }
  if (input.triangles.empty()) return fail("the scene has no triangles");
  // Closed solids whose faces are not all oriented alike are oriented first: their winding
  // numbers are no inside indicator, and oriented they take the exact pseudonormal path.
  const voronoi::OrientResult oriented = voronoi::orient_solids(input);
  const voronoi::Scene& given = oriented.flipped_triangles > 0 ? oriented.scene : input;
  result.stats.reoriented_objects = oriented.reoriented_objects;
  result.stats.flipped_triangles = oriented.flipped_triangles;
  const voronoi::SolidUnionResult merged = merge_overlapping(given, options);
  if (!merged.error.ok()) {
    result.error = merged.error;
    return result;
  }
  const voronoi::Scene& scene = merged.merged_objects > 0 ? merged.scene : given;
  result.stats.merged_objects = merged.merged_objects;
  const double L = scene.diagonal();
  const SiteSet sites(scene);
  voronoi::DefectOptions dopt;
  const voronoi::DefectReport defects = voronoi::analyze_defects(scene, sites, dopt);
  const bool tube = !defects.scene.closed();
  if (tube && distance < 0.0) {
    return fail("an inward offset needs a closed solid; the input has " +
                std::to_string(defects.scene.boundary_edges) + " boundary and " +
                std::to_string(defects.scene.non_manifold_edges) + " non-manifold edges");
  }
  std::unique_ptr<voronoi::WindingNumber> wn;
  if (!tube && defects.sign_method == voronoi::SignMethod::kWindingNumber) {
    wn = std::make_unique<voronoi::WindingNumber>(sites);
  }
  const voronoi::PairFilter creases(sites, voronoi::VoronoiFilter::kNonIncident, nullptr,
                                    options.facet_angle_tolerance);
  const bool wn_integer = defects.scene.closed() && defects.scene.consistently_oriented();
  const Context cx(sites, creases, distance, tube, defects.sign_method, wn.get(), wn_integer, L);
  result.stats.tube = tube;

  // Refinement: only cells the iso-surface |d| = R may cross (the bounds below) and on the
  // offset's side, while their triangles are farther than `grid_share` tolerances from the
  // offset or the offset enters them between their corners (docs/offset.md, Refinement).
  const double R = cx.R;
  const double tol_abs = options.tolerance * L;
  voronoi::TetGridOptions g;
  Eigen::AlignedBox3d box = scene.bbox();
  const double pad = 0.05 * L + (distance > 0.0 ? R : 0.0);
  // Different, "irrational" margins per axis: CAD parts put faces, creases and bisector planes
  // (x = y) at round coordinates, and a lattice aligned with them would put tet edges and faces
  // exactly on a crease (collinear crease points, zero-area triangles).
  box.min() -=
      pad * Vec3(1.0 + 0.1 * 0.6180339887, 1.0 + 0.1 * 0.4142135624, 1.0 + 0.1 * 0.7320508076);
  box.max() += Vec3::Constant(pad);
  g.domain = box;
  g.base_cubes = options.resolution;
  g.max_depth = options.max_depth;
  g.threads = options.threads;
  // The leaves' sets serve exact nearest queries only: filtering them once per halving of the
  // cell size (not per bisection) gives the same nearest sites for fewer filters (fandisk and
  // armadillo +1%: the same output byte for byte, grid time -10 to -20%).
  g.label_every = 3;
  // Bounds on d over a cell (diameter D). Lower: d is 1-Lipschitz. Upper: also, and for any
  // site s, d <= d_s and d_s (distance to a convex set) is convex, so its maximum over the tet
  // is at a corner: d <= max_i d_s(x_i), taken for the corners' nearest sites. Near the input
  // this is what lets a cell larger than R that straddles one face go unrefined.
  // When R < lower already (the cell is beyond the offset), the upper bound is not needed by
  // any caller and is left at the Lipschitz one.
  auto bounds = [&sites, R](const voronoi::CellView& v, double& lower, double& upper, double& D) {
    D = 0.0;
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        D = std::max(D, (v.corners[i]->position - v.corners[j]->position).norm());
      }
    }
    lower = -1.0;
    upper = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 4; ++i) {
      const double d = std::sqrt(v.corners[i]->sq_distance);
      lower = std::max(lower, d - D);
      upper = std::min(upper, d + D);
    }
    if (R < lower) return;
    for (int i = 0; i < 4; ++i) {
      const SiteId s = v.corners[i]->site;
      if (s == voronoi::kNoSite) continue;
      double sq = v.corners[i]->sq_distance;
      for (int j = 0; j < 4 && sq < upper * upper; ++j) {
        if (j != i) sq = std::max(sq, sites.squared_distance(s, v.corners[j]->position));
      }
      upper = std::min(upper, std::sqrt(sq));
    }
  };
  const double grid_share = 0.4;  // of the tolerance, for the grid's triangles
  Caches caches;                  // shared by the refinement and the extraction
  // A cell that holds none of the offset, from its corners alone: the grid gives it no label
  // set, the refinement and the extraction skip it.
  auto holds_none = [&](const voronoi::CellView& v, double lower, double upper, double D,
                        const std::array<int, 4>& sides) {
    if (R < lower || R > upper) return true;
    if (tube) return false;
    if (lower <= 0.0) {
      // The signed distance sd is 1-Lipschitz too, and the offset is sd = r: a cell that
      // straddles the input with its corners inside deep enough (outward) or outside far
      // enough (inward) holds none of it.
      double s_lower = -std::numeric_limits<double>::infinity();
      double s_upper = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 4; ++i) {
        const double sd = sides[i] * std::sqrt(v.corners[i]->sq_distance);
        s_lower = std::max(s_lower, sd - D);
        s_upper = std::min(s_upper, sd + D);
      }
      return distance < s_lower || distance > s_upper;
    }
    return sides[0] * distance < 0.0;  // the other side (a leaf that misses the input has one)
  };
  const bool cache_sides = wn != nullptr;
  auto corner_side = [&](const voronoi::Corner& c) {
    if (!cache_sides) return cx.side(c);
    Key key;
    key.kind = 5;
    key.k[0] = c.key;
    std::int8_t side;
    if (!caches.sides.find(key, side)) {
      side = static_cast<std::int8_t>(cx.side(c));
      caches.sides.put(key, side);
    }
    return static_cast<int>(side);
  };
  auto corner_sides = [&](const voronoi::CellView& v) {
    std::array<int, 4> sides;
    for (int k = 0; k < 4; ++k) sides[k] = corner_side(*v.corners[k]);
    return sides;
  };
  g.cull = [&](const voronoi::CellView& v) {
    double lower, upper, D;
    bounds(v, lower, upper, D);
    if (R < lower || R > upper) return true;  // before the sides, which may cost more
    return holds_none(v, lower, upper, D, corner_sides(v));
  };
  g.refine = [&](const voronoi::CellView& v) {
    double lower, upper, D;
    bounds(v, lower, upper, D);
    const std::array<int, 4> sides = corner_sides(v);
    if (holds_none(v, lower, upper, D, sides)) return false;  // a root cell
    const bool touching = lower <= 0.0;                       // may touch the input surface
    if (touching && tube) return true;
    // f = s d - r at a point of the leaf, exactly (the leaf's set holds its nearest site).
    std::array<Vert, 4> known;
    for (int k = 0; k < 4 && touching && cache_sides; ++k) {  // read with winding numbers only
      known[k].x = v.corners[k]->position;
      known[k].side = sides[k];
      known[k].f = sides[k] * std::sqrt(v.corners[k]->sq_distance) - cx.r;
    }
    auto f_at = [&](const Vec3& x, SiteId hint = voronoi::kNoSite) {
      const SiteCandidate b = sites.nearest_among(v.labels, x, hint);
      const int s = touching ? cx.side(x, b.site, b.point, b.sq, known) : sides[0];
      return s * std::sqrt(b.sq) - cx.r;
    };
    LeafMesh lm;
    polygonize_leaf(cx, v, 0, sides, caches, lm);
    if (!lm.crossed) {
      // The offset may still enter the leaf between its corners: refine when f changes sign
      // at an edge midpoint or the centroid.
      const bool neg = sides[0] * std::sqrt(v.corners[0]->sq_distance) - cx.r < 0.0;
      // Whether f at x has the other sign than the corners': from bounds on d alone when they
      // fix it (d <= d_s for the corners' sites s, d >= d_i - |x - x_i|; a leaf that does not
      // touch the input has one side), else exactly. The same answer either way.
      auto flips = [&](const Vec3& x, SiteId hint) {
        if (!touching) {
          double lo = 0.0, hi = std::numeric_limits<double>::infinity();
          for (const voronoi::Corner* k : v.corners) {
            lo = std::max(lo, std::sqrt(k->sq_distance) - (x - k->position).norm());
            if (k->site != voronoi::kNoSite) {
              hi = std::min(hi, std::sqrt(sites.squared_distance(k->site, x)));
            }
          }
          const double f_lo = sides[0] > 0 ? lo - cx.r : -hi - cx.r;
          const double f_hi = sides[0] > 0 ? hi - cx.r : -lo - cx.r;
          if (f_hi < -cx.tol) return !neg;  // f < 0 at x
          if (f_lo > cx.tol) return neg;    // f > 0 at x
        }
        return (f_at(x, hint) < 0.0) != neg;
      };
      Vec3 c = Vec3::Zero();
      for (int i = 0; i < 4; ++i) {
        c += 0.25 * v.corners[i]->position;
        for (int j = i + 1; j < 4; ++j) {
          if (flips(0.5 * (v.corners[i]->position + v.corners[j]->position), v.corners[i]->site)) {
            return true;
          }
        }
      }
      return flips(c, v.corners[0]->site);
    }
    // A triangle turned over against the exact offset normal at its centroid (a fold the
    // leaf's triangulation could not avoid, in crease and fallback cells): refined while the
    // leaf's longest edge exceeds 0.1 tolerances, smaller folds stay (docs/offset.md).
    if (lm.folds && D > 0.1 * tol_abs) return true;
    // The pieces' error: f at each triangle's centroid and edge midpoints, within `grid_share`
    // of the tolerance (the simplification may use `simplify_share` more).
    // An edge two triangles share is sampled once (the answer is whether any sample is off).
    std::vector<std::pair<int, int>> sampled;
    for (const auto& t : lm.tris) {
      const SiteId hint = lm.items[t[0]].site;
      const Vec3& a = lm.items[t[0]].x;
      const Vec3& b = lm.items[t[1]].x;
      const Vec3& c = lm.items[t[2]].x;
      if (std::abs(f_at((a + b + c) / 3.0, hint)) > grid_share * tol_abs) return true;
      for (int k = 0; k < 3; ++k) {
        const std::pair<int, int> e = std::minmax(t[k], t[(k + 1) % 3]);
        if (std::find(sampled.begin(), sampled.end(), e) != sampled.end()) continue;
        sampled.push_back(e);
        const Vec3 m = 0.5 * (lm.items[e.first].x + lm.items[e.second].x);
        if (std::abs(f_at(m, hint)) > grid_share * tol_abs) return true;
      }
    }
    return false;
  };
  const voronoi::TetGrid grid(sites, g);
  result.stats.seconds_grid = elapsed(t0);

  const auto t1 = std::chrono::steady_clock::now();
  // Sides of the corners of the leaves the offset may cross.
  const auto leaves = grid.leaves();
  std::vector<std::int8_t> side(grid.corners().size(), 0);
  std::vector<std::uint8_t> wanted(grid.corners().size(), 0);
  for (std::uint32_t l : leaves) {
    double lower, upper, D;
    const voronoi::CellView v = grid.view(l);
    if (!v.cell.labeled) continue;  // culled
    bounds(v, lower, upper, D);
    if (R < lower || R > upper) continue;  // a root cell
    for (std::uint32_t c : v.cell.corner) wanted[c] = 1;
  }
  voronoi::run_with_threads(options.threads, [&] {
    tbb::parallel_for(std::size_t(0), side.size(), [&](std::size_t c) {
      if (wanted[c]) side[c] = static_cast<std::int8_t>(corner_side(grid.corners()[c]));
    });
  });

  constexpr std::size_t kBlock = 512;
  const std::size_t nblocks = (leaves.size() + kBlock - 1) / kBlock;
  std::vector<BlockOutput> blocks(nblocks);
  voronoi::run_with_threads(options.threads, [&] {
    tbb::parallel_for(std::size_t(0), nblocks, [&](std::size_t bi) {
      BlockOutput& out = blocks[bi];
      std::unordered_map<Key, std::uint32_t, KeyHash> local;
      LeafMesh lm;
      const std::size_t end = std::min(leaves.size(), (bi + 1) * kBlock);
      for (std::size_t li = bi * kBlock; li < end; ++li) {
        const std::uint32_t l = leaves[li];
        const voronoi::CellView v = grid.view(l);
        bool wanted_leaf = v.cell.labeled;
        for (std::uint32_t c : v.cell.corner) wanted_leaf = wanted_leaf && wanted[c];
        if (!wanted_leaf) continue;
        std::array<int, 4> sides;
        for (int k = 0; k < 4; ++k) sides[k] = side[v.cell.corner[k]];
        lm.items.clear();
        lm.tris.clear();
        lm.crossed = lm.crease = lm.fallback = lm.folds = false;
        polygonize_leaf(cx, v, l, sides, caches, lm);
        if (!lm.crossed) continue;
        ++out.surface;
        out.crease += lm.crease;
        out.fallback += lm.fallback;
        const auto& items = lm.items;
        for (const auto& t : lm.tris) {
          const Key& a = items[t[0]].key;
          const Key& b = items[t[1]].key;
          const Key& c = items[t[2]].key;
          if (a == b || b == c || a == c) continue;
          std::array<std::uint32_t, 3> T;
          for (int k = 0; k < 3; ++k) {
            const Item& it = items[t[k]];
            auto [pos, inserted] =
                local.try_emplace(it.key, static_cast<std::uint32_t>(out.points.size()));
            if (inserted) out.points.push_back(it);
            T[k] = pos->second;
          }
          out.triangles.push_back(T);
        }
      }
    });
  });

  // Weld blocks in leaf order by global keys.
  OpenMesh::VPropHandleT<int> exact;
  OpenMesh::VPropHandleT<std::uint64_t> feature;
  TriMesh& mesh = result.mesh;
  mesh.add_property(exact, "exact");
  mesh.property(exact).set_persistent(true);
  mesh.add_property(feature);
  OpenMesh::VPropHandleT<std::array<OpenMesh::Vec3d, 2>> normal;
  mesh.add_property(normal);
  // The offset solid's outward normals at a vertex (the gradients of the distance to its site,
  // or to each site of its crease pair): away from the input, except for an inward offset.
  const double outward = (distance < 0.0 && !tube) ? -1.0 : 1.0;
  auto normals_of = [&](const Item& p) {
    auto n = [&](SiteId s) {
      const Vec3 u = outward * (p.x - sites.closest_point(s, p.x)).normalized();
      return OpenMesh::Vec3d(u.x(), u.y(), u.z());
    };
    const OpenMesh::Vec3d zero(0.0, 0.0, 0.0);
    if (p.crease) {
      if (p.label[0] == voronoi::kNoSite || p.label[1] == voronoi::kNoSite) {
        return std::array<OpenMesh::Vec3d, 2>{zero, zero};
      }
      return std::array<OpenMesh::Vec3d, 2>{n(p.label[0]), n(p.label[1])};
    }
    if (p.site == voronoi::kNoSite) return std::array<OpenMesh::Vec3d, 2>{zero, zero};
    return std::array<OpenMesh::Vec3d, 2>{n(p.site), n(p.site)};
  };
  const double feature_cos = std::cos(options.feature_angle * std::acos(-1.0) / 180.0);
  // A crease point is sharp when the normals of its two sides (the gradients of d_A and d_B)
  // differ by more than the feature angle.
  auto feature_of = [&](const Item& p) -> std::uint64_t {
    if (!p.crease) return 0;
    const SiteId A = std::min(p.label[0], p.label[1]), B = std::max(p.label[0], p.label[1]);
    if (B == voronoi::kNoSite) return kLocked;
    const Vec3 nA = (p.x - sites.closest_point(A, p.x)).normalized();
    const Vec3 nB = (p.x - sites.closest_point(B, p.x)).normalized();
    if (nA.dot(nB) >= feature_cos) return 0;
    return std::uint64_t(A) << 32 | B;
  };
  std::unordered_map<Key, TriMesh::VertexHandle, KeyHash> global;
  std::vector<TriMesh::VertexHandle> remap;
  omerr().disable();  // refused faces are counted, not printed one by one
  for (const BlockOutput& b : blocks) {
    remap.resize(b.points.size());
    for (std::size_t i = 0; i < b.points.size(); ++i) {
      const Item& p = b.points[i];
      auto [it, inserted] = global.try_emplace(p.key);
      if (inserted) {
        it->second = mesh.add_vertex(TriMesh::Point(p.x.x(), p.x.y(), p.x.z()));
        mesh.property(exact, it->second) = p.exact ? 1 : 0;
        mesh.property(feature, it->second) = feature_of(p);
        mesh.property(normal, it->second) = normals_of(p);
        result.stats.inexact_vertices += !p.exact;
      }
      remap[i] = it->second;
    }
    for (const auto& t : b.triangles) {
      if (!mesh.add_face(remap[t[0]], remap[t[1]], remap[t[2]]).is_valid()) {
        ++result.stats.rejected;
      }
    }
    result.stats.surface_cells += b.surface;
    result.stats.crease_cells += b.crease;
    result.stats.fallback_cells += b.fallback;
  }
  omerr().enable();
  flip_slivers(mesh);
  result.stats.seconds_extract = elapsed(t1);
  result.stats.triangles_before_simplify = mesh.n_faces();
  const auto t2 = std::chrono::steady_clock::now();
  // The simplification may move a face through a part of the offset that is closer than its
  // deviation (an inward offset near half a wall's thickness: two sheets a fraction of the
  // tolerance apart). The result is checked exactly; where faces intersect, their
  // neighbourhood is kept as the grid made it and the simplification runs again (docs/offset.md,
  // "Validity").
  const double share = std::max(0.0, options.simplify_share);
  const double deviation = std::max(share * tol_abs, 1e-12 * L);
  const double min_cos =
      share > 0.0 ? std::cos(options.simplify_angle * std::acos(-1.0) / 180.0) : -1.0;
  constexpr std::size_t kAllPairs = std::size_t(1) << 22;
  voronoi::MeshCheck check;
  if (options.simplify && mesh.n_faces() > 0) {
    const TriMesh grid_mesh = mesh;
    std::vector<char> frozen;
    simplify(mesh, deviation, min_cos, feature, normal, sites, outward, frozen);
    check = check_mesh(mesh, kAllPairs);
    std::vector<Eigen::AlignedBox3d> around;  // of every intersecting pair seen so far
    double margin = 2.0 * deviation;
    for (int round = 0; round < 4 && check.self_intersecting_pairs > 0; ++round) {
      ++result.stats.simplify_retries;
      for (const auto& [a, b] : check.intersecting_triangles) {
        Eigen::AlignedBox3d box;
        for (int f : {int(a), int(b)}) {
          for (auto fv : mesh.fv_range(TriMesh::FaceHandle(f))) {
            const auto& p = mesh.point(fv);
            box.extend(Vec3(p[0], p[1], p[2]));
          }
        }
        box.min() -= Vec3::Constant(margin);
        box.max() += Vec3::Constant(margin);
        around.push_back(box);
      }
      mesh = grid_mesh;
      frozen.assign(mesh.n_vertices(), 0);
      mark_inside(mesh, around, frozen);
      // The last round keeps the grid's mesh as it is.
      if (round < 3) simplify(mesh, deviation, min_cos, feature, normal, sites, outward, frozen);
      check = check_mesh(mesh, kAllPairs);
      margin *= 2.0;
    }
  } else {
    check = check_mesh(mesh, kAllPairs);
  }
  mesh.remove_property(feature);
  mesh.remove_property(normal);
  if (!check.valid()) {
    result.error.status = Status::kInternal;
    result.error.message = "the offset mesh would not be valid (" + check.describe() +
                           "); nothing is returned. Please report the input; a smaller "
                           "--tolerance may avoid it";
    result.mesh = TriMesh();
    return result;
  }
  result.stats.cells = grid.cells().size();
  result.stats.leaves = leaves.size();
  result.stats.vertices = mesh.n_vertices();
  result.stats.triangles = mesh.n_faces();
  result.stats.seconds_simplify = elapsed(t2);
  result.stats.seconds_total = elapsed(t0);
  return result;
}

OffsetResult shell(const voronoi::Scene& input, double thickness, const OffsetOptions& options) {
  OffsetResult inner;
  if (!(thickness > 0.0) || !std::isfinite(thickness)) {
    inner.error.status = Status::kInvalidArgument;
    inner.error.message = "the shell thickness must be a finite number > 0";
    return inner;
  }
  // The outer surface is the oriented union's too; the inward offset gets it, made once.
  const voronoi::OrientResult oriented = voronoi::orient_solids(input);
  const voronoi::Scene& given = oriented.flipped_triangles > 0 ? oriented.scene : input;
  const voronoi::SolidUnionResult merged = merge_overlapping(given, options);
  if (!merged.error.ok()) {
    inner.error = merged.error;
    return inner;
  }
  OffsetOptions as_merged = options;
  as_merged.merge_overlapping = false;
  const voronoi::Scene& scene = merged.merged_objects > 0 ? merged.scene : given;
  inner = offset(scene, -thickness, as_merged);
  inner.stats.merged_objects = merged.merged_objects;
  inner.stats.reoriented_objects = oriented.reoriented_objects;
  inner.stats.flipped_triangles = oriented.flipped_triangles;
  if (!inner.error.ok()) return inner;
  if (inner.stats.tube) {  // offset() refuses this already; kept for clarity
    inner.error.status = Status::kInvalidArgument;
    inner.error.message = "a shell needs a closed solid";
    return inner;
  }
  // The part's own surface, then the inner offset reversed (normals into the cavity).
  OffsetResult r;
  r.stats = inner.stats;
  r.stats.rejected = 0;  // counts the part's triangles below; the offset's stay in `inner`
  OpenMesh::VPropHandleT<int> exact;
  r.mesh.add_property(exact, "exact");
  r.mesh.property(exact).set_persistent(true);
  std::vector<TriMesh::VertexHandle> vh(scene.vertices.size());
  for (std::size_t i = 0; i < scene.vertices.size(); ++i) {
    const Vec3& p = scene.vertices[i];
    vh[i] = r.mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
    r.mesh.property(exact, vh[i]) = 1;
  }
  for (const voronoi::Tri& t : scene.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    if (!r.mesh.add_face(vh[t[0]], vh[t[1]], vh[t[2]]).is_valid()) ++r.stats.rejected;
  }
  OpenMesh::VPropHandleT<int> inner_exact;
  inner.mesh.get_property_handle(inner_exact, "exact");
  std::vector<TriMesh::VertexHandle> ih(inner.mesh.n_vertices());
  for (auto v : inner.mesh.vertices()) {
    ih[v.idx()] = r.mesh.add_vertex(inner.mesh.point(v));
    r.mesh.property(exact, ih[v.idx()]) = inner.mesh.property(inner_exact, v);
  }
  for (auto f : inner.mesh.faces()) {
    std::array<int, 3> v;
    int k = 0;
    for (auto fv : inner.mesh.fv_range(f)) v[k++] = fv.idx();
    if (!r.mesh.add_face(ih[v[0]], ih[v[2]], ih[v[1]]).is_valid()) ++r.stats.rejected;
  }
  r.stats.vertices = r.mesh.n_vertices();
  r.stats.triangles = r.mesh.n_faces();
  const std::uint64_t part_rejected = r.stats.rejected;
  r.stats.rejected += inner.stats.rejected;
  if (part_rejected > 0) {
    r.error.status = Status::kInvalidArgument;
    r.error.message = std::to_string(part_rejected) +
                      " triangles of the part are not 2-manifold: the shell cannot be one mesh";
  }
  return r;
}

}  // namespace medial
