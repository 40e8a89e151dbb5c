// Polygonization of the labeled grid (paper section 6, non-manifold marching tetrahedra).
// docs/polygonize.md has the cases, the solvers and the degenerate-configuration rule.
#include "voronoi/polygonize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <unordered_map>

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include "voronoi/detail/root_finding.h"
#include "voronoi/detail/threads.h"
#include "voronoi/detail/union_find.h"
#include "voronoi/winding_number.h"

namespace voronoi {

namespace {

constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
constexpr int kFaces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};

int edge_index(int i, int j) {  // i < j
  static constexpr int kIndex[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
  return kIndex[i][j];
}

double scene_diagonal(const SiteSet& sites) {
  Eigen::AlignedBox3d box;
  for (SiteId v = 0; v < sites.num_vertices(); ++v) box.extend(sites.point(v));
  return box.isEmpty() ? 1.0 : std::max((box.max() - box.min()).norm(), 1e-300);
}

/// Global key of an output point: the element it was computed on (sorted corner keys).
struct PointKey {
  std::uint8_t dim = 0;
  std::array<CornerKey, 4> k{};
  bool operator==(const PointKey& o) const { return dim == o.dim && k == o.k; }
};
struct PointKeyHash {
  std::size_t operator()(const PointKey& p) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull * (p.dim + 1);
    for (int i = 0; i <= p.dim; ++i) {
      h ^= p.k[i] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

/// Distances to site closures and the solves on edges, faces and cells.
class Solver {
 public:
  Solver(const SiteSet& sites, double tol) : sites_(sites), tol_(tol) {}

  double tol() const { return tol_; }
  /// Distance to the site's closure.
  double dist(SiteId s, const Vec3& x) const { return (x - sites_.closest_point(s, x)).norm(); }

  /// The region-aware distance phi_S = d_S + |f_S - c_S|: d_S the distance to the closed site,
  /// c_S its closest point, f_S the foot of x on the site's affine carrier (its point, line or
  /// plane); |f_S - c_S| is how far the foot lies outside the closed site. phi_S >= d_S, equal
  /// exactly where the foot lies in the closed site. Closure distances tie on whole regions
  /// (beyond an edge both its faces are as far as the edge); phi breaks those ties towards the
  /// site whose region it is, and keeps every true bisector (both feet in their closed sites)
  /// in its zero set. The penalty is linear in the foot's offset, so roots stay well posed.
  double phi(SiteId s, const Vec3& x, Vec3* grad = nullptr, double* gap = nullptr) const {
    const Site& site = sites_.site(s);
    const Vec3 c = sites_.closest_point(s, x);
    const Vec3& a = sites_.point(site.v[0]);
    Vec3 f = a;  // foot on the carrier
    switch (site.kind) {
      case SiteKind::kVertex: break;
      case SiteKind::kEdge: {
        const Vec3 u = (sites_.point(site.v[1]) - a).normalized();
        f = a + (x - a).dot(u) * u;
        break;
      }
      case SiteKind::kFace: {
        const Vec3 n =
            (sites_.point(site.v[1]) - a).cross(sites_.point(site.v[2]) - a).normalized();
        f = x - (x - a).dot(n) * n;
        break;
      }
    }
    const Vec3 r = x - c;
    const Vec3 q = f - c;
    const double d = r.norm(), g = q.norm();
    if (grad) {
      *grad = (d > 0.0 ? Vec3(r / d) : Vec3::Zero()) + (g > 0.0 ? Vec3(q / g) : Vec3::Zero());
    }
    if (gap) *gap = g;
    return d + g;
  }
  /// How far the foot of x on the site's carrier lies outside the closed site.
  double foot_gap(SiteId s, const Vec3& x) const {
    double g = 0.0;
    phi(s, x, nullptr, &g);
    return g;
  }

  /// Largest |phi_g0 - phi_gi| at x.
  template <std::size_t N>
  double residual(const std::array<SiteId, N>& g, const Vec3& x) const {
    const double d0 = phi(g[0], x);
    double r = 0.0;
    for (std::size_t i = 1; i < N; ++i) r = std::max(r, std::abs(d0 - phi(g[i], x)));
    return r;
  }

  /// Squared distance to the site's carrier along x = p + t (q - p): coefficients of t^2, t, 1.
  std::array<double, 3> carrier_quadratic(SiteId s, const Vec3& p, const Vec3& q) const {
    const Site& site = sites_.site(s);
    const Vec3& a = sites_.point(site.v[0]);
    Vec3 w = p - a, e = q - p;
    switch (site.kind) {
      case SiteKind::kVertex: break;
      case SiteKind::kEdge: {
        const Vec3 u = (sites_.point(site.v[1]) - a).normalized();
        w -= w.dot(u) * u;
        e -= e.dot(u) * u;
        break;
      }
      case SiteKind::kFace: {
        const Vec3 n =
            (sites_.point(site.v[1]) - a).cross(sites_.point(site.v[2]) - a).normalized();
        const double s0 = n.dot(w), s1 = n.dot(e);
        return {s1 * s1, 2.0 * s0 * s1, s0 * s0};
      }
    }
    return {e.dot(e), 2.0 * w.dot(e), w.dot(w)};
  }

  /// Root of phi_A - phi_B on [p, q] (<= 0 at p, labelled A; >= 0 at q, labelled B): a
  /// parameter in [0, 1], exactly 0 or 1 when an endpoint already solves it within tol.
  double edge_root(const Vec3& p, const Vec3& q, SiteId a, SiteId b) const {
    auto f = [&](double t) {
      const Vec3 x = p + t * (q - p);
      return phi(a, x) - phi(b, x);
    };
    double f0 = f(0.0);
    if (f0 >= -tol_) return 0.0;
    double f1 = f(1.0);
    if (f1 <= tol_) return 1.0;
    // Closed form: where both feet lie in their sites, phi is the distance to the carrier (a
    // point, line or plane), whose square is a quadratic along the edge; its root is the answer
    // when phi confirms it.
    {
      const auto qa = carrier_quadratic(a, p, q), qb = carrier_quadratic(b, p, q);
      const double A = qa[0] - qb[0], B = qa[1] - qb[1], C = qa[2] - qb[2];
      double roots[2];
      int n = 0;
      if (std::abs(A) <= 1e-14 * (std::abs(B) + std::abs(C))) {
        if (B != 0.0) roots[n++] = -C / B;
      } else {
        const double disc = B * B - 4.0 * A * C;
        if (disc >= 0.0) {
          const double r = -0.5 * (B + std::copysign(std::sqrt(disc), B));
          if (r != 0.0) roots[n++] = C / r;
          roots[n++] = r / A;
        }
      }
      for (int k = 0; k < n; ++k) {
        const double t = roots[k];
        if (t > 0.0 && t < 1.0 && std::abs(f(t)) <= 1e-3 * tol_) return t;
      }
    }
    return illinois(f, f0, f1, 1e-3 * tol_);
  }

  /// Newton on phi_g0 = phi_gi (i = 1..K) over x = origin + E u, with backtracking on the residual.
  template <int K>
  bool newton(const std::array<SiteId, K + 1>& g, const Vec3& origin,
              const Eigen::Matrix<double, 3, K>& E, Eigen::Matrix<double, K, 1>& u) const {
    using VecK = Eigen::Matrix<double, K, 1>;
    using MatK = Eigen::Matrix<double, K, K>;
    auto eval = [&](const VecK& uu, VecK& F, MatK* J) {
      const Vec3 x = origin + E * uu;
      Vec3 g0;
      const double d0 = phi(g[0], x, &g0);
      for (int i = 0; i < K; ++i) {
        Vec3 gi;
        F[i] = d0 - phi(g[i + 1], x, &gi);
        if (J) J->row(i) = (g0 - gi).transpose() * E;
      }
      return F.cwiseAbs().maxCoeff();
    };
    // Near a regular solution Newton gains digits every step; a solve that still creeps after
    // a few steps is at a singular or missing solution (the cell then is not canonical).
    voronoi::NewtonLimits limits;
    limits.iterations = 16;
    limits.halvings = 8;
    limits.target = 1e-3 * tol_;
    limits.stall_after = 4;
    return voronoi::damped_newton<K>(eval, u, limits) <= tol_;
  }

  const SiteSet& sites() const { return sites_; }

 private:
  const SiteSet& sites_;
  double tol_;
};

/// A point computed on one element of a cell.
struct CellPoint {
  PointKey key;
  Vec3 position = Vec3::Zero();
  double distance = 0.0;
  PointOrigin origin = PointOrigin::kEdge;
  bool exact = true;   // solved (not estimated)
  bool valid = true;   // exact, inside its element, no other corner label nearer
  bool present = false;
};

enum class CellStatus { kNoSurface, kCanonical, kNotCanonical };

/// Edge and face points already solved by neighbouring cells (of one block of leaves). A point
/// depends only on its element, so a hit gives the same bits as solving again.
struct CachedPoint {
  Vec3 position;
  PointOrigin origin;
  bool exact;
};
using ElementCache = std::unordered_map<PointKey, CachedPoint, PointKeyHash>;

struct LocalTriangle {
  std::array<std::uint32_t, 3> v;  // indices into the cell's points (0..3 corners, 4..9 edges,
                                   // 10..13 faces, 14 cell)
  SiteId a, b;
};

/// Everything about one cell: its points and, when asked, its triangles, segments, vertex.
class CellAnalysis {
 public:
  static constexpr int kCornerBase = 0, kEdgeBase = 4, kFaceBase = 10, kCellIndex = 14;

  CellAnalysis(const Solver& solver, const PairFilter& filter,
               const std::array<const Corner*, 4>& corners, std::span<const SiteId> labels,
               ElementCache* cache = nullptr)
      : solver_(solver), filter_(filter), cache_(cache) {
    // Canonical corner order: ascending keys, so shared elements compute the same bits.
    std::array<int, 4> order{0, 1, 2, 3};
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return corners[a]->key < corners[b]->key; });
    for (int i = 0; i < 4; ++i) c_[i] = corners[order[i]];
    for (int i = 0; i < 4; ++i) {
      lab_[i] = c_[i]->site;
      if (std::find(V_.begin(), V_.begin() + nV_, lab_[i]) == V_.begin() + nV_) V_[nV_++] = lab_[i];
    }
    nL_ = labels.size();
  }

  int distinct() const { return nV_; }
  SiteId corner_label(int i) const { return lab_[i]; }

  bool any_kept_pair() const {
    for (int i = 0; i < nV_; ++i) {
      for (int j = i + 1; j < nV_; ++j) {
        if (filter_.keep(V_[i], V_[j])) return true;
      }
    }
    return false;
  }

  /// Computes every point the cell's corner labels call for; returns the cell's status.
  CellStatus solve(int* failed_faces = nullptr, int* failed_cells = nullptr) {
    if (nV_ < 2 || !any_kept_pair()) return CellStatus::kNoSurface;
    bool ok = nL_ == static_cast<std::size_t>(nV_);
    for (int i = 0; i < 4; ++i) {
      CellPoint& p = pt_[kCornerBase + i];
      p.key.dim = 0;
      p.key.k[0] = c_[i]->key;
      p.position = c_[i]->position;
      p.distance = std::sqrt(c_[i]->sq_distance);
      p.origin = PointOrigin::kCorner;
      p.present = true;
    }
    for (int e = 0; e < 6; ++e) {
      const int i = kEdges[e][0], j = kEdges[e][1];
      if (lab_[i] == lab_[j]) continue;
      solve_edge(e, i, j);
      ok = ok && pt_[kEdgeBase + e].valid;
    }
    for (int f = 0; f < 4; ++f) {
      const int* fc = kFaces[f];
      if (lab_[fc[0]] == lab_[fc[1]] || lab_[fc[0]] == lab_[fc[2]] || lab_[fc[1]] == lab_[fc[2]]) {
        continue;
      }
      solve_face(f);
      if (!pt_[kFaceBase + f].exact && failed_faces) ++*failed_faces;
      ok = ok && pt_[kFaceBase + f].valid;
    }
    if (nV_ == 4) {
      solve_cell();
      if (!pt_[kCellIndex].exact && failed_cells) ++*failed_cells;
      ok = ok && pt_[kCellIndex].valid;
    }
    return ok ? CellStatus::kCanonical : CellStatus::kNotCanonical;
  }

  const CellPoint& point(int i) const { return pt_[i]; }

  /// Sheets of the kept pairs, as triangles over point indices (degenerate ones dropped).
  void triangles(std::vector<LocalTriangle>& out) const {
    for (int x = 0; x < nV_; ++x) {
      for (int y = x + 1; y < nV_; ++y) {
        if (filter_.keep(V_[x], V_[y])) sheet(V_[x], V_[y], out);
      }
    }
  }

  /// Voronoi-edge segments (point indices, generators) with at least one kept pair.
  template <typename Emit>
  void segments(Emit&& emit) const {
    if (nV_ == 3) {
      int f1 = -1, f2 = -1;
      for (int f = 0; f < 4; ++f) {
        if (pt_[kFaceBase + f].present) (f1 < 0 ? f1 : f2) = f;
      }
      if (f1 >= 0 && f2 >= 0) emit(kFaceBase + f1, kFaceBase + f2, sorted3(V_[0], V_[1], V_[2]));
    } else if (nV_ == 4) {
      for (int f = 0; f < 4; ++f) {
        const int* fc = kFaces[f];
        emit(kFaceBase + f, kCellIndex, sorted3(lab_[fc[0]], lab_[fc[1]], lab_[fc[2]]));
      }
    }
  }

  std::array<SiteId, 4> all_labels_sorted() const {
    std::array<SiteId, 4> s{V_[0], V_[1], V_[2], V_[3]};
    std::sort(s.begin(), s.end());
    return s;
  }

  bool keeps_any_of(const std::array<SiteId, 3>& g) const {
    return filter_.keep(g[0], g[1]) || filter_.keep(g[0], g[2]) || filter_.keep(g[1], g[2]);
  }

 private:
  static std::array<SiteId, 3> sorted3(SiteId a, SiteId b, SiteId c) {
    std::array<SiteId, 3> s{a, b, c};
    std::sort(s.begin(), s.end());
    return s;
  }

  // A point is valid when exact, the feet of its generators lie in their closed sites (so it is
  // on their true bisector, not in a tie region), and no other corner label is nearer.
  template <std::size_t N>
  bool on_diagram(const std::array<SiteId, N>& g, const Vec3& x, double d) const {
    for (SiteId s : g) {
      if (solver_.foot_gap(s, x) > solver_.tol()) return false;
    }
    for (int i = 0; i < nV_; ++i) {
      if (std::find(g.begin(), g.end(), V_[i]) != g.end()) continue;
      if (solver_.dist(V_[i], x) < d - solver_.tol()) return false;
    }
    return true;
  }

  // Points keep the key of the element they were computed on, also when they land on a corner
  // or another element's point: the topology is that of the corner labels (ties broken by the
  // label order, a symbolic perturbation), so every sheet stays a manifold; only the geometry
  // coincides (zero-area triangles), never the connectivity.
  void solve_edge(int e, int i, int j) {
    CellPoint& p = pt_[kEdgeBase + e];
    const std::array<SiteId, 2> g{lab_[i], lab_[j]};
    p.key.dim = 1;
    p.key.k = {c_[i]->key, c_[j]->key, 0, 0};
    if (!from_cache(p)) {
      const double t = solver_.edge_root(c_[i]->position, c_[j]->position, g[0], g[1]);
      p.origin = PointOrigin::kEdge;
      if (t == 0.0 || t == 1.0) {
        p.position = (t == 0.0 ? c_[i] : c_[j])->position;
        p.origin = PointOrigin::kCorner;
      } else {
        p.position = c_[i]->position + t * (c_[j]->position - c_[i]->position);
      }
      p.exact = true;
      to_cache(p);
    }
    p.distance = solver_.dist(std::min(g[0], g[1]), p.position);
    p.valid = on_diagram(g, p.position, p.distance);
    p.present = true;
  }

  bool from_cache(CellPoint& p) const {
    if (!cache_) return false;
    auto it = cache_->find(p.key);
    if (it == cache_->end()) return false;
    p.position = it->second.position;
    p.origin = it->second.origin;
    p.exact = it->second.exact;
    return true;
  }
  void to_cache(const CellPoint& p) const {
    if (cache_) cache_->emplace(p.key, CachedPoint{p.position, p.origin, p.exact});
  }

  // A boundary point of the element (corner, edge or face point) that already solves its
  // equations: the element's point is put there.
  template <std::size_t N>
  bool try_snap(const std::array<SiteId, N>& g, std::initializer_list<int> boundary, CellPoint& p) {
    for (int b : boundary) {
      const CellPoint& q = pt_[b];
      if (!q.present) continue;
      if (solver_.residual(g, q.position) <= solver_.tol()) {
        p.position = q.position;
        return true;
      }
    }
    return false;
  }

  // True when site s is nearer to the point than the point's own generators.
  bool nearer(SiteId s, const CellPoint& p) const {
    return solver_.dist(s, p.position) < p.distance - solver_.tol();
  }

  template <std::size_t N>
  void finish_point(CellPoint& p, const std::array<SiteId, N>& g) const {
    p.distance = solver_.dist(*std::min_element(g.begin(), g.end()), p.position);
    p.valid = p.exact && on_diagram(g, p.position, p.distance);
    p.present = true;
  }

  void solve_face(int f) {
    const int* fc = kFaces[f];
    CellPoint& p = pt_[kFaceBase + f];
    const std::array<SiteId, 3> g{lab_[fc[0]], lab_[fc[1]], lab_[fc[2]]};
    p.key.dim = 2;
    p.key.k = {c_[fc[0]]->key, c_[fc[1]]->key, c_[fc[2]]->key, 0};
    if (from_cache(p)) {
      finish_point(p, g);
      return;
    }
    solve_face_uncached(f);
    to_cache(p);
  }

  void solve_face_uncached(int f) {
    const int* fc = kFaces[f];
    CellPoint& p = pt_[kFaceBase + f];
    const std::array<SiteId, 3> g{lab_[fc[0]], lab_[fc[1]], lab_[fc[2]]};
    const int e01 = kEdgeBase + edge_index(fc[0], fc[1]);
    const int e02 = kEdgeBase + edge_index(fc[0], fc[2]);
    const int e12 = kEdgeBase + edge_index(fc[1], fc[2]);
    p.key.dim = 2;
    p.key.k = {c_[fc[0]]->key, c_[fc[1]]->key, c_[fc[2]]->key, 0};
    p.origin = PointOrigin::kFace;
    if (try_snap(g, {kCornerBase + fc[0], kCornerBase + fc[1], kCornerBase + fc[2], e01, e02, e12},
                 p)) {
      p.exact = true;
      finish_point(p, g);
      return;
    }
    const Vec3& o = c_[fc[0]]->position;
    Eigen::Matrix<double, 3, 2> E;
    E.col(0) = c_[fc[1]]->position - o;
    E.col(1) = c_[fc[2]]->position - o;
    const Vec3 start = (pt_[e01].position + pt_[e02].position + pt_[e12].position) / 3.0;
    auto to_u = [&](const Vec3& x) -> Eigen::Vector2d {
      return (E.transpose() * E).ldlt().solve(E.transpose() * (x - o));
    };
    auto inside = [](const Eigen::Vector2d& u) {
      constexpr double eps = 1e-9;
      return u[0] >= -eps && u[1] >= -eps && u[0] + u[1] <= 1.0 + eps;
    };
    Eigen::Vector2d u = to_u(start);
    // The Voronoi edge crosses the face simply only if each edge point has its third site
    // farther than its two: otherwise a third region cuts the edge, no canonical cell can use
    // this face, and the (costly, usually failing) solve is skipped for the estimate.
    const bool simple = !nearer(g[2], pt_[e01]) && !nearer(g[1], pt_[e02]) && !nearer(g[0], pt_[e12]);
    bool solved = simple && solver_.newton<2>(g, o, E, u) && inside(u);
    if (!solved) {
      // Points on the input surface: where an edge generator crosses the face's plane.
      for (SiteId s : g) {
        if (solver_.sites().kind(s) != SiteKind::kEdge) continue;
        const Site& es = solver_.sites().site(s);
        const Vec3& a = solver_.sites().point(es.v[0]);
        const Vec3& b = solver_.sites().point(es.v[1]);
        const Vec3 n = E.col(0).cross(E.col(1));
        const double den = n.dot(b - a);
        if (den == 0.0) continue;
        const double t = n.dot(o - a) / den;
        if (!(t >= 0.0 && t <= 1.0)) continue;
        const Eigen::Vector2d us = to_u(a + t * (b - a));
        if (inside(us) && solver_.residual(g, o + E * us) <= solver_.tol()) {
          u = us;
          solved = true;
          break;
        }
      }
    }
    if (solved) {
      p.position = o + E * u;
      p.exact = true;
    } else {
      p.position = start;  // estimate: centroid of the face's edge points
      p.exact = false;
    }
    finish_point(p, g);
  }

  void solve_cell() {
    CellPoint& p = pt_[kCellIndex];
    const std::array<SiteId, 4> g{lab_[0], lab_[1], lab_[2], lab_[3]};
    p.key.dim = 3;
    p.key.k = {c_[0]->key, c_[1]->key, c_[2]->key, c_[3]->key};
    p.origin = PointOrigin::kCell;
    if (try_snap(g, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13}, p)) {
      p.exact = true;
      finish_point(p, g);
      return;
    }
    const Vec3& o = c_[0]->position;
    Eigen::Matrix3d E;
    for (int k = 0; k < 3; ++k) E.col(k) = c_[k + 1]->position - o;
    Vec3 start = Vec3::Zero();
    for (int f = 0; f < 4; ++f) start += pt_[kFaceBase + f].position;
    start /= 4.0;
    const Eigen::Matrix3d Einv = E.inverse();
    auto inside = [](const Vec3& u) {
      constexpr double eps = 1e-9;
      return u.minCoeff() >= -eps && u.sum() <= 1.0 + eps;
    };
    Vec3 u = Einv * (start - o);
    // As for faces: solve only when every face point is exact with the fourth site farther,
    // and every edge point has the other two sites farther (what a canonical cell needs).
    bool simple = true;
    for (int f = 0; f < 4 && simple; ++f) {
      const int* fc = kFaces[f];
      const int missing = 6 - fc[0] - fc[1] - fc[2];
      simple = pt_[kFaceBase + f].exact && !nearer(lab_[missing], pt_[kFaceBase + f]);
    }
    for (int e = 0; e < 6 && simple; ++e) {
      for (int k = 0; k < 4 && simple; ++k) {
        if (k != kEdges[e][0] && k != kEdges[e][1]) simple = !nearer(lab_[k], pt_[kEdgeBase + e]);
      }
    }
    bool solved = simple && solver_.newton<3>(g, o, E, u) && inside(u);
    if (!solved) {
      for (SiteId s : g) {  // a Voronoi vertex at an input vertex
        if (solver_.sites().kind(s) != SiteKind::kVertex) continue;
        const Vec3& v = solver_.sites().point(solver_.sites().site(s).v[0]);
        const Vec3 us = Einv * (v - o);
        if (inside(us) && solver_.residual(g, v) <= solver_.tol()) {
          u = us;
          solved = true;
          break;
        }
      }
    }
    p.position = solved ? Vec3(o + E * u) : start;
    p.exact = solved;
    finish_point(p, g);
  }

  Vec3 element_centroid(int i) const {
    if (i < kEdgeBase) return c_[i]->position;
    if (i < kFaceBase) {
      const int* e = kEdges[i - kEdgeBase];
      return 0.5 * (c_[e[0]]->position + c_[e[1]]->position);
    }
    if (i < kCellIndex) {
      const int* f = kFaces[i - kFaceBase];
      return (c_[f[0]]->position + c_[f[1]]->position + c_[f[2]]->position) / 3.0;
    }
    return 0.25 * (c_[0]->position + c_[1]->position + c_[2]->position + c_[3]->position);
  }

  // The polygon of sheet (A, B) in this cell: segments on the faces, closed through the cell.
  void sheet(SiteId A, SiteId B, std::vector<LocalTriangle>& out) const {
    std::array<std::array<int, 2>, 8> seg;
    int ns = 0;
    auto has = [](const int* fc, const std::array<SiteId, 4>& lab, SiteId s) {
      return lab[fc[0]] == s || lab[fc[1]] == s || lab[fc[2]] == s;
    };
    int faces_ab[4];
    int nfab = 0;
    for (int f = 0; f < 4; ++f) {
      const int* fc = kFaces[f];
      if (!has(fc, lab_, A) || !has(fc, lab_, B)) continue;
      if (pt_[kFaceBase + f].present) {
        // Three labels: from the A-B edge point to the face point.
        for (int x = 0; x < 3; ++x) {
          for (int y = x + 1; y < 3; ++y) {
            const SiteId la = lab_[fc[x]], lb = lab_[fc[y]];
            if ((la == A && lb == B) || (la == B && lb == A)) {
              seg[ns++] = {kEdgeBase + edge_index(fc[x], fc[y]), kFaceBase + f};
            }
          }
        }
        faces_ab[nfab++] = f;
      } else {
        // Two labels A and B: between the face's two A-B edge points.
        int e[2], n = 0;
        for (int x = 0; x < 3; ++x) {
          for (int y = x + 1; y < 3; ++y) {
            if (lab_[fc[x]] != lab_[fc[y]]) e[n++] = kEdgeBase + edge_index(fc[x], fc[y]);
          }
        }
        if (n == 2) seg[ns++] = {e[0], e[1]};
      }
    }
    if (nV_ == 3 && nfab == 2) seg[ns++] = {kFaceBase + faces_ab[0], kFaceBase + faces_ab[1]};
    if (nV_ == 4) {
      for (int k = 0; k < nfab; ++k) seg[ns++] = {kFaceBase + faces_ab[k], kCellIndex};
    }
    // Chain into a loop. Every point is its own element (keys are never merged), so each point
    // of the polygon lies on exactly two of its segments.
    if (ns == 0) return;
    std::array<int, 8> loop;
    int nl = 0;
    std::array<bool, 8> used{};
    loop[nl++] = seg[0][0];
    int cur = seg[0][1];
    used[0] = true;
    while (cur != loop[0]) {
      if (nl == ns) return;  // not a closed loop: nothing sound to emit
      loop[nl++] = cur;
      int next = -1;
      for (int s = 0; s < ns && next < 0; ++s) {
        if (used[s]) continue;
        if (seg[s][0] == cur) next = seg[s][1];
        else if (seg[s][1] == cur) next = seg[s][0];
        if (next >= 0) used[s] = true;
      }
      if (next < 0) return;
      cur = next;
    }
    if (nl < 3) return;
    // Orientation: the loop's area vector (Newell) points from the lower site's corners to the
    // higher site's; the triangles follow the loop, so a sheet is consistently oriented.
    const SiteId a = std::min(A, B), b = std::max(A, B);
    Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
    int na = 0, nb = 0;
    for (int i = 0; i < 4; ++i) {
      if (lab_[i] == a) ca += c_[i]->position, ++na;
      if (lab_[i] == b) cb += c_[i]->position, ++nb;
    }
    const Vec3 dir = cb / nb - ca / na;
    // The area vector is taken over the elements' centroids (the midpoint polygon of marching
    // tetrahedra), never degenerate even where the true points coincide.
    Vec3 area = Vec3::Zero();
    for (int k = 0; k < nl; ++k) {
      area += element_centroid(loop[k]).cross(element_centroid(loop[(k + 1) % nl]));
    }
    if (area.dot(dir) < 0.0) std::reverse(loop.begin(), loop.begin() + nl);
    auto emit = [&](int x, int y, int z) {
      out.push_back({{std::uint32_t(x), std::uint32_t(y), std::uint32_t(z)}, a, b});
    };
    if (nl == 3) {
      emit(loop[0], loop[1], loop[2]);
    } else if (nl == 4) {
      const double d02 = (pt_[loop[0]].position - pt_[loop[2]].position).squaredNorm();
      const double d13 = (pt_[loop[1]].position - pt_[loop[3]].position).squaredNorm();
      if (d02 <= d13) {
        emit(loop[0], loop[1], loop[2]);
        emit(loop[0], loop[2], loop[3]);
      } else {
        emit(loop[1], loop[2], loop[3]);
        emit(loop[1], loop[3], loop[0]);
      }
    } else {
      for (int k = 1; k + 1 < nl; ++k) emit(loop[0], loop[k], loop[k + 1]);
    }
  }

  const Solver& solver_;
  const PairFilter& filter_;
  ElementCache* cache_;
  std::array<const Corner*, 4> c_;
  std::array<SiteId, 4> lab_{};
  std::array<SiteId, 4> V_{kNoSite, kNoSite, kNoSite, kNoSite};
  int nV_ = 0;
  std::size_t nL_ = 0;
  std::array<CellPoint, 15> pt_{};
};

double elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What one block of leaves produced, with block-local point indices.
struct BlockOutput {
  std::vector<CellPoint> points;
  std::vector<VoronoiSurface::Triangle> triangles;
  std::vector<VoronoiSurface::Segment> segments;
  std::vector<VoronoiSurface::Vertex> vertices;
  std::uint64_t surface = 0, canonical = 0, fallback = 0, failed_faces = 0, failed_cells = 0;
};

// The medial filter's inside test, sheet component by sheet component. A true sheet never
// crosses the surface (its points are at positive distance), so the triangles of one pair that
// are connected through edges off the surface lie all inside or all outside: each component is
// decided once, at the triangle farthest from the surface, and kept or dropped whole. Deciding
// triangle by triangle instead tears holes where fallback triangles graze the surface.
void keep_inside_sheets(VoronoiSurface& s, const PairFilter& filter, double tol) {
  const std::size_t n = s.triangles.size();
  UnionFind components(n);
  auto root = [&](std::uint32_t x) { return components.find(x); };
  std::unordered_map<PointKey, std::uint32_t, PointKeyHash> first;  // (pair, edge) -> triangle
  for (std::uint32_t t = 0; t < n; ++t) {
    const auto& T = s.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = T.v[k], v = T.v[(k + 1) % 3];
      if (s.points[u].distance <= tol && s.points[v].distance <= tol) continue;  // on the surface
      PointKey key;
      key.dim = 3;
      key.k = {T.a, T.b, std::min(u, v), std::max(u, v)};
      auto [it, inserted] = first.try_emplace(key, t);
      if (!inserted) components.unite(it->second, t);
    }
  }
  // Representative of each component: the triangle whose nearest corner is farthest away.
  std::vector<std::uint32_t> best(n, 0xFFFFFFFFu);
  auto clearance = [&](std::uint32_t t) {
    const auto& v = s.triangles[t].v;
    return std::min({s.points[v[0]].distance, s.points[v[1]].distance, s.points[v[2]].distance});
  };
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::uint32_t r = root(t);
    if (best[r] == 0xFFFFFFFFu || clearance(t) > clearance(best[r])) best[r] = t;
  }
  std::vector<char> inside(n, 0);
  for (std::uint32_t t = 0; t < n; ++t) {
    if (root(t) != t) continue;
    const auto& v = s.triangles[best[t]].v;
    inside[t] = filter.inside((s.points[v[0]].position + s.points[v[1]].position +
                               s.points[v[2]].position) / 3.0);
  }
  std::vector<VoronoiSurface::Triangle> kept;
  for (std::uint32_t t = 0; t < n; ++t) {
    if (inside[root(t)]) kept.push_back(s.triangles[t]);
  }
  s.triangles = std::move(kept);
  // Drop the points nothing uses any more (keeping their order).
  std::vector<std::uint32_t> index(s.points.size(), 0xFFFFFFFFu);
  for (const auto& t : s.triangles) for (auto v : t.v) index[v] = 0;
  for (const auto& g : s.segments) for (auto v : g.v) index[v] = 0;
  for (const auto& x : s.vertices) index[x.v] = 0;
  std::vector<VoronoiSurface::Point> points;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (index[i] == 0) {
      index[i] = static_cast<std::uint32_t>(points.size());
      points.push_back(s.points[i]);
    }
  }
  s.points = std::move(points);
  for (auto& t : s.triangles) for (auto& v : t.v) v = index[v];
  for (auto& g : s.segments) for (auto& v : g.v) v = index[v];
  for (auto& x : s.vertices) x.v = index[x.v];
}

}  // namespace

