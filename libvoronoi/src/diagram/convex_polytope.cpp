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

// Appends the part of a convex polygon with h.at >= -eps to `out`, and the points where its
// boundary crosses h.at = 0 (with its own points within eps of it) to `crossings` when given.
void clip_into(std::span<const Vec3> poly, const Halfspace& h, double eps, std::vector<Vec3>& out,
               std::vector<Vec3>* crossings) {
  const std::size_t n = poly.size();
  if (n == 0) return;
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
}

}  // namespace

Polygon3 clip_polygon(const Polygon3& poly, const Halfspace& h, double eps,
                      std::vector<Vec3>* crossings) {
  Polygon3 out;
  out.reserve(poly.size() + 1);
  clip_into(poly, h, eps, out, crossings);
  if (out.size() < 3) out.clear();
  return out;
}

ConvexPolytope ConvexPolytope::tetrahedron(const Vec3& a, const Vec3& b, const Vec3& c,
                                           const Vec3& d) {
  ConvexPolytope p;
  p.points_ = {a, b, c, a, b, d, a, c, d, b, c, d};
  p.ends_ = {3, 6, 9, 12};
  p.vertices_ = {a, b, c, d};
  return p;
}

void ConvexPolytope::range(const Halfspace& h, double& lo, double& hi) const {
  lo = INFINITY;
  hi = -INFINITY;
  for (const Vec3& x : vertices_) {
    const double s = h.at(x);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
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

namespace {

// A monotone stand-in for atan2(y, x) in [0, 4): the order of directions, without atan2.
double pseudo_angle(double y, double x) {
  const double s = std::abs(x) + std::abs(y);
  if (s == 0.0) return 0.0;
  const double t = y / s;  // in [-1, 1]
  return x >= 0.0 ? (t >= 0.0 ? t : 4.0 + t) : 2.0 - t;
}

// Orders points lying on one plane (normal n) around their centroid into `out`, dropping points
// within eps of the previous one: the convex polygon they span when they are its vertices.
// `by_angle` is scratch.
void order_points(std::span<const Vec3> points, const Vec3& n, double eps,
                  std::vector<std::pair<double, Vec3>>& by_angle, Polygon3& out) {
  out.clear();
  if (points.size() < 3) return;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  Vec3 u, v;
  plane_basis(n, u, v);
  by_angle.clear();
  for (const Vec3& p : points) {
    const Vec3 r = p - centre;
    by_angle.emplace_back(pseudo_angle(r.dot(v), r.dot(u)), p);
  }
  std::sort(by_angle.begin(), by_angle.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [angle, p] : by_angle) {
    if (!out.empty() && (p - out.back()).norm() <= eps) continue;
    out.push_back(p);
  }
  while (out.size() > 1 && (out.front() - out.back()).norm() <= eps) out.pop_back();
  if (out.size() < 3) out.clear();
}

struct Scratch {
  std::vector<Vec3> points, cut, vertices;
  std::vector<std::uint32_t> ends;
  std::vector<std::pair<double, Vec3>> by_angle;
  Polygon3 cap;
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

void ConvexPolytope::clip(const Halfspace& h, double eps) {
  double lo, hi;
  range(h, lo, hi);
  if (ends_.empty() || lo >= -eps) return;
  if (hi <= eps) {
    points_.clear();
    ends_.clear();
    vertices_.clear();
    return;
  }
  Scratch& sc = scratch();
  sc.points.clear();
  sc.ends.clear();
  sc.cut.clear();
  // Each face clipped into the scratch, crossings collected.
  for (std::size_t f = 0; f < ends_.size(); ++f) {
    const std::size_t start = sc.points.size();
    clip_into(face(f), h, eps, sc.points, &sc.cut);
    if (sc.points.size() - start < 3) {
      sc.points.resize(start);
    } else {
      sc.ends.push_back(static_cast<std::uint32_t>(sc.points.size()));
    }
  }
  order_points(sc.cut, h.n, eps, sc.by_angle, sc.cap);
  // The vertices: those strictly on the kept side, and the cap's (which holds the ones on the
  // plane).
  sc.vertices.clear();
  for (const Vec3& x : vertices_) {
    if (h.at(x) > eps) sc.vertices.push_back(x);
  }
  sc.vertices.insert(sc.vertices.end(), sc.cap.begin(), sc.cap.end());
  if (!sc.cap.empty()) {
    sc.points.insert(sc.points.end(), sc.cap.begin(), sc.cap.end());
    sc.ends.push_back(static_cast<std::uint32_t>(sc.points.size()));
  }
  points_.assign(sc.points.begin(), sc.points.end());
  ends_.assign(sc.ends.begin(), sc.ends.end());
  vertices_.assign(sc.vertices.begin(), sc.vertices.end());
}

Polygon3 ConvexPolytope::section(const Halfspace& h, double eps) const {
  std::vector<Vec3>& points = scratch().cut;
  points.clear();
  for (std::size_t fi = 0; fi < ends_.size(); ++fi) {
    const std::span<const Vec3> f = face(fi);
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
  Polygon3 out;
  order_points(points, h.n, eps, scratch().by_angle, out);
  return out;
}

}  // namespace voronoi::diagram
