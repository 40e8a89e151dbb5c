// The in-cell complex of a leaf whose labels owning volume are all faces: the exact restricted
// diagram from halfspace clips, its vertices solved on their elements.
#include "diagram/cell_complex.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Dense>

#include "diagram/site_domains.h"

namespace voronoi::diagram {
namespace {

// Facets past which the complex is not built: its pieces multiply (tessellated hole rims), and
// on CAD parts those leaves were rejected more often than accepted.
constexpr int kMaxFacets = 4;
// Edges and vertices whose domains need clipping against T before the complex gives up.
constexpr int kMaxUndecided = 2;
// Pieces per leaf before the complex gives up (rejected).
constexpr int kMaxPieces = 24;
// Barycentric coordinates: at most kOn is on the element's boundary, at least kOff is off it;
// in between the vertex is too near a lower element to name it the same way as a neighbour.
constexpr double kOn = 1e-11, kOff = 1e-7;
// Distances, relative to the leaf's size h: a generator ties within kTie h; a site nearer than
// kGap h to tying is neither generator nor clearly farther.
constexpr double kTie = 1e-9, kGap = 1e-6;
// A sheet polygon of area at most kFlat h^2 has none (its vertices lie on one line).
constexpr double kFlat = 1e-14;

Halfspace minus(const Halfspace& a, const Halfspace& b) { return {a.n - b.n, a.c - b.c}; }

}  // namespace

CellComplex::CellComplex(const PairFilter& filter, const std::array<const Corner*, 4>& corners,
                         std::span<const SiteId> labels, double tol)
    : filter_(filter), tol_(tol) {
  // The cheap refusals first (most leaves the corner labels fail are refused here): an edge or
  // vertex nearest at a corner owns part of T (not affine), and more than kMaxFacets facets.
  const Carriers& carriers = filter.carriers();
  for (const Corner* c : corners) {
    if (!filter.flat(c->site) && filter.sites().kind(c->site) != SiteKind::kFace) return;
  }
  {
    std::array<SiteId, kMaxFacets> seen{};
    int n = 0;
    for (SiteId s : labels) {
      if (filter.flat(s) || filter.sites().kind(s) != SiteKind::kFace) continue;
      const SiteId r = carriers.representative(s);
      if (std::find(seen.begin(), seen.begin() + n, r) != seen.begin() + n) continue;
      if (n == kMaxFacets) return;
      seen[n++] = r;
    }
  }
  std::array<int, 4> order{0, 1, 2, 3};
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return corners[a]->key < corners[b]->key; });
  for (int i = 0; i < 4; ++i) {
    c_[i] = corners[order[i]];
    lab_[i] = carriers.representative(c_[i]->site);
  }
  origin_ = c_[0]->position;
  for (int i = 0; i < 4; ++i) p_[i] = c_[i]->position - origin_;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) h_ = std::max(h_, (p_[i] - p_[j]).norm());
  }
  eps_ = 1e-10 * h_;
  Eigen::Matrix3d E;
  for (int k = 0; k < 3; ++k) E.col(k) = p_[k + 1];
  to_bary_ = E.inverse();

  // The faces of each facet among the labels. An edge or vertex owns nothing of T when its
  // domain (diagram/site_domains.h) misses T (a convex crease seen from inside the solid);
  // otherwise its distance is not affine and the complex is not built.
  std::vector<std::pair<SiteId, SiteId>> faces;  // (representative, face)
  for (SiteId s : labels) {
    if (!filter.flat(s) && filter.sites().kind(s) == SiteKind::kFace) {
      faces.emplace_back(carriers.representative(s), s);
    }
  }
  std::sort(faces.begin(), faces.end());
  // Cheap tests first: a corner inside a domain meets it, one plane with every corner outside
  // misses it; the others are clipped after, when no label met T on the cheap test.
  std::vector<SiteId> undecided;
  std::array<Halfspace, kMaxDomainPlanes> domain;
  const double slack = 1e-9 * h_;
  auto local_domain = [&](SiteId s) {
    const int n = site_domain(filter.sites(), s, domain);
    for (int k = 0; k < n; ++k) domain[k].c += domain[k].n.dot(origin_);
    return n;
  };
  for (SiteId s : labels) {
    if (filter.flat(s) || filter.sites().kind(s) == SiteKind::kFace) continue;
    const int n = local_domain(s);
    bool separated = false;
    for (int k = 0; k < n && !separated; ++k) {
      separated = true;
      for (int i = 0; i < 4 && separated; ++i) separated = domain[k].at(p_[i]) < -slack;
    }
    if (separated) continue;
    for (int i = 0; i < 4; ++i) {
      int k = 0;
      while (k < n && domain[k].at(p_[i]) >= -slack) ++k;
      if (k == n) return;  // kNotExact
    }
    // Many undecided edges and vertices: one of them nearly always meets T (on fandisk, 98% of
    // the leaves with more than 8 had one), and clipping them costs more than the complex saves
    // (kMaxUndecided is where the CAD parts' time and fallback balanced).
    if (undecided.size() == static_cast<std::size_t>(kMaxUndecided)) return;
    undecided.push_back(s);
  }
  const ConvexPolytope tet = ConvexPolytope::tetrahedron(p_[0], p_[1], p_[2], p_[3]);
  for (SiteId s : undecided) {
    const int n = local_domain(s);
    ConvexPolytope in = tet;
    for (int k = 0; k < n && !in.empty(); ++k) in.clip(domain[k], slack);
    if (!in.empty()) return;  // kNotExact
  }
  std::vector<SiteId> group;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i;
    group.clear();
    while (j < faces.size() && faces[j].first == faces[i].first) group.push_back(faces[j++].second);
    if (!add_facet(faces[i].first, group)) {
      status_ = Status::kNotExact;
      return;
    }
    i = j;
  }
  // No kept pair among the facets: nothing to build.
  bool any_kept = false;
  for (std::size_t a = 0; a < domains_.size() && !any_kept; ++a) {
    for (std::size_t b = a + 1; b < domains_.size() && !any_kept; ++b) {
      any_kept = filter.keep(domains_[a].rep, domains_[b].rep);
    }
  }
  if (!any_kept) {
    status_ = Status::kNoSurface;
    incompatible_ = compare_faces();
    return;
  }
  status_ = Status::kRejected;
  // A corner where two kept carriers tie as the nearest: a sheet through a corner of T (a lattice
  // that the input's symmetry aligns with), which corner-label neighbours break by label order.
  for (int i = 0; i < 4; ++i) {
    const double d = std::sqrt(c_[i]->sq_distance);
    for (std::size_t a = 0; a < carriers_.size(); ++a) {
      const double da = carriers_[a].value.at(p_[i]);
      if (std::abs(da - d) > kTie * h_ || !in_domain(static_cast<int>(a), p_[i], kTie * h_)) {
        continue;
      }
      for (std::size_t b = a + 1; b < carriers_.size(); ++b) {
        if (carriers_[b].rep == carriers_[a].rep ||
            !filter_.keep(carriers_[a].rep, carriers_[b].rep)) {
          continue;
        }
        if (std::abs(carriers_[b].value.at(p_[i]) - d) <= kTie * h_ &&
            in_domain(static_cast<int>(b), p_[i], kTie * h_)) {
          return;
        }
      }
    }
  }
  std::vector<int> all(domains_.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  split(ConvexPolytope::tetrahedron(p_[0], p_[1], p_[2], p_[3]), all);
  if (!ok_) return;
  if (pairs_.empty()) {
    status_ = Status::kNoSurface;
    incompatible_ = compare_faces();
    return;
  }
  for (std::size_t k = 0; k < pairs_.size() && ok_; ++k) {
    for (const Vec3& x : candidates_[k]) {
      if (!classify(x, pairs_[k].first, pairs_[k].second)) break;
    }
  }
  if (!ok_ || !assemble()) {
    points_.clear();
    triangles_.clear();
    segments_.clear();
    vertices_.clear();
    return;
  }
  status_ = Status::kAccepted;
  incompatible_ = compare_faces();
}

