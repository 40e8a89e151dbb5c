// Convex polytopes (tests/shapes/shapes.h): CGAL's convex_hull_3 of a point set as a scene.
#include "shapes/shapes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <map>
#include <random>
#include <utility>

namespace vorotet_shapes {

Scene convex_hull_scene(const std::vector<Vec3>& points, const std::string& name) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  std::vector<K::Point_3> pts;
  for (const Vec3& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  Mesh mesh;
  CGAL::convex_hull_3(pts.begin(), pts.end(), mesh);
  std::map<Mesh::Vertex_index, std::uint32_t> id;
  std::vector<Vec3> v;
  for (Mesh::Vertex_index vi : mesh.vertices()) {
    id[vi] = static_cast<std::uint32_t>(v.size());
    const K::Point_3& p = mesh.point(vi);
    v.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<Tri> t;
  for (Mesh::Face_index f : mesh.faces()) {
    std::vector<std::uint32_t> c;
    for (Mesh::Vertex_index vi : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      c.push_back(id[vi]);
    }
    for (std::size_t k = 1; k + 1 < c.size(); ++k) t.push_back({c[0], c[k], c[k + 1]});
  }
  return make_scene(std::move(v), std::move(t), name);
}

Scene sphere_polytope(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) pts.push_back(Vec3(g(rng), g(rng), g(rng)).normalized());
  return convex_hull_scene(pts, "sphere_" + std::to_string(n));
}

}  // namespace vorotet_shapes
