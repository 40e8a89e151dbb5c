// read_scene / read_scene_from_memory: every malformed-input class, the same cube in every
// format, CGAL's reader as an independent oracle on the demo meshes, welding, triangulation,
// and cheap fuzzing (every truncation, random mutations). The only test that includes CGAL.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include "common/fixtures.h"
#include "detail/io_formats.h"  // the parsers themselves (libvoronoi/src), for what they reserve
#include "voronoi/detail/no_throw.h"
#include "voronoi/read_scene.h"
#include "voronoi/scene.h"

namespace {

namespace fs = std::filesystem;
using voronoi::ReadOptions;
using voronoi::ReadResult;
using voronoi::Scene;
using voronoi::Status;
using voronoi::Tri;
using voronoi::Vec3;

const std::string kBad = std::string(VOROTET_TEST_DATA) + "/bad/";
const std::string kGood = std::string(VOROTET_TEST_DATA) + "/good/";

ReadResult read_one(const std::string& path, const ReadOptions& options = {}) {
  const std::vector<std::string> paths{path};
  return voronoi::read_scene(paths, options);
}

ReadResult read_mem(const std::string& name, const std::string& bytes,
                    const ReadOptions& options = {}) {
  return voronoi::read_scene_from_memory(name, bytes, options);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The validator every successful read must pass: indices in range, every vertex used, objects
// are contiguous ranges that cover the triangles, no vertex shared by two objects, sources in
// range, all coordinates finite.
void expect_valid_scene(const Scene& s) {
  ASSERT_EQ(s.triangle_object.size(), s.triangles.size());
  ASSERT_EQ(s.triangle_source.size(), s.triangles.size());
  std::vector<std::int64_t> owner(s.vertices.size(), -1);
  std::uint32_t next = 0;
  for (std::uint32_t o = 0; o < s.objects.size(); ++o) {
    const voronoi::Object& obj = s.objects[o];
    EXPECT_EQ(obj.first_triangle, next) << "object " << o;
    EXPECT_GT(obj.triangle_count, 0u) << "object " << o;
    EXPECT_LT(obj.file, s.files.size());
    next = obj.first_triangle + obj.triangle_count;
    for (std::uint32_t t = obj.first_triangle; t < next && t < s.triangles.size(); ++t) {
      EXPECT_EQ(s.triangle_object[t], o);
      EXPECT_EQ(s.triangle_source[t].file, obj.file);
      EXPECT_GE(s.triangle_source[t].face, 0);
      EXPECT_GE(s.triangle_source[t].line, 0);
      for (std::uint32_t v : s.triangles[t]) {
        ASSERT_LT(v, s.vertices.size());
        EXPECT_TRUE(owner[v] == -1 || owner[v] == o) << "vertex " << v << " shared by objects";
        owner[v] = o;
      }
    }
  }
  EXPECT_EQ(next, s.triangles.size());
  for (std::size_t v = 0; v < s.vertices.size(); ++v) {
    EXPECT_NE(owner[v], -1) << "vertex " << v << " unused";
    EXPECT_TRUE(s.vertices[v].allFinite()) << "vertex " << v;
  }
}

// Triangles as coordinate triples, each rotated to start at its smallest corner (orientation
// kept), sorted: equal for two scenes that describe the same triangles, whatever the order and
// the vertex numbering.
using CoordTri = std::array<std::array<double, 3>, 3>;
std::vector<CoordTri> canonical_triangles(const Scene& s) {
  std::vector<CoordTri> out;
  for (const Tri& t : s.triangles) {
    CoordTri c;
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = s.vertices[t[k]];
      c[k] = {p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
    }
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool same_scene(const Scene& a, const Scene& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles == b.triangles &&
         std::equal(a.vertices.begin(), a.vertices.end(), b.vertices.begin(),
                    [](const Vec3& p, const Vec3& q) { return p == q; }) &&
         a.triangle_object == b.triangle_object;
}

// ---------------------------------------------------------------------------------------------
// Malformed inputs: tests/data/bad/ (written by tests/data/bad/make_bad_files.py).

struct BadCase {
  const char* file;
  Status status;
  std::int64_t line;     // expected error.line (0: none)
  std::int64_t element;  // expected error.element (-1: none; -2: not checked)
  const char* kind;      // expected element_kind when element >= 0
};

const BadCase kBadCases[] = {
    // Empty.
    {"empty.off", Status::kEmptyFile, 0, -1, ""},
    {"empty.obj", Status::kEmptyFile, 0, -1, ""},
    {"empty.stl", Status::kEmptyFile, 0, -1, ""},
    {"empty.ply", Status::kEmptyFile, 0, -1, ""},
    {"comments_only.off", Status::kEmptyFile, 0, -1, ""},
    // Truncated.
    {"truncated.off", Status::kTruncated, 19, 8, "face"},
    {"truncated_ascii.ply", Status::kTruncated, 27, 8, "face"},
    {"truncated_ascii.stl", Status::kTruncated, 86, -1, ""},
    {"truncated_binary.stl", Status::kTruncated, 0, 7, "face"},
    {"truncated_binary.ply", Status::kTruncated, 0, 7, "face"},
    {"truncated_binary_vertices.ply", Status::kTruncated, 0, 5, "vertex"},
    // Counts that lie.
    {"too_few_faces.off", Status::kBadCount, 23, -1, ""},
    {"too_few_faces.ply", Status::kBadCount, 31, -1, ""},
    {"trailing_garbage.off", Status::kBadCount, 23, -1, ""},
    {"trailing_garbage.ply", Status::kBadCount, 31, -1, ""},
    {"trailing_bytes.stl", Status::kBadCount, 0, -1, ""},
    {"trailing_bytes.ply", Status::kBadCount, 0, -1, ""},
    {"huge_count.off", Status::kBadCount, 2, -1, ""},
    {"huge_count.stl", Status::kBadCount, 0, -1, ""},
    {"huge_count.ply", Status::kBadCount, 3, -1, ""},
    {"huge_count_ascii.ply", Status::kBadCount, 7, -1, ""},
    {"lying_count_blanks.off", Status::kBadCount, 2023, -1, ""},
    {"lying_count_blanks.ply", Status::kBadCount, 2031, -1, ""},
    {"lying_count_binary.ply", Status::kTruncated, 0, 19, "face"},
    // Binary garbage under a mesh extension.
    {"garbage.off", Status::kNotAMesh, 1, -1, ""},
    {"garbage.obj", Status::kNotAMesh, 0, -1, ""},
    {"garbage.stl", Status::kBadCount, 0, -1, ""},
    {"garbage.ply", Status::kNotAMesh, 1, -1, ""},
    // Indices.
    {"index_out_of_range.off", Status::kBadIndex, 15, 4, "face"},
    {"negative_index.off", Status::kBadIndex, 13, 2, "face"},
    {"index_out_of_range.obj", Status::kBadIndex, 13, 3, "face"},
    {"index_zero.obj", Status::kBadIndex, 11, 1, "face"},
    {"negative_index_too_far.obj", Status::kBadIndex, 15, 5, "face"},
    {"index_out_of_range.ply", Status::kBadIndex, 22, 3, "face"},
    {"negative_index.ply", Status::kBadIndex, 0, 6, "face"},
    // Non-finite coordinates.
    {"nan.off", Status::kNonFiniteCoordinate, 6, 3, "vertex"},
    {"inf.off", Status::kNonFiniteCoordinate, 8, 5, "vertex"},
    {"inf.obj", Status::kNonFiniteCoordinate, 8, 6, "vertex"},
    {"nan.ply", Status::kNonFiniteCoordinate, 13, 2, "vertex"},
    {"nan_binary.ply", Status::kNonFiniteCoordinate, 0, 6, "vertex"},
    {"nan_binary.stl", Status::kNonFiniteCoordinate, 0, 4, "face"},
    {"inf_ascii.stl", Status::kNonFiniteCoordinate, 18, 2, "face"},
    // PLY property types.
    {"float128.ply", Status::kUnsupportedProperty, 4, -1, ""},
    {"float_indices.ply", Status::kUnsupportedProperty, 8, -1, ""},
    {"list_x.ply", Status::kUnsupportedProperty, 4, -1, ""},
    {"scalar_indices.ply", Status::kUnsupportedProperty, 8, -1, ""},
    {"missing_z.ply", Status::kBadHeader, 3, -1, ""},
    {"middle_endian.ply", Status::kUnsupportedFormat, 2, -1, ""},
    // Faces with fewer than three corners, or not triangles in STL.
    {"two_corner_face.off", Status::kBadFace, 17, 6, "face"},
    {"two_corner_face.obj", Status::kBadFace, 12, 2, "face"},
    {"two_corner_face.ply", Status::kBadFace, 28, 9, "face"},
    {"four_vertices.stl", Status::kBadFace, 28, 3, "face"},
    // Tokens that are not numbers.
    {"bad_number.off", Status::kBadNumber, 4, 1, "vertex"},
    {"bad_number.ply", Status::kBadNumber, 15, 4, "vertex"},
    {"bad_corner.obj", Status::kBadNumber, 14, 4, "face"},
    // Not a mesh, or not one we read.
    {"readme.off", Status::kNotAMesh, 1, -1, ""},
    {"readme.obj", Status::kNotAMesh, 0, -1, ""},
    {"readme.stl", Status::kNotAMesh, 0, -1, ""},
    {"png.ply", Status::kNotAMesh, 1, -1, ""},
    {"binary.off", Status::kUnsupportedFormat, 1, -1, ""},
    {"homogeneous.off", Status::kUnsupportedFormat, 1, -1, ""},
    {"mesh.xyz", Status::kUnsupportedFormat, 0, -1, ""},
    // No faces at all.
    {"no_faces.off", Status::kNoTriangles, 0, -1, ""},
    {"vertices_only.obj", Status::kNoTriangles, 0, -1, ""},
};

TEST(ReadSceneBad, EveryBadFileGivesItsStatusAndPlace) {
  for (const BadCase& c : kBadCases) {
    SCOPED_TRACE(c.file);
    const std::string path = kBad + c.file;
    ASSERT_TRUE(fs::exists(path)) << "run tests/data/bad/make_bad_files.py";
    const ReadResult r = read_one(path);
    EXPECT_EQ(r.error.status, c.status) << r.error.describe();
    EXPECT_EQ(r.error.file, path);
    EXPECT_NE(r.error.describe().find(path), std::string::npos) << r.error.describe();
    EXPECT_FALSE(r.error.message.empty());
    EXPECT_EQ(r.error.line, c.line) << r.error.describe();
    if (c.element != -2) {
      EXPECT_EQ(r.error.element, c.element) << r.error.describe();
    }
    if (c.element >= 0) {
      EXPECT_EQ(r.error.element_kind, c.kind);
    }
    EXPECT_TRUE(voronoi::is_input_error(r.error.status));
    EXPECT_TRUE(r.scene.triangles.empty());
    EXPECT_TRUE(r.scene.vertices.empty());
    // The same bytes from memory give the same error.
    const ReadResult m = read_mem(path, slurp(path));
    EXPECT_EQ(m.error.status, r.error.status);
    EXPECT_EQ(m.error.line, r.error.line);
    EXPECT_EQ(m.error.message, r.error.message);
  }
}

TEST(ReadSceneBad, EveryFileInTheDirectoryHasAnExpectation) {
  std::set<std::string> expected;
  for (const BadCase& c : kBadCases) expected.insert(c.file);
  for (const auto& entry : fs::directory_iterator(kBad)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".py") continue;
    EXPECT_TRUE(expected.count(name)) << name << " has no entry in kBadCases";
  }
}

TEST(ReadSceneBad, MissingFileAndDirectory) {
  const std::string missing = kBad + "does_not_exist.off";
  ReadResult r = read_one(missing);
  EXPECT_EQ(r.error.status, Status::kFileNotFound);
  EXPECT_EQ(r.error.file, missing);
  EXPECT_NE(r.error.describe().find(missing), std::string::npos);
  const std::string dir = (fs::temp_directory_path() / "vorotet_read_scene_dir.off").string();
  fs::create_directories(dir);
  r = read_one(dir);
  EXPECT_EQ(r.error.status, Status::kFileNotFound);
  fs::remove(dir);
  // A device never ends: refused, not read.
  if (fs::exists("/dev/zero")) {
    const fs::path link = fs::temp_directory_path() / "vorotet_read_scene_zero.stl";
    fs::remove(link);
    fs::create_symlink("/dev/zero", link);
    r = read_one(link.string());
    EXPECT_EQ(r.error.status, Status::kFileNotFound) << r.error.describe();
    fs::remove(link);
  }
}

TEST(ReadSceneBad, FirstFailingFileFailsTheWholeRead) {
  const std::vector<std::string> paths{kGood + "cube.off", kBad + "nan.off"};
  const ReadResult r = voronoi::read_scene(paths);
  EXPECT_EQ(r.error.status, Status::kNonFiniteCoordinate);
  EXPECT_EQ(r.error.file, paths[1]);
  EXPECT_TRUE(r.scene.triangles.empty());
  EXPECT_TRUE(r.scene.files.empty());
}

TEST(ReadSceneBad, InvalidOptions) {
  for (double t : {-1e-9, 0.01, 0.5, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    ReadOptions o;
    o.weld_tolerance = t;
    EXPECT_EQ(read_one(kGood + "cube.off", o).error.status, Status::kInvalidArgument) << t;
  }
  ReadOptions ok;
  ok.weld_tolerance = 0.0099;
  EXPECT_TRUE(read_one(kGood + "cube.off", ok).error.ok());
  EXPECT_EQ(voronoi::read_scene(std::vector<std::string>{}).error.status, Status::kInvalidArgument);
}

TEST(ReadSceneBad, UnknownAndCaseInsensitiveExtensions) {
  const std::string off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(read_mem("a.txt", off).error.status, Status::kUnsupportedFormat);
  EXPECT_EQ(read_mem("noextension", off).error.status, Status::kUnsupportedFormat);
  EXPECT_EQ(read_mem("a.off.gz", off).error.status, Status::kUnsupportedFormat);
  const ReadResult r = read_mem("dir.x/Part.OfF", off);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.scene.objects[0].name, "Part");
}

// Number syntax: from_chars semantics plus '+', with the failures named by line.
TEST(ReadSceneBad, NumberSyntax) {
  auto off_with = [](const std::string& coord) {
    return "OFF\n3 1 0\n0 0 0\n" + coord + " 0 0\n0 1 0\n3 0 1 2\n";
  };
  for (const char* ok : {"+1.5", "1.", ".5", "1e3", "1E+3", "-0", "1e-400", "0x"}) {
    const ReadResult r = read_mem("n.off", off_with(ok));
    if (std::string(ok) == "0x") {
      EXPECT_EQ(r.error.status, Status::kBadNumber) << ok;
      EXPECT_EQ(r.error.line, 4);
    } else {
      EXPECT_TRUE(r.error.ok()) << ok << ": " << r.error.describe();
    }
  }
  EXPECT_EQ(read_mem("n.off", off_with("1e-400")).scene.vertices[1].x(), 0.0);
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "Infinity", "-INF", "1e400", "-1e999"}) {
    const ReadResult r = read_mem("n.off", off_with(bad));
    EXPECT_EQ(r.error.status, Status::kNonFiniteCoordinate) << bad;
    EXPECT_EQ(r.error.line, 4) << bad;
  }
  for (const char* bad : {"1,5", "++1", "+-1", "1.5.5", "--1", "e5", "0x1p3"}) {
    const ReadResult r = read_mem("n.off", off_with(bad));
    EXPECT_EQ(r.error.status, Status::kBadNumber) << bad;
    EXPECT_EQ(r.error.line, 4) << bad;
  }
  // Indices must be integers.
  const ReadResult r = read_mem("n.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.0 2\n");
  EXPECT_EQ(r.error.status, Status::kBadNumber);
  EXPECT_EQ(r.error.line, 6);
}

TEST(ReadSceneBad, CountsAreCheckedBeforeAnyAllocation) {
  // A PLY claiming 2^31 vertices of 8 doubles (16 GB) and an STL claiming 4e9 triangles must
  // fail at once with kBadCount.
  const auto t0 = std::chrono::steady_clock::now();
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2147483647\nproperty double x\n"
      "property double y\nproperty double z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  ply += std::string(100, '\0');
  EXPECT_EQ(read_mem("big.ply", ply).error.status, Status::kBadCount);
  std::string stl(84, ' ');
  const std::uint32_t n = 4000000000u;
  std::memcpy(stl.data() + 80, &n, 4);
  stl += std::string(50, '\1');
  EXPECT_EQ(read_mem("big.stl", stl).error.status, Status::kBadCount);
  EXPECT_EQ(read_mem("big.off", "OFF\n4000000000 1 0\n0 0 0\n").error.status, Status::kBadCount);
  EXPECT_EQ(read_mem("big.ply",
                     "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty "
                     "float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n")
                .error.status,
            Status::kBadCount);
  // A face element whose list lengths claim far more than the file holds.
  std::string lists =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n";
  lists += std::string(36, '\0');
  const std::uint32_t huge = 3000000000u;
  lists.append(reinterpret_cast<const char*>(&huge), 4);
  lists += std::string(12, '\0');
  const ReadResult r = read_mem("lists.ply", lists);
  EXPECT_EQ(r.error.status, Status::kTruncated);
  EXPECT_EQ(r.error.element, 0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 1.0);
}

// What a parser reserved in `raw`, in bytes.
std::size_t reserved_bytes(const voronoi::detail::RawFile& raw) {
  std::size_t bytes = raw.vertices.capacity() * sizeof(Vec3);
  for (const voronoi::detail::RawObject& obj : raw.objects) {
    bytes += obj.corners.capacity() * sizeof(std::uint32_t) +
             obj.offsets.capacity() * sizeof(std::uint64_t) +
             (obj.face_index.capacity() + obj.face_line.capacity()) * sizeof(std::int64_t);
  }
  return bytes;
}

TEST(ReadSceneBad, LyingCountsReserveAFewTimesTheFileAtMost) {
  // Counts within what the bytes could hold at two per record, but lies (the lying_count_*
  // files, found while setting the fuzz targets' heap budget): the readers reserved 16-18x
  // (ascii) and 23x (binary PLY) the file's size for them. Now no parser reserves more than the
  // smallest valid records would fill, about 4.5x, on any bad file.
  using voronoi::detail::RawFile;
  for (const auto& entry : fs::directory_iterator(kBad)) {
    const std::string name = entry.path().filename().string();
    const std::string ext = entry.path().extension().string();
    const std::string bytes = slurp(entry.path().string());
    RawFile raw;
    voronoi::Error e;
    if (ext == ".off") {
      e = voronoi::detail::parse_off(name, "bad", bytes, raw);
    } else if (ext == ".ply") {
      e = voronoi::detail::parse_ply(name, "bad", bytes, raw);
    } else if (ext == ".obj") {
      e = voronoi::detail::parse_obj(name, "bad", bytes, raw);
    } else if (ext == ".stl") {
      e = voronoi::detail::parse_stl(name, "bad", bytes, raw);
    } else {
      continue;
    }
    SCOPED_TRACE(name);
    EXPECT_LE(reserved_bytes(raw), 6 * bytes.size() + 1024) << e.describe();
  }
}

TEST(ReadSceneBad, MoreOffVariants) {
  // Counts line problems.
  EXPECT_EQ(read_mem("a.off", "OFF\n3\n").error.status, Status::kBadHeader);
  EXPECT_EQ(read_mem("a.off", "OFF\n3 1 0 7\n").error.status, Status::kBadHeader);
  EXPECT_EQ(read_mem("a.off", "OFF\n-3 1 0\n").error.status, Status::kBadCount);
  EXPECT_EQ(read_mem("a.off", "OFF\n3 x 0\n").error.status, Status::kBadNumber);
  EXPECT_EQ(read_mem("a.off", "OFF").error.status, Status::kTruncated);
  // A face line with too many trailing values (not a color).
  ReadResult r = read_mem("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1 1 1 1 1\n");
  EXPECT_EQ(r.error.status, Status::kBadFace);
  EXPECT_EQ(r.error.line, 6);
  // A face line with fewer indices than it declares (not the last line).
  r = read_mem("a.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n3 0 1 2\n");
  EXPECT_EQ(r.error.status, Status::kBadFace);
  EXPECT_EQ(r.error.line, 6);
  // Counts on the keyword line, CRLF line ends, comments everywhere, BOM: fine.
  r = read_mem("a.off",
               "\xEF\xBB\xBF# c\r\nOFF 3 1 0 # counts\r\n0 0 0\r\n# v\r\n1 0 0#x\r\n0 1 0\r\n"
               "3 0 1 2\r\n\r\n");
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.scene.triangle_source[0].line, 7);
  // NOFF and STCNOFF are tolerated (normals, texture coordinates and colors skipped).
  r = read_mem("a.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  EXPECT_TRUE(r.error.ok()) << r.error.describe();
  r = read_mem("a.off",
               "STCNOFF\n3 1 0\n0 0 0 0 0 1 1 1 1 1 0 0\n1 0 0 0 0 1 1 1 1 1 0 0\n"
               "0 1 0 0 0 1 1 1 1 1 0 0\n3 0 1 2\n");
  EXPECT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(read_mem("a.off", "nOFF\n3\n").error.status, Status::kUnsupportedFormat);
  EXPECT_EQ(read_mem("a.off", "XOFF\n").error.status, Status::kNotAMesh);
}

TEST(ReadSceneBad, MoreObjVariants) {
  // Forward references are allowed (checked at the end); objects without faces are skipped;
  // a group named twice is one object.
  ReadResult r = read_mem("f.obj",
                          "o empty\ng a\nf 1 2 3\ng b\nf 1 3 4\ng a\nf 1 2 4\n"
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n");
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  expect_valid_scene(r.scene);
  ASSERT_EQ(r.scene.objects.size(), 2u);
  EXPECT_EQ(r.scene.objects[0].name, "a");
  EXPECT_EQ(r.scene.objects[0].triangle_count, 2u);
  EXPECT_EQ(r.scene.objects[1].name, "b");
  EXPECT_EQ(r.scene.triangle_source[1].face, 2);
  EXPECT_EQ(r.scene.triangle_source[1].line, 7);
  EXPECT_EQ(r.scene.triangle_source[2].face, 1);
  // Faces before any group belong to an object named after the file.
  r = read_mem("dir/part.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng\nf 3 2 1\n");
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  ASSERT_EQ(r.scene.objects.size(), 1u);
  EXPECT_EQ(r.scene.objects[0].name, "part");
  // A vertex needs three coordinates; w and colors are accepted.
  EXPECT_EQ(read_mem("a.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").error.status,
            Status::kBadNumber);
  EXPECT_TRUE(read_mem("a.obj", "v 0 0 0 1\nv 1 0 0 1 0 0\nv 0 1 0 1 0 0 1\nf 1 2 3\n").error.ok());
  EXPECT_EQ(read_mem("a.obj", "v 0 0 0 1 2 3 4 5\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").error.status,
            Status::kBadNumber);
  // Corner syntax.
  for (const char* bad : {"f 1/2/3/4 2 3", "f 1a 2 3", "f /1 2 3", "f 1/x 2 3", "f 1//x 2 3"}) {
    r = read_mem("a.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n") + bad + "\n");
    EXPECT_EQ(r.error.status, Status::kBadNumber) << bad;
    EXPECT_EQ(r.error.line, 4) << bad;
  }
  // A relative index counts back from the vertices defined *so far*.
  r = read_mem("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -4 -3 -1\n");
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  ASSERT_EQ(r.scene.triangles.size(), 2u);
  EXPECT_EQ(r.scene.vertices[r.scene.triangles[1][2]], Vec3(5, 5, 5));
  EXPECT_EQ(r.scene.vertices[r.scene.triangles[1][0]], Vec3(0, 0, 0));
}

TEST(ReadSceneBad, MorePlyVariants) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ASSERT_TRUE(read_mem("a.ply", head + body).error.ok());
  // A value that does not fit its type.
  ReadResult r = read_mem("a.ply", head + "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n");
  EXPECT_EQ(r.error.status, Status::kBadNumber);
  EXPECT_EQ(r.error.line, 13);
  // A line with more values than properties.
  r = read_mem("a.ply", head + "0 0 0 7\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(r.error.status, Status::kBadCount);
  EXPECT_EQ(r.error.line, 10);
  // Header errors.
  EXPECT_EQ(read_mem("a.ply", "ply\nelement vertex 3\n").error.status, Status::kBadHeader);
  EXPECT_EQ(read_mem("a.ply", "ply\nformat ascii 2.0\nend_header\n").error.status,
            Status::kUnsupportedFormat);
  EXPECT_EQ(read_mem("a.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n").error.status,
            Status::kBadHeader);
  EXPECT_EQ(read_mem("a.ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                     "property float y\nproperty float z\nproperty int64 id\nend_header\n")
                .error.status,
            Status::kUnsupportedProperty);
  EXPECT_EQ(read_mem("a.ply",
                     "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar "
                     "int vertex_indices\nend_header\n3 0 1 2\n")
                .error.status,
            Status::kBadHeader);
  r = read_mem("a.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
               "property float y\nproperty float z\nelement face 1\n"
               "property list float int vertex_indices\nend_header\n" +
                   body);
  EXPECT_EQ(r.error.status, Status::kUnsupportedProperty);
  EXPECT_EQ(r.error.line, 8);
  EXPECT_EQ(read_mem("a.ply", "ply\nformat ascii 1.0\nbogus\nend_header\n").error.status,
            Status::kBadHeader);
  EXPECT_EQ(read_mem("a.ply", "ply\nformat ascii 1.0\nelement vertex 3\n").error.status,
            Status::kTruncated);
  EXPECT_EQ(read_mem("a.ply", "pl").error.status, Status::kTruncated);
  // The face element may come first; its indices are checked at the end.
  r = read_mem("a.ply",
               "ply\nformat ascii 1.0\nelement face 1\n"
               "property list uchar int vertex_index\nelement vertex 3\n"
               "property double x\nproperty double y\nproperty double z\nend_header\n"
               "3 0 1 3\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_EQ(r.error.status, Status::kBadIndex);
  EXPECT_EQ(r.error.line, 10);
  EXPECT_EQ(r.error.element, 0);
  // float x rounds through float, double x does not.
  r = read_mem("a.ply", head + "0.1 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  ASSERT_TRUE(r.error.ok());
  EXPECT_EQ(r.scene.vertices[0].x(), static_cast<double>(0.1f));
}

TEST(ReadSceneBad, MoreStlVariants) {
  const std::string facet =
      "facet normal nan nan nan\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\n";
  // Uppercase keywords, nan normals (degenerate facets from exporters), several solids.
  std::string s = "SOLID a\n" + facet + "ENDSOLID a\nsolid b\n" + facet + "endsolid\n";
  ReadResult r = read_mem("a.stl", s);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  EXPECT_EQ(r.scene.triangles.size(), 2u);
  EXPECT_EQ(r.scene.vertices.size(), 3u);  // welded across solids: one object per file
  EXPECT_EQ(r.scene.triangle_source[1].line, 11);
  // Two vertices, missing keyword, trailing junk.
  r = read_mem("a.stl",
               "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
               "endloop\nendfacet\nendsolid a\n");
  EXPECT_EQ(r.error.status, Status::kBadFace);
  EXPECT_EQ(r.error.line, 6);
  r = read_mem("a.stl", "solid a\nfacet normal 0 0 1\nloop\n");
  EXPECT_EQ(r.error.status, Status::kBadFace);
  EXPECT_EQ(read_mem("a.stl", "solid a\n" + facet + "endsolid a\njunk\n").error.status,
            Status::kBadCount);
  EXPECT_EQ(read_mem("a.stl", "solid a\n" + facet).error.status, Status::kTruncated);
  // A short binary file (under the 84-byte header).
  EXPECT_EQ(read_mem("a.stl", std::string(40, '\0')).error.status, Status::kTruncated);
  // An empty binary STL (header only) is a valid file with no faces.
  std::string empty(84, '\0');
  EXPECT_EQ(read_mem("a.stl", empty).error.status, Status::kNoTriangles);
}

// ---------------------------------------------------------------------------------------------
// The same cube in every format (tests/data/good/, written by make_good_files.py).

const char* const kCubeFiles[] = {"cube.off",           "cube_colors.off",   "cube.obj",
                                  "cube_ascii.stl",     "cube_binary.stl",   "cube_ascii.ply",
                                  "cube_binary_le.ply", "cube_binary_be.ply"};

TEST(ReadSceneGood, CubeInEveryFormatIsTheSameSurface) {
  const ReadResult ref = read_one(kGood + "cube.off");
  ASSERT_TRUE(ref.error.ok()) << ref.error.describe();
  expect_valid_scene(ref.scene);
  ASSERT_EQ(ref.scene.vertices.size(), 8u);
  ASSERT_EQ(ref.scene.triangles.size(), 12u);
  EXPECT_EQ(ref.stats.polygons_triangulated, 6u);
  EXPECT_EQ(ref.stats.polygons_fanned, 0u);
  // Convex quads are split as the fan from their first corner: (a, b, c), (a, c, d).
  EXPECT_EQ(ref.scene.triangles[0], (Tri{0, 3, 2}));
  EXPECT_EQ(ref.scene.triangles[1], (Tri{0, 2, 1}));
  for (std::uint32_t t = 0; t < 12; ++t) {
    EXPECT_EQ(ref.scene.triangle_source[t].face, t / 2);
    EXPECT_EQ(ref.scene.triangle_source[t].line, 14 + t / 2);
  }
  // Outward orientation survives: the signed volume is +1.
  double volume = 0;
  for (const Tri& t : ref.scene.triangles) {
    volume +=
        ref.scene.vertices[t[0]].dot(ref.scene.vertices[t[1]].cross(ref.scene.vertices[t[2]])) / 6;
  }
  EXPECT_DOUBLE_EQ(volume, 1.0);
  const auto canon = canonical_triangles(ref.scene);

  for (const char* name : kCubeFiles) {
    SCOPED_TRACE(name);
    const ReadResult r = read_one(kGood + name);
    ASSERT_TRUE(r.error.ok()) << r.error.describe();
    expect_valid_scene(r.scene);
    EXPECT_EQ(canonical_triangles(r.scene), canon);
    EXPECT_EQ(r.scene.files, std::vector<std::string>{kGood + name});
    const std::string ext = fs::path(name).extension().string();
    if (ext == ".obj") {
      ASSERT_EQ(r.scene.objects.size(), 2u);
      EXPECT_EQ(r.scene.objects[0].name, "bottom_and_top");
      EXPECT_EQ(r.scene.objects[0].triangle_count, 4u);
      EXPECT_EQ(r.scene.objects[1].name, "sides");
      EXPECT_EQ(r.scene.objects[1].triangle_count, 8u);
      EXPECT_EQ(r.scene.vertices.size(), 16u);  // both groups use all 8 corners
      EXPECT_EQ(r.stats.raw_vertices, 8u);
      EXPECT_EQ(r.scene.triangle_source[4].line, 23);
    } else {
      ASSERT_EQ(r.scene.objects.size(), 1u);
      EXPECT_EQ(r.scene.objects[0].name, fs::path(name).stem().string());
      EXPECT_EQ(r.scene.vertices.size(), 8u);
    }
    if (ext == ".stl") {
      EXPECT_EQ(r.stats.raw_vertices, 36u);
      EXPECT_EQ(r.stats.welded_vertices, 28u);
      EXPECT_EQ(r.stats.raw_faces, 12u);
      EXPECT_EQ(r.stats.polygons_triangulated, 0u);
      // Same triangles, in the same order, as the OFF file after triangulation.
      for (std::size_t t = 0; t < 12; ++t) {
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(r.scene.vertices[r.scene.triangles[t][k]],
                    ref.scene.vertices[ref.scene.triangles[t][k]]);
        }
      }
    }
    if (ext == ".ply" || ext == ".off") {
      EXPECT_TRUE(same_scene(r.scene, ref.scene));  // same vertex order and triangles
      EXPECT_EQ(r.stats.raw_faces, 6u);
    }
    const bool binary = std::string(name).find("binary") != std::string::npos;
    for (const auto& src : r.scene.triangle_source) EXPECT_EQ(src.line == 0, binary);
  }
}

TEST(ReadSceneGood, SeveralFilesAreSeveralObjects) {
  const std::vector<std::string> paths{kGood + "cube.off", kGood + "cube.obj",
                                       kGood + "cube_binary.stl"};
  const ReadResult r = voronoi::read_scene(paths);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  expect_valid_scene(r.scene);
  EXPECT_EQ(r.scene.files, paths);
  ASSERT_EQ(r.scene.objects.size(), 4u);
  EXPECT_EQ(r.scene.objects[0].name, "cube");
  EXPECT_EQ(r.scene.objects[0].file, 0u);
  EXPECT_EQ(r.scene.objects[1].file, 1u);
  EXPECT_EQ(r.scene.objects[2].file, 1u);
  EXPECT_EQ(r.scene.objects[3].name, "cube_binary");
  EXPECT_EQ(r.scene.objects[3].file, 2u);
  EXPECT_EQ(r.scene.vertices.size(), 8u + 16u + 8u);
  EXPECT_EQ(r.scene.triangles.size(), 36u);
  EXPECT_EQ(r.stats.raw_vertices, 8u + 8u + 36u);
  EXPECT_EQ(r.stats.raw_faces, 6u + 6u + 12u);
  EXPECT_EQ(r.scene.triangle_source.back().file, 2u);
  EXPECT_EQ(r.scene.describe_triangle(35), kGood + "cube_binary.stl: face 11");
  EXPECT_EQ(r.scene.describe_triangle(0), kGood + "cube.off:14: face 0");
}

// ---------------------------------------------------------------------------------------------
// Welding and unreferenced vertices.

TEST(ReadSceneWeld, ExactDuplicatesMergeIncludingSignedZero) {
  // Vertex 3 duplicates 0 (with -0.0), 4 duplicates 1; vertex 5 is unused.
  const std::string off =
      "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n-0.0 0 -0\n1 0 0\n9 9 9\n3 0 1 2\n3 3 2 4\n";
  const ReadResult r = read_mem("w.off", off);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  expect_valid_scene(r.scene);
  ASSERT_EQ(r.scene.vertices.size(), 3u);
  EXPECT_EQ(r.stats.raw_vertices, 6u);
  EXPECT_EQ(r.stats.welded_vertices, 2u);
  EXPECT_EQ(r.stats.unreferenced_vertices, 1u);
  EXPECT_EQ(r.scene.triangles[0], (Tri{0, 1, 2}));
  EXPECT_EQ(r.scene.triangles[1], (Tri{0, 2, 1}));
  // The representative (lowest index) keeps its own bits: +0.0.
  EXPECT_FALSE(std::signbit(r.scene.vertices[0].x()));
}

TEST(ReadSceneWeld, RepeatedIndicesAreKeptAsDegenerateTriangles) {
  const ReadResult r =
      read_mem("d.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n1 0 0\n3 0 1 2\n3 0 0 1\n3 1 3 2\n");
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  ASSERT_EQ(r.scene.triangles.size(), 3u);
  EXPECT_EQ(r.scene.triangles[1], (Tri{0, 0, 1}));
  EXPECT_EQ(r.scene.triangles[2], (Tri{1, 1, 2}));  // welded corners meet
}

// A cube as a triangle soup (an STL-like OFF): 36 corners, each jittered by up to `jitter`.
std::string jittered_cube_off(double jitter, std::mt19937_64& rng) {
  const double v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int tris[12][3] = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                           {2, 3, 7}, {2, 7, 6}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n36 12 0\n";
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) {
      s << v[t[k]][0] + u(rng) << ' ' << v[t[k]][1] + u(rng) << ' ' << v[t[k]][2] + u(rng) << '\n';
    }
  }
  for (int f = 0; f < 12; ++f) s << "3 " << 3 * f << ' ' << 3 * f + 1 << ' ' << 3 * f + 2 << '\n';
  return s.str();
}

TEST(ReadSceneWeld, ToleranceMergesAJitteredCopy) {
  std::mt19937_64 rng(vorotet_test::seed_for("ReadSceneWeld.ToleranceMergesAJitteredCopy"));
  const std::string off = jittered_cube_off(1e-7, rng);
  const ReadResult exact = read_mem("j.off", off);
  ASSERT_TRUE(exact.error.ok());
  EXPECT_EQ(exact.scene.vertices.size(), 36u);
  ReadOptions o;
  o.weld_tolerance = 1e-5;  // L = sqrt(3): 1.7e-5 >> jitter, << edge length
  const ReadResult welded = read_mem("j.off", off, o);
  ASSERT_TRUE(welded.error.ok()) << welded.error.describe();
  expect_valid_scene(welded.scene);
  ASSERT_EQ(welded.scene.vertices.size(), 8u);
  EXPECT_EQ(welded.stats.welded_vertices, 28u);
  // The position of a class is its representative's: the first corner that reached it.
  EXPECT_EQ(welded.scene.vertices[0], exact.scene.vertices[0]);
  for (const Tri& t : welded.scene.triangles) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
  }
  // Same answer, bit for bit, on a second read (determinism).
  const ReadResult again = read_mem("j.off", off, o);
  EXPECT_TRUE(same_scene(again.scene, welded.scene));
  // Too small a tolerance leaves them apart.
  o.weld_tolerance = 1e-9;
  EXPECT_EQ(read_mem("j.off", off, o).scene.vertices.size(), 36u);
}

