// OpenVDB as a benchmark peer (apps/bench/peer_openvdb.h).
#include "bench/peer_openvdb.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>
#include <vector>

namespace vorotet_bench {

namespace {

/// OpenVDB mesh adapter: the scene's double vertices in index space (origin, voxel size h).
struct VdbMesh {
  const voronoi::Scene* scene;
  voronoi::Vec3 origin;
  double inv_h;
  std::size_t polygonCount() const { return scene->triangles.size(); }
  std::size_t pointCount() const { return scene->vertices.size(); }
  std::size_t vertexCount(std::size_t) const { return 3; }
  void getIndexSpacePoint(std::size_t n, std::size_t v, openvdb::Vec3d& pos) const {
    const voronoi::Vec3 p = (scene->vertices[scene->triangles[n][v]] - origin) * inv_h;
    pos = openvdb::Vec3d(p.x(), p.y(), p.z());
  }
};

/// The linear transform of voxel size h whose index (0, 0, 0) is at `origin`.
openvdb::math::Transform::Ptr transform(const voronoi::Vec3& origin, double h) {
  openvdb::math::Transform::Ptr xf = openvdb::math::Transform::createLinearTransform(h);
  xf->postTranslate(openvdb::Vec3d(origin.x(), origin.y(), origin.z()));
  return xf;
}

}  // namespace

void openvdb_initialize() { openvdb::initialize(); }

struct OpenVdbBand::Impl {
  openvdb::FloatGrid::Ptr distance;
  openvdb::Int32Grid::Ptr triangle;
  std::unique_ptr<openvdb::FloatGrid::ConstAccessor> distance_acc;
  std::unique_ptr<openvdb::Int32Grid::ConstAccessor> triangle_acc;
};

OpenVdbBand::OpenVdbBand() = default;
OpenVdbBand::~OpenVdbBand() = default;
OpenVdbBand::OpenVdbBand(OpenVdbBand&&) noexcept = default;
OpenVdbBand& OpenVdbBand::operator=(OpenVdbBand&&) noexcept = default;

OpenVdbBand::OpenVdbBand(const voronoi::Scene& s, const voronoi::GridSpec& g, float band)
    : impl_(std::make_unique<Impl>()) {
  const openvdb::math::Transform::Ptr xf = transform(g.origin, g.spacing);
  impl_->triangle = openvdb::Int32Grid::create(openvdb::Int32(openvdb::util::INVALID_IDX));
  const VdbMesh mesh{&s, g.origin, 1.0 / g.spacing};
  impl_->distance = openvdb::tools::meshToVolume<openvdb::FloatGrid>(
      mesh, *xf, band, band, openvdb::tools::UNSIGNED_DISTANCE_FIELD, impl_->triangle.get());
}

bool OpenVdbBand::computed() const { return impl_ && impl_->distance; }

std::uint64_t OpenVdbBand::active_voxels() const { return impl_->distance->activeVoxelCount(); }

void OpenVdbBand::for_each_active(const std::function<void(int, int, int)>& f) const {
  for (auto it = impl_->distance->cbeginValueOn(); it; ++it) {
    const openvdb::Coord c = it.getCoord();
    f(c.x(), c.y(), c.z());
  }
}

bool OpenVdbBand::probe(int i, int j, int k, float& value, std::int32_t& triangle) const {
  if (!impl_->distance_acc) {
    impl_->distance_acc =
        std::make_unique<openvdb::FloatGrid::ConstAccessor>(impl_->distance->getConstAccessor());
    impl_->triangle_acc =
        std::make_unique<openvdb::Int32Grid::ConstAccessor>(impl_->triangle->getConstAccessor());
  }
  const openvdb::Coord c(i, j, k);
  const bool active = impl_->distance_acc->probeValue(c, value);
  triangle = impl_->triangle_acc->getValue(c);
  return active;
}

Soup openvdb_offset(const voronoi::Scene& scene, double r, double h, Measure& m,
                    std::uint64_t& active_voxels) {
  const Stopwatch w;
  const voronoi::Vec3 origin = scene.bbox().min();
  const openvdb::math::Transform::Ptr xf = transform(origin, h);
  const VdbMesh mesh{&scene, origin, 1.0 / h};
  const float wide = static_cast<float>(std::abs(r) / h + 2.0);
  const float exterior = r > 0 ? wide : 3.0f;
  const float interior = r < 0 ? wide : 3.0f;
  const openvdb::FloatGrid::Ptr grid =
      openvdb::tools::meshToVolume<openvdb::FloatGrid>(mesh, *xf, exterior, interior);
  active_voxels = grid->activeVoxelCount();
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, r, 0.0);
  m = {w.seconds(), peak_rss_bytes()};
  Soup s;
  s.points.reserve(points.size());
  for (const auto& p : points) s.points.emplace_back(p.x(), p.y(), p.z());
  s.triangles.reserve(triangles.size() + 2 * quads.size());
  // volumeToMesh winds its polygons with normals into the level set's negative side: reversed
  // here, so every method's normals point out of the offset solid.
  for (const auto& t : triangles) s.triangles.push_back({t[0], t[2], t[1]});
  for (const auto& q : quads) {
    s.triangles.push_back({q[0], q[2], q[1]});
    s.triangles.push_back({q[0], q[3], q[2]});
  }
  return s;
}

}  // namespace vorotet_bench
