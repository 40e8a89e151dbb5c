// Reads a mesh through the installed library and prints its site counts.
#include <cstdio>
#include <string>
#include <vector>

#include "medial/version.h"
#include "voronoi/read_scene.h"
#include "voronoi/sites.h"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::vector<std::string> files{argv[1]};
  const voronoi::ReadResult r = voronoi::read_scene(files);
  if (!r.error.ok()) {
    std::fprintf(stderr, "%s\n", r.error.describe().c_str());
    return 2;
  }
  const voronoi::SiteSet sites(r.scene);
  std::printf("consumer (medial %s): %u vertices, %u edges, %u faces\n",
              std::string(medial::version()).c_str(), sites.num_vertices(), sites.num_edges(),
              sites.num_faces());
  return sites.num_faces() > 0 ? 0 : 1;
}
