#include "voronoi/nrrd.h"

#include <array>
#include <bit>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <ostream>

#include "voronoi/output.h"

namespace voronoi {

namespace {

std::string number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

bool one_line(std::string_view s) { return s.find_first_of("\r\n") == std::string_view::npos; }

Error invalid(const std::string& path, std::string message) {
  return make_error(Status::kInvalidArgument, path, 0, std::move(message));
}

Error check_grid(const std::string& path, const GridSpec& grid, std::size_t count,
                 const NrrdOptions& options) {
  for (int k = 0; k < 3; ++k) {
    if (grid.dims[k] < 1) return invalid(path, "grid dimensions must be >= 1");
  }
  if (!(grid.spacing > 0.0) || !std::isfinite(grid.spacing)) {
    return invalid(path, "grid spacing must be positive and finite");
  }
  if (!grid.origin.allFinite()) return invalid(path, "grid origin must be finite");
  if (count != grid.size()) {
    return invalid(path, "got " + std::to_string(count) + " samples for a grid of " +
                             std::to_string(grid.size()));
  }
  if (!one_line(options.content)) return invalid(path, "content must be one line");
  for (const auto& [key, value] : options.key_values) {
    if (key.empty() || key.find(":=") != std::string::npos || !one_line(key) || !one_line(value)) {
      return invalid(path, "bad key/value '" + key + "'");
    }
  }
  return Error{};
}

template <class T>
Error write_samples(const std::string& path, const GridSpec& grid, std::span<const T> values,
                    std::string_view type, const NrrdOptions& options) {
  static_assert(sizeof(T) == 4);
  if (Error e = check_grid(path, grid, values.size(), options); !e.ok()) return e;
  const std::string header = nrrd_header(grid, type, options);
  return write_file_atomically(path, [&](std::ostream& out, Error&) {
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    if constexpr (std::endian::native == std::endian::little) {
      out.write(reinterpret_cast<const char*>(values.data()),
                static_cast<std::streamsize>(values.size() * sizeof(T)));
    } else {
      // Big-endian host: swap in blocks.
      std::vector<std::uint32_t> block;
      for (std::size_t i = 0; i < values.size(); i += 65536) {
        const std::size_t n = std::min<std::size_t>(65536, values.size() - i);
        block.resize(n);
        std::memcpy(block.data(), values.data() + i, n * 4);
        for (auto& w : block) w = __builtin_bswap32(w);
        out.write(reinterpret_cast<const char*>(block.data()), static_cast<std::streamsize>(n * 4));
      }
    }
    return static_cast<bool>(out);
  });
}

// ---- reading ----

struct Parser {
  const std::string& name;
  NrrdReadResult& result;

  bool fail(Status s, std::int64_t line, std::string message) {
    result.error = make_error(s, name, line, std::move(message));
    return false;
  }
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t j = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > j) out.push_back(s.substr(j, i - j));
  }
  return out;
}

bool parse_double(std::string_view s, double& x) {
  s = trim(s);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(x);
}

bool parse_int(std::string_view s, long long& x) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// "(a,b,c)" with optional blanks around the numbers.
bool parse_vector(std::string_view s, Vec3& v) {
  s = trim(s);
  if (s.size() < 2 || s.front() != '(' || s.back() != ')') return false;
  s = s.substr(1, s.size() - 2);
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = s.find(',');
    if ((k < 2) != (comma != std::string_view::npos)) return false;
    if (!parse_double(s.substr(0, comma), v[k])) return false;
    if (k < 2) s.remove_prefix(comma + 1);
  }
  return true;
}

}  // namespace

