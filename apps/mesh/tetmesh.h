// Tetrahedral meshes through TetGen 1.5 (AGPL-3.0): the only code of Vorotet that includes
// tetgen.h, linked only into vorotet-mesh and its test (docs/MESHING.md), so that the
// libraries and `vorotet` stay free of its licence.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "medial/mesh.h"
#include "voronoi/geometry.h"
#include "voronoi/status.h"

namespace vorotet_mesh {

using voronoi::Vec3;

/// A tetrahedral mesh: every tet positively oriented ((b - a) x (c - a) . (d - a) > 0, VTK's
/// order), `boundary` the faces of one tet only, oriented out of the mesh.
struct TetMesh {
  std::vector<Vec3> points;
  std::vector<std::array<std::uint32_t, 4>> tets;
  std::vector<std::int32_t> region;  ///< per tet: the material region (1, 2, ... by TetGen's order)
  std::vector<std::array<std::uint32_t, 3>> boundary;
};

struct TetgenOptions {
  /// TetGen's -q: the largest radius-edge ratio (> 1; 0: no quality refinement), and the
  /// smallest dihedral angle in degrees it aims at (0: TetGen's default, 0 deg).
  double radius_edge = 1.414;
  double min_dihedral = 0.0;
  double max_volume = 0.0;  ///< TetGen's -a (0: none)
  /// TetGen's -Y: no point is added on the boundary, whose triangles are kept as given (the
  /// offset's exact vertices and nothing else). False lets TetGen split boundary triangles,
  /// placing points on their planes, as quality and -a need.
  bool keep_surface = true;
  /// Replaces the switches above but -Y ("pzA" is always added: a PLC, zero-based, regions;
  /// TetGen's messages go to a log that errors quote).
  std::string switches;
  /// A per-node target edge length for TetGen's -m (the .mtr metric), one per boundary vertex
  /// (in the order of the mesh's vertices); empty: none.
  std::vector<double> sizes;
};

/// The switches tetrahedralize() hands TetGen for these options.
std::string tetgen_switches(const TetgenOptions& options);

/// Tetrahedralizes the solid bounded by the closed, consistently oriented `boundary` (normals
/// out of the material; any number of shells, e.g. a part and its inward offset reversed):
/// TetGen with -pY (the boundary's triangles are kept as given: no point is added on it), its
/// regions then kept where the boundary's winding number at a point inside them is 1 (the
/// material) and dropped where it is 0 (cavities, the part inside an outward shell). A TetGen
/// failure (a self-intersecting or too-close boundary, out of memory) is an error naming
/// TetGen's reason.
voronoi::Error tetrahedralize(const medial::TriMesh& boundary, const TetgenOptions& options,
                              TetMesh& out);

}  // namespace vorotet_mesh