TEST(ReadSceneWeld, TwoObjectsNeverShareVertices) {
  // Two OBJ groups on the same vertices, and the same file twice, even with a tolerance.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\ng a\nf 1 2 3\nf 1 3 4\ng b\nf 1 4 2\nf 2 4 3\n";
  ReadOptions o;
  o.weld_tolerance = 0.005;
  const ReadResult r = read_mem("t.obj", obj, o);
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  expect_valid_scene(r.scene);
  ASSERT_EQ(r.scene.objects.size(), 2u);
  EXPECT_EQ(r.scene.vertices.size(), 8u);
  const std::vector<std::string> twice{kGood + "cube.off", kGood + "cube.off"};
  const ReadResult t = voronoi::read_scene(twice, o);
  ASSERT_TRUE(t.error.ok());
  expect_valid_scene(t.scene);
  EXPECT_EQ(t.scene.vertices.size(), 16u);
  EXPECT_EQ(t.scene.objects.size(), 2u);
}

TEST(ReadSceneWeld, ToleranceIsRelativeToEachObject) {
  // Object a is tiny (L ~ 1e-3), object b large (L ~ 1e3): the same tolerance welds at very
  // different absolute distances.
  const std::string obj =
      "v 0 0 0\nv 0.001 0 0\nv 0 0.001 0\nv 1e-9 0 0\n"
      "v 0 0 0\nv 1000 0 0\nv 0 1000 0\nv 1e-4 0 0\n"
      "g a\nf 1 2 3\nf 4 2 3\ng b\nf 5 6 7\nf 8 6 7\n";
  ReadOptions o;
  o.weld_tolerance = 1e-6;  // a: 1.4e-9 (welds 1e-9), b: 1.4e-3 (welds 1e-4)
  const ReadResult r = read_mem("rel.obj", obj, o);
  ASSERT_TRUE(r.error.ok());
  EXPECT_EQ(r.scene.vertices.size(), 6u);
  o.weld_tolerance = 1e-10;
  EXPECT_EQ(read_mem("rel.obj", obj, o).scene.vertices.size(), 8u);
}

