// Shared plumbing of the vorotet subcommands: global options, error reporting, exit codes.
// Each subcommand lives in its own file (cmd_<name>.cpp) and is thin: parse, call the library,
// write. Exit codes: 0 ok, 1 internal error, 2 bad input or usage, 3 an output that cannot be
// written. Every subcommand checks all its options and opens all its outputs (Outputs::open)
// before it reads its input, and writes its outputs all or none.
#pragma once

#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "voronoi/status.h"
#include "voronoi/tet_grid.h"

namespace vorotet_cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitCannotWrite = 3;  ///< an output cannot be written (kIoError)

/// The program's name in messages ("vorotet"; vorotet-mesh sets its own).
extern const char* program_name;

/// Options every subcommand has.
struct Global {
  bool quiet = false;       ///< --quiet: no progress, no summary on stderr
  std::string stats_path;   ///< --stats FILE.json: counts and timings
  double max_memory = 0.0;  ///< --max-memory GiB, for the jobs that build grids; 0: the default
  int exit_code = kExitOk;  ///< set by the subcommand callback
};

/// Prints one line naming the file and place to stderr; returns the exit code for it. An option
/// error (kInvalidArgument without a file) is printed without a place, and a library message
/// that starts with an option's field name ("threads must be >= 0", "weld_tolerance must ...")
/// names the option as it is typed (--threads, --weld-tolerance).
int report(const voronoi::Error& error);

/// A usage error (kInvalidArgument) with this message, for report.
voronoi::Error usage(std::string message);

/// The outputs of one run, written all or none. open() takes every output path before any work:
/// each must name a file (not a directory) in an existing directory where a new file can be
/// created, which is shown by creating its temporary there; the --stats path is taken too.
/// write() fills an output's temporary; commit() renames every written temporary over its path
/// once all writes succeeded. What is not committed is removed when the Outputs go: an error
/// after open(), or a failed secondary write, leaves neither an output nor a temporary.
class Outputs {
 public:
  explicit Outputs(Global& g) : g_(g) {}
  ~Outputs();
  Outputs(const Outputs&) = delete;
  Outputs& operator=(const Outputs&) = delete;

  /// (option as typed, path) pairs; empty paths are skipped. False (reported, g.exit_code set:
  /// 3 when an output cannot be written, 2 when two options name one file) on failure.
  bool open(std::initializer_list<std::pair<std::string_view, std::string>> outputs);
  /// Writes the output `path` (given to open) by calling `write` with its temporary path; false
  /// (reported, g.exit_code set) when `write` fails.
  bool write(const std::string& path,
             const std::function<voronoi::Error(const std::string& temporary)>& write);
  /// Writes `json` to the --stats path, if any (see write).
  bool write_stats(const std::string& json);
  /// Renames every written temporary over its path; false (reported, g.exit_code set, the
  /// outputs already renamed removed) when a rename fails.
  bool commit();

 private:
  struct Output {
    std::string option, path, temporary;
    bool written = false;
  };
  bool add(std::string_view option, const std::string& path);
  Global& g_;
  std::vector<Output> outputs_;
};

/// A length option's text: "0.5" -> 0.5 (absolute); "2%" -> 0.02 L. nullopt when it is not a
/// finite number.
std::optional<double> parse_length(const std::string& text, double L);

/// True when stderr is a terminal and --quiet is off (progress is shown then).
bool show_progress(const Global& g);

/// Adds --quiet and --stats to a subcommand.
void add_global_options(CLI::App& sub, Global& g);

/// Adds --max-memory GiB (> 0) to a subcommand that builds a grid.
void add_memory_option(CLI::App& sub, Global& g);

/// Bytes a job may plan to use: --max-memory, else half the physical memory (or half the
/// cgroup's memory limit when that is lower).
double memory_budget(const Global& g);

/// Before allocating: false (reported as "SUBJECT would need about X GiB (WHAT); HOW or raise
/// --max-memory", e.g. "the grid", "2.8e+09 root cells", "lower --resolution"; g.exit_code = 2)
/// when `bytes` exceed memory_budget(g).
bool within_budget(double bytes, const std::string& subject, const std::string& what,
                   const std::string& how, Global& g);

/// Peak memory per cell of a TetGrid with its job around it, measured as the growth of the max
/// RSS (/usr/bin/time -v) over the growth of the cells between two --resolution values at
/// --max-depth 0 (every cell a root and a leaf), on data/l_bracket.off, --threads 2:
///   offset --distance 2%  N 48 -> 96: 61 -> 304 MB, 0.31 -> 2.45 M cells: 116 B per cell;
///                         N 96 -> 160: 304 -> 1144 MB, 2.45 -> 11.3 M cells: 99 B per cell;
///   voronoi (filter all)  N 48 -> 96: 57 -> 330 MB, 0.30 -> 2.33 M cells: 137 B per cell.
/// The largest, rounded up. A budget on the root cells is a lower bound of the job's memory:
/// refinement near the input adds cells (offset N = 8, default depth: 142 k cells, 44 MB).
inline constexpr double kBytesPerRootCell = 140.0;
/// The same for a refined grid, with the mesh that comes out of it (offset, whose refinement
/// stops at memory_budget / kBytesPerCell cells): offset data/l_bracket.off --distance 2% at the
/// default resolution, --tolerance 1e-3 -> 2e-4 -> 5e-5: 44 -> 173 -> 543 MB max RSS for 0.14 ->
/// 0.68 -> 2.33 M cells, 243 and 230 B per cell. Rounded up.
inline constexpr double kBytesPerCell = 250.0;

/// Before a TetGrid is built: false (reported) when its root cells (times 2^max_depth for a
/// uniform grid) exceed the budget (within_budget); else says on stderr (unless --quiet) when
/// --max-depth is lowered to what the grid's lattice allows (layout.max_depth).
bool grid_fits(const voronoi::GridLayout& layout, bool uniform, const char* command,
               int asked_depth, Global& g);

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
