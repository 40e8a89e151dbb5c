#include "offset/pockets.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

namespace medial::detail {

using voronoi::SiteId;
using voronoi::SiteKind;
using voronoi::Vec3;

namespace {

/// True when the projections on `n` of the points a[0..na) and of the corners x are apart by
/// more than `eps` (scaled by |n|).
bool apart_along(const Vec3& n, const Vec3* a, int na, const std::array<Vec3, 4>& x, double eps) {
  double amin = std::numeric_limits<double>::infinity(), amax = -amin;
  double xmin = amin, xmax = -amin;
  for (int i = 0; i < na; ++i) {
    const double p = n.dot(a[i]);
    amin = std::min(amin, p);
    amax = std::max(amax, p);
  }
  for (const Vec3& c : x) {
    const double p = n.dot(c);
    xmin = std::min(xmin, p);
    xmax = std::max(xmax, p);
  }
  const double slack = eps * n.norm();
  return amax < xmin - slack || xmax < amin - slack;
}

/// Separating axes of a convex site (1-3 points) and a tetrahedron: the tetrahedron's face
/// normals, the site's normal, and the cross products of their edges. An axis that degenerates
/// (parallel edges) is skipped, which only makes the answer "may meet" more often.
bool separated(const Vec3* a, int na, const std::array<Vec3, 4>& x, double eps) {
  static constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (const auto& f : kFaces) {
    if (apart_along((x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]), a, na, x, eps)) return true;
  }
  if (na == 3 && apart_along((a[1] - a[0]).cross(a[2] - a[0]), a, na, x, eps)) return true;
  for (int i = 0; i + 1 < na + (na == 3); ++i) {
    const Vec3 u = a[(i + 1) % na] - a[i];
    for (const auto& e : kEdges) {
      const Vec3 n = u.cross(x[e[1]] - x[e[0]]);
      if (n.squaredNorm() > 0.0 && apart_along(n, a, na, x, eps)) return true;
    }
  }
  return false;
}

}  // namespace

bool may_meet_input(const voronoi::SiteSet& sites, const voronoi::CellView& leaf, double eps) {
  std::array<Vec3, 4> x;
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < 4; ++k) {
    x[k] = leaf.corners[k]->position;
    c += 0.25 * x[k];
  }
  double rc = 0.0;  // the ball around c of radius rc holds the leaf
  for (const Vec3& p : x) rc = std::max(rc, (p - c).norm());
  for (const SiteId s : leaf.labels) {
    if (std::sqrt(sites.squared_distance(s, c)) > rc + eps) continue;
    const voronoi::Site& site = sites.site(s);
    const int na = site.kind == SiteKind::kVertex ? 1 : (site.kind == SiteKind::kEdge ? 2 : 3);
    Vec3 a[3];
    for (int i = 0; i < na; ++i) a[i] = sites.point(site.v[i]);
    if (!separated(a, na, x, eps)) return true;
  }
  return false;
}

bool balls_cover(const voronoi::CellView& leaf, std::span<const std::pair<Vec3, double>> samples,
                 double R, int far_side, bool sides_exact) {
  std::array<Vec3, 4> x;
  for (int k = 0; k < 4; ++k) x[k] = leaf.corners[k]->position;
  const Vec3 c = 0.25 * (x[0] + x[1] + x[2] + x[3]);
  for (int k = 0; k < 4; ++k) {
    std::array<Vec3, 8> part;
    int n = 0;
    part[n++] = x[k];
    part[n++] = c;
    for (int l = 0; l < 4; ++l) {
      if (l == k) continue;
      part[n++] = 0.5 * (x[k] + x[l]);
      part[n++] = (c * 4.0 - x[l]) / 3.0;  // the centroid of the face opposite l
    }
    bool covered = false;
    for (const auto& [y, sd] : samples) {
      const bool other = (sd < 0.0 ? -1 : 1) != far_side;
      if (other && !sides_exact) continue;
      const double rho = other ? R + std::abs(sd) : R - std::abs(sd);
      covered = rho > 0.0 && std::all_of(part.begin(), part.end(), [&](const Vec3& q) {
                  return (q - y).squaredNorm() <= rho * rho;
                });
      if (covered) break;
    }
    if (!covered) return false;
  }
  return true;
}

bool may_exceed(const voronoi::SiteSet& sites, const voronoi::CellView& leaf, double R) {
  // The rows: each corner's nearest site's distances at the four corners (distinct sites).
  std::array<std::array<double, 4>, 4> a;
  int m = 0;
  std::array<SiteId, 4> ids;
  int nids = 0;
  auto row = [&](const std::array<double, 4>& r) {
    if (std::all_of(r.begin(), r.end(), [R](double x) { return x <= R; })) return false;
    a[m++] = r;
    return true;
  };
  for (const voronoi::Corner* k : leaf.corners) {
    if (k->site == voronoi::kNoSite) return true;  // no bound
    if (std::find(ids.begin(), ids.begin() + nids, k->site) != ids.begin() + nids) continue;
    ids[nids++] = k->site;
    std::array<double, 4> r;
    for (int j = 0; j < 4; ++j) {
      r[j] = std::sqrt(sites.squared_distance(k->site, leaf.corners[j]->position));
    }
    if (!row(r)) return false;  // d <= d_s <= R over the leaf
  }
  // max over the simplex of min_i a_i . lambda: at a point where, on a face F of the simplex
  // (lambda zero off F), |F| of the rows are equal.
  for (unsigned F = 1; F < 16; ++F) {
    const int p = std::popcount(F);
    if (p > m) continue;
    int verts[4], nv = 0;
    for (int k = 0; k < 4; ++k) {
      if (F & (1u << k)) verts[nv++] = k;
    }
    for (unsigned S = 1; S < (1u << m); ++S) {
      if (std::popcount(S) != p) continue;
      int fs[4], nf = 0;
      for (int i = 0; i < m; ++i) {
        if (S & (1u << i)) fs[nf++] = i;
      }
      Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
      Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
      for (int c = 0; c < p; ++c) M(0, c) = 1.0;
      rhs(0) = 1.0;
      for (int r = 1; r < p; ++r) {
        for (int c = 0; c < p; ++c) M(r, c) = a[fs[0]][verts[c]] - a[fs[r]][verts[c]];
      }
      const auto lu = M.topLeftCorner(p, p).fullPivLu();
      if (!lu.isInvertible()) continue;  // a line of solutions: its ends are on smaller faces
      const Eigen::VectorXd lambda = lu.solve(rhs.head(p));
      if (lambda.minCoeff() < -1e-12) continue;
      double value = std::numeric_limits<double>::infinity();
      for (int i = 0; i < m; ++i) {
        double v = 0.0;
        for (int c = 0; c < p; ++c) v += lambda(c) * a[i][verts[c]];
        value = std::min(value, v);
      }
      if (value > R) return true;
    }
  }
  return false;
}

}  // namespace medial::detail
