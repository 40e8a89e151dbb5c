// The benchmark meshes by name (apps/bench/harness.h): generated parts or CGAL demo meshes.
#include <fstream>
#include <iostream>

#include "bench/harness.h"
#include "shapes/shapes.h"
#include "voronoi/read_scene.h"

namespace vorotet_bench {

bool is_generated(const std::string& name) { return name == "bracket" || name == "flange"; }

bool load_named_scene(const std::string& program, const std::string& data_dir,
                      const std::string& name, voronoi::Scene& scene) {
  if (name == "bracket") {
    scene = vorotet_shapes::bracket();
    return true;
  }
  if (name == "flange") {
    scene = vorotet_shapes::flange();
    return true;
  }
  std::string path = name;
  if (!std::filesystem::exists(path)) path = data_dir + "/" + name + ".off";
  const std::vector<std::string> paths{path};
  voronoi::ReadResult r = voronoi::read_scene(paths);
  if (!r.error.ok()) {
    std::cerr << program << ": " << r.error.describe()
              << " (scripts/setup.sh unpacks the CGAL demo meshes)\n";
    return false;
  }
  scene = std::move(r.scene);
  return true;
}

std::string source_of(const std::string& name) {
  return is_generated(name) ? "generated (tests/shapes/parts.cpp)"
                            : "CGAL demo (data/cgal/" + name + ".off)";
}

bool describe_source(const std::string& program, const std::string& name,
                     const voronoi::Scene& scene, std::string& source) {
  source = source_of(name);
  if (!is_generated(name)) return true;
  if (const std::string bad = vorotet_shapes::check_solid(scene); !bad.empty()) {
    std::cerr << program << ": generated part " << name << " is invalid: " << bad << "\n";
    return false;
  }
  source += "; closed, manifold, oriented, no self-intersections";
  return true;
}

bool write_off(const std::string& path, const voronoi::Scene& s, std::uint32_t object) {
  const bool whole = object == kWholeScene;
  const std::uint32_t first = whole ? 0 : s.objects[object].first_triangle;
  const std::uint32_t count =
      whole ? static_cast<std::uint32_t>(s.triangles.size()) : s.objects[object].triangle_count;
  // The vertices to write (scene indices) and each one's number in the file.
  std::vector<std::uint32_t> verts;
  std::vector<std::uint32_t> local(s.vertices.size(), kWholeScene);
  auto use = [&](std::uint32_t v) {
    if (local[v] != kWholeScene) return;
    local[v] = static_cast<std::uint32_t>(verts.size());
    verts.push_back(v);
  };
  if (whole) {
    for (std::uint32_t v = 0; v < s.vertices.size(); ++v) use(v);
  } else {
    for (std::uint32_t t = first; t < first + count; ++t) {
      for (std::uint32_t v : s.triangles[t]) use(v);
    }
  }
  std::ofstream out(path);
  out << "OFF\n" << verts.size() << " " << count << " 0\n";
  out.precision(17);
  for (std::uint32_t v : verts) {
    const voronoi::Vec3& p = s.vertices[v];
    out << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  for (std::uint32_t t = first; t < first + count; ++t) {
    const auto& tri = s.triangles[t];
    out << "3 " << local[tri[0]] << " " << local[tri[1]] << " " << local[tri[2]] << "\n";
  }
  return bool(out);
}

bool write_inputs(const std::string& program, const std::string& dir,
                  const std::vector<OffInput>& inputs) {
  std::filesystem::create_directories(dir);
  for (const OffInput& in : inputs) {
    const std::string path = dir + "/" + in.name + ".off";
    if (!write_off(path, in.scene, in.object)) {
      std::cerr << program << ": cannot write " << path << "\n";
      return false;
    }
    const std::size_t triangles = in.object == kWholeScene
                                      ? in.scene.triangles.size()
                                      : in.scene.objects[in.object].triangle_count;
    std::cerr << path << ": " << triangles << " triangles\n";
  }
  return true;
}

}  // namespace vorotet_bench
