// Tetrahedral meshes through TetGen (tetmesh.h).
#include "tetmesh.h"

#include <sys/wait.h>
#include <tetgen.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <new>
#include <numbers>

namespace vorotet_mesh {

namespace {

/// What TetGen's terminatetetgen codes mean (tetgen.h).
std::string tetgen_reason(int code) {
  switch (code) {
    case 1:
      return "out of memory";
    case 2:
      return "an internal error of TetGen";
    case 3:
      return "the boundary intersects itself";
    case 4:
      return "a very small input feature (TetGen's -T tolerance)";
    case 5:
      return "two very close boundary facets";
    case 10:
      return "an input error";
    default:
      return "code " + std::to_string(code);
  }
}

double orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a);
}

/// What the child process sends back: TetGen's points, tets and region attributes.
struct TetgenOutput {
  std::vector<Vec3> points;
  std::vector<std::array<std::uint32_t, 4>> tets;
  std::vector<std::int64_t> regions;
};

bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

/// The child: TetGen on `in`, its output down `fd` (counts, then points, tets, regions); exits
/// 0, or 10 + TetGen's error code, or 9 when the pipe breaks. Never returns.
[[noreturn]] void tetgen_child(std::string switches, tetgenio& in, int fd, int log_fd) {
  ::dup2(log_fd, STDOUT_FILENO);  // TetGen's messages, for the parent to quote
  ::dup2(log_fd, STDERR_FILENO);
  std::setvbuf(stdout, nullptr, _IONBF, 0);  // what it said before a crash is kept
  tetgenio out;
  tetgenbehavior b;
  if (!b.parse_commandline(switches.data())) std::_Exit(9);
  try {
    tetrahedralize(&b, &in, &out);
  } catch (int code) {
    std::fflush(stdout);
    std::_Exit(10 + std::clamp(code, 0, 100));
  } catch (...) {
    std::fflush(stdout);
    std::_Exit(10 + 1);
  }
  std::fflush(stdout);
  const std::uint64_t counts[2] = {static_cast<std::uint64_t>(out.numberofpoints),
                                   static_cast<std::uint64_t>(out.numberoftetrahedra)};
  bool ok = write_all(fd, counts, sizeof counts) &&
            write_all(fd, out.pointlist, sizeof(REAL) * 3 * out.numberofpoints) &&
            write_all(fd, out.tetrahedronlist, sizeof(int) * 4 * out.numberoftetrahedra);
  const int nattr = out.numberoftetrahedronattributes;
  for (int t = 0; ok && t < out.numberoftetrahedra; ++t) {
    const double r = nattr > 0 ? out.tetrahedronattributelist[nattr * t] : 0.0;
    ok = write_all(fd, &r, sizeof r);
  }
  std::_Exit(ok ? 0 : 9);
}

/// The last line of TetGen's messages that says what went wrong, else its last line.
std::string tetgen_message(const std::string& log) {
  std::string last, any;
  std::size_t start = 0;
  while (start < log.size()) {
    std::size_t end = log.find('\n', start);
    if (end == std::string::npos) end = log.size();
    std::string line = log.substr(start, end - start);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    const std::size_t first = line.find_first_not_of(' ');
    if (first != std::string::npos) any = line.substr(first);
    if (first != std::string::npos &&
        (line.find("rror") != std::string::npos || line.find("etected") != std::string::npos ||
         line.find("ntersect") != std::string::npos)) {
      last = line.substr(first);
    }
    start = end + 1;
  }
  return last.empty() ? any : last;
}

