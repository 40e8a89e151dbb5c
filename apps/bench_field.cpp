// bench_field: exact distance fields and nearest queries of Vorotet against CGAL's AABB tree,
// Embree 3 point queries and OpenVDB's meshToVolume (issue 3, item 7).
//
// The parent process runs every configuration (mesh, job, method, resolution, threads) as a
// fresh child process of this binary (`--one JOB ...`), so each one's peak memory (ru_maxrss)
// is its own; a child repeats its measurement `--repeats` times and reports the median, then
// checks its answers against brute force. The parent collects the results and rewrites the
// bench_field section of docs/BENCHMARKS.md.
//
// Jobs:
//   dense  unsigned field on the grid_for(scene, N, 0, 0.05) grid: ours (voronoi::distance_field)
//          vs per-sample CGAL AABB tree queries vs per-sample Embree rtcPointQuery with an exact
//          double-precision closest-point callback (all parallel over samples with TBB).
//   band   3-voxel band: ours (options.band = 3) vs OpenVDB meshToVolume (unsigned, exterior and
//          interior band 3 voxels, same voxel size, transform aligned with our grid origin).
//   query  random nearest queries on one thread: NearestQuery::nearest_unsigned vs CGAL
//          closest_point_and_primitive vs Embree rtcPointQuery.
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "bench/peer_cgal.h"
#include "bench/peer_embree.h"
#include "bench/peer_openvdb.h"
#include "shapes/shapes.h"
#include "voronoi/distance_field.h"
#include "voronoi/geometry.h"
#include "voronoi/nearest.h"
#include "voronoi/scene.h"
#include "voronoi/sites.h"

namespace vorotet_bench {
namespace {

using voronoi::Scene;
using voronoi::SiteSet;
using voronoi::Vec3;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------------------------------
// Options and results.

struct Options {
  // Parent.
  bool quick = false;
  int repeats = 3;
  std::vector<std::string> meshes;
  std::vector<int> resolutions;
  std::string doc;
  bool no_doc = false;
  std::string write_parts;
  std::vector<std::string> jobs{"dense", "band", "query", "scaling"};
  // Shared with children.
  std::string data_dir;
  int threads = 2;
  int check_samples = 1000;
  int queries = 200000;
  std::uint64_t seed = 20240607;
  // Child.
  std::string one;  // job of this child
  std::string mesh;
  std::string method;
  int resolution = 128;
};

// ------------------------------------------------------------------------------------------
// Scenes.

std::size_t index_of(const voronoi::GridSpec& g, int i, int j, int k) {
  return (std::size_t(k) * g.dims[1] + j) * g.dims[0] + i;
}

Vec3 point_of(const voronoi::GridSpec& g, std::size_t idx) {
  const std::size_t nx = g.dims[0], ny = g.dims[1];
  const int i = int(idx % nx), j = int((idx / nx) % ny), k = int(idx / (nx * ny));
  return g.point(i, j, k);
}

/// Runs body(idx, p) for every sample of the grid in parallel (TBB, rows of x).
template <typename F>
void for_each_sample(const voronoi::GridSpec& g, F&& body) {
  const std::size_t rows = std::size_t(g.dims[1]) * g.dims[2];
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 4),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t row = r.begin(); row != r.end(); ++row) {
                        const int j = int(row % g.dims[1]), k = int(row / g.dims[1]);
                        const std::size_t base = row * g.dims[0];
                        for (int i = 0; i < g.dims[0]; ++i) body(base + i, g.point(i, j, k));
                      }
                    });
}

// ------------------------------------------------------------------------------------------
// Checks against brute force.

/// `count` distinct random sample indices of a grid (sorted), from `seed`.
std::vector<std::size_t> random_samples(std::size_t n, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::size_t> out;
  while (out.size() < std::min<std::size_t>(count, n)) {
    out.push_back(pick(rng));
    if (out.size() % 64 == 0 || out.size() == std::min<std::size_t>(count, n)) {
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    }
  }
  return out;
}

std::vector<voronoi::Nearest> brute_force(const SiteSet& sites, const std::vector<Vec3>& points) {
  std::vector<voronoi::Nearest> out(points.size());
  tbb::parallel_for(std::size_t(0), points.size(), [&](std::size_t i) {
    out[i] = voronoi::nearest_brute_force(sites, points[i]);
  });
  return out;
}

/// Exact distance from p to scene triangle t (double).
double triangle_distance(const Scene& s, std::uint32_t t, const Vec3& p) {
  const auto& tri = s.triangles[t];
  return std::sqrt(
      voronoi::closest_on_triangle(p, s.vertices[tri[0]], s.vertices[tri[1]], s.vertices[tri[2]])
          .sq_distance);
}

// ------------------------------------------------------------------------------------------
// Child jobs.

