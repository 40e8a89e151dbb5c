// solid_union: the boundary of the union of a scene's overlapping solids (CGAL corefinement).
// The only translation unit with CGAL's corefinement headers.
#include "voronoi/solid_union.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <map>

#include "voronoi/detail/no_throw.h"
#include "voronoi/detail/union_find.h"

namespace voronoi {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

/// A shell: one object's triangles that share vertices (edge- or vertex-connected).
struct Shell {
  std::uint32_t object = 0;
  std::vector<std::uint32_t> triangles;
  CGAL::Bbox_3 box;
};

/// The shell's triangles as a surface mesh; false when they do not make a valid one (a
/// non-manifold edge or vertex, a degenerate triangle): then it is no solid to merge.
bool shell_mesh(const Scene& scene, const Shell& sh, Mesh& m) {
  std::map<std::uint32_t, Mesh::Vertex_index> index;
  for (std::uint32_t t : sh.triangles) {
    std::array<Mesh::Vertex_index, 3> f;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = scene.triangles[t][k];
      auto it = index.find(v);
      if (it == index.end()) {
        const Vec3& p = scene.vertices[v];
        it = index.emplace(v, m.add_vertex(K::Point_3(p.x(), p.y(), p.z()))).first;
      }
      f[k] = it->second;
    }
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) return false;
    if (m.add_face(f[0], f[1], f[2]) == Mesh::null_face()) return false;
  }
  return true;
}

/// A closed solid as corefinement needs it: closed, no self-intersection, bounding a volume
/// with outward normals (a void, whose shell faces inward, is not one).
bool is_solid(const Mesh& m) {
  if (m.is_empty() || !CGAL::is_closed(m) || PMP::does_self_intersect(m)) return false;
  return PMP::does_bound_a_volume(m) && PMP::is_outward_oriented(m);
}

/// The shells of every object, in object order, each in triangle order.
std::vector<Shell> shells_of(const Scene& scene) {
  UnionFind uf(scene.vertices.size());
  for (const Tri& t : scene.triangles) {
    uf.unite(t[0], t[1]);
    uf.unite(t[1], t[2]);
  }
  std::vector<Shell> shells;
  for (std::uint32_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    std::map<std::uint32_t, std::size_t> by_root;  // roots are smallest members: deterministic
    for (std::uint32_t t = obj.first_triangle; t < obj.first_triangle + obj.triangle_count; ++t) {
      auto [it, inserted] = by_root.emplace(uf.find(scene.triangles[t][0]), shells.size());
      if (inserted) shells.push_back(Shell{o, {}, CGAL::Bbox_3()});
      Shell& sh = shells[it->second];
      sh.triangles.push_back(t);
      for (std::uint32_t v : scene.triangles[t]) {
        const Vec3& p = scene.vertices[v];
        sh.box += CGAL::Bbox_3(p.x(), p.y(), p.z(), p.x(), p.y(), p.z());
      }
    }
  }
  return shells;
}

