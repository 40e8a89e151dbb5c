// Offsets on the labeled tetrahedral grid (docs/offset.md). One mechanism for every case: the
// offset is the zero set of f = s d - r (s the side of the solid, +1 for a tube), polygonized
// leaf by leaf like marching tetrahedra, with the polygon's boundary split on each tet face where
// two non-incident sites take over (a crease) and the polygon triangulated around its crease
// points. Every point is a function of its element (edge, face) alone, so neighbouring leaves
// agree and the mesh is welded by element keys: watertight and the same for any thread count.
#include "medial/offset.h"

#include <tbb/parallel_for.h>
#include <OpenMesh/Core/System/omstream.hh>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "offset/context.h"
#include "offset/leaf.h"
#include "offset/mesh_stages.h"
#include "offset/pieces.h"
#include "offset/pockets.h"
#include "voronoi/defects.h"
#include "voronoi/detail/no_throw.h"
#include "voronoi/detail/threads.h"
#include "voronoi/nearest.h"
#include "voronoi/orient.h"
#include "voronoi/solid_union.h"
#include "voronoi/tet_grid.h"
#include "voronoi/winding_number.h"

namespace medial {

voronoi::Error check_options(const OffsetOptions& o) {
  auto bad = [](std::string message) {
    return voronoi::make_error(voronoi::Status::kInvalidArgument, std::move(message));
  };
  auto got = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(", got ") + buf;
  };
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance)) {
    return bad("tolerance must be a finite number > 0 (relative to the bbox diagonal L)" +
               got(o.tolerance));
  }
  if (o.resolution < 1) return bad("resolution must be >= 1" + got(o.resolution));
  if (o.max_depth < 0 || o.max_depth > 60) {
    return bad("max-depth must be in [0, 60]" + got(o.max_depth));
  }
  if (o.threads < 0 || o.threads > voronoi::kMaxThreads) {
    return bad("threads must be in [0, " + std::to_string(voronoi::kMaxThreads) +
               "] (0: all cores)" + got(o.threads));
  }
  if (!(o.facet_angle_tolerance >= 0.0) || !std::isfinite(o.facet_angle_tolerance)) {
    return bad("facet angle tolerance must be a finite number >= 0" + got(o.facet_angle_tolerance));
  }
  if (!(o.simplify_share >= 0.0 && o.simplify_share <= 1.0)) {
    return bad("simplify-share must be in [0, 1]" + got(o.simplify_share));
  }
  if (!(o.feature_angle >= 0.0 && o.feature_angle <= 180.0)) {
    return bad("feature angle must be in [0, 180] degrees" + got(o.feature_angle));
  }
  if (!(o.simplify_angle >= 0.0 && o.simplify_angle <= 180.0)) {
    return bad("simplify angle must be in [0, 180] degrees" + got(o.simplify_angle));
  }
  return {};
}

Eigen::AlignedBox3d offset_domain(const voronoi::Scene& scene, double distance) {
  Eigen::AlignedBox3d box = scene.bbox();
  const double pad = 0.05 * scene.diagonal() + std::max(distance, 0.0);
  // Different, "irrational" margins per axis: CAD parts put faces, creases and bisector planes
  // (x = y) at round coordinates, and a lattice aligned with them would put tet edges and faces
  // exactly on a crease (collinear crease points, zero-area triangles).
  box.min() -= pad * voronoi::Vec3(1.0 + 0.1 * 0.6180339887, 1.0 + 0.1 * 0.4142135624,
                                   1.0 + 0.1 * 0.7320508076);
  box.max() += voronoi::Vec3::Constant(pad);
  return box;
}

using namespace detail;

namespace {

/// OffsetOptions::progress, reported rising and about every 1% from any thread; once it answers
/// false, cancelled() stays true and nothing more is reported.
class Progress {
 public:
  explicit Progress(const std::function<bool(double)>& f) : f_(f) {}
  void report(double fraction) {
    if (!f_ || cancelled()) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (fraction < next_ && fraction < 1.0) return;
    next_ = fraction + 0.01;
    if (!f_(fraction)) cancelled_.store(true, std::memory_order_relaxed);
  }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

