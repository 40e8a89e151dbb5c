#include "voronoi/tet_grid.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "voronoi/detail/threads.h"

namespace voronoi {

namespace {
constexpr int kPerms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

Corner nearest_corner(const SiteSet& sites, std::span<const SiteId> list, const Vec3& p,
                      SiteId hint = kNoSite) {
  const SiteCandidate b = sites.nearest_among(list, p, hint);
  Corner c;
  c.position = p;
  c.site = b.site;
  c.sq_distance = b.sq;
  c.closest = b.point;
  return c;
}

double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a);
}
}  // namespace

GridLayout grid_layout(const SiteSet& sites, const TetGridOptions& options) {
  Eigen::AlignedBox3d box = options.domain;
  if (box.isEmpty()) {
    for (SiteId v = 0; v < sites.num_vertices(); ++v) box.extend(sites.point(v));
    if (box.isEmpty()) box.extend(Vec3::Zero());
    const double L = (box.max() - box.min()).norm();
    const double pad = std::max(options.margin * L, 1e-9 * (1.0 + box.max().cwiseAbs().maxCoeff()));
    box.min() -= Vec3::Constant(pad);
    box.max() += Vec3::Constant(pad);
    if (options.stagger) {
      const double h0 = (box.max() - box.min()).maxCoeff() / std::max(1, options.base_cubes);
      box.min() -= h0 * Vec3(0.10355, 0.18301, 0.11803);
    }
  }
  return grid_layout(box, options.base_cubes, options.max_depth);
}

GridLayout grid_layout(const Eigen::AlignedBox3d& box, int base_cubes, int max_depth) {
  const Vec3 ext = box.max() - box.min();
  GridLayout layout;
  layout.origin = box.min();
  layout.h0 = ext.maxCoeff() / std::max(1, base_cubes);
  for (int k = 0; k < 3; ++k) {
    // Clamped before the cast: a base cube count past 2^32 is refused by any budget anyway.
    layout.cubes[k] = static_cast<std::uint32_t>(
        std::clamp(std::ceil(ext[k] / layout.h0 - 1e-9), 1.0, 4294967295.0));
  }
  // Lattice: 2^C units per base cube, C = ceil(max_depth / 3), all coordinates < 2^21.
  layout.max_depth = std::clamp(max_depth, 0, 60);
  int C = (layout.max_depth + 2) / 3;
  const std::uint32_t most = *std::max_element(layout.cubes.begin(), layout.cubes.end());
  while (C > 0 && (std::uint64_t(most) << C) >= (1u << 21)) --C;
  layout.max_depth = std::min(layout.max_depth, 3 * C);
  return layout;
}