struct Timing {
  std::vector<double> wall, cpu;
  template <typename F>
  void run(int repeats, F&& f) {
    for (int r = 0; r < repeats; ++r) {
      const double c0 = cpu_seconds();
      Stopwatch w;
      f(r);
      wall.push_back(w.seconds());
      cpu.push_back(cpu_seconds() - c0);
      std::cerr << "    run " << r + 1 << "/" << repeats << ": " << num(wall.back(), 4) << " s\n";
    }
  }
  void put(Record& rec) const {
    rec["seconds"] = num(median(wall));
    rec["cpu_seconds"] = num(median(cpu));
    std::string all;
    for (double w : wall) all += (all.empty() ? "" : ",") + num(w, 4);
    rec["runs"] = all;
  }
};

void put_stats(Record& rec, const voronoi::FieldStats& st) {
  rec["leaves"] = std::to_string(st.leaves);
  rec["mean_set"] = num(st.mean_label_set, 4);
  rec["max_set"] = std::to_string(st.max_label_set);
  rec["exact_share"] = num(st.exact_share, 4);
  rec["labeling_s"] = num(st.seconds_labeling, 4);
  rec["evaluation_s"] = num(st.seconds_evaluation, 4);
  rec["total_s"] = num(st.seconds_total, 4);
}

int child_dense(const Options& o, const Scene& scene, const SiteSet& sites, Record& rec) {
  const voronoi::GridSpec g = voronoi::grid_for(scene, o.resolution, 0.0, 0.05);
  const double L = scene.diagonal();
  rec["samples"] = std::to_string(g.size());
  rec["dims"] =
      std::to_string(g.dims[0]) + "x" + std::to_string(g.dims[1]) + "x" + std::to_string(g.dims[2]);
  rec["field_bytes"] = std::to_string(g.size() * sizeof(float));
  rec["rss_before"] = std::to_string(peak_rss_bytes());
  std::vector<float> values;
  std::unique_ptr<CgalAabbTree> cgal;
  std::unique_ptr<EmbreePeer> embree;
  Timing timing;
  voronoi::FieldStats stats;
  if (o.method == "ours") {
    timing.run(o.repeats, [&](int) {
      values.clear();  // the previous run's field must not count towards this run's peak
      values.shrink_to_fit();
      voronoi::DistanceFieldOptions opt;
      opt.grid = g;
      opt.threads = o.threads;
      voronoi::DistanceFieldResult r = voronoi::distance_field(scene, sites, opt);
      if (!r.error.ok()) throw std::runtime_error("distance_field: " + r.error.describe());
      stats = r.stats;
      values = std::move(r.values);
    });
    put_stats(rec, stats);
  } else if (o.method == "cgal") {
    timing.run(o.repeats, [&](int) {
      cgal.reset();
      values.clear();
      values.shrink_to_fit();
      cgal = std::make_unique<CgalAabbTree>(scene);
      values.assign(g.size(), 0.0f);
      for_each_sample(g,
                      [&](std::size_t i, const Vec3& p) { values[i] = float(cgal->distance(p)); });
    });
  } else if (o.method == "embree") {
    timing.run(o.repeats, [&](int) {
      embree.reset();
      values.clear();
      values.shrink_to_fit();
      embree = std::make_unique<EmbreePeer>(scene, o.threads);
      values.assign(g.size(), 0.0f);
      for_each_sample(
          g, [&](std::size_t i, const Vec3& p) { values[i] = float(embree->distance(p)); });
    });
  } else {
    throw std::runtime_error("unknown method " + o.method);
  }
  timing.put(rec);
  rec["peak_rss"] = std::to_string(peak_rss_bytes());

  // Exactness on random samples: the stored float for ours (the field's own output), the
  // double-precision query for the peers (so their kernels, not the float store, are measured).
  const std::vector<std::size_t> idx = random_samples(g.size(), o.check_samples, o.seed);
  std::vector<Vec3> pts;
  for (std::size_t i : idx) pts.push_back(point_of(g, i));
  const std::vector<voronoi::Nearest> bf = brute_force(sites, pts);
  double max_err = 0.0, max_err_float = 0.0;
  std::uint64_t not_float_exact = 0;
  for (std::size_t s = 0; s < idx.size(); ++s) {
    const double ref = bf[s].distance;
    double d = values[idx[s]];
    if (cgal) d = cgal->distance(pts[s]);
    if (embree) d = embree->distance(pts[s]);
    max_err = std::max(max_err, std::abs(d - ref));
    max_err_float = std::max(max_err_float, std::abs(double(values[idx[s]]) - ref));
    if (values[idx[s]] != static_cast<float>(ref)) ++not_float_exact;
  }
  rec["check_samples"] = std::to_string(idx.size());
  rec["max_err_rel"] = num(max_err / L, 3);
  rec["max_err_float_rel"] = num(max_err_float / L, 3);
  rec["not_float_exact"] = std::to_string(not_float_exact);
  return 0;
}

