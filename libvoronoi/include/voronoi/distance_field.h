// Exact distance fields on regular grids, evaluated through the labeled tetrahedral grid.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "voronoi/defects.h"
#include "voronoi/scene.h"
#include "voronoi/sites.h"

namespace voronoi {

/// A regular sample grid: sample (i, j, k) sits at origin + spacing * (i, j, k); x fastest.
struct GridSpec {
  Vec3 origin = Vec3::Zero();
  double spacing = 1.0;          ///< > 0, in scene units
  std::array<int, 3> dims{0, 0, 0};
  std::size_t size() const { return std::size_t(dims[0]) * dims[1] * dims[2]; }
  Vec3 point(int i, int j, int k) const { return origin + spacing * Vec3(i, j, k); }
};

/// The usual margin of grid_for (relative to L): `vorotet distance`'s and the Python module's.
inline constexpr double kDefaultGridMargin = 0.05;

/// Grid over the scene bbox grown by margin * L on every side, with `resolution` samples along
/// its longest axis (>= 2) or, when spacing > 0, that spacing. Returns dims {0,0,0} on bad input.
GridSpec grid_for(const Scene& scene, int resolution, double spacing, double margin);

/// The checks of grid_for's arguments that need no scene: resolution >= 2 when spacing is 0,
/// else spacing finite and > 0; margin finite and >= 0. kInvalidArgument naming the argument, or
/// kOk. (grid_for may still refuse a scene's grid of more than 2^20 samples along an axis.)
Error check_grid_for(int resolution, double spacing, double margin);

struct DistanceFieldOptions {
  GridSpec grid;                 ///< where to sample (see grid_for)
  bool signed_field = false;     ///< negative inside (sign method from the defect report)
  SignMethod sign = SignMethod::kPseudonormal;
  double band = 0.0;             ///< > 0: only samples within band voxels of the surface are
                                 ///< computed; the rest get +background (or -background inside)
  bool closest_site = false;     ///< also fill DistanceFieldResult::sites
  int threads = 0;               ///< <= 1024; 0: TBB's default; results never depend on it
  /// Called with the fraction done; return false to cancel (kCancelled).
  std::function<bool(double)> progress;
};

/// Counts and timings of one evaluation (label-set statistics of the leaves visited).
struct FieldStats {
  std::uint64_t leaves = 0;
  double mean_label_set = 0.0;
  std::uint64_t max_label_set = 0;
  double exact_share = 0.0;       ///< leaves whose label set equals their corner labels
  double seconds_labeling = 0.0;  ///< summed over threads
  double seconds_evaluation = 0.0;
  double seconds_total = 0.0;     ///< wall clock
};

struct DistanceFieldResult {
  Error error;
  GridSpec grid;
  std::vector<float> values;          ///< grid.size() samples, x fastest
  std::vector<std::uint32_t> sites;   ///< nearest site per sample (kNoSite outside the band)
  float background = 0.0f;            ///< value written outside the band (band * spacing)
  FieldStats stats;
};

/// The checks of distance_field's options that need no scene: band finite and >= 0, threads in
/// [0, 1024]. kInvalidArgument naming the field ("threads must be in [0, 1024] ..."), or kOk.
Error check_options(const DistanceFieldOptions& options);

/// Samples the exact (unsigned or signed) distance to the scene at every grid point (or only
/// within the band). Every computed sample is the exact distance rounded to float.
/// Returns kInvalidArgument for an empty grid or scene or options check_options refuses,
/// kCancelled when progress says so.
DistanceFieldResult distance_field(const Scene& scene, const SiteSet& sites,
                                   const DistanceFieldOptions& options);

}  // namespace voronoi
