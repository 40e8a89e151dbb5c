// The points of the offset's leaf polygons, their global keys, and the caches every leaf shares
// (docs/offset.md, "One mechanism"). Internal to the offsets.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <mutex>
#include <shared_mutex>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "voronoi/sites.h"
#include "voronoi/tet_grid.h"

namespace medial::detail {

// The engine's names every stage of the offsets uses.
using voronoi::Corner;
using voronoi::CornerKey;
using voronoi::Error;
using voronoi::SiteCandidate;
using voronoi::SiteId;
using voronoi::SiteKind;
using voronoi::SiteSet;
using voronoi::Status;
using voronoi::Vec3;

/// A vertex of a (sub)tetrahedron: a grid corner, id (key, key), or the split point of the grid
/// edge (a, b), id (a, b) with a < b (docs/offset.md: double crossings). Never equal.
struct Vert {
  Vec3 x = Vec3::Zero();
  std::uint64_t id[2] = {0, 0};
  double f = 0.0;  ///< s d - r
  int side = 1;    ///< -1 inside the solid
  SiteId site = voronoi::kNoSite;
};
inline bool vert_less(const Vert& a, const Vert& b) {
  return std::tie(a.id[0], a.id[1]) < std::tie(b.id[0], b.id[1]);
}

/// What a Key names (the values are part of the key's hash: keep them).
enum class KeyKind : std::uint8_t {
  kNone = 0,
  kEdgeRoot = 1,    ///< a root of f on a tet edge: its two vertex ids
  kFacePoint = 2,   ///< a crease point on a tet face: three vertex ids, the site pair
  kCellPoint = 3,   ///< a leaf's (sub-)tet centre: cell index, sub-tet path
  kEdgeSplit = 4,   ///< a grid edge's split point (double crossing): its two corner keys
  kCornerSide = 5,  ///< a grid corner's side (Caches::sides): its corner key
};

/// Global key of an output point (or of a cached side), by its KeyKind.
struct Key {
  std::uint64_t k[6] = {0, 0, 0, 0, 0, 0};
  std::uint32_t s[2] = {0, 0};
  KeyKind kind = KeyKind::kNone;
  bool operator==(const Key& o) const {
    return kind == o.kind && std::equal(k, k + 6, o.k) && s[0] == o.s[0] && s[1] == o.s[1];
  }
};
inline bool key_less(const Key& a, const Key& b) {
  return std::tie(a.kind, a.k[0], a.k[1], a.k[2], a.k[3], a.k[4], a.k[5], a.s[0], a.s[1]) <
         std::tie(b.kind, b.k[0], b.k[1], b.k[2], b.k[3], b.k[4], b.k[5], b.s[0], b.s[1]);
}
struct KeyHash {
  std::size_t operator()(const Key& x) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(x.kind) + 1);
    auto mix = [&](std::uint64_t v) { h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2); };
    for (std::uint64_t v : x.k) mix(v);
    mix(std::uint64_t(x.s[0]) << 32 | x.s[1]);
    return static_cast<std::size_t>(h);
  }
};

/// A point of a leaf's offset polygon.
struct Item {
  Key key;
  Vec3 x = Vec3::Zero();
  SiteId site = voronoi::kNoSite;  ///< nearest site (a root's; the smaller of a face point's)
  SiteId label[2] = {voronoi::kNoSite, voronoi::kNoSite};  ///< the crease pair, if any
  bool crease = false;                                     ///< on two non-incident sites' sheet
  bool exact = true;
};
/// A map from keys to values each a function of its key alone, shared by threads: lookups and
/// inserts under one of 64 locks (by hash); a value computed twice by racing threads is the
/// same, the first stays.
template <class V>
class SharedMap {
 public:
  bool find(const Key& k, V& out) const {
    const std::size_t h = KeyHash{}(k);
    const Shard& s = shards_[h % kShards];
    std::shared_lock lock(s.mutex);
    auto it = s.map.find(k);
    if (it == s.map.end()) return false;
    out = it->second;
    return true;
  }
  void put(const Key& k, const V& v) {
    const std::size_t h = KeyHash{}(k);
    Shard& s = shards_[h % kShards];
    std::unique_lock lock(s.mutex);
    s.map.emplace(k, v);
  }

 private:
  static constexpr std::size_t kShards = 64;
  struct Shard {
    mutable std::shared_mutex mutex;
    std::unordered_map<Key, V, KeyHash> map;
  };
  std::array<Shard, kShards> shards_;
};
using ItemMap = SharedMap<Item>;

struct BlockOutput {
  std::vector<Item> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> folded;  ///< the triangles turned over (indices into triangles)
  std::uint64_t surface = 0, crease = 0, fallback = 0;
};

/// Points by key and grid edges' split points. Each is a function of its key alone (of the
/// grid edge or face it lies on, not of the leaf asking), so one cache serves every leaf on
/// every thread, through the refinement and the extraction, and gives each the same answer.
struct Caches {
  ItemMap items;
  SharedMap<std::pair<bool, Vert>> splits;
  /// Grid corners' sides by corner key (kind 5), kept only when the winding number decides
  /// sides: a corner is shared by ~20 cells, each asked and culled, and a winding-number query
  /// costs about as much as a leaf's whole polygonization.
  SharedMap<std::int8_t> sides;
};

/// The offset pieces of one leaf: the points and triangles of all its pieces' polygons.
struct LeafMesh {
  std::vector<Item> items;
  std::vector<std::array<int, 3>> tris;
  std::vector<std::size_t> folded;  ///< the triangles turned over (indices into tris)
  bool crossed = false, crease = false, fallback = false, folds = false;
};

}  // namespace medial::detail
