// The benchmark programs' harness (library vorotet_bench_harness): timing and medians, the
// machine and commit stamps of a report, the parent/child record protocol, the shared options,
// the benchmark meshes by name, Markdown cells, and rewriting one marked section of
// docs/BENCHMARKS.md while keeping the rest. Each program keeps its own tables (their columns
// are its job's).
//
// The protocol: the parent runs every configuration as a child process of its own binary
// (`--one ...`: a fresh heap for peak memory, a kill for a run past its cap), which prints one
// line "RESULT key=value ..." (emit_record); run_self collects it into a Record.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "voronoi/scene.h"

namespace CLI {
class App;
}  // namespace CLI

namespace vorotet_bench {

// ---------------------------------------------------------------------------------------------
// Time and memory.

/// Wall-clock stopwatch (steady clock), started on construction.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  void restart() { start_ = std::chrono::steady_clock::now(); }
  /// Seconds since construction or the last restart.
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// What a peer adapter measured of its library calls: wall seconds, and the peak resident set
/// size (bytes) read right after them, before their output is converted.
struct Measure {
  double seconds = 0.0;
  std::uint64_t peak_rss = 0;
};

/// Median of the values (mean of the two middle ones for an even count); 0 for none.
double median(std::vector<double> v);
/// Peak resident set size of this process so far, in bytes (getrusage ru_maxrss).
std::uint64_t peak_rss_bytes();
/// User + system CPU seconds of this process so far.
double cpu_seconds();
/// Number of CPUs this process may run on (what `nproc` prints).
int available_cpus();

// ---------------------------------------------------------------------------------------------
// Stamps of a report.

/// One line naming the machine: CPU model (from /proc/cpuinfo), logical CPUs in /proc/cpuinfo,
/// CPUs available to this process (nproc), memory, kernel and compiler.
std::string machine_description();
/// The 1-minute load average from /proc/loadavg ("?" when unreadable): how busy the machine was.
std::string load_average();
/// Today's date in UTC, YYYY-MM-DD.
std::string today_utc();
/// The commit of the source tree: "<short hash> (<subject>)", followed by " + uncommitted
/// changes" when `git status` shows modified tracked files; "unknown" without git or a checkout.
/// Runs git three times (a few milliseconds).
std::string commit_description();
/// "- Commit: " + commit_description() + "\n": the line every report writes after its date.
std::string commit_line();
/// The command line as a shell would need it typed (arguments with odd characters quoted).
std::string command_line(int argc, char** argv);
/// The source tree's root (CMake passes it as VOROTET_SOURCE_DIR).
std::string source_root();

// ---------------------------------------------------------------------------------------------
// Records and child processes.

/// One child's answer: key -> value, printed as "RESULT k=v k=v ..." (values without spaces).
using Record = std::map<std::string, std::string>;

/// Prints `r` as the child's RESULT line (stdout, flushed).
void emit_record(const Record& r);
/// A RESULT value must not contain whitespace: spaces become %20 (and % becomes %25).
std::string encode_value(const std::string& s);
/// The inverse of encode_value.
std::string decode_value(const std::string& s);
/// The value stored under `key`, empty when missing.
std::string get(const Record& r, const std::string& key);
/// The number stored under `key`, or `fallback` when missing or not a number.
double get_number(const Record& r, const std::string& key,
                  double fallback = std::numeric_limits<double>::quiet_NaN());
/// `s` quoted for /bin/sh.
std::string shell_quote(const std::string& s);

/// How a child ended.
enum class ChildState {
  kOk,       ///< exit status 0
  kTimeout,  ///< exit status 124 (`timeout` killed it, or it gave up at its own cap)
  kFailed,   ///< any other status, or it could not be started
};

/// A finished child: its state, its RESULT pairs, and what it took.
struct ChildRun {
  ChildState state = ChildState::kFailed;
  int status = -1;       ///< pclose status (-1: not started)
  Record rec;            ///< key=value pairs of its RESULT lines (cleared unless kOk)
  double seconds = 0.0;  ///< wall seconds of the child process
  std::string command;   ///< the shell command, for messages
};

/// Runs this program again as `<self> ARGS` (ARGS already shell-quoted), under
/// `timeout KILL_AFTER` when kill_after > 0 seconds, and collects its RESULT lines; a child that
/// exits 0 without a RESULT line counts as failed when `need_record`. `program` names the binary
/// when /proc/self/exe is unreadable.
ChildRun run_self(const std::string& program, const std::string& args, int kill_after = 0,
                  bool need_record = false);
/// Ends the progress line on stderr with how `run` ended: `ok` when it succeeded, `timeout`
/// when it timed out, else "FAILED (status): command".
void print_outcome(const ChildRun& run, const std::string& ok, const std::string& timeout);

// ---------------------------------------------------------------------------------------------
// Command-line options the programs share (CLI11).

/// --repeats N: runs per configuration (1 to 100), the median reported.
void add_repeats_option(CLI::App& app, int& repeats);
/// --meshes A,B,...: CGAL demo names in --data, mesh paths, or bracket / flange; `what` begins
/// the help text ("meshes", or the job they are for).
void add_meshes_option(CLI::App& app, std::vector<std::string>& meshes, const std::string& what);
/// --data DIR: the directory of the CGAL demo meshes; sets `data_dir` to its default first
/// (data/cgal of the source tree).
void add_data_option(CLI::App& app, std::string& data_dir);
/// The protocol's internal options: --one JOB (run one configuration in this process and print
/// its RESULT line; `jobs` lists them for the help) and --mesh NAME (its mesh).
void add_child_options(CLI::App& app, std::string& one, std::string& mesh, const std::string& jobs);
/// --doc FILE (the markdown file whose `section` is rewritten; the caller defaults it to
/// docs/BENCHMARKS.md of the source tree, none for --quick) and --no-doc.
void add_doc_options(CLI::App& app, std::string& doc, bool& no_doc, const std::string& section);

// ---------------------------------------------------------------------------------------------
// Markdown.

/// `v` with `digits` significant digits (%g).
std::string num(double v, int digits = 6);
/// "a/b×", or "—" when either is missing or b is not positive.
std::string ratio(double a, double b, int digits = 3);
/// The number under `key` with `digits` significant digits, "—" when missing.
std::string cell(const Record& r, const std::string& key, int digits = 3);
/// Bytes as MiB with 4 significant digits, "—" when NaN.
std::string mib(double bytes);

/// Replaces what lies between the lines `<!-- NAME:begin -->` and `<!-- NAME:end -->` of the
/// markdown file at `path` with `body`, keeping every other byte. A missing file is created; a
/// file without the markers gets the section appended. Writes a temporary file and renames it,
/// so a failure never leaves a half-written file. Returns an empty string or an error message.
std::string update_markdown_section(const std::filesystem::path& path, std::string_view name,
                                    std::string_view body);
/// Prints `md` and, unless `doc` is empty, writes it as the `name` section of `doc`.
/// Returns the process exit code (1 when the document could not be written).
int publish_section(const std::string& doc, const std::string& name, const std::string& md);

// ---------------------------------------------------------------------------------------------
// Benchmark meshes (scenes.cpp).

/// True for the names of the parts generated in code ("bracket", "flange").
bool is_generated(const std::string& name);
/// The scene of a benchmark mesh name: "bracket" and "flange" are generated
/// (vorotet_shapes::bracket, flange); anything else is DATA_DIR/NAME.off (or a path to a mesh
/// file). False, with "PROGRAM: error" on stderr, when reading fails.
bool load_named_scene(const std::string& program, const std::string& data_dir,
                      const std::string& name, voronoi::Scene& scene);
/// Where a benchmark mesh comes from, for the reports' mesh tables: "generated (...)" or
/// "CGAL demo (data/cgal/NAME.off)".
std::string source_of(const std::string& name);
/// source_of(name), for a generated part followed by what check_solid verified; false, with
/// "PROGRAM: generated part NAME is invalid: ..." on stderr, when the part is not a valid solid.
bool describe_source(const std::string& program, const std::string& name,
                     const voronoi::Scene& scene, std::string& source);
/// write_off's `object` for the whole scene.
inline constexpr std::uint32_t kWholeScene = 0xffffffffu;
/// Writes `s` as an OFF file with 17 significant digits: the whole scene in its own vertex
/// order (kWholeScene), or one object with its vertices renumbered in order of first use.
bool write_off(const std::string& path, const voronoi::Scene& s,
               std::uint32_t object = kWholeScene);

/// A generated input written as NAME.off: object `object` of `scene`, or all of it.
struct OffInput {
  std::string name;
  voronoi::Scene scene;
  std::uint32_t object = kWholeScene;
};
/// Creates `dir` and writes every input as DIR/NAME.off (write_off), naming each file and its
/// triangle count on stderr. False, with "PROGRAM: cannot write PATH" on stderr, on a failure.
bool write_inputs(const std::string& program, const std::string& dir,
                  const std::vector<OffInput>& inputs);

// ---------------------------------------------------------------------------------------------
// Peers' outputs.

/// A method's output surface as an indexed triangle soup in double precision.
struct Soup {
  std::vector<voronoi::Vec3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint8_t> exact;  ///< ours only: the mesh's per-vertex "exact" flag
};

}  // namespace vorotet_bench