SolidUnionResult union_of(const Scene& scene) {
  SolidUnionResult result;
  const std::vector<Shell> shells = shells_of(scene);
  const std::size_t n = shells.size();
  if (n < 2) return result;
  // Only shells whose boxes meet another's can overlap it: the others cost nothing more
  // (CGAL's box sweep, so a soup of many small shells stays O(n log n)).
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;
  std::vector<Box> boxes;
  boxes.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) boxes.emplace_back(shells[i].box, i);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
    pairs.push_back(std::minmax(a.info(), b.info()));
  });
  std::sort(pairs.begin(), pairs.end());  // the sweep's order is not ours to rely on
  std::vector<char> near(n, 0);
  for (const auto& [i, j] : pairs) near[i] = near[j] = 1;
  std::vector<Mesh> meshes(n);
  std::vector<char> solid(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    solid[i] = near[i] && shell_mesh(scene, shells[i], meshes[i]) && is_solid(meshes[i]);
  }
  // Groups of overlapping solids (surfaces crossing, or one inside the other).
  UnionFind groups(n);
  bool any = false;
  for (const auto& [i, j] : pairs) {
    if (!solid[i] || !solid[j]) continue;
    if (PMP::do_intersect(meshes[i], meshes[j],
                          CGAL::parameters::do_overlap_test_of_bounded_sides(true),
                          CGAL::parameters::do_overlap_test_of_bounded_sides(true))) {
      groups.unite(i, j);
      any = true;
    }
  }
  if (!any) return result;

  std::vector<std::vector<std::uint32_t>> members(n);
  for (std::uint32_t i = 0; i < n; ++i) members[groups.find(i)].push_back(i);
  // A shell that is no solid (a void, an open surface) near a group may be what separates
  // its members (a ball in a hollow box's void lies inside the outer shell, yet not in the
  // material): such groups stay as given, and the winding number decides there.
  for (const auto& [i, j] : pairs) {
    if (solid[i] != solid[j]) members[groups.find(solid[i] ? i : j)].clear();
  }
  if (std::none_of(members.begin(), members.end(), [](const auto& g) { return g.size() >= 2; })) {
    return result;
  }
  Scene out;
  out.files = scene.files;
  auto append_object = [&](Object o, auto&& add_triangles) {
    o.first_triangle = static_cast<std::uint32_t>(out.triangles.size());
    add_triangles();
    o.triangle_count = static_cast<std::uint32_t>(out.triangles.size()) - o.first_triangle;
    out.triangle_object.resize(out.triangles.size(),
                               static_cast<std::uint32_t>(out.objects.size()));
    out.objects.push_back(std::move(o));
  };
  std::vector<char> merged(n, 0);
  for (std::uint32_t root = 0; root < n; ++root) {
    const auto& g = members[root];
    if (g.size() < 2) continue;
    // Corefinement refines its inputs: the members' meshes are not needed afterwards.
    Mesh u = std::move(meshes[g[0]]);
    std::string name = scene.objects[shells[g[0]].object].name;
    for (std::size_t k = 1; k < g.size(); ++k) {
      Mesh next = std::move(meshes[g[k]]);
      Mesh joined;
      const std::string& other = scene.objects[shells[g[k]].object].name;
      if (!PMP::corefine_and_compute_union(u, next, joined)) {
        result.error =
            make_error(Status::kInvalidArgument, "the union of the overlapping solids '" + name +
                                                     "' and '" + other + "' could not be computed");
        return result;
      }
      u = std::move(joined);
      if (other != scene.objects[shells[g[0]].object].name) name += "+" + other;
    }
    for (std::uint32_t i : g) merged[i] = 1;
    Object o;
    o.name = name;
    o.file = scene.objects[shells[g[0]].object].file;
    append_object(o, [&] {
      std::map<Mesh::Vertex_index, std::uint32_t> index;  // vertices some face uses
      for (Mesh::Face_index f : u.faces()) {
        Tri t;
        int k = 0;
        for (Mesh::Vertex_index v : CGAL::vertices_around_face(u.halfedge(f), u)) {
          auto [it, inserted] = index.emplace(v, static_cast<std::uint32_t>(out.vertices.size()));
          if (inserted) {
            const K::Point_3& p = u.point(v);
            out.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                                      CGAL::to_double(p.z()));
          }
          if (k < 3) t[k] = it->second;
          ++k;
        }
        if (k != 3) continue;  // corefinement outputs triangles; kept safe anyway
        out.triangles.push_back(t);
        out.triangle_source.push_back({o.file, -1, 0});
      }
    });
    result.merged_objects += static_cast<std::uint32_t>(g.size());
    ++result.groups;
  }
  // Every object's remaining shells, as that object (shells_of lists them object by object).
  for (std::size_t first = 0; first < n;) {
    const std::uint32_t o = shells[first].object;
    const Object& src = scene.objects[o];
    std::vector<std::uint32_t> kept;
    std::size_t i = first;
    for (; i < n && shells[i].object == o; ++i) {
      if (!merged[i]) {
        kept.insert(kept.end(), shells[i].triangles.begin(), shells[i].triangles.end());
      }
    }
    first = i;
    if (kept.empty()) continue;
    std::sort(kept.begin(), kept.end());  // the file's order
    append_object(src, [&] {
      std::map<std::uint32_t, std::uint32_t> index;
      for (std::uint32_t t : kept) {
        Tri tri;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t v = scene.triangles[t][k];
          auto [it, inserted] = index.emplace(v, static_cast<std::uint32_t>(out.vertices.size()));
          if (inserted) out.vertices.push_back(scene.vertices[v]);
          tri[k] = it->second;
        }
        out.triangles.push_back(tri);
        out.triangle_source.push_back(t < scene.triangle_source.size()
                                          ? scene.triangle_source[t]
                                          : TriangleSource{src.file, t - src.first_triangle, 0});
      }
    });
  }
  result.scene = std::move(out);
  return result;
}

}  // namespace

SolidUnionResult solid_union(const Scene& scene) {
  return no_throw<SolidUnionResult>([&] { return union_of(scene); });
}

}  // namespace voronoi
