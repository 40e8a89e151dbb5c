// The offsets' simplification on any triangle mesh: half-edge collapses that keep every
// remaining vertex where it is (docs/offset.md, "Simplification").
#pragma once

#include <cstdint>

#include "medial/mesh.h"
#include "voronoi/status.h"

namespace medial {

struct SimplifyOptions {
  /// Scene units (>= 0): every removed vertex stays within this distance of the result. 0
  /// merges only what is flat (and collinear along creases and the boundary).
  double deviation = 0.0;
  /// Degrees in [0, 180]: the result's faces stay this close to the input's normals around
  /// them (at their corners and at the removed vertices they cover).
  double normal_angle = 15.0;
  /// Degrees in [0, 180]: an edge whose two faces' normals differ by more is a crease; creases
  /// lose vertices only along themselves, and where they meet or end the vertices stay.
  double feature_angle = 30.0;
};

struct SimplifyStats {
  std::uint64_t vertices_before = 0, triangles_before = 0;
  std::uint64_t vertices = 0, triangles = 0;
  std::uint64_t crease_vertices = 0;  ///< vertices on exactly one crease (two sharp edges)
  std::uint64_t kept_vertices = 0;    ///< crease junctions and ends, never removed
};

/// Simplifies `mesh` in place, keeping every remaining vertex at its exact position (a subset
/// of the input's vertices; garbage-collected). The input's normals are its faces': a vertex
/// off the creases has their mean, a crease vertex one per side. Boundary vertices stay on the
/// boundary. kInvalidArgument (mesh untouched) for options out of range or a mesh without
/// faces; the result is the offsets' simplification's, so it never turns a face over.
voronoi::Error simplify_mesh(TriMesh& mesh, const SimplifyOptions& options = {},
                             SimplifyStats* stats = nullptr);

}  // namespace medial
