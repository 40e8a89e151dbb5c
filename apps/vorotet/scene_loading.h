// Reading the scene files named on the command line, shared by the subcommands.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cli.h"
#include "voronoi/read_scene.h"
#include "voronoi/scene.h"

namespace vorotet_cli {

/// Options for the input files, common to every subcommand that reads a scene.
struct SceneInput {
  std::vector<std::string> files;
  double weld_tolerance = 0.0;
};

/// Adds the FILE... positional and --weld-tolerance.
void add_scene_input(CLI::App& sub, SceneInput& in);

/// Reads the scene; on failure reports the error and sets g.exit_code, returning nullopt.
std::optional<voronoi::ReadResult> load_scene(const SceneInput& in, Global& g);

/// load_scene, then each closed solid whose faces are not all oriented alike oriented first
/// (voronoi::orient_solids: the same sites and ids, only flipped triangles' corner order
/// changes), so that signs take the exact pseudonormal path.
std::optional<voronoi::ReadResult> load_oriented_scene(const SceneInput& in, Global& g);

}  // namespace vorotet_cli
