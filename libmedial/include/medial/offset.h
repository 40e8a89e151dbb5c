// Offset surfaces of solids and surfaces, extracted from the labeled tetrahedral grid with every
// vertex at the exact distance and creases on the Voronoi sheets. docs/offset.md.
//
// A closed solid's offset at distance r is the signed iso-surface d = r (outward, r > 0) or
// d = -|r| (inward, r < 0); an open surface, which has no inside, gets the closed tube |d| = |r|.
// The grid is refined only where the iso-surface passes; in a leaf, every vertex is a root of
// d - |r| on a tet edge (exact), a crease point d_A = d_B = |r| on a tet face (on the Voronoi
// sheet of two non-incident sites), or a corner d_A = d_B = d_C = |r| inside the tet.
#pragma once

#include <cstdint>
#include <functional>

#include "medial/mesh.h"
#include "voronoi/scene.h"
#include "voronoi/status.h"

namespace medial {

struct OffsetOptions {
  /// Largest wanted distance between the output's faces and the true offset, relative to the
  /// bbox diagonal L (> 0). Cells on curved parts of the offset (around edges and vertices) are
  /// refined until their pieces are that close; flat parts are not refined by it.
  double tolerance = 1e-3;
  int resolution = 8;  ///< base cubes along the longest domain axis (>= 1)
  int max_depth = 36;  ///< bisections below a base cube's tetrahedra (3 per halving), <= 60
  int threads = 0;     ///< <= 1024; 0: TBB's default; the output never depends on it
  double facet_angle_tolerance = 1e-6;  ///< coplanar faces within this (radians) make no crease
  /// Replace overlapping closed solids by their union's boundary first (voronoi::solid_union);
  /// false keeps every triangle, so distances also see the walls inside another solid.
  bool merge_overlapping = true;
  /// Simplify the mesh with half-edge collapses that keep every remaining vertex exact: each
  /// removed vertex stays within `simplify_share` * tolerance * L of the result (the grid keeps its
  /// own triangles within 0.4 tolerances), sharp creases (see `feature_angle`) lose vertices only
  /// along themselves. With `simplify_share` 0 only flat regions are merged.
  bool simplify = true;
  double simplify_share = 0.5;
  /// Degrees: a crease point whose two sides' normals differ by more is a feature the
  /// simplification keeps on the crease.
  double feature_angle = 10.0;
  /// Degrees: simplified faces stay this close to the offset's exact normals around them.
  double simplify_angle = 15.0;
  /// > 0: the grid may hold at most about this many cells (voronoi::TetGridOptions::max_cells);
  /// an offset that would need more refinement fails with kInvalidArgument, before the memory
  /// runs out. 0: no limit.
  std::uint64_t max_cells = 0;
  /// Called with the fraction done (rising, about every 1%, from any thread, one call at a
  /// time); return false to cancel: the call returns kCancelled and no mesh. The grid's share
  /// (0.6) follows its deepest leaf against max_depth, the leaves' extraction (to 0.8) their
  /// blocks, then the simplification; 1 at the end.
  std::function<bool(double)> progress;
};

/// kInvalidArgument naming the first option out of its range (by its field name), else kOk.
/// offset() and shell() check their options with it; callers may check before loading.
voronoi::Error check_options(const OffsetOptions& options);

/// The box the grid of offset(scene, distance) covers (shell(scene, t): distance -t): the bbox
/// grown by 0.05 L, and by the distance when it is outward. With voronoi::grid_layout(box,
/// options.resolution, options.max_depth), what the grid allocates before refining, for a
/// budget before the call (the union of overlapping solids offset() takes may be smaller).
Eigen::AlignedBox3d offset_domain(const voronoi::Scene& scene, double distance);

struct OffsetStats {
  bool tube = false;        ///< the input was not closed: |d| = |r| around it
  /// Overlapping solids replaced by their union's boundary (voronoi::solid_union), 0 if none.
  std::uint32_t merged_objects = 0;
  /// Closed objects whose faces were not all oriented alike, oriented before anything else
  /// (voronoi::orient_solids), and the triangles that flipped.
  std::uint32_t reoriented_objects = 0;
  std::uint64_t flipped_triangles = 0;
  /// The depth the grid refined to at most: OffsetOptions::max_depth, or less where the
  /// lattice would overflow (voronoi::GridLayout::max_depth).
  int max_depth = 0;
  std::uint64_t cells = 0;  ///< grid cells (interior and leaves)
  std::uint64_t leaves = 0;
  std::uint64_t surface_cells = 0;     ///< leaves the offset crosses
  std::uint64_t crease_cells = 0;      ///< of those, with a crease point on a face or inside
  std::uint64_t fallback_cells = 0;    ///< of those, with an estimated (inexact) point or a missed
                                       ///< crease (face or cell solve failed, or the depth limit)
  std::uint64_t inexact_vertices = 0;  ///< vertices not solved exactly (cell centroids)
  /// Triangles a leaf too small to refine turned over against the exact offset normal (a crease
  /// it could not resolve), and of those the ones no flip or collapse repaired (left as made).
  std::uint64_t folds = 0;
  std::uint64_t folds_left = 0;
  /// Triangles OpenMesh refused (an edge would get a third face): the mesh has holes there.
  /// 0 on every test shape, CGAL demo mesh and benchmark part measured (docs/offset.md); a
  /// non-zero count is a bug. Callers should check it.
  std::uint64_t rejected = 0;
  std::uint64_t vertices = 0;
  std::uint64_t triangles = 0;
  double seconds_grid = 0.0;
  double seconds_extract = 0.0;   ///< polygonizing the leaves and building the mesh
  double seconds_simplify = 0.0;  ///< the simplification (part of neither of the above)
  std::uint64_t triangles_before_simplify = 0;
  /// Times the simplification ran again because its result self-intersected (its faces near
  /// the intersections kept as the grid made them; the fourth time it merges nothing).
  std::uint32_t simplify_retries = 0;
  /// Edge flips for shape after the simplification (within its deviation; docs/offset.md).
  std::uint64_t shape_flips = 0;
  /// Needles collapsed before those flips (edges under 0.1 tolerances; docs/offset.md).
  std::uint64_t needle_collapses = 0;
  double seconds_total = 0.0;
};

struct OffsetResult {
  voronoi::Error error;
  /// Closed, consistently oriented (normals point out of the offset solid); per-vertex
  /// "exact" (int 0/1, persistent): 1 when the vertex solves its equations to 1e-11 L.
  TriMesh mesh;
  OffsetStats stats;
};

/// The offset of `scene` at signed `distance` (scene units, != 0, finite). Closed solids (every
/// object closed) are offset outward or inward; otherwise the tube of radius |distance| is
/// built, and a negative distance fails with kInvalidArgument. Several objects are one union:
/// closed solids that overlap are first replaced by their union's boundary (solid_union), so
/// their surfaces inside each other play no part.
OffsetResult offset(const voronoi::Scene& scene, double distance,
                    const OffsetOptions& options = {});

/// Which side of the part a shell lies on.
enum class ShellSide { kInward, kOutward };

/// The shell of a closed solid, as one closed mesh: its surface and its offset at `thickness`
/// (> 0) inward (a hollow part) or outward (a coating, a mould's wall), the inner of the two
/// reversed so every normal points out of the shell's material. Fails with kInvalidArgument for
/// an open input or a non-positive thickness.
OffsetResult shell(const voronoi::Scene& scene, double thickness, const OffsetOptions& options = {},
                   ShellSide side = ShellSide::kInward);

}  // namespace medial
