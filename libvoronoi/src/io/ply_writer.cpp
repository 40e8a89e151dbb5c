#include "voronoi/ply_writer.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <ostream>
#include <set>
#include <type_traits>

#include "voronoi/output.h"

namespace voronoi {

namespace {

constexpr std::uint64_t kMaxCount =
    static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max());

Error invalid(std::string message) {
  return make_error(Status::kInvalidArgument, std::move(message));
}

std::size_t value_count(const PlyValues& v) {
  return std::visit([](const auto& values) { return values.size(); }, v);
}

const char* type_name(const PlyValues& v) {
  switch (v.index()) {
    case 0:
      return "int";
    case 1:
      return "uint";
    case 2:
      return "float";
    default:
      return "double";
  }
}

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

Error check_properties(const std::vector<PlyProperty>& props, std::size_t count,
                       const char* element, std::set<std::string> reserved) {
  for (const PlyProperty& p : props) {
    if (!valid_name(p.name)) {
      return invalid(std::string("PLY ") + element + " property name '" + p.name +
                     "' is not a token of letters, digits and '_'");
    }
    if (!reserved.insert(p.name).second) {
      return invalid(std::string("PLY ") + element + " property '" + p.name +
                     "' is defined twice or clashes with a built-in property");
    }
    if (value_count(p.values) != count) {
      return invalid(std::string("PLY ") + element + " property '" + p.name + "' has " +
                     std::to_string(value_count(p.values)) + " values for " +
                     std::to_string(count) + " elements");
    }
  }
  return Error{};
}

// Appends the little-endian bytes of a trivially copyable scalar.
template <typename T>
void put(std::string& out, T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  out.append(bytes, sizeof(T));
}

void put_property(std::string& out, const PlyValues& v, std::size_t i) {
  std::visit([&](const auto& values) { put(out, values[i]); }, v);
}

void header_properties(std::string& h, const std::vector<PlyProperty>& props) {
  for (const PlyProperty& p : props) {
    h += "property ";
    h += type_name(p.values);
    h += " " + p.name + "\n";
  }
}

}  // namespace

void PlySoup::add_face(std::initializer_list<std::uint32_t> corners) {
  if (face_offsets.empty()) face_offsets.push_back(0);
  face_indices.insert(face_indices.end(), corners.begin(), corners.end());
  face_offsets.push_back(static_cast<std::uint32_t>(face_indices.size()));
}

void PlySoup::add_face(const std::vector<std::uint32_t>& corners) {
  if (face_offsets.empty()) face_offsets.push_back(0);
  face_indices.insert(face_indices.end(), corners.begin(), corners.end());
  face_offsets.push_back(static_cast<std::uint32_t>(face_indices.size()));
}

