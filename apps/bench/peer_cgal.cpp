// CGAL as a benchmark peer (apps/bench/peer_cgal.h).
#include "bench/peer_cgal.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include <array>
#include <cmath>
#include <vector>

namespace vorotet_bench {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

K::Point_3 point(const voronoi::Vec3& p) { return K::Point_3(p.x(), p.y(), p.z()); }

}  // namespace

struct CgalAabbTree::Impl {
  using Triangle = K::Triangle_3;
  using Iterator = std::vector<Triangle>::const_iterator;
  using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  std::vector<Triangle> triangles;
  Tree tree;
};

CgalAabbTree::CgalAabbTree(const voronoi::Scene& s) : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(s.triangles.size());
  for (const auto& t : s.triangles) {
    impl_->triangles.emplace_back(point(s.vertices[t[0]]), point(s.vertices[t[1]]),
                                  point(s.vertices[t[2]]));
  }
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  // The distance-query accelerator is built lazily: build it now, before parallel queries.
  (void)impl_->tree.squared_distance(point(s.bbox().center()));
}

CgalAabbTree::~CgalAabbTree() = default;

double CgalAabbTree::distance(const voronoi::Vec3& p) const {
  return std::sqrt(impl_->tree.squared_distance(point(p)));
}

std::pair<voronoi::Vec3, std::uint32_t> CgalAabbTree::closest(const voronoi::Vec3& p) const {
  const auto r = impl_->tree.closest_point_and_primitive(point(p));
  return {voronoi::Vec3(r.first.x(), r.first.y(), r.first.z()),
          static_cast<std::uint32_t>(r.second - impl_->triangles.begin())};
}

Soup cgal_alpha_wrap(const voronoi::Scene& scene, double alpha, double offset, Measure& m) {
  using Point = K::Point_3;
  std::vector<Point> points;
  points.reserve(scene.vertices.size());
  for (const voronoi::Vec3& p : scene.vertices) points.push_back(point(p));
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(scene.triangles.size());
  for (const auto& t : scene.triangles) faces.push_back({t[0], t[1], t[2]});
  CGAL::Surface_mesh<Point> wrap;
  const Stopwatch w;
  CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);
  m = {w.seconds(), peak_rss_bytes()};
  wrap.collect_garbage();  // vertex indices 0 .. n-1
  Soup s;
  s.points.reserve(wrap.number_of_vertices());
  for (const auto v : wrap.vertices()) {
    const Point& p = wrap.point(v);
    s.points.emplace_back(p.x(), p.y(), p.z());
  }
  s.triangles.reserve(wrap.number_of_faces());
  for (const auto f : wrap.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(wrap.halfedge(f), wrap)) {
      t[k++] = static_cast<std::uint32_t>(v.idx());
    }
    s.triangles.push_back(t);
  }
  return s;
}

}  // namespace vorotet_bench
