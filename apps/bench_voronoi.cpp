// bench_voronoi: the Voronoi diagram of triangles (voronoi::voronoi_diagram: adaptive tet grid
// refined by voronoi_refinement, then polygonize) on the paper's workloads and on CAD-like
// parts. Rewrites the bench_voronoi section of docs/BENCHMARKS.md.
//
// Workloads (docs/voronoi.md, "Paper reproduction", says what each input is):
//   fig6   the paper's Figure 6: three triangles loosely forming a cone, filter faces, a uniform
//          grid of 20 cubes along the longest domain axis (the paper: 20^3 corners), the same
//          grid adaptively refined (depth 12 below it), and the uniform grid with filter all
//          (the paper's figure hides the vertex and edge bisectors; its count may include them).
//   fig7   the paper's Figure 7: two linked triangulated tori (768 triangles each), filter
//          objects (the surface equidistant to the two), adaptive.
//   sec7   the paper's section 7 workload: a 2,032-triangle closed torus (127 x 8 quads), the
//          full diagram (filter all) on a uniform grid with 50 cells across the bbox plus 5 on
//          each side (15 base cubes, depth 6 = two halvings, domain set explicitly), 1 thread
//          (and 2).
//   parts  filter non-incident, adaptive, on CGAL's fandisk (data/cgal/fandisk.off) and the
//          generated bracket and flange (tests/shapes/parts.cpp), with the finest cell L / N for
//          N = 48, 96, 192 (L = longest bbox side): domain = bbox grown by L / 12 on each side,
//          7 base cubes, max_depth 9, 12, 15; 1 and 2 threads.
//
// Every configuration runs in a child process of this binary (`--one ...`), under `timeout`, so
// a run that exceeds --cap seconds is killed and reported as capped (finer resolutions of that
// mesh are then skipped as capped too). A child repeats its run --repeats times (fewer when
// another run would end more than --cap seconds after the first began) and reports the median; it
// also hashes the encoded sheet PLY so the parent can check that 1 and 2 threads give the same
// bytes.
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "shapes/shapes.h"
#include "voronoi/ply_writer.h"
#include "voronoi/polygonize.h"
#include "voronoi/scene.h"
#include "voronoi/sites.h"

