// The solves of the leaf polygonizer: phi, the carrier quadratic and the edge root.
#include "diagram/cell_solver.h"

#include <algorithm>
#include <cmath>

namespace voronoi::diagram {

double scene_diagonal(const SiteSet& sites) {
  Eigen::AlignedBox3d box;
  for (SiteId v = 0; v < sites.num_vertices(); ++v) box.extend(sites.point(v));
  return box.isEmpty() ? 1.0 : std::max((box.max() - box.min()).norm(), 1e-300);
}

Solver Solver::scoped(std::span<const SiteId> labels) const {
  Solver s(sites_, tol_, carriers_);
  if (carriers_ == nullptr) return s;
  std::array<std::pair<SiteId, SiteId>, kScope> pairs;
  int n = 0;
  for (SiteId l : labels) {
    if (carriers_->parts(l).empty()) continue;
    if (n == kScope) return s;  // too many: whole facets
    pairs[n++] = {carriers_->representative(l), l};
  }
  std::sort(pairs.begin(), pairs.begin() + n);
  for (int i = 0; i < n; ++i) {
    s.scope_rep_[i] = pairs[i].first;
    s.scope_face_[i] = pairs[i].second;
  }
  s.scope_size_ = n;
  return s;
}

std::span<const SiteId> Solver::parts(SiteId s) const {
  if (carriers_ == nullptr) return {};
  const auto all = carriers_->parts(s);
  if (all.empty() || scope_size_ < 0) return all;
  const auto first = std::lower_bound(scope_rep_.begin(), scope_rep_.begin() + scope_size_, s);
  const auto last = std::upper_bound(first, scope_rep_.begin() + scope_size_, s);
  if (first == last) return all;  // none of the carrier's parts in the cell's labels
  return {scope_face_.data() + (first - scope_rep_.begin()), std::size_t(last - first)};
}

double Solver::dist(SiteId s, const Vec3& x) const {
  const auto ps = parts(s);
  if (ps.empty()) return (x - sites_.closest_point(s, x)).norm();
  double best = INFINITY;
  for (SiteId f : ps) best = std::min(best, sites_.squared_distance(f, x));
  return std::sqrt(best);
}

double Solver::phi(SiteId s, const Vec3& x, Vec3* grad, double* gap) const {
  const auto faces = parts(s);
  if (faces.empty()) return site_phi(s, x, grad, gap);
  // Most evaluations have the foot inside one of the faces: then phi is that face's plane
  // distance, found by a containment test per face instead of a closest-point search. (A
  // chain's edges: the least phi over them, below.)
  if (sites_.kind(s) == SiteKind::kFace) {
    for (SiteId f : faces) {
      const Site& t = sites_.site(f);
      const Vec3& a = sites_.point(t.v[0]);
      const Vec3& b = sites_.point(t.v[1]);
      const Vec3& c = sites_.point(t.v[2]);
      const Vec3 n = (b - a).cross(c - a).normalized();
      const double h = n.dot(x - a);
      const Vec3 foot = x - h * n;
      if (n.dot((b - a).cross(foot - a)) >= 0.0 && n.dot((c - b).cross(foot - b)) >= 0.0 &&
          n.dot((a - c).cross(foot - c)) >= 0.0) {
        if (grad) *grad = h >= 0.0 ? n : Vec3(-n);
        if (gap) *gap = 0.0;
        return std::abs(h);
      }
    }
  }
  double best = INFINITY;
  for (SiteId f : faces) {
    Vec3 g;
    double gp;
    const double v = site_phi(f, x, &g, &gp);
    if (v < best) {
      best = v;
      if (grad) *grad = g;
      if (gap) *gap = gp;
    }
  }
  return best;
}

Vec3 Solver::carrier_foot(SiteId s, const Vec3& x) const {
  const Site& site = sites_.site(s);
  const Vec3& a = sites_.point(site.v[0]);
  switch (site.kind) {
    case SiteKind::kVertex:
      break;
    case SiteKind::kEdge: {
      const Vec3 u = (sites_.point(site.v[1]) - a).normalized();
      return a + (x - a).dot(u) * u;
    }
    case SiteKind::kFace: {
      const Vec3 n = (sites_.point(site.v[1]) - a).cross(sites_.point(site.v[2]) - a).normalized();
      return x - (x - a).dot(n) * n;
    }
  }
  return a;
}

double Solver::site_phi(SiteId s, const Vec3& x, Vec3* grad, double* gap) const {
  const Vec3 c = sites_.closest_point(s, x);
  const Vec3 f = carrier_foot(s, x);
  const Vec3 r = x - c;
  const Vec3 q = f - c;
  const double d = r.norm(), g = q.norm();
  if (grad) {
    *grad = (d > 0.0 ? Vec3(r / d) : Vec3::Zero()) + (g > 0.0 ? Vec3(q / g) : Vec3::Zero());
  }
  if (gap) *gap = g;
  return d + g;
}

std::array<double, 3> Solver::carrier_quadratic(SiteId s, const Vec3& p, const Vec3& q) const {
  const Site& site = sites_.site(s);
  const Vec3& a = sites_.point(site.v[0]);
  Vec3 w = p - a, e = q - p;
  switch (site.kind) {
    case SiteKind::kVertex:
      break;
    case SiteKind::kEdge: {
      const Vec3 u = (sites_.point(site.v[1]) - a).normalized();
      w -= w.dot(u) * u;
      e -= e.dot(u) * u;
      break;
    }
    case SiteKind::kFace: {
      const Vec3 n = (sites_.point(site.v[1]) - a).cross(sites_.point(site.v[2]) - a).normalized();
      const double s0 = n.dot(w), s1 = n.dot(e);
      return {s1 * s1, 2.0 * s0 * s1, s0 * s0};
    }
  }
  return {e.dot(e), 2.0 * w.dot(e), w.dot(w)};
}

int Solver::carrier_roots(const Vec3& p, const Vec3& q, SiteId a, SiteId b,
                          std::array<double, 2>& roots) const {
  const auto qa = carrier_quadratic(a, p, q), qb = carrier_quadratic(b, p, q);
  const double A = qa[0] - qb[0], B = qa[1] - qb[1], C = qa[2] - qb[2];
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
  return n;
}

double chord_deviation(const Solver& solver, SiteId a, SiteId b, const Vec3& p0, const Vec3& p1,
                       const Vec3& p2) {
  double worst = 0.0;
  for (const Vec3& q : {Vec3(0.5 * (p0 + p1)), Vec3(0.5 * (p1 + p2)), Vec3(0.5 * (p2 + p0)),
                        Vec3((p0 + p1 + p2) / 3.0)}) {
    Vec3 ga, gb;
    const double f = solver.phi(a, q, &ga) - solver.phi(b, q, &gb);
    const double g = (ga - gb).norm();
    worst = std::max(worst, g > 1e-3 ? std::abs(f) / g : std::abs(f) * 1e3);
  }
  return worst;
}

double Solver::edge_root(const Vec3& p, const Vec3& q, SiteId a, SiteId b) const {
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
    std::array<double, 2> roots;
    const int n = carrier_roots(p, q, a, b, roots);
    for (int k = 0; k < n; ++k) {
      const double t = roots[k];
      if (t > 0.0 && t < 1.0 && std::abs(f(t)) <= 1e-3 * tol_) return t;
    }
  }
  return illinois(f, f0, f1, 1e-3 * tol_);
}

}  // namespace voronoi::diagram
