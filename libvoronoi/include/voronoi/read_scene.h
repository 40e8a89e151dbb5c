// Reading mesh files into a Scene: strict OFF, OBJ, STL and PLY readers (docs/input-formats.md).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "voronoi/scene.h"
#include "voronoi/status.h"

namespace voronoi {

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

/// One triangle mesh held in arrays (the Python module's (V, F) pair), for read_scene_from_arrays.
struct MeshArrays {
  std::string name;                         ///< the object's name, and its "file" in messages
  std::span<const double> vertices;         ///< #V * 3 coordinates: x, y, z of each vertex
  std::span<const std::int64_t> triangles;  ///< #T * 3 0-based vertex indices, 3 per triangle
};

/// Same as read_scene for meshes already in memory: each mesh is one object (and one entry of
/// Scene::files, named after it), checked as strictly as a file (every coordinate finite, every
/// index in [0, #V), at least one triangle per mesh), then welded per object and stripped of
/// unreferenced vertices exactly as read_scene does. So the arrays of a scene's objects give
/// back the same vertices and triangles. Triangles are "face K" of their mesh in messages.
/// Returns kInvalidArgument (no mesh, bad options), kBadCount (an array size not a multiple of
/// 3, or more than 2^32 - 1 elements), kNonFiniteCoordinate (naming the vertex), kBadIndex
/// (naming the triangle), kNoTriangles (naming the mesh), or kOk. Cost: linear in the sizes.
ReadResult read_scene_from_arrays(std::span<const MeshArrays> meshes,
                                  const ReadOptions& options = {});

}  // namespace voronoi
