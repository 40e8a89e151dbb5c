#include "voronoi/geometry.h"

#include <cmath>

namespace voronoi {

std::string_view to_string(SiteKind k) {
  switch (k) {
    case SiteKind::kVertex: return "vertex";
    case SiteKind::kEdge: return "edge";
    case SiteKind::kFace: return "face";
  }
  return "unknown";
}

double squared_distance_segment(const Vec3& p, const Vec3& a, const Vec3& b, double* t_out) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  double t = 0.0;
  if (dd > 0.0) {
    t = (p - a).dot(d) / dd;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  }
  if (t_out) *t_out = t;
  const Vec3 c = t == 0.0 ? a : (t == 1.0 ? b : Vec3(a + t * d));
  return (p - c).squaredNorm();
}

bool open_segment_candidate(const Vec3& p, const Vec3& a, const Vec3& b, double& sq, Vec3& point) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  if (!(dd > 0.0)) return false;
  // The foot's side tests before the division (most segments offered fail them): s > 0 and
  // s < dd are implied by 0 < t < 1, which is then tested as before.
  const double s = (p - a).dot(d);
  if (!(s > 0.0 && s < dd)) return false;
  const double t = s / dd;
  if (!(t > 0.0 && t < 1.0)) return false;
  point = a + t * d;
  sq = (p - point).squaredNorm();
  return true;
}

bool open_triangle_candidate(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double& sq,
                             Vec3& point) {
  const Vec3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (!(nn > 0.0)) return false;
  // Strictly inside: p lies on the inner side of the three edge planes through n.
  if (!((b - a).cross(p - a).dot(n) > 0.0)) return false;
  if (!((c - b).cross(p - b).dot(n) > 0.0)) return false;
  if (!((a - c).cross(p - c).dot(n) > 0.0)) return false;
  const double h = (p - a).dot(n);
  point = p - (h / nn) * n;
  sq = h * h / nn;
  return true;
}

TriangleClosest closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3* v[3] = {&a, &b, &c};
  TriangleClosest best{a, (p - a).squaredNorm(), TriangleRegion::kVertexA};
  for (int i = 1; i < 3; ++i) {
    const double sq = (p - *v[i]).squaredNorm();
    if (sq < best.sq_distance) best = {*v[i], sq, static_cast<TriangleRegion>(i)};
  }
  for (int i = 0; i < 3; ++i) {
    double sq;
    Vec3 q;
    if (open_segment_candidate(p, *v[i], *v[(i + 1) % 3], sq, q) && sq < best.sq_distance) {
      best = {q, sq, static_cast<TriangleRegion>(3 + i)};
    }
  }
  double sq;
  Vec3 q;
  if (open_triangle_candidate(p, a, b, c, sq, q) && sq < best.sq_distance) {
    best = {q, sq, TriangleRegion::kFace};
  }
  return best;
}

double solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ra = a - p, rb = b - p, rc = c - p;
  const double la = ra.norm(), lb = rb.norm(), lc = rc.norm();
  const double num = ra.dot(rb.cross(rc));
  const double den = la * lb * lc + ra.dot(rb) * lc + rb.dot(rc) * la + rc.dot(ra) * lb;
  return 2.0 * std::atan2(num, den);
}

}  // namespace voronoi
