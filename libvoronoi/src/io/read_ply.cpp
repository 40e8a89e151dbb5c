// Strict PLY reader: ascii, binary_little_endian and binary_big_endian. Reads vertex x, y, z
// (any scalar type) and the face list vertex_indices / vertex_index (any integer types); every
// other property and element is skipped, lists included.
#include <algorithm>
#include <string>
#include <type_traits>
#include <unordered_set>

#include "detail/io_formats.h"
#include "detail/io_text.h"

namespace voronoi::detail {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool parse_type(std::string_view name, PlyType& t) {
  struct Entry {
    std::string_view name;
    PlyType type;
  };
  static constexpr Entry kTypes[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const Entry& e : kTypes) {
    if (e.name == name) {
      t = e.type;
      return true;
    }
  }
  return false;
}

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

bool is_integer(PlyType t) { return t != PlyType::kFloat32 && t != PlyType::kFloat64; }

// Range of an integer type.
void integer_range(PlyType t, std::int64_t& lo, std::int64_t& hi) {
  switch (t) {
    case PlyType::kInt8:
      lo = -128, hi = 127;
      return;
    case PlyType::kUint8:
      lo = 0, hi = 255;
      return;
    case PlyType::kInt16:
      lo = -32768, hi = 32767;
      return;
    case PlyType::kUint16:
      lo = 0, hi = 65535;
      return;
    case PlyType::kInt32:
      lo = INT32_MIN, hi = INT32_MAX;
      return;
    case PlyType::kUint32:
      lo = 0, hi = UINT32_MAX;
      return;
    default:
      lo = 0, hi = 0;
      return;
  }
}

// Reads one binary scalar of type t as an Out: a double holds every PLY type exactly; an integer
// Out holds the integer types (0 for a float type, which the caller has refused).
template <typename Out>
Out load_as(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::kInt8:
      return static_cast<Out>(load<std::int8_t>(p, swap));
    case PlyType::kUint8:
      return static_cast<Out>(load<std::uint8_t>(p, swap));
    case PlyType::kInt16:
      return static_cast<Out>(load<std::int16_t>(p, swap));
    case PlyType::kUint16:
      return static_cast<Out>(load<std::uint16_t>(p, swap));
    case PlyType::kInt32:
      return static_cast<Out>(load<std::int32_t>(p, swap));
    case PlyType::kUint32:
      return static_cast<Out>(load<std::uint32_t>(p, swap));
    case PlyType::kFloat32:
      if constexpr (std::is_floating_point_v<Out>) return load<float>(p, swap);
      return 0;
    case PlyType::kFloat64:
      if constexpr (std::is_floating_point_v<Out>) return load<double>(p, swap);
      return 0;
  }
  return 0;
}
double load_value(const char* p, PlyType t, bool swap) { return load_as<double>(p, t, swap); }
std::int64_t load_integer(const char* p, PlyType t, bool swap) {
  return load_as<std::int64_t>(p, t, swap);
}

enum class Role { kSkip, kX, kY, kZ, kFaceIndices };

struct Property {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // lists only
  PlyType type = PlyType::kFloat32;      // the scalar, or the list items
  Role role = Role::kSkip;
  std::int64_t line = 0;  // header line
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::int64_t line = 0;  // header line
  std::vector<Property> properties;
};

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  // first byte after the end_header line
  std::int64_t data_line = 0;   // its line number (ascii)
  int vertex_element = -1;
  int face_element = -1;
};

class PlyReader {
 public:
  PlyReader(std::string_view file, std::string_view bytes) : file_(file), bytes_(bytes) {}

  Error read(std::string_view stem, RawFile& out);

 private:
  Error parse_header(Header& h);
  Error read_ascii(const Header& h, RawFile& out, RawObject& obj);
  Error read_binary(const Header& h, RawFile& out, RawObject& obj);

  Error error(Status s, std::int64_t line, std::string msg, std::int64_t element = -1,
              std::string_view kind = {}) const {
    return make_error(s, file_, line, std::move(msg), element, kind);
  }

  std::string_view file_;
  std::string_view bytes_;
};