unsigned CellComplex::compare_faces() const {
  unsigned mask = 0;
  for (int f = 0; f < 4; ++f) {
    const int* fc = kFaces[f];
    // What a corner-label cell puts on the face for the kept sheets: a point on each edge whose
    // corner labels are a kept pair, and with three labels their face point when one of their
    // pairs is kept; all with plain keys.
    std::vector<PointKey> expected;
    const SiteId A = lab_[fc[0]], B = lab_[fc[1]], C = lab_[fc[2]];
    for (int e = 0; e < 3; ++e) {
      const int i = fc[e == 2 ? 1 : 0], j = fc[e == 0 ? 1 : 2];
      if (lab_[i] != lab_[j] && filter_.keep(lab_[i], lab_[j])) {
        PointKey k;
        k.dim = 1;
        k.k = {c_[i]->key, c_[j]->key, 0, 0};
        expected.push_back(k);
      }
    }
    if (A != B && A != C && B != C &&
        (filter_.keep(A, B) || filter_.keep(A, C) || filter_.keep(B, C))) {
      expected.push_back(face_key(f));
    }
    std::size_t found = 0;
    bool same = true;
    for (const Vert& v : verts_) {
      bool on_face = v.dim <= 2;
      for (int k = 0; k <= v.dim && on_face; ++k) {
        on_face = v.corner[k] == fc[0] || v.corner[k] == fc[1] || v.corner[k] == fc[2];
      }
      if (!on_face) continue;
      ++found;
      same = same && std::find(expected.begin(), expected.end(), v.key) != expected.end();
    }
    if (!same || found != expected.size()) mask |= 1u << f;
  }
  return mask;
}

