// NRRD output: exact header text (viewer conventions), bit-exact round trips, atomic failure,
// and a strict reader that rejects what it cannot represent.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <unistd.h>

#include "common/fixtures.h"
#include "voronoi/nrrd.h"

using namespace voronoi;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  const fs::path d =
      fs::path(::testing::TempDir()) / ("vorotet_nrrd_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

GridSpec small_grid() {
  GridSpec g;
  g.origin = Vec3(-1.5, 0.1, 1.0 / 3.0);
  g.spacing = 0.1;
  g.dims = {11, 7, 5};
  return g;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A header followed by `data_bytes` zero bytes.
std::string file_with(std::string_view header, std::size_t data_bytes) {
  return std::string(header) + std::string(data_bytes, '\0');
}

const char* kHeader =
    "NRRD0004\n"
    "type: float\n"
    "dimension: 3\n"
    "space dimension: 3\n"
    "sizes: 2 3 4\n"
    "space directions: (0.5,0,0) (0,0.5,0) (0,0,0.5)\n"
    "kinds: domain domain domain\n"
    "endian: little\n"
    "encoding: raw\n"
    "space origin: (1,2,3)\n"
    "\n";

// Replaces the first occurrence of `from` in kHeader.
std::string edited(std::string_view from, std::string_view to) {
  std::string h = kHeader;
  const auto at = h.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  h.replace(at, from.size(), to);
  return h;
}

}  // namespace

TEST(Nrrd, HeaderText) {
  NrrdOptions o;
  o.content = "signed distance";
  o.key_values = {{"vorotet_sites", "12"}};
  const std::string h = nrrd_header(small_grid(), "float", o);
  EXPECT_EQ(h,
            "NRRD0004\n"
            "# Complete NRRD file format specification at:\n"
            "# http://teem.sourceforge.net/nrrd/format.html\n"
            "# Written by Vorotet. Unnamed 3D space: coordinates are scene coordinates.\n"
            "content: signed distance\n"
            "type: float\n"
            "dimension: 3\n"
            "space dimension: 3\n"
            "sizes: 11 7 5\n"
            "space directions: (0.10000000000000001,0,0) (0,0.10000000000000001,0) "
            "(0,0,0.10000000000000001)\n"
            "kinds: domain domain domain\n"
            "endian: little\n"
            "encoding: raw\n"
            "space origin: (-1.5,0.10000000000000001,0.33333333333333331)\n"
            "vorotet_sites:=12\n"
            "\n");
  // ParaView/Slicer: an unnamed space, so no reader flips axes.
  EXPECT_EQ(h.find("\nspace:"), std::string::npos);
  EXPECT_NE(nrrd_header(small_grid(), "uint32").find("\ntype: uint32\n"), std::string::npos);
}

TEST(Nrrd, FloatRoundTripIsBitExact) {
  const std::uint64_t seed = vorotet_test::seed_for("Nrrd.FloatRoundTripIsBitExact");
  std::mt19937_64 rng(seed);
  GridSpec g = small_grid();
  g.origin = Vec3(std::nextafter(1e-3, 1.0), -123456.789, 7e-300);
  g.spacing = std::nextafter(1.0 / 7.0, 0.0);
  std::vector<float> v(g.size());
  std::uniform_real_distribution<float> u(-10.f, 10.f);
  for (float& x : v) x = u(rng);
  v[0] = std::numeric_limits<float>::quiet_NaN();
  v[1] = std::numeric_limits<float>::infinity();
  v[2] = -0.0f;
  v[3] = std::numeric_limits<float>::denorm_min();
  const fs::path p = temp_dir() / "field.nrrd";
  NrrdOptions o;
  o.content = "distance";
  o.key_values = {{"a", "b c"}, {"x y", ""}};
  const Error e = write_nrrd(p.string(), g, std::span<const float>(v), o);
  ASSERT_TRUE(e.ok()) << e.describe();

  // Layout: header, then x-fastest little-endian samples.
  const std::string bytes = slurp(p);
  const std::string header = nrrd_header(g, "float", o);
  ASSERT_EQ(bytes.size(), header.size() + 4 * v.size());
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  std::uint32_t w;
  std::memcpy(&w, bytes.data() + header.size() + 4 * 5, 4);
  if (std::endian::native == std::endian::big) w = __builtin_bswap32(w);
  EXPECT_EQ(std::bit_cast<float>(w), v[5]);

  const NrrdReadResult r = read_nrrd(p.string());
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.type, NrrdType::kFloat);
  EXPECT_EQ(r.grid.dims, g.dims);
  EXPECT_TRUE(same_bits(r.grid.spacing, g.spacing));
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(same_bits(r.grid.origin[k], g.origin[k])) << k;
  ASSERT_EQ(r.values.size(), v.size());
  EXPECT_EQ(std::memcmp(r.values.data(), v.data(), 4 * v.size()), 0);
  EXPECT_TRUE(r.ids.empty());
  EXPECT_EQ(r.content, "distance");
  EXPECT_EQ(r.key_values, o.key_values);
  // Sample (i, j, k) sits at index i + nx (j + ny k) and at grid.point(i, j, k).
  EXPECT_EQ(r.grid.point(3, 2, 1), g.origin + g.spacing * Vec3(3, 2, 1));
}

