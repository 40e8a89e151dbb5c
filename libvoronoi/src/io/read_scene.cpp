// read_scene: loads files, picks the parser by extension, then triangulates, welds per object
// and assembles the Scene. See docs/input-formats.md.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "detail/io_common.h"
#include "detail/io_formats.h"
#include "detail/io_mesh.h"
#include "voronoi/detail/no_throw.h"
#include "voronoi/read_scene.h"
#include "voronoi/scene.h"

namespace voronoi {
namespace detail {

std::string format_bytes(double bytes) {
  static const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000 && u < 6) {
    bytes /= 1000;
    ++u;
  }
  char buf[64];  // std::to_chars: no locale, unlike printf
  const auto res = std::to_chars(buf, buf + sizeof buf, bytes, std::chars_format::fixed, u ? 1 : 0);
  return std::string(buf, res.ptr) + " " + units[u];
}

}  // namespace detail

namespace {

namespace fs = std::filesystem;
using detail::RawFile;
using detail::RawObject;

enum class Format { kOff, kObj, kStl, kPly, kUnknown };

std::string lower_extension(std::string_view name) {
  std::string ext = fs::path(std::string(name)).extension().string();
  for (char& ch : ext) {
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  }
  return ext;
}

Format format_of(std::string_view name) {
  const std::string ext = lower_extension(name);
  if (ext == ".off") return Format::kOff;
  if (ext == ".obj") return Format::kObj;
  if (ext == ".stl") return Format::kStl;
  if (ext == ".ply") return Format::kPly;
  return Format::kUnknown;
}

Error validate(const ReadOptions& options) {
  const double t = options.weld_tolerance;
  if (!(t >= 0) || !(t < 0.01)) {
    return make_error(Status::kInvalidArgument, "", 0,
                      "weld_tolerance must be >= 0 and < 0.01 (a fraction of the object's bbox "
                      "diagonal), got " +
                          std::to_string(t));
  }
  return {};
}

// Reads a whole file into memory.
Error load_file(const std::string& path, std::string& bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return make_error(Status::kFileNotFound, path, 0, "no such file");
  if (fs::is_directory(st)) {
    return make_error(Status::kFileNotFound, path, 0, "is a directory, not a file");
  }
  // Regular files and pipes (e.g. `<(zcat mesh.off.gz)`); not devices, which may never end.
  if (!fs::is_regular_file(st) && !fs::is_fifo(st)) {
    return make_error(Status::kFileNotFound, path, 0, "not a regular file or a pipe");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(Status::kFileNotFound, path, 0, "cannot open the file");
  bytes.clear();
  if (fs::is_regular_file(st)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec) bytes.reserve(static_cast<std::size_t>(size));
  }
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    bytes.append(buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) return make_error(Status::kFileNotFound, path, 0, "reading the file failed");
  return {};
}

Error parse(const std::string& name, std::string_view bytes, RawFile& raw) {
  const Format format = format_of(name);
  if (format == Format::kUnknown) {
    return make_error(Status::kUnsupportedFormat, name, 0,
                      "unknown extension " + detail::quote(lower_extension(name)) +
                          " (expected .off, .obj, .stl or .ply)");
  }
  if (bytes.empty()) return make_error(Status::kEmptyFile, name, 0, "the file is empty");
  const std::string stem = fs::path(name).stem().string();
  switch (format) {
    case Format::kOff:
      return detail::parse_off(name, stem, bytes, raw);
    case Format::kObj:
      return detail::parse_obj(name, stem, bytes, raw);
    case Format::kStl:
      return detail::parse_stl(name, stem, bytes, raw);
    case Format::kPly:
      return detail::parse_ply(name, stem, bytes, raw);
    case Format::kUnknown:
      break;
  }
  return make_error(Status::kInternal, name, 0, "no parser");
}

// Triangulates, welds and appends the objects of one parsed file.
class SceneBuilder {
 public:
  SceneBuilder(Scene& scene, ReadStats& stats, double tolerance)
      : scene_(scene), stats_(stats), tolerance_(tolerance) {}