bool CellComplex::add_facet(SiteId rep, std::span<const SiteId> faces) {
  const SiteSet& sites = filter_.sites();
  auto local = [&](std::uint32_t v) -> Vec3 { return sites.point(v) - origin_; };
  const Site& r = sites.site(rep);
  const Vec3 a = local(r.v[0]);
  Vec3 n = (local(r.v[1]) - a).cross(local(r.v[2]) - a);
  if (!(n.norm() > 0.0)) return false;
  n.normalize();
  Domain d;
  d.rep = rep;
  d.plane = {n, -n.dot(a)};
  // Walls of every face; boundary edges of the union (edges of one face only) split pieces.
  std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, Halfspace>> edges;
  for (SiteId f : faces) {
    const Site& s = sites.site(f);
    std::array<Vec3, 3> v{local(s.v[0]), local(s.v[1]), local(s.v[2])};
    for (const Vec3& x : v) {
      if (std::abs(d.plane.at(x)) > tol_) return false;  // not planar: the model is not exact
    }
    std::array<Halfspace, 3> walls;
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = v[k];
      const Vec3& q = v[(k + 1) % 3];
      const Vec3& o = v[(k + 2) % 3];
      Vec3 side = n.cross(q - p);
      if (!(side.norm() > 0.0)) return false;
      side.normalize();
      if (side.dot(o - p) < 0.0) side = -side;
      walls[k] = {side, -side.dot(p)};
      const std::uint32_t i = s.v[k], j = s.v[(k + 1) % 3];
      edges.push_back({{std::min(i, j), std::max(i, j)}, walls[k]});
    }
    // A prism that one of its walls keeps off T never holds a point of it.
    bool misses = false;
    for (const Halfspace& w : walls) {
      double hi = -INFINITY;
      for (const Vec3& x : p_) hi = std::max(hi, w.at(x));
      misses = misses || hi <= eps_;
    }
    if (!misses) d.faces.push_back(walls);
  }
  if (d.faces.empty()) return true;  // the facet owns nothing of T
  std::sort(edges.begin(), edges.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  auto crosses = [&](const Halfspace& h) {
    bool above = false, below = false;
    for (const Vec3& x : p_) {
      const double s = h.at(x);
      above = above || s > eps_;
      below = below || s < -eps_;
    }
    return above && below;
  };
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j == i + 1 && crosses(edges[i].second)) d.walls.push_back(edges[i].second);
    i = j;
  }
  if (crosses(d.plane)) {
    d.plane_wall = static_cast<int>(d.walls.size());
    d.walls.push_back(d.plane);
  }
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3& x : p_) {
    lo = std::min(lo, d.plane.at(x));
    hi = std::max(hi, d.plane.at(x));
  }
  if (hi > eps_) {
    d.carrier[0] = static_cast<int>(carriers_.size());
    carriers_.push_back({rep, 1, d.plane});
  }
  if (lo < -eps_) {
    d.carrier[1] = static_cast<int>(carriers_.size());
    carriers_.push_back({rep, -1, {-d.plane.n, -d.plane.c}});
  }
  domains_.push_back(std::move(d));
  return true;
}