TEST(Nrrd, SiteIdRoundTrip) {
  GridSpec g = small_grid();
  g.dims = {12, 1, 3};
  std::vector<std::uint32_t> ids(g.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::uint32_t>(i * 2654435761u);
  ids[4] = kNoSite;
  const fs::path p = temp_dir() / "sites.nrrd";
  ASSERT_TRUE(write_nrrd(p.string(), g, ids).ok());  // a vector picks the uint32 overload
  const NrrdReadResult r = read_nrrd(p.string());
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.type, NrrdType::kUInt32);
  EXPECT_EQ(r.ids, ids);
  EXPECT_TRUE(r.values.empty());
  EXPECT_NE(slurp(p).find("\ntype: uint32\n"), std::string::npos);
}

TEST(Nrrd, InvalidWritesLeaveTargetUntouched) {
  const fs::path p = temp_dir() / "keep.nrrd";
  { std::ofstream(p) << "old contents"; }
  const GridSpec g = small_grid();
  std::vector<float> v(g.size(), 1.0f);
  auto status = [&](const GridSpec& grid, std::size_t n, const NrrdOptions& o = {}) {
    return write_nrrd(p.string(), grid, std::span<const float>(v.data(), n), o).status;
  };
  EXPECT_EQ(status(g, v.size() - 1), Status::kInvalidArgument);
  GridSpec bad = g;
  bad.spacing = 0.0;
  EXPECT_EQ(status(bad, v.size()), Status::kInvalidArgument);
  bad = g;
  bad.spacing = std::numeric_limits<double>::infinity();
  EXPECT_EQ(status(bad, v.size()), Status::kInvalidArgument);
  bad = g;
  bad.origin.y() = std::nan("");
  EXPECT_EQ(status(bad, v.size()), Status::kInvalidArgument);
  bad = g;
  bad.dims = {0, 7, 5};
  EXPECT_EQ(status(bad, 0), Status::kInvalidArgument);
  NrrdOptions o;
  o.content = "two\nlines";
  EXPECT_EQ(status(g, v.size(), o), Status::kInvalidArgument);
  o = {};
  o.key_values = {{"k:=", "v"}};
  EXPECT_EQ(status(g, v.size(), o), Status::kInvalidArgument);
  o.key_values = {{"", "v"}};
  EXPECT_EQ(status(g, v.size(), o), Status::kInvalidArgument);
  EXPECT_EQ(slurp(p), "old contents");

  const Error e =
      write_nrrd((temp_dir() / "no_such_dir" / "x.nrrd").string(), g, std::span<const float>(v));
  EXPECT_EQ(e.status, Status::kIoError);
  // No temporary left behind beside the target.
  for (const auto& entry : fs::directory_iterator(temp_dir())) {
    EXPECT_EQ(entry.path().extension(), ".nrrd") << entry.path();
  }
}

TEST(Nrrd, ReaderAcceptsTheDialect) {
  NrrdReadResult r = read_nrrd_from_memory("ok.nrrd", file_with(kHeader, 4 * 24));
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.grid.dims, (std::array<int, 3>{2, 3, 4}));
  EXPECT_EQ(r.grid.spacing, 0.5);
  EXPECT_EQ(r.grid.origin, Vec3(1, 2, 3));
  // CRLF line endings, synonyms, comments, blanks around vector entries, kinds "space".
  std::string h = edited("type: float", "type: unsigned int");
  h = h.substr(0, h.find("space origin")) + "# note\nspace origin: ( 1 , 2 , 3 )\n\n";
  std::string crlf;
  for (char c : h) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  r = read_nrrd_from_memory("crlf.nrrd", file_with(crlf, 4 * 24));
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.type, NrrdType::kUInt32);
  EXPECT_EQ(r.grid.origin, Vec3(1, 2, 3));
  // Big-endian data is swapped.
  std::string big = file_with(edited("endian: little", "endian: big"), 4 * 24);
  const std::size_t data = big.size() - 4 * 24;
  big[data + 0] = 0x3f;  // 1.0f = 0x3f800000
  big[data + 1] = static_cast<char>(0x80);
  r = read_nrrd_from_memory("big.nrrd", big);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.values[0], 1.0f);
  EXPECT_TRUE(read_nrrd_from_memory(
                  "k.nrrd",
                  file_with(edited("kinds: domain domain domain", "kinds: space space space"), 96))
                  .error.ok());
}