Error validate_ply_soup(const PlySoup& soup) {
  const std::size_t nv = soup.vertices.size();
  const std::size_t nf = soup.face_count();
  const std::size_t ne = soup.edges.size();
  if (nv > kMaxCount || nf > kMaxCount || ne > kMaxCount || soup.face_indices.size() > kMaxCount) {
    return invalid("PLY soup too large for int32 indices");
  }
  for (std::size_t i = 0; i < nv; ++i) {
    if (!soup.vertices[i].allFinite()) {
      return invalid("PLY vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  if (Error e = check_properties(soup.vertex_properties, nv, "vertex", {"x", "y", "z"}); !e.ok()) {
    return e;
  }
  if (!soup.face_offsets.empty()) {
    if (soup.face_offsets.front() != 0 || soup.face_offsets.back() != soup.face_indices.size()) {
      return invalid("PLY face offsets must start at 0 and end at the number of face indices");
    }
    for (std::size_t f = 0; f < nf; ++f) {
      const std::uint32_t b = soup.face_offsets[f];
      const std::uint32_t e = soup.face_offsets[f + 1];
      if (e < b || e - b < 3) {
        return invalid("PLY face " + std::to_string(f) + " has fewer than three corners");
      }
    }
  } else if (!soup.face_indices.empty()) {
    return invalid("PLY face indices given without face offsets");
  }
  for (std::size_t k = 0; k < soup.face_indices.size(); ++k) {
    if (soup.face_indices[k] >= nv) {
      return invalid("PLY face corner " + std::to_string(k) + " refers to vertex " +
                     std::to_string(soup.face_indices[k]) + " of " + std::to_string(nv));
    }
  }
  if (Error e = check_properties(soup.face_properties, nf, "face", {"vertex_indices"}); !e.ok()) {
    return e;
  }
  for (std::size_t k = 0; k < ne; ++k) {
    if (soup.edges[k][0] >= nv || soup.edges[k][1] >= nv) {
      return invalid("PLY edge " + std::to_string(k) + " refers to a vertex out of range");
    }
  }
  if (Error e = check_properties(soup.edge_properties, ne, "edge", {"vertex1", "vertex2"});
      !e.ok()) {
    return e;
  }
  for (const std::string& c : soup.comments) {
    if (c.find_first_of("\r\n") != std::string::npos) {
      return invalid("PLY comment holds a line break");
    }
  }
  return Error{};
}

namespace {

// Encodes a validated soup. With `sink` set, the buffer is flushed to it every megabyte so large
// soups are not held twice in memory; without, everything stays in `out`.
void encode_valid(const PlySoup& soup, std::string& out, std::ostream* sink) {
  constexpr std::size_t kFlushBytes = std::size_t{1} << 20;
  auto maybe_flush = [&] {
    if (sink != nullptr && out.size() >= kFlushBytes) {
      sink->write(out.data(), static_cast<std::streamsize>(out.size()));
      out.clear();
    }
  };
  const std::size_t nv = soup.vertices.size();
  const std::size_t nf = soup.face_count();
  const std::size_t ne = soup.edges.size();
  bool wide_lists = false;  // a face with more than 255 corners needs an int count
  for (std::size_t f = 0; f < nf; ++f) {
    if (soup.face_offsets[f + 1] - soup.face_offsets[f] > 255) wide_lists = true;
  }
  const bool as_float = soup.coordinates == PlyCoordinates::kFloat;

  out = "ply\nformat binary_little_endian 1.0\n";
  for (const std::string& c : soup.comments) out += "comment " + c + "\n";
  out += "element vertex " + std::to_string(nv) + "\n";
  for (const char* axis : {"x", "y", "z"}) {
    out += std::string("property ") + (as_float ? "float " : "double ") + axis + "\n";
  }
  header_properties(out, soup.vertex_properties);
  if (!soup.face_offsets.empty()) {
    out += "element face " + std::to_string(nf) + "\n";
    out += wide_lists ? "property list int int vertex_indices\n"
                      : "property list uchar int vertex_indices\n";
    header_properties(out, soup.face_properties);
  }
  if (ne > 0) {
    out += "element edge " + std::to_string(ne) + "\n";
    out += "property int vertex1\nproperty int vertex2\n";
    header_properties(out, soup.edge_properties);
  }
  out += "end_header\n";

  for (std::size_t i = 0; i < nv; ++i) {
    for (int a = 0; a < 3; ++a) {
      if (as_float) {
        put(out, static_cast<float>(soup.vertices[i][a]));
      } else {
        put(out, soup.vertices[i][a]);
      }
    }
    for (const PlyProperty& p : soup.vertex_properties) put_property(out, p.values, i);
    maybe_flush();
  }
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t b = soup.face_offsets[f];
    const std::uint32_t e = soup.face_offsets[f + 1];
    if (wide_lists) {
      put(out, static_cast<std::int32_t>(e - b));
    } else {
      put(out, static_cast<std::uint8_t>(e - b));
    }
    for (std::uint32_t k = b; k < e; ++k) put(out, static_cast<std::int32_t>(soup.face_indices[k]));
    for (const PlyProperty& p : soup.face_properties) put_property(out, p.values, f);
    maybe_flush();
  }
  for (std::size_t k = 0; k < ne; ++k) {
    put(out, static_cast<std::int32_t>(soup.edges[k][0]));
    put(out, static_cast<std::int32_t>(soup.edges[k][1]));
    for (const PlyProperty& p : soup.edge_properties) put_property(out, p.values, k);
    maybe_flush();
  }
  if (sink != nullptr) {
    sink->write(out.data(), static_cast<std::streamsize>(out.size()));
    out.clear();
  }
}

}  // namespace

Error encode_ply(const PlySoup& soup, std::string& out) {
  out.clear();
  if (Error e = validate_ply_soup(soup); !e.ok()) return e;
  encode_valid(soup, out, nullptr);
  return Error{};
}

Error write_ply(const std::string& path, const PlySoup& soup) {
  if (Error e = validate_ply_soup(soup); !e.ok()) {
    e.file = path;
    return e;
  }
  return write_file_atomically(path, [&](std::ostream& os, Error&) {
    std::string buffer;
    encode_valid(soup, buffer, &os);
    return static_cast<bool>(os);
  });
}

}  // namespace voronoi