bool CellComplex::in_domain(int carrier, const Vec3& x, double slack) const {
  const Carrier& c = carriers_[carrier];
  if (c.value.at(x) < -slack) return false;
  for (const Domain& d : domains_) {
    if (d.rep != c.rep) continue;
    for (const auto& walls : d.faces) {
      if (walls[0].at(x) >= -slack && walls[1].at(x) >= -slack && walls[2].at(x) >= -slack) {
        return true;
      }
    }
  }
  return false;
}

void CellComplex::split(const ConvexPolytope& piece, const std::vector<int>& candidates) {
  if (!ok_ || piece.empty()) return;
  Vec3 centre = Vec3::Zero();
  int n = 0;
  for (const Polygon3& f : piece.faces()) {
    for (const Vec3& x : f) {
      centre += x;
      ++n;
    }
  }
  centre /= static_cast<double>(std::max(n, 1));
  const double slack = 1e-9 * h_;
  // Each candidate facet: off the piece, cut by one of its walls, or active on all of it.
  std::vector<std::pair<int, int>> active;  // (domain, carrier)
  std::vector<std::pair<int, int>> cut;     // (domain, crossing wall)
  for (int di : candidates) {
    const Domain& d = domains_[di];
    int crossing = -1;
    for (std::size_t k = 0; k < d.walls.size() && crossing < 0; ++k) {
      double lo, hi;
      piece.range(d.walls[k], lo, hi);
      if (lo < -eps_ && hi > eps_) crossing = static_cast<int>(k);
    }
    if (crossing >= 0) {
      // Split by the wall only if one of the facet's prisms may meet the piece at all (no
      // single wall of it keeps the piece off).
      bool meets = false;
      for (const auto& walls : d.faces) {
        bool out = false;
        for (const Halfspace& w : walls) {
          double lo, hi;
          piece.range(w, lo, hi);
          if (hi <= eps_) {
            out = true;
            break;
          }
        }
        if (!out) {
          meets = true;
          break;
        }
      }
      if (meets) cut.emplace_back(di, crossing);
      continue;
    }
    // No wall crosses: the piece is inside the facet's prisms or outside all of them.
    const int carrier = d.carrier[d.plane.at(centre) >= 0.0 ? 0 : 1];
    if (carrier < 0) continue;
    for (const auto& walls : d.faces) {
      if (walls[0].at(centre) >= -slack && walls[1].at(centre) >= -slack &&
          walls[2].at(centre) >= -slack) {
        active.emplace_back(di, carrier);
        break;
      }
    }
  }
  // A facet above an active one everywhere on the piece owns nothing of it and splits nothing.
  auto above = [&](int carrier, int self) {
    for (const auto& [di, r] : active) {
      if (r == self) continue;
      double lo, hi;
      piece.range(minus(carriers_[carrier].value, carriers_[r].value), lo, hi);
      if (lo > eps_) return true;
    }
    return false;
  };
  std::vector<int> next;
  std::vector<int> live;
  for (const auto& [di, carrier] : active) {
    if (above(carrier, carrier)) continue;
    next.push_back(di);
    live.push_back(carrier);
  }
  int split_domain = -1, split_wall = -1;
  for (const auto& [di, k] : cut) {
    const Domain& d = domains_[di];
    // Off its plane the piece has one side; a facet cut by its own plane stays.
    bool drop = false;
    if (k != d.plane_wall) {
      double lo, hi;
      piece.range(d.plane, lo, hi);
      const int side = lo >= -eps_ ? 0 : (hi <= eps_ ? 1 : -1);
      if (side >= 0 && d.carrier[side] >= 0) drop = above(d.carrier[side], -1);
    }
    if (drop) continue;
    next.push_back(di);
    if (split_domain < 0) {
      split_domain = di;
      split_wall = k;
    }
  }
  if (split_domain >= 0) {
    if (++pieces_ > kMaxPieces) {
      ok_ = false;
      return;
    }
    const Halfspace& w = domains_[split_domain].walls[split_wall];
    ConvexPolytope in = piece, out = piece;
    in.clip(w, eps_);
    out.clip({-w.n, -w.c}, eps_);
    std::sort(next.begin(), next.end());
    split(in, next);
    split(out, next);
    return;
  }
  if (live.empty()) {  // nothing of the sound set is nearest here: the model does not hold
    ok_ = false;
    return;
  }
  leaf(piece, std::move(live));
}

