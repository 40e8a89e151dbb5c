// OpenVDB as a benchmark peer (library vorotet_bench_openvdb): meshToVolume's narrow band
// (bench_field) and the level-set offset meshToVolume + volumeToMesh (bench_offset). OpenVDB's
// headers stay in peer_openvdb.cpp; only the targets that link this library link OpenVDB.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "bench/harness.h"
#include "voronoi/distance_field.h"
#include "voronoi/scene.h"

namespace vorotet_bench {

/// openvdb::initialize(); call once in a process before the calls below (not timed).
void openvdb_initialize();

/// OpenVDB's unsigned narrow band of a scene on our sample grid: meshToVolume<FloatGrid> with
/// UNSIGNED_DISTANCE_FIELD, exterior and interior band `band` voxels, voxel size g.spacing and
/// index (i, j, k) at our sample (i, j, k) (double index-space vertices), plus the index grid of
/// each voxel's closest polygon.
class OpenVdbBand {
 public:
  OpenVdbBand();
  /// Computes the band (the timed part: only meshToVolume).
  OpenVdbBand(const voronoi::Scene& s, const voronoi::GridSpec& g, float band);
  ~OpenVdbBand();
  OpenVdbBand(OpenVdbBand&&) noexcept;
  OpenVdbBand& operator=(OpenVdbBand&&) noexcept;

  /// False for a default-constructed band.
  bool computed() const;
  /// Number of active voxels of the distance grid.
  std::uint64_t active_voxels() const;
  /// Calls f(i, j, k) for every active voxel.
  void for_each_active(const std::function<void(int, int, int)>& f) const;
  /// The voxel (i, j, k): true when active, with its value; `triangle` is its closest polygon
  /// (the index grid's value, also for inactive voxels; negative when none). Not thread-safe
  /// (cached accessors).
  bool probe(int i, int j, int k, float& value, std::int32_t& triangle) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// OpenVDB's offset at signed distance r: signed narrow-band level set of voxel size h (origin
/// at the scene's bbox minimum) wide enough to hold the iso-surface d = r (|r|/h + 2 voxels on
/// its side, 3 on the other), meshed by volumeToMesh at isovalue r, adaptivity 0; quads split in
/// two triangles, every triangle reversed so normals point out of the offset solid.
/// `m` receives the time and peak memory of the two OpenVDB calls; `active_voxels` the level
/// set's active voxel count.
Soup openvdb_offset(const voronoi::Scene& scene, double r, double h, Measure& m,
                    std::uint64_t& active_voxels);

}  // namespace vorotet_bench
