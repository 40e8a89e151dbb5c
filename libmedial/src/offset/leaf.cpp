// The offset polygon of a leaf: roots on tet edges, crease points on tet faces, crease corners
// inside, split at double crossings, triangulated around its crease points (docs/offset.md).
#include "offset/leaf.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <tuple>
#include <vector>

#include "voronoi/detail/root_finding.h"

namespace medial::detail {

namespace {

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
  /// (turned_at_corners), then an inexact centre. The triangles of `out` the taken one has
  /// turned over are appended to `folded` (their indices in `out`).
  void triangulate(std::vector<std::array<int, 3>>& out, std::vector<std::size_t>& folded) {
    const int n = static_cast<int>(items_.size());
    std::vector<int> creases;
    for (int i = 0; i < n; ++i) {
      if (items_[i].crease) creases.push_back(i);
    }
    const bool check_normals = !creases.empty() || fallback_ || touching_;
    Item c;
    bool have_centre = false;
    auto point = [&](int i) -> const Vec3& { return i < n ? items_[i].x : c.x; };
    auto turned = [&](const std::array<int, 3>& t) {
      const Vec3 &p = point(t[0]), &q = point(t[1]), &r = point(t[2]);
      if (!check_normals) return turned_at_corners(t, (q - p).cross(r - p));
      const Vec3 m = (p + q + r) / 3.0;
      const SiteCandidate near = nearest(m);
      const int side = touching_ ? cx_.side(m, near.site, near.point, near.sq, v_) : s_[0];
      return (q - p).cross(r - p).dot(side * (m - near.point)) <= 0.0;
    };
    auto faults = [&](const std::vector<std::array<int, 3>>& tris) {
      long flat = 0, folds = 0;
      for (const auto& t : tris) {
        if (t[0] < n && t[1] < n && t[2] < n && (faces_[t[0]] & faces_[t[1]] & faces_[t[2]]) != 0) {
          ++flat;
        }
        folds += turned(t);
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
    for (std::size_t k = 0; folds_ && k < best.size(); ++k) {
      if (turned(best[k])) folded.push_back(out.size() + k);
    }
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
    it.key.kind = KeyKind::kEdgeRoot;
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
    voronoi::NewtonLimits limits;
    limits.iterations = 30;
    limits.halvings = 10;
    limits.target = 1e-3 * cx_.tol;
    return voronoi::damped_newton<K>(eval, u, limits) <= cx_.tol;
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
    out.key.kind = KeyKind::kFacePoint;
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
    c.key.kind = KeyKind::kCellPoint;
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

/// Whether the grid edge (a, b) crosses the offset twice: its corners' f have one sign, their
/// nearest sites A, B are a crease pair, and at the edge's point on the sheet of A and B (equal
/// closure distances: the maximum of min(d_A, d_B) along the edge) f has the other sign. That
/// point is then `p`, a function of the edge alone, so every leaf around the edge splits it
/// alike. This is the tip of a crease wedge poking through the edge (docs/offset.md).
bool split_point(const Context& cx, const voronoi::CellView& view, Vert a, Vert b, Caches& caches,
                 Vert& p) {
  if (vert_less(b, a)) std::swap(a, b);
  Key key;
  key.kind = KeyKind::kEdgeSplit;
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
  std::vector<std::size_t> folded;
  leaf.triangulate(tris, folded);
  const int base = static_cast<int>(out.items.size());
  for (std::size_t k : folded) out.folded.push_back(out.tris.size() + k);
  out.items.insert(out.items.end(), leaf.items().begin(), leaf.items().end());
  for (const auto& t : tris) out.tris.push_back({t[0] + base, t[1] + base, t[2] + base});
  out.crossed = true;
  out.crease = out.crease || leaf.crease();
  out.fallback = out.fallback || leaf.fallback();
  out.folds = out.folds || leaf.folds();
}

}  // namespace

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

}  // namespace medial::detail