void CellComplex::leaf(const ConvexPolytope& piece, std::vector<int> live) {
  // A carrier above another one everywhere on the piece owns nothing of it. One that only
  // touches it from above stays: their sheet may lie on the piece's boundary, a plane the piece
  // was split by (the pieces on both sides then find it, and its vertices are merged by key).
  std::vector<int> won;
  for (int m : live) {
    bool dominated = false;
    for (int r : live) {
      if (r == m) continue;
      double lo, hi;
      piece.range(minus(carriers_[m].value, carriers_[r].value), lo, hi);
      if (lo > eps_) {
        dominated = true;
        break;
      }
    }
    if (!dominated) won.push_back(m);
  }
  for (std::size_t x = 0; x < won.size(); ++x) {
    for (std::size_t y = x + 1; y < won.size(); ++y) {
      const int a = std::min(won[x], won[y]), b = std::max(won[x], won[y]);
      const SiteId sa = carriers_[a].rep, sb = carriers_[b].rep;
      if (sa == sb || !filter_.keep(sa, sb)) continue;
      Polygon3 face = piece.section(minus(carriers_[a].value, carriers_[b].value), eps_);
      for (int r : won) {
        if (face.empty()) break;
        if (r != a && r != b) {
          face = clip_polygon(face, minus(carriers_[r].value, carriers_[a].value), eps_);
        }
      }
      if (face.empty()) continue;
      std::size_t k = 0;
      while (k < pairs_.size() && pairs_[k] != std::make_pair(a, b)) ++k;
      if (k == pairs_.size()) {
        pairs_.emplace_back(a, b);
        candidates_.emplace_back();
      }
      candidates_[k].insert(candidates_[k].end(), face.begin(), face.end());
    }
  }
}

bool CellComplex::classify(const Vec3& x, int a, int b) {
  const Vec3 l = to_bary_ * x;
  const std::array<double, 4> lambda{1.0 - l.sum(), l[0], l[1], l[2]};
  Vert v;
  int n = 0;
  for (int i = 0; i < 4; ++i) {
    if (lambda[i] <= kOn) continue;
    if (lambda[i] < kOff) return ok_ = false;
    v.corner[n++] = i;
  }
  v.dim = n - 1;
  if (v.dim < 1) return ok_ = false;  // a sheet through a corner
  // Generators: the carriers tying a and b here. More than the element takes is a degenerate
  // vertex of the input itself (four faces of a square prism tie along its axis): exact ties,
  // kept with all their generators.
  const double da = carriers_[a].value.at(x);
  for (int r = 0; r < static_cast<int>(carriers_.size()); ++r) {
    if (!in_domain(r, x, kTie * h_)) continue;
    const double dr = carriers_[r].value.at(x);
    if (std::abs(dr - da) <= kTie * h_) {
      if (v.count == kMaxGenerators) return ok_ = false;
      v.gen[v.count++] = r;
    } else if (dr < da + kGap * h_) {
      return ok_ = false;  // nearer, or too near to tell
    }
  }
  if (v.count < v.dim + 1) return true;  // inside a sheet's side or a Voronoi edge: not a vertex
  // On T's boundary only general position: a corner-label neighbour names such a point by its
  // own element and corner labels, which a degenerate vertex does not match.
  if (v.dim < 3 && v.count > v.dim + 1) return ok_ = false;
  std::array<SiteId, kMaxGenerators> reps;
  reps.fill(kNoSite);
  for (int k = 0; k < v.count; ++k) reps[k] = carriers_[v.gen[k]].rep;
  std::sort(reps.begin(), reps.begin() + v.count);
  if (std::adjacent_find(reps.begin(), reps.begin() + v.count) != reps.begin() + v.count) {
    return ok_ = false;
  }
  // The element's key; the generators join it unless they are its corner labels.
  v.key.dim = static_cast<std::uint8_t>(v.dim);
  std::array<SiteId, kMaxGenerators> corner_labels;
  corner_labels.fill(kNoSite);
  for (int k = 0; k <= v.dim; ++k) {
    v.key.k[k] = c_[v.corner[k]]->key;
    corner_labels[k] = lab_[v.corner[k]];
  }
  std::sort(corner_labels.begin(), corner_labels.begin() + v.dim + 1);
  if (corner_labels != reps) v.key.g = reps;
  for (const Vert& w : verts_) {
    if (w.key == v.key) return true;
  }
  if (!solve(v)) return ok_ = false;
  verts_.push_back(v);
  return true;
}

