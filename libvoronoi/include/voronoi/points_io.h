// Query-point files: one point per line, "x y z" separated by spaces or commas, '#' comments.
#pragma once

#include <string>
#include <vector>

#include "voronoi/scene.h"

namespace voronoi {

struct PointsResult {
  Error error;  ///< kFileNotFound, kBadNumber, kNonFiniteCoordinate, kBadHeader (wrong count)
  std::vector<Vec3> points;
};

/// Reads a point file. Blank lines and '#' comments (whole line or trailing) are skipped; every
/// other line must hold exactly three finite numbers. Errors name the file and line.
PointsResult read_points(const std::string& path);

/// Same, from memory; `name` is used in messages.
PointsResult parse_points(const std::string& name, std::string_view text);

}  // namespace voronoi