std::function<bool(const CellView&)> voronoi_refinement(const PairFilter& filter,
                                                        const PolygonizeTolerances& tol) {
  const double abs_tol = tol.residual * scene_diagonal(filter.sites());
  return [&filter, abs_tol](const CellView& v) {
    if (v.labels.size() < 2 || !filter.keeps_any(v.labels)) return false;
    if (!filter.cell_may_hold(v)) return false;
    if (!v.exact()) return true;
    Solver solver(filter.sites(), abs_tol);
    CellAnalysis cell(solver, filter, v.corners, v.labels);
    return cell.solve() == CellStatus::kNotCanonical;
  };
}

VoronoiSurface polygonize(const TetGrid& grid, const PairFilter& filter,
                          const PolygonizeOptions& options, PolygonizeStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const Solver solver(filter.sites(), options.tolerances.residual * scene_diagonal(filter.sites()));
  const auto leaves = grid.leaves();
  constexpr std::size_t kBlock = 512;
  const std::size_t nblocks = (leaves.size() + kBlock - 1) / kBlock;
  std::vector<BlockOutput> blocks(nblocks);

  auto work = [&] {
    tbb::parallel_for(std::size_t(0), nblocks, [&](std::size_t bi) {
      BlockOutput& out = blocks[bi];
      std::unordered_map<PointKey, std::uint32_t, PointKeyHash> local;
      auto add = [&](const CellPoint& p) {
        auto [it, inserted] = local.try_emplace(p.key, static_cast<std::uint32_t>(out.points.size()));
        if (inserted) out.points.push_back(p);
        return it->second;
      };
      std::vector<LocalTriangle> tris;
      ElementCache cache;
      const std::size_t end = std::min(leaves.size(), (bi + 1) * kBlock);
      for (std::size_t li = bi * kBlock; li < end; ++li) {
        const CellView v = grid.view(leaves[li]);
        CellAnalysis cell(solver, filter, v.corners, v.labels, &cache);
        int ff = 0, fc = 0;
        const CellStatus status = cell.solve(&ff, &fc);
        if (status == CellStatus::kNoSurface) continue;
        ++out.surface;
        const bool fallback = status != CellStatus::kCanonical;
        if (fallback) {
          ++out.fallback;
        } else {
          ++out.canonical;
        }
        out.failed_faces += ff;
        out.failed_cells += fc;
        tris.clear();
        cell.triangles(tris);
        for (const LocalTriangle& t : tris) {
          VoronoiSurface::Triangle T;
          for (int k = 0; k < 3; ++k) T.v[k] = add(cell.point(t.v[k]));
          T.a = t.a;
          T.b = t.b;
          T.fallback = fallback || !cell.point(t.v[0]).exact || !cell.point(t.v[1]).exact ||
                       !cell.point(t.v[2]).exact;
          out.triangles.push_back(T);
        }
        cell.segments([&](int x, int y, const std::array<SiteId, 3>& g) {
          if (!cell.keeps_any_of(g)) return;
          if (filter.kind() == VoronoiFilter::kMedial &&
              !filter.inside(0.5 * (cell.point(x).position + cell.point(y).position))) {
            return;
          }
          VoronoiSurface::Segment s;
          s.v = {add(cell.point(x)), add(cell.point(y))};
          s.sites = g;
          s.fallback = fallback || !cell.point(x).exact || !cell.point(y).exact;
          out.segments.push_back(s);
        });
        if (cell.distinct() == 4) {
          const auto g = cell.all_labels_sorted();
          const CellPoint& p = cell.point(CellAnalysis::kCellIndex);
          bool kept = false;
          for (int x = 0; x < 4; ++x) {
            for (int y = x + 1; y < 4; ++y) kept = kept || filter.keep(g[x], g[y]);
          }
          if (kept && filter.inside(p.position)) {
            out.vertices.push_back({add(p), g, fallback || !p.exact});
          }
        }
      }
    });
  };
  run_with_threads(options.threads, work);

  // Weld blocks in leaf order by global keys: the numbering depends only on the grid.
  VoronoiSurface surface;
  std::unordered_map<PointKey, std::uint32_t, PointKeyHash> global;
  PolygonizeStats st;
  std::vector<std::uint32_t> remap;
  for (const BlockOutput& b : blocks) {
    remap.resize(b.points.size());
    for (std::size_t i = 0; i < b.points.size(); ++i) {
      const CellPoint& p = b.points[i];
      auto [it, inserted] =
          global.try_emplace(p.key, static_cast<std::uint32_t>(surface.points.size()));
      if (inserted) surface.points.push_back({p.position, p.distance, p.origin, p.exact});
      remap[i] = it->second;
    }
    for (VoronoiSurface::Triangle t : b.triangles) {
      for (auto& v : t.v) v = remap[v];
      surface.triangles.push_back(t);
    }
    for (VoronoiSurface::Segment seg : b.segments) {
      for (auto& v : seg.v) v = remap[v];
      surface.segments.push_back(seg);
    }
    for (VoronoiSurface::Vertex v : b.vertices) {
      v.v = remap[v.v];
      surface.vertices.push_back(v);
    }
    st.surface_cells += b.surface;
    st.canonical_cells += b.canonical;
    st.fallback_cells += b.fallback;
    st.failed_face_solves += b.failed_faces;
    st.failed_cell_solves += b.failed_cells;
  }
  if (filter.kind() == VoronoiFilter::kMedial) keep_inside_sheets(surface, filter, solver.tol());
  if (stats) {
    st.cells = grid.cells().size();
    st.leaves = leaves.size();
    st.triangles = surface.triangles.size();
    st.segments = surface.segments.size();
    st.vertices = surface.vertices.size();
    st.seconds_extract = elapsed(t0);
    st.seconds_total = st.seconds_extract;
    *stats = st;
  }
  return surface;
}

