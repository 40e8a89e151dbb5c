// The solves of the leaf polygonizer (internal to libvoronoi's diagram/): the region-aware
// distance phi of a site, the root of phi_A - phi_B on a tetrahedron edge, and the damped Newton
// on a face (three sites) or a cell (four). docs/polygonize.md has the equations.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include <Eigen/Dense>

#include "voronoi/detail/root_finding.h"
#include "voronoi/polygonize.h"
#include "voronoi/sites.h"
#include "voronoi/tet_grid.h"

namespace voronoi::diagram {

/// Corners of a tetrahedron's edges and faces, in the order the cell's points use.
inline constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
inline constexpr int kFaces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};

/// Index in kEdges of the edge between corners i < j.
inline int edge_index(int i, int j) {
  static constexpr int kIndex[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
  return kIndex[i][j];
}

/// Bounding-box diagonal of the sites' vertices (1 for none): the L of relative tolerances.
double scene_diagonal(const SiteSet& sites);

/// Global key of an output point: the element it was computed on (sorted corner keys).
struct PointKey {
  std::uint8_t dim = 0;
  std::array<CornerKey, 4> k{};
  /// The generators (ascending) of a point that is not the one its element's corner labels call
  /// for (diagram/cell_complex.h: one element may hold several); else all kNoSite.
  std::array<SiteId, 4> g{kNoSite, kNoSite, kNoSite, kNoSite};
  bool operator==(const PointKey& o) const { return dim == o.dim && k == o.k && g == o.g; }
};
struct PointKeyHash {
  std::size_t operator()(const PointKey& p) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull * (p.dim + 1);
    for (int i = 0; i <= p.dim; ++i) {
      h ^= p.k[i] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    }
    if (p.g[0] != kNoSite) {
      for (SiteId s : p.g) h ^= s + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

/// Distances to site closures and the solves on edges, faces and cells. With `carriers`, a face
/// that lies in a flat facet of several faces stands for the whole facet (the union of its
/// closed faces): its distance, phi and foot are the facet's.
class Solver {
 public:
  Solver(const SiteSet& sites, double tol, const Carriers* carriers = nullptr)
      : sites_(sites), tol_(tol), carriers_(carriers) {}

  /// A copy for one cell: a facet stands for its faces among `labels` only. The cell's sound set
  /// holds the part of a facet nearest to any point of the cell the facet is nearest to, so the
  /// bisectors in the cell are the same, at the cost of the cell's faces instead of the facet's.
  /// (More than kScope faces of facets in `labels`: whole facets.)
  Solver scoped(std::span<const SiteId> labels) const;

  double tol() const { return tol_; }
  /// Distance to the site's closure (the facet's, for a face of a facet).
  double dist(SiteId s, const Vec3& x) const;

  /// The region-aware distance phi_S = d_S + |f_S - c_S|: d_S the distance to the closed site,
  /// c_S its closest point, f_S the foot of x on the site's affine carrier (its point, line or
  /// plane); |f_S - c_S| is how far the foot lies outside the closed site. phi_S >= d_S, equal
  /// exactly where the foot lies in the closed site. Closure distances tie on whole regions
  /// (beyond an edge both its faces are as far as the edge); phi breaks those ties towards the
  /// site whose region it is, and keeps every true bisector (both feet in their closed sites)
  /// in its zero set. The penalty is linear in the foot's offset, so roots stay well posed.
  /// For a face of a facet: the least phi over the facet's faces (the one whose prism holds the
  /// foot gives the plane distance, which no other face's phi undercuts).
  double phi(SiteId s, const Vec3& x, Vec3* grad = nullptr, double* gap = nullptr) const;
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

  /// The foot of x on the site's affine carrier: its point, line or plane (of the site itself,
  /// not of the facet or chain it lies in).
  Vec3 carrier_foot(SiteId s, const Vec3& x) const;

  /// Squared distance to the site's carrier along x = p + t (q - p): coefficients of t^2, t, 1.
  std::array<double, 3> carrier_quadratic(SiteId s, const Vec3& p, const Vec3& q) const;

  /// Where the squared carrier distances of a and b are equal along x = p + t (q - p): the real
  /// roots t (0, 1 or 2, unordered) of the difference of their quadratics.
  int carrier_roots(const Vec3& p, const Vec3& q, SiteId a, SiteId b,
                    std::array<double, 2>& roots) const;

  /// Root of phi_A - phi_B on [p, q] (<= 0 at p, labelled A; >= 0 at q, labelled B): a
  /// parameter in [0, 1], exactly 0 or 1 when an endpoint already solves it within tol.
  double edge_root(const Vec3& p, const Vec3& q, SiteId a, SiteId b) const;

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
  // The closed sites a site stands for (Carriers::parts: a facet's faces, a chain's edges; in
  // a scoped copy those among the cell's labels), else empty.
  std::span<const SiteId> parts(SiteId s) const;
  double site_phi(SiteId s, const Vec3& x, Vec3* grad, double* gap) const;

  static constexpr int kScope = 48;

  const SiteSet& sites_;
  double tol_;
  const Carriers* carriers_;
  // Scoped copies: parts of multi-part carriers among the cell's labels, sorted by (carrier
  // representative, part); scope_size_ < 0 when not scoped.
  int scope_size_ = -1;
  std::array<SiteId, kScope> scope_rep_{};
  std::array<SiteId, kScope> scope_face_{};
};

/// How far the triangle (p0, p1, p2) is from the bisector of a and b: the largest
/// |phi_a - phi_b| over its gradient's length at its edge midpoints and centroid (a first-order
/// distance to the zero set).
double chord_deviation(const Solver& solver, SiteId a, SiteId b, const Vec3& p0, const Vec3& p1,
                       const Vec3& p2);

}  // namespace voronoi::diagram
