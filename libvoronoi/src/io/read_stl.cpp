// Strict STL reader, ascii and binary. Binary is recognized by its size (84 + 50 n bytes for
// the n in its header), never by the "solid" prefix, which many binary exporters write too.
#include <string>

#include "detail/io_formats.h"
#include "detail/io_text.h"

namespace voronoi::detail {
namespace {

constexpr std::size_t kHeaderBytes = 84;  // 80-byte comment + uint32 triangle count
constexpr std::size_t kRecordBytes = 50;  // normal, 3 vertices (12 floats), uint16 attribute

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && (is_blank(bytes[i]) || bytes[i] == '\n')) ++i;
  return bytes.size() - i >= 5 && iequals(bytes.substr(i, 5), "solid") &&
         (bytes.size() - i == 5 || is_blank(bytes[i + 5]) || bytes[i + 5] == '\n');
}

Error parse_binary(std::string_view file, std::string_view stem, std::string_view bytes,
                   std::uint32_t n, RawFile& out) {
  out.vertices.reserve(std::size_t{3} * n);
  RawObject& obj = out.objects.emplace_back();
  obj.name = std::string(stem);
  obj.corners.reserve(std::size_t{3} * n);
  obj.offsets.reserve(std::size_t{n} + 1);
  obj.face_index.reserve(n);
  obj.face_line.reserve(n);
  const bool swap = !kHostLittleEndian;
  const char* p = bytes.data() + kHeaderBytes;
  for (std::uint32_t t = 0; t < n; ++t, p += kRecordBytes) {
    for (int k = 0; k < 3; ++k) {
      const char* q = p + 12 + 12 * k;
      const double x = load<float>(q, swap), y = load<float>(q + 4, swap),
                   z = load<float>(q + 8, swap);
      if (!finite(x) || !finite(y) || !finite(z)) {
        return make_error(Status::kNonFiniteCoordinate, file, 0,
                          "corner " + std::to_string(k) + " has a non-finite coordinate (" +
                              std::to_string(x) + ", " + std::to_string(y) + ", " +
                              std::to_string(z) + ")",
                          t, "face");
      }
      obj.corners.push_back(static_cast<std::uint32_t>(out.vertices.size()));
      out.vertices.emplace_back(x, y, z);
    }
    obj.add_face_end(t, 0);
  }
  out.raw_faces = n;
  return {};
}

Error parse_ascii(std::string_view file, std::string_view stem, std::string_view bytes,
                  RawFile& out) {
  TextCursor c(bytes, /*hash_comments=*/false);
  RawObject& obj = out.objects.emplace_back();
  obj.name = std::string(stem);
  std::int64_t facets = 0;
  std::int64_t facet_line = 0;

  auto truncated = [&](const char* expected) {
    return make_error(Status::kTruncated, file, c.line(),
                      std::string("the file ends where ") + expected + " was expected",
                      facet_line > 0 ? facets : -1, facet_line > 0 ? "face" : "");
  };
  auto expect = [&](std::string_view tok, const char* keyword, Error& err) {
    if (tok.empty()) {
      err = truncated(keyword);
      return false;
    }
    if (!iequals(tok, keyword)) {
      err = make_error(Status::kBadFace, file, c.line(),
                       std::string("expected '") + keyword + "', found " + quote(tok), facets,
                       "face");
      return false;
    }
    return true;
  };
  auto number = [&](double& v, bool coordinate, Error& err) {
    const std::string_view tok = c.next_token();
    if (tok.empty()) {
      err = truncated("a number");
      return false;
    }
    if (!parse_double(tok, v)) {
      // A cut file can end in the middle of a number; that is truncation, not a bad number.
      err = c.eof() && !c.ends_with_newline()
                ? truncated("a number")
                : make_error(Status::kBadNumber, file, c.line(), quote(tok) + " is not a number",
                             facets, "face");
      return false;
    }
    if (coordinate && !finite(v)) {
      err = make_error(Status::kNonFiniteCoordinate, file, c.line(),
                       "non-finite coordinate " + quote(tok), facets, "face");
      return false;
    }
    return true;
  };

  Error err;
  std::string_view tok = c.next_token();
  bool any_solid = false;
  while (!tok.empty()) {
    if (!iequals(tok, "solid")) {
      if (!any_solid) {
        return make_error(Status::kNotAMesh, file, c.line(),
                          "not an STL file: expected 'solid', found " + quote(tok));
      }
      return make_error(Status::kBadCount, file, c.line(),
                        "data after the last 'endsolid': " + quote(tok));
    }
    any_solid = true;
    c.rest_of_line();  // the solid's name
    for (;;) {
      tok = c.next_token();
      if (tok.empty()) return truncated("'facet' or 'endsolid'");
      if (iequals(tok, "endsolid")) {
        c.rest_of_line();
        break;
      }
      if (!expect(tok, "facet", err)) {
        if (err.status == Status::kBadFace) {
          err.message = "expected 'facet' or 'endsolid', found " + quote(tok);
        }
        return err;
      }
      facet_line = c.line();
      double normal[3], xyz[3];
      if (!expect(c.next_token(), "normal", err)) return err;
      for (double& v : normal) {
        if (!number(v, /*coordinate=*/false, err)) return err;  // nan normals are common
      }
      if (!expect(c.next_token(), "outer", err) || !expect(c.next_token(), "loop", err)) {
        return err;
      }
      for (int k = 0; k < 3; ++k) {
        tok = c.next_token();
        if (k > 0 && iequals(tok, "endloop")) {
          return make_error(Status::kBadFace, file, c.line(),
                            "facet has " + std::to_string(k) + " vertices, needs 3", facets,
                            "face");
        }
        if (!expect(tok, "vertex", err)) return err;
        for (double& v : xyz) {
          if (!number(v, /*coordinate=*/true, err)) return err;
        }
        obj.corners.push_back(static_cast<std::uint32_t>(out.vertices.size()));
        out.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
      }
      tok = c.next_token();
      if (iequals(tok, "vertex")) {
        return make_error(Status::kBadFace, file, c.line(),
                          "facet has more than 3 vertices (STL facets are triangles)", facets,
                          "face");
      }
      if (!expect(tok, "endloop", err) || !expect(c.next_token(), "endfacet", err)) return err;
      if (out.vertices.size() >= UINT32_MAX - 3) {
        return make_error(Status::kBadCount, file, c.line(),
                          "more than 2^32 - 2 vertices are not supported");
      }
      obj.add_face_end(facets, facet_line);
      ++facets;
      facet_line = 0;
    }
    tok = c.next_token();
  }
  if (!any_solid) return make_error(Status::kEmptyFile, file, 0, "no data (only blanks)");
  out.raw_faces = static_cast<std::uint64_t>(facets);
  return {};
}

}  // namespace

