// Pockets: pieces of an offset inside a leaf that none of the leaf's samples (corners, edge
// midpoints, centroid) see, because all of them are on one side of it (docs/offset.md,
// Refinement). Over a leaf the distance d to the input is the least of its labels' distances d_s
// (the label set is sound), and each d_s is convex: the tests below read that. Internal to the
// offsets.
#pragma once

#include <span>
#include <utility>

#include "voronoi/sites.h"
#include "voronoi/tet_grid.h"

namespace medial::detail {

/// Whether the input may meet the leaf: false only when a plane separates the closure of each of
/// its labels from it, with slack `eps` (a length) towards meeting. A piece of the set d < R
/// inside a leaf whose samples are all farther than R either holds input or reaches the leaf
/// through its faces (where a neighbour holds it).
bool may_meet_input(const voronoi::SiteSet& sites, const voronoi::CellView& leaf, double eps);

/// Whether balls around exactly evaluated samples (y, signed distance sd) cover the leaf, each
/// a ball no point p of a pocket farther than R on side `far_side` (+1 outside, -1 inside) can
/// be in: p is farther than R - d(y) from y (d is 1-Lipschitz), and than R + d(y) from a y on
/// the other side when `sides_exact` (sides change across the input only: the segment from p
/// to y crosses it). Each corner's part of the leaf (the points nearer to it in barycentric
/// coordinates: the hull of the corner, its edges' midpoints, its faces' centroids and the
/// centroid) must lie in one ball.
bool balls_cover(const voronoi::CellView& leaf,
                 std::span<const std::pair<voronoi::Vec3, double>> samples, double R, int far_side,
                 bool sides_exact);

/// Whether d may exceed R somewhere in the leaf: false only when an upper bound of d does not.
/// The bound: d <= min_s sum_k lambda_k d_s(x_k) over the corners' nearest sites s at the point
/// of barycentric coordinates lambda (convexity of d_s), maximized over the leaf exactly (a
/// concave piecewise-linear function, largest at a vertex of its pieces). Tight where the
/// corners' sites are flat faces whose prisms hold the leaf.
bool may_exceed(const voronoi::SiteSet& sites, const voronoi::CellView& leaf, double R);

}  // namespace medial::detail
