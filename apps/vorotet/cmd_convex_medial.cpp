// vorotet convex-medial FILE -o OUT.ply [--seams SEAMS.ply]: the exact medial axis of a convex
// polytope (docs/convex-medial-axis.md), as a labeled polygon soup plus an optional PLY of seams.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli.h"
#include "medial/convex_medial_axis.h"
#include "voronoi/ply_writer.h"
#include "voronoi/read_scene.h"
#include "voronoi/scene.h"

namespace vorotet_cli {
namespace {

struct ConvexMedialArgs {
  std::string input;
  std::string output;
  std::string seams;
};

std::string stats_json(const std::string& input, const medial::ConvexMedialAxisResult& r,
                       double seconds_read) {
  const medial::ConvexMedialAxisStats& s = r.stats;
  Json j;
  j.begin_object();
  j.value("command", "convex-medial").value("file", input);
  j.value("input_triangles", s.input_triangles)
      .value("facets", s.facets)
      .value("polytope_vertices", s.polytope_vertices)
      .value("polytope_edges", s.polytope_edges)
      .value("sheets", s.sheets)
      .value("seams", s.seams)
      .value("junctions", s.junctions)
      .value("degenerate_junctions", s.degenerate_junctions)
      .value("hull_boundary_simplices", s.hull_boundary_simplices)
      .value("square_root_classes", s.square_root_classes);
  double max_radius = 0.0;
  for (double x : r.radius) max_radius = std::max(max_radius, x);
  j.value("max_radius", max_radius);
  j.begin_object("seconds")
      .value("read", seconds_read)
      .value("check", s.seconds_check)
      .value("hull", s.seconds_hull)
      .value("faces", s.seconds_faces)
      .value("total", s.seconds_total)
      .end_object();
  j.end_object();
  return j.str();
}

int run(const ConvexMedialArgs& args, Global& g) {
  const auto t0 = std::chrono::steady_clock::now();
  Outputs outputs(g);
  if (!outputs.open({{"--output", args.output}, {"--seams", args.seams}})) return g.exit_code;
  const std::vector<std::string> paths{args.input};
  const voronoi::ReadResult rr = voronoi::read_scene(paths);
  if (!rr.error.ok()) return report(rr.error);
  const double seconds_read =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  medial::ConvexMedialAxisOptions options;
  if (show_progress(g)) {
    options.progress = [](double f) {
      std::fprintf(stderr, "\rconvex-medial: %3.0f%%", 100.0 * f);
      if (f >= 1.0) std::fprintf(stderr, "\r                    \r");
      return true;
    };
  }
  medial::ConvexMedialAxisResult r = medial::convex_medial_axis(rr.scene, options);
  if (!r.error.ok()) {
    if (r.error.file.empty()) r.error.file = args.input;
    return report(r.error);
  }
  if (!outputs.write(args.output, [&](const std::string& path) {
        return voronoi::write_ply(path, medial::sheets_to_ply(r));
      })) {
    return g.exit_code;
  }
  if (!args.seams.empty() && !outputs.write(args.seams, [&](const std::string& path) {
        return voronoi::write_ply(path, medial::seams_to_ply(r));
      })) {
    return g.exit_code;
  }
  if (!outputs.write_stats(stats_json(args.input, r, seconds_read)) || !outputs.commit()) {
    return g.exit_code;
  }
  if (!g.quiet) {
    std::fprintf(stderr,
                 "convex-medial: %llu facets, %llu sheets, %llu seams, %llu junction%s "
                 "(%.3f s) -> %s\n",
                 static_cast<unsigned long long>(r.stats.facets),
                 static_cast<unsigned long long>(r.stats.sheets),
                 static_cast<unsigned long long>(r.stats.seams),
                 static_cast<unsigned long long>(r.stats.junctions),
                 r.stats.junctions == 1 ? "" : "s", r.stats.seconds_total, args.output.c_str());
  }
  return kExitOk;
}

}  // namespace

void register_convex_medial(CLI::App& app, Global& g) {
  auto args = std::make_shared<ConvexMedialArgs>();
  CLI::App* sub = app.add_subcommand(
      "convex-medial", "Exact medial axis of a convex polytope (4D convex hull), as PLY");
  sub->add_option("file", args->input, "Closed convex triangle mesh (OFF, OBJ, STL, PLY)")
      ->required();
  sub->add_option("-o,--output", args->output,
                  "Sheets: PLY polygons with facet_a/facet_b per face, radius per vertex")
      ->required();
  sub->add_option("--seams", args->seams,
                  "Seams: PLY edges over the same vertices, with their facets");
  add_global_options(*sub, g);
  sub->callback([args, &g] { g.exit_code = run(*args, g); });
}

}  // namespace vorotet_cli
