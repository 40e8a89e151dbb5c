// Validators for output triangle meshes (offsets, shells, equidistant sheets): topology, self-
// intersections, enclosed volume, distance to a reference function, face normals on expected
// planes, dihedral angles. Each validator measures and returns counts, maxima and a few
// human-readable examples; none asserts, so a test EXPECTs on exactly what it needs.
//
// Every validator works on a plain indexed triangle soup (SoupMesh); overloads take a
// medial::TriMesh (OpenMesh) and convert it with to_soup. No CGAL type appears here: the CGAL
// code lives in mesh_validators.cpp only (its headers cost ~20-30 s per translation unit).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "medial/mesh.h"  // medial::TriMesh
#include "voronoi/scene.h"

namespace vorotet_test {

/// An indexed triangle mesh: corners are indices into `vertices`. Faces may be anything (open,
/// non-manifold, repeated or out-of-range indices): the validators count, never assume.
struct SoupMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
};

/// The mesh's vertices (by index, deleted ones included so indices stay valid) and its
/// non-deleted faces, in face-index order (medial::TriMesh stores double-precision points).
SoupMesh to_soup(const medial::TriMesh& mesh);

/// The scene's welded vertices and triangles (all objects together).
SoupMesh to_soup(const voronoi::Scene& scene);

/// Bbox diagonal of the vertices used by some face (0 when there are none).
double used_diagonal(const SoupMesh& mesh);

// ------------------------------------------------------------------------------------------------
// 1. Topology
// ------------------------------------------------------------------------------------------------

/// One connected component: faces joined through shared vertex indices (two parts touching at
/// a single vertex are ONE component; that vertex is then non-manifold).
struct ComponentTopology {
  std::size_t faces = 0;
  std::size_t vertices = 0;        ///< distinct vertices used by its faces
  std::size_t edges = 0;           ///< distinct undirected edges of its faces
  std::size_t boundary_edges = 0;  ///< its edges used by exactly one face
  std::uint32_t first_face = 0;    ///< lowest face index (components are ordered by it)
  /// V - E + F (2 for a sphere, 0 for a torus, 2 - 2g for genus g when closed and manifold).
  long long euler() const {
    return static_cast<long long>(vertices) - static_cast<long long>(edges) +
           static_cast<long long>(faces);
  }
};

struct TopologyReport {
  std::size_t faces = 0;
  std::size_t used_vertices = 0;    ///< vertices referenced by a valid face
  std::size_t unused_vertices = 0;  ///< entries of `vertices` no valid face references
  std::size_t edges = 0;            ///< distinct undirected edges of the valid faces
  /// Faces with an index >= #vertices: ignored everywhere else.
  std::size_t invalid_faces = 0;
  /// Faces with a repeated index (a, a, b): counted as degenerate, left out of the edge,
  /// vertex and component analysis.
  std::size_t repeated_index_faces = 0;
  /// Zero-area faces: corners exactly collinear (exact predicate), repeated indices included.
  std::size_t degenerate_faces = 0;
  /// Faces with the same vertex set as an earlier face (either orientation).
  std::size_t duplicate_faces = 0;
  std::size_t boundary_edges = 0;      ///< undirected edges used by exactly one face
  std::size_t nonmanifold_edges = 0;   ///< undirected edges used by three or more faces
  /// Edges used by exactly two faces that traverse it in the same direction (the two faces
  /// disagree on orientation).
  std::size_t misoriented_edges = 0;
  /// Vertices whose incident faces form more than one fan (faces around a vertex are joined
  /// when they share an edge at that vertex). Edge non-manifoldness is counted separately.
  std::size_t nonmanifold_vertices = 0;
  double min_face_area = 0.0;  ///< over the valid faces (0 when there are none)
  std::vector<ComponentTopology> components;
  std::vector<std::string> examples;  ///< a few of each problem, e.g. "boundary edge 3-7 (face 5)"