int child_band(const Options& o, const Scene& scene, const SiteSet& sites, Record& rec) {
  const voronoi::GridSpec g = voronoi::grid_for(scene, o.resolution, 0.0, 0.05);
  const double L = scene.diagonal();
  constexpr float kBand = 3.0f;
  const double band_length = kBand * g.spacing;
  rec["samples"] = std::to_string(g.size());
  rec["rss_before"] = std::to_string(peak_rss_bytes());
  Timing timing;
  voronoi::DistanceFieldResult ours;
  OpenVdbBand vdb;
  if (o.method == "ours") {
    timing.run(o.repeats, [&](int) {
      ours = {};
      voronoi::DistanceFieldOptions opt;
      opt.grid = g;
      opt.threads = o.threads;
      opt.band = kBand;
      opt.closest_site = true;
      ours = voronoi::distance_field(scene, sites, opt);
      if (!ours.error.ok()) throw std::runtime_error("distance_field: " + ours.error.describe());
    });
    put_stats(rec, ours.stats);
  } else if (o.method == "openvdb") {
    openvdb_initialize();
    timing.run(o.repeats, [&](int) {
      vdb = OpenVdbBand();
      vdb = OpenVdbBand(scene, g, kBand);
    });
    rec["active_voxels"] = std::to_string(vdb.active_voxels());
  } else {
    throw std::runtime_error("unknown method " + o.method);
  }
  timing.put(rec);
  rec["peak_rss"] = std::to_string(peak_rss_bytes());

  // Which samples to check: every sample within band_length (+ slack) of some triangle's box
  // (a superset of the exact band), and every sample the method computed. Reference: Embree
  // with the exact double callback, itself checked against brute force below.
  std::vector<std::uint8_t> mark(g.size(), 0);
  const double slack = band_length + 1e-6 * L;
  for (const auto& t : scene.triangles) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 3; ++k) box.extend(scene.vertices[t[k]]);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0, int(std::ceil((box.min()[a] - slack - g.origin[a]) / g.spacing)));
      hi[a] = std::min(g.dims[a] - 1,
                       int(std::floor((box.max()[a] + slack - g.origin[a]) / g.spacing)));
    }
    for (int k = lo[2]; k <= hi[2]; ++k) {
      for (int j = lo[1]; j <= hi[1]; ++j) {
        for (int i = lo[0]; i <= hi[0]; ++i) mark[index_of(g, i, j, k)] = 1;
      }
    }
  }
  std::uint64_t outside_grid = 0;
  if (vdb.computed()) {
    vdb.for_each_active([&](int x, int y, int z) {
      if (x < 0 || y < 0 || z < 0 || x >= g.dims[0] || y >= g.dims[1] || z >= g.dims[2]) {
        ++outside_grid;
        return;
      }
      mark[index_of(g, x, y, z)] = 1;
    });
  } else {
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (ours.values[i] != ours.background || ours.sites[i] != voronoi::kNoSite) mark[i] = 1;
    }
  }
  std::vector<std::size_t> check;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (mark[i]) check.push_back(i);
  }
  mark.clear();
  mark.shrink_to_fit();
  const EmbreePeer reference(scene, o.threads);
  std::vector<double> ref(check.size());
  tbb::parallel_for(std::size_t(0), check.size(),
                    [&](std::size_t s) { ref[s] = reference.distance(point_of(g, check[s])); });

  // Wrong: a sample that must be in the band (exact distance < band - tol) but is missing or
  // off by more than tol, a computed sample whose value is off by more than tol, or a sample
  // whose reported closest feature (our site, OpenVDB's polygon) is not at the exact distance.
  const double tol = 1e-6 * L;
  std::uint64_t in_band = 0, missing = 0, wrong_value = 0, wrong_closest = 0, computed = 0;
  double max_err = 0.0;
  for (std::size_t s = 0; s < check.size(); ++s) {
    const std::size_t i = check[s];
    const Vec3 p = point_of(g, i);
    const double d = ref[s];
    const bool must = d < band_length - tol;
    in_band += must;
    bool have = false;
    double v = 0.0;
    double closest = kInf;
    if (vdb.computed()) {
      float fv;
      std::int32_t t;
      have = vdb.probe(int(i % g.dims[0]), int((i / g.dims[0]) % g.dims[1]),
                       int(i / (std::size_t(g.dims[0]) * g.dims[1])), fv, t);
      v = fv;
      if (have && t >= 0 && std::size_t(t) < scene.triangles.size()) {
        closest = triangle_distance(scene, std::uint32_t(t), p);
      }
    } else {
      have = ours.sites[i] != voronoi::kNoSite;
      v = ours.values[i];
      if (have) closest = std::sqrt(sites.squared_distance(ours.sites[i], p));
    }
    computed += have;
    if (must && !have) {
      ++missing;
      continue;
    }
    if (!have) continue;
    max_err = std::max(max_err, std::abs(v - d));
    if (std::abs(v - d) > tol) ++wrong_value;
    if (!(std::abs(closest - d) <= tol)) ++wrong_closest;
  }
  rec["band_samples"] = std::to_string(in_band);
  rec["computed"] = std::to_string(computed);
  rec["missing"] = std::to_string(missing);
  rec["wrong_value"] = std::to_string(wrong_value);
  rec["wrong_closest"] = std::to_string(wrong_closest);
  rec["outside_grid"] = std::to_string(outside_grid);
  rec["max_err_rel"] = num(max_err / L, 3);

  // The reference itself against brute force.
  std::vector<std::size_t> sub;
  for (std::size_t s : random_samples(check.size(), o.check_samples, o.seed)) sub.push_back(s);
  std::vector<Vec3> pts;
  for (std::size_t s : sub) pts.push_back(point_of(g, check[s]));
  const std::vector<voronoi::Nearest> bf = brute_force(sites, pts);
  double ref_err = 0.0;
  for (std::size_t s = 0; s < sub.size(); ++s) {
    ref_err = std::max(ref_err, std::abs(ref[sub[s]] - bf[s].distance));
  }
  rec["reference_err_rel"] = num(ref_err / L, 3);
  return 0;
}