bool CellComplex::solve(Vert& v) const {
  // x = q + B y on the element; the generators' equalities l_0 = l_k, in least squares (their
  // count may exceed the element's dimension at a degenerate vertex).
  const Vec3& q = p_[v.corner[0]];
  Eigen::Matrix<double, 3, Eigen::Dynamic> B(3, v.dim);
  if (v.dim == 3) {
    B = Eigen::Matrix3d::Identity();
  } else {
    for (int k = 0; k < v.dim; ++k) B.col(k) = p_[v.corner[k + 1]] - q;
  }
  Eigen::MatrixXd A(v.count - 1, v.dim);
  Eigen::VectorXd rhs(v.count - 1);
  const Halfspace& l0 = carriers_[v.gen[0]].value;
  for (int k = 1; k < v.count; ++k) {
    const Halfspace f = minus(l0, carriers_[v.gen[k]].value);
    A.row(k - 1) = (f.n.transpose() * B);
    rhs[k - 1] = -f.at(q);
  }
  const auto qr = A.colPivHouseholderQr();
  if (qr.rank() < v.dim) return false;
  const Vec3 x = q + B * qr.solve(rhs);
  // In its element, on its generators' domains, no carrier nearer.
  const Vec3 l = to_bary_ * x;
  const std::array<double, 4> lambda{1.0 - l.sum(), l[0], l[1], l[2]};
  for (int k = 0; k <= v.dim; ++k) {
    if (lambda[v.corner[k]] < -1e-9) return false;
  }
  const double d = l0.at(x);
  if (!(d >= -tol_)) return false;
  for (int r = 0; r < static_cast<int>(carriers_.size()); ++r) {
    const bool generator =
        std::find(v.gen.begin(), v.gen.begin() + v.count, r) != v.gen.begin() + v.count;
    if (generator) {
      if (!in_domain(r, x, kTie * h_) || std::abs(carriers_[r].value.at(x) - d) > tol_) {
        return false;
      }
    } else if (in_domain(r, x, -kTie * h_) && carriers_[r].value.at(x) < d - tol_) {
      return false;
    }
  }
  v.x = x;
  return true;
}

