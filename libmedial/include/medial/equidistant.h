// Surfaces equidistant to two named objects (the paper's Figure 7), as half-edge meshes.
// Built on voronoi::voronoi_diagram with the `objects` filter: the sheets between sites of
// object a and sites of object b form one 2-manifold (generically), written through OpenMesh.
#pragma once

#include <cstdint>
#include <string>

#include "medial/mesh.h"
#include "voronoi/polygonize.h"
#include "voronoi/status.h"

namespace medial {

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

}  // namespace medial
