// bench_convex_medial: time medial::convex_medial_axis on random convex polytopes of 10, 100 and
// 1000 facets (vorotet_shapes::sphere_polytope: convex hulls of random points on a sphere), one
// thread, median of several runs.
// Rewrites its own section of docs/BENCHMARKS.md (between the bench_convex_medial markers).
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include <CLI/CLI.hpp>

#include "bench/harness.h"
#include "medial/convex_medial_axis.h"
#include "shapes/shapes.h"
#include "voronoi/scene.h"

namespace {

struct Row {
  int target_facets = 0;
  medial::ConvexMedialAxisStats stats;  // of the last run (counts are the same every run)
  std::size_t medial_vertices = 0;
  double total = 0, check = 0, hull = 0, faces = 0;  // medians, seconds
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Benchmark of the exact convex medial axis (4D hull) on random polytopes"};
  std::vector<int> facets{10, 100, 1000};
  int runs = 7;
  std::uint64_t seed = 1;
  std::string doc = vorotet_bench::source_root() + "/docs/BENCHMARKS.md";
  bool no_doc = false;
  app.add_option("--facets", facets, "Facet counts of the random polytopes (even, >= 4)");
  app.add_option("--runs", runs, "Runs per size; the median is reported")
      ->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "Seed of the random points");
  app.add_option("--doc", doc, "Markdown file whose bench_convex_medial section is rewritten");
  app.add_flag("--no-doc", no_doc, "Print the table only; do not touch the markdown file");
  CLI11_PARSE(app, argc, argv);

  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  std::vector<Row> rows;
  for (int f : facets) {
    if (f < 4 || f % 2 != 0) {
      std::fprintf(stderr, "bench_convex_medial: facet counts must be even and >= 4 (got %d)\n", f);
      return 2;
    }
    const voronoi::Scene scene =
        vorotet_shapes::sphere_polytope(f / 2 + 2, seed + static_cast<std::uint64_t>(f));
    Row row;
    row.target_facets = f;
    std::vector<double> total, check, hull, faces;
    for (int r = 0; r < runs; ++r) {
      const medial::ConvexMedialAxisResult res = medial::convex_medial_axis(scene);
      if (!res.error.ok()) {
        std::fprintf(stderr, "bench_convex_medial: %s\n", res.error.describe().c_str());
        return 1;
      }
      total.push_back(res.stats.seconds_total);
      check.push_back(res.stats.seconds_check);
      hull.push_back(res.stats.seconds_hull);
      faces.push_back(res.stats.seconds_faces);
      row.stats = res.stats;
      row.medial_vertices = res.vertices.size();
    }
    row.total = vorotet_bench::median(total);
    row.check = vorotet_bench::median(check);
    row.hull = vorotet_bench::median(hull);
    row.faces = vorotet_bench::median(faces);
    std::fprintf(stderr, "facets %llu: median %.4f s over %d runs\n",
                 static_cast<unsigned long long>(row.stats.facets), row.total, runs);
    rows.push_back(row);
  }

  std::ostringstream md;
  md << "## Exact convex medial axis (`bench_convex_medial`)\n\n";
  md << "`medial::convex_medial_axis` on the convex hull of n random points on the unit sphere "
        "(all triangular facets, 2n - 4 of them), 1 thread, median of "
     << runs
     << " runs per size; the time covers the whole call (exact convexity test and facet "
        "merging, the 4D hull of the dual points, face extraction). Target: 1 s at 1,000 "
        "facets.\n\n";
  md << "- Command: `" << vorotet_bench::command_line(argc, argv) << "`\n";
  md << "- Machine: " << vorotet_bench::machine_description() << "\n";
  md << "- Date: " << vorotet_bench::today_utc() << "\n";
  md << vorotet_bench::commit_line() << "\n";
  md << "| facets | triangles | medial vertices | sheets | seams | junctions | hull simplices | "
        "check [s] | hull [s] | faces [s] | **total [s]** |\n";
  md << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char buf[512];
  for (const Row& r : rows) {
    std::snprintf(buf, sizeof buf,
                  "| %llu | %llu | %zu | %llu | %llu | %llu | %llu | %.4f | %.4f | %.4f | "
                  "**%.4f** |\n",
                  static_cast<unsigned long long>(r.stats.facets),
                  static_cast<unsigned long long>(r.stats.input_triangles), r.medial_vertices,
                  static_cast<unsigned long long>(r.stats.sheets),
                  static_cast<unsigned long long>(r.stats.seams),
                  static_cast<unsigned long long>(r.stats.junctions),
                  static_cast<unsigned long long>(r.stats.hull_boundary_simplices), r.check, r.hull,
                  r.faces, r.total);
    md << buf;
  }
  const std::string table = md.str();
  std::fwrite(table.data(), 1, table.size(), stdout);
  if (!no_doc) {
    const std::string err =
        vorotet_bench::update_markdown_section(doc, "bench_convex_medial", table);
    if (!err.empty()) {
      std::fprintf(stderr, "bench_convex_medial: %s\n", err.c_str());
      return 1;
    }
    std::fprintf(stderr, "updated %s\n", doc.c_str());
  }
  return 0;
}
