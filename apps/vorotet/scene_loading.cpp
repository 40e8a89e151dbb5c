#include "scene_loading.h"

#include "voronoi/orient.h"
#include "voronoi/read_scene.h"

namespace vorotet_cli {

void add_scene_input(CLI::App& sub, SceneInput& in) {
  sub.add_option("files", in.files, "Mesh files (OFF, OBJ, STL, PLY); one object per file or "
                                    "per OBJ group")
      ->required();
  sub.add_option("--weld-tolerance", in.weld_tolerance,
                 "Weld vertices closer than this, relative to the bbox diagonal L "
                 "(default 0: exact duplicates only)");
}

std::optional<voronoi::ReadResult> load_scene(const SceneInput& in, Global& g) {
  voronoi::ReadOptions options;
  options.weld_tolerance = in.weld_tolerance;
  voronoi::ReadResult r = voronoi::read_scene(in.files, options);
  if (!r.error.ok()) {
    g.exit_code = report(r.error);
    return std::nullopt;
  }
  return r;
}

std::optional<voronoi::ReadResult> load_oriented_scene(const SceneInput& in, Global& g) {
  std::optional<voronoi::ReadResult> r = load_scene(in, g);
  if (!r) return r;
  voronoi::OrientResult oriented = voronoi::orient_solids(r->scene);
  if (!oriented.error.ok()) {
    g.exit_code = report(oriented.error);
    return std::nullopt;
  }
  if (oriented.flipped_triangles > 0) r->scene = std::move(oriented.scene);
  return r;
}

}  // namespace vorotet_cli