TEST(Nrrd, ReaderRejectsStrictly) {
  struct Case {
    std::string name, bytes;
    Status status;
    std::int64_t line;  // -1: any
  };
  const std::vector<Case> cases = {
      {"empty", "", Status::kEmptyFile, 0},
      {"magic", file_with(edited("NRRD0004", "NRRD0009"), 96), Status::kNotAMesh, 1},
      {"not nrrd", "P6\n2 2\n255\n", Status::kNotAMesh, 1},
      {"short data", file_with(kHeader, 95), Status::kTruncated, -1},
      {"long data", file_with(kHeader, 97), Status::kBadCount, -1},
      {"no end", std::string(kHeader).substr(0, std::strlen(kHeader) - 1), Status::kTruncated, -1},
      {"named space", file_with(edited("space dimension: 3", "space: right-anterior-superior"), 96),
       Status::kUnsupportedFormat, 4},
      {"double", file_with(edited("type: float", "type: double"), 192), Status::kUnsupportedFormat,
       2},
      {"gzip", file_with(edited("encoding: raw", "encoding: gzip"), 96), Status::kUnsupportedFormat,
       9},
      {"dimension", file_with(edited("dimension: 3\n", "dimension: 2\n"), 96),
       Status::kUnsupportedFormat, 3},
      {"anisotropic", file_with(edited("(0,0,0.5)", "(0,0,0.25)"), 96), Status::kUnsupportedFormat,
       6},
      {"rotated", file_with(edited("(0.5,0,0)", "(0.5,0.1,0)"), 96), Status::kUnsupportedFormat, 6},
      {"negative", file_with(edited("(0,0.5,0)", "(0,-0.5,0)"), 96), Status::kUnsupportedFormat, 6},
      {"bad vector", file_with(edited("(1,2,3)", "(1,2)"), 96), Status::kBadNumber, 10},
      {"bad number", file_with(edited("(1,2,3)", "(1,2,x)"), 96), Status::kBadNumber, 10},
      {"nan origin", file_with(edited("(1,2,3)", "(1,nan,3)"), 96), Status::kBadNumber, 10},
      {"bad size", file_with(edited("sizes: 2 3 4", "sizes: 2 3 -4"), 96), Status::kBadCount, 5},
      {"size word", file_with(edited("sizes: 2 3 4", "sizes: 2 3 four"), 96), Status::kBadNumber,
       5},
      {"two sizes", file_with(edited("sizes: 2 3 4", "sizes: 2 3"), 96), Status::kBadCount, 5},
      {"huge", file_with(edited("sizes: 2 3 4", "sizes: 2000000000 2000000000 2000000000"), 96),
       Status::kTruncated, -1},
      {"duplicate", file_with(edited("encoding: raw\n", "encoding: raw\nencoding: raw\n"), 96),
       Status::kBadHeader, 10},
      {"unknown", file_with(edited("encoding: raw\n", "encoding: raw\ncolour: red\n"), 96),
       Status::kBadHeader, 10},
      {"unsupported field",
       file_with(edited("encoding: raw\n", "encoding: raw\nspacings: 1 1 1\n"), 96),
       Status::kUnsupportedFormat, 10},
      {"missing", file_with(edited("space origin: (1,2,3)\n", ""), 96), Status::kBadHeader, -1},
      {"no endian", file_with(edited("endian: little\n", ""), 96), Status::kBadHeader, -1},
      {"order",
       file_with(edited("dimension: 3\nspace dimension: 3\nsizes: 2 3 4\n",
                        "sizes: 2 3 4\ndimension: 3\nspace dimension: 3\n"),
                 96),
       Status::kBadHeader, 3},
      {"no colon", file_with(edited("encoding: raw", "encoding raw"), 96), Status::kBadHeader, 9},
      {"kind", file_with(edited("kinds: domain domain domain", "kinds: domain domain vector"), 96),
       Status::kUnsupportedFormat, 7},
  };
  for (const Case& c : cases) {
    const NrrdReadResult r = read_nrrd_from_memory(c.name + ".nrrd", c.bytes);
    EXPECT_EQ(r.error.status, c.status) << c.name << ": " << r.error.describe();
    if (c.line >= 0) {
      EXPECT_EQ(r.error.line, c.line) << c.name << ": " << r.error.describe();
    }
    EXPECT_EQ(r.error.file, c.name + ".nrrd");
    EXPECT_TRUE(r.values.empty() && r.ids.empty()) << c.name;
  }
  EXPECT_EQ(read_nrrd((temp_dir() / "missing.nrrd").string()).error.status, Status::kFileNotFound);
}