int child_query(const Options& o, const Scene& scene, const SiteSet& sites, Record& rec) {
  const voronoi::GridSpec g = voronoi::grid_for(scene, 2, 0.0, 0.05);
  const Vec3 lo = g.origin, hi = g.point(g.dims[0] - 1, g.dims[1] - 1, g.dims[2] - 1);
  std::mt19937_64 rng(o.seed);
  std::vector<Vec3> pts(o.queries);
  for (Vec3& p : pts) {
    for (int k = 0; k < 3; ++k) p[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
  }
  const double L = scene.diagonal();
  rec["queries"] = std::to_string(pts.size());
  std::vector<double> dist(pts.size());
  std::vector<std::uint32_t> tri(pts.size());
  std::vector<double> build, qps;
  double checksum = 0.0;
  const int n_check = std::min<int>(o.check_samples, int(pts.size()));
  const std::vector<Vec3> check_pts(pts.begin(), pts.begin() + n_check);
  const std::vector<voronoi::Nearest> bf = brute_force(sites, check_pts);
  std::uint64_t wrong_site = 0;
  for (int r = 0; r < o.repeats; ++r) {
    Stopwatch w;
    if (o.method == "ours") {
      const voronoi::NearestQuery q(sites, voronoi::SignMethod::kPseudonormal);
      build.push_back(w.seconds());
      w.restart();
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const voronoi::Nearest n = q.nearest_unsigned(pts[i]);
        dist[i] = n.distance;
        tri[i] = n.triangle;
      }
      qps.push_back(double(pts.size()) / w.seconds());
      if (r == 0) {
        for (int i = 0; i < n_check; ++i)
          wrong_site += q.nearest_unsigned(pts[i]).site != bf[i].site;
      }
    } else if (o.method == "cgal") {
      const CgalAabbTree q(scene);
      build.push_back(w.seconds());
      w.restart();
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const auto [c, t] = q.closest(pts[i]);
        dist[i] = (c - pts[i]).norm();
        tri[i] = t;
      }
      qps.push_back(double(pts.size()) / w.seconds());
    } else if (o.method == "embree") {
      const EmbreePeer q(scene, 1);
      build.push_back(w.seconds());
      w.restart();
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const EmbreePeer::Answer a = q.closest(pts[i]);
        dist[i] = std::sqrt(a.sq);
        tri[i] = a.triangle;
      }
      qps.push_back(double(pts.size()) / w.seconds());
    } else {
      throw std::runtime_error("unknown method " + o.method);
    }
    for (double d : dist) checksum += d;
    std::cerr << "    run " << r + 1 << "/" << o.repeats << ": " << num(qps.back(), 4) << " q/s\n";
  }
  rec["build_s"] = num(median(build));
  rec["qps"] = num(median(qps));
  rec["peak_rss"] = std::to_string(peak_rss_bytes());
  rec["checksum"] = num(checksum, 12);
  // Exactness on the first check_samples queries: the reported distance and the distance to the
  // reported triangle, against brute force.
  double max_err = 0.0, max_tri_err = 0.0;
  for (int i = 0; i < n_check; ++i) {
    max_err = std::max(max_err, std::abs(dist[i] - bf[i].distance));
    max_tri_err =
        std::max(max_tri_err, std::abs(triangle_distance(scene, tri[i], pts[i]) - bf[i].distance));
  }
  rec["check_samples"] = std::to_string(n_check);
  rec["max_err_rel"] = num(max_err / L, 3);
  rec["max_triangle_err_rel"] = num(max_tri_err / L, 3);
  if (o.method == "ours") rec["wrong_site"] = std::to_string(wrong_site);
  return 0;
}

