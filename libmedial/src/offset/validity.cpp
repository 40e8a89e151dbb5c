// The exact validity check of an offset mesh, and the boxes around what failed it.
#include <algorithm>
#include <utility>
#include <vector>

#include "offset/mesh_stages.h"

namespace medial::detail {

using voronoi::Vec3;

/// The exact validity check of an offset mesh (closed, manifold, oriented, no self-intersection),
/// keeping up to `max_pairs` intersecting triangle pairs (face indices).
voronoi::MeshCheck check_mesh(const TriMesh& mesh, std::size_t max_pairs) {
  std::vector<Vec3> V;
  std::vector<voronoi::Tri> T;
  V.reserve(mesh.n_vertices());
  T.reserve(mesh.n_faces());
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    V.emplace_back(p[0], p[1], p[2]);
  }
  for (auto f : mesh.faces()) {
    voronoi::Tri t{};
    int k = 0;
    for (auto fv : mesh.fv_range(f)) t[k++] = static_cast<std::uint32_t>(fv.idx());
    T.push_back(t);
  }
  return voronoi::check_closed_mesh(V, T, max_pairs);
}

/// Marks the vertices of `mesh` inside any of `boxes`: a sweep along x over boxes sorted by
/// their lower x.
void mark_inside(const TriMesh& mesh, std::vector<Eigen::AlignedBox3d> boxes,
                 std::vector<char>& marked) {
  std::sort(boxes.begin(), boxes.end(),
            [](const auto& a, const auto& b) { return a.min().x() < b.min().x(); });
  std::vector<std::pair<double, int>> order;  // vertices by x
  order.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) order.push_back({mesh.point(v)[0], v.idx()});
  std::sort(order.begin(), order.end());
  marked.resize(mesh.n_vertices(), 0);
  std::vector<const Eigen::AlignedBox3d*> active;
  std::size_t next = 0;
  for (const auto& [x, i] : order) {
    while (next < boxes.size() && boxes[next].min().x() <= x) active.push_back(&boxes[next++]);
    std::erase_if(active, [x](const Eigen::AlignedBox3d* b) { return b->max().x() < x; });
    const auto& p = mesh.point(TriMesh::VertexHandle(i));
    for (const Eigen::AlignedBox3d* b : active) {
      if (b->contains(Vec3(p[0], p[1], p[2]))) {
        marked[i] = 1;
        break;
      }
    }
  }
}

}  // namespace medial::detail
