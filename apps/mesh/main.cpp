// vorotet-mesh: tetrahedral meshes through TetGen 1.5, a program of its own because TetGen is
// AGPL-3.0 (docs/MESHING.md; the README says which licence covers which program).
#include <exception>
#include <iostream>

#include "../allocator.h"
#include "cli.h"
#include "mesh_commands.h"

int main(int argc, char** argv) {
  vorotet_apps::keep_freed_memory();
  using namespace vorotet_cli;
  CLI::App app{"vorotet-mesh: tetrahedral meshes of offset shells (TetGen)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "vorotet-mesh 0.1.0");
  program_name = "vorotet-mesh";
  Global g;
  register_shell(app, g);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "vorotet-mesh: " << e.what() << " (usage; see --help)\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "vorotet-mesh: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "vorotet-mesh: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return g.exit_code;
}