int run_child(const Options& o) {
  Scene scene;
  if (!load_named_scene("bench_field", o.data_dir, o.mesh, scene)) return 2;
  const SiteSet sites(scene);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            std::size_t(std::max(1, o.threads)));
  Record rec{{"job", o.one},
             {"mesh", o.mesh},
             {"method", o.method},
             {"threads", std::to_string(o.threads)},
             {"resolution", std::to_string(o.resolution)},
             {"triangles", std::to_string(scene.triangles.size())},
             {"sites", std::to_string(sites.size())},
             {"seed", std::to_string(o.seed)}};
  std::cerr << "  " << o.one << " " << o.mesh << " " << o.method << " N=" << o.resolution
            << " threads=" << o.threads << " (seed " << o.seed << ")\n";
  try {
    int rc = 0;
    if (o.one == "dense")
      rc = child_dense(o, scene, sites, rec);
    else if (o.one == "band")
      rc = child_band(o, scene, sites, rec);
    else if (o.one == "query")
      rc = child_query(o, scene, sites, rec);
    else
      throw std::runtime_error("unknown job " + o.one);
    if (rc) return rc;
  } catch (const std::exception& e) {
    std::cerr << "bench_field: " << e.what() << "\n";
    return 1;
  }
  emit_record(rec);
  return 0;
}

// ------------------------------------------------------------------------------------------
// Parent.

/// Runs one configuration as a child process; returns its record (empty on failure).
Record run_config(const Options& o, const std::string& job, const std::string& mesh,
                  const std::string& method, int resolution, int threads) {
  std::ostringstream args;
  args << "--one " << job << " --mesh " << shell_quote(mesh) << " --method " << method
       << " --resolution " << resolution << " --threads " << threads << " --repeats " << o.repeats
       << " --check-samples " << o.check_samples << " --queries " << o.queries << " --seed "
       << o.seed << " --data " << shell_quote(o.data_dir);
  const ChildRun run = run_self("bench_field", args.str());
  if (run.state != ChildState::kOk) {
    std::cerr << "bench_field: child failed (" << run.status << "): " << run.command << "\n";
  }
  return run.rec;
}

/// "wall× / cpu×": speedup of b over a by wall-clock and by CPU seconds.
std::string speedups(const Record& peer, const Record& ours) {
  return ratio(get_number(peer, "seconds"), get_number(ours, "seconds")) + " / " +
         ratio(get_number(peer, "cpu_seconds"), get_number(ours, "cpu_seconds"));
}

double added(const Record& r) { return get_number(r, "peak_rss") - get_number(r, "rss_before"); }

struct Results {
  // key: job|mesh|method|resolution|threads
  std::map<std::string, Record> r;
  static std::string key(const std::string& job, const std::string& mesh, const std::string& method,
                         int res, int threads) {
    return job + "|" + mesh + "|" + method + "|" + std::to_string(res) + "|" +
           std::to_string(threads);
  }
  const Record& at(const std::string& job, const std::string& mesh, const std::string& method,
                   int res, int threads) const {
    static const Record empty;
    const auto it = r.find(key(job, mesh, method, res, threads));
    return it == r.end() ? empty : it->second;
  }
};

