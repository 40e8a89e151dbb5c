// orient_solids: consistent orientation of closed, inconsistently oriented objects (CGAL PMP).
#include "voronoi/orient.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <unordered_map>
#include <vector>

#include "voronoi/defects.h"
#include "voronoi/detail/no_throw.h"

namespace voronoi {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

bool repeated_corner(const Tri& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

/// For the object's triangles `tris` (scene triangle ids, none with a repeated corner): which
/// to flip so the object is consistently oriented and bounds a volume. False when no
/// orientation is consistent (CGAL had to split vertices) or CGAL refused.
bool orientation_of(const Scene& scene, const std::vector<std::uint32_t>& tris,
                    std::vector<char>& flip) {
  std::unordered_map<std::uint32_t, std::size_t> local;
  std::vector<K::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(tris.size());
  for (std::uint32_t t : tris) {
    std::vector<std::size_t> poly(3);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = scene.triangles[t][k];
      auto [it, inserted] = local.try_emplace(v, points.size());
      if (inserted) {
        const Vec3& p = scene.vertices[v];
        points.emplace_back(p.x(), p.y(), p.z());
      }
      poly[k] = it->second;
    }
    polygons.push_back(std::move(poly));
  }
  const std::vector<std::vector<std::size_t>> given = polygons;
  const std::size_t n_points = points.size();
  if (!PMP::orient_polygon_soup(points, polygons) || points.size() != n_points) return false;
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  if (mesh.number_of_faces() != polygons.size() || mesh.number_of_vertices() != n_points ||
      !CGAL::is_closed(mesh)) {
    return false;
  }
  if (!PMP::does_self_intersect(mesh)) {
    PMP::orient_to_bound_a_volume(mesh);
  } else {
    PMP::orient(mesh);  // each component outward
  }
  flip.assign(tris.size(), 0);
  std::size_t i = 0;
  for (Mesh::Face_index f : mesh.faces()) {  // in insertion order: face i is polygon i
    std::array<std::size_t, 3> c{};
    int k = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (k < 3) c[k] = v;
      ++k;
    }
    const auto& g = given[i];
    if (k != 3) return false;
    // The same cycle, rotated, keeps the orientation; the reversed cycle flips it.
    bool same = false, reversed = false;
    for (int r = 0; r < 3; ++r) {
      same = same || (c[r] == g[0] && c[(r + 1) % 3] == g[1] && c[(r + 2) % 3] == g[2]);
      reversed = reversed || (c[r] == g[0] && c[(r + 2) % 3] == g[1] && c[(r + 1) % 3] == g[2]);
    }
    if (same == reversed) return false;  // not this polygon's corners
    flip[i] = reversed;
    ++i;
  }
  return i == tris.size();
}

/// Whether another object's box holds object o's box (`boxes`: every object's, made on first
/// use): then an inside-out o may be a void of it, given as its own object, and stays.
bool inside_another(const Scene& scene, std::uint32_t o, std::vector<Eigen::AlignedBox3d>& boxes) {
  if (boxes.empty()) {
    boxes.resize(scene.objects.size());
    for (std::uint32_t k = 0; k < scene.objects.size(); ++k) {
      const Object& obj = scene.objects[k];
      for (std::uint32_t t = obj.first_triangle; t < obj.first_triangle + obj.triangle_count; ++t) {
        for (std::uint32_t v : scene.triangles[t]) boxes[k].extend(scene.vertices[v]);
      }
    }
  }
  for (std::uint32_t k = 0; k < scene.objects.size(); ++k) {
    if (k != o && boxes[k].contains(boxes[o])) return true;
  }
  return false;
}

OrientResult orient_each(const Scene& scene) {
  OrientResult result;
  std::vector<std::uint32_t> to_flip;
  std::vector<Eigen::AlignedBox3d> boxes;
  for (std::uint32_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    std::vector<std::uint32_t> tris;
    std::vector<Tri> faces;
    for (std::uint32_t t = obj.first_triangle; t < obj.first_triangle + obj.triangle_count; ++t) {
      if (repeated_corner(scene.triangles[t])) continue;
      tris.push_back(t);
      faces.push_back(scene.triangles[t]);
    }
    const Topology topo = mesh_topology(faces);
    if (!topo.closed() || tris.empty()) continue;
    if (topo.consistently_oriented()) {
      // Inside out as a whole (an inverted solid, or a void with nothing around it): every
      // triangle turns. A hollow part (outer shell out, inner in) has a positive volume.
      double volume = 0.0;
      for (const Tri& t : faces) {
        volume += scene.vertices[t[0]].dot(scene.vertices[t[1]].cross(scene.vertices[t[2]]));
      }
      if (volume < 0.0 && !inside_another(scene, o, boxes)) {
        ++result.reoriented_objects;
        to_flip.insert(to_flip.end(), tris.begin(), tris.end());
      }
      continue;
    }
    std::vector<char> flip;
    bool ok = false;
    try {
      ok = orientation_of(scene, tris, flip);
    } catch (...) {  // a CGAL precondition: keep the object as given
      ok = false;
    }
    if (!ok) {
      ++result.unorientable_objects;
      continue;
    }
    ++result.reoriented_objects;
    for (std::size_t i = 0; i < tris.size(); ++i) {
      if (flip[i]) to_flip.push_back(tris[i]);
    }
  }
  if (to_flip.empty()) return result;
  result.scene = scene;
  for (std::uint32_t t : to_flip)
    std::swap(result.scene.triangles[t][1], result.scene.triangles[t][2]);
  result.flipped_triangles = to_flip.size();
  return result;
}

}  // namespace

OrientResult orient_solids(const Scene& scene) {
  return no_throw<OrientResult>([&] { return orient_each(scene); });
}

}  // namespace voronoi