TetGrid::TetGrid(const SiteSet& sites, const TetGridOptions& options)
    : sites_(&sites), labeler_(sites) {
  // Domain: cubes of side h0 covering the (given or grown) box from its min corner.
  const GridLayout layout = grid_layout(sites, options);
  cubes_ = layout.cubes;
  const double h0 = layout.h0;
  // Lattice: 2^C units per base cube, C = ceil(max_depth / 3) (see grid_layout).
  const int max_depth = max_depth_ = layout.max_depth;
  const int C = (max_depth + 2) / 3;
  cube_side_ = 1u << C;
  unit_ = h0 / cube_side_;
  origin_ = layout.origin;
  domain_ = Eigen::AlignedBox3d(origin_, origin_ + h0 * Vec3(cubes_[0], cubes_[1], cubes_[2]));

  // Root cells: the 6 Kuhn tetrahedra of every base cube; their parent set is every site.
  std::vector<std::uint32_t> new_corners;
  for (std::uint32_t ck = 0; ck < cubes_[2]; ++ck) {
    for (std::uint32_t cj = 0; cj < cubes_[1]; ++cj) {
      for (std::uint32_t ci = 0; ci < cubes_[0]; ++ci) {
        for (const auto& perm : kPerms) {
          std::array<std::uint32_t, 3> x = {ci * cube_side_, cj * cube_side_, ck * cube_side_};
          Cell cell;
          cell.corner[0] = corner_at(x, new_corners);
          for (int s = 0; s < 3; ++s) {
            x[perm[s]] += cube_side_;
            cell.corner[s + 1] = corner_at(x, new_corners);
          }
          cells_.push_back(cell);
        }
      }
    }
  }
  // Root labels. Boxes of base cubes, halved along their longest side down to single cubes,
  // are each filtered from their parent box's set (the labeler takes a box's 8 corners; the
  // whole domain's parent is every site). Root corners are labeled from the set of a cube
  // holding them, a cube's 6 tetrahedra filtered from the cube's set, except those the cull
  // rejects: they keep no set, and the cube's set stands for their ancestor's. All sound: a
  // box holds its sub-boxes, cells and corners. Filtering every cube from all sites, and every
  // root tetrahedron, took 3.1 s of armadillo's -5% offset (392 cubes, 156k sites).
  corner_source_.assign(corners_.size(), Cell::kNone);
  // Both stages run in an arena of `threads` when given (the grid never depends on it).
  run_with_threads(options.threads, [&] {
    const std::size_t ncubes = cells_.size() / 6;
    std::vector<std::vector<SiteId>> cube_sets(ncubes);
    using Range = std::array<std::uint32_t, 6>;  // [lo, hi) in base cubes per axis
    std::function<void(const Range&, std::span<const SiteId>)> halve =
        [&](const Range& r, std::span<const SiteId> parent) {
          Vec3 box[8];
          for (int b = 0; b < 8; ++b) {
            box[b] = lattice_point((b & 1 ? r[3] : r[0]) * cube_side_,
                                   (b & 2 ? r[4] : r[1]) * cube_side_,
                                   (b & 4 ? r[5] : r[2]) * cube_side_);
          }
          std::vector<SiteId> mine;
          labeler_.filter(box, parent, mine);
          int axis = 0;
          for (int k = 1; k < 3; ++k) {
            if (r[k + 3] - r[k] > r[axis + 3] - r[axis]) axis = k;
          }
          if (r[axis + 3] - r[axis] == 1) {
            cube_sets[cube_index({r[0], r[1], r[2]})] = std::move(mine);
            return;
          }
          Range a = r, b = r;
          a[axis + 3] = b[axis] = (r[axis] + r[axis + 3]) / 2;
          tbb::parallel_invoke([&] { halve(a, mine); }, [&] { halve(b, mine); });
        };
    halve({0, 0, 0, cubes_[0], cubes_[1], cubes_[2]}, labeler_.all_sites());
    tbb::parallel_for(std::size_t(0), corners_.size(), [&](std::size_t i) {
      const CornerKey key = corners_[i].key;
      auto cube = corner_coords(key);
      for (int k = 0; k < 3; ++k) cube[k] = std::min(cube[k] / cube_side_, cubes_[k] - 1);
      corners_[i] = nearest_corner(sites, cube_sets[cube_index(cube)], corners_[i].position);
      corners_[i].key = key;
    });
    std::vector<std::vector<SiteId>> lists(cells_.size());
    std::vector<char> culled(cells_.size(), 0);
    tbb::parallel_for(std::size_t(0), cells_.size(), [&](std::size_t c) {
      if (options.cull) {
        CellView v = view(static_cast<std::uint32_t>(c));
        v.labels = {};
        culled[c] = options.cull(v);
        if (culled[c]) return;
      }
      Vec3 pos[4];
      for (int i = 0; i < 4; ++i) pos[i] = corners_[cells_[c].corner[i]].position;
      labeler_.filter(pos, cube_sets[c / 6], lists[c]);
    });
    cube_labels_.assign(ncubes, {0, 0});
    for (std::size_t c = 0; c < cells_.size(); ++c) {
      if (culled[c]) {
        cells_[c].labeled = false;
        auto& [offset, count] = cube_labels_[c / 6];
        if (count == 0 && !cube_sets[c / 6].empty()) {
          offset = static_cast<std::uint32_t>(labels_.size());
          count = static_cast<std::uint32_t>(cube_sets[c / 6].size());
          labels_.insert(labels_.end(), cube_sets[c / 6].begin(), cube_sets[c / 6].end());
        }
        continue;
      }
      cells_[c].label_offset = static_cast<std::uint32_t>(labels_.size());
      cells_[c].label_count = static_cast<std::uint32_t>(lists[c].size());
      labels_.insert(labels_.end(), lists[c].begin(), lists[c].end());
    }
  });
  for (std::uint32_t c = 0; c < cells_.size(); ++c) leaves_.push_back(c);

  auto refine = options.refine;
  if (!refine) refine = [](const CellView& v) { return v.labels.size() > 1 && !v.exact(); };

  std::vector<char> settled;
  // Leaf cells around each corner, kept up to date by split(): the leaves that share an edge
  // are the leaves around one of its ends holding the other.
  std::vector<std::vector<std::uint32_t>> around(corners_.size());
  auto attach = [&](std::uint32_t c) {
    if (around.size() < corners_.size()) around.resize(corners_.size());
    for (std::uint32_t v : cells_[c].corner) around[v].push_back(c);
  };
  for (std::uint32_t c = 0; c < cells_.size(); ++c) attach(c);
  std::deque<std::uint32_t> work;
  std::vector<std::uint32_t> new_cells;
  // Bisects leaf c; queues its children and every leaf that shares the bisected edge (its
  // midpoint now hangs on them).
  auto split = [&](std::uint32_t c) {
    const std::uint32_t p = cells_[c].corner[0], q = cells_[c].corner[cells_[c].tag];
    for (std::uint32_t v : cells_[c].corner) {
      auto& list = around[v];
      list.erase(std::find(list.begin(), list.end(), c));
    }
    bisect(c, new_cells, new_corners);
    const std::uint32_t first = cells_[c].first_child;
    attach(first);
    attach(first + 1);
    work.push_back(first);
    work.push_back(first + 1);
    for (std::uint32_t o : around[p]) {
      const auto& oc = cells_[o].corner;
      if (std::find(oc.begin(), oc.end(), q) != oc.end()) work.push_back(o);
    }
  };
  auto hanging = [&](std::uint32_t c) {
    for (const auto& e : kEdges) {
      const auto a = corner_coords(corners_[cells_[c].corner[e[0]]].key);
      const auto b = corner_coords(corners_[cells_[c].corner[e[1]]].key);
      if (((a[0] + b[0]) | (a[1] + b[1]) | (a[2] + b[2])) & 1u) continue;
      const CornerKey mid = corner_key((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2);
      if (corner_index_.count(mid)) return true;
    }
    return false;
  };
  auto run = [&] {
    for (;;) {
      // 1. Leaves the consumer wants refined (predicate evaluated in parallel, kept in order).
      //    A leaf the predicate declined is not asked again (the predicate is a pure function
      //    of the cell view, which stays the same while the cell stays a leaf).
      std::vector<char> want(leaves_.size(), 0);
      settled.resize(cells_.size(), 0);
      tbb::parallel_for(std::size_t(0), leaves_.size(), [&](std::size_t i) {
        const Cell& c = cells_[leaves_[i]];
        if (settled[leaves_[i]] || !c.labeled || c.depth >= max_depth) return;
        want[i] = refine(view(leaves_[i]));
        if (!want[i]) settled[leaves_[i]] = 1;
      });
      if (options.max_cells > 0) {
        const std::size_t wanted =
            static_cast<std::size_t>(std::count(want.begin(), want.end(), 1));
        if (wanted > 0 && cells_.size() + 2 * wanted > options.max_cells) {
          budget_reached_ = true;  // the last round's grid is kept: conforming, labeled
          break;
        }
      }
      new_cells.clear();
      new_corners.clear();
      for (std::size_t i = 0; i < leaves_.size(); ++i) {
        if (want[i]) split(leaves_[i]);
      }
      if (new_cells.empty()) break;
      // 2. Conforming closure: bisect every leaf with a corner at the midpoint of one of its
      //    edges (a hanging vertex), until there is none. A leaf can only get one where a
      //    bisection made it (the queued leaves), so only those are looked at; sequential, in
      //    queue order.
      while (!work.empty()) {
        const std::uint32_t c = work.front();
        work.pop_front();
        if (cells_[c].leaf() && hanging(c)) split(c);
      }
      // 3. Label the new corners from the set of the cell that created them, then the new
      //    cells, parents before children (ascending depth), in parallel within a depth.
      std::stable_sort(new_cells.begin(), new_cells.end(), [&](std::uint32_t a, std::uint32_t b) {
        return cells_[a].depth < cells_[b].depth;
      });
      label_new(new_cells, new_corners, options);
      leaves_.clear();
      for (std::uint32_t c = 0; c < cells_.size(); ++c) {
        if (cells_[c].leaf()) leaves_.push_back(c);
      }
    }
  };
  run_with_threads(options.threads, run);
}

std::uint32_t TetGrid::corner_at(const std::array<std::uint32_t, 3>& ijk,
                                 std::vector<std::uint32_t>& new_corners) {
  const CornerKey key = corner_key(ijk[0], ijk[1], ijk[2]);
  auto [it, inserted] = corner_index_.try_emplace(key, static_cast<std::uint32_t>(corners_.size()));
  if (inserted) {
    Corner c;
    c.key = key;
    c.position = lattice_point(ijk[0], ijk[1], ijk[2]);
    corners_.push_back(c);
    new_corners.push_back(it->second);
  }
  return it->second;
}

void TetGrid::bisect(std::uint32_t ci, std::vector<std::uint32_t>& new_cells,
                     std::vector<std::uint32_t>& new_corners) {
  const Cell c = cells_[ci];
  const int k = c.tag;
  const auto a = corner_coords(corners_[c.corner[0]].key);
  const auto b = corner_coords(corners_[c.corner[k]].key);
  const std::size_t before = corners_.size();
  const std::uint32_t z =
      corner_at({(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2}, new_corners);
  if (corners_.size() > before) corner_source_.push_back(ci);
  // Maubach: T1 = (x0..x_{k-1}, z, x_{k+1}..x3), T2 = (x1..x_k, z, x_{k+1}..x3).
  Cell t1, t2;
  for (int i = 0; i < k; ++i) t1.corner[i] = c.corner[i];
  t1.corner[k] = z;
  for (int i = 0; i < k; ++i) t2.corner[i] = c.corner[i + 1];
  t2.corner[k] = z;
  for (int i = k + 1; i < 4; ++i) t1.corner[i] = t2.corner[i] = c.corner[i];
  t1.tag = t2.tag = static_cast<std::uint8_t>(k > 1 ? k - 1 : 3);
  t1.depth = t2.depth = static_cast<std::uint8_t>(c.depth + 1);
  t1.parent = t2.parent = ci;
  const auto first = static_cast<std::uint32_t>(cells_.size());
  cells_[ci].first_child = first;
  cells_.push_back(t1);
  cells_.push_back(t2);
  new_cells.push_back(first);
  new_cells.push_back(first + 1);
}

std::span<const SiteId> TetGrid::labels_or_ancestor(std::uint32_t c) const {
  while (!cells_[c].labeled) {
    if (cells_[c].parent == Cell::kNone) {  // a culled root: its base cube's set
      const auto& [offset, count] = cube_labels_[c / 6];
      return {labels_.data() + offset, count};
    }
    c = cells_[c].parent;
  }
  return labels(cells_[c]);
}

void TetGrid::label_new(std::span<const std::uint32_t> new_cells,
                        std::span<const std::uint32_t> new_corners, const TetGridOptions& options) {
  const auto& cull = options.cull;
  const int every = std::max(1, options.label_every);
  // Corners first (the cull test reads them). A corner's source cell made it this round, so
  // it or an ancestor holds a set. New cells are unlabeled until their depth comes below.
  for (std::uint32_t c : new_cells) cells_[c].labeled = false;
  const std::uint32_t first_new =
      new_corners.empty() ? 0 : *std::min_element(new_corners.begin(), new_corners.end());
  tbb::parallel_for(std::size_t(0), new_corners.size(), [&](std::size_t i) {
    Corner& corner = corners_[new_corners[i]];
    const CornerKey key = corner.key;
    const std::uint32_t source = corner_source_[new_corners[i]];
    // The corner is the midpoint of the source's refinement edge: its first end's label is near.
    const std::uint32_t end = cells_[source].corner[0];
    corner = nearest_corner(*sites_, labels_or_ancestor(source), corner.position,
                            end < first_new ? corners_[end].site : kNoSite);
    corner.key = key;
  });
  std::vector<std::vector<SiteId>> lists(new_cells.size());
  std::vector<char> culled(new_cells.size(), 0);
  auto shares = [&](const Cell& c) { return c.depth % every != 0; };
  std::size_t begin = 0;
  while (begin < new_cells.size()) {
    std::size_t end = begin;
    while (end < new_cells.size() &&
           cells_[new_cells[end]].depth == cells_[new_cells[begin]].depth) {
      ++end;
    }
    tbb::parallel_for(begin, end, [&](std::size_t i) {
      const Cell& c = cells_[new_cells[i]];
      if (cull) {
        CellView v = view(new_cells[i]);
        v.labels = {};
        culled[i] = cull(v);
        if (culled[i]) return;
      }
      if (shares(c)) return;
      Vec3 pos[4];
      for (int k = 0; k < 4; ++k) pos[k] = corners_[c.corner[k]].position;
      labeler_.filter(pos, labels_or_ancestor(c.parent), lists[i]);
    });
    // Store this depth's sets now: the next depth filters from them.
    for (std::size_t i = begin; i < end; ++i) {
      Cell& c = cells_[new_cells[i]];
      c.labeled = !culled[i];
      if (c.labeled && shares(c)) {
        const std::span<const SiteId> a = labels_or_ancestor(c.parent);
        c.label_offset = static_cast<std::uint32_t>(a.data() - labels_.data());
        c.label_count = static_cast<std::uint32_t>(a.size());
        continue;
      }
      c.label_offset = static_cast<std::uint32_t>(labels_.size());
      c.label_count = static_cast<std::uint32_t>(lists[i].size());
      labels_.insert(labels_.end(), lists[i].begin(), lists[i].end());
    }
    begin = end;
  }
}

CellView TetGrid::view(std::uint32_t ci) const {
  const Cell& c = cells_[ci];
  std::array<const Corner*, 4> cs;
  SiteId distinct[4];
  int n = 0;
  for (int i = 0; i < 4; ++i) {
    cs[i] = &corners_[c.corner[i]];
    if (std::find(distinct, distinct + n, cs[i]->site) == distinct + n) distinct[n++] = cs[i]->site;
  }
  return CellView{c, cs, labels(c), n};
}

std::uint32_t TetGrid::find_corner(CornerKey key) const {
  auto it = corner_index_.find(key);
  return it == corner_index_.end() ? Cell::kNone : it->second;
}

Vec3 TetGrid::lattice_point(std::uint32_t i, std::uint32_t j, std::uint32_t k) const {
  return origin_ + unit_ * Vec3(i, j, k);
}

bool TetGrid::child_contains(const Cell& parent, const Vec3& p) const {
  // p is in the first child iff it is on x0's side of the plane through z and the two corners
  // off the refinement edge.
  const Cell& t1 = cells_[parent.first_child];
  const int k = parent.tag;
  const Vec3& z = corners_[t1.corner[k]].position;
  Vec3 others[2];
  int n = 0;
  for (int i = 1; i < 4; ++i) {
    if (i != k) others[n++] = corners_[parent.corner[i]].position;
  }
  const double side0 = orient(z, others[0], others[1], corners_[parent.corner[0]].position);
  const double sidep = orient(z, others[0], others[1], p);
  return side0 * sidep >= 0.0;
}

std::uint32_t TetGrid::locate(const Vec3& p) const {
  if (!domain_.contains(p)) return Cell::kNone;
  const Vec3 u = (p - origin_) / (unit_ * cube_side_);
  std::array<std::uint32_t, 3> cube;
  Vec3 local;
  for (int k = 0; k < 3; ++k) {
    const double f = std::floor(u[k]);
    cube[k] = static_cast<std::uint32_t>(std::clamp(f, 0.0, double(cubes_[k] - 1)));
    local[k] = u[k] - cube[k];
  }
  // Kuhn simplex of permutation pi holds the points with local[pi0] >= local[pi1] >= local[pi2].
  int which = 0;
  for (int t = 0; t < 6; ++t) {
    const auto& pi = kPerms[t];
    if (local[pi[0]] >= local[pi[1]] && local[pi[1]] >= local[pi[2]]) {
      which = t;
      break;
    }
  }
  std::uint32_t c = cube_index(cube) * 6 + which;
  while (!cells_[c].leaf()) {
    c = child_contains(cells_[c], p) ? cells_[c].first_child : cells_[c].first_child + 1;
  }
  return c;
}

bool TetGrid::conforming() const {
  for (std::uint32_t c : leaves_) {
    for (const auto& e : kEdges) {
      const auto a = corner_coords(corners_[cells_[c].corner[e[0]]].key);
      const auto b = corner_coords(corners_[cells_[c].corner[e[1]]].key);
      if (((a[0] + b[0]) | (a[1] + b[1]) | (a[2] + b[2])) & 1u) continue;
      if (corner_index_.count(
              corner_key((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2))) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace voronoi
