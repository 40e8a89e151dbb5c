// Writing tetrahedral meshes (tet_io.h).
#include "tet_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>

#include "quality.h"

namespace vorotet_mesh {

namespace {

/// Opens `path`, runs `body` on it, and reports a failed open, write or close.
voronoi::Error write_text(const std::string& path, const std::function<void(std::FILE*)>& body) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) {
    return voronoi::make_error(voronoi::Status::kIoError, path, 0,
                               std::string("cannot open for writing: ") + std::strerror(errno));
  }
  body(f.get());
  const bool failed = std::ferror(f.get()) != 0;
  if (std::fclose(f.release()) != 0 || failed) {
    return voronoi::make_error(voronoi::Status::kIoError, path, 0, "write failed");
  }
  return {};
}

}  // namespace

voronoi::Error write_vtu(const std::string& path, const TetMesh& mesh) {
  return write_text(path, [&](std::FILE* f) {
    std::fprintf(f,
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                 "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n"
                 "<Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n<Points>\n"
                 "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
                 mesh.points.size(), mesh.tets.size());
    for (const Vec3& p : mesh.points) std::fprintf(f, "%.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    std::fprintf(f,
                 "</DataArray>\n</Points>\n<Cells>\n"
                 "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for (const auto& t : mesh.tets) std::fprintf(f, "%u %u %u %u\n", t[0], t[1], t[2], t[3]);
    std::fprintf(f, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < mesh.tets.size(); ++i) std::fprintf(f, "%zu\n", 4 * (i + 1));
    std::fprintf(f, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < mesh.tets.size(); ++i) std::fputs("10\n", f);  // VTK_TETRA
    std::fprintf(f,
                 "</DataArray>\n</Cells>\n<CellData Scalars=\"region\">\n"
                 "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n");
    for (std::int32_t r : mesh.region) std::fprintf(f, "%d\n", r);
    std::vector<TetShape> shapes;
    shapes.reserve(mesh.tets.size());
    for (const auto& t : mesh.tets) {
      shapes.push_back(
          tet_shape(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]));
    }
    std::fprintf(f,
                 "</DataArray>\n"
                 "<DataArray type=\"Float64\" Name=\"radius_edge\" format=\"ascii\">\n");
    for (const TetShape& s : shapes) std::fprintf(f, "%.9g\n", s.radius_edge);
    std::fprintf(f,
                 "</DataArray>\n"
                 "<DataArray type=\"Float64\" Name=\"min_dihedral\" format=\"ascii\">\n");
    for (const TetShape& s : shapes) std::fprintf(f, "%.9g\n", s.min_dihedral);
    std::fprintf(f, "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
  });
}

voronoi::Error write_node(const std::string& path, const TetMesh& mesh) {
  return write_text(path, [&](std::FILE* f) {
    std::fprintf(f, "%zu 3 0 0\n", mesh.points.size());
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
      const Vec3& p = mesh.points[i];
      std::fprintf(f, "%zu %.17g %.17g %.17g\n", i, p.x(), p.y(), p.z());
    }
  });
}

voronoi::Error write_ele(const std::string& path, const TetMesh& mesh) {
  return write_text(path, [&](std::FILE* f) {
    std::fprintf(f, "%zu 4 1\n", mesh.tets.size());
    for (std::size_t i = 0; i < mesh.tets.size(); ++i) {
      const auto& t = mesh.tets[i];
      std::fprintf(f, "%zu %u %u %u %u %d\n", i, t[0], t[1], t[2], t[3], mesh.region[i]);
    }
  });
}

voronoi::Error write_face(const std::string& path, const TetMesh& mesh) {
  return write_text(path, [&](std::FILE* f) {
    std::fprintf(f, "%zu 0\n", mesh.boundary.size());
    for (std::size_t i = 0; i < mesh.boundary.size(); ++i) {
      const auto& t = mesh.boundary[i];
      std::fprintf(f, "%zu %u %u %u\n", i, t[0], t[1], t[2]);
    }
  });
}

}  // namespace vorotet_mesh
