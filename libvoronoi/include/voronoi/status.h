// Status codes and error reports shared by every Vorotet operation.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace voronoi {

/// What went wrong, if anything. No exception leaves the library: operations return a Status
/// (inside their result struct) and the CLI turns it into a message and an exit code.
enum class Status {
  kOk = 0,
  // Bad input (CLI exit code 2).
  kFileNotFound,         ///< the file cannot be opened
  kEmptyFile,            ///< the file has no bytes, or no data at all
  kUnsupportedFormat,    ///< unknown extension or magic
  kNotAMesh,             ///< the file is not a mesh of the named format
  kTruncated,            ///< the file ends before its header said it would
  kBadHeader,            ///< a header is malformed
  kBadCount,             ///< a header count lies (too few, too many, absurdly large)
  kBadNumber,            ///< a token that must be a number is not one
  kNonFiniteCoordinate,  ///< NaN or Inf in a vertex coordinate
  kBadIndex,             ///< a face index is out of range or negative
  kBadFace,              ///< a face with fewer than three vertices
  kUnsupportedProperty,  ///< a PLY property of a wrong or unsupported type
  kNoTriangles,          ///< the input holds no face at all
  kNotConvex,            ///< the input is not a convex polytope (convex-medial)
  kInvalidArgument,      ///< an option value is out of range
  // Not the input's fault.
  kCancelled,  ///< the progress callback asked to stop
  kIoError,    ///< writing an output failed
  kInternal,   ///< a bug: please report it
};

/// Short stable name of a status, e.g. "truncated".
std::string_view to_string(Status s);

/// True for the statuses caused by the input or the options (the CLI exits with 2 for them).
bool is_input_error(Status s);

/// A status with its place: file, 1-based line (0 when the format has none), 0-based element
/// (face, vertex or triangle) index (-1 when none), and a human sentence.
struct Error {
  Status status = Status::kOk;
  std::string file;
  std::int64_t line = 0;
  std::int64_t element = -1;
  std::string element_kind;  ///< "face", "vertex", "triangle", ... (what `element` counts)
  std::string message;

  bool ok() const { return status == Status::kOk; }
  /// One line: "FILE:LINE: face 12: index 40 out of range [0, 8) (bad-index)".
  std::string describe() const;
};

/// The way to build an Error: a status and a sentence, and where when known (a file, its
/// 1-based line, an element and what it counts).
Error make_error(Status status, std::string message);
Error make_error(Status status, std::string_view file, std::int64_t line, std::string message,
                 std::int64_t element = -1, std::string_view element_kind = {});

}  // namespace voronoi
