// Helpers shared by the benchmark programs: timing, medians, the machine description, peak
// memory, and rewriting one marked section of docs/BENCHMARKS.md while keeping the rest.
#pragma once

#include <sched.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace vorotet_bench {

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

/// Median of the values (mean of the two middle ones for an even count); 0 for none.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Peak resident set size of this process so far, in bytes (getrusage ru_maxrss).
inline std::uint64_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::uint64_t>(u.ru_maxrss) * 1024u;  // Linux reports KiB
}

/// Number of CPUs this process may run on (what `nproc` prints).
inline int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return CPU_COUNT(&set);
  return static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
}

/// One line naming the machine: CPU model (from /proc/cpuinfo), logical CPUs in /proc/cpuinfo,
/// CPUs available to this process (nproc), memory, kernel and compiler.
inline std::string machine_description() {
  std::string model = "unknown CPU";
  int logical = 0;
  {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("model name", 0) == 0) {
        ++logical;
        if (const auto colon = line.find(':'); colon != std::string::npos && logical == 1) {
          model = line.substr(line.find_first_not_of(" \t", colon + 1));
        }
      }
    }
  }
  std::string mem;
  {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kib = 0;
    while (in >> key >> kib) {
      if (key == "MemTotal:") {
        std::ostringstream s;
        s.precision(3);
        s << double(kib) / (1024.0 * 1024.0) << " GiB RAM";
        mem = s.str();
        break;
      }
      in.ignore(1 << 20, '\n');
    }
  }
  utsname u{};
  uname(&u);
  std::ostringstream out;
  out << model << ", " << logical << " logical CPUs in /proc/cpuinfo, nproc " << available_cpus();
  if (!mem.empty()) out << ", " << mem;
  out << ", " << u.sysname << " " << u.release;
#if defined(__clang__)
  out << ", clang " << __clang_major__ << "." << __clang_minor__;
#elif defined(__GNUC__)
  out << ", gcc " << __GNUC__ << "." << __GNUC_MINOR__;
#endif
  return out.str();
}

/// The 1-minute load average from /proc/loadavg ("?" when unreadable): how busy the machine was.
inline std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  return in >> one ? one : std::string("?");
}

/// Today's date in UTC, YYYY-MM-DD.
inline std::string today_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

/// The command line as a shell would need it typed (arguments with odd characters quoted).
inline std::string command_line(int argc, char** argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    const bool plain =
        !a.empty() && a.find_first_not_of(
                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJ"
                          "KLMNOPQRSTUVWXYZ0123456789-_./=,:+@") == std::string::npos;
    if (!out.empty()) out += ' ';
    if (plain) {
      out += a;
    } else {
      out += '\'';
      for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
      out += '\'';
    }
  }
  return out;
}

/// Replaces what lies between the lines `<!-- NAME:begin -->` and `<!-- NAME:end -->` of the
/// markdown file at `path` with `body`, keeping every other byte. A missing file is created; a
/// file without the markers gets the section appended. Writes a temporary file and renames it,
/// so a failure never leaves a half-written file. Returns an empty string or an error message.
inline std::string update_markdown_section(const std::filesystem::path& path, std::string_view name,
                                           std::string_view body) {
  std::string text;
  if (std::filesystem::exists(path)) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return "cannot read " + path.string();
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const std::string begin = "<!-- " + std::string(name) + ":begin -->";
  const std::string end = "<!-- " + std::string(name) + ":end -->";
  std::string section = begin + "\n" + std::string(body);
  if (section.back() != '\n') section += '\n';
  section += end;
  const auto b = text.find(begin);
  const auto e = b == std::string::npos ? std::string::npos : text.find(end, b);
  if (b != std::string::npos && e != std::string::npos) {
    text.replace(b, e + end.size() - b, section);
  } else if (b != std::string::npos || text.find(end) != std::string::npos) {
    return path.string() + ": marker " + (b == std::string::npos ? begin : end) + " is missing";
  } else {
    if (!text.empty() && text.back() != '\n') text += '\n';
    if (!text.empty()) text += '\n';
    text += section + "\n";
  }
  std::filesystem::path tmp = path;
  tmp += ".tmp" + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return "cannot write " + tmp.string();
    out << text;
    if (!out.flush()) {
      std::filesystem::remove(tmp);
      return "cannot write " + tmp.string();
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    return "cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message();
  }
  return {};
}

/// Prints `md` and, unless `doc` is empty, writes it as the `name` section of `doc`.
/// Returns the process exit code (1 when the document could not be written).
inline int publish_section(const std::string& doc, const std::string& name, const std::string& md) {
  std::cout << md;
  if (doc.empty()) return 0;
  const std::string err = update_markdown_section(doc, name, md);
  if (!err.empty()) {
    std::cerr << name << ": " << err << "\n";
    return 1;
  }
  std::cerr << name << ": wrote the " << name << " section of " << doc << "\n";
  return 0;
}

// ------------------------------------------------------------------------------------------
// The parent/child protocol of the benchmark programs: each configuration runs in a child
// process (a fresh heap for peak memory, a kill for a run past its cap), which prints one line
// "RESULT key=value ...".

using Record = std::map<std::string, std::string>;

/// Prints `r` as the child's RESULT line.
inline void emit_record(const Record& r) {
  std::ostringstream s;
  s << "RESULT";
  for (const auto& [k, v] : r) s << ' ' << k << '=' << v;
  std::cout << s.str() << std::endl;
}

/// Runs the shell command `cmd`, collecting the key=value pairs of its RESULT lines into `rec`.
/// Returns the pclose status (-1 when the command could not be started).
inline int run_child_command(const std::string& cmd, Record& rec) {
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[8192];
  std::string out;
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int status = pclose(pipe);
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("RESULT ", 0) != 0) continue;
    std::istringstream kv(line.substr(7));
    std::string tok;
    while (kv >> tok) {
      const auto eq = tok.find('=');
      if (eq != std::string::npos) rec[tok.substr(0, eq)] = tok.substr(eq + 1);
    }
  }
  return status;
}

/// The number stored under `key`, or `fallback` when missing or not a number.
inline double get_number(const Record& r, const std::string& key, double fallback = std::nan("")) {
  const auto it = r.find(key);
  if (it == r.end()) return fallback;
  try {
    return std::stod(it->second);
  } catch (...) {
    return fallback;
  }
}

/// `v` with `digits` significant digits (%g).
inline std::string num(double v, int digits = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// "a/b×", or "—" when either is missing or b is not positive.
inline std::string ratio(double a, double b, int digits = 3) {
  if (std::isnan(a) || std::isnan(b) || b <= 0) return "—";
  return num(a / b, digits) + "×";
}

/// `s` quoted for /bin/sh.
inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// This program's path (for re-running itself as a child), or `fallback`.
inline std::string self_exe(const std::string& fallback) {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? fallback : p.string();
}

/// The source tree's root (this header is apps/bench_common.h; CMake passes absolute paths).
inline std::string source_root() {
  return std::filesystem::path(__FILE__).parent_path().parent_path().string();
}

}  // namespace vorotet_bench
