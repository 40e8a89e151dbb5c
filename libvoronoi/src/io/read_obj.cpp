// Strict Wavefront OBJ reader: geometry (v, f) and groups (o, g); everything else is skipped.
#include <string>
#include <unordered_map>

#include "detail/io_formats.h"
#include "detail/io_text.h"

namespace voronoi::detail {
namespace {

constexpr int kMaxVertexValues = 7;  // x y z [w] or x y z r g b [a]

}  // namespace

Error parse_obj(std::string_view file, std::string_view stem, std::string_view bytes,
                RawFile& out) {
  bytes = strip_bom(bytes);
  if (const std::size_t at = find_binary_byte(bytes); at != std::string_view::npos) {
    return make_error(Status::kNotAMesh, file, 0,
                      "binary data (byte " + std::to_string(static_cast<unsigned char>(bytes[at])) +
                          " at offset " + std::to_string(at) + ") in an ascii OBJ file");
  }
  TextCursor c(bytes, /*hash_comments=*/true);
  std::unordered_map<std::string, std::size_t> object_of_name;
  std::string current_name(stem);
  std::size_t current = SIZE_MAX;  // object of current_name, created at its first face
  std::int64_t faces = 0, vertex_lines = 0, data_lines = 0;
  const bool cut_last_line = !bytes.empty() && bytes.back() != '\n';

  while (c.next_data_line()) {
    ++data_lines;
    const std::int64_t line = c.line();
    const std::string_view kw = c.token();
    if (kw == "v") {
      double xyz[3];
      int values = 0;
      for (std::string_view tok = c.token(); !tok.empty(); tok = c.token(), ++values) {
        double value;
        if (!parse_double(tok, value)) {
          return make_error(Status::kBadNumber, file, line,
                            "vertex value " + quote(tok) + " is not a number",
                            static_cast<std::int64_t>(out.vertices.size()), "vertex");
        }
        if (values < 3) {
          if (!finite(value)) {
            return make_error(Status::kNonFiniteCoordinate, file, line,
                              "non-finite coordinate " + quote(tok),
                              static_cast<std::int64_t>(out.vertices.size()), "vertex");
          }
          xyz[values] = value;
        }
      }
      if (values < 3 || values > kMaxVertexValues) {
        const bool cut = values < 3 && c.eof() && cut_last_line;
        return make_error(cut ? Status::kTruncated : Status::kBadNumber, file, line,
                          cut ? "the file ends in the middle of this line"
                              : "vertex line holds " + std::to_string(values) +
                                    " values (x y z, then at most 4 more)",
                          static_cast<std::int64_t>(out.vertices.size()), "vertex");
      }
      if (out.vertices.size() >= UINT32_MAX - 1) {
        return make_error(Status::kBadCount, file, line,
                          "more than 2^32 - 2 vertices are not supported");
      }
      out.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
      ++vertex_lines;
    } else if (kw == "f") {
      if (current == SIZE_MAX) {
        auto [it, inserted] = object_of_name.try_emplace(current_name, out.objects.size());
        if (inserted) out.objects.emplace_back().name = current_name;
        current = it->second;
      }
      RawObject& obj = out.objects[current];
      const std::size_t begin = obj.corners.size();
      const std::int64_t defined = static_cast<std::int64_t>(out.vertices.size());
      std::int64_t corners = 0;
      for (std::string_view tok = c.token(); !tok.empty(); tok = c.token(), ++corners) {
        // v, v/vt, v//vn or v/vt/vn; only v is used, vt and vn must be integers when present.
        std::string_view parts[3];
        std::size_t nparts = 0;
        std::string_view rest = tok;
        for (;;) {
          const std::size_t slash = rest.find('/');
          if (nparts == 3) {
            nparts = 4;
            break;
          }
          parts[nparts++] = rest.substr(0, slash);
          if (slash == std::string_view::npos) break;
          rest.remove_prefix(slash + 1);
        }
        std::int64_t v = 0, ignored = 0;
        bool ok = nparts <= 3 && parse_int64(parts[0], v);
        for (std::size_t k = 1; ok && k < nparts; ++k) {
          ok = parts[k].empty() || parse_int64(parts[k], ignored);
        }
        if (!ok) {
          obj.corners.resize(begin);
          return make_error(Status::kBadNumber, file, line,
                            "face corner " + quote(tok) + " is not v, v/vt, v//vn or v/vt/vn",
                            faces, "face");
        }
        std::int64_t index = 0;
        if (v > 0) {
          index = v - 1;  // checked against the final vertex count after the last line
          if (index >= static_cast<std::int64_t>(UINT32_MAX) - 1) {
            obj.corners.resize(begin);
            return make_error(Status::kBadIndex, file, line,
                              "index " + std::to_string(v) + " out of range", faces, "face");
          }
        } else if (v < 0) {
          index = defined + v;  // relative: -1 is the last vertex defined so far
          if (index < 0) {
            obj.corners.resize(begin);
            return make_error(Status::kBadIndex, file, line,
                              "relative index " + std::to_string(v) + " reaches before the " +
                                  "first vertex (" + std::to_string(defined) +
                                  " vertices defined so far)",
                              faces, "face");
          }
        } else {
          obj.corners.resize(begin);
          return make_error(Status::kBadIndex, file, line,
                            "index 0 is invalid (OBJ indices start at 1; negative ones count "
                            "back from the last vertex)",
                            faces, "face");
        }
        obj.corners.push_back(static_cast<std::uint32_t>(index));
      }
      if (corners < 3) {
        obj.corners.resize(begin);
        const bool cut = c.eof() && cut_last_line;
        return make_error(
            cut ? Status::kTruncated : Status::kBadFace, file, line,
            cut ? "the file ends in the middle of this line"
                : "face has " + std::to_string(corners) + " corners, needs at least 3",
            faces, "face");
      }
      obj.add_face_end(faces, line);
      ++faces;
    } else if (kw == "o" || kw == "g") {
      const std::string_view name = c.rest_of_line();
      current_name = name.empty() ? std::string(stem) : std::string(name);
      current = SIZE_MAX;
    }
    // vt, vn, vp, usemtl, mtllib, s, l, p and other statements carry no geometry we use.
    c.next_line();
  }

  if (data_lines == 0) {
    return make_error(Status::kEmptyFile, file, 0, "no data (only blanks or comments)");
  }
  if (vertex_lines == 0 && faces == 0) {
    return make_error(Status::kNotAMesh, file, 0,
                      "not an OBJ mesh: no vertex ('v') or face ('f') statements");
  }
  // Positive indices may refer to vertices defined later; check them all now. Report the first
  // offending face in file order.
  const std::int64_t nv = static_cast<std::int64_t>(out.vertices.size());
  std::int64_t bad_face = -1, bad_line = 0, bad_index = 0;
  for (const RawObject& obj : out.objects) {
    for (std::size_t f = 0; f < obj.face_count(); ++f) {
      if (bad_face >= 0 && obj.face_index[f] > bad_face) break;
      for (std::uint64_t k = obj.offsets[f]; k < obj.offsets[f + 1]; ++k) {
        if (obj.corners[k] >= nv) {
          bad_face = obj.face_index[f];
          bad_line = obj.face_line[f];
          bad_index = static_cast<std::int64_t>(obj.corners[k]) + 1;
          break;
        }
      }
    }
  }
  if (bad_face >= 0) {
    return make_error(Status::kBadIndex, file, bad_line,
                      "index " + std::to_string(bad_index) + " out of range [1, " +
                          std::to_string(nv) + "] (the file has " + std::to_string(nv) +
                          " vertices)",
                      bad_face, "face");
  }
  out.raw_faces = static_cast<std::uint64_t>(faces);
  return {};
}

}  // namespace voronoi::detail