// ---------------------------------------------------------------------------------------------
// Triangulation.

double area(const Scene& s, const Tri& t) {
  return 0.5 *
         (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]).norm();
}

TEST(ReadSceneTriangulate, NonConvexPolygonIsEarClippedInItsPlane) {
  // An L-shaped hexagon (area 3) in a tilted plane. Its fan from corner 0 leaves the polygon
  // (a flipped triangle); ear clipping must not.
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const double pts[6][2] = {{2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}};
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n6 1 0\n";
  for (const auto& p : pts) {
    const Vec3 q = rot * Vec3(p[0], p[1], 0) + Vec3(10, -5, 3);
    s << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
  }
  s << "6 0 1 2 3 4 5\n";
  const ReadResult r = read_mem("l.off", s.str());
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  expect_valid_scene(r.scene);
  ASSERT_EQ(r.scene.triangles.size(), 4u);
  EXPECT_EQ(r.stats.polygons_triangulated, 1u);
  EXPECT_EQ(r.stats.polygons_fanned, 0u);
  const Vec3 normal = rot * Vec3(0, 0, 1);
  double total = 0;
  for (const Tri& t : r.scene.triangles) {
    const Vec3 n = (r.scene.vertices[t[1]] - r.scene.vertices[t[0]])
                       .cross(r.scene.vertices[t[2]] - r.scene.vertices[t[0]]);
    EXPECT_GT(n.dot(normal), 0) << "triangle flipped: not inside the polygon";
    total += area(r.scene, t);
    EXPECT_EQ(r.scene.triangle_source[0].face, 0);
  }
  EXPECT_NEAR(total, 3.0, 1e-12);  // the triangles tile the polygon exactly
}

