// One leaf of the polygonizer: its points, the canonicity test, its sheet polygons.
#include "diagram/cell_analysis.h"

#include "diagram/planar_sheets.h"
#include "diagram/site_domains.h"

#include <cmath>

#include <Eigen/Dense>

namespace voronoi::diagram {

CellAnalysis::CellAnalysis(const Solver& solver, const PairFilter& filter,
                           const std::array<const Corner*, 4>& corners,
                           std::span<const SiteId> labels, ElementCache* cache)
    : solver_(solver.scoped(labels)), filter_(filter), labels_(labels), cache_(cache) {
  // Canonical corner order: ascending keys, so shared elements compute the same bits.
  std::array<int, 4> order{0, 1, 2, 3};
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return corners[a]->key < corners[b]->key; });
  for (int i = 0; i < 4; ++i) c_[i] = corners[order[i]];
  for (int i = 0; i < 4; ++i) {
    lab_[i] = filter.carriers().representative(c_[i]->site);
    if (std::find(V_.begin(), V_.begin() + nV_, lab_[i]) == V_.begin() + nV_) V_[nV_++] = lab_[i];
  }
  // The extra sites (up to one past kMaxExtras: then extras_dominated gives up).
  for (SiteId s : labels) {
    const SiteId r = filter.carriers().representative(s);
    if (!filter.flat(s) && std::find(V_.begin(), V_.begin() + nV_, r) == V_.begin() + nV_) {
      if (ne_ == kMaxExtras) {
        ++ne_;
        break;
      }
      extras_[ne_++] = s;
    }
  }
  corners_complete_ = ne_ == 0;
}

CellStatus CellAnalysis::solve(int* failed_faces, int* failed_cells) {
  if (nV_ < 2 || !any_kept_pair()) return CellStatus::kNoSurface;
  bool ok = true;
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
  if (ok && !corners_complete_) ok = extras_dominated();
  return ok ? CellStatus::kCanonical : CellStatus::kNotCanonical;
}

std::optional<CellAnalysis::Tangent> CellAnalysis::extra_tangent(int x) const {
  Vec3 centre = Vec3::Zero();
  for (int i = 0; i < 4; ++i) centre += 0.25 * c_[i]->position;
  return extra_tangent(x, centre);
}

std::optional<CellAnalysis::Tangent> CellAnalysis::extra_tangent(int x, const Vec3& centre) const {
  Tangent t;
  t.centre = centre;
  const Vec3 foot = solver_.sites().closest_point(extras_[x], t.centre);
  t.d0 = (t.centre - foot).norm();
  if (!(t.d0 > solver_.tol())) return std::nullopt;
  t.g = (t.centre - foot) / t.d0;
  return t;
}

bool CellAnalysis::extras_may_be_dominated() const {
  if (corners_complete_) return true;
  if (ne_ > kMaxExtras) return false;
  for (int x = 0; x < ne_; ++x) {
    const auto t = extra_tangent(x);
    if (!t) return extras_dominated_in_subcells();
    for (int i = 0; i < 4; ++i) {
      if (!(std::sqrt(c_[i]->sq_distance) < t->at(c_[i]->position) - solver_.tol())) {
        return extras_dominated_in_subcells();
      }
    }
  }
  return true;
}

