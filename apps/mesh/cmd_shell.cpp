// vorotet-mesh shell FILE... --thickness T|P% [--outward] [--quality Q] [--min-dihedral A]
//                    [--max-volume V] [--tetgen-switches S] -o OUT.vtu [--tetgen PREFIX] :
// the region between a part and its inward (or outward) offset, tetrahedralized by TetGen
// from Vorotet's closed shell mesh, the shell's triangles kept as given (docs/MESHING.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cli.h"
#include "medial/offset.h"
#include "mesh_commands.h"
#include "quality.h"
#include "scene_loading.h"
#include "shell_surface.h"
#include "tet_io.h"
#include "tetmesh.h"

namespace vorotet_cli {
namespace {

struct ShellArgs {
  SceneInput input;
  std::string thickness;
  std::string surface_edge;  // empty: the thickness
  bool outward = false;
  medial::OffsetOptions offset;
  vorotet_mesh::TetgenOptions tetgen;
  std::string output, tetgen_prefix;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void run(const ShellArgs& a, Global& g) {
  const auto t0 = Clock::now();
  if (const voronoi::Error e = medial::check_options(a.offset); !e.ok()) {
    g.exit_code = report(e);
    return;
  }
  if (const voronoi::Error e = check_tetgen_options(a.tetgen); !e.ok()) {
    g.exit_code = report(e);
    return;
  }
  const std::optional<double> asked = parse_length(a.thickness, 1.0);
  if (!asked || !(*asked > 0.0)) {
    g.exit_code =
        report(usage("--thickness wants a length or a percentage of the bbox diagonal "
                     "greater than 0 (e.g. 0.5 or 2%), got '" +
                     a.thickness + "'"));
    return;
  }
  if (!a.surface_edge.empty()) {
    const std::optional<double> h = parse_length(a.surface_edge, 1.0);
    if (!h || !(*h >= 0.0)) {
      g.exit_code =
          report(usage("--surface-edge wants a length or a percentage of the bbox "
                       "diagonal, >= 0 (0: the offset's triangles as they are), got '" +
                       a.surface_edge + "'"));
      return;
    }
  }
  if (!check_vtu_path(a.output, g)) return;
  const TetgenPaths files(a.tetgen_prefix);
  Outputs outputs(g);
  if (!outputs.open({{"--output", a.output},
                     {"--tetgen", files.node},
                     {"--tetgen", files.ele},
                     {"--tetgen", files.face}})) {
    return;
  }
  auto rr = load_scene(a.input, g);
  if (!rr) return;
  const voronoi::Scene& scene = rr->scene;
  const double L = scene.diagonal();
  const double thickness = *parse_length(a.thickness, L);
  if (!(thickness > 0.0)) {
    g.exit_code = report(usage("--thickness is 0: the input's bbox diagonal is 0"));
    return;
  }
  medial::OffsetOptions opt = a.offset;
  const voronoi::GridLayout layout =
      voronoi::grid_layout(medial::offset_domain(scene, a.outward ? thickness : -thickness),
                           opt.resolution, opt.max_depth);
  if (!grid_fits(layout, false, "shell", opt.max_depth, g)) return;
  opt.max_cells = static_cast<std::uint64_t>(memory_budget(g) / kBytesPerCell);
  const medial::OffsetResult shell = medial::shell(
      scene, thickness, opt, a.outward ? medial::ShellSide::kOutward : medial::ShellSide::kInward);
  if (!shell.error.ok()) {
    voronoi::Error e = shell.error;
    if (e.file.empty() && a.input.files.size() == 1) e.file = a.input.files[0];
    g.exit_code = report(e);
    return;
  }
  // The boundary refined to edges of about the thickness, every new vertex on the part or
  // projected onto the exact offset: TetGen keeps the boundary as given (-Y), and a tet between
  // two walls cannot be better shaped than the walls' triangles are small.
  medial::TriMesh boundary = shell.mesh;
  const double surface_edge = a.surface_edge.empty() ? thickness : *parse_length(a.surface_edge, L);
  medial::RefineStats refined;
  if (surface_edge > 0.0 && a.tetgen.keep_surface) {
    refined = vorotet_mesh::refine_shell_surface(boundary, scene, thickness, surface_edge);
  }
  const double seconds_offset = since(t0);
  const auto t1 = Clock::now();
  vorotet_mesh::TetMesh tets;
  if (const voronoi::Error e = vorotet_mesh::tetrahedralize(boundary, a.tetgen, tets); !e.ok()) {
    g.exit_code = report(e);
    return;
  }
  const double seconds_tetgen = since(t1);
  const vorotet_mesh::MeshQuality q = vorotet_mesh::mesh_quality(tets);
  if (!write_tet_outputs(outputs, a.output, files, tets)) return;
  Json j;
  j.begin_object();
  j.value("command", "shell");
  j.begin_array("files");
  for (const auto& f : a.input.files) j.value("", f);
  j.end_array();
  j.value("thickness", thickness)
      .value("outward", a.outward)
      .value("L", L)
      .value("tolerance", opt.tolerance)
      .value("tetgen_switches", vorotet_mesh::tetgen_switches(a.tetgen))
      .value("offset_triangles", shell.mesh.n_faces())
      .value("surface_edge", surface_edge)
      .value("surface_splits", refined.splits)
      .value("surface_inexact", refined.inexact)
      .value("surface_flips", refined.flips)
      .value("surface_triangles", boundary.n_faces())
      .value("surface_vertices", boundary.n_vertices())
      .value("points", tets.points.size())
      .value("boundary_triangles", tets.boundary.size());
  add_quality_json(j, q);
  j.begin_object("seconds")
      .value("offset", seconds_offset)
      .value("tetgen", seconds_tetgen)
      .value("total", since(t0))
      .end_object();
  j.end_object();
  if (!outputs.write_stats(j.str()) || !outputs.commit()) return;
  if (!g.quiet) {
    std::fprintf(stderr,
                 "vorotet-mesh shell: thickness %.6g (%.3g%% of L) %s: %zu surface triangles -> "
                 "%zu tetrahedra, %zu points, volume %.6g\n",
                 thickness, 100.0 * thickness / L, a.outward ? "outward" : "inward",
                 static_cast<std::size_t>(boundary.n_faces()), q.tets, tets.points.size(),
                 q.volume);
    print_quality(q);
    std::fprintf(stderr, "  -> %s in %.3f s (offset %.3f s, TetGen %.3f s)\n", a.output.c_str(),
                 since(t0), seconds_offset, seconds_tetgen);
  }
}

}  // namespace

void register_shell(CLI::App& app, Global& g) {
  auto a = std::make_shared<ShellArgs>();
  CLI::App* sub = app.add_subcommand(
      "shell",
      "Tetrahedra of the shell between a closed part and its inward (or --outward) offset");
  add_scene_input(*sub, a->input);
  sub->add_option("--thickness", a->thickness,
                  "Shell thickness: a length, or a percentage of the bbox diagonal (2%)")
      ->required();
  sub->add_flag("--outward", a->outward,
                "The shell on the part's outside (a coating, a mould's wall), not inside it");
  sub->add_option("--tolerance", a->offset.tolerance,
                  "The offset's largest distance from the true offset, relative to the bbox "
                  "diagonal L")
      ->capture_default_str();
  sub->add_option("--threads", a->offset.threads, "Worker threads of the offset (0: all cores)")
      ->capture_default_str();
  sub->add_option("--surface-edge", a->surface_edge,
                  "Longest edge of the boundary handed to TetGen: a length or a percentage of L "
                  "(default: the thickness; 0: the offset's triangles as they are). New vertices "
                  "lie on the part or on the exact offset");
  add_tetgen_options(*sub, a->tetgen);
  sub->add_option("-o,--output", a->output, "Output tetrahedral mesh (.vtu, for ParaView)")
      ->required();
  sub->add_option("--tetgen", a->tetgen_prefix,
                  "Also write TetGen's PREFIX.node, PREFIX.ele (region attribute), PREFIX.face");
  add_memory_option(*sub, g);
  add_global_options(*sub, g);
  sub->callback([a, &g] { run(*a, g); });
}

}  // namespace vorotet_cli
