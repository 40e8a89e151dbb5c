// bench_offset: offset surfaces of closed solids (medial::offset) against OpenVDB's level-set
// route (meshToVolume + volumeToMesh at several voxel sizes) and CGAL's alpha_wrap_3.
//
// Cases: every mesh at distances r = +-1% and +-5% of L (L = bbox diagonal; + outward, -
// inward). Methods:
//   ours     medial::offset with default OffsetOptions (tolerance 1e-3 L), 1 thread.
//   openvdb  meshToVolume<FloatGrid> (signed level set, voxel size h = L/N for N = 128, 256,
//            512, band |r|/h + 2 voxels on the offset's side, OpenVDB's default 3 on the other),
//            then volumeToMesh at isovalue r, adaptivity 0, quads split into two triangles.
//            1 thread. L/512 is skipped when the L/256 run, scaled by 8 (the band's voxel count
//            grows ~8x per halving of h), predicts more than 120 s or 6 GiB. Then once more at
//            the voxel size of ours' max face error (the issue's "at equal max face-sample
//            error"): L/N' with N' = median(N err_N) / err_ours over the runs at N >= 256,
//            rounded up to a multiple of 8 (OpenVDB's error is about proportional to h, its max
//            noisy in N), within the same limits.
//            Sweep: ours at tolerances 5e-4 and 2.5e-4 L (--sweep-tolerances) on fandisk and
//            armadillo (--sweep-meshes) at r = +1%, each against OpenVDB at its face error
//            (N' from the default tolerance's runs): how both scale with the accuracy asked for.
//   cgal     CGAL::alpha_wrap_3 with alpha = r/5 and offset = r, outward only (an approximate
//            offset: its vertices lie near distance r but it is not built to be one). Its runs
//            are cut after --cgal-cap seconds (150) and reported as a timeout.
// Ours and OpenVDB are also timed on all threads, in a second child without the accuracy
// evaluation, when their 1-thread run took at most 20 s.
//
// Each configuration runs in a fresh child process of this binary (`--one METHOD ...`), so its
// peak memory is its own. A child repeats its run up to --repeats times (a further run only when
// it would end within 30 s of the first run's start, so slow configurations run once) and
// reports the median; then it measures the output's accuracy against the exact signed distance
// to the input (voronoi::NearestQuery, sign method from analyze_defects):
//   vertex error  max |d - r| / L over the output's vertices,
//   face error    max |d - r| / L over 10 samples per face: the 7 points of the barycentric
//                 grid (i, j, k) / 3 that are not corners, and the 3 edge midpoints,
//   normal dev.   angle between each face's normal and the exact offset normal at its centroid
//                 (sign(d) (c - closest) / |c - closest|, the gradient of d): max and 99th
//                 percentile over the faces.
// Outputs with more than --max-faces faces (200k) are evaluated on an evenly strided,
// deterministic subset of that many faces and their vertices. The parent collects the results
// and rewrites the bench_offset section of docs/BENCHMARKS.md.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "allocator.h"
#include "bench/harness.h"
#include "bench/peer_cgal.h"
#include "bench/peer_openvdb.h"
#include "medial/offset.h"
#include "voronoi/defects.h"
#include "voronoi/nearest.h"
#include "voronoi/scene.h"
#include "voronoi/sites.h"

