// The in-cell complex of a leaf: the restricted diagram of the piecewise-linear model from
// halfspace clips, its vertices solved on their elements from the exact distances.
#include "diagram/cell_complex.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include <Eigen/Dense>

#include "diagram/site_domains.h"

namespace voronoi::diagram {
namespace {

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

CellComplex::CellComplex(const PairFilter& filter, const Solver& solver,
                         const std::array<const Corner*, 4>& corners,
                         std::span<const SiteId> labels, Limits limits)
    : filter_(filter), solver_(solver.scoped(labels)), labels_(labels), tol_(solver.tol()) {
  // The cheap refusals first (most leaves the corner labels fail are refused here): under the
  // `all` filter an edge or vertex nearest at a corner, and more facets than the limits take.
  const Carriers& carriers = filter.carriers();
  const bool keeps_all = filter.kind() == VoronoiFilter::kAll;
  if (keeps_all) {
    for (const Corner* c : corners) {
      if (!filter.flat(c->site) && filter.sites().kind(c->site) != SiteKind::kFace) return;
    }
  }
  {
    std::array<SiteId, Limits::kWide.facets> seen{};
    int n = 0;
    for (SiteId s : labels) {
      if (filter.flat(s) || filter.sites().kind(s) != SiteKind::kFace) continue;
      const SiteId r = carriers.representative(s);
      if (std::find(seen.begin(), seen.begin() + n, r) != seen.begin() + n) continue;
      if (n == std::min(limits.facets, Limits::kWide.facets)) return;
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

  // The faces of each facet among the labels, and the edges and vertices whose domains
  // (diagram/site_domains.h) may meet T: one plane with every corner outside keeps most of them
  // off (a convex crease seen from inside the solid, anything far away).
  std::vector<std::pair<SiteId, SiteId>> faces;   // (representative, face)
  std::vector<std::pair<SiteId, SiteId>> curved;  // (representative, edge or vertex)
  for (SiteId s : labels) {
    if (!filter.flat(s) && filter.sites().kind(s) == SiteKind::kFace) {
      faces.emplace_back(carriers.representative(s), s);
    }
  }
  std::sort(faces.begin(), faces.end());
  std::array<Halfspace, kMaxDomainPlanes> domain;
  const double slack = 1e-9 * h_;
  for (SiteId s : labels) {
    if (filter.flat(s) || filter.sites().kind(s) == SiteKind::kFace) continue;
    const int n = site_domain(filter.sites(), s, domain);
    for (int k = 0; k < n; ++k) domain[k].c += domain[k].n.dot(origin_);
    bool separated = false;
    for (int k = 0; k < n && !separated; ++k) {
      separated = true;
      for (int i = 0; i < 4 && separated; ++i) separated = domain[k].at(p_[i]) < -slack;
    }
    if (separated) continue;
    // A corner inside the domain meets it; else clip T by it.
    bool meets = false;
    for (int i = 0; i < 4 && !meets; ++i) {
      int k = 0;
      while (k < n && domain[k].at(p_[i]) >= -slack) ++k;
      meets = k == n;
    }
    if (!meets) {
      ConvexPolytope in = ConvexPolytope::tetrahedron(p_[0], p_[1], p_[2], p_[3]);
      for (int k = 0; k < n && !in.empty(); ++k) in.clip(domain[k], slack);
      if (in.empty()) continue;
    }
    if (keeps_all) return;  // kNotExact
    curved.emplace_back(carriers.representative(s), s);
  }
  std::sort(curved.begin(), curved.end());
  int ncurved = 0;
  for (std::size_t i = 0; i < curved.size(); ++i) {
    ncurved += i == 0 || curved[i].first != curved[i - 1].first;
  }
  if (ncurved > limits.curved) return;  // kNotExact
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
  for (std::size_t i = 0; i < curved.size();) {
    std::size_t j = i;
    group.clear();
    while (j < curved.size() && curved[j].first == curved[i].first) {
      group.push_back(curved[j++].second);
    }
    add_curved(curved[i].first, group);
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
  // The kept sheets' traces on each face (boundary edges of a pair's triangles with both ends on
  // it), as (pair, point key, point key) with the keys in order.
  using Trace = std::tuple<SiteId, SiteId, PointKey, PointKey>;
  auto ordered = [](SiteId a, SiteId b, const PointKey& p, const PointKey& q) {
    auto key_less = [](const PointKey& x, const PointKey& y) {
      return std::tie(x.dim, x.k, x.g) < std::tie(y.dim, y.k, y.g);
    };
    return key_less(q, p) ? Trace{std::min(a, b), std::max(a, b), q, p}
                          : Trace{std::min(a, b), std::max(a, b), p, q};
  };
  auto trace_less = [](const Trace& x, const Trace& y) {
    const auto& [xa, xb, xp, xq] = x;
    const auto& [ya, yb, yp, yq] = y;
    return std::tie(xa, xb, xp.dim, xp.k, xp.g, xq.dim, xq.k, xq.g) <
           std::tie(ya, yb, yp.dim, yp.k, yp.g, yq.dim, yq.k, yq.g);
  };
  std::array<std::vector<Trace>, 4> found;
  {
    std::vector<std::tuple<SiteId, SiteId, std::uint32_t, std::uint32_t>> edges;
    for (const LocalTriangle& t : triangles_) {
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t u = std::min(t.v[k], t.v[(k + 1) % 3]);
        const std::uint32_t w = std::max(t.v[k], t.v[(k + 1) % 3]);
        edges.emplace_back(t.a, t.b, u, w);
      }
    }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      const auto& [a, b, u, w] = edges[i];
      const bool boundary = j == i + 1;
      i = j;
      if (!boundary) continue;
      const PointKey& p = points_[u].key;
      const PointKey& q = points_[w].key;
      for (int f = 0; f < 4; ++f) {
        const PointKey face = face_key(f);
        auto on = [&](const PointKey& x) {
          if (x.dim > 2) return false;
          for (int k = 0; k <= x.dim; ++k) {
            if (std::find(face.k.begin(), face.k.begin() + 3, x.k[k]) == face.k.begin() + 3) {
              return false;
            }
          }
          return true;
        };
        if (on(p) && on(q)) found[f].push_back(ordered(a, b, p, q));
      }
    }
  }
  unsigned mask = 0;
  for (int f = 0; f < 4; ++f) {
    const int* fc = kFaces[f];
    // What a corner-label cell puts on the face for the kept sheets: a point on each edge whose
    // corner labels are a kept pair, and with three labels their face point when one of their
    // pairs is kept; all with plain keys. Each pair's trace joins its edge points, or with three
    // labels each edge point to the face point.
    std::vector<PointKey> expected;
    std::vector<Trace> traces;
    const SiteId A = lab_[fc[0]], B = lab_[fc[1]], C = lab_[fc[2]];
    const bool three = A != B && A != C && B != C &&
                       (filter_.keep(A, B) || filter_.keep(A, C) || filter_.keep(B, C));
    std::vector<std::pair<SiteId, SiteId>> edge_pairs;
    for (int e = 0; e < 3; ++e) {
      const int i = fc[e == 2 ? 1 : 0], j = fc[e == 0 ? 1 : 2];
      if (lab_[i] != lab_[j] && filter_.keep(lab_[i], lab_[j])) {
        PointKey k;
        k.dim = 1;
        k.k = {c_[i]->key, c_[j]->key, 0, 0};
        expected.push_back(k);
        edge_pairs.emplace_back(lab_[i], lab_[j]);
      }
    }
    if (three) {
      expected.push_back(face_key(f));
      for (std::size_t e = 0; e < edge_pairs.size(); ++e) {
        traces.push_back(
            ordered(edge_pairs[e].first, edge_pairs[e].second, expected[e], face_key(f)));
      }
    } else if (edge_pairs.size() == 2) {
      traces.push_back(
          ordered(edge_pairs[0].first, edge_pairs[0].second, expected[0], expected[1]));
    }
    std::size_t on_face = 0;
    bool same = true;
    for (const Vert& v : verts_) {
      bool on = v.dim <= 2;
      for (int k = 0; k <= v.dim && on; ++k) {
        on = v.corner[k] == fc[0] || v.corner[k] == fc[1] || v.corner[k] == fc[2];
      }
      if (!on) continue;
      ++on_face;
      same = same && std::find(expected.begin(), expected.end(), v.key) != expected.end();
    }
    // The traces too: the same points can be joined otherwise (a sheet that passes the face
    // point by, where the corner labels' sheet goes through it).
    std::sort(traces.begin(), traces.end(), trace_less);
    std::sort(found[f].begin(), found[f].end(), trace_less);
    const bool same_traces = std::equal(
        traces.begin(), traces.end(), found[f].begin(), found[f].end(),
        [&](const Trace& x, const Trace& y) { return !trace_less(x, y) && !trace_less(y, x); });
    if (!same || on_face != expected.size() || !same_traces) mask |= 1u << f;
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
    if (!misses) d.parts.emplace_back(walls.begin(), walls.end());
  }
  if (d.parts.empty()) return true;  // the facet owns nothing of T
  std::sort(edges.begin(), edges.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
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
    carriers_.push_back({rep, 1, d.plane, false, static_cast<int>(domains_.size())});
  }
  if (lo < -eps_) {
    d.carrier[1] = static_cast<int>(carriers_.size());
    carriers_.push_back(
        {rep, -1, {-d.plane.n, -d.plane.c}, false, static_cast<int>(domains_.size())});
  }
  domains_.push_back(std::move(d));
  return true;
}

void CellComplex::add_curved(SiteId rep, std::span<const SiteId> parts) {
  const SiteSet& sites = filter_.sites();
  Domain d;
  d.rep = rep;
  std::array<Halfspace, kMaxDomainPlanes> domain;
  for (SiteId s : parts) {
    const int n = site_domain(sites, s, domain);
    auto& part = d.parts.emplace_back();
    for (int k = 0; k < n; ++k)
      part.push_back({domain[k].n, domain[k].c + domain[k].n.dot(origin_)});
  }
  // The walls: every plane of a part that crosses T, except one two parts share from either side
  // (between two edges of a chain).
  auto opposite = [&](const Halfspace& a, const Halfspace& b) {
    return (a.n + b.n).norm() <= 1e-12 && std::abs(a.c + b.c) <= eps_;
  };
  for (std::size_t i = 0; i < d.parts.size(); ++i) {
    for (const Halfspace& w : d.parts[i]) {
      if (!crosses(w)) continue;
      bool inner = false;
      for (std::size_t j = 0; j < d.parts.size() && !inner; ++j) {
        if (j == i) continue;
        for (const Halfspace& o : d.parts[j]) inner = inner || opposite(w, o);
      }
      if (!inner) d.walls.push_back(w);
    }
  }
  // The model: the interpolant at the corners of the distance to the site's line or point.
  const Site& r = sites.site(rep);
  const Vec3 a = sites.point(r.v[0]) - origin_;
  Vec3 u = Vec3::Zero();
  if (r.kind == SiteKind::kEdge) u = (sites.point(r.v[1]) - origin_ - a).normalized();
  std::array<double, 4> dist;
  for (int i = 0; i < 4; ++i) {
    Vec3 x = p_[i] - a;
    x -= x.dot(u) * u;
    dist[i] = x.norm();
  }
  const Vec3 rise(dist[1] - dist[0], dist[2] - dist[0], dist[3] - dist[0]);
  d.carrier[0] = static_cast<int>(carriers_.size());
  carriers_.push_back(
      {rep, 1, {to_bary_.transpose() * rise, dist[0]}, true, static_cast<int>(domains_.size())});
  domains_.push_back(std::move(d));
}

bool CellComplex::crosses(const Halfspace& h) const {
  bool above = false, below = false;
  for (const Vec3& x : p_) {
    const double s = h.at(x);
    above = above || s > eps_;
    below = below || s < -eps_;
  }
  return above && below;
}

bool CellComplex::in_domain(int carrier, const Vec3& x, double slack) const {
  const Carrier& c = carriers_[carrier];
  if (c.value.at(x) < -slack) return false;
  for (const auto& part : domains_[c.domain].parts) {
    if (std::all_of(part.begin(), part.end(),
                    [&](const Halfspace& w) { return w.at(x) >= -slack; })) {
      return true;
    }
  }
  return false;
}

void CellComplex::split(const ConvexPolytope& piece, const std::vector<int>& candidates) {
  if (!ok_ || piece.empty()) return;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& x : piece.vertices()) centre += x;
  centre /= static_cast<double>(std::max<std::size_t>(piece.vertices().size(), 1));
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
      for (const auto& part : d.parts) {
        bool out = false;
        for (const Halfspace& w : part) {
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
    for (const auto& part : d.parts) {
      if (std::all_of(part.begin(), part.end(),
                      [&](const Halfspace& w) { return w.at(centre) >= -slack; })) {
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
  const std::array<double, 4> lambda = barycentric(x);
  Vert v;
  v.partner.fill(-1);
  int n = 0;
  for (int i = 0; i < 4; ++i) {
    if (lambda[i] <= kOn) continue;
    if (lambda[i] < kOff) return ok_ = false;
    v.corner[n++] = i;
  }
  v.dim = n - 1;
  if (v.dim < 1) return ok_ = false;  // a sheet through a corner
  // Generators: the carriers tying a and b here; both sides of a facet's plane on it (the
  // surface, where a sheet ends on a crease) stand for one site. More sites than the element
  // takes is a degenerate vertex of the input itself (four faces of a square prism tie along
  // its axis): exact ties, kept with all their generators.
  const double da = carriers_[a].value.at(x);
  const int n_carriers = static_cast<int>(carriers_.size());
  auto is_gen = [&](int r) {
    return std::find(v.gen.begin(), v.gen.begin() + v.count, r) != v.gen.begin() + v.count;
  };
  for (int r = 0; r < n_carriers; ++r) {
    if (!in_domain(r, x, kTie * h_)) continue;
    if (std::abs(carriers_[r].value.at(x) - da) <= kTie * h_) {
      if (v.count == kMaxTies) return ok_ = false;
      v.gen[v.count++] = r;
    }
  }
  // A curved generator's model ends on the walls it shares with the sites of its closure (and a
  // face's on those it shares with its edges), where their true distances are equal though
  // their models are not: a point on such a wall has both as generators. (Equal to second
  // order across it, so kGap h separates a wall from a domain corner that merely touches.)
  const Vec3 X = origin_ + x;
  for (int k = 0, n0 = v.count; k < n0; ++k) {
    const Carrier& g = carriers_[v.gen[k]];
    double dg = -1.0;
    for (int r = 0; r < n_carriers; ++r) {
      const Carrier& c = carriers_[r];
      if (!(g.curved || c.curved) || c.rep == g.rep || is_gen(r) ||
          !filter_.carriers().incident(g.rep, c.rep) || !in_domain(r, x, kTie * h_)) {
        continue;
      }
      if (dg < 0.0) dg = solver_.phi(g.rep, X);
      if (std::abs(solver_.phi(c.rep, X) - dg) > kGap * h_) continue;
      if (v.count == kMaxTies) return ok_ = false;
      v.partner[v.count] = v.gen[k];
      v.gen[v.count++] = r;
      // The walls of either domain that x lies on: there the two distances are equal, but only
      // to second order, so the wall, not the equality, is the equation to solve.
      for (const Carrier* side : {&c, &g}) {
        for (const auto& part : domains_[side->domain].parts) {
          for (const Halfspace& w : part) {
            if (std::abs(w.at(x)) > kTie * h_) continue;
            bool known = false;
            for (int k2 = 0; k2 < v.nwalls && !known; ++k2) {  // both pass through x
              known = std::abs(std::abs(v.walls[k2].n.dot(w.n)) - 1.0) <= 1e-12;
            }
            if (known) continue;
            if (v.nwalls == static_cast<int>(v.walls.size())) return ok_ = false;
            v.walls[v.nwalls++] = w;
          }
        }
      }
    }
  }
  for (int r = 0; r < n_carriers; ++r) {
    if (is_gen(r) || !in_domain(r, x, kTie * h_)) continue;
    if (carriers_[r].value.at(x) < da + kGap * h_) return ok_ = false;  // nearer, or too near
  }
  std::array<SiteId, kMaxTies> reps;
  for (int k = 0; k < v.count; ++k) reps[k] = carriers_[v.gen[k]].rep;
  std::sort(reps.begin(), reps.begin() + v.count);
  v.sites = static_cast<int>(std::unique(reps.begin(), reps.begin() + v.count) - reps.begin());
  if (v.sites < v.dim + 1) return true;  // inside a sheet's side or a Voronoi edge: not a vertex
  // On T's boundary a degenerate vertex carries its generators in its key, which a corner-label
  // neighbour does not match: the faces it lies on are incompatible (compare_faces), so the
  // neighbours there polygonize by their complexes, which find the same point.
  if (v.sites > kMaxGenerators) return ok_ = false;
  v.reps.fill(kNoSite);
  std::copy(reps.begin(), reps.begin() + v.sites, v.reps.begin());
  // The element's key; the generators join it unless they are its corner labels.
  v.key.dim = static_cast<std::uint8_t>(v.dim);
  std::array<SiteId, kMaxGenerators> corner_labels;
  corner_labels.fill(kNoSite);
  for (int k = 0; k <= v.dim; ++k) {
    v.key.k[k] = c_[v.corner[k]]->key;
    corner_labels[k] = lab_[v.corner[k]];
  }
  std::sort(corner_labels.begin(), corner_labels.begin() + v.dim + 1);
  // (A degenerate vertex inside T with more than four keeps four in its key: it is T's own.)
  if (corner_labels != v.reps) std::copy(v.reps.begin(), v.reps.begin() + 4, v.key.g.begin());
  for (const Vert& w : verts_) {
    if (w.key == v.key) return true;
  }
  v.m = x;
  if (!solve(v)) return ok_ = false;
  verts_.push_back(v);
  return true;
}

bool CellComplex::solve(Vert& v) const {
  // x = q + B y on the element. Linear and exact: the facets' equalities l_0 = l_k (their count
  // may exceed the element's dimension at a degenerate vertex, and both sides of one facet tie on
  // its plane) and the shared walls the point lies on. When they fix the point they are solved
  // (least squares); else Newton on the exact distances of the sites they leave free, on the
  // subspace they leave, from the model's point.
  const Vec3& q = p_[v.corner[0]];
  Eigen::MatrixXd B(3, v.dim);
  if (v.dim == 3) {
    B = Eigen::Matrix3d::Identity();
  } else {
    for (int k = 0; k < v.dim; ++k) B.col(k) = p_[v.corner[k + 1]] - q;
  }
  std::vector<std::pair<Vec3, double>> rows;  // n.x + c = 0
  // The generators' sites fall into groups the linear equations tie together: the facets, and
  // each site tied by a wall to its partner's group. One site per group is left to Newton.
  std::array<int, kMaxTies> group;
  for (int k = 0; k < v.count; ++k) group[k] = k;
  auto find = [&](int k) {
    while (group[k] != k) k = group[k];
    return k;
  };
  auto index_of = [&](int carrier) {
    return static_cast<int>(std::find(v.gen.begin(), v.gen.begin() + v.count, carrier) -
                            v.gen.begin());
  };
  int first_flat = -1;
  for (int k = 0; k < v.count; ++k) {
    const Carrier& c = carriers_[v.gen[k]];
    if (!c.curved) {
      if (first_flat < 0) {
        first_flat = k;
      } else {
        const Halfspace f = minus(carriers_[v.gen[first_flat]].value, c.value);
        rows.emplace_back(f.n, f.c);
        group[find(k)] = find(first_flat);
      }
    }
    if (v.partner[k] >= 0) group[find(k)] = find(index_of(v.partner[k]));
  }
  // Carriers of one site (a facet's two sides) are one group too.
  for (int k = 0; k < v.count; ++k) {
    for (int j = 0; j < k; ++j) {
      if (carriers_[v.gen[j]].rep == carriers_[v.gen[k]].rep) group[find(k)] = find(j);
    }
  }
  std::array<SiteId, kMaxGenerators + 1> free_sites;
  int nfree = 0;
  if (first_flat >= 0) free_sites[nfree++] = carriers_[v.gen[first_flat]].rep;
  for (int k = 0; k < v.count; ++k) {
    if (find(k) != k || (first_flat >= 0 && find(first_flat) == k)) continue;
    if (nfree == kMaxGenerators + 1) return false;
    free_sites[nfree++] = carriers_[v.gen[k]].rep;
  }
  for (int k = 0; k < v.nwalls; ++k) rows.emplace_back(v.walls[k].n, v.walls[k].c);
  const std::array<double, 4> lambda = barycentric(v.m);
  Eigen::VectorXd y_model(v.dim);
  for (int k = 0; k < v.dim; ++k) y_model[k] = v.dim == 3 ? v.m[k] - q[k] : lambda[v.corner[k + 1]];
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(v.dim);
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(v.dim, v.dim);
  if (!rows.empty()) {
    Eigen::MatrixXd A(rows.size(), v.dim);
    Eigen::VectorXd rhs(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
      A.row(k) = rows[k].first.transpose() * B;
      rhs[k] = -(rows[k].first.dot(q) + rows[k].second);
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    const int rank = static_cast<int>(lu.rank());
    y0 = A.colPivHouseholderQr().solve(rhs);
    if (rank == v.dim) {
      if (!((A * y0 - rhs).cwiseAbs().maxCoeff() <= 1e-9 * h_)) return false;  // inconsistent
      N.resize(v.dim, 0);
    } else {
      N = lu.kernel();
    }
  }
  const int K = static_cast<int>(N.cols());
  if (K == 0) {
    v.x = q + B * y0;
  } else {
    // Newton: K equations, phi_0 = phi_s between the groups' sites (a facet's first).
    if (nfree != K + 1) return false;
    const auto& g = free_sites;
    const int ng = nfree;
    if (v.dim == 1 && rows.empty()) return solve_on_edge(v, g[0], g[1]) && in_element_on_diagram(v);
    const Eigen::VectorXd u0 = N.colPivHouseholderQr().solve(y_model - y0);
    if (!newton(v, origin_ + q + B * y0, B * N, std::span<const SiteId>(g.data(), ng), u0)) {
      return false;
    }
  }
  return in_element_on_diagram(v);
}

bool CellComplex::in_element_on_diagram(Vert& v) const {
  const std::array<double, 4> lambda = barycentric(v.x);
  for (int k = 0; k <= v.dim; ++k) {
    if (lambda[v.corner[k]] < -1e-9) return false;
  }
  return on_diagram(v);
}

bool CellComplex::solve_on_edge(Vert& v, SiteId a, SiteId b) const {
  // On a tet edge the squares of the carrier distances are quadratics in the parameter, so
  // d_a = d_b is a quadratic's root: the one nearest the model's point, confirmed by phi (both
  // feet in their sites). Newton stalls here where phi_a - phi_b is nearly flat along the edge.
  const Vec3 P = origin_ + p_[v.corner[0]], Q = origin_ + p_[v.corner[1]];
  const double t_model = barycentric(v.m)[v.corner[1]];
  std::array<double, 2> roots;
  const int n = solver_.carrier_roots(P, Q, a, b, roots);
  double best = -1.0;
  for (int k = 0; k < n; ++k) {
    if (!(roots[k] >= -1e-9 && roots[k] <= 1.0 + 1e-9)) continue;
    if (best < 0.0 || std::abs(roots[k] - t_model) < std::abs(best - t_model)) best = roots[k];
  }
  if (best < 0.0) return false;
  best = std::clamp(best, 0.0, 1.0);
  const Vec3 x = P + best * (Q - P);
  if (!(std::abs(solver_.phi(a, x) - solver_.phi(b, x)) <= tol_)) return false;
  v.x = x - origin_;
  return true;
}

bool CellComplex::newton(Vert& v, const Vec3& origin, const Eigen::MatrixXd& E,
                         std::span<const SiteId> g, Eigen::VectorXd u) const {
  auto run = [&]<int K>() {
    std::array<SiteId, K + 1> sites;
    std::copy(g.begin(), g.end(), sites.begin());
    const Eigen::Matrix<double, 3, K> EK = E;
    Eigen::Matrix<double, K, 1> uk = u;
    if (!solver_.newton<K>(sites, origin, EK, uk)) return false;
    v.x = origin + EK * uk - origin_;
    return true;
  };
  switch (E.cols()) {
    case 1:
      return run.template operator()<1>();
    case 2:
      return run.template operator()<2>();
    case 3:
      return run.template operator()<3>();
  }
  return false;
}

bool CellComplex::on_diagram(Vert& v) const {
  // Each generator's foot in its closed site, all equidistant, no label of the set nearer.
  const Vec3 x = origin_ + v.x;
  const auto reps_end = v.reps.begin() + v.sites;
  double lo = INFINITY, hi = -INFINITY;
  for (auto r = v.reps.begin(); r != reps_end; ++r) {
    double gap = 0.0;
    const double d = solver_.phi(*r, x, nullptr, &gap);
    if (gap > tol_) return false;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  if (hi - lo > tol_) return false;
  // Each label's site once (a facet's faces stand for it, its diagonals are no nearer), and
  // only when the distance to its carrier (plane, line or point), a lower bound, does not
  // already clear it.
  const Carriers& carriers = filter_.carriers();
  std::array<SiteId, 64> seen;
  std::size_t nseen = 0;
  for (SiteId s : labels_) {
    const SiteId r = carriers.representative(s);
    if (std::find(v.reps.begin(), reps_end, r) != reps_end) continue;
    if (std::find(seen.begin(), seen.begin() + nseen, r) != seen.begin() + nseen) continue;
    if (nseen < seen.size()) seen[nseen++] = r;
    if ((x - solver_.carrier_foot(r, x)).norm() >= lo - tol_) continue;  // a lower bound
    if (solver_.dist(r, x) < lo - tol_) return false;
  }
  v.d = lo;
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
      p.distance = v.d;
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
  // A planar sheet's triangle is on the diagram inside too, not only at its corners: a curved
  // model (an interpolant, above its distance inside T) can miss a thin region of an edge or a
  // vertex that none of the sheet's vertices sees, and a facet's model ends at its labelled
  // faces' prisms. On the triangle the sheet's distance D is affine, and the squared distance to
  // a site's line or point (a lower bound of its distance) a quadratic: q = d^2 - D^2 is exact
  // from its values at the corners and edge midpoints, and the site is nowhere nearer where q's
  // minimum over the triangle (corners, edges, inside) is not below zero. A facet is sampled (a
  // check, not a proof). A curved site that generates a vertex of the sheet bounds it along a
  // curved Voronoi edge, whose chords are the tolerance's business, not this test's.
  auto clear_of_others = [&](const LocalTriangle& t, const std::vector<SiteId>& bounding) {
    const std::array<Vec3, 3> P{points_[t.v[0]].position, points_[t.v[1]].position,
                                points_[t.v[2]].position};
    const std::array<double, 3> D{points_[t.v[0]].distance, points_[t.v[1]].distance,
                                  points_[t.v[2]].distance};
    const double slack = 2.0 * (std::max({D[0], D[1], D[2]}) + tol_) * tol_;
    for (const Carrier& r : carriers_) {
      if (r.rep == t.a || r.rep == t.b) continue;
      if (r.curved && std::find(bounding.begin(), bounding.end(), r.rep) != bounding.end()) {
        continue;
      }
      if (!r.curved) {
        // A facet is exact only on the prisms of its faces among the labels; its distance
        // beyond them (to its boundary) is checked at the triangle's centroid and near its
        // corners (a sample, not a proof).
        for (const Vec3& w : {Vec3(1 / 3.0, 1 / 3.0, 1 / 3.0), Vec3(0.8, 0.1, 0.1),
                              Vec3(0.1, 0.8, 0.1), Vec3(0.1, 0.1, 0.8)}) {
          const Vec3 x = w[0] * P[0] + w[1] * P[1] + w[2] * P[2];
          if (solver_.dist(r.rep, x) < w[0] * D[0] + w[1] * D[1] + w[2] * D[2] - tol_) {
            return false;
          }
        }
        continue;
      }
      // q at the nodes (s, t): corners (0,0) (1,0) (0,1), midpoints (.5,0) (.5,.5) (0,.5).
      auto q = [&](double u, double w) {
        const Vec3 x = P[0] + u * (P[1] - P[0]) + w * (P[2] - P[0]);
        const double d = D[0] + u * (D[1] - D[0]) + w * (D[2] - D[0]);
        return (x - solver_.carrier_foot(r.rep, x)).squaredNorm() - d * d;
      };
      const double q0 = q(0, 0), q1 = q(1, 0), q2 = q(0, 1);
      const double q01 = q(0.5, 0), q12 = q(0.5, 0.5), q02 = q(0, 0.5);
      double lo = std::min({q0, q1, q2});
      // q(s, t) = c + bs s + bt t + ass s^2 + att t^2 + ast s t.
      const double c = q0;
      const double ass = 2.0 * (q1 + q0 - 2.0 * q01), att = 2.0 * (q2 + q0 - 2.0 * q02);
      const double bs = q1 - q0 - ass, bt = q2 - q0 - att;
      const double ast = 4.0 * (q12 - q01 - q02 + q0) - 0.0;
      auto at = [&](double u, double w) {
        return c + bs * u + bt * w + ass * u * u + att * w * w + ast * u * w;
      };
      // Each edge: x(tau) = A + tau (B - A) in (s, t).
      const std::array<std::array<double, 4>, 3> edges{{{0, 0, 1, 0}, {1, 0, 0, 1}, {0, 1, 0, 0}}};
      for (const auto& e : edges) {
        const double du = e[2] - e[0], dw = e[3] - e[1];
        const double a2 = ass * du * du + att * dw * dw + ast * du * dw;
        const double a1 = bs * du + bt * dw + 2.0 * ass * e[0] * du + 2.0 * att * e[1] * dw +
                          ast * (e[0] * dw + e[1] * du);
        if (a2 > 0.0) {
          const double tau = -a1 / (2.0 * a2);
          if (tau > 0.0 && tau < 1.0) lo = std::min(lo, at(e[0] + tau * du, e[1] + tau * dw));
        }
      }
      // Inside: the gradient's zero, when q is convex there.
      const double det = 4.0 * ass * att - ast * ast;
      if (ass > 0.0 && det > 0.0) {
        const double u = (-2.0 * att * bs + ast * bt) / det;
        const double w = (-2.0 * ass * bt + ast * bs) / det;
        if (u > 0.0 && w > 0.0 && u + w < 1.0) lo = std::min(lo, at(u, w));
      }
      if (lo < -slack) return false;
    }
    return true;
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
        centre += verts_[w].m;
      }
    }
    if (ring.size() < 3) continue;  // a sheet of no area (two faces tying only along a line)
    centre /= static_cast<double>(ring.size());
    Vec3 u, v;
    plane_basis(normal, u, v);
    std::vector<std::pair<double, int>> by_angle;
    for (int w : ring) {
      const Vec3 r = verts_[w].m - centre;
      by_angle.emplace_back(std::atan2(r.dot(v), r.dot(u)), w);
    }
    std::sort(by_angle.begin(), by_angle.end());
    double area = 0.0;
    for (std::size_t k = 0; k < by_angle.size(); ++k) {
      const Vec3 r = verts_[by_angle[k].second].m - centre;
      const Vec3 t = verts_[by_angle[(k + 1) % by_angle.size()].second].m - centre;
      area += 0.5 * (r.dot(u) * t.dot(v) - r.dot(v) * t.dot(u));
    }
    if (area <= kFlat * h_ * h_) continue;  // no area: the vertices lie on one line
    for (std::size_t k = 1; k < by_angle.size(); ++k) {
      if (!(by_angle[k].first > by_angle[k - 1].first)) return false;
    }
    // The sheet closes: each side of its polygon lies on a face of T or on a Voronoi edge (a
    // third site generates both ends). A side through T between two others is a piece of the
    // sheet the ring missed.
    for (std::size_t k = 0; k < by_angle.size(); ++k) {
      const Vert& u = verts_[by_angle[k].second];
      const Vert& w = verts_[by_angle[(k + 1) % by_angle.size()].second];
      unsigned corners = 0;
      for (int i = 0; i <= u.dim; ++i) corners |= 1u << u.corner[i];
      for (int i = 0; i <= w.dim; ++i) corners |= 1u << w.corner[i];
      if (corners != 0xFu) continue;
      bool third = false;
      for (int i = 0; i < u.sites && !third; ++i) {
        const SiteId s = u.reps[i];
        third = s != sa && s != sb &&
                std::find(w.reps.begin(), w.reps.begin() + w.sites, s) != w.reps.begin() + w.sites;
      }
      if (!third) return false;
    }
    const std::uint32_t first = point(by_angle[0].second);
    const bool curved = carriers_[a].curved || carriers_[b].curved;
    std::vector<SiteId> bounding;  // the sites the model ties at the sheet's vertices (not
                                   // those a shared wall ties)
    for (const auto& [angle, w] : by_angle) {
      const Vert& v = verts_[w];
      for (int k = 0; k < v.count; ++k) {
        if (v.partner[k] < 0) bounding.push_back(carriers_[v.gen[k]].rep);
      }
    }
    for (std::size_t k = 1; k + 1 < by_angle.size(); ++k) {
      LocalTriangle t;
      t.v = {first, point(by_angle[k].second), point(by_angle[k + 1].second)};
      t.a = std::min(sa, sb);
      t.b = std::max(sa, sb);
      // The solved points keep the model's order around the sheet: a fan triangle turned over
      // (a point on T's edge moved along it past its neighbours) is not the sheet.
      const Vec3& x0 = points_[t.v[0]].position;
      const Vec3 n = (points_[t.v[1]].position - x0).cross(points_[t.v[2]].position - x0);
      if (!(n.dot(normal) > 0.0)) return false;
      if (curved) {
        // And the true sheet's: the model's normal is off where a curved sheet nearly touches
        // the other side of its bisector (distances' gradients nearly equal).
        const Vec3 c = (x0 + points_[t.v[1]].position + points_[t.v[2]].position) / 3.0;
        Vec3 ga, gb;
        solver_.phi(t.a, c, &ga);
        solver_.phi(t.b, c, &gb);
        if (!(n.dot(ga - gb) > 0.0)) return false;
      }
      if (!curved && !clear_of_others(t, bounding)) return false;
      triangles_.push_back(t);
      if (curved) {
        deviation_ =
            std::max(deviation_, chord_deviation(solver_, t.a, t.b, x0, points_[t.v[1]].position,
                                                 points_[t.v[2]].position));
      }
    }
  }
  // Voronoi edges: each kept triple's two endpoints; Voronoi vertices inside T.
  std::vector<std::pair<std::array<SiteId, 3>, int>> ends;
  for (int w = 0; w < static_cast<int>(verts_.size()); ++w) {
    const Vert& v = verts_[w];
    if (v.sites < 3) continue;
    const std::array<SiteId, kMaxGenerators>& g = v.reps;
    bool kept = false;
    for (int i = 0; i < v.sites; ++i) {
      for (int j = i + 1; j < v.sites; ++j) kept = kept || filter_.keep(g[i], g[j]);
    }
    if (!kept) continue;
    if (v.dim == 3) {
      // A degenerate vertex names four of its sites: faces first (the kept sheets' sites).
      std::array<SiteId, kMaxGenerators> named = g;
      std::stable_sort(named.begin(), named.begin() + v.sites, [&](SiteId x, SiteId y) {
        return filter_.sites().kind(x) > filter_.sites().kind(y);
      });
      std::sort(named.begin(), named.begin() + 4);
      vertices_.push_back({point(w), {named[0], named[1], named[2], named[3]}});
    }
    // Every triple of its generators with a kept pair (at a degenerate vertex, several).
    for (int i = 0; i < v.sites; ++i) {
      for (int j = i + 1; j < v.sites; ++j) {
        for (int k = j + 1; k < v.sites; ++k) {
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
    // A Voronoi edge crosses T from end to end; one that only touches a degenerate vertex (a
    // triple of its sites that ties nowhere else) has no length.
    const Vert& first = verts_[ends[i].second];
    if (j == i + 1 && first.sites > first.dim + 1) {
      i = j;
      continue;
    }
    if (j != i + 2) return false;
    segments_.push_back({point(ends[i].second), point(ends[i + 1].second), ends[i].first});
    i = j;
  }
  return true;
}

}  // namespace voronoi::diagram
