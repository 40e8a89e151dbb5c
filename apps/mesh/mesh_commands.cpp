// Shared plumbing of the vorotet-mesh subcommands (mesh_commands.h).
#include "mesh_commands.h"

#include <cstdio>
#include <filesystem>

#include "tet_io.h"

namespace vorotet_cli {

void add_tetgen_options(CLI::App& sub, vorotet_mesh::TetgenOptions& o) {
  sub.add_option("--quality", o.radius_edge,
                 "TetGen's -q: the largest radius-edge ratio of a tet (> 1; 0: no quality "
                 "refinement)")
      ->capture_default_str();
  sub.add_option("--min-dihedral", o.min_dihedral,
                 "TetGen's -q second value: the smallest dihedral angle it aims at, degrees "
                 "(0..70; 0: TetGen's default)")
      ->capture_default_str();
  sub.add_option("--max-volume", o.max_volume, "TetGen's -a: the largest tet volume (0: none)")
      ->capture_default_str();
  sub.add_flag(
      "--refine-surface", [&o](std::int64_t) { o.keep_surface = false; },
      "Let TetGen add points on the boundary (on its triangles' planes: not on the "
      "exact offset) where quality or --max-volume need them; by default (-Y) the "
      "boundary's triangles are kept as given");
  sub.add_option("--tetgen-switches", o.switches,
                 "TetGen switches instead of --quality, --min-dihedral and --max-volume (pzQA "
                 "is always added, and Y without --refine-surface), e.g. 'q1.2/15a0.01'");
}

voronoi::Error check_tetgen_options(const vorotet_mesh::TetgenOptions& o) {
  if (!(o.radius_edge == 0.0 || o.radius_edge > 1.0) || !std::isfinite(o.radius_edge)) {
    return usage("--quality must be 0 or > 1");
  }
  if (!(o.min_dihedral >= 0.0 && o.min_dihedral <= 70.0)) {
    return usage("--min-dihedral must be in [0, 70]");
  }
  if (!(o.max_volume >= 0.0) || !std::isfinite(o.max_volume)) {
    return usage("--max-volume must be >= 0");
  }
  for (char c : o.switches) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '/' && c != '-') {
      return usage("--tetgen-switches takes letters and numbers only, got '" + o.switches + "'");
    }
  }
  return {};
}

bool check_vtu_path(const std::string& path, Global& g) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".vtu") return true;
  g.exit_code = report(voronoi::make_error(
      voronoi::Status::kInvalidArgument, path, 0,
      "unknown tetrahedral mesh format '" + ext + "' (use .vtu; --tetgen PREFIX for TetGen's)"));
  return false;
}

TetgenPaths::TetgenPaths(const std::string& prefix) {
  if (prefix.empty()) return;
  node = prefix + ".node";
  ele = prefix + ".ele";
  face = prefix + ".face";
}

bool write_tet_outputs(Outputs& outputs, const std::string& vtu, const TetgenPaths& files,
                       const vorotet_mesh::TetMesh& mesh) {
  using namespace vorotet_mesh;
  if (!outputs.write(vtu, [&](const std::string& p) { return write_vtu(p, mesh); })) return false;
  if (files.node.empty()) return true;
  return outputs.write(files.node, [&](const std::string& p) { return write_node(p, mesh); }) &&
         outputs.write(files.ele, [&](const std::string& p) { return write_ele(p, mesh); }) &&
         outputs.write(files.face, [&](const std::string& p) { return write_face(p, mesh); });
}

void add_quality_json(Json& j, const vorotet_mesh::MeshQuality& q) {
  j.begin_object("quality")
      .value("tetrahedra", q.tets)
      .value("volume", q.volume)
      .value("min_dihedral", q.min_dihedral)
      .value("max_dihedral", q.max_dihedral)
      .value("max_radius_edge", q.max_radius_edge)
      .value("share_dihedral_under_10", q.share_dihedral_under_10)
      .value("share_radius_edge_over_2", q.share_radius_edge_over_2);
  j.begin_array("radius_edge_histogram");
  for (std::size_t i = 0; i < q.radius_edge_histogram.size(); ++i) {
    j.begin_object();
    j.value("from", i == 0 ? 0.0 : vorotet_mesh::kRadiusEdgeBins[i - 1]);
    if (i < vorotet_mesh::kRadiusEdgeBins.size()) j.value("to", vorotet_mesh::kRadiusEdgeBins[i]);
    j.value("tetrahedra", q.radius_edge_histogram[i]);
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

void print_quality(const vorotet_mesh::MeshQuality& q) {
  std::fprintf(stderr,
               "  dihedral angles %.3g..%.4g deg (%.3g%% of tets under 10), radius-edge at most "
               "%.4g (%.3g%% over 2)\n",
               q.min_dihedral, q.max_dihedral, 100.0 * q.share_dihedral_under_10, q.max_radius_edge,
               100.0 * q.share_radius_edge_over_2);
  std::fprintf(stderr, "  radius-edge histogram:");
  for (std::size_t i = 0; i < q.radius_edge_histogram.size(); ++i) {
    if (i < vorotet_mesh::kRadiusEdgeBins.size()) {
      std::fprintf(stderr, " <%.4g: %zu", vorotet_mesh::kRadiusEdgeBins[i],
                   q.radius_edge_histogram[i]);
    } else {
      std::fprintf(stderr, ", more: %zu", q.radius_edge_histogram[i]);
    }
  }
  std::fprintf(stderr, "\n");
}

}  // namespace vorotet_cli
