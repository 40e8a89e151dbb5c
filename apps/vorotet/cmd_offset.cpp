// vorotet offset FILE... --distance R|P% [--tolerance T] [--resolution N] [--max-depth D]
//                [--threads T] -o OUT.ply|off|obj|stl : the offset surface (docs/offset.md).
// vorotet shell FILE --thickness T|P% [--outward] [...] -o OUT : the shell between a part and
// its inward (or outward) offset, as one closed mesh.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cli.h"
#include "medial/offset.h"
#include "scene_loading.h"

namespace vorotet_cli {
namespace {

struct OffsetArgs {
  SceneInput input;
  std::string distance;  // a length, or a percentage of L ("2%")
  medial::OffsetOptions options;  // the library's defaults; the flags below set its fields
  bool no_simplify = false;
  bool no_union = false;
  bool outward = false;  // shell: on the part's outside
  std::string output;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string stats_json(const OffsetArgs& a, const medial::OffsetOptions& opt,
                       const voronoi::Scene& scene, const medial::OffsetStats& s, bool is_shell,
                       double length, double seconds_write, double seconds_total) {
  Json j;
  j.begin_object();
  j.value("command", is_shell ? "shell" : "offset");
  j.begin_array("files");
  for (const auto& f : a.input.files) j.value("", f);
  j.end_array();
  j.value(is_shell ? "thickness" : "distance", length)
      .value("L", scene.diagonal())
      .value("tolerance", opt.tolerance)
      .value("resolution", opt.resolution)
      .value("max_depth", s.max_depth)
      .value("max_depth_asked", opt.max_depth)
      .value("tube", s.tube)
      .value("merged_objects", s.merged_objects)
      .value("reoriented_objects", s.reoriented_objects)
      .value("flipped_triangles", s.flipped_triangles)
      .value("input_triangles", scene.triangles.size())
      .value("cells", s.cells)
      .value("leaves", s.leaves)
      .value("surface_cells", s.surface_cells)
      .value("crease_cells", s.crease_cells)
      .value("fallback_cells", s.fallback_cells)
      .value("inexact_vertices", s.inexact_vertices)
      .value("folds", s.folds)
      .value("folds_left", s.folds_left)
      .value("rejected_triangles", s.rejected)
      .value("vertices", s.vertices)
      .value("triangles_before_simplify", s.triangles_before_simplify)
      .value("simplify_retries", s.simplify_retries)
      .value("shape_flips", s.shape_flips)
      .value("needle_collapses", s.needle_collapses)
      .value("triangles", s.triangles);
  j.begin_object("seconds")
      .value("grid", s.seconds_grid)
      .value("extract", s.seconds_extract)
      .value("simplify", s.seconds_simplify)
      .value("offset", s.seconds_total)
      .value("write", seconds_write)
      .value("total", seconds_total)
      .end_object();
  j.end_object();
  return j.str();
}

void run(const OffsetArgs& a, Global& g, bool is_shell) {
  const auto t_start = Clock::now();
  const char* name = is_shell ? "shell" : "offset";
  const char* what = is_shell ? "--thickness" : "--distance";
  medial::OffsetOptions opt = a.options;
  opt.simplify = !a.no_simplify;
  opt.merge_overlapping = !a.no_union;
  // The library checks its options; asked before the input is read, so a typo costs no load.
  if (const voronoi::Error e = medial::check_options(opt); !e.ok()) {
    g.exit_code = report(e);
    return;
  }
  // Its sign and whether it is 0 do not depend on L (> 0 for any input with two vertices).
  const std::optional<double> asked = parse_length(a.distance, 1.0);
  if (!asked) {
    g.exit_code = report(usage(std::string(what) +
                               " wants a length or a percentage of the bbox "
                               "diagonal (e.g. 0.5 or 2%), got '" +
                               a.distance + "'"));
    return;
  }
  if (*asked == 0.0 || (is_shell && *asked < 0.0)) {
    g.exit_code = report(usage(std::string(what) + (is_shell ? " must be > 0" : " must not be 0")));
    return;
  }
  {
    std::string ext = std::filesystem::path(a.output).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".ply" && ext != ".off" && ext != ".obj" && ext != ".stl") {
      g.exit_code = report(
          voronoi::make_error(voronoi::Status::kInvalidArgument, a.output, 0,
                              "unknown mesh format '" + ext + "' (use .ply, .off, .obj or .stl)"));
      return;
    }
  }
  Outputs outputs(g);
  if (!outputs.open({{"--output", a.output}})) return;
  auto rr = load_scene(a.input, g);
  if (!rr) return;
  const voronoi::Scene& scene = rr->scene;
  const double L = scene.diagonal();
  const double length = *parse_length(a.distance, L);
  if (length == 0.0) {
    g.exit_code = report(usage(std::string(what) + " is 0: the input's bbox diagonal is 0"));
    return;
  }
  const voronoi::GridLayout layout =
      voronoi::grid_layout(medial::offset_domain(scene, is_shell && !a.outward ? -length : length),
                           opt.resolution, opt.max_depth);
  if (!grid_fits(layout, false, name, opt.max_depth, g)) return;
  // Refinement stops at the budget too (an error, never an OOM kill).
  opt.max_cells = static_cast<std::uint64_t>(memory_budget(g) / kBytesPerCell);
  if (show_progress(g)) {
    opt.progress = [name](double f) {
      std::fprintf(stderr, "\rvorotet %s: %3d%%", name, static_cast<int>(100 * f));
      return true;
    };
  }
  const medial::OffsetResult r =
      is_shell ? medial::shell(scene, length, opt,
                               a.outward ? medial::ShellSide::kOutward : medial::ShellSide::kInward)
               : medial::offset(scene, length, opt);
  if (show_progress(g)) std::fprintf(stderr, "\n");
  if (!r.error.ok()) {
    voronoi::Error e = r.error;
    if (e.file.empty() && a.input.files.size() == 1) e.file = a.input.files[0];
    g.exit_code = report(e);
    return;
  }
  if (r.stats.rejected > 0) {
    std::fprintf(stderr,
                 "vorotet %s: warning: %llu triangles were not 2-manifold and were left out: the "
                 "mesh has small holes there (a bug: please report the input)\n",
                 name, static_cast<unsigned long long>(r.stats.rejected));
  }
  const auto t_write = Clock::now();
  if (!outputs.write(a.output,
                     [&](const std::string& path) { return medial::write_mesh(path, r.mesh); })) {
    return;
  }
  const double seconds_write = since(t_write);
  const medial::OffsetStats& s = r.stats;
  if (!outputs.write_stats(
          stats_json(a, opt, scene, s, is_shell, length, seconds_write, since(t_start))) ||
      !outputs.commit()) {
    return;
  }
  if (!g.quiet) {
    std::fprintf(
        stderr,
        "vorotet %s: %s at %.6g (%.3g%% of L)%s%s%s: %llu triangles, %llu vertices "
        "(%llu crease cells, %llu fallback) -> %s in %.3f s\n",
        name, is_shell ? "thickness" : "distance", length, 100.0 * length / L,
        s.tube ? ", open input: tube" : "",
        s.merged_objects > 0 ? ", overlapping solids merged into their union" : "",
        s.reoriented_objects > 0 ? ", solids oriented first (inconsistent or inside out)" : "",
        static_cast<unsigned long long>(s.triangles), static_cast<unsigned long long>(s.vertices),
        static_cast<unsigned long long>(s.crease_cells),
        static_cast<unsigned long long>(s.fallback_cells), a.output.c_str(), since(t_start));
  }
}

void add_common(CLI::App* sub, OffsetArgs& a) {
  medial::OffsetOptions& o = a.options;
  sub->add_option("--tolerance", o.tolerance,
                  "Largest wanted distance from the output's faces to the true offset, "
                  "relative to the bbox diagonal L")
      ->capture_default_str();
  sub->add_option("--resolution", o.resolution, "Base cubes along the longest domain axis (>= 1)")
      ->capture_default_str();
  sub->add_option("--max-depth", o.max_depth,
                  "Bisections below a base cube's tetrahedra, 3 per halving (0..60)")
      ->capture_default_str();
  sub->add_option("--threads", o.threads,
                  "Worker threads (0: all cores; at most 1024); same output")
      ->capture_default_str();
  sub->add_flag("--no-union", a.no_union,
                "Keep overlapping solids as given (by default they are replaced by their union's "
                "boundary; with this flag distances also see the walls inside another solid)");
  sub->add_flag("--no-simplify", a.no_simplify,
                "Keep the grid's triangles (no exact-vertex simplification)");
  sub->add_option("--simplify-share", o.simplify_share,
                  "Share of the tolerance the simplification may use (0: merge flat regions "
                  "only)")
      ->capture_default_str();
  sub->add_option("-o,--output", a.output,
                  "Output mesh: .ply (binary, per-vertex 'exact'), .off, .obj or .stl")
      ->required();
}

}  // namespace

void register_offset(CLI::App& app, Global& g) {
  auto args = std::make_shared<OffsetArgs>();
  CLI::App* sub = app.add_subcommand(
      "offset",
      "Offset surface at a distance: outward (> 0) or inward (< 0) for closed solids, "
      "a tube around open surfaces");
  add_scene_input(*sub, args->input);
  sub->add_option("--distance", args->distance,
                  "Signed offset distance: a length, or a percentage of the bbox diagonal (2%)")
      ->required()
      ->allow_extra_args(false);
  add_common(sub, *args);
  add_memory_option(*sub, g);
  add_global_options(*sub, g);
  sub->callback([args, &g] { run(*args, g, false); });

  auto sargs = std::make_shared<OffsetArgs>();
  CLI::App* ssub = app.add_subcommand(
      "shell",
      "Shell of a closed solid: its surface and its inward (or --outward) offset, one mesh");
  add_scene_input(*ssub, sargs->input);
  ssub->add_option("--thickness", sargs->distance,
                   "Wall thickness: a length, or a percentage of the bbox diagonal (2%)")
      ->required();
  ssub->add_flag("--outward", sargs->outward,
                 "The shell on the part's outside (its surface and its outward offset), not "
                 "inside it");
  add_common(ssub, *sargs);
  add_memory_option(*ssub, g);
  add_global_options(*ssub, g);
  ssub->callback([sargs, &g] { run(*sargs, g, true); });
}

}  // namespace vorotet_cli
