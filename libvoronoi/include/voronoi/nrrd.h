// NRRD output of sample grids (distance fields, closest-site ids), and a strict reader for tests.
//
// Files are single-file NRRD0004 (attached header, raw little-endian data, x fastest):
//   NRRD0004
//   # Vorotet ...
//   type: float                       (or uint32)
//   dimension: 3
//   space dimension: 3
//   sizes: nx ny nz
//   space directions: (h,0,0) (0,h,0) (0,0,h)
//   kinds: domain domain domain
//   endian: little
//   encoding: raw
//   space origin: (x,y,z)
//   <blank line, then nx*ny*nz raw samples>
// Numbers are printed with %.17g, so origin and spacing read back bit for bit.
//
// Viewer conventions. The space is unnamed (`space dimension: 3`, no `space:` field), so no
// reader flips axes: ParaView (vtkNrrdReader) takes `space origin` and the lengths of the
// `space directions` as the image origin and spacing, in scene coordinates. ITK (so 3D Slicer)
// applies no RAS/LPS conversion to an unnamed space: it takes the numbers as its LPS physical
// coordinates, which Slicer displays in RAS as (-x, -y, z); mesh files that Slicer reads as
// LPS (its default for model files in recent versions) overlay the field. Known reader quirk:
// vtkNrrdReader reads a grid with nx <= 9 as a 2D image of nx-component vectors; use nx >= 10
// for grids meant for ParaView.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "voronoi/distance_field.h"
#include "voronoi/status.h"

namespace voronoi {

struct NrrdOptions {
  /// Written as `content: ...` when not empty (what the samples are, e.g. "signed distance").
  /// Must be one line.
  std::string content;
  /// Written as `key:=value` lines (ITK keeps them as metadata). Keys must not be empty nor
  /// contain ":="; neither part may contain a line break.
  std::vector<std::pair<std::string, std::string>> key_values;
};

/// Writes a float32 NRRD of `values` (grid.size() samples, x fastest) on `grid`, atomically
/// (write_file_atomically: a failed write leaves `path` untouched).
/// Returns kInvalidArgument (empty grid, non-positive or non-finite spacing, non-finite origin,
/// values.size() != grid.size(), a malformed option), kIoError, or kOk. Cost: linear.
Error write_nrrd(const std::string& path, const GridSpec& grid, std::span<const float> values,
                 const NrrdOptions& options = {});

/// Same for uint32 samples (closest-site ids; kNoSite = 4294967295 marks "none").
Error write_nrrd(const std::string& path, const GridSpec& grid,
                 std::span<const std::uint32_t> values, const NrrdOptions& options = {});

/// The header text write_nrrd writes (through the blank line that ends it), for `type` "float"
/// or "uint32". No validation beyond what write_nrrd does first.
std::string nrrd_header(const GridSpec& grid, std::string_view type,
                        const NrrdOptions& options = {});

enum class NrrdType : std::uint8_t { kFloat, kUInt32 };

struct NrrdReadResult {
  Error error;  ///< names the file and the 1-based header line on a bad header
  NrrdType type = NrrdType::kFloat;
  GridSpec grid;
  std::vector<float> values;       ///< type kFloat: grid.size() samples, x fastest
  std::vector<std::uint32_t> ids;  ///< type kUInt32: grid.size() samples, x fastest
  std::string content;             ///< the `content` field, if any
  std::vector<std::pair<std::string, std::string>> key_values;  ///< `key:=value` lines, in order
};

/// Reads a single-file NRRD of the dialect write_nrrd writes, strictly: magic NRRD0001..5;
/// fields type (float or uint32, with NRRD's synonyms), dimension 3, space dimension 3, sizes,
/// space directions (axis-aligned, positive, all equal: GridSpec has one spacing), space origin,
/// endian (little or big), encoding raw, optional kinds (domain or space), content, comments
/// and key:=value lines; dimension before the per-axis fields and space dimension before the
/// space vectors, as teem requires. Anything else, a duplicate or a missing field is an error,
/// as is a data part of the wrong length.
/// Returns kFileNotFound, kIoError, kEmptyFile, kNotAMesh (no NRRD magic), kBadHeader,
/// kUnsupportedFormat (valid NRRD this reader does not handle: another type, encoding, a named
/// space, ...), kBadNumber, kBadCount (bad sizes, or bytes after the data), kTruncated (no end
/// of header, or fewer data bytes than the sizes need), or kOk. Cost: linear in the file size.
NrrdReadResult read_nrrd(const std::string& path);

/// read_nrrd of in-memory bytes; `name` is used in messages.
NrrdReadResult read_nrrd_from_memory(const std::string& name, std::string_view bytes);

}  // namespace voronoi
