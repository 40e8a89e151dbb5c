// Dense and banded exact distance fields: a recursive split of the sample grid into boxes,
// each box's label set filtered from its parent's (the hierarchical labeler), each leaf's
// samples evaluated against its (short) set only. Soundness: docs/labeling.md.
#include "voronoi/distance_field.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>

#include <tbb/combinable.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "voronoi/detail/no_throw.h"
#include "voronoi/detail/threads.h"
#include "voronoi/labeler.h"
#include "voronoi/nearest.h"
#include "voronoi/winding_number.h"

namespace voronoi {

GridSpec grid_for(const Scene& scene, int resolution, double spacing, double margin) {
  GridSpec g;
  if (scene.vertices.empty() || !(margin >= 0.0) || !std::isfinite(margin)) return g;
  const auto b = scene.bbox();
  const double L = scene.diagonal();
  const Vec3 lo = b.min() - Vec3::Constant(margin * L);
  const Vec3 hi = b.max() + Vec3::Constant(margin * L);
  const Vec3 ext = hi - lo;
  if (spacing > 0.0 && std::isfinite(spacing)) {
    g.spacing = spacing;
  } else if (resolution >= 2) {
    g.spacing = ext.maxCoeff() / (resolution - 1);
  } else {
    return g;
  }
  if (!(g.spacing > 0.0)) return g;
  for (int k = 0; k < 3; ++k) {
    const double n = std::floor(ext[k] / g.spacing + 1e-9) + 1;
    if (n > 1 << 20) return GridSpec{};
    g.dims[k] = std::max(1, static_cast<int>(n));
  }
  g.origin = lo;
  return g;
}

namespace {

std::string got(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ", got %g", v);
  return buf;
}

}  // namespace

Error check_grid_for(int resolution, double spacing, double margin) {
  auto bad = [](std::string message) {
    return make_error(Status::kInvalidArgument, std::move(message));
  };
  if (spacing == 0.0 && resolution < 2) {
    return bad("resolution must be >= 2 (samples along the longest bbox axis)" + got(resolution));
  }
  if (spacing != 0.0 && (!(spacing > 0.0) || !std::isfinite(spacing))) {
    return bad("spacing must be a finite number > 0 (in scene units)" + got(spacing));
  }
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    return bad("margin must be a finite number >= 0 (relative to the bbox diagonal L)" +
               got(margin));
  }
  return {};
}

Error check_options(const DistanceFieldOptions& options) {
  if (options.threads < 0 || options.threads > kMaxThreads) {
    return make_error(Status::kInvalidArgument, "threads must be in [0, " +
                                                    std::to_string(kMaxThreads) +
                                                    "] (0: all cores)" + got(options.threads));
  }
  if (!(options.band >= 0.0) || !std::isfinite(options.band)) {
    return make_error(Status::kInvalidArgument,
                      "band must be a finite number >= 0 (voxels)" + got(options.band));
  }
  return {};
}