namespace vorotet_bench {
namespace {

using voronoi::Scene;
using voronoi::Vec3;

constexpr double kMiB = 1024.0 * 1024.0;
constexpr double kRepeatWindow = 30.0;    // seconds: no further run past this since the first
constexpr double kVdbMaxSeconds = 120.0;  // skip OpenVDB L/512 past these predictions
constexpr double kVdbMaxBytes = 6.0 * 1024 * kMiB;
constexpr double kMtMaxSeconds = 20.0;  // all-threads runs only after 1-thread runs this fast
constexpr int kChildKill = 1800;  // seconds: `timeout` for any child (a hang, not a measurement)

struct Options {
  // Parent.
  bool quick = false;
  int repeats = 3;
  std::vector<std::string> meshes;
  std::vector<double> distances;  // relative to L, signed
  std::vector<int> voxels;        // N of h = L/N for OpenVDB
  // Tolerance sweep: ours at these tolerances on these meshes at r = +1%, each against OpenVDB
  // at its face error.
  std::vector<double> sweep_tolerances;
  std::vector<std::string> sweep_meshes;
  bool no_publish = false;
  std::string doc;
  // Shared with children.
  std::string data_dir;
  double cgal_cap = 150.0;
  std::size_t max_faces = 200000;
  // Child.
  std::string one;  // method of this child
  std::string mesh;
  double distance = 0.0;    // relative to L
  double tolerance = 1e-3;  // ours: OffsetOptions::tolerance
  int n = 0;                // OpenVDB: h = L / n
  int threads = 1;
  bool no_eval = false;
};

// ------------------------------------------------------------------------------------------
// Inputs and outputs.

// ------------------------------------------------------------------------------------------
// The three methods (OpenVDB and CGAL: apps/bench/peer_*.h). Each times its library calls only
// (not the conversions to and from them) and reads the peak memory right after them, before
// its output is copied into the soup.

/// Ours: medial::offset. On failure, `error` holds the library's message and the soup is empty.
Soup run_ours(const Scene& scene, double r, double tolerance, int threads, Measure& m,
              medial::OffsetStats& stats, std::string& error) {
  medial::OffsetOptions opt;
  opt.threads = threads;
  opt.tolerance = tolerance;
  const Stopwatch w;
  const medial::OffsetResult res = medial::offset(scene, r, opt);
  m = {w.seconds(), peak_rss_bytes()};
  Soup s;
  stats = res.stats;
  if (!res.error.ok()) {
    error = res.error.describe();
    return s;
  }
  const medial::TriMesh& mesh = res.mesh;
  OpenMesh::VPropHandleT<int> exact;
  const bool has_exact = mesh.get_property_handle(exact, "exact");
  std::vector<std::uint32_t> index(mesh.n_vertices());  // OpenMesh index -> soup index
  s.points.reserve(mesh.n_vertices());
  for (const auto v : mesh.vertices()) {
    index[v.idx()] = static_cast<std::uint32_t>(s.points.size());
    const auto& p = mesh.point(v);
    s.points.emplace_back(p[0], p[1], p[2]);
    if (has_exact) s.exact.push_back(mesh.property(exact, v) ? 1 : 0);
  }
  s.triangles.reserve(mesh.n_faces());
  for (const auto f : mesh.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (const auto v : mesh.fv_range(f)) t[k++] = index[v.idx()];
    s.triangles.push_back(t);
  }
  return s;
}

// ------------------------------------------------------------------------------------------
// Accuracy against the exact signed distance.

struct Accuracy {
  std::size_t faces = 0;           // faces evaluated (all, or the strided subset)
  std::size_t degenerate = 0;      // of those, zero-area faces (no normal)
  double vertex_err = 0.0;         // max |d - r| / L over the evaluated faces' vertices
  double exact_vertex_err = -1.0;  // the same over those flagged exact (-1: no flags)
  double face_err = 0.0;           // max |d - r| / L over the face samples
  double normal_max = 0.0;         // degrees
  double normal_p99 = 0.0;         // degrees
  std::size_t flipped = 0;         // faces whose normal deviates by more than 90 degrees
  double needle_share = 0.0;       // share of faces whose smallest angle is under 5 degrees
  double angle_p1 = 0.0;           // 1st percentile of the faces' smallest angle, degrees
};

/// Measures `s` against the offset at signed distance r of the scene that `q` answers for.
Accuracy evaluate(const voronoi::NearestQuery& q, const Soup& s, double r, double L,
                  std::size_t max_faces) {
  Accuracy a;
  const std::size_t F = s.triangles.size();
  a.faces = std::min(F, max_faces);
  if (a.faces == 0) return a;
  // Face i of the evaluation is s.triangles[i * F / a.faces]: all faces, or an even stride.
  auto face = [&](std::size_t i) { return s.triangles[i * F / a.faces]; };
  std::vector<std::uint8_t> used(s.points.size(), 0);
  for (std::size_t i = 0; i < a.faces; ++i) {
    for (std::uint32_t v : face(i)) used[v] = 1;
  }
  auto err = [&](const Vec3& p) { return std::abs(q.nearest(p).signed_distance - r) / L; };

  std::vector<double> vertex_err(s.points.size(), 0.0);
  tbb::parallel_for(std::size_t(0), s.points.size(), [&](std::size_t v) {
    if (used[v]) vertex_err[v] = err(s.points[v]);
  });
  a.vertex_err = *std::max_element(vertex_err.begin(), vertex_err.end());
  if (!s.exact.empty()) {
    a.exact_vertex_err = 0.0;
    for (std::size_t v = 0; v < s.points.size(); ++v) {
      if (s.exact[v]) a.exact_vertex_err = std::max(a.exact_vertex_err, vertex_err[v]);
    }
  }

  std::vector<double> face_err(a.faces, 0.0);
  std::vector<double> angle(a.faces, -1.0);  // -1: degenerate face
  std::vector<double> smallest(a.faces, 0.0);  // the face's smallest angle, degrees
  tbb::parallel_for(std::size_t(0), a.faces, [&](std::size_t i) {
    const auto t = face(i);
    const Vec3 &A = s.points[t[0]], &B = s.points[t[1]], &C = s.points[t[2]];
    double e = 0.0;
    // The barycentric grid (i, j, k) / 3 without its corners: 6 edge points and the centroid.
    for (int bi = 0; bi <= 3; ++bi) {
      for (int bj = 0; bi + bj <= 3; ++bj) {
        const int bk = 3 - bi - bj;
        if (bi == 3 || bj == 3 || bk == 3) continue;
        e = std::max(e, err((bi * A + bj * B + bk * C) / 3.0));
      }
    }
    // Edge midpoints.
    e = std::max({e, err(0.5 * (A + B)), err(0.5 * (B + C)), err(0.5 * (C + A))});
    face_err[i] = e;
    // Shape: the smallest angle (0 for a degenerate face).
    auto corner = [](const Vec3& p, const Vec3& q, const Vec3& w) {
      return std::atan2((q - p).cross(w - p).norm(), (q - p).dot(w - p));
    };
    smallest[i] =
        std::min({corner(A, B, C), corner(B, C, A), corner(C, A, B)}) * 180.0 / std::numbers::pi;
    // Normal deviation at the centroid.
    const Vec3 n = (B - A).cross(C - A);
    const Vec3 c = (A + B + C) / 3.0;
    const voronoi::Nearest nr = q.nearest(c);
    const Vec3 dir = (c - nr.closest) * (nr.signed_distance < 0 ? -1.0 : 1.0);
    if (n.squaredNorm() > 0 && dir.squaredNorm() > 0) {
      angle[i] = std::atan2(n.cross(dir).norm(), n.dot(dir)) * 180.0 / std::numbers::pi;
    }
  });
  a.face_err = *std::max_element(face_err.begin(), face_err.end());
  a.needle_share =
      double(std::count_if(smallest.begin(), smallest.end(), [](double x) { return x < 5.0; })) /
      double(a.faces);
  {
    const std::size_t k = std::size_t(0.01 * double(a.faces));
    std::nth_element(smallest.begin(), smallest.begin() + std::ptrdiff_t(k), smallest.end());
    a.angle_p1 = smallest[k];
  }
  std::vector<double> angles;
  angles.reserve(a.faces);
  for (double x : angle) {
    if (x >= 0) angles.push_back(x);
  }
  a.degenerate = a.faces - angles.size();
  a.flipped =
      std::size_t(std::count_if(angles.begin(), angles.end(), [](double x) { return x > 90; }));
  if (!angles.empty()) {
    a.normal_max = *std::max_element(angles.begin(), angles.end());
    const std::size_t k = std::min(angles.size() - 1, std::size_t(0.99 * double(angles.size())));
    std::nth_element(angles.begin(), angles.begin() + std::ptrdiff_t(k), angles.end());
    a.normal_p99 = angles[k];
  }
  return a;
}

// ------------------------------------------------------------------------------------------
// Child: one configuration, timed, then evaluated.

/// The CGAL child ends itself with exit status 124 (as `timeout` does) when a run passes the cap.
extern "C" void on_cap(int) { _exit(124); }

int run_child(const Options& o) {
  Scene scene;
  if (!load_named_scene("bench_offset", o.data_dir, o.mesh, scene)) return 2;
  std::string error;
  const double L = scene.diagonal();
  const double r = o.distance * L;
  Record rec{{"method", o.one}, {"threads", std::to_string(o.threads)}};
  rec["rss_before"] = std::to_string(peak_rss_bytes());
  std::vector<double> wall;
  std::uint64_t peak = 0;
  Soup soup;
  medial::OffsetStats stats;
  std::uint64_t active_voxels = 0;
  if (o.one == "openvdb") openvdb_initialize();
  if (o.one == "cgal") std::signal(SIGALRM, on_cap);
  {
    // Only the measured runs are limited to o.threads; the evaluation below uses every core.
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              std::size_t(std::max(1, o.threads)));
    Stopwatch window;
    for (int run = 0; run < o.repeats; ++run) {
      if (run > 0 && window.seconds() + wall.back() > kRepeatWindow) break;
      soup = Soup{};  // the previous run's output must not count towards this run's peak
      Measure m;
      if (o.one == "ours") {
        soup = run_ours(scene, r, o.tolerance, o.threads, m, stats, error);
      } else if (o.one == "openvdb") {
        soup = openvdb_offset(scene, r, L / o.n, m, active_voxels);
      } else if (o.one == "cgal") {
        alarm(static_cast<unsigned>(std::ceil(o.cgal_cap)));
        soup = cgal_alpha_wrap(scene, r / 5.0, r, m);  // alpha = r/5, offset = r
        alarm(0);
      } else {
        std::cerr << "bench_offset: unknown method " << o.one << "\n";
        return 2;
      }
      wall.push_back(m.seconds);
      peak = std::max(peak, m.peak_rss);
      std::cerr << "    run " << run + 1 << ": " << num(wall.back(), 4) << " s\n";
      if (!error.empty()) break;
    }
  }
  rec["peak_rss"] = std::to_string(peak);
  rec["seconds"] = num(median(wall));
  rec["runs"] = std::to_string(wall.size());
  rec["triangles"] = std::to_string(soup.triangles.size());
  rec["vertices"] = std::to_string(soup.points.size());
  if (o.one == "openvdb") rec["active_voxels"] = std::to_string(active_voxels);
  if (o.one == "ours") {
    rec["fallback_cells"] = std::to_string(stats.fallback_cells);
    rec["inexact_vertices"] = std::to_string(stats.inexact_vertices);
    rec["rejected"] = std::to_string(stats.rejected);
    rec["triangles_before_simplify"] = std::to_string(stats.triangles_before_simplify);
    rec["seconds_simplify"] = num(stats.seconds_simplify);
  }
  if (!error.empty()) {
    std::cerr << "bench_offset: " << o.mesh << " r=" << o.distance << " L: " << error << "\n";
    rec["error"] = encode_value(error);
  } else if (!o.no_eval && !soup.triangles.empty()) {
    Stopwatch w;
    const voronoi::SiteSet sites(scene);
    const voronoi::NearestQuery q(sites, voronoi::analyze_defects(scene, sites).sign_method);
    const Accuracy a = evaluate(q, soup, r, L, o.max_faces);
    rec["eval_faces"] = std::to_string(a.faces);
    rec["degenerate"] = std::to_string(a.degenerate);
    rec["vertex_err"] = num(a.vertex_err, 3);
    if (a.exact_vertex_err >= 0) rec["exact_vertex_err"] = num(a.exact_vertex_err, 3);
    rec["face_err"] = num(a.face_err, 3);
    rec["normal_max"] = num(a.normal_max, 4);
    rec["normal_p99"] = num(a.normal_p99, 4);
    rec["flipped"] = std::to_string(a.flipped);
    rec["needle_share"] = num(a.needle_share, 3);
    rec["angle_p1"] = num(a.angle_p1, 3);
    std::cerr << "    evaluated in " << num(w.seconds(), 3) << " s\n";
  }
  emit_record(rec);
  return 0;
}

// ------------------------------------------------------------------------------------------
// Parent.

struct Result {
  Record rec;
  std::string state;  // "" measured, "timeout", "failed", "skipped: why", "not run"
};

Result run_config(const Options& o, const std::string& method, const std::string& mesh,
                  double distance, int n, int threads, bool eval, double tolerance = 1e-3) {
  std::ostringstream args;
  args << "--one " << method << " --mesh " << shell_quote(mesh) << " --distance "
       << num(distance, 17) << " --n " << n << " --threads " << threads << " --repeats "
       << o.repeats << " --cgal-cap " << o.cgal_cap << " --max-faces " << o.max_faces << " --data "
       << shell_quote(o.data_dir) << " --tolerance " << num(tolerance, 17)
       << (eval ? "" : " --no-eval");
  std::cerr << "  " << mesh << " r=" << num(100 * distance, 3) << "% " << method
            << (method == "ours" && tolerance != 1e-3 ? " tol=" + num(tolerance, 3) : "")
            << (method == "openvdb" ? " L/" + std::to_string(n) : "") << " threads=" << threads
            << " ... " << std::flush;
  ChildRun run = run_self("bench_offset", args.str(), kChildKill, true);
  print_outcome(run,
                get(run.rec, "seconds") + " s, " + get(run.rec, "triangles") + " triangles (" +
                    num(run.seconds, 3) + " s for the child)",
                "timeout");
  Result res;
  if (run.state == ChildState::kTimeout) res.state = "timeout";
  if (run.state == ChildState::kFailed) res.state = "failed";
  res.rec = std::move(run.rec);
  return res;
}

std::string join_numbers(const std::vector<double>& v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : ", ") + num(x, 3);
  return out;
}
std::string join_words(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

std::string percent(double rel) { return (rel > 0 ? "+" : "") + num(100 * rel, 3) + "%"; }

/// One case: a mesh at one signed relative distance, ours at one tolerance.
struct Case {
  std::string mesh;
  double distance = 0.0;    // relative to L
  double tolerance = 1e-3;  // of ours
  Result ours, ours_mt, cgal;
  std::map<int, Result> vdb, vdb_mt;  // by N
  int matched = 0;                    // the N run to match ours' max face error (0: none)
};

/// "+1%", or "+1%, tol 0.0005" for ours at a tolerance other than the default.
std::string case_label(const Case& c) {
  return percent(c.distance) + (c.tolerance != 1e-3 ? ", tol " + num(c.tolerance, 3) : "");
}

std::string cell(const Result& r, const std::string& key, int digits = 3) {
  if (!r.state.empty()) return r.state.rfind("skipped", 0) == 0 ? "skipped" : r.state;
  if (r.rec.count("error") && key != "seconds") return "error";
  const double v = get_number(r.rec, key);
  return std::isnan(v) ? "—" : num(v, digits);
}

std::string mib(const Result& r) {
  const double b = get_number(r.rec, "peak_rss");
  return r.state.empty() && !std::isnan(b) ? num(b / kMiB, 4) : cell(r, "peak_rss");
}

std::string report(const Options& o, const std::vector<Case>& cases, const std::string& command,
                   const std::vector<std::string>& mesh_info, const std::string& load_start,
                   double total_seconds, const std::vector<std::string>& notes) {
  const int T = available_cpus();
  std::ostringstream md;
  md << "## bench_offset: offset surfaces (`medial::offset`)\n\n";
  md << "- Command (from the repository root, Release build): `" << command << "`\n";
  md << "- Machine: " << machine_description() << "\n";
  md << "- Date: " << today_utc() << "; load average (1 min) at start " << load_start << ", at end "
     << load_average() << "; the whole run took " << num(total_seconds / 60.0, 3) << " min\n";
  md << commit_line();
  md << "- Every configuration runs in a fresh child process. Times are wall-clock medians of up "
        "to "
     << o.repeats << " runs (a further run only when it ends within " << kRepeatWindow
     << " s of the first run's start, so slow configurations run once), on 1 thread (TBB "
        "`global_control`); \""
     << T << "t s\" is the same configuration on " << T
     << " threads (not evaluated again). Peak MiB = ru_maxrss of the 1-thread child after its "
        "runs (input and libraries included, evaluation excluded).\n";
  md << "- Ours: `medial::offset` with default `OffsetOptions` (tolerance 1e-3 L, simplification "
        "with half the tolerance, sharp creases kept); "
        "the time includes building its sites. OpenVDB: `meshToVolume<FloatGrid>` (signed level "
        "set, voxel size h = L/N, band |r|/h + 2 voxels on the offset's side and 3 on the "
        "other, double index-space vertices) + `volumeToMesh(grid, ..., isovalue r, adaptivity "
        "0)`, quads split into 2 triangles; N = 128, 256, 512 and the N' that matches ours' max "
        "face error (N' = median(N err_N) / err_ours over the runs at N >= 256, rounded up to a "
        "multiple of 8: OpenVDB's error is about proportional to h, but its max over faces is "
        "noisy in N, so no single run predicts N' well; marked \"ours' face err\"). CGAL: "
        "`alpha_wrap_3(points, "
        "faces, alpha = r/5, "
        "offset = r)` on the input triangles, outward only (an approximation of the offset, the "
        "peer the issue names), cut after "
     << o.cgal_cap << " s (\"timeout\").\n";
  md << "- Accuracy against the exact signed distance d to the input (`voronoi::NearestQuery`, "
        "sign method of `analyze_defects`): \"vertex err\" = max |d - r| / L over the output's "
        "vertices; \"face err\" = max |d - r| / L over 10 samples per face (the 7 non-corner "
        "points of the barycentric grid (i, j, k)/3 and the 3 edge midpoints); \"normal max / "
        "p99\" = max and 99th percentile over faces of the angle (degrees) between the face "
        "normal and the exact offset normal sign(d) (c - closest) / |c - closest| at the face "
        "centroid c (zero-area faces skipped; notes count the faces deviating by more than 90°); "
        "\"under 5°\" = share of faces whose smallest angle is under 5° (needles and caps, what a "
        "mesher cannot use), \"angle p1\" = 1st percentile of the faces' smallest angle. "
        "Outputs with more than "
     << o.max_faces << " triangles are evaluated on an evenly strided subset of " << o.max_faces
     << " faces and their vertices (column \"evaluated\").\n";
  md << "- Notes of ours: fallback = grid cells with an estimated point or a missed crease, "
        "inexact = vertices not solved exactly (`OffsetStats`), \"vertex err of the exact ones\" "
        "= the vertex error over the vertices the mesh flags \"exact\"; \"error\" = "
        "medial::offset returned an error (message in the notes). \"empty output\": no "
        "triangles (an inward offset deeper than half the part's thickness is empty). \""
     << T << "t s\" shows \"not run\" when the 1-thread run took more than " << kMtMaxSeconds
     << " s.\n";
  if (!o.sweep_tolerances.empty() && !o.sweep_meshes.empty() && o.sweep_meshes[0] != "none") {
    md << "- Tolerance sweep (rows \"tol ...\"): ours at the tolerances "
       << join_numbers(o.sweep_tolerances) << " L on " << join_words(o.sweep_meshes)
       << " at r = +1%, each against OpenVDB at its face error (N' as above, from the default "
          "tolerance's runs). Ours' grid cells grow about as 1/tolerance "
          "(curvature sets the cell size h ~ sqrt(tolerance)), OpenVDB's band voxels as "
          "N^2 to N^3 with N ~ 1/tolerance (the band is |r|/h voxels thick).\n";
  }
  md << "\n";
  md << "Meshes:\n\n| mesh | triangles | L | source |\n|---|---:|---:|---|\n";
  for (const auto& line : mesh_info) md << line << "\n";
  md << "\n";

  md << "### Results\n\n";
  md << "| mesh | r | method | s | " << T
     << "t s | triangles | evaluated | vertex err | face err | normal max ° | normal p99 ° | "
        "under 5° | angle p1 ° | peak MiB | notes |\n";
  md << "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const Case& c : cases) {
    auto row = [&](const std::string& method, const Result& r, const Result& mt, std::string note) {
      if (r.state.empty() && !r.rec.count("error") && get_number(r.rec, "triangles") == 0) {
        note = note.empty() ? "empty output" : "empty output; " + note;
      }
      if (get_number(r.rec, "flipped", 0) > 0) {
        note += (note.empty() ? "" : "; ") + cell(r, "flipped", 9) + " faces > 90°";
      }
      md << "| " << c.mesh << " | " << case_label(c) << " | " << method << " | "
         << cell(r, "seconds") << " | " << cell(mt, "seconds") << " | " << cell(r, "triangles", 9)
         << " | " << cell(r, "eval_faces", 9) << " | " << cell(r, "vertex_err", 2) << " | "
         << cell(r, "face_err", 2) << " | " << cell(r, "normal_max", 3) << " | "
         << cell(r, "normal_p99", 3) << " | " << cell(r, "needle_share", 2) << " | "
         << cell(r, "angle_p1", 2) << " | " << mib(r) << " | " << note << " |\n";
    };
    std::string note;
    if (c.ours.rec.count("error")) {
      note = "error: " + decode_value(c.ours.rec.at("error"));
    } else if (c.ours.state.empty()) {
      note = "fallback " + cell(c.ours, "fallback_cells", 9) + ", inexact " +
             cell(c.ours, "inexact_vertices", 9) + "; vertex err of the exact ones " +
             cell(c.ours, "exact_vertex_err", 2) + "; simplified from " +
             cell(c.ours, "triangles_before_simplify", 9) + " triangles in " +
             cell(c.ours, "seconds_simplify", 3) + " s";
      if (get_number(c.ours.rec, "rejected", 0) > 0) {
        note += ", **rejected " + cell(c.ours, "rejected", 9) + "**";
      }
    }
    row("ours", c.ours, c.ours_mt, note);
    for (const auto& [n, r] : c.vdb) {
      std::string vnote;
      if (r.state.rfind("skipped", 0) == 0) {
        vnote = r.state;
      } else if (r.state.empty()) {
        vnote = cell(r, "active_voxels", 9) + " active voxels";
      }
      if (n == c.matched) vnote += "; voxel size matched to ours' face error";
      row("OpenVDB L/" + std::to_string(n), r, c.vdb_mt.count(n) ? c.vdb_mt.at(n) : Result{},
          vnote);
    }
    Result sequential;  // alpha_wrap_3 runs on one thread
    sequential.state = "—";
    if (c.distance > 0 && c.tolerance == 1e-3) row("CGAL alpha wrap", c.cgal, sequential, "");
  }
  md << "\n";

  md << "### Ours vs OpenVDB\n\n";
  md << "Per case and OpenVDB voxel size: \"time\" = OpenVDB s ÷ ours s (1 thread each; > 1: "
        "ours is faster), \""
     << T << "t time\" the same on " << T
     << " threads, \"triangles\" = ours ÷ OpenVDB, \"vertex err\" and \"face err\" = OpenVDB's "
        "max error ÷ ours (> 1: ours is more accurate).\n\n";
  md << "| mesh | r | OpenVDB h | time | " << T << "t time | triangles | vertex err | face err |\n";
  md << "|---|---:|---|---:|---:|---:|---:|---:|\n";
  for (const Case& c : cases) {
    const Record& a = c.ours.rec;
    const Record& amt = c.ours_mt.rec;
    // No ratios against a missing or empty output of ours.
    std::string ours_missing;
    if (!c.ours.state.empty()) {
      ours_missing = "ours: " + c.ours.state;
    } else if (a.count("error")) {
      ours_missing = "ours: error";
    } else if (get_number(a, "triangles") == 0) {
      ours_missing = "ours: empty output";
    }
    for (const auto& [n, r] : c.vdb) {
      if (!r.state.empty()) continue;
      if (!ours_missing.empty()) {
        md << "| " << c.mesh << " | " << case_label(c) << " | L/" << n << " | " << ours_missing
           << " | — | — | — | — |\n";
        continue;
      }
      const Record empty;
      const Record& vmt = c.vdb_mt.count(n) ? c.vdb_mt.at(n).rec : empty;
      const double ve = get_number(r.rec, "vertex_err"), va = get_number(a, "vertex_err");
      std::string vertex_ratio = "—";
      if (!std::isnan(ve) && va > 0) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.2e×", ve / va);
        vertex_ratio = buf;
      } else if (!std::isnan(ve) && va == 0) {
        vertex_ratio = "∞ (ours 0)";
      }
      md << "| " << c.mesh << " | " << case_label(c) << " | L/" << n
         << (n == c.matched ? " (ours' face err)" : "") << " | "
         << ratio(get_number(r.rec, "seconds"), get_number(a, "seconds")) << " | "
         << ratio(get_number(vmt, "seconds"), get_number(amt, "seconds")) << " | "
         << ratio(get_number(a, "triangles"), get_number(r.rec, "triangles")) << " | "
         << vertex_ratio << " | " << ratio(get_number(r.rec, "face_err"), get_number(a, "face_err"))
         << " |\n";
    }
  }
  md << "\n";
  if (!notes.empty()) {
    md << "Notes:\n\n";
    for (const auto& n : notes) md << "- " << n << "\n";
    md << "\n";
  }
  return md.str();
}

