#include <filesystem>

#include "voronoi/scene.h"

namespace voronoi {

Eigen::AlignedBox3d Scene::bbox() const {
  Eigen::AlignedBox3d box;  // empty
  for (const Vec3& v : vertices) box.extend(v);
  return box;
}

double Scene::diagonal() const {
  if (vertices.empty()) return 0.0;
  const Eigen::AlignedBox3d box = bbox();
  return (box.max() - box.min()).norm();
}

std::string Scene::describe_triangle(std::uint32_t t) const {
  if (t >= triangle_source.size()) return "triangle " + std::to_string(t);
  const TriangleSource& s = triangle_source[t];
  std::string out = s.file < files.size() ? files[s.file] : std::string("<input>");
  if (s.line > 0) out += ":" + std::to_string(s.line);
  out += ": face " + std::to_string(s.face);
  return out;
}

}  // namespace voronoi
