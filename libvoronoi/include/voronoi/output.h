// Writing outputs safely: never leave a half-written file behind.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <string_view>

#include "voronoi/status.h"

namespace voronoi {

/// Writes `path` atomically: `write` fills a temporary file beside it (same directory), which is
/// renamed over `path` only when `write` returns true and the stream is good. On any failure the
/// temporary is removed and `path` is left untouched.
/// Returns kIoError (with the path and the reason) or kOk; an Error that `write` returns
/// through `inner` is passed on unchanged.
Error write_file_atomically(const std::string& path,
                            const std::function<bool(std::ostream&, Error& inner)>& write);

/// Convenience: writes `bytes` atomically.
Error write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace voronoi