  /// Every edge used exactly twice (and at least one face, none invalid).
  bool closed() const {
    return faces > 0 && invalid_faces == 0 && repeated_index_faces == 0 && boundary_edges == 0 &&
           nonmanifold_edges == 0;
  }
  bool manifold() const { return nonmanifold_edges == 0 && nonmanifold_vertices == 0; }
  bool oriented() const { return misoriented_edges == 0; }
  /// Closed, 2-manifold, consistently oriented, with no degenerate or duplicate face.
  bool valid_closed_manifold() const {
    return closed() && manifold() && oriented() && degenerate_faces == 0 && duplicate_faces == 0;
  }
  std::string summary() const;  ///< one line of counts + the examples
};

TopologyReport check_topology(const SoupMesh& mesh, std::size_t max_examples = 5);
TopologyReport check_topology(const medial::TriMesh& mesh, std::size_t max_examples = 5);

// ------------------------------------------------------------------------------------------------
// 2. Self-intersections (CGAL, Exact_predicates_inexact_constructions_kernel)
// ------------------------------------------------------------------------------------------------

struct SelfIntersectionReport {
  /// "surface_mesh": the soup is a polygon mesh (CGAL's is_polygon_soup_a_polygon_mesh), so it
  /// was converted to a CGAL::Surface_mesh and checked by PMP::self_intersections.
  /// "soup": otherwise (non-manifold, misoriented, repeated indices...), or when forced, the
  /// same test run on the soup itself: box intersection, then for each pair of faces the exact
  /// predicates PMP uses (no shared index: triangle-triangle; one shared vertex: each opposite
  /// edge against the other triangle; a shared edge: coplanar and on the same side of it).
  std::string method;
  /// Pairs of distinct non-degenerate faces that intersect other than in their shared
  /// vertices/edge (0 expected).
  std::size_t intersecting_pairs = 0;
  /// Collinear faces: CGAL reports (f, f) for each and does not test them against others.
  std::size_t degenerate_faces = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  ///< the first few, soup indices
  std::vector<std::string> examples;
  bool ok() const { return intersecting_pairs == 0 && degenerate_faces == 0; }
};

/// Faces with invalid indices are skipped. `force_soup` runs the soup path even on a polygon
/// mesh (to cross-check the two).
SelfIntersectionReport check_self_intersections(const SoupMesh& mesh, bool force_soup = false,
                                                std::size_t max_examples = 5);
SelfIntersectionReport check_self_intersections(const medial::TriMesh& mesh,
                                                std::size_t max_examples = 5);

// ------------------------------------------------------------------------------------------------
// 3. Orientation / enclosed volume
// ------------------------------------------------------------------------------------------------

struct VolumeReport {
  /// Signed volume by the divergence theorem, sum over faces of det(a, b, c) / 6 (relative to
  /// the bbox centre, for precision). Positive for a closed outward-oriented surface.
  double volume = 0.0;
  /// Per component (same components and order as TopologyReport::components): an inner void
  /// bounded by an inward-facing surface has a negative volume.
  std::vector<double> component_volumes;
  std::size_t positive_components = 0;
  std::size_t negative_components = 0;
};

VolumeReport check_volume(const SoupMesh& mesh);
VolumeReport check_volume(const medial::TriMesh& mesh);

// ------------------------------------------------------------------------------------------------
// 4. Distance error against a reference distance function
// ------------------------------------------------------------------------------------------------

using DistanceFunction = std::function<double(const Eigen::Vector3d&)>;

struct DistanceOptions {
  /// Face samples: the barycentric grid (i, j, k) / n, i + j + k = n ((n+1)(n+2)/2 points: 10
  /// for n = 3, corners included), plus the three edge midpoints. n >= 1.
  int grid = 3;
  /// Counts of vertices / samples with |d - r| > tol * L.
  double tol = 1e-9;
};

