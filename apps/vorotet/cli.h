// Shared plumbing of the vorotet subcommands: global options, error reporting, exit codes.
// Each subcommand lives in its own file (cmd_<name>.cpp) and is thin: parse, call the library,
// write. Exit codes: 0 ok, 1 internal error, 2 bad input or usage.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "voronoi/status.h"

namespace vorotet_cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitCannotWrite = 3;  ///< an output cannot be written (kIoError)

/// Options every subcommand has.
struct Global {
  bool quiet = false;       ///< --quiet: no progress, no summary on stderr
  std::string stats_path;   ///< --stats FILE.json: counts and timings
  int exit_code = kExitOk;  ///< set by the subcommand callback
};

/// Prints one line naming the file and place to stderr; returns the exit code for it.
int report(const voronoi::Error& error);

/// Before a long computation: false (reported, g.exit_code set) when the directory of one of
/// the output paths does not exist. Empty paths are skipped.
bool outputs_writable(std::initializer_list<std::string_view> paths, Global& g);

/// True when stderr is a terminal and --quiet is off (progress is shown then).
bool show_progress(const Global& g);

/// Writes `json` to g.stats_path (if set) atomically; returns an exit code.
int write_stats(const Global& g, const std::string& json);

/// Adds --quiet and --stats to a subcommand.
void add_global_options(CLI::App& sub, Global& g);

/// Minimal JSON writer for stats (objects of numbers/strings/bools, nested).
class Json {
 public:
  Json& begin_object(const std::string& key = "");
  Json& end_object();
  Json& begin_array(const std::string& key = "");
  Json& end_array();
  Json& value(const std::string& key, double v);
  Json& value(const std::string& key, long long v);
  Json& value(const std::string& key, unsigned long long v);
  Json& value(const std::string& key, int v) { return value(key, static_cast<long long>(v)); }
  Json& value(const std::string& key, unsigned v) {
    return value(key, static_cast<unsigned long long>(v));
  }
  Json& value(const std::string& key, unsigned long v) {
    return value(key, static_cast<unsigned long long>(v));
  }
  Json& value(const std::string& key, bool v);
  Json& value(const std::string& key, const std::string& v);
  Json& value(const std::string& key, const char* v) { return value(key, std::string(v)); }
  std::string str() const { return out_ + "\n"; }

 private:
  void key(const std::string& k);
  std::string out_;
  std::vector<bool> first_{true};
};

// Subcommand registration: one function per file.
void register_info(CLI::App& app, Global& g);
void register_nearest(CLI::App& app, Global& g);
void register_distance(CLI::App& app, Global& g);
void register_convex_medial(CLI::App&, Global&);
void register_voronoi(CLI::App&, Global&);
void register_offset(CLI::App&, Global&);

}  // namespace vorotet_cli
