// Writing tetrahedral meshes: VTK's XML unstructured grid (.vtu, for ParaView) and TetGen's
// own .node/.ele/.face files (docs/MESHING.md).
#pragma once

#include <string>

#include "tetmesh.h"
#include "voronoi/status.h"

namespace vorotet_mesh {

/// `path` as a .vtu file (ASCII, coordinates to 17 digits: they read back exactly), with cell
/// data `region`, `radius_edge` and `min_dihedral` (quality.h).
voronoi::Error write_vtu(const std::string& path, const TetMesh& mesh);

/// TetGen's files of the mesh, zero-based: PREFIX.node (points), PREFIX.ele (tets with their
/// region as attribute) and PREFIX.face (the boundary), written to the three given paths.
voronoi::Error write_node(const std::string& path, const TetMesh& mesh);
voronoi::Error write_ele(const std::string& path, const TetMesh& mesh);
voronoi::Error write_face(const std::string& path, const TetMesh& mesh);

}  // namespace vorotet_mesh
