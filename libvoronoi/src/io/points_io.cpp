#include "voronoi/points_io.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace voronoi {

PointsResult parse_points(const std::string& name, std::string_view text) {
  PointsResult r;
  std::int64_t line_no = 0;
  std::size_t pos = 0;
  auto fail = [&](Status s, const std::string& msg) {
    r.error = {s, name, line_no, -1, "", msg};
    r.points.clear();
    return r;
  };
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    double xyz[3];
    int count = 0;
    std::size_t i = 0;
    while (i < line.size()) {
      const char c = line[i];
      if (c == ' ' || c == '\t' || c == ',' || c == '\r') {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != ',' &&
             line[j] != '\r') {
        ++j;
      }
      const std::string_view token = line.substr(i, j - i);
      if (count == 3) return fail(Status::kBadHeader, "more than three numbers on a point line");
      double v;
      const char* first = token.data();
      if (!token.empty() && token[0] == '+') ++first;
      const auto [ptr, ec] = std::from_chars(first, token.data() + token.size(), v);
      if (ec != std::errc() || ptr != token.data() + token.size()) {
        return fail(Status::kBadNumber, "'" + std::string(token) + "' is not a number");
      }
      if (!std::isfinite(v)) {
        return fail(Status::kNonFiniteCoordinate, "coordinate '" + std::string(token) +
                                                      "' is not finite");
      }
      xyz[count++] = v;
      i = j;
    }
    if (count == 0) continue;
    if (count != 3) {
      return fail(Status::kBadHeader,
                  "expected three numbers 'x y z', found " + std::to_string(count));
    }
    r.points.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  return r;
}

PointsResult read_points(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    PointsResult r;
    r.error = make_error(Status::kFileNotFound, path, 0, "cannot open point file");
    return r;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_points(path, ss.str());
}

}  // namespace voronoi
