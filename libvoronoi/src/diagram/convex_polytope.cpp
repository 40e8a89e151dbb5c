// Small convex polytopes cut by halfspaces.
#include "diagram/convex_polytope.h"

#include <algorithm>
#include <cmath>

namespace voronoi::diagram {

namespace {

// The point of segment [a, b] where the affine value goes from sa to sb crosses zero.
Vec3 crossing(const Vec3& a, const Vec3& b, double sa, double sb) {
  const double t = std::clamp(sa / (sa - sb), 0.0, 1.0);
  return a + t * (b - a);
}

}  // namespace

Polygon3 clip_polygon(const Polygon3& poly, const Halfspace& h, double eps,
                      std::vector<Vec3>* crossings) {
  Polygon3 out;
  const std::size_t n = poly.size();
  if (n == 0) return out;
  out.reserve(n + 1);
  double sa = h.at(poly[n - 1]);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = poly[(i + n - 1) % n];
    const Vec3& b = poly[i];
    const double sb = h.at(b);
    const bool in_a = sa >= -eps, in_b = sb >= -eps;
    if (in_a != in_b) {
      const Vec3 x = crossing(a, b, sa, sb);
      out.push_back(x);
      if (crossings) crossings->push_back(x);
    }
    if (in_b) {
      out.push_back(b);
      if (crossings && sb <= eps) crossings->push_back(b);
    }
    sa = sb;
  }
  if (out.size() < 3) out.clear();
  return out;
}

ConvexPolytope ConvexPolytope::tetrahedron(const Vec3& a, const Vec3& b, const Vec3& c,
                                           const Vec3& d) {
  ConvexPolytope p;
  p.faces_ = {{a, b, c}, {a, b, d}, {a, c, d}, {b, c, d}};
  return p;
}

void ConvexPolytope::range(const Halfspace& h, double& lo, double& hi) const {
  lo = INFINITY;
  hi = -INFINITY;
  for (const Polygon3& f : faces_) {
    for (const Vec3& x : f) {
      const double s = h.at(x);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  }
}

void plane_basis(const Vec3& n, Vec3& u, Vec3& v) {
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(n[k]) < std::abs(n[axis])) axis = k;
  }
  u = n.cross(Vec3::Unit(axis)).normalized();
  v = n.normalized().cross(u);
}

Polygon3 order_on_plane(std::vector<Vec3> points, const Vec3& n, double eps) {
  if (points.size() < 3) return {};
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  Vec3 u, v;
  plane_basis(n, u, v);
  std::vector<std::pair<double, Vec3>> by_angle;
  by_angle.reserve(points.size());
  for (const Vec3& p : points) {
    const Vec3 r = p - centre;
    by_angle.emplace_back(std::atan2(r.dot(v), r.dot(u)), p);
  }
  std::sort(by_angle.begin(), by_angle.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  Polygon3 out;
  for (const auto& [angle, p] : by_angle) {
    if (!out.empty() && (p - out.back()).norm() <= eps) continue;
    out.push_back(p);
  }
  while (out.size() > 1 && (out.front() - out.back()).norm() <= eps) out.pop_back();
  if (out.size() < 3) out.clear();
  return out;
}

void ConvexPolytope::clip(const Halfspace& h, double eps) {
  double lo, hi;
  range(h, lo, hi);
  if (faces_.empty() || lo >= -eps) return;
  if (hi <= eps) {
    faces_.clear();
    return;
  }
  std::vector<Polygon3> kept;
  kept.reserve(faces_.size() + 1);
  std::vector<Vec3> cut;
  for (const Polygon3& f : faces_) {
    Polygon3 c = clip_polygon(f, h, eps, &cut);
    if (!c.empty()) kept.push_back(std::move(c));
  }
  Polygon3 cap = order_on_plane(std::move(cut), h.n, eps);
  if (!cap.empty()) kept.push_back(std::move(cap));
  faces_ = std::move(kept);
}

Polygon3 ConvexPolytope::section(const Halfspace& h, double eps) const {
  std::vector<Vec3> points;
  for (const Polygon3& f : faces_) {
    const std::size_t n = f.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& a = f[i];
      const Vec3& b = f[(i + 1) % n];
      const double sa = h.at(a), sb = h.at(b);
      if (std::abs(sa) <= eps) points.push_back(a);
      if ((sa < -eps && sb > eps) || (sa > eps && sb < -eps))
        points.push_back(crossing(a, b, sa, sb));
    }
  }
  return order_on_plane(std::move(points), h.n, eps);
}

}  // namespace voronoi::diagram
