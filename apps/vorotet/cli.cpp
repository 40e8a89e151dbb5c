#include "cli.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "voronoi/output.h"

namespace vorotet_cli {

int report(const voronoi::Error& error) {
  std::cerr << "vorotet: " << error.describe() << "\n";
  if (error.status == voronoi::Status::kIoError) return kExitCannotWrite;
  return voronoi::is_input_error(error.status) ? kExitBadInput : kExitInternal;
}

bool outputs_writable(std::initializer_list<std::string_view> paths, Global& g) {
  for (std::string_view out : paths) {
    if (out.empty()) continue;
    const std::filesystem::path dir = std::filesystem::path(out).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      g.exit_code =
          report(voronoi::make_error(voronoi::Status::kIoError, out, 0,
                                     "output directory '" + dir.string() + "' does not exist"));
      return false;
    }
  }
  return true;
}

bool show_progress(const Global& g) { return !g.quiet && ::isatty(STDERR_FILENO); }

int write_stats(const Global& g, const std::string& json) {
  if (g.stats_path.empty()) return kExitOk;
  const voronoi::Error err = voronoi::write_file_atomically(g.stats_path, json);
  return err.ok() ? kExitOk : report(err);
}

void add_global_options(CLI::App& sub, Global& g) {
  sub.add_flag("-q,--quiet", g.quiet, "No progress or summary on stderr");
  sub.add_option("--stats", g.stats_path, "Write counts and timings as JSON to this file");
}

static std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out;
}

void Json::key(const std::string& k) {
  if (!first_.back()) out_ += ",";
  first_.back() = false;
  out_ += "\n" + std::string(2 * (first_.size() - 1), ' ');
  if (!k.empty()) out_ += "\"" + escape(k) + "\": ";
}
Json& Json::begin_object(const std::string& k) {
  if (!out_.empty()) key(k);
  out_ += "{";
  first_.push_back(true);
  return *this;
}
Json& Json::end_object() {
  first_.pop_back();
  out_ += "\n" + std::string(2 * (first_.size() - 1), ' ') + "}";
  return *this;
}
Json& Json::begin_array(const std::string& k) {
  key(k);
  out_ += "[";
  first_.push_back(true);
  return *this;
}
Json& Json::end_array() {
  first_.pop_back();
  out_ += "\n" + std::string(2 * (first_.size() - 1), ' ') + "]";
  return *this;
}
Json& Json::value(const std::string& k, double v) {
  key(k);
  if (std::isfinite(v)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out_ += buf;
  } else {
    out_ += "null";
  }
  return *this;
}
Json& Json::value(const std::string& k, long long v) {
  key(k);
  out_ += std::to_string(v);
  return *this;
}
Json& Json::value(const std::string& k, unsigned long long v) {
  key(k);
  out_ += std::to_string(v);
  return *this;
}
Json& Json::value(const std::string& k, bool v) {
  key(k);
  out_ += v ? "true" : "false";
  return *this;
}
Json& Json::value(const std::string& k, const std::string& v) {
  key(k);
  out_ += "\"" + escape(v) + "\"";
  return *this;
}

}  // namespace vorotet_cli
