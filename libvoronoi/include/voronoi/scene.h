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

}  // namespace voronoi