TEST(ReadSceneTriangulate, CollinearCornersGiveNoDegenerateTriangles) {
  // A square with a midpoint on its bottom edge.
  const ReadResult r =
      read_mem("m.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n2 0 0\n2 2 0\n0 2 0\n5 0 1 2 3 4\n");
  ASSERT_TRUE(r.error.ok());
  ASSERT_EQ(r.scene.triangles.size(), 3u);
  double total = 0;
  for (const Tri& t : r.scene.triangles) {
    EXPECT_GT(area(r.scene, t), 0.1);
    total += area(r.scene, t);
  }
  EXPECT_NEAR(total, 4.0, 1e-12);
  EXPECT_EQ(r.stats.polygons_fanned, 0u);
}

TEST(ReadSceneTriangulate, NonSimplePolygonFallsBackToAFan) {
  // A bow tie (self-intersecting quad) and a degenerate quad (all corners on a line).
  const ReadResult r = read_mem(
      "b.obj", "v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nf 1 2 3 4\nf 1 3 5 6\n");
  ASSERT_TRUE(r.error.ok()) << r.error.describe();
  expect_valid_scene(r.scene);
  ASSERT_EQ(r.scene.triangles.size(), 4u);
  EXPECT_EQ(r.stats.polygons_triangulated, 2u);
  EXPECT_EQ(r.stats.polygons_fanned, 2u);
  EXPECT_EQ(r.scene.triangles[0], (Tri{0, 1, 2}));
  EXPECT_EQ(r.scene.triangles[1], (Tri{0, 2, 3}));
}