VoronoiSurface voronoi_diagram(const SiteSet& sites, const VoronoiOptions& options,
                               PolygonizeStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  // The medial filter's inside test: the certified generalized winding number.
  std::unique_ptr<WindingNumber> wn;
  if (options.filter == VoronoiFilter::kMedial) wn = std::make_unique<WindingNumber>(sites);
  const PairFilter filter(sites, options.filter, wn.get(), options.facet_angle_tolerance);
  TetGridOptions g;
  g.domain = options.domain;
  g.margin = options.margin;
  g.base_cubes = std::max(1, options.resolution);
  g.max_depth = options.max_depth;
  g.threads = options.polygonize.threads;
  if (options.uniform) {
    g.refine = [](const CellView&) { return true; };
  } else {
    g.refine = voronoi_refinement(filter, options.polygonize.tolerances);
  }
  const TetGrid grid(sites, g);
  const double seconds_grid = elapsed(t0);
  VoronoiSurface surface = polygonize(grid, filter, options.polygonize, stats);
  if (stats) {
    stats->seconds_grid = seconds_grid;
    stats->seconds_total = elapsed(t0);
  }
  return surface;
}

PlySoup sheets_to_ply(const VoronoiSurface& s, const SiteSet& sites) {
  PlySoup soup;
  soup.vertices.reserve(s.points.size());
  std::vector<double> distance;
  std::vector<std::uint32_t> exact;
  for (const auto& p : s.points) {
    soup.vertices.push_back(p.position);
    distance.push_back(p.distance);
    exact.push_back(p.exact ? 1u : 0u);
  }
  soup.vertex_properties.push_back({"distance", std::move(distance)});
  soup.vertex_properties.push_back({"exact", std::move(exact)});
  std::vector<std::uint32_t> sa, sb, ka, kb, oa, ob, fb;
  for (const auto& t : s.triangles) {
    soup.add_face({t.v[0], t.v[1], t.v[2]});
    sa.push_back(t.a);
    sb.push_back(t.b);
    ka.push_back(static_cast<std::uint32_t>(sites.kind(t.a)));
    kb.push_back(static_cast<std::uint32_t>(sites.kind(t.b)));
    oa.push_back(sites.owner(t.a));
    ob.push_back(sites.owner(t.b));
    fb.push_back(t.fallback ? 1u : 0u);
  }
  soup.face_properties = {{"site_a", std::move(sa)},   {"site_b", std::move(sb)},
                          {"kind_a", std::move(ka)},   {"kind_b", std::move(kb)},
                          {"object_a", std::move(oa)}, {"object_b", std::move(ob)},
                          {"fallback", std::move(fb)}};
  soup.comments.push_back("vorotet Voronoi sheets: kind 0 vertex, 1 edge, 2 face");
  return soup;
}