std::string report(const Options& o, const Results& R, const std::string& command,
                   const std::vector<std::string>& mesh_info, const std::string& load_start) {
  std::ostringstream md;
  const int T = o.threads;
  const int top = *std::max_element(o.resolutions.begin(), o.resolutions.end());
  md << "## bench_field: exact distance fields and nearest queries\n\n";
  md << "- Command (from the repository root, Release build): `" << command << "`\n";
  md << "- Machine: " << machine_description() << "\n";
  md << "- Date: " << today_utc() << "; load average (1 min) at start " << load_start << ", at end "
     << load_average() << "\n";
  md << commit_line();
  md << "- Medians of " << o.repeats
     << " runs; every configuration runs in a fresh child "
        "process (peak memory = its ru_maxrss, including the loaded scene and the libraries). "
        "Peers' times include building their trees; ours starts from a built SiteSet. Grids: "
        "`voronoi::grid_for(scene, N, 0, 0.05)` (N samples along the longest axis, margin 0.05 L). "
        "Times \"s\" are wall-clock seconds; speedups are given by wall clock and by CPU seconds "
        "(user + system of the child), the latter being less disturbed when other work shares the "
        "machine.\n";
  md << "- Exactness: max |d - d_bf| / L over " << o.check_samples << " random grid samples (seed "
     << o.seed
     << "), d_bf = `nearest_brute_force`. Ours: the stored float32 value; peers: their double "
        "query at the same points. \"≠float\": samples whose stored float differs from the "
        "brute-force distance rounded to float.\n";
  md << "- Embree: triangle BVH (float), `rtcPointQuery` with a callback computing the exact "
        "double point-triangle distance (`voronoi::closest_on_triangle`) and shrinking the radius "
        "(padded by 1e-6 of the coordinate scale, so float culling cannot lose the closest "
        "triangle). CGAL: `AABB_tree` of Epick triangles with `accelerate_distance_queries`.\n\n";
  md << "Meshes:\n\n| mesh | triangles | sites | source |\n|---|---:|---:|---|\n";
  for (const auto& line : mesh_info) md << line << "\n";
  md << "\n";

  md << "### Dense unsigned field, " << T << " threads\n\n";
  md << "| mesh | N | samples | ours s | CGAL s | Embree s | speedup vs CGAL wall / cpu | "
        "speedup vs Embree wall / cpu | err ours | ≠float | err CGAL | err Embree |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& m : o.meshes) {
    for (int n : o.resolutions) {
      const Record& a = R.at("dense", m, "ours", n, T);
      const Record& c = R.at("dense", m, "cgal", n, T);
      const Record& e = R.at("dense", m, "embree", n, T);
      md << "| " << m << " | " << n << " | " << cell(a, "samples", 9) << " | " << cell(a, "seconds")
         << " | " << cell(c, "seconds") << " | " << cell(e, "seconds") << " | " << speedups(c, a)
         << " | " << speedups(e, a) << " | " << cell(a, "max_err_rel", 2) << " | "
         << cell(a, "not_float_exact", 6) << " | " << cell(c, "max_err_rel", 2) << " | "
         << cell(e, "max_err_rel", 2) << " |\n";
    }
  }
  md << "\n";

  md << "### 3-voxel band at N = " << top << ", " << T
     << " threads: ours vs OpenVDB meshToVolume\n\n";
  md << "OpenVDB: `meshToVolume<FloatGrid>` with `UNSIGNED_DISTANCE_FIELD`, exterior and interior "
        "band 3 voxels, voxel size = our spacing, index (i,j,k) at our sample (i,j,k), double "
        "index-space vertices, closest polygon from its index grid. Wrong = a sample with exact "
        "distance < 3 voxels - tol that is missing, or a computed sample whose value or whose "
        "closest triangle/site distance differs from the exact one by more than tol = 1e-6 L. "
        "Exact = Embree-double reference over every candidate sample (checked against brute force: "
        "column \"ref err\").\n\n";
  md << "| mesh | band samples | ours s | OpenVDB s | speedup wall / cpu | ours wrong "
        "(missing/value/closest) | OpenVDB wrong (missing/value/closest) | max err ours | "
        "max err OpenVDB | ref err |\n";
  md << "|---|---:|---:|---:|---:|---|---|---:|---:|---:|\n";
  for (const auto& m : o.meshes) {
    const Record& a = R.at("band", m, "ours", top, T);
    const Record& v = R.at("band", m, "openvdb", top, T);
    auto wrong = [&](const Record& r) {
      return cell(r, "missing", 9) + " / " + cell(r, "wrong_value", 9) + " / " +
             cell(r, "wrong_closest", 9);
    };
    md << "| " << m << " | " << cell(a.empty() ? v : a, "band_samples", 9) << " | "
       << cell(a, "seconds") << " | " << cell(v, "seconds") << " | " << speedups(v, a) << " | "
       << wrong(a) << " | " << wrong(v) << " | " << cell(a, "max_err_rel", 2) << " | "
       << cell(v, "max_err_rel", 2) << " | " << cell(a.empty() ? v : a, "reference_err_rel", 2)
       << " |\n";
  }
  md << "\n";

  md << "### Random nearest queries, 1 thread (" << o.queries
     << " points uniform in the grid box)\n\n";
  md << "| mesh | ours build s | ours q/s | CGAL q/s | Embree q/s | ours÷CGAL | ours÷Embree | "
        "err ours | err CGAL | err Embree | ours site ≠ bf |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& m : o.meshes) {
    const Record& a = R.at("query", m, "ours", 0, 1);
    const Record& c = R.at("query", m, "cgal", 0, 1);
    const Record& e = R.at("query", m, "embree", 0, 1);
    md << "| " << m << " | " << cell(a, "build_s") << " | " << cell(a, "qps", 4) << " | "
       << cell(c, "qps", 4) << " | " << cell(e, "qps", 4) << " | "
       << ratio(get_number(a, "qps"), get_number(c, "qps")) << " | "
       << ratio(get_number(a, "qps"), get_number(e, "qps")) << " | " << cell(a, "max_err_rel", 2)
       << " | " << cell(c, "max_err_rel", 2) << " | " << cell(e, "max_err_rel", 2) << " | "
       << cell(a, "wrong_site", 6) << " |\n";
  }
  md << "\n";

  md << "### Ours: thread scaling, memory and label sets (dense, N = " << top << ")\n\n";
  md << "| mesh | 1 thread s | " << T << " threads s | scaling (wall) | CPU " << T
     << "t÷1t | peak MiB | added MiB | field MiB | added÷field | leaves | mean set | max set | "
        "exact share | labeling s | evaluation s |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& m : o.meshes) {
    const Record& a1 = R.at("dense", m, "ours", top, 1);
    const Record& a = R.at("dense", m, "ours", top, T);
    md << "| " << m << " | " << cell(a1, "seconds") << " | " << cell(a, "seconds") << " | "
       << ratio(get_number(a1, "seconds"), get_number(a, "seconds")) << " | "
       << ratio(get_number(a, "cpu_seconds"), get_number(a1, "cpu_seconds")) << " | "
       << mib(get_number(a, "peak_rss")) << " | " << mib(added(a)) << " | "
       << mib(get_number(a, "field_bytes")) << " | "
       << ratio(added(a), get_number(a, "field_bytes")) << " | " << cell(a, "leaves", 9) << " | "
       << cell(a, "mean_set") << " | " << cell(a, "max_set", 6) << " | " << cell(a, "exact_share")
       << " | " << cell(a, "labeling_s") << " | " << cell(a, "evaluation_s") << " |\n";
  }
  md << "\nLabeling and evaluation seconds are summed over threads (`DistanceFieldResult::stats`). "
        "\"CPU "
     << T << "t÷1t\": CPU seconds with " << T
     << " threads over those with 1 (the "
        "parallel overhead; the scaling an otherwise idle machine allows is at most "
     << T
     << " ÷ this). Peak = ru_maxrss of the child, including the libraries, the scene and its "
        "sites; added = peak minus the peak before the first distance_field call (what the "
        "field computation itself needed, its output included).\n\n";

  // Targets of issue 3.
  auto worst = [&](auto&& f) {
    double w = kInf;
    std::string at;
    for (const auto& m : o.meshes) {
      const double v = f(m);
      if (!std::isnan(v) && v < w) {
        w = v;
        at = m;
      }
    }
    return std::make_pair(w, at);
  };
  auto line = [&](const std::string& what, double target, std::pair<double, std::string> got,
                  bool higher_is_better = true) {
    md << "- " << what << ": ";
    if (!std::isfinite(got.first)) {
      md << "not measured\n";
      return;
    }
    const bool ok = higher_is_better ? got.first >= target : got.first <= target;
    md << "worst " << num(got.first, 3) << " (" << got.second << "), target " << num(target, 3)
       << " — "
       << (ok ? "met"
              : "missed by " + num(higher_is_better ? target / got.first : got.first / target, 3) +
                    "×")
       << "\n";
  };
  md << "### Targets (issue 3)\n\n";
  line("dense N=" + std::to_string(top) + " speedup vs Embree", 20,
       worst([&](const std::string& m) {
         return get_number(R.at("dense", m, "embree", top, T), "seconds") /
                get_number(R.at("dense", m, "ours", top, T), "seconds");
       }));
  line("dense N=" + std::to_string(top) + " speedup vs CGAL", 50, worst([&](const std::string& m) {
         return get_number(R.at("dense", m, "cgal", top, T), "seconds") /
                get_number(R.at("dense", m, "ours", top, T), "seconds");
       }));
  line("band: OpenVDB time ÷ ours (≥ 1)", 1, worst([&](const std::string& m) {
         return get_number(R.at("band", m, "openvdb", top, T), "seconds") /
                get_number(R.at("band", m, "ours", top, T), "seconds");
       }));
  {
    double wrong = 0;
    bool any = false;
    for (const auto& m : o.meshes) {
      const Record& a = R.at("band", m, "ours", top, T);
      if (a.empty()) continue;
      any = true;
      wrong += get_number(a, "missing", 0) + get_number(a, "wrong_value", 0) +
               get_number(a, "wrong_closest", 0);
    }
    md << "- band: wrong samples of ours: "
       << (any ? num(wrong, 9) + " (target 0) — " + (wrong == 0 ? "met" : "missed")
               : "not measured")
       << "\n";
  }
  line("random queries ours ÷ Embree", 4, worst([&](const std::string& m) {
         return get_number(R.at("query", m, "ours", 0, 1), "qps") /
                get_number(R.at("query", m, "embree", 0, 1), "qps");
       }));
  line("thread scaling 1→" + std::to_string(T), 1.8, worst([&](const std::string& m) {
         return get_number(R.at("dense", m, "ours", top, 1), "seconds") /
                get_number(R.at("dense", m, "ours", top, T), "seconds");
       }));
  line("thread scaling bound from CPU time (" + std::to_string(T) + " × CPU 1t ÷ CPU " +
           std::to_string(T) + "t)",
       1.8, worst([&](const std::string& m) {
         return T * get_number(R.at("dense", m, "ours", top, 1), "cpu_seconds") /
                get_number(R.at("dense", m, "ours", top, T), "cpu_seconds");
       }));
  {
    double w = -kInf;
    std::string at;
    for (const auto& m : o.meshes) {
      const Record& a = R.at("dense", m, "ours", top, T);
      const double v = added(a) / get_number(a, "field_bytes");
      if (!std::isnan(v) && v > w) {
        w = v;
        at = m;
      }
    }
    md << "- memory added by the field computation ÷ output field: ";
    if (std::isfinite(w)) {
      md << "worst " << num(w, 3) << " (" << at << "), target 3 — "
         << (w <= 3 ? "met" : "missed by " + num(w / 3, 3) + "×") << "\n";
    } else {
      md << "not measured\n";
    }
  }
  return md.str();
}