bool CellAnalysis::extras_dominated() const {
  if (corners_complete_) return true;
  const SiteSet& sites = solver_.sites();
  if (ne_ > kMaxExtras) return false;
  auto pos = [&](int idx) -> const Vec3& {
    return idx < 4 ? c_[idx]->position : pt_[idx].position;
  };
  // The vertices of each corner label's piece.
  std::array<std::array<int, 15>, 4> piece;
  std::array<int, 4> np{};
  for (int k = 0; k < nV_; ++k) {
    const SiteId S = V_[k];
    for (int i = 0; i < 4; ++i) {
      if (lab_[i] == S) piece[k][np[k]++] = kCornerBase + i;
    }
    if (nV_ < 2) continue;
    for (int e = 0; e < 6; ++e) {
      const int i = kEdges[e][0], j = kEdges[e][1];
      if (lab_[i] != lab_[j] && (lab_[i] == S || lab_[j] == S)) piece[k][np[k]++] = kEdgeBase + e;
    }
    for (int f = 0; f < 4; ++f) {
      const int* fc = kFaces[f];
      const SiteId a = lab_[fc[0]], b = lab_[fc[1]], c = lab_[fc[2]];
      if (a != b && a != c && b != c && (a == S || b == S || c == S)) {
        piece[k][np[k]++] = kFaceBase + f;
      }
    }
    if (nV_ == 4) piece[k][np[k]++] = kCellIndex;
  }
  UpperSites cand;
  const int nc = upper_sites(cand);
  std::array<std::array<double, 15>, kMaxUpperSites> upper;  // [candidate][vertex of its piece]
  for (int q = 0; q < nc; ++q) {
    const int k = cand.owner[q];
    for (int v = 0; v < np[k]; ++v) {
      upper[q][v] = std::sqrt(sites.squared_distance(cand.site[q], pos(piece[k][v])));
    }
  }
  const auto& owner = cand.owner;
  const double tol = solver_.tol();
  bool pieces = true;
  for (int x = 0; x < ne_ && pieces; ++x) {
    const auto t = extra_tangent(x);
    if (!t) {
      pieces = false;
      break;
    }
    for (int k = 0; k < nV_ && pieces; ++k) {
      bool out = false;
      for (int q = 0; q < nc && !out; ++q) {
        if (owner[q] != k) continue;
        out = true;
        for (int v = 0; v < np[k] && out; ++v) {
          out = upper[q][v] < t->at(pos(piece[k][v])) - tol;
        }
      }
      pieces = out;
    }
  }
  return pieces || extras_dominated_in_subcells();
}

int CellAnalysis::upper_sites(UpperSites& out) const {
  const SiteSet& sites = solver_.sites();
  const Carriers& carriers = filter_.carriers();
  int n = 0;
  auto add = [&](int k, SiteId s) {
    if (n == kMaxUpperSites) return;
    out.site[n] = s;
    out.owner[n++] = k;
  };
  for (int k = 0; k < nV_; ++k) {
    const SiteId S = V_[k];
    if (!carriers.parts(S).empty()) {
      for (SiteId s : labels_) {
        if (sites.kind(s) == sites.kind(S) && carriers.representative(s) == S) add(k, s);
      }
    } else {
      add(k, S);
    }
  }
  return n;
}

bool CellAnalysis::extras_dominated_in_subcells() const {
  if (corners_complete_) return true;
  if (ne_ > kMaxExtras) return false;
  const SiteSet& sites = solver_.sites();
  const double tol = solver_.tol();
  UpperSites cand;
  const int nc = upper_sites(cand);
  std::array<std::array<Halfspace, kMaxDomainPlanes>, kMaxExtras> domain;
  std::array<int, kMaxExtras> nd{};
  for (int x = 0; x < ne_; ++x) nd[x] = site_domain(sites, extras_[x], domain[x]);
  using Tet = std::array<Vec3, 4>;
  // Depth first: 2 levels of 8 children (at most 73 tetrahedra).
  constexpr int kLevels = 2;
  std::array<std::pair<Tet, int>, 1 + 7 * kLevels + 1> stack;
  int top = 0;
  stack[top++] = {Tet{c_[0]->position, c_[1]->position, c_[2]->position, c_[3]->position}, 0};
  while (top > 0) {
    const auto [T, level] = stack[--top];
    const Vec3 centre = 0.25 * (T[0] + T[1] + T[2] + T[3]);
    bool proven = true;
    for (int x = 0; x < ne_ && proven; ++x) {
      // Out of the extra's domain: one of its planes has the four corners outside.
      bool outside = false;
      for (int k = 0; k < nd[x] && !outside; ++k) {
        outside = true;
        for (int v = 0; v < 4 && outside; ++v) outside = domain[x][k].at(T[v]) < -tol;
      }
      if (outside) continue;
      const auto t = extra_tangent(x, centre);
      if (!t) {
        proven = false;
        break;
      }
      bool out = false;
      for (int q = 0; q < nc && !out; ++q) {
        out = true;
        for (int v = 0; v < 4 && out; ++v) {
          out = std::sqrt(sites.squared_distance(cand.site[q], T[v])) < t->at(T[v]) - tol;
        }
      }
      proven = out;
    }
    if (proven) continue;
    if (level == kLevels) return false;
    const Vec3 m01 = 0.5 * (T[0] + T[1]), m02 = 0.5 * (T[0] + T[2]), m03 = 0.5 * (T[0] + T[3]);
    const Vec3 m12 = 0.5 * (T[1] + T[2]), m13 = 0.5 * (T[1] + T[3]), m23 = 0.5 * (T[2] + T[3]);
    for (const Tet& child :
         {Tet{T[0], m01, m02, m03}, Tet{T[1], m01, m12, m13}, Tet{T[2], m02, m12, m23},
          Tet{T[3], m03, m13, m23}, Tet{m02, m13, m01, m03}, Tet{m02, m13, m03, m23},
          Tet{m02, m13, m23, m12}, Tet{m02, m13, m12, m01}}) {
      stack[top++] = {child, level + 1};
    }
  }
  return true;
}