 private:
  const std::function<bool(double)>& f_;
  std::mutex mutex_;
  double next_ = 0.0;  // guarded by mutex_
  std::atomic<bool> cancelled_{false};
};

double elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// What offsets and shells check before any work: "" when the options and the scene are fit.
std::string unfit(const voronoi::Scene& input, const OffsetOptions& options) {
  if (const voronoi::Error e = check_options(options); !e.ok()) return e.message;
  if (input.triangles.empty()) return "the scene has no triangles";
  return "";
}

/// The input as offsets read it, made once for an offset or a shell. Closed solids whose faces
/// are not all oriented alike (or that are inside out) are oriented first: their winding numbers
/// are no inside indicator, and oriented they take the exact pseudonormal path. Then several
/// objects are one union: where closed solids overlap, their surfaces inside each other are no
/// part of it, and distances must not see them (an inward offset would wrap them), so the
/// union's boundary replaces them, unless the options keep the input as given.
struct Prepared {
  voronoi::OrientResult oriented;
  voronoi::SolidUnionResult merged;
  /// The scene to offset: the union, else the oriented input, else `input` itself.
  const voronoi::Scene& scene(const voronoi::Scene& input) const {
    if (merged.merged_objects > 0) return merged.scene;
    return oriented.flipped_triangles > 0 ? oriented.scene : input;
  }
};

Prepared prepare(const voronoi::Scene& input, const OffsetOptions& options) {
  Prepared p;
  p.oriented = voronoi::orient_solids(input);
  if (options.merge_overlapping && p.oriented.error.ok()) {
    p.merged = voronoi::solid_union(p.oriented.flipped_triangles > 0 ? p.oriented.scene : input);
  }
  return p;
}

OffsetResult invalid_argument(const std::string& message) {
  OffsetResult r;
  r.error = voronoi::make_error(Status::kInvalidArgument, message);
  return r;
}

/// The offset at `distance` of `input` as `p` prepared it (p.scene(input)); timed from t0.
OffsetResult offset_prepared(const voronoi::Scene& input, const Prepared& p, double distance,
                             const OffsetOptions& options,
                             std::chrono::steady_clock::time_point t0) {
  OffsetResult result;
  if (!p.oriented.error.ok() || !p.merged.error.ok()) {
    result.error = p.oriented.error.ok() ? p.merged.error : p.oriented.error;
    return result;
  }
  result.stats.reoriented_objects = p.oriented.reoriented_objects;
  result.stats.flipped_triangles = p.oriented.flipped_triangles;
  result.stats.merged_objects = p.merged.merged_objects;
  const voronoi::Scene& scene = p.scene(input);
  auto fail = [&](const std::string& message) {
    result.error = voronoi::make_error(Status::kInvalidArgument, message);
    return std::move(result);
  };
  Progress progress(options.progress);
  auto cancelled = [&] {
    result = OffsetResult();
    result.error = voronoi::make_error(Status::kCancelled, "cancelled by the progress callback");
    return std::move(result);
  };
  progress.report(0.0);
  const double L = scene.diagonal();
  const SiteSet sites(scene);
  voronoi::DefectOptions dopt;
  const voronoi::DefectReport defects = voronoi::analyze_defects(scene, sites, dopt);
  const bool tube = !defects.scene.closed();
  if (tube && distance < 0.0) {
    return fail("an inward offset needs a closed solid; the input has " +
                std::to_string(defects.scene.boundary_edges) + " boundary and " +
                std::to_string(defects.scene.non_manifold_edges) + " non-manifold edges");
  }
  std::unique_ptr<voronoi::WindingNumber> wn;
  if (!tube && defects.sign_method == voronoi::SignMethod::kWindingNumber) {
    wn = std::make_unique<voronoi::WindingNumber>(sites);
  }
  const voronoi::PairFilter creases(sites, voronoi::VoronoiFilter::kNonIncident, nullptr,
                                    options.facet_angle_tolerance);
  const bool wn_integer = defects.scene.closed() && defects.scene.consistently_oriented();
  const Context cx(sites, creases, distance, tube, defects.sign_method, wn.get(), wn_integer, L);
  result.stats.tube = tube;

  // Refinement: only cells the iso-surface |d| = R may cross (the bounds below) and on the
  // offset's side, while their triangles are farther than `grid_share` tolerances from the
  // offset or the offset enters them between their corners (docs/offset.md, Refinement).
  const double R = cx.R;
  const double tol_abs = options.tolerance * L;
  // Far outward the offset is nearly a sphere of radius R (it encloses one, so its area is at
  // least 4 pi R^2), and a piece of diameter h is within the tolerance of it only for
  // h^2 <= 8 R tol: at least about 4 pi R^2 / (8 R tol) / 2 leaves cross it, 6 pi R / tol
  // cells with their ancestors. Measured: 15-16x that (l_bracket at R = 1.9 L and 5.6 L), so
  // an offset this refuses likely needs many times the budget (an estimate calibrated on one
  // part, not a bound); it is refused before any of the grid is made instead of when the
  // refinement reaches the budget (R = 1e300: never).
  if (options.max_cells > 0 && distance > L) {
    const double cells = 6.0 * M_PI * R / tol_abs;
    if (!(cells <= double(options.max_cells))) {
      char buf[320];
      std::snprintf(
          buf, sizeof buf,
          "an offset at %g (%.3g L) needs at least about %.3g grid cells at the tolerance "
          "%g L (budget %llu): raise the tolerance or the memory budget, or lower the "
          "distance",
          distance, distance / L, cells, options.tolerance,
          static_cast<unsigned long long>(options.max_cells));
      return fail(buf);
    }
  }
  voronoi::TetGridOptions g;
  g.domain = offset_domain(scene, distance);
  g.base_cubes = options.resolution;
  g.max_depth = options.max_depth;
  g.threads = options.threads;
  // The leaves' sets serve exact nearest queries only: filtering them once per halving of the
  // cell size (not per bisection) gives the same nearest sites for fewer filters (fandisk and
  // armadillo +1%: the same output byte for byte, grid time -10 to -20%).
  g.label_every = 3;
  // Bounds on d over a cell (diameter D). Lower: d is 1-Lipschitz. Upper: also, and for any
  // site s, d <= d_s and d_s (distance to a convex set) is convex, so its maximum over the tet
  // is at a corner: d <= max_i d_s(x_i), taken for the corners' nearest sites. Near the input
  // this is what lets a cell larger than R that straddles one face go unrefined.
  // When R < lower already (the cell is beyond the offset), the upper bound is not needed by
  // any caller and is left at the Lipschitz one.
  auto bounds = [&sites, R](const voronoi::CellView& v, double& lower, double& upper, double& D) {
    D = 0.0;
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        D = std::max(D, (v.corners[i]->position - v.corners[j]->position).norm());
      }
    }
    lower = -1.0;
    upper = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 4; ++i) {
      const double d = std::sqrt(v.corners[i]->sq_distance);
      lower = std::max(lower, d - D);
      upper = std::min(upper, d + D);
    }
    if (R < lower) return;
    for (int i = 0; i < 4; ++i) {
      const SiteId s = v.corners[i]->site;
      if (s == voronoi::kNoSite) continue;
      double sq = v.corners[i]->sq_distance;
      for (int j = 0; j < 4 && sq < upper * upper; ++j) {
        if (j != i) sq = std::max(sq, sites.squared_distance(s, v.corners[j]->position));
      }
      upper = std::min(upper, std::sqrt(sq));
    }
  };
  const double grid_share = 0.4;  // of the tolerance, for the grid's triangles
  Caches caches;                  // shared by the refinement and the extraction
  // A cell that holds none of the offset, from its corners alone: the grid gives it no label
  // set, the refinement and the extraction skip it.
  auto holds_none = [&](const voronoi::CellView& v, double lower, double upper, double D,
                        const std::array<int, 4>& sides) {
    if (R < lower || R > upper) return true;
    if (tube) return false;
    if (lower <= 0.0) {
      // The signed distance sd is 1-Lipschitz too, and the offset is sd = r: a cell that
      // straddles the input with its corners inside deep enough (outward) or outside far
      // enough (inward) holds none of it.
      double s_lower = -std::numeric_limits<double>::infinity();
      double s_upper = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 4; ++i) {
        const double sd = sides[i] * std::sqrt(v.corners[i]->sq_distance);
        s_lower = std::max(s_lower, sd - D);
        s_upper = std::min(s_upper, sd + D);
      }
      return distance < s_lower || distance > s_upper;
    }
    return sides[0] * distance < 0.0;  // the other side (a leaf that misses the input has one)
  };
  const bool cache_sides = wn != nullptr;
  auto corner_side = [&](const voronoi::Corner& c) {
    if (!cache_sides) return cx.side(c);
    Key key;
    key.kind = KeyKind::kCornerSide;
    key.k[0] = c.key;
    std::int8_t side;
    if (!caches.sides.find(key, side)) {
      side = static_cast<std::int8_t>(cx.side(c));
      caches.sides.put(key, side);
    }
    return static_cast<int>(side);
  };
  auto corner_sides = [&](const voronoi::CellView& v) {
    std::array<int, 4> sides;
    for (int k = 0; k < 4; ++k) sides[k] = corner_side(*v.corners[k]);
    return sides;
  };
  std::atomic<int> deepest{0};  // the grid's progress
  g.cull = [&](const voronoi::CellView& v) {
    if (progress.cancelled()) return true;
    double lower, upper, D;
    bounds(v, lower, upper, D);
    if (R < lower || R > upper) return true;  // before the sides, which may cost more
    return holds_none(v, lower, upper, D, corner_sides(v));
  };
  const bool sides_exact = cx.method == voronoi::SignMethod::kPseudonormal || cx.wn_integer;
  g.refine = [&](const voronoi::CellView& v) {
    if (progress.cancelled()) return false;
    if (int d = v.cell.depth, seen = deepest.load(std::memory_order_relaxed); d > seen) {
      if (deepest.compare_exchange_strong(seen, d)) {
        progress.report(0.6 * d / std::max(1, options.max_depth));
      }
    }
    double lower, upper, D;
    bounds(v, lower, upper, D);
    const std::array<int, 4> sides = corner_sides(v);
    if (holds_none(v, lower, upper, D, sides)) return false;  // a root cell
    const bool touching = lower <= 0.0;                       // may touch the input surface
    if (touching && tube) return true;
    // f = s d - r at a point of the leaf, exactly (the leaf's set holds its nearest site).
    std::array<Vert, 4> known;
    for (int k = 0; k < 4 && touching && cache_sides; ++k) {  // read with winding numbers only
      known[k].x = v.corners[k]->position;
      known[k].side = sides[k];
      known[k].f = sides[k] * std::sqrt(v.corners[k]->sq_distance) - cx.r;
    }
    auto f_at = [&](const Vec3& x, SiteId hint = voronoi::kNoSite) {
      const SiteCandidate b = sites.nearest_among(v.labels, x, hint);
      const int s = touching ? cx.side(x, b.site, b.point, b.sq, known) : sides[0];
      return s * std::sqrt(b.sq) - cx.r;
    };
    LeafMesh lm;
    polygonize_leaf(cx, v, 0, sides, caches, lm);
    if (!lm.crossed) {
      // The offset may still enter the leaf between its corners: refine when f changes sign
      // at an edge midpoint or the centroid.
      const bool neg = sides[0] * std::sqrt(v.corners[0]->sq_distance) - cx.r < 0.0;
      // The exactly evaluated samples of a leaf that may touch the input: points and their
      // signed distances (for the pocket tests below).
      std::array<std::pair<Vec3, double>, 11> samples;
      int nsamples = 0;
      for (int k = 0; k < 4 && touching; ++k) {
        samples[nsamples++] = {v.corners[k]->position,
                               sides[k] * std::sqrt(v.corners[k]->sq_distance)};
      }
      // Whether f at x has the other sign than the corners': from bounds on d alone when they
      // fix it (d <= d_s for the corners' sites s, d >= d_i - |x - x_i|; a leaf that does not
      // touch the input has one side), else exactly. The same answer either way.
      auto flips = [&](const Vec3& x, SiteId hint) {
        if (!touching) {
          double lo = 0.0, hi = std::numeric_limits<double>::infinity();
          for (const voronoi::Corner* k : v.corners) {
            lo = std::max(lo, std::sqrt(k->sq_distance) - (x - k->position).norm());
            if (k->site != voronoi::kNoSite) {
              hi = std::min(hi, std::sqrt(sites.squared_distance(k->site, x)));
            }
          }
          const double f_lo = sides[0] > 0 ? lo - cx.r : -hi - cx.r;
          const double f_hi = sides[0] > 0 ? hi - cx.r : -lo - cx.r;
          if (f_hi < -cx.tol) return !neg;  // f < 0 at x
          if (f_lo > cx.tol) return neg;    // f > 0 at x
        }
        const double f = f_at(x, hint);
        if (touching) samples[nsamples++] = {x, f + cx.r};
        return (f < 0.0) != neg;
      };
      Vec3 c = Vec3::Zero();
      for (int i = 0; i < 4; ++i) {
        c += 0.25 * v.corners[i]->position;
        for (int j = i + 1; j < 4; ++j) {
          if (flips(0.5 * (v.corners[i]->position + v.corners[j]->position), v.corners[i]->site)) {
            return true;
          }
        }
      }
      if (flips(c, v.corners[0]->site)) return true;
      // No sample flips, yet the offset may enter the leaf as a pocket none of them sees: a
      // small component far from the rest, a thin wall's sliver. The leaf is refined while
      // bounds on d over it allow one and it is larger than the tolerance (a pocket smaller
      // than that may be missed; docs/offset.md, Refinement).
      if (D <= tol_abs) return false;
      if (neg == (cx.r < 0.0)) {
        // The samples are farther than R from the input, a pocket nearer. A leaf that holds
        // input is larger than R (its corners are farther than that from it).
        return D > R && may_meet_input(sites, v, cx.tol);
      }
      // The samples are nearer than R to the input, a pocket farther: on the solid's side for
      // an offset into it, outside it else.
      const int far_side = cx.r < 0.0 ? -1 : 1;
      if (touching) {
        // A leaf with a corner on the other side meets the input (or all of it is on that
        // side), and then d <= D everywhere in it: a pocket needs D > R and input in the leaf.
        const bool mixed =
            std::any_of(sides.begin(), sides.end(), [&](int s) { return s != far_side; });
        if (mixed && !(D > R)) return false;
        if (balls_cover(v, std::span(samples.data(), nsamples), R, far_side, sides_exact)) {
          return false;
        }
        if (mixed && !may_meet_input(sites, v, cx.tol)) return false;
      }
      return may_exceed(sites, v, R);
    }
    // A triangle turned over against the exact offset normal at its centroid (a fold the
    // leaf's triangulation could not avoid, in crease and fallback cells): refined while the
    // leaf's longest edge exceeds 0.1 tolerances, smaller folds stay (docs/offset.md).
    if (lm.folds && D > 0.1 * tol_abs) return true;
    // The pieces' error: f at each triangle's centroid and edge midpoints, within `grid_share`
    // of the tolerance (the simplification may use `simplify_share` more).
    // An edge two triangles share is sampled once (the answer is whether any sample is off).
    std::vector<std::pair<int, int>> sampled;
    for (const auto& t : lm.tris) {
      const SiteId hint = lm.items[t[0]].site;
      const Vec3& a = lm.items[t[0]].x;
      const Vec3& b = lm.items[t[1]].x;
      const Vec3& c = lm.items[t[2]].x;
      if (std::abs(f_at((a + b + c) / 3.0, hint)) > grid_share * tol_abs) return true;
      for (int k = 0; k < 3; ++k) {
        const std::pair<int, int> e = std::minmax(t[k], t[(k + 1) % 3]);
        if (std::find(sampled.begin(), sampled.end(), e) != sampled.end()) continue;
        sampled.push_back(e);
        const Vec3 m = 0.5 * (lm.items[e.first].x + lm.items[e.second].x);
        if (std::abs(f_at(m, hint)) > grid_share * tol_abs) return true;
      }
    }
    return false;
  };
  g.max_cells = options.max_cells;
  const voronoi::TetGrid grid(sites, g);
  if (progress.cancelled()) return cancelled();
  progress.report(0.6);
  result.stats.max_depth = grid.max_depth();
  result.stats.seconds_grid = elapsed(t0);
  if (grid.budget_reached()) {
    return fail("the refinement would take the grid past " + std::to_string(options.max_cells) +
                " cells (" + std::to_string(grid.cells().size()) +
                " made): raise the tolerance or the memory budget");
  }

  const auto t1 = std::chrono::steady_clock::now();
  // Sides of the corners of the leaves the offset may cross.
  const auto leaves = grid.leaves();
  std::vector<std::int8_t> side(grid.corners().size(), 0);
  std::vector<std::uint8_t> wanted(grid.corners().size(), 0);
  for (std::uint32_t l : leaves) {
    double lower, upper, D;
    const voronoi::CellView v = grid.view(l);
    if (!v.cell.labeled) continue;  // culled
    bounds(v, lower, upper, D);
    if (R < lower || R > upper) continue;  // a root cell
    for (std::uint32_t c : v.cell.corner) wanted[c] = 1;
  }
  voronoi::run_with_threads(options.threads, [&] {
    tbb::parallel_for(std::size_t(0), side.size(), [&](std::size_t c) {
      if (wanted[c]) side[c] = static_cast<std::int8_t>(corner_side(grid.corners()[c]));
    });
  });

  constexpr std::size_t kBlock = 512;
  const std::size_t nblocks = (leaves.size() + kBlock - 1) / kBlock;
  std::vector<BlockOutput> blocks(nblocks);
  std::atomic<std::size_t> blocks_done{0};
  voronoi::run_with_threads(options.threads, [&] {
    tbb::parallel_for(std::size_t(0), nblocks, [&](std::size_t bi) {
      if (progress.cancelled()) return;
      progress.report(0.6 + 0.2 * double(blocks_done.fetch_add(1)) / nblocks);
      BlockOutput& out = blocks[bi];
      std::unordered_map<Key, std::uint32_t, KeyHash> local;
      LeafMesh lm;
      const std::size_t end = std::min(leaves.size(), (bi + 1) * kBlock);
      for (std::size_t li = bi * kBlock; li < end; ++li) {
        const std::uint32_t l = leaves[li];
        const voronoi::CellView v = grid.view(l);
        bool wanted_leaf = v.cell.labeled;
        for (std::uint32_t c : v.cell.corner) wanted_leaf = wanted_leaf && wanted[c];
        if (!wanted_leaf) continue;
        std::array<int, 4> sides;
        for (int k = 0; k < 4; ++k) sides[k] = side[v.cell.corner[k]];
        lm.items.clear();
        lm.tris.clear();
        lm.folded.clear();
        lm.crossed = lm.crease = lm.fallback = lm.folds = false;
        polygonize_leaf(cx, v, l, sides, caches, lm);
        if (!lm.crossed) continue;
        ++out.surface;
        out.crease += lm.crease;
        out.fallback += lm.fallback;
        const auto& items = lm.items;
        for (std::size_t ti = 0; ti < lm.tris.size(); ++ti) {
          const auto& t = lm.tris[ti];
          const Key& a = items[t[0]].key;
          const Key& b = items[t[1]].key;
          const Key& c = items[t[2]].key;
          if (a == b || b == c || a == c) continue;
          std::array<std::uint32_t, 3> T;
          for (int k = 0; k < 3; ++k) {
            const Item& it = items[t[k]];
            auto [pos, inserted] =
                local.try_emplace(it.key, static_cast<std::uint32_t>(out.points.size()));
            if (inserted) out.points.push_back(it);
            T[k] = pos->second;
          }
          if (std::find(lm.folded.begin(), lm.folded.end(), ti) != lm.folded.end()) {
            out.folded.push_back(static_cast<std::uint32_t>(out.triangles.size()));
          }
          out.triangles.push_back(T);
        }
      }
    });
  });

  // Weld blocks in leaf order by global keys.
  OpenMesh::VPropHandleT<int> exact;
  OpenMesh::VPropHandleT<std::uint64_t> feature;
  TriMesh& mesh = result.mesh;
  mesh.add_property(exact, "exact");
  mesh.property(exact).set_persistent(true);
  mesh.add_property(feature);
  OpenMesh::VPropHandleT<std::array<OpenMesh::Vec3d, 2>> normal;
  mesh.add_property(normal);
  // The offset solid's outward normals at a vertex (the gradients of the distance to its site,
  // or to each site of its crease pair): away from the input, except for an inward offset.
  const double outward = (distance < 0.0 && !tube) ? -1.0 : 1.0;
  auto normals_of = [&](const Item& p) {
    auto n = [&](SiteId s) {
      const Vec3 u = outward * (p.x - sites.closest_point(s, p.x)).normalized();
      return OpenMesh::Vec3d(u.x(), u.y(), u.z());
    };
    const OpenMesh::Vec3d zero(0.0, 0.0, 0.0);
    if (p.crease) {
      if (p.label[0] == voronoi::kNoSite || p.label[1] == voronoi::kNoSite) {
        return std::array<OpenMesh::Vec3d, 2>{zero, zero};
      }
      return std::array<OpenMesh::Vec3d, 2>{n(p.label[0]), n(p.label[1])};
    }
    if (p.site == voronoi::kNoSite) return std::array<OpenMesh::Vec3d, 2>{zero, zero};
    return std::array<OpenMesh::Vec3d, 2>{n(p.site), n(p.site)};
  };
  const double feature_cos = std::cos(options.feature_angle * std::acos(-1.0) / 180.0);
  // A crease point is sharp when the normals of its two sides (the gradients of d_A and d_B)
  // differ by more than the feature angle.
  auto feature_of = [&](const Item& p) -> std::uint64_t {
    if (!p.crease) return 0;
    const SiteId A = std::min(p.label[0], p.label[1]), B = std::max(p.label[0], p.label[1]);
    if (B == voronoi::kNoSite) return kLocked;
    const Vec3 nA = (p.x - sites.closest_point(A, p.x)).normalized();
    const Vec3 nB = (p.x - sites.closest_point(B, p.x)).normalized();
    if (nA.dot(nB) >= feature_cos) return 0;
    return std::uint64_t(A) << 32 | B;
  };
  std::unordered_map<Key, TriMesh::VertexHandle, KeyHash> global;
  std::vector<TriMesh::FaceHandle> folded;  // turned over in their leaves (too small to refine)
  std::vector<TriMesh::VertexHandle> remap;
  omerr().disable();  // refused faces are counted, not printed one by one
  for (const BlockOutput& b : blocks) {
    remap.resize(b.points.size());
    for (std::size_t i = 0; i < b.points.size(); ++i) {
      const Item& p = b.points[i];
      auto [it, inserted] = global.try_emplace(p.key);
      if (inserted) {
        it->second = mesh.add_vertex(TriMesh::Point(p.x.x(), p.x.y(), p.x.z()));
        mesh.property(exact, it->second) = p.exact ? 1 : 0;
        mesh.property(feature, it->second) = feature_of(p);
        mesh.property(normal, it->second) = normals_of(p);
        result.stats.inexact_vertices += !p.exact;
      }
      remap[i] = it->second;
    }
    std::size_t next_folded = 0;
    for (std::size_t ti = 0; ti < b.triangles.size(); ++ti) {
      const auto& t = b.triangles[ti];
      const auto f = mesh.add_face(remap[t[0]], remap[t[1]], remap[t[2]]);
      if (!f.is_valid()) ++result.stats.rejected;
      if (next_folded < b.folded.size() && b.folded[next_folded] == ti) {
        if (f.is_valid()) folded.push_back(f);
        ++next_folded;
      }
    }
    result.stats.surface_cells += b.surface;
    result.stats.crease_cells += b.crease;
    result.stats.fallback_cells += b.fallback;
  }
  omerr().enable();
  if (progress.cancelled()) return cancelled();
  progress.report(0.8);
  // The exact normal anywhere near the offset, for the folds' repairs and the flat regions' new
  // faces: the nearest site over all of them (a hierarchy built on the first question).
  std::unique_ptr<voronoi::NearestQuery> nearest;
  const ExactNormal exact_normal = [&](const Vec3& c, Vec3& n) {
    if (!nearest) nearest = std::make_unique<voronoi::NearestQuery>(sites, defects.sign_method);
    const voronoi::Nearest q = nearest->nearest_unsigned(c);
    if (!(q.distance > 0.0)) return false;
    n = outward * (c - q.closest) / q.distance;
    return true;
  };
  const FoldRepairs repairs = unfold(mesh, folded, exact_normal, 0.1 * tol_abs);
  result.stats.folds = repairs.found;
  result.stats.folds_left = repairs.left;
  result.stats.seconds_extract = elapsed(t1);
  result.stats.triangles_before_simplify = mesh.n_faces();
  const auto t2 = std::chrono::steady_clock::now();
  const double share = std::max(0.0, options.simplify_share);
  const double deviation = std::max(share * tol_abs, 1e-12 * L);
  const double min_cos =
      share > 0.0 ? std::cos(options.simplify_angle * std::acos(-1.0) / 180.0) : -1.0;
  // The side of a face along a crease: the exact normal of the nearest of its crease sites.
  const SideNormal crease_side = [&](const Vec3& c, std::span<const std::uint32_t> candidates,
                                     Vec3& n) {
    SiteId best = candidates[0];
    double best_sq = sites.squared_distance(best, c);
    for (std::size_t k = 1; k < candidates.size(); ++k) {
      const double sq = sites.squared_distance(candidates[k], c);
      if (voronoi::label_less(sq, sites.kind(candidates[k]), candidates[k], best_sq,
                              sites.kind(best), best)) {
        best = candidates[k];
        best_sq = sq;
      }
    }
    if (!(best_sq > 0.0)) return false;
    n = outward * (c - sites.closest_point(best, c)).normalized();
    return true;
  };
  voronoi::MeshCheck check =
      options.simplify && mesh.n_faces() > 0
          ? simplify_checked(mesh, deviation, min_cos, feature, normal, crease_side, exact_normal,
                             result.stats.simplify_retries)
          : check_mesh(mesh);
  // Then flips for shape within the same deviation (needles and caps the collapses left);
  // undone as a whole if the result would not be valid.
  if (options.simplify && check.valid() && mesh.n_faces() > 0) {
    const TriMesh before = mesh;
    const double R = std::abs(distance);
    const auto error = [&](const Vec3& x) {
      if (!nearest) nearest = std::make_unique<voronoi::NearestQuery>(sites, defects.sign_method);
      return std::abs(nearest->nearest_unsigned(x).distance - R);
    };
    result.stats.needle_collapses =
        collapse_needles(mesh, feature, exact_normal, 0.1 * tol_abs, 5.0 * std::acos(-1.0) / 180);
    result.stats.shape_flips =
        flip_for_shape(mesh, feature, exact_normal, error, deviation, min_cos);
    if (result.stats.shape_flips + result.stats.needle_collapses > 0) {
      check = check_mesh(mesh);
      if (!check.valid()) {
        mesh = before;
        check = check_mesh(mesh);
        result.stats.shape_flips = result.stats.needle_collapses = 0;
      }
    }
  }
  mesh.remove_property(feature);
  mesh.remove_property(normal);
  if (!check.valid()) {
    result.error = voronoi::make_error(
        Status::kInternal, "the offset mesh would not be valid (" + check.describe() +
                               "); nothing is returned. Please report the input; a smaller "
                               "--tolerance may avoid it");
    result.mesh = TriMesh();
    return result;
  }
  result.stats.cells = grid.cells().size();
  result.stats.leaves = leaves.size();
  result.stats.vertices = mesh.n_vertices();
  result.stats.triangles = mesh.n_faces();
  result.stats.seconds_simplify = elapsed(t2);
  result.stats.seconds_total = elapsed(t0);
  progress.report(1.0);
  if (progress.cancelled()) return cancelled();
  return result;
}

