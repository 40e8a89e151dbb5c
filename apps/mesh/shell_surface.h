// The boundary of a shell mesh refined for TetGen -Y (docs/MESHING.md): edges of about the
// thickness, every new vertex on the part or on the exact offset.
#pragma once

#include "medial/mesh.h"
#include "medial/refine.h"
#include "voronoi/scene.h"

namespace vorotet_mesh {

/// medial::refine_edges on a shell of `part` at `thickness` (medial::shell's mesh), each new
/// vertex on the part's own triangles (a midpoint there), or projected onto the exact offset:
/// c + thickness (m - c) / |m - c| from the midpoint's closest point c, kept when its distance
/// to the part is the thickness within 1e-9 L (else the midpoint, counted inexact).
medial::RefineStats refine_shell_surface(medial::TriMesh& shell, const voronoi::Scene& part,
                                         double thickness, double max_edge);

}  // namespace vorotet_mesh
