// The convex polytope behind convex_medial_axis (internal to libmedial's convex/): the input
// validated, its coplanar triangles merged into facets exactly, its convexity tested exactly;
// errors that name the input's file, line and face.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "voronoi/scene.h"
#include "voronoi/status.h"

namespace medial::convex {

inline constexpr std::uint32_t kNone = 0xffffffffu;

/// The scene's files, comma separated.
std::string scene_files(const voronoi::Scene& scene);
/// An error naming the scene's files.
voronoi::Error scene_error(const voronoi::Scene& scene, voronoi::Status status,
                           std::string message);
/// An error located at scene triangle t: file, line and face index of its source.
voronoi::Error triangle_error(const voronoi::Scene& scene, voronoi::Status status, std::uint32_t t,
                              std::string message);

struct Polytope {
  std::vector<std::uint32_t> triangle_facet;
  std::vector<std::uint32_t> facet_triangle;  // one representative triangle per facet
  std::uint32_t inside_vertex = kNone;        // a vertex strictly below facet 0's plane
};

/// Validates the scene as one closed convex polytope and merges its facets (exact predicates):
/// kNoTriangles, kBadFace (a degenerate triangle), kNotConvex, ... naming the triangle.
voronoi::Error build_polytope(const voronoi::Scene& scene, Polytope& poly);

}  // namespace medial::convex