PlySoup edges_to_ply(const VoronoiSurface& s, const SiteSet&) {
  // Only the points the segments and vertices use, in first-use order.
  PlySoup soup;
  std::vector<std::uint32_t> index(s.points.size(), 0xFFFFFFFFu);
  std::vector<double> distance;
  std::vector<std::uint32_t> generators;
  auto use = [&](std::uint32_t v) {
    if (index[v] == 0xFFFFFFFFu) {
      index[v] = static_cast<std::uint32_t>(soup.vertices.size());
      soup.vertices.push_back(s.points[v].position);
      distance.push_back(s.points[v].distance);
      generators.push_back(3);
    }
    return index[v];
  };
  std::vector<std::uint32_t> a, b, c, fb;
  for (const auto& seg : s.segments) {
    soup.edges.push_back({use(seg.v[0]), use(seg.v[1])});
    a.push_back(seg.sites[0]);
    b.push_back(seg.sites[1]);
    c.push_back(seg.sites[2]);
    fb.push_back(seg.fallback ? 1u : 0u);
  }
  for (const auto& v : s.vertices) generators[use(v.v)] = 4;
  soup.vertex_properties.push_back({"distance", std::move(distance)});
  soup.vertex_properties.push_back({"generators", std::move(generators)});
  soup.edge_properties = {{"site_a", std::move(a)},
                          {"site_b", std::move(b)},
                          {"site_c", std::move(c)},
                          {"fallback", std::move(fb)}};
  soup.comments.push_back("vorotet Voronoi edges (3 generators) and vertices (generators 4)");
  return soup;
}