/// Runs TetGen on `in` in a child process and reads its output back.
voronoi::Error run_tetgen(const std::string& switches, tetgenio& in, TetgenOutput& out) {
  using voronoi::Status;
  int fds[2];
  std::FILE* log = std::tmpfile();
  if (log == nullptr || ::pipe(fds) != 0) {
    if (log) std::fclose(log);
    return voronoi::make_error(Status::kInternal, "cannot start TetGen: no pipe or log file");
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    std::fclose(log);
    return voronoi::make_error(Status::kInternal, "cannot start TetGen: fork failed");
  }
  if (pid == 0) {
    ::close(fds[0]);
    tetgen_child(switches, in, fds[1], ::fileno(log));
  }
  ::close(fds[1]);
  std::vector<char> bytes;
  char buf[1 << 16];
  for (;;) {
    const ssize_t k = ::read(fds[0], buf, sizeof buf);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    bytes.insert(bytes.end(), buf, buf + k);
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string messages;
  std::rewind(log);
  for (int c; (c = std::fgetc(log)) != EOF;) messages.push_back(static_cast<char>(c));
  std::fclose(log);
  const std::string said = tetgen_message(messages);
  const std::string quoted = said.empty() ? "" : " (TetGen: \"" + said + "\")";
  if (WIFSIGNALED(status)) {
    return voronoi::make_error(
        Status::kInvalidArgument,
        "TetGen failed: it crashed (signal " + std::to_string(WTERMSIG(status)) + ")" + quoted);
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 9;
  if (code >= 10) {
    // Its own bugs are ours to report; the rest comes of the boundary or the options.
    return voronoi::make_error(code == 12 ? Status::kInternal : Status::kInvalidArgument,
                               "TetGen failed: " + tetgen_reason(code - 10) + quoted);
  }
  if (code != 0) {  // 9: a broken pipe; others: the runtime stopped it (a sanitizer, exit())
    return voronoi::make_error(
        Status::kInvalidArgument,
        "TetGen failed: its process exited with code " + std::to_string(code) + quoted);
  }
  std::uint64_t counts[2];
  if (bytes.size() < sizeof counts) {
    return voronoi::make_error(Status::kInternal, "TetGen's process sent no mesh" + quoted);
  }
  std::memcpy(counts, bytes.data(), sizeof counts);
  const std::uint64_t np = counts[0], nt = counts[1];
  if (bytes.size() != sizeof counts + np * 3 * sizeof(REAL) + nt * (4 * sizeof(int) + 8)) {
    return voronoi::make_error(Status::kInternal, "TetGen's process sent a broken mesh");
  }
  const char* p = bytes.data() + sizeof counts;
  out.points.resize(np);
  for (std::uint64_t i = 0; i < np; ++i, p += 3 * sizeof(REAL)) {
    REAL x[3];
    std::memcpy(x, p, sizeof x);
    out.points[i] = Vec3(x[0], x[1], x[2]);
  }
  out.tets.resize(nt);
  for (std::uint64_t t = 0; t < nt; ++t, p += 4 * sizeof(int)) {
    int c[4];
    std::memcpy(c, p, sizeof c);
    for (int k = 0; k < 4; ++k) {
      if (c[k] < 0 || static_cast<std::uint64_t>(c[k]) >= np) {
        return voronoi::make_error(Status::kInternal, "TetGen's process sent a broken mesh");
      }
      out.tets[t][k] = static_cast<std::uint32_t>(c[k]);
    }
  }
  out.regions.resize(nt);
  for (std::uint64_t t = 0; t < nt; ++t, p += 8) {
    double r;
    std::memcpy(&r, p, sizeof r);
    out.regions[t] = static_cast<std::int64_t>(std::llround(r));
  }
  return {};
}

}  // namespace

std::string tetgen_switches(const TetgenOptions& o) {
  std::string s = o.keep_surface ? "pYzA" : "pzA";
  if (!o.switches.empty()) return s + o.switches;
  char buf[96];
  if (o.radius_edge > 0.0) {
    std::snprintf(buf, sizeof buf, "q%.17g", o.radius_edge);
    s += buf;
    if (o.min_dihedral > 0.0) {
      std::snprintf(buf, sizeof buf, "/%.17g", o.min_dihedral);
      s += buf;
    }
  }
  if (o.max_volume > 0.0) {
    std::snprintf(buf, sizeof buf, "a%.17g", o.max_volume);
    s += buf;
  }
  if (!o.sizes.empty()) s += "m";
  return s;
}

voronoi::Error tetrahedralize(const medial::TriMesh& boundary, const TetgenOptions& options,
                              TetMesh& out) {
  using voronoi::Status;
  out = TetMesh();
  if (!options.sizes.empty() && options.sizes.size() != boundary.n_vertices()) {
    return voronoi::make_error(Status::kInvalidArgument, "one size per boundary vertex is needed");
  }
  tetgenio in;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(boundary.n_vertices());
  in.pointlist = new REAL[3 * boundary.n_vertices()];
  for (auto v : boundary.vertices()) {
    const auto& p = boundary.point(v);
    for (int k = 0; k < 3; ++k) in.pointlist[3 * v.idx() + k] = p[k];
  }
  if (!options.sizes.empty()) {
    in.numberofpointmtrs = 1;
    in.pointmtrlist = new REAL[options.sizes.size()];
    std::copy(options.sizes.begin(), options.sizes.end(), in.pointmtrlist);
  }
  in.numberoffacets = static_cast<int>(boundary.n_faces());
  in.facetlist = new tetgenio::facet[boundary.n_faces()];
  for (auto f : boundary.faces()) {
    tetgenio::facet& F = in.facetlist[f.idx()];
    tetgenio::init(&F);
    F.numberofpolygons = 1;
    F.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&F.polygonlist[0]);
    F.polygonlist[0].numberofvertices = 3;
    F.polygonlist[0].vertexlist = new int[3];
    int k = 0;
    for (auto v : boundary.fv_range(f)) F.polygonlist[0].vertexlist[k++] = v.idx();
  }
  std::string switches = tetgen_switches(options);
  // TetGen runs in a child process: after an error it frees its memory twice (terminatetetgen,
  // then its mesh's destructor) and crashes, so neither its exceptions nor its state can be
  // trusted in ours. The child sends back the mesh, or its exit says what went wrong.
  TetgenOutput tg;
  if (const voronoi::Error e = run_tetgen(switches, in, tg); !e.ok()) return e;
  if (tg.tets.empty()) return voronoi::make_error(Status::kInternal, "TetGen made no tetrahedra");
  // Each region's material test: the winding number of the boundary at the centroid of its
  // largest tet (far from the boundary compared with the tet's own size: 1 or 0, exactly summed).
  auto point = [&](int i) { return tg.points[i]; };
  auto corner = [&](int t, int k) { return static_cast<int>(tg.tets[t][k]); };
  auto region_of = [&](int t) { return tg.regions[t]; };
  const int ntets = static_cast<int>(tg.tets.size());
  std::map<std::int64_t, std::pair<double, int>> largest;  // region -> (volume, tet)
  for (int t = 0; t < ntets; ++t) {
    const double v = std::abs(orientation(point(corner(t, 0)), point(corner(t, 1)),
                                          point(corner(t, 2)), point(corner(t, 3))));
    auto [it, inserted] = largest.try_emplace(region_of(t), v, t);
    if (!inserted && v > it->second.first) it->second = {v, t};
  }
  std::map<std::int64_t, std::int32_t> material;  // TetGen's region -> ours (0: dropped)
  std::int32_t next = 1;
  for (const auto& [r, vt] : largest) {
    const int t = vt.second;
    const Vec3 c =
        (point(corner(t, 0)) + point(corner(t, 1)) + point(corner(t, 2)) + point(corner(t, 3))) /
        4.0;
    double w = 0.0;
    for (auto f : boundary.faces()) {
      std::array<Vec3, 3> p;
      int k = 0;
      for (auto v : boundary.fv_range(f)) {
        const auto& q = boundary.point(v);
        p[k++] = Vec3(q[0], q[1], q[2]);
      }
      w += voronoi::solid_angle(c, p[0], p[1], p[2]);
    }
    w /= 4.0 * std::numbers::pi;
    material[r] = w > 0.5 ? next++ : 0;
  }
  // The kept tets, positively oriented, over the points they use (in TetGen's order).
  std::vector<std::int64_t> index(tg.points.size(), -1);
  auto keep_point = [&](int i) {
    if (index[i] < 0) {
      index[i] = static_cast<std::int64_t>(out.points.size());
      out.points.push_back(point(i));
    }
    return static_cast<std::uint32_t>(index[i]);
  };
  std::map<std::array<std::uint32_t, 3>, int> faces;  // sorted corners -> count
  for (int t = 0; t < ntets; ++t) {
    const std::int32_t m = material[region_of(t)];
    if (m == 0) continue;
    std::array<std::uint32_t, 4> T;
    for (int k = 0; k < 4; ++k) T[k] = keep_point(corner(t, k));
    if (orientation(out.points[T[0]], out.points[T[1]], out.points[T[2]], out.points[T[3]]) < 0.0) {
      std::swap(T[2], T[3]);
    }
    out.tets.push_back(T);
    out.region.push_back(m);
  }
  // The boundary: the faces of one kept tet, oriented out of it.
  std::map<std::array<std::uint32_t, 3>, std::pair<int, std::array<std::uint32_t, 3>>> seen;
  for (const auto& T : out.tets) {
    // Faces opposite each corner, ordered so their normal points away from it.
    const std::array<std::array<std::uint32_t, 3>, 4> F{
        {{T[1], T[2], T[3]}, {T[0], T[3], T[2]}, {T[0], T[1], T[3]}, {T[0], T[2], T[1]}}};
    for (const auto& f : F) {
      std::array<std::uint32_t, 3> key = f;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = seen.try_emplace(key, 0, f);
      ++it->second.first;
    }
  }
  for (const auto& [key, cf] : seen) {
    if (cf.first == 1) out.boundary.push_back(cf.second);
  }
  return {};
}

}  // namespace vorotet_mesh
