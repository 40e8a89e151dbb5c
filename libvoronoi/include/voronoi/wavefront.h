// The wavefront labeler (the paper's section 5.2) on a uniform grid, with DESIGN.md's sound
// gather radius (more than 2 delta) and the sound filter in place of the paper's TestLabel.
// Kept as an alternative to the hierarchical labeler and as its cross-check.
#pragma once

#include <cstdint>
#include <vector>

#include "voronoi/tet_grid.h"

namespace voronoi {

struct WavefrontResult {
  Error error;                                  ///< kInvalidArgument if the grid is not uniform
  std::vector<std::vector<SiteId>> leaf_labels; ///< per TetGrid::leaves() entry, ascending ids
  std::vector<SiteId> corner_site;              ///< per TetGrid::corners() entry
  std::vector<double> corner_sq_distance;       ///< per corner, squared distance to its label
  double delta = 0.0;                           ///< cell diameter
  std::uint64_t candidates = 0;                 ///< candidate sites gathered, summed over cells
};

/// Labels the leaves of `grid`, which must be uniformly refined to a depth that is a multiple
/// of 3 (every leaf a Kuhn tetrahedron of a cube of one size), by the wavefront: cells in order
/// of their least corner distance; each cell's candidates are the labels of already processed
/// cells within 2 delta + eps, plus the sites passing within that range; the sound Labeler
/// filters them. Corner labels are then the nearest site among a cell's set. Only the grid's
/// geometry is read, never its label sets. Sequential; cost ~ cells * (9^3 cube unions).
WavefrontResult wavefront_labels(const TetGrid& grid);

}  // namespace voronoi