std::vector<VoronoiPolyline> voronoi_polylines(const VoronoiSurface& s) {
  // Group segments by generator triple (in order of first appearance), then walk each group.
  std::vector<VoronoiPolyline> out;
  std::map<std::array<SiteId, 3>, std::vector<std::uint32_t>> groups;
  std::vector<std::array<SiteId, 3>> order;
  for (std::uint32_t i = 0; i < s.segments.size(); ++i) {
    auto [it, inserted] = groups.try_emplace(s.segments[i].sites);
    if (inserted) order.push_back(s.segments[i].sites);
    it->second.push_back(i);
  }
  for (const auto& triple : order) {
    const auto& segs = groups[triple];
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> at;  // point -> segments
    for (std::uint32_t k : segs) {
      at[s.segments[k].v[0]].push_back(k);
      at[s.segments[k].v[1]].push_back(k);
    }
    std::unordered_map<std::uint32_t, bool> used;
    auto walk = [&](std::uint32_t start_seg, std::uint32_t start_point) {
      VoronoiPolyline line;
      line.sites = triple;
      line.points.push_back(start_point);
      std::uint32_t seg = start_seg, p = start_point;
      while (true) {
        used[seg] = true;
        const auto& sv = s.segments[seg].v;
        p = sv[0] == p ? sv[1] : sv[0];
        line.points.push_back(p);
        std::uint32_t next = 0xFFFFFFFFu;
        const auto& cand = at[p];
        if (cand.size() == 2) {
          for (std::uint32_t k : cand) {
            if (!used[k]) next = k;
          }
        }
        if (next == 0xFFFFFFFFu) break;
        seg = next;
      }
      line.closed = line.points.size() > 2 && line.points.front() == line.points.back();
      if (line.closed) line.points.pop_back();
      out.push_back(std::move(line));
    };
    // Open chains first (from points used once or more than twice), then loops.
    for (std::uint32_t k : segs) {
      for (std::uint32_t end : s.segments[k].v) {
        if (!used[k] && at[end].size() != 2) walk(k, end);
      }
    }
    for (std::uint32_t k : segs) {
      if (!used[k]) walk(k, s.segments[k].v[0]);
    }
  }
  return out;
}

}  // namespace voronoi