  Error add_file(std::uint32_t file_index, const std::string& path, const RawFile& raw) {
    stats_.raw_vertices += raw.vertices.size();
    stats_.raw_faces += raw.raw_faces;
    const std::size_t nv = raw.vertices.size();
    local_.assign(nv, UINT32_MAX);
    std::vector<char> used(nv, 0);
    for (const RawObject& obj : raw.objects) {
      if (obj.face_count() == 0) continue;  // an object without faces is skipped
      // Triangulate in raw vertex ids; remember each triangle's face.
      tris_.clear();
      tri_face_.clear();
      for (std::size_t f = 0; f < obj.face_count(); ++f) {
        const std::span<const std::uint32_t> corners(obj.corners.data() + obj.offsets[f],
                                                     obj.offsets[f + 1] - obj.offsets[f]);
        if (corners.size() > 3) {
          ++stats_.polygons_triangulated;
          if (!detail::triangulate_polygon(raw.vertices, corners, tris_)) {
            ++stats_.polygons_fanned;
          }
        } else {
          tris_.push_back({corners[0], corners[1], corners[2]});
        }
        tri_face_.resize(tris_.size(), f);
      }
      // The object's vertices: those its faces use, in file order.
      referenced_.clear();
      for (std::uint32_t c : obj.corners) {
        if (local_[c] == UINT32_MAX) {
          local_[c] = 0;
          referenced_.push_back(c);
        }
      }
      std::sort(referenced_.begin(), referenced_.end());
      positions_.resize(referenced_.size());
      Eigen::AlignedBox3d box;
      for (std::size_t i = 0; i < referenced_.size(); ++i) {
        positions_[i] = raw.vertices[referenced_[i]];
        box.extend(positions_[i]);
      }
      const double diagonal = (box.max() - box.min()).norm();
      const std::vector<std::uint32_t> rep =
          detail::weld_classes(positions_, tolerance_ * diagonal);
      if (scene_.vertices.size() + referenced_.size() >= UINT32_MAX ||
          scene_.triangles.size() + tris_.size() >= UINT32_MAX) {
        return make_error(Status::kBadCount, path, 0,
                          "the scene would exceed 2^32 - 1 vertices or triangles");
      }
      scene_.vertices.reserve(scene_.vertices.size() + referenced_.size());
      scene_.triangles.reserve(scene_.triangles.size() + tris_.size());
      scene_.triangle_object.reserve(scene_.triangles.size() + tris_.size());
      scene_.triangle_source.reserve(scene_.triangles.size() + tris_.size());
      out_id_.resize(referenced_.size());
      for (std::size_t i = 0; i < referenced_.size(); ++i) {
        if (rep[i] == i) {
          out_id_[i] = static_cast<std::uint32_t>(scene_.vertices.size());
          scene_.vertices.push_back(positions_[i]);
        } else {
          out_id_[i] = out_id_[rep[i]];
          ++stats_.welded_vertices;
        }
        local_[referenced_[i]] = out_id_[i];
        used[referenced_[i]] = 1;
      }
      Object object;
      object.name = obj.name;
      object.file = file_index;
      object.first_triangle = static_cast<std::uint32_t>(scene_.triangles.size());
      object.triangle_count = static_cast<std::uint32_t>(tris_.size());
      const std::uint32_t object_index = static_cast<std::uint32_t>(scene_.objects.size());
      for (std::size_t t = 0; t < tris_.size(); ++t) {
        const Tri& r = tris_[t];
        scene_.triangles.push_back({local_[r[0]], local_[r[1]], local_[r[2]]});
        scene_.triangle_object.push_back(object_index);
        const std::size_t f = tri_face_[t];
        scene_.triangle_source.push_back({file_index, obj.face_index[f], obj.face_line[f]});
      }
      scene_.objects.push_back(std::move(object));
      for (std::uint32_t c : referenced_) local_[c] = UINT32_MAX;  // objects never share
    }
    stats_.unreferenced_vertices +=
        static_cast<std::uint64_t>(std::count(used.begin(), used.end(), 0));
    return {};
  }

