// Vertex welding: exact duplicates by hashing bit patterns, tolerance welding by a hash grid
// and union-find. Both are deterministic: the class representative is the lowest index.
#include <bit>
#include <cmath>
#include <cstring>

#include "detail/io_mesh.h"

namespace voronoi::detail {
namespace {

std::uint64_t mix(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

// Bit pattern with -0.0 folded onto +0.0 (x + 0.0 is +0.0 for x == -0.0).
std::uint64_t key_bits(double x) { return std::bit_cast<std::uint64_t>(x + 0.0); }

std::size_t table_size(std::size_t n) { return std::bit_ceil(std::max<std::size_t>(16, 2 * n)); }

std::vector<std::uint32_t> weld_exact(std::span<const Vec3> points) {
  const std::size_t n = points.size();
  std::vector<std::uint32_t> rep(n);
  const std::size_t size = table_size(n);
  const std::size_t mask = size - 1;
  std::vector<std::uint32_t> slot(size, UINT32_MAX);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t kx = key_bits(points[i].x()), ky = key_bits(points[i].y()),
                        kz = key_bits(points[i].z());
    std::size_t h = mix(kx ^ mix(ky ^ mix(kz))) & mask;
    for (;;) {
      const std::uint32_t j = slot[h];
      if (j == UINT32_MAX) {
        slot[h] = static_cast<std::uint32_t>(i);
        rep[i] = static_cast<std::uint32_t>(i);
        break;
      }
      if (key_bits(points[j].x()) == kx && key_bits(points[j].y()) == ky &&
          key_bits(points[j].z()) == kz) {
        rep[i] = j;
        break;
      }
      h = (h + 1) & mask;
    }
  }
  return rep;
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

}  // namespace

std::vector<std::uint32_t> weld_classes(std::span<const Vec3> points, double distance) {
  const std::size_t n = points.size();
  if (!(distance > 0) || !std::isfinite(distance) || n < 2) return weld_exact(points);

  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = (hi - lo).maxCoeff();
  // Cells no smaller than the distance (so neighbours are in the 27 cells around), and no more
  // than 2^40 per axis (so cell coordinates fit comfortably in 64 bits); a hair larger than the
  // distance so that rounding cannot put two points at that distance two cells apart.
  const double cell = std::max(distance, extent * 0x1p-40) * (1 + 1e-9);
  const double d2 = distance * distance;

  struct Cell {
    std::int64_t x, y, z;
  };
  auto cell_of = [&](const Vec3& p) {
    return Cell{static_cast<std::int64_t>(std::floor((p.x() - lo.x()) / cell)),
                static_cast<std::int64_t>(std::floor((p.y() - lo.y()) / cell)),
                static_cast<std::int64_t>(std::floor((p.z() - lo.z()) / cell))};
  };
  auto cell_hash = [](const Cell& c) {
    return mix(static_cast<std::uint64_t>(c.x) ^
               mix(static_cast<std::uint64_t>(c.y) ^ mix(static_cast<std::uint64_t>(c.z))));
  };

  // Open-addressing map from cell to the head of its chain of points (in insertion order).
  const std::size_t size = table_size(n);
  const std::size_t mask = size - 1;
  std::vector<Cell> keys(size);
  std::vector<std::uint32_t> head(size, UINT32_MAX);
  std::vector<std::uint32_t> chain(n, UINT32_MAX);
  auto lookup = [&](const Cell& c) -> std::size_t {  // slot of c, or of the empty slot for it
    std::size_t h = cell_hash(c) & mask;
    while (head[h] != UINT32_MAX && (keys[h].x != c.x || keys[h].y != c.y || keys[h].z != c.z)) {
      h = (h + 1) & mask;
    }
    return h;
  };

  std::vector<std::uint32_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::uint32_t>(i);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = points[i];
    const Cell c = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::size_t h = lookup({c.x + dx, c.y + dy, c.z + dz});
          for (std::uint32_t j = head[h]; j != UINT32_MAX; j = chain[j]) {
            if ((points[j] - p).squaredNorm() > d2) continue;
            const std::uint32_t a = find_root(parent, static_cast<std::uint32_t>(i));
            const std::uint32_t b = find_root(parent, j);
            if (a != b) parent[std::max(a, b)] = std::min(a, b);
          }
        }
      }
    }
    // Append i to its cell's chain; chains hold lower indices first, which does not matter.
    const std::size_t h = lookup(c);
    if (head[h] == UINT32_MAX) keys[h] = c;
    chain[i] = head[h];
    head[h] = static_cast<std::uint32_t>(i);
  }
  std::vector<std::uint32_t> rep(n);
  for (std::size_t i = 0; i < n; ++i) rep[i] = find_root(parent, static_cast<std::uint32_t>(i));
  return rep;
}

}  // namespace voronoi::detail
