// Shared pieces of the mesh readers: the raw polygon soup a parser produces, error helpers,
// locale-independent number parsing and endian-aware binary loads. See docs/input-formats.md.
#pragma once

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "voronoi/scene.h"
#include "voronoi/status.h"

namespace voronoi::detail {

/// The faces of one object of a file, as polygons over the file's raw vertex array.
struct RawObject {
  std::string name;
  std::vector<std::uint32_t> corners;     ///< raw vertex indices of all faces, concatenated
  std::vector<std::uint64_t> offsets{0};  ///< face f is corners[offsets[f], offsets[f+1])
  std::vector<std::int64_t> face_index;   ///< per face: 0-based face index in the file
  std::vector<std::int64_t> face_line;    ///< per face: 1-based line (ascii), 0 (binary)

  std::size_t face_count() const { return face_index.size(); }
  void add_face_end(std::int64_t index, std::int64_t line) {
    offsets.push_back(corners.size());
    face_index.push_back(index);
    face_line.push_back(line);
  }
};

/// What a parser hands over: the file's vertices (unwelded, all finite) and its objects, whose
/// corner indices are all valid (< vertices.size()).
struct RawFile {
  std::vector<Vec3> vertices;
  std::vector<RawObject> objects;
  std::uint64_t raw_faces = 0;  ///< faces (polygons) in the file
};

/// Printable excerpt of a token for messages (control bytes escaped, length capped).
inline std::string quote(std::string_view token) {
  std::string out = "'";
  const std::size_t cap = 32;
  for (std::size_t i = 0; i < token.size() && i < cap; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c < 0x20 || c >= 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (token.size() > cap) out += "...";
  out += "'";
  return out;
}

/// Parses a whole token as a double ("+" sign, "nan", "inf" accepted; "nan"/"inf" come back as
/// such so the caller can report them). Overflow gives +-inf, underflow +-0 or a denormal.
/// Returns false when the token is not a number.
inline bool parse_double(std::string_view tok, double& out) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && (*b == '-' || *b == '+')) return false;
  }
  if (b == e) return false;
  auto [p, ec] = std::from_chars(b, e, out, std::chars_format::general);
  if (p != e) return false;
  if (ec == std::errc::result_out_of_range) {
    // Overflow gives +-inf (the caller reports it as non-finite), underflow +-0. A negative
    // decimal exponent, or no exponent and a zero integer part, means underflow.
    const bool negative = *b == '-';
    const char* q = negative ? b + 1 : b;
    bool integer_part_zero = true;
    for (; q != e && *q != '.' && *q != 'e' && *q != 'E'; ++q) integer_part_zero &= *q == '0';
    while (q != e && *q != 'e' && *q != 'E') ++q;
    const bool tiny = q == e ? integer_part_zero : (q + 1 != e && q[1] == '-');
    const double inf = std::numeric_limits<double>::infinity();
    out = tiny ? (negative ? -0.0 : 0.0) : (negative ? -inf : inf);
    return true;
  }
  return ec == std::errc();
}

/// Parses a whole token as a decimal integer ("+" sign accepted). False when it is not an
/// integer or does not fit int64.
inline bool parse_int64(std::string_view tok, std::int64_t& out) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && *b == '-') return false;
  }
  if (b == e) return false;
  auto [p, ec] = std::from_chars(b, e, out, 10);
  return ec == std::errc() && p == e;
}

/// How many of `count` declared records to reserve room for: no more than the `remaining` bytes
/// can hold at `min_record_bytes` each (the smallest valid record), so a count that lies costs
/// at most a few times the file's size; vectors grow past it if the records really are there.
inline std::size_t reserve_count(std::uint64_t count, std::size_t remaining,
                                 std::size_t min_record_bytes) {
  return static_cast<std::size_t>(
      std::min<std::uint64_t>(count, remaining / std::max<std::size_t>(min_record_bytes, 1) + 1));
}

/// A value that is finite after conversion to double.
inline bool finite(double v) { return std::isfinite(v); }

/// Loads a trivially copyable scalar of type T from possibly unaligned bytes, byte-swapped when
/// `swap` (file endianness differs from the machine's).
template <typename T>
inline T load(const char* p, bool swap) {
  static_assert(sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8);
  if constexpr (sizeof(T) == 1) {
    T v;
    std::memcpy(&v, p, 1);
    return v;
  } else {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, p, sizeof(U));
    if (swap) {
      if constexpr (sizeof(U) == 2) u = static_cast<U>(__builtin_bswap16(u));
      if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
      if constexpr (sizeof(U) == 8) u = __builtin_bswap64(u);
    }
    return std::bit_cast<T>(u);
  }
}

/// True when the machine is little-endian (every platform we build on; checked, not assumed).
constexpr bool kHostLittleEndian = std::endian::native == std::endian::little;

/// Bytes that do not occur in text: a NUL or an ASCII control other than \t \n \v \f \r and ESC.
inline bool is_binary_byte(unsigned char c) {
  return c < 0x20 && c != '\t' && c != '\n' && c != '\v' && c != '\f' && c != '\r' && c != 0x1b;
}

/// Offset of the first binary byte in `bytes`, or npos when it is all text.
inline std::size_t find_binary_byte(std::string_view bytes) {
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (is_binary_byte(static_cast<unsigned char>(bytes[i]))) return i;
  }
  return std::string_view::npos;
}

/// Human-readable byte size, e.g. "10.0 GB".
std::string format_bytes(double bytes);

}  // namespace voronoi::detail
