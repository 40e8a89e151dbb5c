// Embree 3 as a benchmark peer (library vorotet_bench_embree): point queries over a triangle
// BVH (bench_field). Embree's headers stay in peer_embree.cpp.
#pragma once

#include <cstdint>
#include <limits>

#include "voronoi/scene.h"

struct RTCDeviceTy;
struct RTCSceneTy;

namespace vorotet_bench {

/// Embree 3 triangle BVH with point queries; the callback computes the exact double-precision
/// point-triangle distance (voronoi::closest_on_triangle on the scene's double vertices) and
/// shrinks the query radius. Embree holds float vertices and a float query point, so the radius
/// is padded by a relative 1e-6 of the coordinates' scale: culling never drops the triangle
/// that is closest in double precision. Queries are thread-safe once built.
class EmbreePeer {
 public:
  /// Builds the BVH of `s` (which must outlive this) with an Embree device of `threads` threads.
  EmbreePeer(const voronoi::Scene& s, int threads);
  ~EmbreePeer();
  EmbreePeer(const EmbreePeer&) = delete;
  EmbreePeer& operator=(const EmbreePeer&) = delete;

  /// A nearest triangle: squared distance, its index (ties: the smallest), the closest point.
  struct Answer {
    double sq = std::numeric_limits<double>::infinity();
    std::uint32_t triangle = std::numeric_limits<std::uint32_t>::max();
    voronoi::Vec3 point = voronoi::Vec3::Zero();
  };
  Answer closest(const voronoi::Vec3& p) const;
  double distance(const voronoi::Vec3& p) const;

 private:
  const voronoi::Scene* scene_;
  RTCDeviceTy* device_ = nullptr;
  RTCSceneTy* rtc_ = nullptr;
  float pad_ = 0.0f;
};

}  // namespace vorotet_bench
