// The offset inside one leaf of the grid: its polygon pieces, exact points and triangulation
// (docs/offset.md). Internal to the offsets.
#pragma once

#include <array>
#include <cstdint>

#include "offset/context.h"
#include "offset/pieces.h"

namespace medial::detail {

/// The offset in one leaf (corner sides `sides`): its edges that cross the offset twice are
/// split at their crease tips (in key order, the same in every leaf around an edge), and each
/// piece is polygonized into `out` (appended; `out.crossed` says whether any piece was).
void polygonize_leaf(const Context& cx, const voronoi::CellView& view, std::uint32_t cell,
                     const std::array<int, 4>& sides, Caches& caches, LeafMesh& out);

}  // namespace medial::detail