int run_parent(const Options& o, const std::string& command) {
  const std::string load_start = load_average();
  Stopwatch total;
  const int T = available_cpus();
  std::vector<std::string> mesh_info, notes;
  std::vector<Case> cases;
  // The all-threads run of a configuration, made only when its 1-thread run was cheap.
  auto all_threads = [&](const Result& one, auto&& run) {
    Result r;
    const double s = get_number(one.rec, "seconds");
    if (T == 1 || !one.state.empty() || one.rec.count("error")) {
      r.state = "—";
    } else if (!(s <= kMtMaxSeconds)) {
      r.state = "not run";
    } else {
      r = run();
    }
    return r;
  };
  for (const auto& m : o.meshes) {
    Scene scene;
    if (!load_named_scene("bench_offset", o.data_dir, m, scene)) return 2;
    std::string source;
    if (!describe_source("bench_offset", m, scene, source)) return 1;
    mesh_info.push_back("| " + m + " | " + std::to_string(scene.triangles.size()) + " | " +
                        num(scene.diagonal(), 4) + " | " + source + " |");
    std::cerr << m << ":\n";
    // OpenVDB at L/n predicted from its run r at L/from, scaled by (n/from)^3 (the band's voxel
    // count); "" when within the limits, else why it is skipped.
    auto too_costly = [&](const Result& r, int from, int n) -> std::string {
      const double f = std::pow(double(n) / from, 3);
      const double s = f * get_number(r.rec, "seconds");
      const double b = f * (get_number(r.rec, "peak_rss") - get_number(r.rec, "rss_before"));
      if (s <= kVdbMaxSeconds && b <= kVdbMaxBytes) return "";
      return "L/" + std::to_string(from) + " predicts " + num(s, 3) + " s, " +
             num(b / (1024 * kMiB), 3) + " GiB";
    };
    auto run_vdb = [&](Case& c, int n) {
      c.vdb[n] = run_config(o, "openvdb", m, c.distance, n, 1, true);
      c.vdb_mt[n] = all_threads(
          c.vdb[n], [&] { return run_config(o, "openvdb", m, c.distance, n, T, false); });
    };
    // At equal max face error (the terms). OpenVDB's error is about proportional to its
    // voxel size h = L/N, but its max over faces is noisy in N (a few spots, where the sampling
    // phase matters: fandisk -1% had 1.1e-3 L at L/592 and L/688, 4.9e-4 L at L/952), so one run
    // predicts another poorly. N' comes from all evaluated runs at N >= 256 (`runs`: the case's
    // own, or the default tolerance's for the sweep): the median of N err_N, over err_ours,
    // rounded up to a multiple of 8. One run there, within the limits; its error is reported.
    auto match = [&](Case& c, const std::map<int, Result>& runs) {
      const double ours_err = get_number(c.ours.rec, "face_err");
      if (o.quick || !c.ours.state.empty() || !(ours_err > 0)) return;
      std::vector<double> k;
      int finest = 0;
      for (const auto& [n, r] : runs) {
        const double err = get_number(r.rec, "face_err");
        if (n < 256 || !r.state.empty() || !(err > 0)) continue;
        k.push_back(n * err);
        finest = n;
      }
      if (k.empty()) return;
      const int n = 8 * static_cast<int>(std::ceil(median(k) / ours_err / 8.0));
      if (c.vdb.count(n)) {
        c.matched = n;
        return;
      }
      if (const std::string why = too_costly(runs.at(finest), finest, n); !why.empty()) {
        notes.push_back("OpenVDB at ours' face error (L/" + std::to_string(n) + ") skipped for " +
                        m + " at r = " + case_label(c) + ": " + why);
        return;
      }
      c.matched = n;
      run_vdb(c, n);
    };
    for (double d : o.distances) {
      Case c;
      c.mesh = m;
      c.distance = d;
      c.ours = run_config(o, "ours", m, d, 0, 1, true);
      c.ours_mt = all_threads(c.ours, [&] { return run_config(o, "ours", m, d, 0, T, false); });
      for (int n : o.voxels) {
        // L/n with n > 256 only when the L/256 run predicts it within the limits.
        const auto coarse = c.vdb.find(256);
        if (n > 256 && coarse != c.vdb.end() && coarse->second.state.empty()) {
          if (const std::string why = too_costly(coarse->second, 256, n); !why.empty()) {
            c.vdb[n].state = "skipped: " + why;
            notes.push_back("OpenVDB L/" + std::to_string(n) + " skipped for " + m +
                            " at r = " + percent(d) + ": " + c.vdb[n].state.substr(9));
            continue;
          }
        }
        run_vdb(c, n);
      }
      match(c, c.vdb);
      if (d > 0) c.cgal = run_config(o, "cgal", m, d, 0, 1, true);
      cases.push_back(std::move(c));
    }
    // The sweep: ours at finer tolerances at r = +1%, OpenVDB matched from the runs of the
    // default tolerance's case.
    const auto main_case = std::find_if(cases.begin(), cases.end(), [&](const Case& c) {
      return c.mesh == m && c.distance == 0.01 && c.tolerance == 1e-3;
    });
    const bool swept =
        std::find(o.sweep_meshes.begin(), o.sweep_meshes.end(), m) != o.sweep_meshes.end();
    if (swept && main_case != cases.end()) {
      const std::map<int, Result> reference = main_case->vdb;
      for (double tol : o.sweep_tolerances) {
        Case c;
        c.mesh = m;
        c.distance = 0.01;
        c.tolerance = tol;
        c.ours = run_config(o, "ours", m, c.distance, 0, 1, true, tol);
        c.ours_mt = all_threads(
            c.ours, [&] { return run_config(o, "ours", m, c.distance, 0, T, false, tol); });
        match(c, reference);
        cases.push_back(std::move(c));
      }
    }
  }
  if (o.quick) notes.push_back("--quick: a smoke run (r = +5% only, OpenVDB L/128 only).");
  const std::string md = report(o, cases, command, mesh_info, load_start, total.seconds(), notes);
  return publish_section(o.no_publish ? std::string() : o.doc, "bench_offset", md);
}