Error PlyReader::parse_header(Header& h) {
  std::size_t pos = 0;
  std::int64_t line = 0;
  bool have_format = false;
  std::unordered_set<std::string> element_names, property_names;  // of the current element
  // Next header line (without '\n' and trailing blanks); false when the text has no more '\n'.
  auto next = [&](std::string_view& out_line) {
    const std::size_t nl = bytes_.find('\n', pos);
    if (nl == std::string_view::npos) return false;
    out_line = bytes_.substr(pos, nl - pos);
    while (!out_line.empty() && is_blank(out_line.back())) out_line.remove_suffix(1);
    pos = nl + 1;
    ++line;
    return true;
  };
  std::string_view l;
  if (!next(l) || l != "ply") {
    // The magic is the first line "ply"; a file cut inside it is still recognizable.
    if (bytes_.find('\n') == std::string_view::npos && bytes_.size() <= 4 &&
        std::string_view("ply\r").substr(0, bytes_.size()) == bytes_) {
      return error(Status::kTruncated, 1, "the file ends inside the PLY header");
    }
    return error(Status::kNotAMesh, 1, "not a PLY file: the first line is not 'ply'");
  }
  for (;;) {
    if (!next(l)) {
      return error(Status::kTruncated, line + 1,
                   "the file ends inside the PLY header (no "
                   "'end_header' line)");
    }
    if (find_binary_byte(l) != std::string_view::npos) {
      return error(Status::kBadHeader, line, "binary bytes in the PLY header");
    }
    TextCursor c(l, /*hash_comments=*/false);
    const std::string_view kw = c.token();
    if (kw.empty() || kw == "comment" || kw == "obj_info") continue;
    if (kw == "end_header") {
      if (!c.at_eol()) return error(Status::kBadHeader, line, "text after 'end_header'");
      break;
    }
    if (kw == "format") {
      if (have_format) return error(Status::kBadHeader, line, "a second 'format' line");
      const std::string_view fmt = c.token();
      const std::string_view version = c.token();
      if (fmt == "ascii") {
        h.format = Format::kAscii;
      } else if (fmt == "binary_little_endian") {
        h.format = Format::kBinaryLittle;
      } else if (fmt == "binary_big_endian") {
        h.format = Format::kBinaryBig;
      } else {
        return error(Status::kUnsupportedFormat, line, "unknown PLY format " + quote(fmt));
      }
      if (version != "1.0" && version != "1") {
        return error(Status::kUnsupportedFormat, line,
                     "unsupported PLY version " + quote(version) + " (1.0 expected)");
      }
      if (!c.at_eol()) return error(Status::kBadHeader, line, "text after the format version");
      have_format = true;
      continue;
    }
    if (!have_format) {
      return error(Status::kBadHeader, line, "expected the 'format' line, found " + quote(kw));
    }
    if (kw == "element") {
      Element& e = h.elements.emplace_back();
      e.name = std::string(c.token());
      e.line = line;
      const std::string_view count = c.token();
      std::int64_t n = 0;
      if (e.name.empty() || count.empty() || !c.at_eol()) {
        return error(Status::kBadHeader, line, "an element line is 'element NAME COUNT'");
      }
      if (!parse_int64(count, n)) {
        return error(Status::kBadNumber, line,
                     "element count " + quote(count) + " is not an integer");
      }
      if (n < 0) return error(Status::kBadCount, line, "negative element count");
      e.count = static_cast<std::uint64_t>(n);
      if (!element_names.insert(e.name).second) {
        return error(Status::kBadHeader, line, "a second element named " + quote(e.name));
      }
      property_names.clear();
      continue;
    }
    if (kw == "property") {
      if (h.elements.empty()) {
        return error(Status::kBadHeader, line, "a property before any element");
      }
      Element& e = h.elements.back();
      Property p;
      p.line = line;
      std::string_view t = c.token();
      if (t == "list") {
        p.is_list = true;
        const std::string_view ct = c.token();
        if (!parse_type(ct, p.count_type)) {
          return error(Status::kUnsupportedProperty, line,
                       "unknown or unsupported list count type " + quote(ct));
        }
        if (!is_integer(p.count_type)) {
          return error(Status::kUnsupportedProperty, line,
                       "list count type " + quote(ct) + " is not an integer type");
        }
        t = c.token();
      }
      if (!parse_type(t, p.type)) {
        return error(Status::kUnsupportedProperty, line,
                     "unknown or unsupported property type " + quote(t));
      }
      p.name = std::string(c.token());
      if (p.name.empty() || !c.at_eol()) {
        return error(Status::kBadHeader, line,
                     "a property line is 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
      }
      if (!property_names.insert(p.name).second) {
        return error(Status::kBadHeader, line, "a second property named " + quote(p.name));
      }
      e.properties.push_back(std::move(p));
      continue;
    }
    return error(Status::kBadHeader, line, "unknown PLY header keyword " + quote(kw));
  }
  if (!have_format) return error(Status::kBadHeader, line, "the header has no 'format' line");
  h.data_offset = pos;
  h.data_line = line + 1;

  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    Element& e = h.elements[i];
    if (e.properties.empty() && e.count > 0) {
      return error(Status::kBadHeader, e.line, "element " + quote(e.name) + " has no properties");
    }
    if (e.name == "vertex") {
      h.vertex_element = static_cast<int>(i);
      const char* axes = "xyz";
      for (int a = 0; a < 3; ++a) {
        auto it = std::find_if(e.properties.begin(), e.properties.end(), [&](const Property& p) {
          return p.name == std::string(1, axes[a]);
        });
        if (it == e.properties.end()) {
          return error(Status::kBadHeader, e.line,
                       std::string("the vertex element has no property ") + axes[a]);
        }
        if (it->is_list) {
          return error(Status::kUnsupportedProperty, it->line,
                       std::string("vertex property ") + axes[a] + " is a list, not a scalar");
        }
        it->role = static_cast<Role>(static_cast<int>(Role::kX) + a);
      }
    } else if (e.name == "face") {
      h.face_element = static_cast<int>(i);
      Property* indices = nullptr;
      for (Property& p : e.properties) {
        if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
        if (indices != nullptr) {
          return error(Status::kBadHeader, e.line,
                       "the face element has both vertex_indices and vertex_index");
        }
        indices = &p;
      }
      if (indices == nullptr) {
        return error(Status::kBadHeader, e.line,
                     "the face element has no vertex_indices (or vertex_index) list");
      }
      if (!indices->is_list) {
        return error(Status::kUnsupportedProperty, indices->line,
                     "face property " + indices->name + " is a scalar, not a list");
      }
      if (!is_integer(indices->type)) {
        return error(Status::kUnsupportedProperty, indices->line,
                     "face property " + indices->name + " is a list of floats, not integers");
      }
      indices->role = Role::kFaceIndices;
    }
  }
  if (h.face_element >= 0 && h.vertex_element < 0) {
    return error(Status::kBadHeader, h.elements[h.face_element].line,
                 "a face element but no vertex element");
  }
  if (h.vertex_element < 0 && h.face_element < 0) {
    return error(Status::kNotAMesh, 0, "the PLY file has neither a vertex nor a face element");
  }
  const Element& v = h.elements[h.vertex_element];
  if (v.count >= UINT32_MAX - 1) {
    return error(Status::kBadCount, v.line, "more than 2^32 - 2 vertices are not supported");
  }
  return {};
}

