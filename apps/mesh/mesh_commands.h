// Shared plumbing of the vorotet-mesh subcommands (over vorotet's, apps/vorotet/cli.h): the
// TetGen options, the outputs and the quality report.
#pragma once

#include <string>

#include "cli.h"
#include "quality.h"
#include "tetmesh.h"

namespace vorotet_cli {

/// Adds --quality, --min-dihedral, --max-volume and --tetgen-switches.
void add_tetgen_options(CLI::App& sub, vorotet_mesh::TetgenOptions& o);

/// A usage error when an option is out of range (kInvalidArgument naming it), else ok.
voronoi::Error check_tetgen_options(const vorotet_mesh::TetgenOptions& o);

/// False (reported, g.exit_code = 2) unless `path` ends in .vtu.
bool check_vtu_path(const std::string& path, Global& g);

/// TetGen's three files for --tetgen PREFIX (all empty without it).
struct TetgenPaths {
  explicit TetgenPaths(const std::string& prefix);
  std::string node, ele, face;
};

/// Writes the .vtu and, with --tetgen, TetGen's files (Outputs::write; false on failure).
bool write_tet_outputs(Outputs& outputs, const std::string& vtu, const TetgenPaths& files,
                       const vorotet_mesh::TetMesh& mesh);

/// The quality statistics as a "quality" object, and as two lines on stderr.
void add_quality_json(Json& j, const vorotet_mesh::MeshQuality& q);
void print_quality(const vorotet_mesh::MeshQuality& q);

void register_shell(CLI::App& app, Global& g);

}  // namespace vorotet_cli