std::string nrrd_header(const GridSpec& grid, std::string_view type, const NrrdOptions& options) {
  const std::string h = number(grid.spacing);
  std::string s;
  s += "NRRD0004\n";
  s += "# Complete NRRD file format specification at:\n";
  s += "# http://teem.sourceforge.net/nrrd/format.html\n";
  s += "# Written by Vorotet. Unnamed 3D space: coordinates are scene coordinates.\n";
  if (!options.content.empty()) s += "content: " + options.content + "\n";
  s += "type: " + std::string(type) + "\n";
  s += "dimension: 3\n";
  s += "space dimension: 3\n";
  s += "sizes: " + std::to_string(grid.dims[0]) + " " + std::to_string(grid.dims[1]) + " " +
       std::to_string(grid.dims[2]) + "\n";
  s += "space directions: (" + h + ",0,0) (0," + h + ",0) (0,0," + h + ")\n";
  s += "kinds: domain domain domain\n";
  s += "endian: little\n";
  s += "encoding: raw\n";
  s += "space origin: (" + number(grid.origin.x()) + "," + number(grid.origin.y()) + "," +
       number(grid.origin.z()) + ")\n";
  for (const auto& [key, value] : options.key_values) s += key + ":=" + value + "\n";
  s += "\n";
  return s;
}

Error write_nrrd(const std::string& path, const GridSpec& grid, std::span<const float> values,
                 const NrrdOptions& options) {
  return write_samples(path, grid, values, "float", options);
}

Error write_nrrd(const std::string& path, const GridSpec& grid,
                 std::span<const std::uint32_t> values, const NrrdOptions& options) {
  return write_samples(path, grid, values, "uint32", options);
}