Error PlyReader::read_ascii(const Header& h, RawFile& out, RawObject& obj) {
  TextCursor c(bytes_.substr(h.data_offset), /*hash_comments=*/false, h.data_line);
  if (const std::size_t at = find_binary_byte(bytes_.substr(h.data_offset));
      at != std::string_view::npos) {
    return error(
        Status::kNotAMesh, 0,
        "binary data (offset " + std::to_string(h.data_offset + at) + ") in an ascii PLY file");
  }
  for (const Element& e : h.elements) {
    const bool is_vertex = &e == &h.elements[h.vertex_element];
    const bool is_face = h.face_element >= 0 && &e == &h.elements[h.face_element];
    // A record takes at least two bytes ("0\n"); reserve nothing before this check.
    if (e.count > c.remaining() / 2 + 1) {
      return error(Status::kBadCount, e.line,
                   "the header declares " + std::to_string(e.count) + " " + e.name +
                       " elements, but only " + std::to_string(c.remaining()) + " bytes follow");
    }
    // The smallest record holds one digit and a blank per value, three indices for a face.
    const std::size_t room =
        reserve_count(e.count, c.remaining(), 2 * e.properties.size() + (is_face ? 6 : 0));
    if (is_vertex) out.vertices.reserve(room);
    if (is_face) {
      obj.face_index.reserve(room);
      obj.face_line.reserve(room);
      obj.offsets.reserve(room + 1);
      obj.corners.reserve(room * 3);
    }
    const char* kind = is_vertex ? "vertex" : is_face ? "face" : e.name.c_str();
    for (std::uint64_t i = 0; i < e.count; ++i) {
      const std::int64_t element = static_cast<std::int64_t>(i);
      if (!c.next_data_line()) {
        return error(c.ends_with_newline() ? Status::kBadCount : Status::kTruncated, c.line(),
                     "the file ends after " + std::to_string(i) + " of the " +
                         std::to_string(e.count) + " " + e.name + " elements the header declares");
      }
      const std::int64_t line = c.line();
      auto missing = [&](const Property& p) {
        const bool cut = c.eof() && !c.ends_with_newline();
        return error(cut ? Status::kTruncated : Status::kBadNumber, line,
                     cut ? "the file ends in the middle of this line"
                         : "the line ends before property " + quote(p.name),
                     element, kind);
      };
      double xyz[3] = {0, 0, 0};
      for (const Property& p : e.properties) {
        if (!p.is_list) {
          const std::string_view tok = c.token();
          if (tok.empty()) return missing(p);
          double value = 0;
          if (is_integer(p.type)) {
            std::int64_t iv = 0, lo = 0, hi = 0;
            integer_range(p.type, lo, hi);
            if (!parse_int64(tok, iv) || iv < lo || iv > hi) {
              return error(Status::kBadNumber, line,
                           "value " + quote(tok) + " of property " + quote(p.name) +
                               " is not an integer of its type",
                           element, kind);
            }
            value = static_cast<double>(iv);
          } else {
            if (!parse_double(tok, value)) {
              return error(
                  Status::kBadNumber, line,
                  "value " + quote(tok) + " of property " + quote(p.name) + " is not a number",
                  element, kind);
            }
            if (p.type == PlyType::kFloat32) value = static_cast<float>(value);
          }
          if (p.role != Role::kSkip) {
            if (!finite(value)) {
              return error(Status::kNonFiniteCoordinate, line,
                           "non-finite coordinate " + quote(tok), element, kind);
            }
            xyz[static_cast<int>(p.role) - static_cast<int>(Role::kX)] = value;
          }
          continue;
        }
        const std::string_view count_tok = c.token();
        if (count_tok.empty()) return missing(p);
        std::int64_t n = 0, lo = 0, hi = 0;
        integer_range(p.count_type, lo, hi);
        if (!parse_int64(count_tok, n) || n < lo || n > hi) {
          return error(Status::kBadNumber, line,
                       "list length " + quote(count_tok) + " of property " + quote(p.name) +
                           " is not an integer of its count type",
                       element, kind);
        }
        if (n < 0) {
          return error(p.role == Role::kFaceIndices ? Status::kBadFace : Status::kBadCount, line,
                       "negative list length " + std::to_string(n), element, kind);
        }
        if (p.role == Role::kFaceIndices && n < 3) {
          return error(Status::kBadFace, line,
                       "face has " + std::to_string(n) + " corners, needs at least 3", element,
                       kind);
        }
        std::int64_t item_lo = 0, item_hi = 0;
        if (is_integer(p.type)) integer_range(p.type, item_lo, item_hi);
        for (std::int64_t k = 0; k < n; ++k) {
          const std::string_view tok = c.token();
          if (tok.empty()) {
            const bool cut = c.eof() && !c.ends_with_newline();
            if (p.role == Role::kFaceIndices) obj.corners.resize(obj.offsets.back());
            return error(cut ? Status::kTruncated : Status::kBadNumber, line,
                         cut ? "the file ends in the middle of this line"
                             : "list " + quote(p.name) + " declares " + std::to_string(n) +
                                   " items but the line holds " + std::to_string(k),
                         element, kind);
          }
          if (is_integer(p.type)) {
            std::int64_t iv = 0;
            if (!parse_int64(tok, iv) || iv < item_lo || iv > item_hi) {
              return error(Status::kBadNumber, line,
                           "item " + quote(tok) + " of list " + quote(p.name) +
                               " is not an integer of its type",
                           element, kind);
            }
            if (p.role == Role::kFaceIndices) {
              if (iv < 0) {
                return error(Status::kBadIndex, line, "negative vertex index " + std::to_string(iv),
                             element, kind);
              }
              obj.corners.push_back(static_cast<std::uint32_t>(iv));
            }
          } else {
            double ignored;
            if (!parse_double(tok, ignored)) {
              return error(Status::kBadNumber, line,
                           "item " + quote(tok) + " of list " + quote(p.name) + " is not a number",
                           element, kind);
            }
          }
        }
      }
      if (!c.at_eol()) {
        return error(Status::kBadCount, line,
                     "the line holds more values than element " + quote(e.name) +
                         " declares: " + quote(c.token()),
                     element, kind);
      }
      if (is_vertex) out.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
      if (is_face) obj.add_face_end(element, line);
      c.next_line();
    }
  }
  if (c.next_data_line()) {
    return error(Status::kBadCount, c.line(),
                 "data after the elements the header declares: " + quote(c.token()));
  }
  return {};
}

