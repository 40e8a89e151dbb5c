// Surfaces equidistant to two named objects (the paper's Figure 7), as half-edge meshes.
// Built on voronoi::voronoi_diagram with the `objects` filter: the sheets between sites of
// object a and sites of object b form one 2-manifold (generically), written through OpenMesh.
#pragma once

#include <cstdint>
#include <string>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "voronoi/polygonize.h"
#include "voronoi/status.h"

namespace medial {

/// Half-edge triangle meshes with double-precision points and normals (OpenMesh's default
/// traits store float32, which would round every exact vertex to ~6e-8 relative).
struct MeshTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

struct EquidistantResult {
  voronoi::Error error;
  TriMesh mesh;                    ///< oriented so normals point from object a towards object b
  std::size_t triangles = 0;       ///< sheet triangles of the pair
  std::size_t rejected = 0;        ///< triangles OpenMesh refused (non-manifold there)
  std::size_t boundary_edges = 0;  ///< on the domain box (the surface is unbounded) or open
};

/// The half-edge mesh of the sheets between objects a and b in `surface` (which should come
/// from the `objects` filter; other triangles are ignored). Per-vertex property "distance"
/// (double, persistent) holds the distance to the two objects, per-face "fallback" (int 0/1,
/// persistent) marks triangles of fallback cells. Fails with kInvalidArgument when
/// a or b is not an object of `sites` or a == b.
EquidistantResult equidistant_mesh(const voronoi::VoronoiSurface& surface,
                                   const voronoi::SiteSet& sites, std::uint32_t object_a,
                                   std::uint32_t object_b);

/// Writes `mesh` by the path's extension, atomically (a failed write leaves no file): .ply
/// (binary, double coordinates, the persistent "distance", "exact" and "fallback" properties),
/// .off and .obj (17 significant digits), .stl (binary float32 by the format, through OpenMesh).
/// OpenMesh's own PLY/OFF/OBJ writers would round coordinates to float32.
/// kIoError / kInvalidArgument on failure.
voronoi::Error write_mesh(const std::string& path, const TriMesh& mesh);

}  // namespace medial
