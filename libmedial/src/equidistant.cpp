#include "medial/equidistant.h"

#include <algorithm>
#include <vector>

namespace medial {

using voronoi::Error;
using voronoi::SiteId;
using voronoi::Status;

EquidistantResult equidistant_mesh(const voronoi::VoronoiSurface& surface,
                                   const voronoi::SiteSet& sites, std::uint32_t object_a,
                                   std::uint32_t object_b) {
  EquidistantResult r;
  std::uint32_t objects = 0;
  for (SiteId s = 0; s < sites.size(); ++s) objects = std::max(objects, sites.owner(s) + 1);
  if (object_a == object_b || object_a >= objects || object_b >= objects) {
    r.error = voronoi::make_error(
        Status::kInvalidArgument,
        "equidistant surface needs two different objects (got " + std::to_string(object_a) +
            " and " + std::to_string(object_b) + " of " + std::to_string(objects) + ")");
    return r;
  }
  OpenMesh::VPropHandleT<double> distance;
  r.mesh.add_property(distance, "distance");
  r.mesh.property(distance).set_persistent(true);
  OpenMesh::FPropHandleT<int> fallback;
  r.mesh.add_property(fallback, "fallback");
  r.mesh.property(fallback).set_persistent(true);
  std::vector<TriMesh::VertexHandle> handle(surface.points.size());
  auto vertex = [&](std::uint32_t i) {
    if (!handle[i].is_valid()) {
      const auto& p = surface.points[i].position;
      handle[i] = r.mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
      r.mesh.property(distance, handle[i]) = surface.points[i].distance;
    }
    return handle[i];
  };
  for (const auto& t : surface.triangles) {
    const std::uint32_t oa = sites.owner(t.a), ob = sites.owner(t.b);
    const bool forward = oa == object_a && ob == object_b;
    const bool backward = oa == object_b && ob == object_a;
    if (!forward && !backward) continue;
    ++r.triangles;
    // Triangles point from site a to site b; orient them from object a to object b.
    std::array<std::uint32_t, 3> v = t.v;
    if (backward) std::swap(v[1], v[2]);
    const auto f = r.mesh.add_face(vertex(v[0]), vertex(v[1]), vertex(v[2]));
    if (!f.is_valid()) {
      ++r.rejected;
    } else {
      r.mesh.property(fallback, f) = t.fallback ? 1 : 0;
    }
  }
  for (auto e : r.mesh.edges()) r.boundary_edges += r.mesh.is_boundary(e);
  return r;
}

}  // namespace medial