int run_parent(const Options& o, const std::string& command) {
  const std::string load_start = load_average();
  Results R;
  std::vector<std::string> mesh_info;
  for (const auto& m : o.meshes) {
    Scene scene;
    if (!load_named_scene("bench_field", o.data_dir, m, scene)) return 2;
    const SiteSet sites(scene);
    std::string source;
    if (!describe_source("bench_field", m, scene, source)) return 1;
    mesh_info.push_back("| " + m + " | " + std::to_string(scene.triangles.size()) + " | " +
                        std::to_string(sites.size()) + " | " + source + " |");
  }
  const int T = o.threads;
  const int top = *std::max_element(o.resolutions.begin(), o.resolutions.end());
  auto want = [&](const std::string& j) {
    return std::find(o.jobs.begin(), o.jobs.end(), j) != o.jobs.end();
  };
  auto run = [&](const std::string& job, const std::string& mesh, const std::string& method,
                 int res, int threads) {
    Record rec = run_config(o, job, mesh, method, res, threads);
    if (!rec.empty()) R.r[Results::key(job, mesh, method, res, threads)] = rec;
  };
  for (const auto& m : o.meshes) {
    std::cerr << m << ":\n";
    if (want("dense")) {
      for (int n : o.resolutions) {
        for (const char* method : {"ours", "embree", "cgal"}) run("dense", m, method, n, T);
      }
    }
    if (want("scaling")) run("dense", m, "ours", top, 1);
    if (want("band")) {
      for (const char* method : {"ours", "openvdb"}) run("band", m, method, top, T);
    }
    if (want("query")) {
      for (const char* method : {"ours", "embree", "cgal"}) run("query", m, method, 0, 1);
    }
  }
  const std::string md = report(o, R, command, mesh_info, load_start);
  return publish_section(o.no_doc ? std::string() : o.doc, "bench_field", md);
}

