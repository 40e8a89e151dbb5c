// Exact nearest feature queries: which site is nearest to a point, how far, and on which side.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "voronoi/defects.h"
#include "voronoi/scene.h"
#include "voronoi/sites.h"

namespace voronoi {

/// The answer for one query point p.
struct Nearest {
  double distance = 0.0;         ///< Euclidean distance from p to the union of the triangles
  double signed_distance = 0.0;  ///< negative inside (see SignMethod); == distance when unsigned
  Vec3 closest = Vec3::Zero();   ///< closest point of the union
  SiteId site = kNoSite;         ///< the site whose relative interior holds `closest`
  SiteKind kind = SiteKind::kVertex;
  std::uint32_t triangle = 0;    ///< lowest-index scene triangle holding the site
  std::uint32_t object = 0;      ///< owner object of the site
};

/// Reference answer by scanning every site: O(number of sites) per point. The oracle of tests.
/// Same kernel and tie-break as NearestQuery, so answers agree bit for bit.
Nearest nearest_brute_force(const SiteSet& sites, const Vec3& p);

/// Generalized winding number of p with respect to the face sites (1 inside a closed outward
/// surface, 0 outside, fractional near holes). Direct sum: O(faces) per point.
double winding_number_brute_force(const SiteSet& sites, const Vec3& p);

/// How NearestQuery finds candidates.
struct NearestOptions {
  /// Build the labeled tetrahedral grid (TetGrid) over the scene bbox grown by 5% of L: a query
  /// inside it locates its leaf and scans the leaf's sound label set. Points outside the grid,
  /// and every point when false, use a BVH over the sites. Answers are identical either way.
  bool use_grid = false;
  int grid_max_depth = 15;          ///< bisections of the grid (3 halve the cell size)
  std::size_t grid_max_labels = 12;  ///< refine leaves holding more sites than this
  int threads = 0;                   ///< for the grid build, <= 1024; 0 = TBB's default
};

/// kInvalidArgument naming the field when threads is outside [0, 1024] or grid_max_depth outside
/// [0, 60];
/// kOk otherwise. NearestQuery's precondition (it cannot return an error).
Error check_options(const NearestOptions& options);

/// Nearest-site queries. Thread-safe for concurrent queries once built. The sites (and the
/// scene they reference) must outlive it.
class NearestQuery {
 public:
  /// Builds the hierarchy over `sites`: O(n log n), plus the grid when options.use_grid.
  /// Precondition: check_options(options) is kOk.
  /// `sign` chooses how signed_distance gets its sign (DefectReport::sign_method picks the
  /// sound one for a scene).
  NearestQuery(const SiteSet& sites, SignMethod sign, const NearestOptions& options = {});
  ~NearestQuery();
  NearestQuery(NearestQuery&&) noexcept;
  NearestQuery& operator=(NearestQuery&&) noexcept;

  /// The nearest site of p, with its distance and signed distance. Precondition: finite p and
  /// at least one site.
  Nearest nearest(const Vec3& p) const;
  /// Unsigned part only (cheaper: no sign evaluation).
  Nearest nearest_unsigned(const Vec3& p) const;
  /// Signed answers for many points, in parallel (TBB); out[i] answers points[i]. The result
  /// does not depend on the thread count.
  std::vector<Nearest> nearest(std::span<const Vec3> points) const;
  /// Sign of p: -1 inside, +1 outside, 0 on the surface, given its nearest answer.
  int side(const Vec3& p, const Nearest& n) const;

  /// Every site whose bounding box comes within `radius` of `box` (ascending ids): with radius
  /// = max over the box's corners of d(corner, S) for any site S, a sound starting label set
  /// for the box (a site farther than that is beaten by S everywhere in the box).
  std::vector<SiteId> sites_near(const Eigen::AlignedBox3d& box, double radius) const;

  SignMethod sign_method() const { return sign_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const SiteSet* sites_;
  SignMethod sign_;
};

}  // namespace voronoi