int bench_main(int argc, char** argv) {
  vorotet_apps::keep_freed_memory();  // for every method run (each --one child runs main)
  Options o;
  o.doc = source_root() + "/docs/BENCHMARKS.md";
  CLI::App app{"bench_offset: medial::offset vs OpenVDB level sets and CGAL alpha wrap"};
  app.add_flag("--quick", o.quick,
               "smoke run: fandisk and bracket at r = +5%, OpenVDB L/128 only, 1 run, no publish");
  add_repeats_option(app, o.repeats);
  add_meshes_option(app, o.meshes, "meshes");
  add_data_option(app, o.data_dir);
  app.add_option("--sweep-tolerances", o.sweep_tolerances,
                 "tolerances of ours' sweep at r = +1% (default 5e-4, 2.5e-4)")
      ->delimiter(',');
  app.add_option("--sweep-meshes", o.sweep_meshes,
                 "meshes of the sweep (default fandisk, armadillo; 'none' for no sweep)")
      ->delimiter(',');
  app.add_flag("--no-publish", o.no_publish, "print the report only (no docs/BENCHMARKS.md)");
  app.add_option("--cgal-cap", o.cgal_cap, "seconds after which an alpha wrap run is cut")
      ->check(CLI::Range(1.0, 86400.0));
  app.add_option("--max-faces", o.max_faces, "faces evaluated per output (an even stride beyond)")
      ->check(CLI::Range(1, 100000000));
  // Internal: one configuration in this process.
  add_child_options(app, o.one, o.mesh, "a method: ours, openvdb, cgal");
  app.add_option("--distance", o.distance, "internal: signed distance of --one, relative to L");
  app.add_option("--n", o.n, "internal: OpenVDB voxel size L/n");
  app.add_option("--tolerance", o.tolerance, "internal: tolerance of ours (relative to L)")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", o.threads, "internal: threads of --one")->check(CLI::Range(1, 256));
  app.add_flag("--no-eval", o.no_eval, "internal: time only, no accuracy evaluation");
  CLI11_PARSE(app, argc, argv);

  if (!o.one.empty()) return run_child(o);
  if (o.quick) {
    if (!app.count("--repeats")) o.repeats = 1;
    if (o.meshes.empty()) o.meshes = {"fandisk", "bracket"};
    o.distances = {0.05};
    o.voxels = {128};
    o.no_publish = true;
    o.sweep_meshes = {"none"};
  }
  if (o.meshes.empty()) o.meshes = {"fandisk", "armadillo", "bracket", "flange"};
  if (o.distances.empty()) o.distances = {0.01, -0.01, 0.05, -0.05};
  if (o.voxels.empty()) o.voxels = {128, 256, 512};
  if (o.sweep_tolerances.empty()) o.sweep_tolerances = {5e-4, 2.5e-4};
  if (o.sweep_meshes.empty()) o.sweep_meshes = {"fandisk", "armadillo"};
  return run_parent(o, command_line(argc, argv));
}

}  // namespace
}  // namespace vorotet_bench

int main(int argc, char** argv) { return vorotet_bench::bench_main(argc, argv); }