 private:
  Scene& scene_;
  ReadStats& stats_;
  double tolerance_;
  std::vector<std::uint32_t> local_;  // raw vertex -> scene vertex, for the current object
  std::vector<Tri> tris_;
  std::vector<std::size_t> tri_face_;
  std::vector<std::uint32_t> referenced_;
  std::vector<Vec3> positions_;
  std::vector<std::uint32_t> out_id_;
};

ReadResult fail(Error e, ReadStats stats = {}) {
  ReadResult r;
  r.error = std::move(e);
  r.stats = stats;
  return r;
}

// The shared back end: `to_raw(i, raw)` parses input i into `raw`.
template <typename ToRaw>
ReadResult read_all(std::span<const std::string> names, const ReadOptions& options, ToRaw to_raw) {
  if (Error e = validate(options); !e.ok()) return fail(std::move(e));
  if (names.empty()) return fail(make_error(Status::kInvalidArgument, "", 0, "no input files"));
  ReadResult result;
  SceneBuilder builder(result.scene, result.stats, options.weld_tolerance);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    RawFile raw;
    if (Error e = to_raw(i, raw); !e.ok()) return fail(std::move(e), result.stats);
    result.scene.files.push_back(name);
    if (Error e = builder.add_file(static_cast<std::uint32_t>(i), name, raw); !e.ok()) {
      return fail(std::move(e), result.stats);
    }
  }
  if (result.scene.triangles.empty()) {
    return fail(make_error(Status::kNoTriangles, names.size() == 1 ? names[0] : std::string(), 0,
                           names.size() == 1 ? "the file holds no face"
                                             : "none of the " + std::to_string(names.size()) +
                                                   " files holds a face"),
                result.stats);
  }
  return result;
}

// A file's bytes from `load(i, storage, bytes)`, then its parser.
template <typename Load>
ReadResult read_files(std::span<const std::string> names, const ReadOptions& options, Load load) {
  std::string storage;
  return read_all(names, options, [&](std::size_t i, RawFile& raw) {
    std::string_view bytes;
    if (format_of(names[i]) != Format::kUnknown) {
      if (Error e = load(i, storage, bytes); !e.ok()) return e;
    }
    return parse(names[i], bytes, raw);
  });
}

// One mesh of arrays as a parsed file, checked as a parser checks its file.
Error raw_from_arrays(const MeshArrays& mesh, RawFile& raw) {
  const std::string& name = mesh.name;
  if (mesh.vertices.size() % 3 != 0 || mesh.triangles.size() % 3 != 0) {
    return make_error(Status::kBadCount, name, 0,
                      "the vertex and triangle arrays must hold 3 numbers per element, got " +
                          std::to_string(mesh.vertices.size()) + " and " +
                          std::to_string(mesh.triangles.size()));
  }
  const std::size_t nv = mesh.vertices.size() / 3;
  const std::size_t nt = mesh.triangles.size() / 3;
  if (nv >= UINT32_MAX || nt >= UINT32_MAX) {
    return make_error(Status::kBadCount, name, 0, "more than 2^32 - 1 vertices or triangles");
  }
  if (nt == 0) return make_error(Status::kNoTriangles, name, 0, "the mesh has no triangles");
  raw.vertices.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double x = mesh.vertices[3 * i + k];
      if (!std::isfinite(x)) {
        return make_error(Status::kNonFiniteCoordinate, name, 0,
                          "non-finite coordinate " + std::to_string(x), std::int64_t(i), "vertex");
      }
      raw.vertices[i][k] = x;
    }
  }
  RawObject object;
  object.name = name;
  object.corners.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t v = mesh.triangles[3 * t + k];
      if (v < 0 || static_cast<std::uint64_t>(v) >= nv) {
        return make_error(
            Status::kBadIndex, name, 0,
            "index " + std::to_string(v) + " out of range [0, " + std::to_string(nv) + ")",
            std::int64_t(t), "face");
      }
      object.corners.push_back(static_cast<std::uint32_t>(v));
    }
    object.add_face_end(std::int64_t(t), 0);
  }
  raw.objects.push_back(std::move(object));
  raw.raw_faces = nt;
  return {};
}

}  // namespace

ReadResult read_scene(std::span<const std::string> paths, const ReadOptions& options) {
  return no_throw<ReadResult>([&] {
    return read_files(paths, options,
                      [&](std::size_t i, std::string& storage, std::string_view& out) {
                        Error e = load_file(paths[i], storage);
                        out = storage;
                        return e;
                      });
  });
}

ReadResult read_scene_from_memory(const std::string& name, std::string_view bytes,
                                  const ReadOptions& options) {
  return no_throw<ReadResult>([&] {
    const std::string names[1] = {name};
    return read_files(std::span<const std::string>(names, 1), options,
                      [&](std::size_t, std::string&, std::string_view& out) {
                        out = bytes;
                        return Error{};
                      });
  });
}

ReadResult read_scene_from_arrays(std::span<const MeshArrays> meshes, const ReadOptions& options) {
  return no_throw<ReadResult>([&] {
    std::vector<std::string> names;
    for (const MeshArrays& m : meshes) names.push_back(m.name);
    return read_all(names, options,
                    [&](std::size_t i, RawFile& raw) { return raw_from_arrays(meshes[i], raw); });
  });
}

}  // namespace voronoi
