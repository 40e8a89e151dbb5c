// Shape measures of tetrahedra, and their summary for a mesh (docs/MESHING.md).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "tetmesh.h"

namespace vorotet_mesh {

/// One tet's measures: volume, its six dihedral angles' extremes (degrees), and the ratio of its
/// circumradius to its shortest edge (TetGen's -q measure; sqrt(6)/4 = 0.612 for a regular tet).
struct TetShape {
  double volume = 0.0;
  double min_dihedral = 0.0;
  double max_dihedral = 0.0;
  double radius_edge = 0.0;
};

TetShape tet_shape(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The ratio bins of MeshQuality::radius_edge_histogram: [0, 1), [1, 1.414), [1.414, 2),
/// [2, 4), [4, inf).
inline constexpr std::array<double, 4> kRadiusEdgeBins{1.0, 1.414, 2.0, 4.0};

struct MeshQuality {
  std::size_t tets = 0;
  double volume = 0.0;
  double min_dihedral = 0.0, max_dihedral = 0.0;  ///< over all tets (degrees)
  double max_radius_edge = 0.0;
  std::array<std::size_t, 5> radius_edge_histogram{};
  /// Shares of the tets with a dihedral angle under 10 deg, and with radius-edge above 2.
  double share_dihedral_under_10 = 0.0, share_radius_edge_over_2 = 0.0;
};

MeshQuality mesh_quality(const TetMesh& mesh);

}  // namespace vorotet_mesh