Error PlyReader::read_binary(const Header& h, RawFile& out, RawObject& obj) {
  const bool file_little = h.format == Format::kBinaryLittle;
  const bool swap = file_little != kHostLittleEndian;
  const char* p = bytes_.data() + h.data_offset;
  const char* const end = bytes_.data() + bytes_.size();
  for (const Element& e : h.elements) {
    const bool is_vertex = &e == &h.elements[h.vertex_element];
    const bool is_face = h.face_element >= 0 && &e == &h.elements[h.face_element];
    const char* kind = is_vertex ? "vertex" : is_face ? "face" : e.name.c_str();
    std::size_t min_size = 0;
    bool fixed = true;
    for (const Property& q : e.properties) {
      min_size += q.is_list ? type_size(q.count_type) : type_size(q.type);
      fixed &= !q.is_list;
    }
    if (e.count == 0) continue;
    const std::size_t remaining = static_cast<std::size_t>(end - p);
    // Check the count against the bytes left before reserving anything: more records than
    // bytes is a lie; more than fit (at their smallest) means the file was cut short.
    if (e.count > remaining) {
      return error(Status::kBadCount, e.line,
                   "the header declares " + std::to_string(e.count) + " " + e.name +
                       " elements (at least " +
                       format_bytes(static_cast<double>(e.count) * static_cast<double>(min_size)) +
                       "), but only " + std::to_string(remaining) + " bytes remain");
    }
    if (e.count > remaining / min_size) {
      const std::uint64_t fit = remaining / min_size;
      return error(Status::kTruncated, 0,
                   "the file ends inside element " + quote(e.name) + " (" +
                       std::to_string(e.count) + " declared, at most " + std::to_string(fit) +
                       " fit in the " + std::to_string(remaining) + " bytes left)",
                   static_cast<std::int64_t>(fit), kind);
    }
    // A face record holds at least three indices.
    std::size_t record = min_size;
    for (const Property& q : e.properties) {
      if (q.role == Role::kFaceIndices) record += 3 * type_size(q.type);
    }
    const std::size_t room = reserve_count(e.count, remaining, record);
    if (is_vertex) out.vertices.reserve(room);
    if (is_face) {
      obj.face_index.reserve(room);
      obj.face_line.reserve(room);
      obj.offsets.reserve(room + 1);
      obj.corners.reserve(room * 3);
    }
    if (fixed && is_vertex) {
      // Fast path: fixed-size vertex records.
      std::size_t offset[3] = {0, 0, 0};
      PlyType type[3] = {PlyType::kFloat32, PlyType::kFloat32, PlyType::kFloat32};
      std::size_t at = 0;
      for (const Property& q : e.properties) {
        if (q.role != Role::kSkip) {
          const int a = static_cast<int>(q.role) - static_cast<int>(Role::kX);
          offset[a] = at;
          type[a] = q.type;
        }
        at += type_size(q.type);
      }
      for (std::uint64_t i = 0; i < e.count; ++i, p += min_size) {
        double xyz[3];
        for (int a = 0; a < 3; ++a) {
          xyz[a] = load_value(p + offset[a], type[a], swap);
          if (!finite(xyz[a])) {
            return error(
                Status::kNonFiniteCoordinate, 0,
                std::string("non-finite coordinate ") + "xyz"[a] + " = " + std::to_string(xyz[a]),
                static_cast<std::int64_t>(i), kind);
          }
        }
        out.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
      }
      continue;
    }
    if (fixed) {
      p += e.count * min_size;  // checked above
      continue;
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
      const std::int64_t element = static_cast<std::int64_t>(i);
      auto cut = [&]() {
        if (is_face) obj.corners.resize(obj.offsets.back());
        return error(Status::kTruncated, 0,
                     "the file ends inside this element (" + std::to_string(e.count) + " " +
                         e.name + " elements declared)",
                     element, kind);
      };
      double xyz[3] = {0, 0, 0};
      for (const Property& q : e.properties) {
        if (!q.is_list) {
          const std::size_t size = type_size(q.type);
          if (static_cast<std::size_t>(end - p) < size) return cut();
          if (q.role != Role::kSkip) {
            const double value = load_value(p, q.type, swap);
            if (!finite(value)) {
              return error(Status::kNonFiniteCoordinate, 0,
                           "non-finite coordinate " + std::to_string(value), element, kind);
            }
            xyz[static_cast<int>(q.role) - static_cast<int>(Role::kX)] = value;
          }
          p += size;
          continue;
        }
        const std::size_t count_size = type_size(q.count_type);
        if (static_cast<std::size_t>(end - p) < count_size) return cut();
        const std::int64_t n = load_integer(p, q.count_type, swap);
        p += count_size;
        if (n < 0) {
          return error(q.role == Role::kFaceIndices ? Status::kBadFace : Status::kBadCount, 0,
                       "negative list length " + std::to_string(n), element, kind);
        }
        if (q.role == Role::kFaceIndices && n < 3) {
          return error(Status::kBadFace, 0,
                       "face has " + std::to_string(n) + " corners, needs at least 3", element,
                       kind);
        }
        const std::size_t item_size = type_size(q.type);
        if (static_cast<std::uint64_t>(n) > static_cast<std::size_t>(end - p) / item_size) {
          return cut();
        }
        if (q.role == Role::kFaceIndices) {
          for (std::int64_t k = 0; k < n; ++k, p += item_size) {
            const std::int64_t index = load_integer(p, q.type, swap);
            if (index < 0) {
              obj.corners.resize(obj.offsets.back());
              return error(Status::kBadIndex, 0, "negative vertex index " + std::to_string(index),
                           element, kind);
            }
            obj.corners.push_back(static_cast<std::uint32_t>(index));
          }
        } else {
          p += static_cast<std::size_t>(n) * item_size;
        }
      }
      if (is_vertex) {
        out.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
      }
      if (is_face) obj.add_face_end(element, 0);
    }
  }
  if (p != end) {
    return error(Status::kBadCount, 0,
                 std::to_string(end - p) + " bytes after the elements the header declares");
  }
  return {};
}

Error PlyReader::read(std::string_view stem, RawFile& out) {
  Header h;
  if (Error e = parse_header(h); !e.ok()) return e;
  RawObject& obj = out.objects.emplace_back();
  obj.name = std::string(stem);
  Error e = h.format == Format::kAscii ? read_ascii(h, out, obj) : read_binary(h, out, obj);
  if (!e.ok()) return e;
  // Indices against the vertex count (the face element may come first).
  const std::uint64_t nv = out.vertices.size();
  for (std::size_t f = 0; f < obj.face_count(); ++f) {
    for (std::uint64_t k = obj.offsets[f]; k < obj.offsets[f + 1]; ++k) {
      if (obj.corners[k] >= nv) {
        return error(Status::kBadIndex, obj.face_line[f],
                     "index " + std::to_string(obj.corners[k]) + " out of range [0, " +
                         std::to_string(nv) + ")",
                     obj.face_index[f], "face");
      }
    }
  }
  out.raw_faces = obj.face_count();
  return {};
}

}  // namespace

Error parse_ply(std::string_view file, std::string_view stem, std::string_view bytes,
                RawFile& out) {
  return PlyReader(file, strip_bom(bytes)).read(stem, out);
}

}  // namespace voronoi::detail
