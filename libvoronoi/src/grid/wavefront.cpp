#include "voronoi/wavefront.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "voronoi/nearest.h"

namespace voronoi {

WavefrontResult wavefront_labels(const TetGrid& grid) {
  WavefrontResult r;
  const SiteSet& sites = grid.sites();
  const auto leaves = grid.leaves();
  const auto cells = grid.cells();
  const auto corners = grid.corners();
  if (leaves.empty() || sites.size() == 0) {
    r.error = make_error(Status::kInvalidArgument, "empty grid or scene");
    return r;
  }
  const int depth = cells[leaves[0]].depth;
  for (std::uint32_t c : leaves) {
    if (cells[c].depth != depth || depth % 3 != 0) {
      r.error =
          make_error(Status::kInvalidArgument,
                     "the wavefront needs a grid refined uniformly to a multiple of 3 bisections");
      return r;
    }
  }
  // Cube of every leaf (by its centroid) at the uniform level.
  const Vec3 ext = grid.domain().max() - grid.domain().min();
  double h = 0.0;  // cube side: the longest edge of a leaf projected on an axis
  {
    const Cell& c = cells[leaves[0]];
    Eigen::AlignedBox3d b;
    for (auto k : c.corner) b.extend(corners[k].position);
    h = (b.max() - b.min()).maxCoeff();
  }
  std::array<int, 3> n;
  for (int k = 0; k < 3; ++k) n[k] = std::max(1, static_cast<int>(std::lround(ext[k] / h)));
  auto cube_of = [&](const Vec3& p) {
    std::array<int, 3> q;
    for (int k = 0; k < 3; ++k) {
      q[k] = std::clamp(static_cast<int>(std::floor((p[k] - grid.domain().min()[k]) / h)), 0,
                        n[k] - 1);
    }
    return q;
  };
  auto cube_index = [&](const std::array<int, 3>& q) {
    return (std::size_t(q[2]) * n[1] + q[1]) * n[0] + q[0];
  };
  const std::size_t ncubes = std::size_t(n[0]) * n[1] * n[2];

  // delta: the largest leaf diameter; the gather range 2 delta + eps, in cubes.
  double delta = 0.0;
  std::vector<std::size_t> leaf_cube(leaves.size());
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const Cell& c = cells[leaves[i]];
    Vec3 centre = Vec3::Zero();
    for (int a = 0; a < 4; ++a) {
      centre += corners[c.corner[a]].position;
      for (int b = a + 1; b < 4; ++b) {
        delta = std::max(delta, (corners[c.corner[a]].position - corners[c.corner[b]].position).norm());
      }
    }
    leaf_cube[i] = cube_index(cube_of(centre / 4));
  }
  r.delta = delta;
  const double range = 2.0 * delta + 1e-6 * delta;
  const int reach = static_cast<int>(std::ceil(range / h));

  // Seeds: sites whose bbox comes within `range` of a cube (a superset of the sites passing
  // within range of the cube's cells).
  std::vector<std::vector<SiteId>> seeds(ncubes);
  for (SiteId id = 0; id < sites.size(); ++id) {
    const Site& s = sites.site(id);
    Eigen::AlignedBox3d b;
    const int m = s.kind == SiteKind::kVertex ? 1 : (s.kind == SiteKind::kEdge ? 2 : 3);
    for (int i = 0; i < m; ++i) b.extend(sites.point(s.v[i]));
    const auto lo = cube_of(b.min() - Vec3::Constant(range + h));
    const auto hi = cube_of(b.max() + Vec3::Constant(range + h));
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const Vec3 cmin = grid.domain().min() + h * Vec3(x, y, z);
          const Eigen::AlignedBox3d cube(cmin, cmin + Vec3::Constant(h));
          if (cube.exteriorDistance(b) <= range) seeds[cube_index({x, y, z})].push_back(id);
        }
      }
    }
  }

  // Keys: least exact corner distance of each leaf (the order of the wave).
  const NearestQuery exact(sites, SignMethod::kPseudonormal);
  std::vector<double> corner_distance(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    corner_distance[i] = exact.nearest_unsigned(corners[i].position).distance;
  }
  std::vector<double> key(leaves.size());
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    double k = std::numeric_limits<double>::infinity();
    for (auto c : cells[leaves[i]].corner) k = std::min(k, corner_distance[c]);
    key[i] = k;
  }
  std::vector<std::uint32_t> order(leaves.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });

  // The wave. Each cube keeps the union of its processed cells' labels.
  std::vector<std::vector<SiteId>> cube_labels(ncubes);
  std::vector<std::uint32_t> stamp(sites.size(), 0);
  std::uint32_t round = 0;
  r.leaf_labels.assign(leaves.size(), {});
  std::vector<SiteId> candidates;
  for (std::uint32_t li : order) {
    ++round;
    candidates.clear();
    auto add = [&](SiteId s) {
      if (stamp[s] != round) {
        stamp[s] = round;
        candidates.push_back(s);
      }
    };
    const std::size_t ci = leaf_cube[li];
    const int cx = int(ci % n[0]), cy = int((ci / n[0]) % n[1]), cz = int(ci / (std::size_t(n[0]) * n[1]));
    for (int z = std::max(0, cz - reach); z <= std::min(n[2] - 1, cz + reach); ++z) {
      for (int y = std::max(0, cy - reach); y <= std::min(n[1] - 1, cy + reach); ++y) {
        for (int x = std::max(0, cx - reach); x <= std::min(n[0] - 1, cx + reach); ++x) {
          for (SiteId s : cube_labels[cube_index({x, y, z})]) add(s);
        }
      }
    }
    for (SiteId s : seeds[ci]) add(s);
    std::sort(candidates.begin(), candidates.end());
    r.candidates += candidates.size();
    Vec3 pos[4];
    for (int k = 0; k < 4; ++k) pos[k] = corners[cells[leaves[li]].corner[k]].position;
    grid.labeler().filter(pos, candidates, r.leaf_labels[li]);
    auto& cl = cube_labels[ci];
    for (SiteId s : r.leaf_labels[li]) {
      if (std::find(cl.begin(), cl.end(), s) == cl.end()) cl.push_back(s);
    }
  }

  // Corner labels from the wavefront's own sets (the first leaf holding the corner).
  r.corner_site.assign(corners.size(), kNoSite);
  r.corner_sq_distance.assign(corners.size(), 0.0);
  for (std::size_t li = 0; li < leaves.size(); ++li) {
    for (auto c : cells[leaves[li]].corner) {
      if (r.corner_site[c] != kNoSite) continue;
      const SiteCandidate b = sites.nearest_among(r.leaf_labels[li], corners[c].position);
      r.corner_site[c] = b.site;
      r.corner_sq_distance[c] = b.sq;
    }
  }
  return r;
}

}  // namespace voronoi