int bench_main(int argc, char** argv) {
  Options o;
  CLI::App app{"bench_field: Vorotet distance fields and nearest queries vs CGAL, Embree, OpenVDB"};
  app.add_flag("--quick", o.quick, "smoke run: N = 128 only, fandisk and bracket, fewer queries");
  add_repeats_option(app, o.repeats);
  add_meshes_option(app, o.meshes, "meshes");
  app.add_option("--resolutions", o.resolutions, "samples along the longest axis")
      ->delimiter(',')
      ->check(CLI::Range(2, 4096));
  app.add_option("--jobs", o.jobs, "which jobs: dense, band, query, scaling")->delimiter(',');
  app.add_option("--threads", o.threads, "threads of the parallel jobs")->check(CLI::Range(1, 256));
  app.add_option("--check-samples", o.check_samples, "samples checked against brute force")
      ->check(CLI::Range(1, 10000000));
  app.add_option("--queries", o.queries, "random nearest queries per run")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--seed", o.seed, "seed of every random sample");
  add_data_option(app, o.data_dir);
  add_doc_options(app, o.doc, o.no_doc, "bench_field");
  app.add_option("--write-parts", o.write_parts,
                 "write the generated parts as OFF files into this directory and exit");
  // Internal: one configuration in this process (used by the parent for clean peaks).
  add_child_options(app, o.one, o.mesh, "dense, band, query");
  app.add_option("--method", o.method, "internal: ours, cgal, embree or openvdb");
  app.add_option("--resolution", o.resolution, "internal: N of --one");
  CLI11_PARSE(app, argc, argv);

  if (!o.write_parts.empty()) {
    const std::vector<OffInput> parts{{"bracket", vorotet_shapes::bracket()},
                                      {"flange", vorotet_shapes::flange()}};
    if (!write_inputs("bench_field", o.write_parts, parts)) return 1;
    std::string bad;
    for (const OffInput& p : parts) {
      const std::string why = vorotet_shapes::check_solid(p.scene);
      std::cerr << p.name << ": " << (why.empty() ? "valid" : "INVALID: " + why) << "\n";
      bad += why;
    }
    return bad.empty() ? 0 : 1;
  }
  if (!o.one.empty()) return run_child(o);

  if (o.quick) {
    if (!app.count("--repeats")) o.repeats = 1;
    if (o.resolutions.empty()) o.resolutions = {128};
    if (o.meshes.empty()) o.meshes = {"fandisk", "bracket"};
    if (!app.count("--queries")) o.queries = 20000;
  }
  if (o.resolutions.empty()) o.resolutions = {128, 256};
  if (o.meshes.empty()) o.meshes = {"fandisk", "armadillo", "bunny00", "bracket", "flange"};
  if (o.doc.empty() && !o.quick) o.doc = source_root() + "/docs/BENCHMARKS.md";
  return run_parent(o, command_line(argc, argv));
}

}  // namespace
}  // namespace vorotet_bench

int main(int argc, char** argv) { return vorotet_bench::bench_main(argc, argv); }
