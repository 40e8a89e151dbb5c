#include "voronoi/output.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

namespace voronoi {

Error write_file_atomically(const std::string& path,
                            const std::function<bool(std::ostream&, Error& inner)>& write) {
  namespace fs = std::filesystem;
  auto io_error = [&](std::string message) {
    return make_error(Status::kIoError, path, 0, std::move(message));
  };
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return io_error("output directory '" + dir.string() + "' does not exist");
  }
  // Unique temporary name in the target's directory, so rename() is atomic.
  const fs::path tmp = dir / ("." + target.filename().string() + "." +
                              std::to_string(::getpid()) + "." +
                              std::to_string(std::random_device{}()) + ".tmp");
  Error inner;
  bool ok = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      return io_error(std::string("cannot create temporary file: ") + std::strerror(errno));
    }
    ok = write(out, inner);
    out.flush();
    ok = ok && out.good();
  }
  if (!ok) {
    fs::remove(tmp, ec);
    if (!inner.ok()) return inner;
    return io_error("write failed");
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const Error err =
        io_error(std::string("cannot rename temporary file: ") + std::strerror(errno));
    fs::remove(tmp, ec);
    return err;
  }
  return Error{};
}

Error write_file_atomically(const std::string& path, std::string_view bytes) {
  return write_file_atomically(path, [&](std::ostream& out, Error&) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return true;
  });
}

}  // namespace voronoi
