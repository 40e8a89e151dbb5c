// vorotet: the command-line program. One subcommand per job, each in its own cmd_*.cpp.
#include <exception>
#include <iostream>

#include "../allocator.h"
#include "cli.h"

int main(int argc, char** argv) {
  vorotet_apps::keep_freed_memory();
  using namespace vorotet_cli;
  CLI::App app{"vorotet: Voronoi diagrams of triangles in 3D, medial axes, offsets, distances"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "vorotet 0.1.0");
  Global g;
  register_info(app, g);
  register_nearest(app, g);
  register_distance(app, g);
  register_convex_medial(app, g);
  register_voronoi(app, g);
  register_offset(app, g);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);                    // --help, --version
    std::cerr << "vorotet: " << e.what() << " (usage; see --help)\n";  // one line
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "vorotet: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "vorotet: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return g.exit_code;
}
