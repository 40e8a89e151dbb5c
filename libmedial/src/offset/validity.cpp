// The exact validity check of an offset mesh, and the boxes around what failed it.
#include <algorithm>
#include <utility>
#include <vector>

#include "offset/mesh_stages.h"

namespace medial::detail {

using voronoi::Vec3;

/// Every intersecting pair is kept: the retries freeze around each.
constexpr std::size_t kAllPairs = std::size_t(1) << 22;

voronoi::MeshCheck check_mesh(const TriMesh& mesh) {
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
  return voronoi::check_closed_mesh(V, T, kAllPairs);
}

namespace {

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

}  // namespace

// The simplification may move a face through a part of the offset that is closer than its
// deviation (an inward offset near half a wall's thickness: two sheets a fraction of the
// tolerance apart). The result is checked exactly; where faces intersect, their neighbourhood
// is kept as the grid made it and the simplification runs again (docs/offset.md, "Validity").
voronoi::MeshCheck simplify_checked(TriMesh& mesh, double deviation, double min_cos,
                                    OpenMesh::VPropHandleT<std::uint64_t> feature,
                                    OpenMesh::VPropHandleT<std::array<OpenMesh::Vec3d, 2>> normal,
                                    const SideNormal& side, const ExactNormal& exact,
                                    std::uint32_t& retries) {
  const TriMesh grid_mesh = mesh;
  std::vector<char> frozen;
  simplify(mesh, deviation, min_cos, feature, normal, side, exact, frozen);
  voronoi::MeshCheck check = check_mesh(mesh);
  std::vector<Eigen::AlignedBox3d> around;  // of every intersecting pair seen so far
  double margin = 2.0 * deviation;
  for (int round = 0; round < 4 && check.self_intersecting_pairs > 0; ++round) {
    ++retries;
    for (const auto& [a, b] : check.intersecting_triangles) {
      Eigen::AlignedBox3d box;
      for (int f : {int(a), int(b)}) {
        for (auto fv : mesh.fv_range(TriMesh::FaceHandle(f))) {
          const auto& p = mesh.point(fv);
          box.extend(Vec3(p[0], p[1], p[2]));
        }
      }
      box.min() -= Vec3::Constant(margin);
      box.max() += Vec3::Constant(margin);
      around.push_back(box);
    }
    mesh = grid_mesh;
    frozen.assign(mesh.n_vertices(), 0);
    mark_inside(mesh, around, frozen);
    // The last round keeps the grid's mesh as it is.
    if (round < 3) simplify(mesh, deviation, min_cos, feature, normal, side, exact, frozen);
    check = check_mesh(mesh);
    margin *= 2.0;
  }
  return check;
}

}  // namespace medial::detail
