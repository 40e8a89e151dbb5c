// The boundary of a shell mesh refined for TetGen -Y (shell_surface.h).
#include "shell_surface.h"

#include <cmath>

#include "voronoi/nearest.h"
#include "voronoi/sites.h"

namespace vorotet_mesh {

medial::RefineStats refine_shell_surface(medial::TriMesh& shell, const voronoi::Scene& part,
                                         double thickness, double max_edge) {
  using voronoi::Vec3;
  const double L = part.diagonal();
  const voronoi::SiteSet sites(part);
  const voronoi::NearestQuery query(sites, voronoi::SignMethod::kPseudonormal);
  return medial::refine_edges(shell, max_edge, [&](const Vec3& m, bool& exact) {
    const voronoi::Nearest q = query.nearest_unsigned(m);
    if (q.distance <= 1e-9 * L) return m;  // on the part's own triangles
    const Vec3 x = q.closest + thickness / q.distance * (m - q.closest);
    exact = std::abs(query.nearest_unsigned(x).distance - thickness) <= 1e-9 * L;
    return exact ? x : m;
  });
}

}  // namespace vorotet_mesh
