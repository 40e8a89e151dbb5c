// Writing half-edge meshes (medial::write_mesh): PLY with double coordinates and the library's
// properties, OFF and OBJ with 17 digits, STL through OpenMesh; atomic.
#include "medial/mesh.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <vector>

#include "voronoi/output.h"
#include "voronoi/ply_writer.h"

namespace medial {

using voronoi::Error;
using voronoi::Status;

namespace {

/// The mesh as a PLY soup with double coordinates and its persistent scalar properties
/// ("distance", "exact", "fallback": the ones this library attaches).
voronoi::PlySoup to_ply(const TriMesh& mesh) {
  voronoi::PlySoup soup;
  soup.coordinates = voronoi::PlyCoordinates::kDouble;
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    soup.vertices.emplace_back(p[0], p[1], p[2]);
  }
  for (auto f : mesh.faces()) {
    std::vector<std::uint32_t> corners;
    for (auto v : mesh.fv_range(f)) corners.push_back(static_cast<std::uint32_t>(v.idx()));
    soup.add_face(corners);
  }
  OpenMesh::VPropHandleT<double> vd;
  if (mesh.get_property_handle(vd, "distance") && mesh.property(vd).persistent()) {
    std::vector<double> values;
    for (auto v : mesh.vertices()) values.push_back(mesh.property(vd, v));
    soup.vertex_properties.push_back({"distance", std::move(values)});
  }
  OpenMesh::VPropHandleT<int> vi;
  if (mesh.get_property_handle(vi, "exact") && mesh.property(vi).persistent()) {
    std::vector<std::int32_t> values;
    for (auto v : mesh.vertices()) values.push_back(mesh.property(vi, v));
    soup.vertex_properties.push_back({"exact", std::move(values)});
  }
  OpenMesh::FPropHandleT<int> fi;
  if (mesh.get_property_handle(fi, "fallback") && mesh.property(fi).persistent()) {
    std::vector<std::int32_t> values;
    for (auto f : mesh.faces()) values.push_back(mesh.property(fi, f));
    soup.face_properties.push_back({"fallback", std::move(values)});
  }
  return soup;
}

/// OFF or OBJ text with every coordinate to 17 significant digits (round-trips doubles).
std::string to_text(const TriMesh& mesh, bool obj) {
  std::string out = obj ? "# vorotet\n"
                        : "OFF\n" + std::to_string(mesh.n_vertices()) + " " +
                              std::to_string(mesh.n_faces()) + " 0\n";
  char buf[128];
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    std::snprintf(buf, sizeof buf, "%s%.17g %.17g %.17g\n", obj ? "v " : "", p[0], p[1], p[2]);
    out += buf;
  }
  for (auto f : mesh.faces()) {
    out += obj ? "f" : "3";
    for (auto v : mesh.fv_range(f)) out += " " + std::to_string(v.idx() + (obj ? 1 : 0));
    out += "\n";
  }
  return out;
}

}  // namespace

Error write_mesh(const std::string& path, const TriMesh& mesh) {
  const auto dot = path.rfind('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl") {
    return voronoi::make_error(Status::kInvalidArgument, path, 0,
                               "unknown mesh format '" + ext + "' (use .off, .obj, .ply or .stl)");
  }
  // OpenMesh's PLY, OFF and OBJ writers store float32 coordinates whatever the mesh holds, which
  // would round every exact vertex to ~6e-8: those three are written here in double precision.
  if (ext == ".ply") return voronoi::write_ply(path, to_ply(mesh));
  if (ext == ".off" || ext == ".obj") {
    return voronoi::write_file_atomically(path, to_text(mesh, ext == ".obj"));
  }
  // STL stores float32 by definition: OpenMesh's binary writer.
  OpenMesh::IO::Options options = OpenMesh::IO::Options::Binary;
  return voronoi::write_file_atomically(path, [&](std::ostream& out, Error& inner) {
    omlog().disable();  // OpenMesh's writers announce themselves on the log stream
    const bool ok = OpenMesh::IO::write_mesh(mesh, out, ext, options, 17);
    omlog().enable();
    if (!ok) {
      inner = voronoi::make_error(Status::kIoError, "OpenMesh could not write the mesh");
      return false;
    }
    return true;
  });
}

}  // namespace medial
