// Mesh defects: counted and reported, never hidden. docs/defects.md says what each one does to
// the later jobs.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "voronoi/scene.h"
#include "voronoi/sites.h"

namespace voronoi {

/// How signed distances get their sign.
enum class SignMethod : std::uint8_t {
  kPseudonormal,   ///< angle-weighted pseudonormal of the nearest feature (closed, oriented)
  kWindingNumber,  ///< generalized winding number >= 1/2 means inside (open or defective)
};
std::string_view to_string(SignMethod m);

/// Topology and validity of one object (or of the whole scene).
struct Topology {
  std::uint64_t boundary_edges = 0;         ///< edges bounding exactly one face
  std::uint64_t non_manifold_edges = 0;     ///< edges bounding three or more faces
  std::uint64_t non_manifold_vertices = 0;  ///< vertices whose faces form two or more fans
  std::uint64_t inconsistent_edges = 0;     ///< two-face edges traversed twice the same way
  std::uint64_t components = 0;             ///< edge-connected components of faces
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
  bool manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
  bool consistently_oriented() const { return inconsistent_edges == 0; }
};

struct DefectOptions {
  bool check_self_intersections = true;  ///< exact, O(n log n + k); the costly part
  std::size_t max_reported_pairs = 16;   ///< how many intersecting pairs to keep for messages
};

struct DefectReport {
  std::uint64_t degenerate_faces = 0;  ///< triangles of zero area (exact), incl. repeated corners
  std::uint64_t duplicate_faces = 0;   ///< triangles repeating an earlier one's vertex set
  Topology scene;                      ///< over all face sites
  std::vector<Topology> objects;       ///< per Scene::objects entry
  bool self_intersections_checked = false;
  std::uint64_t self_intersecting_pairs = 0;  ///< face pairs meeting beyond shared features
  std::vector<std::pair<std::uint32_t, std::uint32_t>> intersecting_triangles;  ///< first few
  /// Pseudonormal signs are valid when every object is closed, manifold, consistently
  /// oriented and free of self-intersections; otherwise winding numbers are used.
  SignMethod sign_method = SignMethod::kWindingNumber;
};

/// Counts every defect of `scene`. Faces are the face sites (duplicates counted once, degenerate
/// triangles left out); intersections use exact predicates (CGAL Epick) and ignore contacts at
/// shared vertices and edges. Cost: O(n log n) plus the intersecting pairs.
DefectReport analyze_defects(const Scene& scene, const SiteSet& sites,
                             const DefectOptions& options = {});

/// Topology of a triangle list (indices into any vertex array; no repeated corner in a
/// triangle): edges by their vertex pair, components through shared edges, vertices whose
/// faces form two or more fans. Cost: O(n log n).
Topology mesh_topology(std::span<const Tri> triangles);

/// Whether a mesh is a closed, consistently oriented 2-manifold without self-intersections.
struct MeshCheck {
  Topology topology;
  std::uint64_t repeated_corners = 0;  ///< triangles with two equal corner indices (invalid)
  std::uint64_t zero_area = 0;         ///< exactly collinear corners (counted, not a failure; their
                                       ///< intersections are not tested)
  std::uint64_t self_intersecting_pairs = 0;  ///< triangle pairs meeting beyond shared features
  std::vector<std::pair<std::uint32_t, std::uint32_t>> intersecting_triangles;  ///< first few
  /// Closed, manifold, consistently oriented, no repeated corner, no self-intersection.
  bool valid() const;
  /// "valid", or what fails with counts: "12 boundary edges, 3 self-intersecting triangle pairs".
  std::string describe() const;
};

/// Checks `triangles` (indices into `vertices`) with exact predicates (CGAL Epick): the topology
/// of mesh_topology (over the triangles without a repeated corner), and every pair of triangles that meet anywhere but in the vertices and
/// edges they share (two triangles that touch at a point without sharing a vertex there do
/// intersect). Keeps the first `max_reported_pairs` intersecting pairs, sorted.
/// Cost: O(n log n) plus the pairs whose boxes overlap.
MeshCheck check_closed_mesh(std::span<const Vec3> vertices, std::span<const Tri> triangles,
                            std::size_t max_reported_pairs = 16);

}  // namespace voronoi
