// The scene: named triangle meshes read from files, welded, with their provenance.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "voronoi/status.h"

namespace voronoi {

using Vec3 = Eigen::Vector3d;
using Tri = std::array<std::uint32_t, 3>;  ///< three vertex indices into Scene::vertices

/// One named solid or surface: a contiguous range of the scene's triangles.
struct Object {
  std::string name;             ///< OBJ `o`/`g` name, else the file's stem
  std::uint32_t file = 0;       ///< index into Scene::files
  std::uint32_t first_triangle = 0;
  std::uint32_t triangle_count = 0;
};

/// Where a scene triangle came from, so messages can name it.
struct TriangleSource {
  std::uint32_t file = 0;    ///< index into Scene::files
  std::int64_t face = 0;     ///< 0-based face (polygon) index in that file
  std::int64_t line = 0;     ///< 1-based line of the face in an ascii file, 0 for binary
};

/// Welded triangle meshes. Vertices are welded per object (two objects never share a vertex),
/// so every vertex, edge and face has exactly one owner object. Triangles keep their file
/// order; a triangle whose corners welded together (repeated indices) is kept and reported as
/// degenerate by analyze_defects.
struct Scene {
  std::vector<std::string> files;             ///< input paths, in the order given
  std::vector<Object> objects;                ///< in file order, then group order
  std::vector<Vec3> vertices;                 ///< every vertex is used by some triangle
  std::vector<Tri> triangles;                 ///< consistently grouped by object
  std::vector<std::uint32_t> triangle_object; ///< owner object of each triangle
  std::vector<TriangleSource> triangle_source;

  /// Axis-aligned bounding box of the vertices (empty box when there are none).
  Eigen::AlignedBox3d bbox() const;
  /// Length of the bbox diagonal L, the unit of every relative tolerance. 0 for an empty scene.
  double diagonal() const;
  /// "FILE:LINE: face K" (or "FILE: face K" for binary files) for messages about triangle t.
  std::string describe_triangle(std::uint32_t t) const;
};

/// Options of read_scene.
struct ReadOptions {
  /// Weld vertices closer than weld_tolerance * L (L = bbox diagonal of that file's object).
  /// 0 welds exact duplicates only (the default). Must be >= 0 and < 0.01.
  double weld_tolerance = 0.0;
};

/// Counts gathered while reading (for `vorotet info`).
struct ReadStats {
  std::uint64_t raw_vertices = 0;           ///< vertices in the files
  std::uint64_t raw_faces = 0;              ///< faces (polygons) in the files
  std::uint64_t welded_vertices = 0;        ///< vertices merged into another by welding
  std::uint64_t unreferenced_vertices = 0;  ///< vertices no face uses (dropped)
  std::uint64_t polygons_triangulated = 0;  ///< faces with more than three corners
  /// Of those, faces fan-triangulated instead of ear-clipped: not simple (or degenerate) in
  /// the plane of their Newell normal, or with more than 4096 corners.
  std::uint64_t polygons_fanned = 0;
};

struct ReadResult {
  Error error;  ///< error.status != kOk: scene is empty, error names the file and line
  Scene scene;
  ReadStats stats;
};

/// Reads OFF, OBJ, STL (ascii/binary) and PLY (ascii/binary little/big endian) files into one
/// scene; the format is chosen by extension (case-insensitive). Each file is one object named
/// after the file's stem, except OBJ, where each `o`/`g` group is a named object. Polygons are
/// triangulated. Every file is validated strictly (counts, indices, finiteness, truncation) by
/// our own parser; no reader's success flag is trusted.
/// Returns kFileNotFound, kEmptyFile, kUnsupportedFormat, kNotAMesh, kTruncated, kBadHeader,
/// kBadCount, kBadNumber, kNonFiniteCoordinate, kBadIndex, kBadFace, kUnsupportedProperty,
/// kNoTriangles or kInvalidArgument in error.status. Cost: linear in the file sizes.
ReadResult read_scene(std::span<const std::string> paths, const ReadOptions& options = {});

/// Same as read_scene for one in-memory file; `name` gives the format (by extension) and the
/// object name. For tests and embedding.
ReadResult read_scene_from_memory(const std::string& name, std::string_view bytes,
                                  const ReadOptions& options = {});

}  // namespace voronoi