TEST(ReadSceneTriangulate, LargePolygonIsTriangulatedAndDeterministic) {
  // A star with 2000 corners (1000 reflex): ear clipping must finish and tile it.
  const int n = 2000;
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << n << " 1 0\n";
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, rad = i % 2 ? 0.5 : 1.0;
    s << rad * std::cos(a) << ' ' << rad * std::sin(a) << " 0\n";
  }
  s << n;
  for (int i = 0; i < n; ++i) s << ' ' << i;
  s << '\n';
  const auto t0 = std::chrono::steady_clock::now();
  const ReadResult r = read_mem("star.off", s.str());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r.error.ok());
  EXPECT_EQ(r.scene.triangles.size(), static_cast<std::size_t>(n - 2));
  EXPECT_EQ(r.stats.polygons_fanned, 0u);
  double total = 0;
  for (const Tri& t : r.scene.triangles) {
    const Vec3 nn = (r.scene.vertices[t[1]] - r.scene.vertices[t[0]])
                        .cross(r.scene.vertices[t[2]] - r.scene.vertices[t[0]]);
    EXPECT_GE(nn.z(), 0);
    total += area(r.scene, t);
  }
  const double expected = n / 2 * 2 * 0.5 * 1.0 * 0.5 * std::sin(2 * M_PI / n);
  EXPECT_NEAR(total, expected, 1e-9);
  EXPECT_TRUE(same_scene(read_mem("star.off", s.str()).scene, r.scene));
  std::cout << "[timing] 2000-corner star polygon: " << seconds * 1e3 << " ms\n";
}

