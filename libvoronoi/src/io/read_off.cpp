// Strict OFF reader (Geomview Object File Format, ascii).
#include <string>

#include "detail/io_formats.h"
#include "detail/io_text.h"

namespace voronoi::detail {
namespace {

constexpr std::size_t kMaxFaceColorValues = 4;  // r g b a, or one colormap index

// Splits an OFF keyword like "STCNOFF" into its prefix letters. False if it is not one.
bool parse_keyword(std::string_view kw, std::string& prefix) {
  if (kw.size() < 3 || kw.substr(kw.size() - 3) != "OFF") return false;
  std::string_view p = kw.substr(0, kw.size() - 3);
  prefix.clear();
  while (!p.empty()) {
    if (p.substr(0, 2) == "ST") {
      prefix += "ST";
      p.remove_prefix(2);
    } else if (p[0] == 'C' || p[0] == 'N' || p[0] == '4' || p[0] == 'n') {
      prefix += p[0];
      p.remove_prefix(1);
    } else {
      return false;
    }
  }
  return true;
}

}  // namespace

Error parse_off(std::string_view file, std::string_view stem, std::string_view bytes,
                RawFile& out) {
  bytes = strip_bom(bytes);
  TextCursor c(bytes, /*hash_comments=*/true);
  if (!c.next_data_line()) {
    return make_error(Status::kEmptyFile, file, 0, "no data (only blanks or comments)");
  }
  const std::int64_t keyword_line = c.line();
  const std::string_view kw = c.token();
  std::string prefix;
  if (!parse_keyword(kw, prefix)) {
    return make_error(
        Status::kNotAMesh, file, keyword_line,
        "not an OFF file: expected the keyword OFF (or COFF, NOFF, ...), found " + quote(kw));
  }
  if (prefix.find_first_of("4n") != std::string::npos) {
    return make_error(Status::kUnsupportedFormat, file, keyword_line,
                      "OFF variant " + quote(kw) +
                          " (homogeneous or n-dimensional coordinates) is not supported");
  }
  // The counts may follow the keyword on its line, else they are on the next data line.
  if (c.at_eol()) {
    c.next_line();
    if (!c.next_data_line()) {
      return make_error(Status::kTruncated, file, c.line(),
                        "the file ends after the OFF keyword, before the counts line");
    }
  } else {
    // Peek: "OFF BINARY" declares binary data.
    TextCursor peek = c;
    if (iequals(peek.token(), "BINARY")) {
      return make_error(Status::kUnsupportedFormat, file, keyword_line,
                        "binary OFF is not supported (convert it to ascii OFF or PLY)");
    }
  }
  if (const std::size_t at = find_binary_byte(bytes); at != std::string_view::npos) {
    return make_error(Status::kNotAMesh, file, 0,
                      "binary data (byte " + std::to_string(static_cast<unsigned char>(bytes[at])) +
                          " at offset " + std::to_string(at) + ") in an ascii OFF file");
  }

  const std::int64_t counts_line = c.line();
  std::int64_t counts[3] = {0, 0, 0};
  int ncounts = 0;
  for (std::string_view tok = c.token(); !tok.empty(); tok = c.token()) {
    if (ncounts == 3) {
      return make_error(Status::kBadHeader, file, counts_line,
                        "the counts line holds more than three values (vertices faces edges)");
    }
    if (!parse_int64(tok, counts[ncounts])) {
      return make_error(Status::kBadNumber, file, counts_line,
                        "count " + quote(tok) + " is not an integer");
    }
    if (counts[ncounts] < 0) {
      return make_error(Status::kBadCount, file, counts_line,
                        "negative count " + std::to_string(counts[ncounts]));
    }
    ++ncounts;
  }
  if (ncounts < 2) {
    if (c.eof() && !c.ends_with_newline()) {
      return make_error(Status::kTruncated, file, counts_line, "the file ends in the counts line");
    }
    return make_error(Status::kBadHeader, file, counts_line,
                      "the counts line must hold the vertex, face and edge counts");
  }
  c.next_line();
  const std::int64_t nv = counts[0], nf = counts[1];
  // Every vertex or face takes at least two bytes ("0\n"); more than that cannot be real, and
  // nothing is reserved from a count before this check.
  const std::uint64_t room = c.remaining() / 2 + 1;
  if (static_cast<std::uint64_t>(nv) > room || static_cast<std::uint64_t>(nf) > room ||
      static_cast<std::uint64_t>(nv + nf) > room) {
    return make_error(Status::kBadCount, file, counts_line,
                      "the header declares " + std::to_string(nv) + " vertices and " +
                          std::to_string(nf) + " faces, but only " + std::to_string(c.remaining()) +
                          " bytes follow");
  }
  if (nv >= static_cast<std::int64_t>(UINT32_MAX)) {
    return make_error(Status::kBadCount, file, counts_line,
                      "more than 2^32 - 2 vertices are not supported");
  }

  // Data ran out before the declared elements: a cut last line means truncation, a complete
  // one means the count is wrong (or the file lost whole lines).
  auto ran_out = [&](std::int64_t have, std::int64_t want, const char* what) {
    const std::string msg = "the file ends after " + std::to_string(have) + " of the " +
                            std::to_string(want) + " " + what + " the header declares";
    return make_error(c.ends_with_newline() ? Status::kBadCount : Status::kTruncated, file,
                      c.line(), msg);
  };
  // A record line that stops early: truncated if it is the unterminated last line.
  auto short_line = [&](Status otherwise, std::string msg, std::int64_t element, const char* kind) {
    const bool cut = c.eof() && !c.ends_with_newline();
    return make_error(cut ? Status::kTruncated : otherwise, file, c.line(),
                      cut ? "the file ends in the middle of this line" : std::move(msg), element,
                      kind);
  };

  // The smallest vertex line is "0 0 0\n", the smallest face line "3 0 0 0\n".
  out.vertices.reserve(reserve_count(static_cast<std::uint64_t>(nv), c.remaining(), 6));
  for (std::int64_t i = 0; i < nv; ++i) {
    if (!c.next_data_line()) return ran_out(i, nv, "vertices");
    double xyz[3];
    for (int k = 0; k < 3; ++k) {
      const std::string_view tok = c.token();
      if (tok.empty()) {
        return short_line(Status::kBadNumber,
                          "vertex line holds " + std::to_string(k) + " coordinates, needs 3", i,
                          "vertex");
      }
      if (!parse_double(tok, xyz[k])) {
        return make_error(Status::kBadNumber, file, c.line(),
                          "coordinate " + quote(tok) + " is not a number", i, "vertex");
      }
      if (!finite(xyz[k])) {
        return make_error(Status::kNonFiniteCoordinate, file, c.line(),
                          "non-finite coordinate " + quote(tok), i, "vertex");
      }
    }
    // Normals, colors or texture coordinates may follow; they must still be numbers.
    for (std::string_view tok = c.token(); !tok.empty(); tok = c.token()) {
      double ignored;
      if (!parse_double(tok, ignored)) {
        return make_error(Status::kBadNumber, file, c.line(),
                          "value " + quote(tok) + " after the coordinates is not a number", i,
                          "vertex");
      }
    }
    out.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
    c.next_line();
  }

  RawObject& obj = out.objects.emplace_back();
  obj.name = std::string(stem);
  const std::size_t nf_room = reserve_count(static_cast<std::uint64_t>(nf), c.remaining(), 8);
  obj.corners.reserve(nf_room * 3);
  obj.offsets.reserve(nf_room + 1);
  obj.face_index.reserve(nf_room);
  obj.face_line.reserve(nf_room);
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!c.next_data_line()) return ran_out(f, nf, "faces");
    const std::int64_t line = c.line();
    const std::string_view count_tok = c.token();
    std::int64_t n = 0;
    if (!parse_int64(count_tok, n)) {
      return make_error(Status::kBadNumber, file, line,
                        "corner count " + quote(count_tok) + " is not an integer", f, "face");
    }
    if (n < 3) {
      return make_error(Status::kBadFace, file, line,
                        "face has " + std::to_string(n) + " corners, needs at least 3", f, "face");
    }
    for (std::int64_t k = 0; k < n; ++k) {
      const std::string_view tok = c.token();
      if (tok.empty()) {
        return short_line(Status::kBadFace,
                          "face declares " + std::to_string(n) + " corners but its line holds " +
                              std::to_string(k) + " indices",
                          f, "face");
      }
      std::int64_t index = 0;
      if (!parse_int64(tok, index)) {
        return make_error(Status::kBadNumber, file, line,
                          "vertex index " + quote(tok) + " is not an integer", f, "face");
      }
      if (index < 0 || index >= nv) {
        return make_error(
            Status::kBadIndex, file, line,
            "index " + std::to_string(index) + " out of range [0, " + std::to_string(nv) + ")", f,
            "face");
      }
      obj.corners.push_back(static_cast<std::uint32_t>(index));
    }
    // A face color may follow: a colormap index or 3-4 components.
    std::size_t extra = 0;
    for (std::string_view tok = c.token(); !tok.empty(); tok = c.token()) {
      double ignored;
      if (!parse_double(tok, ignored)) {
        return make_error(Status::kBadNumber, file, line,
                          "value " + quote(tok) + " after the face's indices is not a number", f,
                          "face");
      }
      ++extra;
    }
    if (extra > kMaxFaceColorValues) {
      return make_error(Status::kBadFace, file, line,
                        "face line holds " + std::to_string(extra) + " values after its " +
                            std::to_string(n) + " indices (a color has at most 4)",
                        f, "face");
    }
    obj.add_face_end(f, line);
    c.next_line();
  }
  if (c.next_data_line()) {
    return make_error(Status::kBadCount, file, c.line(),
                      "data after the " + std::to_string(nv) + " vertices and " +
                          std::to_string(nf) + " faces the header declares: " + quote(c.token()));
  }
  out.raw_faces = static_cast<std::uint64_t>(nf);
  return {};
}

}  // namespace voronoi::detail