namespace {

// A box is evaluated directly (every sample scans the box's set) once its set is short or the
// box is tiny: scanning costs ~20 ns per site and sample, one more filter level ~0.3 us per site
// of the set, so splitting only pays while sets are long.
constexpr std::size_t kLeafSamples = 2;
constexpr std::size_t kDirectListSize = 12;
constexpr std::size_t kDirectWork = 256;  // samples x sites below which scanning wins
constexpr std::size_t kParallelSamples = 1 << 14;
// Boxes above this many samples are split without a label set; at or below it a box seeds its
// set from the BVH (sites within U(C) of the box, U from the site nearest the box centre), which
// skips the top levels where filtering every site of the scene dominated the cost.
constexpr std::size_t kSeedSamples = 1 << 12;

struct IBox {
  int lo[3], hi[3];  // half-open sample index ranges
  std::size_t count() const {
    return std::size_t(hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  }
};

struct Context {
  const SiteSet& sites;
  const Labeler& labeler;
  const DistanceFieldOptions& opt;
  const WindingNumber* winding;  // for SignMethod::kWindingNumber
  const NearestQuery& bvh;       // seeds the label sets of the top boxes
  DistanceFieldResult& out;
  double band_length;  // band * spacing, or +inf for dense
  tbb::combinable<FieldStats> stats;
  tbb::combinable<std::uint64_t> sum_list;
  tbb::combinable<std::uint64_t> exact_leaves;
  std::atomic<std::size_t> samples_done{0};
  std::atomic<bool> cancelled{false};
  std::mutex progress_mutex;
  std::size_t next_report = 0;  // guarded by progress_mutex
};

// Counts finished samples and calls the progress callback about every 1% (thread-safe).
void advance(Context& cx, std::size_t samples) {
  const std::size_t done = cx.samples_done += samples;
  if (!cx.opt.progress) return;
  const std::size_t total = cx.out.grid.size();
  std::lock_guard<std::mutex> lock(cx.progress_mutex);
  if (done >= cx.next_report || done == total) {
    cx.next_report = done + total / 100 + 1;
    if (!cx.opt.progress(double(done) / total)) cx.cancelled = true;
  }
}

// -1 inside, +1 outside.
int side_of(const Context& cx, const Vec3& p, const SiteCandidate& b) {
  if (cx.opt.sign == SignMethod::kPseudonormal) {
    return (p - b.point).dot(cx.sites.pseudonormal(b.site)) < 0.0 ? -1 : 1;
  }
  return cx.winding->inside(p) ? -1 : 1;
}

void corners_of(const GridSpec& g, const IBox& b, Vec3 (&c)[8]) {
  const Vec3 lo = g.point(b.lo[0], b.lo[1], b.lo[2]);
  const Vec3 hi = g.point(b.hi[0] - 1, b.hi[1] - 1, b.hi[2] - 1);
  for (int i = 0; i < 8; ++i) {
    c[i] = Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
}

void fill_background(Context& cx, const IBox& b, const Vec3& probe, std::span<const SiteId> list) {
  float v = cx.out.background;
  if (cx.opt.signed_field) {
    const SiteCandidate best = cx.sites.nearest_among(list, probe);
    if (side_of(cx, probe, best) < 0) v = -v;
  }
  const auto& d = cx.out.grid.dims;
  for (int k = b.lo[2]; k < b.hi[2]; ++k) {
    for (int j = b.lo[1]; j < b.hi[1]; ++j) {
      const std::size_t row = (std::size_t(k) * d[1] + j) * d[0];
      std::fill(cx.out.values.begin() + row + b.lo[0], cx.out.values.begin() + row + b.hi[0], v);
    }
  }
}

void evaluate_leaf(Context& cx, const IBox& b, std::span<const SiteId> list) {
  const GridSpec& g = cx.out.grid;
  SiteId labels[kDirectListSize + 1];
  int nlabels = 0;
  for (int k = b.lo[2]; k < b.hi[2]; ++k) {
    for (int j = b.lo[1]; j < b.hi[1]; ++j) {
      for (int i = b.lo[0]; i < b.hi[0]; ++i) {
        const Vec3 p = g.point(i, j, k);
        const SiteCandidate best = cx.sites.nearest_among(list, p);
        const std::size_t idx = (std::size_t(k) * g.dims[1] + j) * g.dims[0] + i;
        double d = std::sqrt(best.sq);
        if (d > cx.band_length) {
          d = cx.out.background;
        }
        if (cx.opt.signed_field && best.sq > 0.0 && side_of(cx, p, best) < 0) d = -d;
        cx.out.values[idx] = static_cast<float>(d);
        if (cx.opt.closest_site) {
          cx.out.sites[idx] = std::sqrt(best.sq) > cx.band_length ? kNoSite : best.site;
        }
        if (nlabels <= static_cast<int>(kDirectListSize) &&
            std::find(labels, labels + nlabels, best.site) == labels + nlabels) {
          labels[nlabels++] = best.site;
        }
      }
    }
  }
  FieldStats& st = cx.stats.local();
  ++st.leaves;
  st.max_label_set = std::max<std::uint64_t>(st.max_label_set, list.size());
  cx.sum_list.local() += list.size();
  if (static_cast<std::size_t>(nlabels) == list.size()) ++cx.exact_leaves.local();
  advance(cx, b.count());
}

void split(Context& cx, const IBox& b, std::span<const SiteId> list, bool seeded);

void process(Context& cx, const IBox& b, std::span<const SiteId> parent, bool seeded) {
  using clock = std::chrono::steady_clock;
  const std::size_t n = b.count();
  if (!seeded && n > kSeedSamples) {
    split(cx, b, parent, false);
    return;
  }
  const auto t0 = clock::now();
  Vec3 corners[8];
  corners_of(cx.out.grid, b, corners);
  std::vector<SiteId> seed;
  if (!seeded) {
    const Vec3 centre = 0.5 * (corners[0] + corners[7]);
    const SiteId star = cx.bvh.nearest_unsigned(centre).site;
    double U = 0.0;
    for (const Vec3& c : corners) U = std::max(U, std::sqrt(cx.sites.squared_distance(star, c)));
    seed = cx.bvh.sites_near(Eigen::AlignedBox3d(corners[0], corners[7]),
                             U + cx.labeler.slack());
    parent = seed;
  }
  std::vector<SiteId> list;
  double lower = 0.0;
  cx.labeler.filter(corners, parent, list, nullptr, &lower);
  const auto t1 = clock::now();
  cx.stats.local().seconds_labeling += std::chrono::duration<double>(t1 - t0).count();
  if (cx.cancelled.load(std::memory_order_relaxed)) return;
  if (list.empty()) return;  // no sites at all (cannot happen with a non-empty scene)
  if (lower > cx.band_length) {
    fill_background(cx, b, corners[0], list);
    advance(cx, b.count());
    return;
  }
  if (n <= kLeafSamples || list.size() <= kDirectListSize || n * list.size() <= kDirectWork) {
    evaluate_leaf(cx, b, list);
    cx.stats.local().seconds_evaluation +=
        std::chrono::duration<double>(clock::now() - t1).count();
    return;
  }
  split(cx, b, list, true);
}

void split(Context& cx, const IBox& b, std::span<const SiteId> list, bool seeded) {
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (b.hi[k] - b.lo[k] > b.hi[axis] - b.lo[axis]) axis = k;
  }
  const int mid = (b.lo[axis] + b.hi[axis]) / 2;
  IBox left = b, right = b;
  left.hi[axis] = mid;
  right.lo[axis] = mid;
  if (b.count() >= kParallelSamples) {
    tbb::parallel_invoke([&] { process(cx, left, list, seeded); },
                         [&] { process(cx, right, list, seeded); });
  } else {
    process(cx, left, list, seeded);
    process(cx, right, list, seeded);
  }
}

DistanceFieldResult sample_field(const Scene& scene, const SiteSet& sites,
                                 const DistanceFieldOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  DistanceFieldResult r;
  r.grid = options.grid;
  const GridSpec& g = r.grid;
  if (sites.size() == 0 || g.dims[0] <= 0 || g.dims[1] <= 0 || g.dims[2] <= 0 ||
      !(g.spacing > 0.0) || !g.origin.allFinite()) {
    r.error = make_error(Status::kInvalidArgument, "empty scene or empty sample grid");
    return r;
  }
  if (g.size() > (std::size_t(1) << 31)) {
    r.error = make_error(Status::kInvalidArgument,
                         "sample grid of " + std::to_string(g.size()) + " samples is too large");
    return r;
  }
  if (Error e = check_options(options); !e.ok()) {
    r.error = std::move(e);
    return r;
  }
  const double band_length =
      options.band > 0.0 ? options.band * g.spacing : std::numeric_limits<double>::infinity();
  r.background = options.band > 0.0 ? static_cast<float>(band_length) : 0.0f;
  r.values.assign(g.size(), r.background);
  if (options.closest_site) r.sites.assign(g.size(), kNoSite);

  const Labeler labeler(sites);
  std::unique_ptr<WindingNumber> winding;
  if (options.signed_field && options.sign == SignMethod::kWindingNumber) {
    winding = std::make_unique<WindingNumber>(sites);
  }
  const NearestQuery bvh(sites, SignMethod::kPseudonormal);
  Context cx{sites, labeler, options, winding.get(), bvh, r, band_length, {}, {}, {}, {0}, {false}, {}, 0};

  const IBox whole{{0, 0, 0}, {g.dims[0], g.dims[1], g.dims[2]}};
  run_with_threads(options.threads, [&] { process(cx, whole, {}, false); });
  if (cx.cancelled) {
    r.values.clear();
    r.sites.clear();
    r.error = make_error(Status::kCancelled, "cancelled");
    return r;
  }
  FieldStats st;
  cx.stats.combine_each([&](const FieldStats& s) {
    st.leaves += s.leaves;
    st.max_label_set = std::max(st.max_label_set, s.max_label_set);
    st.seconds_labeling += s.seconds_labeling;
    st.seconds_evaluation += s.seconds_evaluation;
  });
  const std::uint64_t sum = cx.sum_list.combine(std::plus<>());
  const std::uint64_t exact = cx.exact_leaves.combine(std::plus<>());
  st.mean_label_set = st.leaves ? double(sum) / st.leaves : 0.0;
  st.exact_share = st.leaves ? double(exact) / st.leaves : 0.0;
  st.seconds_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.stats = st;
  return r;
}

}  // namespace

DistanceFieldResult distance_field(const Scene& scene, const SiteSet& sites,
                                   const DistanceFieldOptions& options) {
  return no_throw<DistanceFieldResult>([&] { return sample_field(scene, sites, options); });
}

}  // namespace voronoi
