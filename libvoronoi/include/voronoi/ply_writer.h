// Binary PLY output of labeled soups: vertices with named scalar properties, polygons and edges
// with named scalar properties. Used for every non-manifold result (medial sheets, seams, Voronoi
// sheets), where a half-edge mesh cannot hold the output.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "voronoi/status.h"

namespace voronoi {

/// Values of one named scalar property, one per element (vertex, face or edge). The alternative
/// chosen gives the PLY type: int32 -> "int", uint32 -> "uint", float -> "float",
/// double -> "double".
using PlyValues = std::variant<std::vector<std::int32_t>, std::vector<std::uint32_t>,
                               std::vector<float>, std::vector<double>>;

/// One named per-element scalar property. `name` must be a non-empty token of letters, digits
/// and '_' and must not repeat a name of the same element (nor x, y, z for vertices, nor
/// vertex1, vertex2 for edges, nor vertex_indices for faces).
struct PlyProperty {
  std::string name;
  PlyValues values;
};

/// Precision of the vertex coordinates in the file.
enum class PlyCoordinates {
  kDouble,  ///< property double x/y/z (exact copy of the input)
  kFloat,   ///< property float x/y/z (rounded to nearest float; smaller, what most viewers expect)
};

/// A labeled soup: shared vertices, polygons and edges that need not form a manifold.
/// Faces are stored flat: face k has corners face_indices[face_offsets[k] .. face_offsets[k+1]).
/// Leave face_offsets empty for no faces (the `face` element is then omitted); leave edges
/// empty for no edges (the `edge` element is then omitted).
struct PlySoup {
  std::vector<Eigen::Vector3d> vertices;  ///< #V positions
  PlyCoordinates coordinates = PlyCoordinates::kDouble;
  std::vector<PlyProperty> vertex_properties;  ///< each holds #V values

  std::vector<std::uint32_t> face_offsets;   ///< #F+1 offsets into face_indices, [0] == 0
  std::vector<std::uint32_t> face_indices;   ///< corners, indices into vertices
  std::vector<PlyProperty> face_properties;  ///< each holds #F values

  std::vector<std::array<std::uint32_t, 2>> edges;  ///< #E pairs of vertex indices
  std::vector<PlyProperty> edge_properties;         ///< each holds #E values

  std::vector<std::string> comments;  ///< header comment lines (no newlines in them)

  /// Appends a polygon given by its corner indices (at least three).
  void add_face(std::initializer_list<std::uint32_t> corners);
  void add_face(const std::vector<std::uint32_t>& corners);
  /// Number of faces (face_offsets.size() - 1, or 0 when face_offsets is empty).
  std::size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
};

/// Checks `soup` for what write_ply needs: property sizes match their element counts, names are
/// valid and unique, face offsets are monotone with at least three corners per face, every index
/// is in range, coordinates are finite, counts fit in int32.
/// Returns kInvalidArgument with a sentence naming the offending item, or kOk.
Error validate_ply_soup(const PlySoup& soup);

/// Encodes `soup` as binary little-endian PLY 1.0 into `out` (replacing its contents). Faces use
/// `property list uchar int vertex_indices` (`list int int` when a face has more than 255
/// corners); edges use `property int vertex1`, `property int vertex2` (the convention MeshLab and
/// the rply/vcg readers use). Cost: linear in the soup size.
/// Returns what validate_ply_soup returns; `out` is cleared on failure.
Error encode_ply(const PlySoup& soup, std::string& out);

/// Writes `soup` to `path` through write_file_atomically (a failed write leaves no file).
/// Returns kInvalidArgument (bad soup), kIoError (with the path), or kOk.
Error write_ply(const std::string& path, const PlySoup& soup);

}  // namespace voronoi