void CellAnalysis::triangles(std::vector<LocalTriangle>& out) const {
  for (int x = 0; x < nV_; ++x) {
    for (int y = x + 1; y < nV_; ++y) {
      if (filter_.keep(V_[x], V_[y])) sheet(V_[x], V_[y], out);
    }
  }
}

double CellAnalysis::sheet_deviation() const {
  const SiteSet& sites = solver_.sites();
  std::vector<LocalTriangle> tris;
  double worst = 0.0;
  for (int x = 0; x < nV_; ++x) {
    for (int y = x + 1; y < nV_; ++y) {
      if (!filter_.keep(V_[x], V_[y]) || planar_bisector(sites, V_[x], V_[y])) continue;
      tris.clear();
      sheet(V_[x], V_[y], tris);
      for (const LocalTriangle& t : tris) {
        worst = std::max(worst, chord_deviation(solver_, t.a, t.b, pt_[t.v[0]].position,
                                                pt_[t.v[1]].position, pt_[t.v[2]].position));
      }
    }
  }
  return worst;
}

template <std::size_t N>
bool CellAnalysis::on_diagram(const std::array<SiteId, N>& g, const Vec3& x, double d) const {
  for (SiteId s : g) {
    if (solver_.foot_gap(s, x) > solver_.tol()) return false;
  }
  for (int i = 0; i < nV_; ++i) {
    if (std::find(g.begin(), g.end(), V_[i]) != g.end()) continue;
    if (solver_.dist(V_[i], x) < d - solver_.tol()) return false;
  }
  return true;
}

void CellAnalysis::solve_edge(int e, int i, int j) {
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

bool CellAnalysis::from_cache(CellPoint& p) const {
  if (!cache_) return false;
  auto it = cache_->find(p.key);
  if (it == cache_->end()) return false;
  p.position = it->second.position;
  p.origin = it->second.origin;
  p.exact = it->second.exact;
  return true;
}

void CellAnalysis::to_cache(const CellPoint& p) const {
  if (cache_) cache_->emplace(p.key, CachedPoint{p.position, p.origin, p.exact});
}

template <std::size_t N>
bool CellAnalysis::try_snap(const std::array<SiteId, N>& g, std::initializer_list<int> boundary,
                            CellPoint& p) {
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

bool CellAnalysis::nearer(SiteId s, const CellPoint& p) const {
  return solver_.dist(s, p.position) < p.distance - solver_.tol();
}

template <std::size_t N>
void CellAnalysis::finish_point(CellPoint& p, const std::array<SiteId, N>& g) const {
  p.distance = solver_.dist(*std::min_element(g.begin(), g.end()), p.position);
  p.valid = p.exact && on_diagram(g, p.position, p.distance);
  p.present = true;
}

void CellAnalysis::solve_face(int f) {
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

void CellAnalysis::solve_face_uncached(int f) {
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

void CellAnalysis::solve_cell() {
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

Vec3 CellAnalysis::element_centroid(int i) const {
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

void CellAnalysis::sheet(SiteId A, SiteId B, std::vector<LocalTriangle>& out) const {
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
      if (seg[s][0] == cur)
        next = seg[s][1];
      else if (seg[s][1] == cur)
        next = seg[s][0];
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

}  // namespace voronoi::diagram