OffsetResult offset_of(const voronoi::Scene& input, double distance, const OffsetOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!std::isfinite(distance) || distance == 0.0) {
    return invalid_argument("the offset distance must be a finite non-zero number");
  }
  if (const std::string bad = unfit(input, options); !bad.empty()) return invalid_argument(bad);
  return offset_prepared(input, prepare(input, options), distance, options, t0);
}

OffsetResult shell_of(const voronoi::Scene& input, double thickness, const OffsetOptions& options,
                      ShellSide side) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(thickness > 0.0) || !std::isfinite(thickness)) {
    return invalid_argument("the shell thickness must be a finite number > 0");
  }
  if (const std::string bad = unfit(input, options); !bad.empty()) return invalid_argument(bad);
  // The outer surface is the prepared scene's too: the part oriented and merged, made once.
  const Prepared p = prepare(input, options);
  const voronoi::Scene& scene = p.scene(input);
  const bool outward = side == ShellSide::kOutward;
  OffsetResult inner = offset_prepared(input, p, outward ? thickness : -thickness, options, t0);
  if (!inner.error.ok()) return inner;
  if (inner.stats.tube) {  // open input: an outward offset is a tube, an inward one is refused
    inner.error = voronoi::make_error(Status::kInvalidArgument, "a shell needs a closed solid");
    inner.mesh = TriMesh();
    return inner;
  }
  // The part's own surface, then the offset; the inner of the two reversed (normals out of the
  // shell's material: into the cavity, or into the part for an outward shell).
  OffsetResult r;
  r.stats = inner.stats;
  r.stats.rejected = 0;  // counts the part's triangles below; the offset's stay in `inner`
  OpenMesh::VPropHandleT<int> exact;
  r.mesh.add_property(exact, "exact");
  r.mesh.property(exact).set_persistent(true);
  std::vector<TriMesh::VertexHandle> vh(scene.vertices.size());
  for (std::size_t i = 0; i < scene.vertices.size(); ++i) {
    const Vec3& p = scene.vertices[i];
    vh[i] = r.mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
    r.mesh.property(exact, vh[i]) = 1;
  }
  for (const voronoi::Tri& t : scene.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    const auto f = outward ? r.mesh.add_face(vh[t[0]], vh[t[2]], vh[t[1]])
                           : r.mesh.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
    if (!f.is_valid()) ++r.stats.rejected;
  }
  OpenMesh::VPropHandleT<int> inner_exact;
  inner.mesh.get_property_handle(inner_exact, "exact");
  std::vector<TriMesh::VertexHandle> ih(inner.mesh.n_vertices());
  for (auto v : inner.mesh.vertices()) {
    ih[v.idx()] = r.mesh.add_vertex(inner.mesh.point(v));
    r.mesh.property(exact, ih[v.idx()]) = inner.mesh.property(inner_exact, v);
  }
  for (auto f : inner.mesh.faces()) {
    std::array<int, 3> v;
    int k = 0;
    for (auto fv : inner.mesh.fv_range(f)) v[k++] = fv.idx();
    const auto g = outward ? r.mesh.add_face(ih[v[0]], ih[v[1]], ih[v[2]])
                           : r.mesh.add_face(ih[v[0]], ih[v[2]], ih[v[1]]);
    if (!g.is_valid()) ++r.stats.rejected;
  }
  r.stats.vertices = r.mesh.n_vertices();
  r.stats.triangles = r.mesh.n_faces();
  const std::uint64_t part_rejected = r.stats.rejected;
  r.stats.rejected += inner.stats.rejected;
  if (part_rejected > 0) {
    r.error = voronoi::make_error(
        Status::kInvalidArgument,
        std::to_string(part_rejected) +
            " triangles of the part are not 2-manifold: the shell cannot be one mesh");
  }
  return r;
}

}  // namespace

OffsetResult offset(const voronoi::Scene& input, double distance, const OffsetOptions& options) {
  return voronoi::no_throw<OffsetResult>([&] { return offset_of(input, distance, options); });
}

OffsetResult shell(const voronoi::Scene& input, double thickness, const OffsetOptions& options,
                   ShellSide side) {
  return voronoi::no_throw<OffsetResult>([&] { return shell_of(input, thickness, options, side); });
}

}  // namespace medial