Error parse_stl(std::string_view file, std::string_view stem, std::string_view bytes,
                RawFile& out) {
  const bool text = find_binary_byte(bytes) == std::string_view::npos;
  if (bytes.size() >= kHeaderBytes) {
    const std::uint64_t n = load<std::uint32_t>(bytes.data() + 80, !kHostLittleEndian);
    const std::uint64_t expected = kHeaderBytes + kRecordBytes * n;
    if (bytes.size() == expected) return parse_binary(file, stem, bytes, n, out);
    if (!(text && starts_with_solid(strip_bom(bytes)))) {
      if (text) {
        return make_error(Status::kNotAMesh, file, 0,
                          "not an STL file: no 'solid' keyword for ascii STL, and the size (" +
                              std::to_string(bytes.size()) +
                              " bytes) is not 84 + 50 n for binary STL");
      }
      const std::uint64_t records = bytes.size() - kHeaderBytes;
      const std::string declared = "the binary STL header declares " + std::to_string(n) +
                                   " triangles (" + format_bytes(static_cast<double>(expected)) +
                                   ")";
      if (expected < bytes.size()) {
        return make_error(Status::kBadCount, file, 0,
                          declared + ", but the file holds " +
                              std::to_string(bytes.size() - expected) + " more bytes than that");
      }
      // Fewer bytes than declared: a count beyond one triangle per byte is a lie (or not an
      // STL at all); anything less looks like a file cut short.
      if (n > records) {
        return make_error(
            Status::kBadCount, file, 0,
            declared + ", but the file has only " + std::to_string(bytes.size()) + " bytes");
      }
      return make_error(Status::kTruncated, file, 0,
                        declared + ", but the file ends after " + std::to_string(bytes.size()) +
                            " bytes (in triangle " + std::to_string(records / kRecordBytes) + ")",
                        static_cast<std::int64_t>(records / kRecordBytes), "face");
    }
  } else if (!(text && starts_with_solid(strip_bom(bytes)))) {
    if (text) {
      return make_error(Status::kNotAMesh, file, 0,
                        "not an STL file: no 'solid' keyword, and too short (" +
                            std::to_string(bytes.size()) + " bytes) for binary STL");
    }
    return make_error(Status::kTruncated, file, 0,
                      "the file ends after " + std::to_string(bytes.size()) +
                          " bytes, inside the 84-byte binary STL header");
  }
  return parse_ascii(file, stem, strip_bom(bytes), out);
}

}  // namespace voronoi::detail
