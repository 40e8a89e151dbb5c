// vorotet voronoi FILE... [--filter all|faces|non-incident|medial|objects] [--resolution N]
//                [--max-depth D] [--margin M | --domain X0 Y0 Z0 X1 Y1 Z1] [--uniform]
//                [--threads T] -o OUT.ply
//                [--edges EDGES.ply]: the Voronoi diagram of the scene's sites (vertices, edges,
// faces) polygonized on the adaptive tetrahedral grid (docs/voronoi.md), as a labeled binary PLY
// soup of bisector sheets plus an optional PLY of Voronoi edges and vertices.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli.h"
#include "scene_loading.h"
#include "voronoi/defects.h"
#include "voronoi/polygonize.h"

namespace vorotet_cli {
namespace {

struct VoronoiArgs {
  SceneInput input;
  std::string filter = "all";
  voronoi::VoronoiOptions options;  // the library's defaults; the flags below set its fields
  std::vector<double> domain;       // xmin ymin zmin xmax ymax zmax, or empty
  std::string output;
  std::string edges;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The --domain box, or an empty box.
Eigen::AlignedBox3d domain_of(const VoronoiArgs& a) {
  if (a.domain.size() != 6) return {};
  return Eigen::AlignedBox3d(Eigen::Vector3d(a.domain[0], a.domain[1], a.domain[2]),
                             Eigen::Vector3d(a.domain[3], a.domain[4], a.domain[5]));
}

std::string stats_json(const VoronoiArgs& a, const voronoi::Scene& scene,
                       const voronoi::SiteSet& sites, const voronoi::VoronoiSurface& surface,
                       const voronoi::PolygonizeStats& s, double seconds_read, double seconds_write,
                       double seconds_total, std::optional<bool> closed, int max_depth) {
  Json j;
  j.begin_object();
  j.value("command", "voronoi");
  j.begin_array("files");
  for (const auto& f : a.input.files) j.value("", f);
  j.end_array();
  j.value("filter", a.filter)
      .value("resolution", a.options.resolution)
      .value("max_depth", max_depth)
      .value("max_depth_asked", a.options.max_depth)
      .value("tolerance", a.options.tolerance)
      .value("margin", a.options.margin);
  if (!a.domain.empty()) {
    j.begin_array("domain");
    for (double x : a.domain) j.value("", x);
    j.end_array();
  }
  j.value("uniform", a.options.uniform)
      .value("threads", a.options.polygonize.threads)
      .value("merge_planar_sheets", a.options.polygonize.merge_planar_sheets);
  if (closed) j.value("closed", *closed);
  j.value("input_triangles", scene.triangles.size())
      .value("sites", sites.size())
      .value("cells", s.cells)
      .value("leaves", s.leaves)
      .value("surface_cells", s.surface_cells)
      .value("canonical_cells", s.canonical_cells)
      .value("fallback_cells", s.fallback_cells)
      .value("complex_cells", s.complex_cells)
      .value("patched_cells", s.patched_cells)
      .value("failed_face_solves", s.failed_face_solves)
      .value("failed_cell_solves", s.failed_cell_solves)
      .value("points", surface.points.size())
      .value("triangles", s.triangles)
      .value("grid_triangles", s.grid_triangles)
      .value("planar_sheets", s.planar_sheets)
      .value("segments", s.segments)
      .value("vertices", s.vertices);
  j.begin_object("seconds")
      .value("read", seconds_read)
      .value("grid", s.seconds_grid)
      .value("extract", s.seconds_extract)
      .value("write", seconds_write)
      .value("total", seconds_total)
      .end_object();
  j.end_object();
  return j.str();
}

void run(VoronoiArgs& a, Global& g) {
  const auto t_start = Clock::now();
  const std::optional<voronoi::VoronoiFilter> filter = voronoi::parse_voronoi_filter(a.filter);
  if (!filter) {
    g.exit_code = report(usage("unknown --filter '" + a.filter +
                               "': use all, faces, non-incident, medial or objects"));
    return;
  }
  if (!a.domain.empty()) {
    bool ok = a.domain.size() == 6;
    for (double x : a.domain) ok = ok && std::isfinite(x);
    // A finite extent too: -1e308 .. 1e308 overflows to inf (and crashed the grid).
    for (int k = 0; ok && k < 3; ++k) {
      ok = a.domain[k] < a.domain[k + 3] && std::isfinite(a.domain[k + 3] - a.domain[k]);
    }
    if (!ok) {
      g.exit_code =
          report(usage("--domain wants six finite numbers XMIN YMIN ZMIN XMAX YMAX ZMAX "
                       "with each min < max and a finite max - min"));
      return;
    }
  }
  voronoi::VoronoiOptions opt = a.options;
  opt.filter = *filter;
  opt.domain = domain_of(a);
  // The library checks its options; asked before the input is read, so a typo costs no load.
  if (const voronoi::Error e = voronoi::check_options(opt); !e.ok()) {
    g.exit_code = report(e);
    return;
  }
  // Fail before the (possibly long) computation when an output cannot be written.
  Outputs outputs(g);
  if (!outputs.open({{"--output", a.output}, {"--edges", a.edges}})) return;

  auto rr = load_scene(a.input, g);
  if (!rr) return;
  const double seconds_read = since(t_start);
  const voronoi::Scene& scene = rr->scene;
  const voronoi::SiteSet sites(scene);

  // The grid voronoi_diagram builds, for the budget and the depth it refines to.
  const voronoi::GridLayout layout = voronoi::grid_layout(sites, voronoi::grid_options(opt));
  if (!grid_fits(layout, opt.uniform, "voronoi", opt.max_depth, g)) return;
  // Refinement stops at the budget too (an error, never an OOM kill).
  opt.max_cells = static_cast<std::uint64_t>(memory_budget(g) / kBytesPerCell);

  std::optional<bool> closed;
  if (*filter == voronoi::VoronoiFilter::kMedial) {
    voronoi::DefectOptions dopt;
    dopt.check_self_intersections = false;  // only closedness is reported here
    const voronoi::DefectReport d = voronoi::analyze_defects(scene, sites, dopt);
    closed = d.scene.closed();
    if (!d.scene.closed()) {
      std::string names;
      for (const auto& f : a.input.files) names += (names.empty() ? "" : ", ") + f;
      std::fprintf(stderr,
                   "vorotet voronoi: warning: %s: not closed (%llu boundary edges, %llu "
                   "non-manifold edges); the medial filter takes 'inside' as generalized winding "
                   "number >= 1/2, which is only a guess near the holes\n",
                   names.c_str(), static_cast<unsigned long long>(d.scene.boundary_edges),
                   static_cast<unsigned long long>(d.scene.non_manifold_edges));
    }
  }
  // voronoi_diagram builds the medial filter's inside test itself (the certified generalized
  // winding number of the face sites, voronoi/winding_number.h); its time is in seconds.grid.
  const voronoi::VoronoiResult result = voronoi::voronoi_diagram(sites, opt);
  if (!result.error.ok()) {
    g.exit_code = report(result.error);
    return;
  }
  const voronoi::VoronoiSurface& surface = result.surface;
  const voronoi::PolygonizeStats& stats = result.stats;

  const auto t_write = Clock::now();
  if (!outputs.write(a.output, [&](const std::string& path) {
        return voronoi::write_ply(path, voronoi::sheets_to_ply(surface, sites));
      })) {
    return;
  }
  if (!a.edges.empty() && !outputs.write(a.edges, [&](const std::string& path) {
        return voronoi::write_ply(path, voronoi::edges_to_ply(surface, sites));
      })) {
    return;
  }
  const double seconds_write = since(t_write);
  const double seconds_total = since(t_start);
  if (!outputs.write_stats(stats_json(a, scene, sites, surface, stats, seconds_read, seconds_write,
                                      seconds_total, closed, layout.max_depth)) ||
      !outputs.commit()) {
    return;
  }
  if (!g.quiet) {
    std::fprintf(stderr,
                 "vorotet voronoi: %s, %llu cells (%llu leaves, %llu fallback): %llu triangles, "
                 "%llu Voronoi-edge segments, %llu Voronoi vertices -> %s%s%s in %.3f s\n",
                 a.filter.c_str(), static_cast<unsigned long long>(stats.cells),
                 static_cast<unsigned long long>(stats.leaves),
                 static_cast<unsigned long long>(stats.fallback_cells),
                 static_cast<unsigned long long>(stats.triangles),
                 static_cast<unsigned long long>(stats.segments),
                 static_cast<unsigned long long>(stats.vertices), a.output.c_str(),
                 a.edges.empty() ? "" : " and ", a.edges.c_str(), seconds_total);
  }
}

}  // namespace

void register_voronoi(CLI::App& app, Global& g) {
  auto args = std::make_shared<VoronoiArgs>();
  CLI::App* sub = app.add_subcommand(
      "voronoi", "Voronoi diagram of the triangles (bisector sheets with their generators), as PLY");
  add_scene_input(*sub, args->input);
  sub->add_option("--filter", args->filter,
                  "Which sheets: all, faces (face-face pairs only), non-incident (no pair where "
                  "one site bounds the other), medial (non-incident, inside the solid), objects "
                  "(between different objects: equidistant surfaces); default all");
  voronoi::VoronoiOptions& o = args->options;
  sub->add_option("--resolution", o.resolution, "Base cubes along the longest domain axis (>= 1)")
      ->capture_default_str();
  sub->add_option("--max-depth", o.max_depth,
                  "Bisections below a base cube's tetrahedra, 3 per halving (0..60): the finest "
                  "cell is domain / (resolution * 2^(D/3))")
      ->capture_default_str();
  sub->add_option("--margin", o.margin,
                  "Domain = bbox grown by M * L on every side, L = bbox diagonal")
      ->capture_default_str();
  sub->add_option("--domain", args->domain,
                  "Domain box XMIN YMIN ZMIN XMAX YMAX ZMAX (overrides --margin); base cubes of "
                  "side (longest domain side) / N cover it from its min corner")
      ->expected(6);
  sub->add_option("--tolerance", o.tolerance,
                  "Sheets within T L of their bisectors, L = bbox diagonal: a canonical cell "
                  "refines while a sheet triangle is farther (planar sheets never do)")
      ->capture_default_str();
  sub->add_flag("--uniform", o.uniform,
                "Refine to --max-depth everywhere (the paper's non-adaptive grid)");
  sub->add_option("--threads", o.polygonize.threads,
                  "Worker threads (0: all cores; at most 1024); same output")
      ->capture_default_str();
  sub->add_flag("!--no-merge", o.polygonize.merge_planar_sheets,
                "Keep the grid's triangles of planar sheets (by default each planar sheet is "
                "retriangulated from its boundary, on the same exact vertices)");
  sub->add_option("-o,--output", args->output,
                  "Sheets: binary PLY triangles with site_a/site_b, kinds, objects, fallback per "
                  "face; distance and exact per vertex")
      ->required();
  sub->add_option("--edges", args->edges,
                  "Voronoi edges: binary PLY edges with site_a/site_b/site_c, and per-vertex "
                  "generators (4 at a Voronoi vertex)");
  add_memory_option(*sub, g);
  add_global_options(*sub, g);
  sub->callback([args, &g] { run(*args, g); });
}

}  // namespace vorotet_cli