NrrdReadResult read_nrrd_from_memory(const std::string& name, std::string_view bytes) {
  NrrdReadResult result;
  Parser p{name, result};
  if (bytes.empty()) {
    p.fail(Status::kEmptyFile, 0, "file is empty");
    return result;
  }
  // Header lines up to the first empty one; '\n' or "\r\n" endings.
  std::size_t pos = 0;
  std::int64_t line_no = 0;
  auto next_line = [&](std::string_view& line) {
    const std::size_t nl = bytes.find('\n', pos);
    if (nl == std::string_view::npos) return false;
    line = bytes.substr(pos, nl - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = nl + 1;
    ++line_no;
    return true;
  };
  std::string_view line;
  if (!next_line(line) || line.size() != 8 || line.substr(0, 7) != "NRRD000" || line[7] < '1' ||
      line[7] > '5') {
    p.fail(Status::kNotAMesh, 1, "not a NRRD file (no NRRD0001..NRRD0005 magic line)");
    return result;
  }

  std::map<std::string, std::int64_t, std::less<>> seen;  // field -> line
  bool have_dimension = false, have_space_dimension = false;
  bool have_type = false, have_sizes = false, have_directions = false, have_origin = false;
  bool have_encoding = false, have_endian = false;
  bool big_endian = false;
  std::array<long long, 3> sizes{};
  Vec3 origin = Vec3::Zero();
  double spacing = 0.0;
  static const char* const kUnsupported[] = {
      "space",      "spacings",     "thicknesses", "axis mins",
      "axismins",   "axis maxs",    "axismaxs",    "centers",
      "centerings", "labels",       "units",       "space units",
      "min",        "max",          "old min",     "oldmin",
      "old max",    "oldmax",       "data file",   "datafile",
      "line skip",  "lineskip",     "byte skip",   "byteskip",
      "number",     "sample units", "sampleunits", "measurement frame",
      "block size", "blocksize"};

  bool ended = false;
  while (next_line(line)) {
    if (line.empty()) {
      ended = true;
      break;
    }
    if (line.front() == '#') continue;
    if (const std::size_t kv = line.find(":=");
        kv != std::string_view::npos && line.find(": ") > kv) {
      if (kv == 0) {
        p.fail(Status::kBadHeader, line_no, "key/value line with an empty key");
        return result;
      }
      result.key_values.emplace_back(std::string(line.substr(0, kv)),
                                     std::string(line.substr(kv + 2)));
      continue;
    }
    const std::size_t colon = line.find(": ");
    if (colon == std::string_view::npos || colon == 0) {
      p.fail(Status::kBadHeader, line_no, "expected 'field: description' or 'key:=value'");
      return result;
    }
    const std::string_view field = line.substr(0, colon);
    const std::string_view desc = trim(line.substr(colon + 2));
    for (const char* u : kUnsupported) {
      if (field == u) {
        p.fail(Status::kUnsupportedFormat, line_no,
               "field '" + std::string(field) + "' is valid NRRD but not supported here");
        return result;
      }
    }
    if (auto it = seen.find(field); it != seen.end()) {
      p.fail(Status::kBadHeader, line_no,
             "duplicate field '" + std::string(field) + "' (first on line " +
                 std::to_string(it->second) + ")");
      return result;
    }
    seen.emplace(std::string(field), line_no);
    auto need = [&](bool ok, const char* before) {
      if (!ok) {
        p.fail(Status::kBadHeader, line_no,
               "field '" + std::string(field) + "' must come after '" + before + "'");
      }
      return ok;
    };

    if (field == "type") {
      if (desc == "float") {
        result.type = NrrdType::kFloat;
      } else if (desc == "uint32" || desc == "uint32_t" || desc == "uint" ||
                 desc == "unsigned int") {
        result.type = NrrdType::kUInt32;
      } else {
        p.fail(Status::kUnsupportedFormat, line_no,
               "type '" + std::string(desc) + "' (only float and uint32 are supported)");
        return result;
      }
      have_type = true;
    } else if (field == "dimension") {
      long long d = 0;
      if (!parse_int(desc, d)) {
        p.fail(Status::kBadNumber, line_no, "dimension '" + std::string(desc) + "'");
        return result;
      }
      if (d != 3) {
        p.fail(Status::kUnsupportedFormat, line_no, "dimension " + std::to_string(d) + " (need 3)");
        return result;
      }
      have_dimension = true;
    } else if (field == "space dimension") {
      long long d = 0;
      if (!parse_int(desc, d)) {
        p.fail(Status::kBadNumber, line_no, "space dimension '" + std::string(desc) + "'");
        return result;
      }
      if (d != 3) {
        p.fail(Status::kUnsupportedFormat, line_no,
               "space dimension " + std::to_string(d) + " (need 3)");
        return result;
      }
      have_space_dimension = true;
    } else if (field == "sizes") {
      if (!need(have_dimension, "dimension")) return result;
      const auto tokens = split_ws(desc);
      if (tokens.size() != 3) {
        p.fail(Status::kBadCount, line_no, "sizes must hold 3 numbers");
        return result;
      }
      for (int k = 0; k < 3; ++k) {
        if (!parse_int(tokens[k], sizes[k])) {
          p.fail(Status::kBadNumber, line_no, "size '" + std::string(tokens[k]) + "'");
          return result;
        }
        if (sizes[k] < 1 || sizes[k] > INT_MAX) {
          p.fail(Status::kBadCount, line_no, "size " + std::to_string(sizes[k]) + " out of range");
          return result;
        }
      }
      have_sizes = true;
    } else if (field == "space directions") {
      if (!need(have_space_dimension, "space dimension") || !need(have_dimension, "dimension")) {
        return result;
      }
      const auto tokens = split_ws(desc);
      if (tokens.size() != 3) {
        p.fail(Status::kBadHeader, line_no, "space directions must hold 3 vectors");
        return result;
      }
      for (int k = 0; k < 3; ++k) {
        Vec3 v;
        if (tokens[k] == "none") {
          p.fail(Status::kUnsupportedFormat, line_no, "a 'none' space direction");
          return result;
        }
        if (!parse_vector(tokens[k], v)) {
          p.fail(Status::kBadNumber, line_no, "space direction '" + std::string(tokens[k]) + "'");
          return result;
        }
        const bool axis_aligned = v[(k + 1) % 3] == 0.0 && v[(k + 2) % 3] == 0.0 && v[k] > 0.0;
        if (!axis_aligned || (k > 0 && v[k] != spacing)) {
          p.fail(Status::kUnsupportedFormat, line_no,
                 "space directions must be (h,0,0) (0,h,0) (0,0,h) with one h > 0");
          return result;
        }
        spacing = v[k];
      }
      have_directions = true;
    } else if (field == "space origin") {
      if (!need(have_space_dimension, "space dimension")) return result;
      if (!parse_vector(desc, origin)) {
        p.fail(Status::kBadNumber, line_no, "space origin '" + std::string(desc) + "'");
        return result;
      }
      have_origin = true;
    } else if (field == "endian") {
      if (desc == "little") {
        big_endian = false;
      } else if (desc == "big") {
        big_endian = true;
      } else {
        p.fail(Status::kBadHeader, line_no, "endian '" + std::string(desc) + "'");
        return result;
      }
      have_endian = true;
    } else if (field == "encoding") {
      if (desc != "raw") {
        p.fail(Status::kUnsupportedFormat, line_no,
               "encoding '" + std::string(desc) + "' (only raw is supported)");
        return result;
      }
      have_encoding = true;
    } else if (field == "kinds") {
      if (!need(have_dimension, "dimension")) return result;
      const auto tokens = split_ws(desc);
      if (tokens.size() != 3) {
        p.fail(Status::kBadHeader, line_no, "kinds must hold 3 words");
        return result;
      }
      for (auto t : tokens) {
        if (t != "domain" && t != "space") {
          p.fail(Status::kUnsupportedFormat, line_no, "kind '" + std::string(t) + "'");
          return result;
        }
      }
    } else if (field == "content") {
      result.content = std::string(desc);
    } else {
      p.fail(Status::kBadHeader, line_no, "unknown field '" + std::string(field) + "'");
      return result;
    }
  }
  if (!ended) {
    p.fail(Status::kTruncated, line_no, "the header does not end (no blank line)");
    return result;
  }
  const std::pair<bool, const char*> required[] = {{have_type, "type"},
                                                   {have_dimension, "dimension"},
                                                   {have_space_dimension, "space dimension"},
                                                   {have_sizes, "sizes"},
                                                   {have_directions, "space directions"},
                                                   {have_origin, "space origin"},
                                                   {have_endian, "endian"},
                                                   {have_encoding, "encoding"}};
  for (const auto& [have, what] : required) {
    if (!have) {
      p.fail(Status::kBadHeader, line_no, std::string("missing field '") + what + "'");
      return result;
    }
  }

  // Data: exactly n samples of 4 bytes. Sizes are <= INT_MAX each, so n fits in 128 bits; compare
  // against the byte count before allocating anything.
  const std::size_t available = bytes.size() - pos;
  const unsigned __int128 n = static_cast<unsigned __int128>(sizes[0]) * sizes[1] *
                              static_cast<unsigned __int128>(sizes[2]);
  const unsigned __int128 expected = n * 4;
  if (expected > available) {
    p.fail(Status::kTruncated, line_no,
           "data part holds " + std::to_string(available) + " bytes, the header needs " +
               std::to_string(
                   static_cast<unsigned long long>(std::min<unsigned __int128>(expected, ~0ULL))));
    return result;
  }
  if (expected < available) {
    p.fail(Status::kBadCount, line_no,
           std::to_string(available - static_cast<std::size_t>(expected)) +
               " bytes after the data the header describes");
    return result;
  }
  const auto count = static_cast<std::size_t>(n);
  std::vector<std::uint32_t> words(count);
  std::memcpy(words.data(), bytes.data() + pos, count * 4);
  if (big_endian != (std::endian::native == std::endian::big)) {
    for (auto& w : words) w = __builtin_bswap32(w);
  }
  result.grid.dims = {static_cast<int>(sizes[0]), static_cast<int>(sizes[1]),
                      static_cast<int>(sizes[2])};
  result.grid.spacing = spacing;
  result.grid.origin = origin;
  if (result.type == NrrdType::kFloat) {
    result.values.resize(count);
    std::memcpy(result.values.data(), words.data(), count * 4);
  } else {
    result.ids = std::move(words);
  }
  return result;
}

NrrdReadResult read_nrrd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    NrrdReadResult r;
    r.error = make_error(Status::kFileNotFound, path, 0, "cannot open file");
    return r;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    NrrdReadResult r;
    r.error = make_error(Status::kIoError, path, 0, "read failed");
    return r;
  }
  return read_nrrd_from_memory(path, bytes);
}

}  // namespace voronoi