TEST(ReadSceneTriangulate, SpiralPolygonWithManyReflexCornersTilesExactly) {
  // A spiral band (2000 corners, half of them reflex) in the plane z = x + y: the ears are thin
  // and every one must stay inside the band.
  const int m = 1000;
  std::vector<std::array<double, 2>> poly;
  for (int i = 0; i < m; ++i) {
    const double t = 0.05 * i;
    poly.push_back({std::cos(t) * (1 + t), std::sin(t) * (1 + t)});
  }
  for (int i = m - 1; i >= 0; --i) {
    const double t = 0.05 * i;
    poly.push_back({std::cos(t) * (1.5 + t), std::sin(t) * (1.5 + t)});
  }
  std::reverse(poly.begin(), poly.end());  // counter-clockwise
  double expected = 0;                     // shoelace area, then scaled by the plane's tilt
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    expected += 0.5 * (a[0] * b[1] - a[1] * b[0]);
  }
  expected *= std::sqrt(3.0);
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << poly.size() << " 1 0\n";
  for (const auto& p : poly) s << p[0] << ' ' << p[1] << ' ' << p[0] + p[1] << '\n';
  s << poly.size();
  for (std::size_t i = 0; i < poly.size(); ++i) s << ' ' << i;
  s << '\n';
  const ReadResult r = read_mem("spiral.off", s.str());
  ASSERT_TRUE(r.error.ok());
  EXPECT_EQ(r.stats.polygons_fanned, 0u);
  ASSERT_EQ(r.scene.triangles.size(), poly.size() - 2);
  const Vec3 normal = Vec3(-1, -1, 1).normalized();
  double total = 0;
  for (const Tri& t : r.scene.triangles) {
    const Vec3 n = (r.scene.vertices[t[1]] - r.scene.vertices[t[0]])
                       .cross(r.scene.vertices[t[2]] - r.scene.vertices[t[0]]);
    EXPECT_GE(n.dot(normal), -1e-12);
    total += area(r.scene, t);
  }
  EXPECT_NEAR(total, expected, 1e-9 * expected);
}

// ---------------------------------------------------------------------------------------------
// CGAL's reader as an independent oracle on the demo meshes.

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Soup {
  std::vector<Kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
};

// Checks our scene against CGAL's soup: vertices = the referenced points, exact duplicates
// merged (first occurrence wins), in index order, bit for bit; triangles = the polygons
// (triangles exactly, larger polygons as corners.size() - 2 triangles over their corners).
void expect_matches_soup(const Scene& s, const Soup& soup, const std::string& name) {
  SCOPED_TRACE(name);
  std::vector<char> used(soup.points.size(), 0);
  for (const auto& poly : soup.polygons) {
    for (std::size_t i : poly) used[i] = 1;
  }
  std::map<std::array<double, 3>, std::uint32_t> first;
  std::vector<std::uint32_t> id(soup.points.size(), UINT32_MAX);
  std::vector<std::array<double, 3>> expected;
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    if (!used[i]) continue;
    const auto& p = soup.points[i];
    const std::array<double, 3> key{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
    auto [it, inserted] = first.try_emplace(key, static_cast<std::uint32_t>(expected.size()));
    if (inserted) expected.push_back({p.x(), p.y(), p.z()});
    id[i] = it->second;
  }
  ASSERT_EQ(s.vertices.size(), expected.size());
  for (std::size_t v = 0; v < expected.size(); ++v) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(s.vertices[v][k]),
                std::bit_cast<std::uint64_t>(expected[v][k]))
          << "vertex " << v;
    }
  }
  std::size_t t = 0;
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    const auto& poly = soup.polygons[f];
    std::set<std::uint32_t> corners;
    for (std::size_t i : poly) corners.insert(id[i]);
    for (std::size_t k = 0; k + 2 < poly.size(); ++k, ++t) {
      ASSERT_LT(t, s.triangles.size());
      ASSERT_EQ(s.triangle_source[t].face, static_cast<std::int64_t>(f));
      if (poly.size() == 3) {
        ASSERT_EQ(s.triangles[t], (Tri{id[poly[0]], id[poly[1]], id[poly[2]]})) << "face " << f;
      } else {
        for (std::uint32_t v : s.triangles[t]) ASSERT_TRUE(corners.count(v)) << "face " << f;
      }
    }
  }
  EXPECT_EQ(t, s.triangles.size());
}

