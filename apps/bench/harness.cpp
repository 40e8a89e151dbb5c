#include "bench/harness.h"

#include <sched.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

#ifndef VOROTET_SOURCE_DIR
#error "VOROTET_SOURCE_DIR must name the source tree (apps/CMakeLists.txt sets it)"
#endif

namespace vorotet_bench {

namespace {

/// This program's path (for re-running itself as a child), or `fallback`.
std::string self_exe(const std::string& fallback) {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? fallback : p.string();
}

/// Runs the shell command `cmd`; returns its standard output and sets `status` (pclose's, -1
/// when it could not be started).
std::string run_command(const std::string& cmd, int& status) {
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) {
    status = -1;
    return {};
  }
  char buf[8192];
  std::string out;
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  status = pclose(pipe);
  return out;
}

/// The first line of what `git -C <source root> ARGS` prints; false when git fails.
bool git_line(const std::string& args, std::string& line) {
  int status = 0;
  const std::string out =
      run_command("git -C " + shell_quote(source_root()) + " " + args + " 2>/dev/null", status);
  if (status != 0) return false;
  line = out.substr(0, out.find('\n'));
  return true;
}

}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::uint64_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::uint64_t>(u.ru_maxrss) * 1024u;  // Linux reports KiB
}

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return CPU_COUNT(&set);
  return static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
}

std::string machine_description() {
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

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  return in >> one ? one : std::string("?");
}

std::string today_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

std::string command_line(int argc, char** argv) {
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

std::string update_markdown_section(const std::filesystem::path& path, std::string_view name,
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

int publish_section(const std::string& doc, const std::string& name, const std::string& md) {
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

void emit_record(const Record& r) {
  std::ostringstream s;
  s << "RESULT";
  for (const auto& [k, v] : r) s << ' ' << k << '=' << v;
  std::cout << s.str() << std::endl;
}

std::string get(const Record& r, const std::string& key) {
  const auto it = r.find(key);
  return it == r.end() ? std::string() : it->second;
}

double get_number(const Record& r, const std::string& key, double fallback) {
  const auto it = r.find(key);
  if (it == r.end()) return fallback;
  try {
    return std::stod(it->second);
  } catch (...) {
    return fallback;
  }
}

std::string num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string ratio(double a, double b, int digits) {
  if (std::isnan(a) || std::isnan(b) || b <= 0) return "—";
  return num(a / b, digits) + "×";
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string commit_description() {
  std::string hash, subject, changes;
  if (!git_line("rev-parse --short HEAD", hash) || hash.empty()) return "unknown";
  git_line("log -1 --format=%s", subject);
  std::string out = hash + " (" + subject + ")";
  int status = 0;
  const std::string porcelain =
      run_command("git -C " + shell_quote(source_root()) +
                      " status --porcelain --untracked-files=no 2>/dev/null",
                  status);
  if (status == 0 && !porcelain.empty()) out += " + uncommitted changes";
  return out;
}

std::string commit_line() { return "- Commit: " + commit_description() + "\n"; }

std::string source_root() { return VOROTET_SOURCE_DIR; }

std::string encode_value(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '%') {
      out += "%25";
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      out += "%20";
    } else {
      out += c;
    }
  }
  return out;
}

std::string decode_value(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 3, "%20") == 0) {
      out += ' ';
      i += 2;
    } else if (s.compare(i, 3, "%25") == 0) {
      out += '%';
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

ChildRun run_self(const std::string& program, const std::string& args, int kill_after,
                  bool need_record) {
  ChildRun run;
  if (kill_after > 0) run.command = "timeout " + std::to_string(kill_after) + " ";
  run.command += shell_quote(self_exe(program)) + " " + args;
  const Stopwatch w;
  const std::string out = run_command(run.command, run.status);
  run.seconds = w.seconds();
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("RESULT ", 0) != 0) continue;
    std::istringstream kv(line.substr(7));
    std::string tok;
    while (kv >> tok) {
      const auto eq = tok.find('=');
      if (eq != std::string::npos) run.rec[tok.substr(0, eq)] = tok.substr(eq + 1);
    }
  }
  if (run.status != -1 && WIFEXITED(run.status) && WEXITSTATUS(run.status) == 124) {
    run.state = ChildState::kTimeout;
  } else if (run.status != 0 || (need_record && run.rec.empty())) {
    run.state = ChildState::kFailed;
  } else {
    run.state = ChildState::kOk;
  }
  if (run.state != ChildState::kOk) run.rec.clear();
  return run;
}

void print_outcome(const ChildRun& run, const std::string& ok, const std::string& timeout) {
  if (run.state == ChildState::kOk) {
    std::cerr << ok << "\n";
  } else if (run.state == ChildState::kTimeout) {
    std::cerr << timeout << "\n";
  } else {
    std::cerr << "FAILED (" << run.status << "): " << run.command << "\n";
  }
}

void add_repeats_option(CLI::App& app, int& repeats) {
  app.add_option("--repeats", repeats, "runs per configuration (median reported)")
      ->check(CLI::Range(1, 100));
}

void add_meshes_option(CLI::App& app, std::vector<std::string>& meshes, const std::string& what) {
  app.add_option("--meshes", meshes,
                 what + ": CGAL demo names in --data, mesh paths, or bracket / flange")
      ->delimiter(',');
}

void add_data_option(CLI::App& app, std::string& data_dir) {
  data_dir = source_root() + "/data/cgal";
  app.add_option("--data", data_dir, "directory of the CGAL demo meshes (NAME.off)");
}

void add_child_options(CLI::App& app, std::string& one, std::string& mesh,
                       const std::string& jobs) {
  app.add_option("--one", one, "internal: run one job (" + jobs + ") and print RESULT");
  app.add_option("--mesh", mesh, "internal: mesh of --one");
}

void add_doc_options(CLI::App& app, std::string& doc, bool& no_doc, const std::string& section) {
  app.add_option("--doc", doc,
                 "markdown file whose " + section +
                     " section is rewritten (default docs/BENCHMARKS.md of the source tree; none "
                     "for --quick)");
  app.add_flag("--no-doc", no_doc, "print the report only");
}

std::string cell(const Record& r, const std::string& key, int digits) {
  const double v = get_number(r, key);
  return std::isnan(v) ? "—" : num(v, digits);
}

std::string mib(double bytes) {
  return std::isnan(bytes) ? "—" : num(bytes / (1024.0 * 1024.0), 4);
}

}  // namespace vorotet_bench