struct DistanceReport {
  double L = 1.0;                  ///< the caller's length
  std::size_t vertices = 0;        ///< used vertices evaluated
  std::size_t samples = 0;         ///< face samples evaluated (corners and midpoints included)
  double max_vertex_error = 0.0;   ///< max |d(v) - r| / L over used vertices
  double max_sample_error = 0.0;   ///< max |d(s) - r| / L over face samples
  double max_midpoint_error = 0.0; ///< the part of the above at edge midpoints
  double mean_sample_error = 0.0;  ///< mean |d(s) - r| / L
  /// Signed extremes over samples, (d - r) / L: e.g. chords of a convex offset lie inside it.
  double min_sample_signed = 0.0, max_sample_signed = 0.0;
  std::uint32_t worst_vertex = 0, worst_face = 0;
  Eigen::Vector3d worst_sample = Eigen::Vector3d::Zero();
  std::size_t vertices_over_tol = 0, samples_over_tol = 0;
  std::size_t nonfinite = 0;  ///< NaN/inf distances (counted as over tol, not in the maxima)
  std::vector<std::string> examples;
};

/// |d(p) - r| at every used vertex and at samples on every valid face, relative to L (> 0).
/// d is called O(#faces (n+1)(n+2)/2) times, serially.
DistanceReport check_distance(const SoupMesh& mesh, const DistanceFunction& d, double r,
                              double L, const DistanceOptions& options = {},
                              std::size_t max_examples = 5);
DistanceReport check_distance(const medial::TriMesh& mesh, const DistanceFunction& d, double r,
                              double L, const DistanceOptions& options = {},
                              std::size_t max_examples = 5);

// ------------------------------------------------------------------------------------------------
// 5. Face normals on expected planes (creases, flat regions)
// ------------------------------------------------------------------------------------------------

/// The plane normal . x = offset (normal need not be unit: it is normalized, and offset with
/// it). The normal is oriented: a face on the plane facing the other way is 180 degrees off.
struct ExpectedPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
};

struct PlaneNormalStats {
  std::size_t faces = 0;      ///< faces assigned to this plane
  double area = 0.0;          ///< their total area (compare to the expected face area)
  double max_angle_deg = 0.0; ///< max angle between their normals and the plane's normal
  std::uint32_t worst_face = 0;
};

struct PlaneNormalReport {
  /// Faces whose centroid lies within tol of at least one plane; each is assigned to the plane
  /// among those whose normal is nearest its own.
  std::size_t matched_faces = 0;
  std::size_t unmatched_faces = 0;   ///< centroid farther than tol from every plane
  std::size_t degenerate_faces = 0;  ///< zero normal: skipped
  double max_angle_deg = 0.0;        ///< over matched faces
  std::vector<PlaneNormalStats> planes;  ///< same order as the input planes
  std::vector<std::string> examples;     ///< the worst faces
};

/// `tol`: absolute distance from a face centroid to a plane (|n . c - offset| with unit n).
PlaneNormalReport check_plane_normals(const SoupMesh& mesh,
                                      const std::vector<ExpectedPlane>& planes, double tol,
                                      std::size_t max_examples = 5);
PlaneNormalReport check_plane_normals(const medial::TriMesh& mesh,
                                      const std::vector<ExpectedPlane>& planes, double tol,
                                      std::size_t max_examples = 5);

// ------------------------------------------------------------------------------------------------
// 6. Dihedral angles (sharp creases: "no spurious crease", "a crease along this edge")
// ------------------------------------------------------------------------------------------------

struct DihedralReport {
  /// Over edges used by exactly two non-degenerate faces: the angle between their normals
  /// (0 = flat, 90 = a cube's edge), in degrees.
  double max_angle_deg = 0.0;
  std::size_t sharp_edges = 0;  ///< edges above the threshold
  /// Of those, concave (the second face's far corner lies above the first face's plane, for
  /// outward orientation) and convex.
  std::size_t concave_sharp_edges = 0, convex_sharp_edges = 0;
  std::array<std::uint32_t, 2> worst_edge{0, 0};  ///< vertex indices
  std::vector<std::array<std::uint32_t, 2>> sharp;  ///< all sharp edges (vertex indices)
};

DihedralReport check_dihedral_angles(const SoupMesh& mesh, double threshold_deg);
DihedralReport check_dihedral_angles(const medial::TriMesh& mesh, double threshold_deg);

}  // namespace vorotet_test
