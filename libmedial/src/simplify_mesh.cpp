// The offsets' simplification (offset/simplify.cpp) on a mesh it did not make: the exact
// normals, crease features and crease sides the offsets know from their sites are read from
// the input's faces instead.
#include "medial/simplify.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "offset/mesh_stages.h"
#include "voronoi/detail/union_find.h"
#include "voronoi/geometry.h"

namespace medial {

namespace {

using voronoi::Status;
using voronoi::Vec3;
using Normals = std::array<OpenMesh::Vec3d, 2>;

Vec3 vec(const OpenMesh::Vec3d& p) { return {p[0], p[1], p[2]}; }
OpenMesh::Vec3d om(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
double cos_deg(double degrees) { return std::cos(degrees * std::numbers::pi / 180.0); }

}  // namespace

voronoi::Error simplify_mesh(TriMesh& mesh, const SimplifyOptions& o, SimplifyStats* stats) {
  auto bad = [](std::string message) {
    return voronoi::make_error(Status::kInvalidArgument, std::move(message));
  };
  if (!(o.deviation >= 0.0) || !std::isfinite(o.deviation)) {
    return bad("deviation must be a finite number >= 0");
  }
  if (!(o.normal_angle >= 0.0 && o.normal_angle <= 180.0)) {
    return bad("normal angle must be in [0, 180] degrees");
  }
  if (!(o.feature_angle >= 0.0 && o.feature_angle <= 180.0)) {
    return bad("feature angle must be in [0, 180] degrees");
  }
  if (mesh.n_faces() == 0) return bad("the mesh has no faces");
  SimplifyStats st;
  st.vertices_before = mesh.n_vertices();
  st.triangles_before = mesh.n_faces();

  // The input's faces, kept as they are: the normals and the crease sides are theirs.
  const std::size_t nf = mesh.n_faces();
  std::vector<std::array<Vec3, 3>> corners(nf);
  std::vector<Vec3> normal(nf, Vec3::Zero());
  std::vector<double> area(nf, 0.0);
  Eigen::AlignedBox3d box;
  for (auto fh : mesh.faces()) {
    int k = 0;
    for (auto vh : mesh.fv_range(fh)) corners[fh.idx()][k++] = vec(mesh.point(vh));
    const auto& q = corners[fh.idx()];
    const Vec3 n = (q[1] - q[0]).cross(q[2] - q[0]);
    area[fh.idx()] = 0.5 * n.norm();
    if (area[fh.idx()] > 0.0) normal[fh.idx()] = n.normalized();
    for (const Vec3& p : q) box.extend(p);
  }
  // Regions: faces joined across the edges that are not creases.
  const double feature_cos = cos_deg(o.feature_angle);
  voronoi::UnionFind regions(nf);
  std::vector<char> sharp(mesh.n_edges(), 0);
  for (auto eh : mesh.edges()) {
    if (mesh.is_boundary(eh)) continue;
    const int f0 = mesh.face_handle(mesh.halfedge_handle(eh, 0)).idx();
    const int f1 = mesh.face_handle(mesh.halfedge_handle(eh, 1)).idx();
    if (area[f0] > 0.0 && area[f1] > 0.0 && normal[f0].dot(normal[f1]) >= feature_cos) {
      regions.unite(f0, f1);
    } else {
      sharp[eh.idx()] = 1;
    }
  }
  std::vector<std::uint32_t> region(nf);
  std::vector<std::vector<std::uint32_t>> faces_of(nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    region[f] = regions.find(f);
    faces_of[region[f]].push_back(f);
  }

  // Each vertex: off the creases one normal (the area-weighted mean of its faces'), on one
  // crease one per side and the crease named by its two regions, elsewhere kept.
  OpenMesh::VPropHandleT<std::uint64_t> feature;
  OpenMesh::VPropHandleT<Normals> normals;
  mesh.add_property(feature);
  mesh.add_property(normals);
  const OpenMesh::Vec3d zero(0.0, 0.0, 0.0);
  for (auto vh : mesh.vertices()) {
    int sharp_edges = 0;
    for (auto eh : mesh.ve_range(vh)) sharp_edges += sharp[eh.idx()];
    std::array<std::uint32_t, 2> side{};
    std::array<Vec3, 2> sum{Vec3::Zero(), Vec3::Zero()};
    int sides = 0;
    bool more = false;
    for (auto fh : mesh.vf_range(vh)) {
      const std::uint32_t r = region[fh.idx()];
      int k = 0;
      while (k < sides && side[k] != r) ++k;
      if (k == sides) {
        if (sides == 2) {
          more = true;
          break;
        }
        side[sides++] = r;
      }
      sum[k] += area[fh.idx()] * normal[fh.idx()];
    }
    std::uint64_t f = detail::kLocked;
    Normals n{zero, zero};
    if (!more && sides == 1 && sharp_edges == 0 && sum[0].norm() > 0.0) {
      f = 0;
      n = {om(sum[0].normalized()), om(sum[0].normalized())};
    } else if (!more && sides == 2 && sharp_edges == 2 && sum[0].norm() > 0.0 &&
               sum[1].norm() > 0.0) {
      f = std::uint64_t(std::min(side[0], side[1])) << 32 | std::max(side[0], side[1]);
      n = {om(sum[0].normalized()), om(sum[1].normalized())};
      ++st.crease_vertices;
    } else {
      ++st.kept_vertices;
    }
    mesh.property(feature, vh) = f;
    mesh.property(normals, vh) = n;
  }

  // A face along a crease follows the nearest input face of the crease's two regions.
  const detail::SideNormal side = [&](const Vec3& c, std::span<const std::uint32_t> candidates,
                                      Vec3& n) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const std::uint32_t r = candidates[k];
      if (std::find(candidates.begin(), candidates.begin() + k, r) != candidates.begin() + k) {
        continue;  // already searched
      }
      for (std::uint32_t t : faces_of[r]) {
        const auto& q = corners[t];
        const double d = voronoi::closest_on_triangle(c, q[0], q[1], q[2]).sq_distance;
        if (d < best && area[t] > 0.0) {
          best = d;
          n = normal[t];
        }
      }
    }
    return best < std::numeric_limits<double>::infinity();
  };
  // Round-off floor of the deviation, as the offsets have: coplanar points are coplanar.
  const double deviation = std::max(o.deviation, 1e-12 * (box.max() - box.min()).norm());
  detail::simplify(mesh, deviation, cos_deg(o.normal_angle), feature, normals, side, {}, {});
  mesh.remove_property(feature);
  mesh.remove_property(normals);
  st.vertices = mesh.n_vertices();
  st.triangles = mesh.n_faces();
  if (stats) *stats = st;
  return {};
}

}  // namespace medial
