// The half-edge triangle mesh every medial job returns (OpenMesh), and how it is written.
#pragma once

#include <string>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "voronoi/status.h"

namespace medial {

/// Half-edge triangle meshes with double-precision points and normals (OpenMesh's default
/// traits store float32, which would round every exact vertex to ~6e-8 relative).
struct MeshTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

/// Writes `mesh` by the path's extension, atomically (a failed write leaves no file): .ply
/// (binary, double coordinates, the persistent "distance", "exact" and "fallback" properties),
/// .off and .obj (17 significant digits), .stl (binary float32 by the format, through OpenMesh).
/// OpenMesh's own PLY/OFF/OBJ writers would round coordinates to float32.
/// kIoError / kInvalidArgument on failure.
voronoi::Error write_mesh(const std::string& path, const TriMesh& mesh);

}  // namespace medial
