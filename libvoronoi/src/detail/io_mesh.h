// Polygon triangulation and vertex welding for read_scene. See docs/input-formats.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "voronoi/scene.h"

namespace voronoi::detail {

/// Polygons with more corners than this are fan-triangulated without a simplicity test (the
/// test and ear clipping are quadratic in the corner count).
inline constexpr std::size_t kMaxEarClippingCorners = 4096;

/// Triangulates the polygon `corners` (indices into `points`, at least 4) by ear clipping in
/// the plane of its Newell normal, appending corners.size() - 2 triangles (in the polygon's
/// orientation) to `out`. A convex polygon gives the fan from its first corner. A polygon that
/// is degenerate (zero Newell normal), not simple in that plane, too large, or where clipping
/// stalls, is fan-triangulated instead; the return value is then false. Deterministic.
bool triangulate_polygon(std::span<const Vec3> points, std::span<const std::uint32_t> corners,
                         std::vector<Tri>& out);

/// Welding classes of `points` (in the caller's order): rep[i] is the lowest index j with i and
/// j in one class, so rep[i] <= i and rep[rep[i]] == rep[i]. With `distance` == 0, the classes
/// are exact duplicates (-0.0 == 0.0); with `distance` > 0, the connected components of "closer
/// than or at `distance`" (hash grid + union-find). Cost: linear for well-spread points.
std::vector<std::uint32_t> weld_classes(std::span<const Vec3> points, double distance);

}  // namespace voronoi::detail