namespace vorotet_bench {
namespace {

using voronoi::Scene;
using voronoi::SiteSet;
using voronoi::Vec3;

// ------------------------------------------------------------------------------------------
// Configurations.

struct Options {
  bool quick = false;
  int repeats = 3;
  double cap = 120.0;
  std::vector<std::string> jobs{"fig6", "fig7", "sec7", "parts"};
  std::vector<std::string> meshes;
  std::vector<int> resolutions;
  std::vector<int> threads{1, 2};
  std::string data_dir;
  std::string doc;
  bool no_doc = false;
  std::string write_inputs;
  // Child.
  std::string one;
  std::string mesh;
  int n = 0;
  int child_threads = 1;
};

/// Domain = bbox grown by `cells` finest cells of size (longest bbox side) / n on every side.
Eigen::AlignedBox3d grown_bbox(const Scene& s, int n, double cells) {
  Eigen::AlignedBox3d b = s.bbox();
  const double h = (b.max() - b.min()).maxCoeff() / n;
  b.min() -= Vec3::Constant(cells * h);
  b.max() += Vec3::Constant(cells * h);
  return b;
}

/// Scene and options of one configuration; false (with `error`) when unknown or unreadable.
bool configure(const Options& o, const std::string& job, const std::string& mesh, int n,
               Scene& scene, voronoi::VoronoiOptions& v, std::string& error) {
  v = voronoi::VoronoiOptions{};
  if (job == "fig6u" || job == "fig6a" || job == "fig6all") {
    scene = vorotet_shapes::cone3();
    v.filter = job == "fig6all" ? voronoi::VoronoiFilter::kAll : voronoi::VoronoiFilter::kFaces;
    v.margin = 0.05;
    v.resolution = 20;
    v.uniform = job != "fig6a";
    v.max_depth = v.uniform ? 0 : 12;
    return true;
  }
  if (job == "fig7") {
    scene = vorotet_shapes::linked_tori();
    v.filter = voronoi::VoronoiFilter::kObjects;
    v.margin = 0.05;
    v.resolution = 20;
    v.max_depth = 9;
    return true;
  }
  if (job == "sec7") {
    scene = vorotet_shapes::torus2032();
    v.filter = voronoi::VoronoiFilter::kAll;
    v.uniform = true;
    v.resolution = 15;  // 15 base cubes of 4 finest cells = 60 = 50 + 2 * 5
    v.max_depth = 6;    // two halvings
    v.domain = grown_bbox(scene, 50, 5.0);
    return true;
  }
  if (job == "parts") {
    if (!load_named_scene("bench_voronoi", o.data_dir, mesh, scene)) {
      error = "cannot read " + mesh;
      return false;
    }
    int C = 0;  // halvings below the base cubes: 6 * 2^C = n
    while (6 * (1 << C) < n) ++C;
    if (6 * (1 << C) != n) {
      error = "parts: N must be 6 * 2^k (48, 96, 192, ...), got " + std::to_string(n);
      return false;
    }
    v.filter = voronoi::VoronoiFilter::kNonIncident;
    v.domain = grown_bbox(scene, 12, 1.0);  // (7/6) L long: 7 base cubes of L/6
    v.resolution = 7;
    v.max_depth = 3 * C;
    return true;
  }
  error = "unknown job " + job;
  return false;
}

// ------------------------------------------------------------------------------------------
// Child: one configuration, repeated.

/// Side of the finest cubes the options allow: domain longest side / (resolution 2^(depth/3)).
double finest_cell(const Scene& s, const voronoi::VoronoiOptions& v) {
  Eigen::AlignedBox3d box = v.domain;
  if (box.isEmpty()) {
    box = s.bbox();
    box.min() -= Vec3::Constant(v.margin * s.diagonal());
    box.max() += Vec3::Constant(v.margin * s.diagonal());
  }
  return (box.max() - box.min()).maxCoeff() / v.resolution / std::ldexp(1.0, v.max_depth / 3);
}

int run_child(const Options& o) {
  Scene scene;
  voronoi::VoronoiOptions v;
  std::string error;
  if (!configure(o, o.one, o.mesh, o.n, scene, v, error)) {
    std::cerr << "bench_voronoi: " << error << "\n";
    return 2;
  }
  const SiteSet sites(scene);
  v.polygonize.threads = o.child_threads;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            std::size_t(o.child_threads));
  std::vector<double> total, grid, extract;
  voronoi::PolygonizeStats stats;
  voronoi::VoronoiSurface surface;
  Stopwatch budget;
  for (int r = 0; r < o.repeats; ++r) {
    // Another run only when it should end within --cap seconds of the first run's start.
    if (r > 0 && budget.seconds() + total.back() > o.cap) break;
    surface = voronoi::VoronoiSurface{};  // release the previous run's output first
    Stopwatch w;
    voronoi::VoronoiResult result = voronoi::voronoi_diagram(sites, v);
    if (!result.error.ok()) {
      std::fprintf(stderr, "bench_voronoi: %s\n", result.error.describe().c_str());
      return 1;
    }
    surface = std::move(result.surface);
    stats = result.stats;
    total.push_back(w.seconds());
    grid.push_back(stats.seconds_grid);
    extract.push_back(stats.seconds_extract);
  }
  std::string bytes;
  const voronoi::Error e = voronoi::encode_ply(voronoi::sheets_to_ply(surface, sites), bytes);
  if (!e.ok()) {
    std::cerr << "bench_voronoi: sheets_to_ply gave an invalid soup: " << e.describe() << "\n";
    return 1;
  }
  std::size_t not_exact = 0;
  for (const auto& p : surface.points) not_exact += !p.exact;
  std::size_t fallback_triangles = 0;
  for (const auto& t : surface.triangles) fallback_triangles += t.fallback;
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016zx", std::hash<std::string>{}(bytes));
  Record rec{{"input_triangles", std::to_string(scene.triangles.size())},
             {"sites", std::to_string(sites.size())},
             {"runs", std::to_string(total.size())},
             {"seconds", num(median(total))},
             {"seconds_grid", num(median(grid))},
             {"seconds_extract", num(median(extract))},
             {"cells", std::to_string(stats.cells)},
             {"leaves", std::to_string(stats.leaves)},
             {"surface_cells", std::to_string(stats.surface_cells)},
             {"canonical_cells", std::to_string(stats.canonical_cells)},
             {"fallback_cells", std::to_string(stats.fallback_cells)},
             {"complex_cells", std::to_string(stats.complex_cells)},
             {"patched_cells", std::to_string(stats.patched_cells)},
             {"failed_face_solves", std::to_string(stats.failed_face_solves)},
             {"failed_cell_solves", std::to_string(stats.failed_cell_solves)},
             {"triangles", std::to_string(stats.triangles)},
             {"fallback_triangles", std::to_string(fallback_triangles)},
             {"segments", std::to_string(stats.segments)},
             {"vertices", std::to_string(stats.vertices)},
             {"points", std::to_string(surface.points.size())},
             {"points_not_exact", std::to_string(not_exact)},
             {"finest_cell", num(finest_cell(scene, v))},
             {"peak_rss", std::to_string(peak_rss_bytes())},
             {"ply_hash", hash}};
  emit_record(rec);
  return 0;
}

// ------------------------------------------------------------------------------------------
// Parent.

struct Result {
  Record rec;
  bool capped = false;
  bool failed = false;
};

Result run_config(const Options& o, const std::string& job, const std::string& mesh, int n,
                  int threads) {
  std::ostringstream args;
  args << "--one " << job << " --mesh " << shell_quote(mesh.empty() ? "-" : mesh) << " --n " << n
       << " --child-threads " << threads << " --repeats " << o.repeats << " --cap " << o.cap
       << " --data " << shell_quote(o.data_dir);
  std::cerr << "  " << job << (mesh.empty() ? "" : " " + mesh)
            << (n ? " N=" + std::to_string(n) : "") << " threads=" << threads << " ... "
            << std::flush;
  // The child stops repeating after --cap seconds; `timeout` kills one run longer than that.
  // One run may take --cap seconds; the rest (sites, PLY encoding) gets 30 s more.
  ChildRun run = run_self("bench_voronoi", args.str(), int(std::ceil(o.cap)) + 30);
  print_outcome(run,
                get(run.rec, "seconds") + " s median of " + get(run.rec, "runs") + " runs (" +
                    num(run.seconds, 3) + " s for the child process)",
                "capped at " + num(o.cap) + " s");
  Result res;
  res.capped = run.state == ChildState::kTimeout;
  res.failed = run.state == ChildState::kFailed;
  res.rec = std::move(run.rec);
  return res;
}

std::string cell(const Result& r, const std::string& key, int digits = 3) {
  if (r.capped) return "> cap";
  if (r.failed) return "failed";
  const double v = get_number(r.rec, key);
  return std::isnan(v) ? "—" : num(v, digits);
}

std::string report(const Options& o, std::map<std::string, Result>& R, const std::string& command,
                   const std::vector<std::string>& mesh_info, const std::string& load_start) {
  auto key = [](const std::string& job, const std::string& mesh, int n, int t) {
    return job + "|" + mesh + "|" + std::to_string(n) + "|" + std::to_string(t);
  };
  auto at = [&](const std::string& job, const std::string& mesh, int n, int t) -> Result& {
    return R[key(job, mesh, n, t)];
  };
  auto want = [&](const std::string& j) {
    return std::find(o.jobs.begin(), o.jobs.end(), j) != o.jobs.end();
  };
  auto same = [&](const Result& a, const Result& b) {
    if (a.rec.empty() || b.rec.empty()) return std::string("—");
    return std::string(a.rec.at("ply_hash") == b.rec.at("ply_hash") ? "yes" : "**NO**");
  };
  std::ostringstream md;
  md << "## bench_voronoi: Voronoi diagram of triangles (`voronoi::voronoi_diagram`)\n\n";
  md << "Produced by `" << command << "` on " << today_utc()
     << " (machine: " << machine_description() << "; load average " << load_start << " before, "
     << load_average() << " after). Times are wall-clock medians "
     << "of up to " << o.repeats << " runs (fewer when they would take more than " << o.cap
     << " s together; a run longer than that is killed and shown as \"> cap\", and the "
        "finer resolutions of that mesh are skipped), grid + "
        "extraction, sites built beforehand. \"same bytes\": the sheet PLY of 2 threads equals "
        "that of 1 thread byte for byte. Inputs and settings: docs/voronoi.md.\n\n";
  md << commit_line() << "\n";
  const int t1 = o.threads.front();
  const int t2 = o.threads.back();

  if (want("sec7")) {
    const Result& a = at("sec7", "", 0, t1);
    const Result& b = at("sec7", "", 0, t2);
    md << "### Paper section 7 workload: 2,032-triangle torus, full diagram, uniform grid\n\n";
    md << "Closed torus of 127 x 8 quads (R = 1, r = 0.35), filter `all`, uniform grid of 50 "
          "cells across the bbox plus 5 on each side (15 base cubes, depth 6, domain set "
          "explicitly: 60 x 60 x 24 cubes of 6 Kuhn tetrahedra).\n\n";
    md << "| | input triangles | cells | leaves | surface cells | fallback cells | triangles | "
          "segments | vertices | seconds, "
       << t1 << " thread | grid s | extract s | seconds, " << t2 << " threads | same bytes |\n";
    md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
    md << "| ours | " << cell(a, "input_triangles", 9) << " | " << cell(a, "cells", 9) << " | "
       << cell(a, "leaves", 9) << " | " << cell(a, "surface_cells", 9) << " | "
       << cell(a, "fallback_cells", 9) << " | " << cell(a, "triangles", 9) << " | "
       << cell(a, "segments", 9) << " | " << cell(a, "vertices", 9) << " | " << cell(a, "seconds")
       << " | " << cell(a, "seconds_grid") << " | " << cell(a, "seconds_extract") << " | "
       << cell(b, "seconds") << " | " << same(a, b) << " |\n";
    md << "| paper (SGI Indy, 133 MHz R4600) | 2,032 | 189,546 traversed | — | — | — | 333,801 | "
          "— | — | 114 (1.9 min) | — | — | — | — |\n\n";
    const double s = get_number(a.rec, "seconds");
    md << "Target: 0.25 s on 1 thread — "
       << (std::isnan(s) ? std::string("not measured")
                         : (s <= 0.25 ? "met (" : "missed by " + num(s / 0.25, 3) + "× (") +
                               num(s, 3) + " s)")
       << ".\n\n";
  }

  if (want("fig6") || want("fig7")) {
    md << "### Paper figures 6 and 7\n\n";
    md << "| workload | filter | grid | cells | leaves | surface cells | canonical | fallback "
          "cells | triangles | segments | vertices | seconds, "
       << t1 << " thread | paper |\n";
    md << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
    auto row = [&](const std::string& name, const std::string& filter, const std::string& grid,
                   const Result& r, const std::string& paper) {
      md << "| " << name << " | " << filter << " | " << grid << " | " << cell(r, "cells", 9)
         << " | " << cell(r, "leaves", 9) << " | " << cell(r, "surface_cells", 9) << " | "
         << cell(r, "canonical_cells", 9) << " | " << cell(r, "fallback_cells", 9) << " | "
         << cell(r, "triangles", 9) << " | " << cell(r, "segments", 9) << " | "
         << cell(r, "vertices", 9) << " | " << cell(r, "seconds") << " | " << paper << " |\n";
    };
    if (want("fig6")) {
      row("Fig. 6: three triangles (cone)", "faces", "uniform, 20 cubes, depth 0",
          at("fig6u", "", 0, t1), "7,633 triangles in 20,334 cells, 9.1 s");
      row("Fig. 6: three triangles (cone)", "faces", "adaptive, 20 cubes, depth 12",
          at("fig6a", "", 0, t1), "—");
      row("Fig. 6: three triangles (cone)", "all", "uniform, 20 cubes, depth 0",
          at("fig6all", "", 0, t1), "(the paper's count likely includes these: 7,633)");
    }
    if (want("fig7")) {
      row("Fig. 7: two linked tori (2 x 768)", "objects", "adaptive, 20 cubes, depth 9",
          at("fig7", "", 0, t1), "no counts given");
    }
    md << "\n";
  }

  if (want("parts")) {
    md << "### Non-incident diagram of CAD-like parts (adaptive)\n\n";
    md << "| mesh | triangles | sites | source |\n|---|---:|---:|---|\n";
    for (const auto& line : mesh_info) md << line << "\n";
    md << "\nFinest cell L / N (L = longest bbox side): domain = bbox grown by L / 12 per side, 7 "
          "base cubes, max_depth 9, 12, 15 for N = 48, 96, 192.\n\n";
    md << "| mesh | N | cells | leaves | surface cells | fallback cells | failed face / cell "
          "solves | triangles | segments | vertices | "
       << t1 << " thread s | grid s | extract s | " << t2
       << " threads s | speedup | same bytes | peak MiB |\n";
    md << "|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n";
    for (const auto& m : o.meshes) {
      for (int n : o.resolutions) {
        const Result& a = at("parts", m, n, t1);
        const Result& b = at("parts", m, n, t2);
        const Result& c = a.rec.empty() ? b : a;
        md << "| " << m << " | " << n << " | " << cell(c, "cells", 9) << " | "
           << cell(c, "leaves", 9) << " | " << cell(c, "surface_cells", 9) << " | "
           << cell(c, "fallback_cells", 9) << " | " << cell(c, "failed_face_solves", 9) << " / "
           << cell(c, "failed_cell_solves", 9) << " | " << cell(c, "triangles", 9) << " | "
           << cell(c, "segments", 9) << " | " << cell(c, "vertices", 9) << " | "
           << cell(a, "seconds") << " | " << cell(a, "seconds_grid") << " | "
           << cell(a, "seconds_extract") << " | " << cell(b, "seconds") << " | "
           << ratio(get_number(a.rec, "seconds"), get_number(b.rec, "seconds")) << " | "
           << same(a, b) << " | "
           << (c.rec.empty() ? std::string("—")
                             : num(get_number(c.rec, "peak_rss") / (1024.0 * 1024.0), 4))
           << " |\n";
      }
    }
    md << "\n";
    // Growth between consecutive resolutions (both measured on t1 threads).
    if (o.resolutions.size() >= 2) {
      md << "Growth between consecutive resolutions (" << t1
         << " thread): a surface-bound cost grows like the output triangles (about 4× per "
            "halving of the cell); a volume-bound one like 8×.\n\n";
      md << "| mesh | N → 2N | time ratio | triangles ratio | cells ratio | fallback cells ratio "
            "|\n";
      md << "|---|---|---:|---:|---:|---:|\n";
      for (const auto& m : o.meshes) {
        for (std::size_t i = 0; i + 1 < o.resolutions.size(); ++i) {
          const int lo = o.resolutions[i], hi = o.resolutions[i + 1];
          const Result& a = at("parts", m, lo, t1);
          const Result& b = at("parts", m, hi, t1);
          md << "| " << m << " | " << lo << " → " << hi << " | "
             << (b.capped ? std::string("> cap")
                          : ratio(get_number(b.rec, "seconds"), get_number(a.rec, "seconds")))
             << " | " << ratio(get_number(b.rec, "triangles"), get_number(a.rec, "triangles"))
             << " | " << ratio(get_number(b.rec, "cells"), get_number(a.rec, "cells")) << " | "
             << ratio(get_number(b.rec, "fallback_cells"), get_number(a.rec, "fallback_cells"))
             << " |\n";
        }
      }
      md << "\n";
    }
  }
  return md.str();
}

int run_parent(Options& o, const std::string& command) {
  const std::string load_start = load_average();
  std::map<std::string, Result> R;
  auto want = [&](const std::string& j) {
    return std::find(o.jobs.begin(), o.jobs.end(), j) != o.jobs.end();
  };
  auto run = [&](const std::string& job, const std::string& mesh, int n, int t) {
    R[job + "|" + mesh + "|" + std::to_string(n) + "|" + std::to_string(t)] =
        run_config(o, job, mesh, n, t);
    return R[job + "|" + mesh + "|" + std::to_string(n) + "|" + std::to_string(t)];
  };
  const int t1 = o.threads.front(), t2 = o.threads.back();
  if (want("sec7")) {
    std::cerr << "section 7:\n";
    run("sec7", "", 0, t1);
    if (t2 != t1) run("sec7", "", 0, t2);
  }
  if (want("fig6")) {
    std::cerr << "figure 6:\n";
    run("fig6u", "", 0, t1);
    run("fig6a", "", 0, t1);
    run("fig6all", "", 0, t1);
  }
  if (want("fig7")) {
    std::cerr << "figure 7:\n";
    run("fig7", "", 0, t1);
  }
  std::vector<std::string> mesh_info;
  if (want("parts")) {
    for (const auto& m : o.meshes) {
      Scene scene;
      if (!load_named_scene("bench_voronoi", o.data_dir, m, scene)) return 2;
      const SiteSet sites(scene);
      mesh_info.push_back("| " + m + " | " + std::to_string(scene.triangles.size()) + " | " +
                          std::to_string(sites.size()) + " | " + source_of(m) + " |");
      std::cerr << m << ":\n";
      bool capped = false;  // a finer N than a capped one would be capped too
      for (int n : o.resolutions) {
        for (int t : o.threads) {
          if (capped) {
            Result r;
            r.capped = true;
            R["parts|" + m + "|" + std::to_string(n) + "|" + std::to_string(t)] = r;
            continue;
          }
          if (run("parts", m, n, t).capped && t == t1) capped = true;
        }
      }
    }
  }
  const std::string md = report(o, R, command, mesh_info, load_start);
  return publish_section(o.no_doc ? std::string() : o.doc, "bench_voronoi", md);
}

int bench_main(int argc, char** argv) {
  Options o;
  CLI::App app{"bench_voronoi: Voronoi diagrams of triangles on the paper's workloads and parts"};
  app.add_flag("--quick", o.quick,
               "smoke run: section 7 and figure 6 only, bracket at N = 48, 1 run, no doc");
  add_repeats_option(app, o.repeats);
  app.add_option("--cap", o.cap, "seconds per configuration before it is cut (default 120)")
      ->check(CLI::Range(1.0, 86400.0));
  app.add_option("--jobs", o.jobs, "which workloads: fig6, fig7, sec7, parts")->delimiter(',');
  add_meshes_option(app, o.meshes, "parts");
  app.add_option("--resolutions", o.resolutions, "parts: N = 6 * 2^k (48, 96, 192, ...)")
      ->delimiter(',');
  app.add_option("--threads", o.threads, "thread counts (first and last are compared)")
      ->delimiter(',')
      ->check(CLI::Range(1, 256));
  add_data_option(app, o.data_dir);
  add_doc_options(app, o.doc, o.no_doc, "bench_voronoi");
  app.add_option("--write-inputs", o.write_inputs,
                 "write the generated inputs (cone3, torus2032, torus_a, torus_b, bracket, "
                 "flange) as OFF files into this directory and exit");
  // Internal: one configuration in this process.
  add_child_options(app, o.one, o.mesh, "fig6u, fig6a, fig6all, fig7, sec7, parts");
  app.add_option("--n", o.n, "internal: N of --one parts");
  app.add_option("--child-threads", o.child_threads, "internal: threads of --one");
  CLI11_PARSE(app, argc, argv);

  if (!o.write_inputs.empty()) {
    const Scene tori = vorotet_shapes::linked_tori();
    if (!write_inputs("bench_voronoi", o.write_inputs,
                      {{"cone3", vorotet_shapes::cone3(), 0},
                       {"torus2032", vorotet_shapes::torus2032(), 0},
                       {"torus_a", tori, 0},
                       {"torus_b", tori, 1},
                       {"bracket", vorotet_shapes::bracket(), 0},
                       {"flange", vorotet_shapes::flange(), 0}})) {
      return 1;
    }
    {  // The section 7 domain, for `vorotet voronoi --domain $(cat DIR/torus2032.domain)`.
      voronoi::VoronoiOptions v;
      Scene scene;
      std::string error;
      configure(o, "sec7", "", 0, scene, v, error);
      std::ofstream out(o.write_inputs + "/torus2032.domain");
      out.precision(17);
      out << v.domain.min().x() << " " << v.domain.min().y() << " " << v.domain.min().z() << " "
          << v.domain.max().x() << " " << v.domain.max().y() << " " << v.domain.max().z() << "\n";
      std::cerr << o.write_inputs << "/torus2032.domain: the section 7 domain (bbox + 5 cells of "
                << "bbox / 50 per side)\n";
    }
    const std::string bad = vorotet_shapes::check_solid(vorotet_shapes::torus2032());
    std::cerr << "torus2032: "
              << (bad.empty() ? "closed, manifold, oriented, no "
                                "self-intersections"
                              : "INVALID: " + bad)
              << "\n";
    return bad.empty() ? 0 : 1;
  }
  if (!o.one.empty()) {
    if (o.mesh == "-") o.mesh.clear();
    return run_child(o);
  }
  if (o.quick) {
    if (!app.count("--repeats")) o.repeats = 1;
    if (!app.count("--jobs")) o.jobs = {"sec7", "fig6", "parts"};
    if (o.meshes.empty()) o.meshes = {"bracket"};
    if (o.resolutions.empty()) o.resolutions = {48};
  }
  if (o.meshes.empty()) o.meshes = {"fandisk", "bracket", "flange"};
  if (o.resolutions.empty()) o.resolutions = {48, 96, 192};
  std::sort(o.resolutions.begin(), o.resolutions.end());
  if (o.doc.empty() && !o.quick) o.doc = source_root() + "/docs/BENCHMARKS.md";
  return run_parent(o, command_line(argc, argv));
}

}  // namespace
}  // namespace vorotet_bench

int main(int argc, char** argv) { return vorotet_bench::bench_main(argc, argv); }
