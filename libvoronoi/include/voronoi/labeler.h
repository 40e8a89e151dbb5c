// The sound cell labeler: which sites can own a point of a convex cell.
// Soundness proofs of every filter are in docs/labeling.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "voronoi/sites.h"

namespace voronoi {

/// Counters of what each filter dropped (for tuning and the stats of consumers).
struct LabelerCounters {
  std::uint64_t tested = 0;
  std::uint64_t dropped_region = 0;     ///< slab, prism, vertex cone, edge cone
  std::uint64_t dropped_bound = 0;      ///< affine lower bound above U(C)
  std::uint64_t dropped_dominated = 0;  ///< pairwise: some corner-bound site is nearer everywhere
  void add(const LabelerCounters& o) {
    tested += o.tested;
    dropped_region += o.dropped_region;
    dropped_bound += o.dropped_bound;
    dropped_dominated += o.dropped_dominated;
  }
};

/// Filters label sets for convex cells given by their corners (4 for a tetrahedron, 8 for a
/// box). If `parent` holds the label (DESIGN.md: the site whose relative interior holds the
/// closest point) of every point of the cell, so does the output: a superset of the sites whose
/// Voronoi region meets the cell. The output is a subset of `parent`, in the same order.
/// Immutable after construction; filter() is thread-safe.
class Labeler {
 public:
  /// Precomputes per-site data (unit directions, in-plane normals). `sites` must outlive it.
  explicit Labeler(const SiteSet& sites);

  /// Writes the kept subset of `parent` to `out` (cleared first). Cost O(|parent| * corners).
  /// `counters`, when given, accumulates what was dropped.
  /// `min_distance`, when given, receives a lower bound of the distance to the scene over the
  /// cell (the least affine lower bound of the kept sites; +inf when none is kept).
  void filter(std::span<const Vec3> corners, std::span<const SiteId> parent,
              std::vector<SiteId>& out, LabelerCounters* counters = nullptr,
              double* min_distance = nullptr) const;

  /// All site ids 0..n-1 (the root cell's list).
  std::vector<SiteId> all_sites() const;

  /// Absolute slack (a length) every filter gives towards keeping a site, covering rounding:
  /// 1e-12 * (largest absolute coordinate + bbox diagonal).
  double slack() const { return eps_; }

  const SiteSet& sites() const { return *sites_; }

 private:
  const SiteSet* sites_;
  double eps_ = 0.0;
  // Region data. Vertex: unit directions to the other ends of its edges. Edge: unit direction,
  // length, inner in-plane unit normals of its faces. Face: inward in-plane unit edge normals.
  std::vector<std::uint32_t> dir_offset_;
  std::vector<Vec3> dirs_;
  std::vector<double> edge_length_;
};

}  // namespace voronoi
