// CGAL as a benchmark peer (library vorotet_bench_cgal): the AABB tree's distance queries
// (bench_field) and alpha_wrap_3 (bench_offset). CGAL's headers stay in peer_cgal.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>

#include "bench/harness.h"
#include "voronoi/scene.h"

namespace vorotet_bench {

/// CGAL AABB tree of a scene's triangles (Epick) with accelerated distance queries, the
/// accelerator built up front. Queries are thread-safe once built.
class CgalAabbTree {
 public:
  /// Builds the tree over s.triangles (#T); O(#T log #T).
  explicit CgalAabbTree(const voronoi::Scene& s);
  ~CgalAabbTree();
  CgalAabbTree(const CgalAabbTree&) = delete;
  CgalAabbTree& operator=(const CgalAabbTree&) = delete;

  /// Unsigned distance from p to the nearest triangle.
  double distance(const voronoi::Vec3& p) const;
  /// Closest point and its triangle index.
  std::pair<voronoi::Vec3, std::uint32_t> closest(const voronoi::Vec3& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// CGAL::alpha_wrap_3 of the scene's triangles with `alpha` and `offset` (absolute lengths).
/// `m` receives the time and peak memory of the wrap itself; the soup has the wrap's vertices
/// in order and its triangles, outward.
Soup cgal_alpha_wrap(const voronoi::Scene& scene, double alpha, double offset, Measure& m);

}  // namespace vorotet_bench