TEST(ReadSceneOracle, NamedDemoMeshesMatchCgal) {
  const auto paths = vorotet_test::demo_meshes({"armadillo", "fandisk", "bunny00", "elephant",
                                                "cactus", "mesh_with_colors", "cube_poly",
                                                "double-torus-example", "boeing", "cube-ouvert"});
  if (paths.empty()) GTEST_SKIP() << "CGAL demo meshes not unpacked (data/fetch_cgal_meshes.sh)";
  for (const std::string& path : paths) {
    Soup soup;
    ASSERT_TRUE(CGAL::IO::read_polygon_soup(path, soup.points, soup.polygons)) << path;
    const ReadResult r = read_one(path);
    ASSERT_TRUE(r.error.ok()) << r.error.describe();
    expect_valid_scene(r.scene);
    expect_matches_soup(r.scene, soup, path);
    EXPECT_EQ(r.stats.raw_vertices, soup.points.size());
    EXPECT_EQ(r.stats.raw_faces, soup.polygons.size());
  }
}

TEST(ReadSceneOracle, EveryDemoMeshAgreesWithCgalOrIsAKnownLie) {
  const std::string dir = std::string(VOROTET_DATA) + "/cgal";
  if (!fs::exists(dir)) GTEST_SKIP() << "CGAL demo meshes not unpacked";
  std::vector<std::string> paths;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".off") paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  // prim.off declares 7 faces and holds 8: CGAL stops after 7, we refuse the lying count.
  const std::set<std::string> known_lies{"prim.off"};
  int compared = 0;
  for (const std::string& path : paths) {
    const std::string name = fs::path(path).filename().string();
    Soup soup;
    std::ostringstream cgal_log;  // CGAL prints its complaints to std::cerr
    std::streambuf* old = std::cerr.rdbuf(cgal_log.rdbuf());
    const bool cgal_ok = CGAL::IO::read_polygon_soup(path, soup.points, soup.polygons);
    std::cerr.rdbuf(old);
    const ReadResult r = read_one(path);
    if (known_lies.count(name)) {
      EXPECT_EQ(r.error.status, Status::kBadCount) << r.error.describe();
      continue;
    }
    if (!cgal_ok) {
      EXPECT_FALSE(r.error.ok()) << name << ": CGAL refuses it, we accept it";
      continue;
    }
    if (soup.polygons.empty()) {
      EXPECT_EQ(r.error.status, Status::kNoTriangles) << name;
      continue;
    }
    ASSERT_TRUE(r.error.ok()) << r.error.describe();
    expect_matches_soup(r.scene, soup, name);
    ++compared;
  }
  std::cout << "[oracle] " << compared << " demo meshes identical to CGAL's reading\n";
  EXPECT_GT(compared, 100);
}

TEST(ReadSceneOracle, ArmadilloReadsFast) {
  const auto paths = vorotet_test::demo_meshes({"armadillo"});
  if (paths.empty()) GTEST_SKIP() << "armadillo.off not unpacked";
  const std::string bytes = slurp(paths[0]);
  double best = 1e9;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const ReadResult r = read_one(paths[0]);
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    ASSERT_TRUE(r.error.ok());
    ASSERT_EQ(r.scene.triangles.size(), 52000u);
  }
  std::cout << "[timing] armadillo.off (" << bytes.size() << " bytes): best of 5 reads "
            << best * 1e3 << " ms\n";
  EXPECT_LT(best, 2.0);  // ~30 ms in Release; generous for sanitizer builds
}

// ---------------------------------------------------------------------------------------------
// Fuzzing: truncation at every byte, random mutations.

// Reads every prefix of `bytes`: each must fail, except prefixes that read back the identical
// scene (a cut that only drops trailing whitespace), which must be at most `allowed_same`.
void every_truncation_fails(const std::string& name, const std::string& bytes,
                            std::size_t allowed_same) {
  const ReadResult full = read_mem(name, bytes);
  ASSERT_TRUE(full.error.ok()) << full.error.describe();
  std::size_t same = 0;
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const ReadResult r = read_mem(name, bytes.substr(0, n));
    if (r.error.ok()) {
      ASSERT_TRUE(same_scene(r.scene, full.scene))
          << name << " cut at " << n << " reads as a different scene";
      ++same;
    } else {
      EXPECT_TRUE(voronoi::is_input_error(r.error.status)) << r.error.describe();
      EXPECT_TRUE(r.scene.triangles.empty());
    }
  }
  EXPECT_LE(same, allowed_same) << name;
}

TEST(ReadSceneFuzz, EveryTruncationOfABinaryPlyFails) {
  every_truncation_fails("t.ply", slurp(kGood + "cube_binary_le.ply"), 0);
  every_truncation_fails("t.ply", slurp(kGood + "cube_binary_be.ply"), 0);
}

TEST(ReadSceneFuzz, EveryTruncationOfABinaryStlFails) {
  every_truncation_fails("t.stl", slurp(kGood + "cube_binary.stl"), 0);
}

TEST(ReadSceneFuzz, EveryTruncationOfAnAsciiFileFailsOrReadsTheSame) {
  // Only cutting the final newline keeps the same scene; everything else must fail.
  every_truncation_fails("t.off", slurp(kGood + "cube.off"), 1);
  every_truncation_fails("t.ply", slurp(kGood + "cube_ascii.ply"), 1);
  // Ascii STL: cutting inside "endsolid cube\n" after "endsolid" also reads the same.
  every_truncation_fails("t.stl", slurp(kGood + "cube_ascii.stl"), 6);
}

TEST(ReadSceneFuzz, RandomMutationsNeverCrash) {
  const std::uint64_t seed = vorotet_test::seed_for("ReadSceneFuzz.RandomMutationsNeverCrash");
  std::mt19937_64 rng(seed);
  const char* const inputs[] = {"cube.off",           "cube_colors.off",   "cube.obj",
                                "cube_ascii.stl",     "cube_binary.stl",   "cube_ascii.ply",
                                "cube_binary_le.ply", "cube_binary_be.ply"};
  const char interesting[] = {'0',  '1', '9', '-',  '+',    '.',    'e', ' ',
                              '\n', '#', '/', '\0', '\xff', '\x7f', 'n', 'a'};
  int ok = 0, failed = 0;
  for (const char* name : inputs) {
    const std::string original = slurp(kGood + name);
    for (int iter = 0; iter < 500; ++iter) {
      std::string bytes = original;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits && !bytes.empty(); ++e) {
        const std::size_t at = rng() % bytes.size();
        switch (rng() % 5) {
          case 0:
            bytes[at] = static_cast<char>(rng());
            break;  // random byte
          case 1:
            bytes[at] = interesting[rng() % sizeof interesting];
            break;  // token byte
          case 2:
            bytes.erase(at, 1 + rng() % 8);
            break;  // delete
          case 3:
            bytes.insert(at, 1, interesting[rng() % sizeof interesting]);
            break;  // insert
          case 4:
            bytes[at] = static_cast<char>(bytes[at] ^ (1 << (rng() % 8)));
            break;  // flip
        }
      }
      const ReadResult r = read_mem(name, bytes);
      if (r.error.ok()) {
        expect_valid_scene(r.scene);
        ++ok;
      } else {
        EXPECT_TRUE(voronoi::is_input_error(r.error.status)) << r.error.describe();
        EXPECT_FALSE(r.error.message.empty());
        ++failed;
      }
      if (HasFailure()) {
        FAIL() << "seed " << seed << ", input " << name << ", iteration " << iter;
      }
    }
  }
  std::cout << "[fuzz] " << ok << " mutants read, " << failed << " refused\n";
}

