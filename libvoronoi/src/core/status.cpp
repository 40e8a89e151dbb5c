#include "voronoi/status.h"

namespace voronoi {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kFileNotFound: return "file-not-found";
    case Status::kEmptyFile: return "empty-file";
    case Status::kUnsupportedFormat: return "unsupported-format";
    case Status::kNotAMesh: return "not-a-mesh";
    case Status::kTruncated: return "truncated";
    case Status::kBadHeader: return "bad-header";
    case Status::kBadCount: return "bad-count";
    case Status::kBadNumber: return "bad-number";
    case Status::kNonFiniteCoordinate: return "non-finite-coordinate";
    case Status::kBadIndex: return "bad-index";
    case Status::kBadFace: return "bad-face";
    case Status::kUnsupportedProperty: return "unsupported-property";
    case Status::kNoTriangles: return "no-triangles";
    case Status::kNotConvex: return "not-convex";
    case Status::kInvalidArgument: return "invalid-argument";
    case Status::kCancelled: return "cancelled";
    case Status::kIoError: return "io-error";
    case Status::kInternal: return "internal-error";
  }
  return "unknown";
}

bool is_input_error(Status s) {
  return s != Status::kOk && s != Status::kCancelled && s != Status::kIoError &&
         s != Status::kInternal;
}

Error make_error(Status status, std::string message) {
  Error e;
  e.status = status;
  e.message = std::move(message);
  return e;
}

Error make_error(Status status, std::string_view file, std::int64_t line, std::string message,
                 std::int64_t element, std::string_view element_kind) {
  Error e = make_error(status, std::move(message));
  e.file = std::string(file);
  e.line = line;
  e.element = element;
  e.element_kind = std::string(element_kind);
  return e;
}

std::string Error::describe() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (element >= 0) {
    out += (element_kind.empty() ? std::string("element") : element_kind) + " " +
           std::to_string(element) + ": ";
  }
  out += message.empty() ? std::string(to_string(status)) : message;
  out += " (" + std::string(to_string(status)) + ")";
  return out;
}

}  // namespace voronoi
