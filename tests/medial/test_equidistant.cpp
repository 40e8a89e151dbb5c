// Equidistant surfaces between two objects as half-edge meshes (medial::equidistant_mesh):
// manifold (OpenMesh accepts every triangle), oriented from object a to object b, every exact
// vertex equidistant to the two objects (brute force over each object's sites), boundary only on
// the domain box, and written/read back through OpenMesh.
#include <gtest/gtest.h>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include <cstdio>
#include <filesystem>

#include "common/fixtures.h"
#include "medial/equidistant.h"
#include "shapes/shapes.h"
#include "voronoi/polygonize.h"

using namespace voronoi;

namespace {

double object_distance(const SiteSet& sites, std::uint32_t object, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (SiteId s = 0; s < sites.size(); ++s) {
    if (sites.owner(s) == object) best = std::min(best, sites.squared_distance(s, p));
  }
  return std::sqrt(best);
}

struct TwoBoxes {
  Scene scene =
      vorotet_shapes::combine({vorotet_shapes::box(Vec3(0, 0, 0), Vec3(1, 1.2, 0.9)),
                               vorotet_shapes::box(Vec3(1.6, 0.1, -0.2), Vec3(2.5, 1.0, 0.8))});
  SiteSet sites{scene};

  /// The objects-filter diagram of the two boxes.
  VoronoiSurface diagram(int resolution, int max_depth) const {
    VoronoiOptions o;
    o.filter = VoronoiFilter::kObjects;
    o.resolution = resolution;
    o.max_depth = max_depth;
    return voronoi_diagram(sites, o).surface;
  }
};

TEST(Equidistant, TwoBoxesManifoldEquidistantOriented) {
  TwoBoxes b;
  const VoronoiSurface s = b.diagram(8, 9);
  const medial::EquidistantResult r = medial::equidistant_mesh(s, b.sites, 0, 1);
  ASSERT_TRUE(r.error.ok()) << r.error.message;
  ASSERT_GT(r.triangles, 100u);
  EXPECT_EQ(r.rejected, 0u) << "OpenMesh refused triangles: the surface is not a manifold there";
  EXPECT_EQ(r.mesh.n_faces(), r.triangles);
  const double L = b.scene.bbox().diagonal().norm();
  std::size_t exact_vertices = 0;
  double worst_gap = 0.0;
  for (const auto& t : s.triangles) {
    if (t.fallback) continue;
    for (auto vi : t.v) {
      const Vec3& p = s.points[vi].position;
      worst_gap = std::max(worst_gap, std::abs(object_distance(b.sites, 0, p) -
                                               object_distance(b.sites, 1, p)) / L);
      ++exact_vertices;
    }
  }
  EXPECT_GT(exact_vertices, 0u);
  EXPECT_LE(worst_gap, 1e-9);
  // Between the facing sides (x = 1 and x = 1.6) the surface is the plane x = 1.3, and its
  // normals point from object 0 (left) to object 1 (right).
  OpenMesh::FPropHandleT<int> fallback;
  ASSERT_TRUE(r.mesh.get_property_handle(fallback, "fallback"));
  std::size_t mid = 0, wrong = 0;
  for (auto f : r.mesh.faces()) {
    if (r.mesh.property(fallback, f)) continue;
    const auto c = r.mesh.calc_face_centroid(f);
    if (c[1] < 0.2 || c[1] > 0.9 || c[2] < 0.1 || c[2] > 0.7) continue;
    // Area vector; zero-area triangles (points that coincide) have no direction.
    auto h = r.mesh.halfedge_handle(f);
    const auto p0 = r.mesh.point(r.mesh.from_vertex_handle(h));
    const auto p1 = r.mesh.point(r.mesh.to_vertex_handle(h));
    const auto p2 = r.mesh.point(r.mesh.to_vertex_handle(r.mesh.next_halfedge_handle(h)));
    const auto n = (p1 - p0) % (p2 - p0);
    if (n.norm() <= 1e-12) continue;
    ++mid;
    wrong += n[0] <= 0;
  }
  EXPECT_GT(mid, 0u);
  EXPECT_EQ(wrong, 0u);
  // The surface is unbounded: the domain box cuts it, so it has a boundary.
  EXPECT_GT(r.boundary_edges, 0u);
}

TEST(Equidistant, RejectsBadObjectsAndWritesFormats) {
  TwoBoxes b;
  const VoronoiSurface s = b.diagram(4, 6);
  EXPECT_EQ(medial::equidistant_mesh(s, b.sites, 0, 0).error.status, Status::kInvalidArgument);
  EXPECT_EQ(medial::equidistant_mesh(s, b.sites, 0, 7).error.status, Status::kInvalidArgument);
  const auto r = medial::equidistant_mesh(s, b.sites, 1, 0);
  ASSERT_TRUE(r.error.ok());
  const auto dir = std::filesystem::temp_directory_path() / "vorotet_equidistant_test";
  std::filesystem::create_directories(dir);
  for (const char* ext : {".off", ".obj", ".ply", ".stl"}) {
    const std::string path = (dir / (std::string("eq") + ext)).string();
    ASSERT_TRUE(medial::write_mesh(path, r.mesh).ok()) << path;
    medial::TriMesh back;
    OpenMesh::IO::Options opt;
    ASSERT_TRUE(OpenMesh::IO::read_mesh(back, path, opt)) << path;
    EXPECT_EQ(back.n_faces(), r.mesh.n_faces()) << path;
  }
  EXPECT_EQ(medial::write_mesh((dir / "eq.xyz").string(), r.mesh).status,
            Status::kInvalidArgument);
  const std::string missing = (dir / "no" / "such" / "dir.off").string();
  EXPECT_FALSE(medial::write_mesh(missing, r.mesh).ok());
  EXPECT_FALSE(std::filesystem::exists(missing));
  std::filesystem::remove_all(dir);
}

}  // namespace