// The one way to build an Error, and what describe() makes of it.
TEST(Status, MakeErrorPlacesTheError) {
  const voronoi::Error plain = voronoi::make_error(voronoi::Status::kIoError, "write failed");
  EXPECT_EQ(plain.status, voronoi::Status::kIoError);
  EXPECT_EQ(plain.describe(), "<input>: write failed (io-error)");
  const voronoi::Error placed = voronoi::make_error(voronoi::Status::kBadIndex, "a.off", 7,
                                                    "index 9 out of range", 3, "face");
  EXPECT_EQ(placed.describe(), "a.off:7: face 3: index 9 out of range (bad-index)");
  EXPECT_TRUE(voronoi::is_input_error(placed.status));
  EXPECT_FALSE(voronoi::is_input_error(plain.status));
}

// ---------------------------------------------------------------------------------------------
// read_scene_from_arrays: the Python module's (V, F) pairs.

// The arrays of one object of a scene: its vertices (a contiguous range) and local triangles.
struct ObjectArrays {
  std::vector<double> xyz;
  std::vector<std::int64_t> tri;
};
ObjectArrays object_arrays(const Scene& s, std::size_t o) {
  const voronoi::Object& obj = s.objects[o];
  std::uint32_t lo = UINT32_MAX, hi = 0;
  for (std::uint32_t t = obj.first_triangle; t < obj.first_triangle + obj.triangle_count; ++t) {
    for (std::uint32_t v : s.triangles[t]) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  ObjectArrays a;
  for (std::uint32_t v = lo; v <= hi; ++v) {
    for (int k = 0; k < 3; ++k) a.xyz.push_back(s.vertices[v][k]);
  }
  for (std::uint32_t t = obj.first_triangle; t < obj.first_triangle + obj.triangle_count; ++t) {
    for (std::uint32_t v : s.triangles[t]) a.tri.push_back(std::int64_t(v) - lo);
  }
  return a;
}

TEST(ReadSceneArrays, ObjectsOfAFileGiveBackTheSameScene) {
  // Two OBJ groups (two objects), welded duplicates and an unused vertex in the file.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 0 0\nv 5 5 5\ng a\nf 1 2 3\nf 1 3 4\n"
      "f 1 4 5\nf 2 4 3\ng b\nf 1 2 3 4\n";
  const ReadResult file = read_mem("two.obj", obj);
  ASSERT_TRUE(file.error.ok()) << file.error.describe();
  ASSERT_EQ(file.scene.objects.size(), 2u);
  std::vector<ObjectArrays> arrays;
  std::vector<voronoi::MeshArrays> meshes;
  for (std::size_t o = 0; o < 2; ++o) arrays.push_back(object_arrays(file.scene, o));
  for (std::size_t o = 0; o < 2; ++o) {
    meshes.push_back({file.scene.objects[o].name, arrays[o].xyz, arrays[o].tri});
  }
  const ReadResult back = voronoi::read_scene_from_arrays(meshes);
  ASSERT_TRUE(back.error.ok()) << back.error.describe();
  expect_valid_scene(back.scene);
  EXPECT_TRUE(same_scene(back.scene, file.scene));
  EXPECT_EQ(back.scene.triangle_object, file.scene.triangle_object);
  ASSERT_EQ(back.scene.objects.size(), 2u);
  EXPECT_EQ(back.scene.objects[1].name, "b");
  EXPECT_EQ(back.scene.files, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(back.scene.describe_triangle(5), "b: face 1");
  EXPECT_EQ(back.stats.welded_vertices, 0u);

  // Arrays weld and drop unused vertices as a file does: the same soup as an OFF file and as
  // arrays gives one scene.
  const std::vector<double> xyz{0, 0, 0, 1, 0, 0, 0, 1, 0, -0.0, 0, 0, 9, 9, 9, 0, 0, 1};
  const std::vector<std::int64_t> tri{0, 1, 2, 3, 2, 5, 1, 5, 2, 0, 5, 1};
  const ReadResult off = read_mem("s.off",
                                  "OFF\n6 4 0\n0 0 0\n1 0 0\n0 1 0\n-0.0 0 0\n9 9 9\n0 0 1\n"
                                  "3 0 1 2\n3 3 2 5\n3 1 5 2\n3 0 5 1\n");
  const voronoi::MeshArrays soup[1] = {{"s", xyz, tri}};
  const ReadResult arr = voronoi::read_scene_from_arrays(soup);
  ASSERT_TRUE(off.error.ok() && arr.error.ok()) << arr.error.describe();
  EXPECT_TRUE(same_scene(arr.scene, off.scene));
  EXPECT_EQ(arr.stats.welded_vertices, 1u);
  EXPECT_EQ(arr.stats.unreferenced_vertices, 1u);
  EXPECT_EQ(arr.scene.vertices.size(), 4u);
}

TEST(ReadSceneArrays, BadArraysNameTheVertexOrTriangle) {
  const std::vector<double> xyz{0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<std::int64_t> tri{0, 1, 2, 2, 1, 0};
  auto read = [](std::vector<double> v, std::vector<std::int64_t> t) {
    const voronoi::MeshArrays m[1] = {{"m", v, t}};
    return voronoi::read_scene_from_arrays(m).error;
  };
  EXPECT_TRUE(read(xyz, tri).ok());
  std::vector<double> nan = xyz;
  nan[7] = std::numeric_limits<double>::quiet_NaN();
  voronoi::Error e = read(nan, tri);
  EXPECT_EQ(e.status, Status::kNonFiniteCoordinate);
  EXPECT_EQ(e.describe(), "m: vertex 2: non-finite coordinate nan (non-finite-coordinate)");
  std::vector<std::int64_t> out = tri;
  out[4] = 3;
  e = read(xyz, out);
  EXPECT_EQ(e.describe(), "m: face 1: index 3 out of range [0, 3) (bad-index)");
  out[4] = -1;
  EXPECT_EQ(read(xyz, out).status, Status::kBadIndex);
  EXPECT_EQ(read(xyz, {0, 1}).status, Status::kBadCount);
  EXPECT_EQ(read({0, 0}, tri).status, Status::kBadCount);
  EXPECT_EQ(read(xyz, {}).status, Status::kNoTriangles);
  EXPECT_EQ(read({}, tri).status, Status::kBadIndex);
  EXPECT_EQ(voronoi::read_scene_from_arrays({}).error.status, Status::kInvalidArgument);
  // Any mesh without triangles fails the whole read, even when another has some.
  const voronoi::MeshArrays two[2] = {{"a", xyz, tri}, {"b", xyz, {}}};
  e = voronoi::read_scene_from_arrays(two).error;
  EXPECT_EQ(e.status, Status::kNoTriangles);
  EXPECT_EQ(e.file, "b");
}

// No exception leaves an entry point: no_throw turns it into kInternal naming it.
TEST(Status, NoThrowTurnsExceptionsIntoInternalErrors) {
  struct Result {
    voronoi::Error error;
    int value = 0;
  };
  const Result ok = voronoi::no_throw<Result>([] { return Result{{}, 42}; });
  EXPECT_TRUE(ok.error.ok());
  EXPECT_EQ(ok.value, 42);
  const Result oom = voronoi::no_throw<Result>([]() -> Result { throw std::bad_alloc(); });
  EXPECT_EQ(oom.error.status, voronoi::Status::kInternal);
  EXPECT_EQ(oom.error.message, "out of memory");
  const Result cgal =
      voronoi::no_throw<Result>([]() -> Result { throw std::runtime_error("precondition"); });
  EXPECT_EQ(cgal.error.status, voronoi::Status::kInternal);
  EXPECT_EQ(cgal.error.message, "exception: precondition");
  const Result other = voronoi::no_throw<Result>([]() -> Result { throw 7; });
  EXPECT_EQ(other.error.message, "unknown exception");
  EXPECT_EQ(other.value, 0);
}

}  // namespace