bool CellComplex::assemble() {
  std::vector<int> index(verts_.size(), -1);
  auto point = [&](int w) -> std::uint32_t {
    if (index[w] < 0) {
      const Vert& v = verts_[w];
      CellPoint p;
      p.key = v.key;
      p.position = origin_ + v.x;
      p.distance = std::abs(carriers_[v.gen[0]].value.at(v.x));
      p.origin =
          v.dim == 1 ? PointOrigin::kEdge : (v.dim == 2 ? PointOrigin::kFace : PointOrigin::kCell);
      p.exact = p.valid = p.present = true;
      index[w] = static_cast<int>(points_.size());
      points_.push_back(p);
    }
    return static_cast<std::uint32_t>(index[w]);
  };
  auto has = [](const Vert& v, int c) {
    return std::find(v.gen.begin(), v.gen.begin() + v.count, c) != v.gen.begin() + v.count;
  };
  // Sheets: the vertices of each kept pair's convex polygon, in order around its normal.
  for (const auto& [a, b] : pairs_) {
    const SiteId sa = carriers_[a].rep, sb = carriers_[b].rep;
    Vec3 normal = carriers_[a].value.n - carriers_[b].value.n;  // from a's side to b's
    if (sa > sb) normal = -normal;
    std::vector<int> ring;
    Vec3 centre = Vec3::Zero();
    for (int w = 0; w < static_cast<int>(verts_.size()); ++w) {
      if (has(verts_[w], a) && has(verts_[w], b)) {
        ring.push_back(w);
        centre += verts_[w].x;
      }
    }
    if (ring.size() < 3) continue;  // a sheet of no area (two faces tying only along a line)
    centre /= static_cast<double>(ring.size());
    Vec3 u, v;
    plane_basis(normal, u, v);
    std::vector<std::pair<double, int>> by_angle;
    for (int w : ring) {
      const Vec3 r = verts_[w].x - centre;
      by_angle.emplace_back(std::atan2(r.dot(v), r.dot(u)), w);
    }
    std::sort(by_angle.begin(), by_angle.end());
    double area = 0.0;
    for (std::size_t k = 0; k < by_angle.size(); ++k) {
      const Vec3 r = verts_[by_angle[k].second].x - centre;
      const Vec3 t = verts_[by_angle[(k + 1) % by_angle.size()].second].x - centre;
      area += 0.5 * (r.dot(u) * t.dot(v) - r.dot(v) * t.dot(u));
    }
    if (area <= kFlat * h_ * h_) continue;  // no area: the vertices lie on one line
    for (std::size_t k = 1; k < by_angle.size(); ++k) {
      if (!(by_angle[k].first > by_angle[k - 1].first)) return false;
    }
    const std::uint32_t first = point(by_angle[0].second);
    for (std::size_t k = 1; k + 1 < by_angle.size(); ++k) {
      LocalTriangle t;
      t.v = {first, point(by_angle[k].second), point(by_angle[k + 1].second)};
      t.a = std::min(sa, sb);
      t.b = std::max(sa, sb);
      triangles_.push_back(t);
    }
  }
  // Voronoi edges: each kept triple's two endpoints; Voronoi vertices inside T.
  std::vector<std::pair<std::array<SiteId, 3>, int>> ends;
  for (int w = 0; w < static_cast<int>(verts_.size()); ++w) {
    const Vert& v = verts_[w];
    if (v.count < 3) continue;
    std::array<SiteId, kMaxGenerators> g;
    g.fill(kNoSite);
    for (int k = 0; k < v.count; ++k) g[k] = carriers_[v.gen[k]].rep;
    std::sort(g.begin(), g.begin() + v.count);
    bool kept = false;
    for (int i = 0; i < v.count; ++i) {
      for (int j = i + 1; j < v.count; ++j) kept = kept || filter_.keep(g[i], g[j]);
    }
    if (!kept) continue;
    if (v.dim == 3) vertices_.push_back({point(w), {g[0], g[1], g[2], g[3]}});
    // Every triple of its generators with a kept pair (at a degenerate vertex, several).
    for (int i = 0; i < v.count; ++i) {
      for (int j = i + 1; j < v.count; ++j) {
        for (int k = j + 1; k < v.count; ++k) {
          if (filter_.keep(g[i], g[j]) || filter_.keep(g[i], g[k]) || filter_.keep(g[j], g[k])) {
            ends.push_back({{g[i], g[j], g[k]}, w});
          }
        }
      }
    }
  }
  std::sort(ends.begin(), ends.end());
  for (std::size_t i = 0; i < ends.size();) {
    std::size_t j = i;
    while (j < ends.size() && ends[j].first == ends[i].first) ++j;
    if (j != i + 2) return false;  // a Voronoi edge must cross T from end to end
    segments_.push_back({point(ends[i].second), point(ends[i + 1].second), ends[i].first});
    i = j;
  }
  return true;
}

}  // namespace voronoi::diagram
