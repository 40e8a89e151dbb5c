#include "cli.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "voronoi/output.h"

namespace vorotet_cli {

namespace fs = std::filesystem;

namespace {

// The temporaries of the run's Outputs, for the handler of an interrupt (Ctrl-C, kill): it
// removes them and dies of the signal, so an interrupted run leaves no file either. Slots are
// filled before they are counted and cleared before their file goes; unlink is
// async-signal-safe.
constexpr int kMaxTemporaries = 32;
char g_temporary[kMaxTemporaries][4096];
volatile std::sig_atomic_t g_temporaries = 0;

extern "C" void remove_temporaries(int sig) {
  for (int i = 0; i < g_temporaries; ++i) {
    if (g_temporary[i][0] != 0) ::unlink(g_temporary[i]);
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void watch_temporary(const std::string& path) {
  static const bool installed = [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      ::sigaction(sig, nullptr, &old);
      if (old.sa_handler == SIG_IGN) continue;  // ignored by the parent (nohup, a background job)
      struct sigaction sa {};
      sa.sa_handler = remove_temporaries;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
    return true;
  }();
  (void)installed;
  if (g_temporaries == kMaxTemporaries || path.size() >= sizeof g_temporary[0]) return;
  std::memcpy(g_temporary[g_temporaries], path.c_str(), path.size() + 1);
  g_temporaries = g_temporaries + 1;
}

void unwatch_temporary(const std::string& path) {
  for (int i = 0; i < g_temporaries; ++i) {
    if (path == g_temporary[i]) g_temporary[i][0] = 0;
  }
}

/// "threads must be >= 0" -> "--threads must be >= 0": a library option check names the field
/// first, the way the CLI spells it but for the dashes (and '-' for '_').
std::string as_typed(const std::string& message) {
  const std::size_t end = message.find(' ');
  if (end == std::string::npos || !std::islower(static_cast<unsigned char>(message[0])) ||
      message.compare(end, 6, " must ") != 0) {
    return message;
  }
  std::string name = message.substr(0, end);
  for (char& c : name) {
    if (c == '_') c = '-';
    if (!std::islower(static_cast<unsigned char>(c)) && c != '-') return message;
  }
  return "--" + name + message.substr(end);
}

/// The path with its directory's links and dots resolved, for comparing two outputs.
fs::path resolved(const fs::path& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec).lexically_normal();
  const fs::path canonical = fs::weakly_canonical(absolute, ec);
  return ec ? absolute : canonical;
}

}  // namespace

const char* program_name = "vorotet";

int report(const voronoi::Error& error) {
  if (error.status == voronoi::Status::kInvalidArgument && error.file.empty()) {
    std::cerr << program_name << ": " << as_typed(error.message) << " ("
              << voronoi::to_string(error.status) << ")\n";
    return kExitBadInput;
  }
  std::cerr << program_name << ": " << error.describe() << "\n";
  if (error.status == voronoi::Status::kIoError) return kExitCannotWrite;
  return voronoi::is_input_error(error.status) ? kExitBadInput : kExitInternal;
}

voronoi::Error usage(std::string message) {
  return voronoi::make_error(voronoi::Status::kInvalidArgument, std::move(message));
}

Outputs::~Outputs() {
  std::error_code ec;
  for (const Output& o : outputs_) {
    unwatch_temporary(o.temporary);
    fs::remove(o.temporary, ec);
  }
}

bool Outputs::add(std::string_view option, const std::string& path) {
  auto fail = [&](std::string message) {
    g_.exit_code = report(voronoi::make_error(voronoi::Status::kIoError, path, 0,
                                              std::string(option) + ": " + message));
    return false;
  };
  std::error_code ec;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) {
    return fail("output directory '" + dir.string() + "' " +
                (fs::exists(dir, ec) ? "is not a directory" : "does not exist"));
  }
  if (target.filename().empty() || fs::is_directory(target, ec)) return fail("is a directory");
  for (const Output& o : outputs_) {
    if (resolved(o.path) == resolved(path)) {
      g_.exit_code =
          report(usage(std::string(option) + " must name another file than " + o.option));
      return false;
    }
  }
  // The temporary keeps the output's name at its end (the writers choose the format by it), and
  // creating it is the test that a new file can be made in that directory.
  static unsigned counter = 0;
  const fs::path temporary = dir / (".vorotet." + std::to_string(::getpid()) + "." +
                                    std::to_string(counter++) + "." + target.filename().string());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    return fail("cannot create a file in '" + dir.string() + "': " + std::strerror(errno));
  }
  ::close(fd);
  watch_temporary(temporary.string());
  outputs_.push_back({std::string(option), path, temporary.string()});
  return true;
}

bool Outputs::open(std::initializer_list<std::pair<std::string_view, std::string>> outputs) {
  for (const auto& [option, path] : outputs) {
    if (!path.empty() && !add(option, path)) return false;
  }
  return g_.stats_path.empty() || add("--stats", g_.stats_path);
}

bool Outputs::write(const std::string& path,
                    const std::function<voronoi::Error(const std::string& temporary)>& write) {
  for (Output& o : outputs_) {
    if (o.path != path) continue;
    voronoi::Error e = write(o.temporary);
    if (!e.ok()) {
      if (e.file == o.temporary) e.file = o.path;
      g_.exit_code = report(e);
      return false;
    }
    o.written = true;
    return true;
  }
  g_.exit_code = report(voronoi::make_error(voronoi::Status::kInternal, path, 0,
                                            "output written without being opened"));
  return false;
}

bool Outputs::write_stats(const std::string& json) {
  if (g_.stats_path.empty()) return true;
  return write(g_.stats_path, [&](const std::string& temporary) {
    return voronoi::write_file_atomically(temporary, json);
  });
}

bool Outputs::commit() {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    const Output& o = outputs_[i];
    if (!o.written) continue;
    unwatch_temporary(o.temporary);
    if (std::rename(o.temporary.c_str(), o.path.c_str()) != 0) {
      g_.exit_code = report(
          voronoi::make_error(voronoi::Status::kIoError, o.path, 0,
                              std::string("cannot rename its temporary: ") + std::strerror(errno)));
      std::error_code ec;
      for (std::size_t j = 0; j < i; ++j) {
        if (outputs_[j].written) fs::remove(outputs_[j].path, ec);  // all or none
      }
      return false;
    }
  }
  std::error_code ec;
  for (const Output& o : outputs_) {
    if (!o.written) {
      unwatch_temporary(o.temporary);
      fs::remove(o.temporary, ec);
    }
  }
  outputs_.clear();
  return true;
}

std::optional<double> parse_length(const std::string& text, double L) {
  if (text.empty()) return std::nullopt;
  const bool percent = text.back() == '%';
  const std::string number = percent ? text.substr(0, text.size() - 1) : text;
  char* end = nullptr;
  const double v = std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return percent ? v / 100.0 * L : v;
}

bool show_progress(const Global& g) { return !g.quiet && ::isatty(STDERR_FILENO); }

void add_global_options(CLI::App& sub, Global& g) {
  sub.add_flag("-q,--quiet", g.quiet, "No progress or summary on stderr");
  sub.add_option("--stats", g.stats_path, "Write counts and timings as JSON to this file");
}

void add_memory_option(CLI::App& sub, Global& g) {
  sub.add_option("--max-memory", g.max_memory,
                 "Memory budget in GiB (default: half the physical memory): a grid estimated "
                 "to need more is refused before it is allocated")
      ->check(CLI::Validator(
          [](std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (end == text.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v)) {
              return std::string("must be a number of GiB > 0, got '" + text + "'");
            }
            return std::string();
          },
          "GIB"));
}

double memory_budget(const Global& g) {
  if (g.max_memory > 0.0) return g.max_memory * 1073741824.0;
  double bytes = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * ::sysconf(_SC_PAGE_SIZE);
  // A container's limit (cgroup v2; "max" when there is none).
  if (std::FILE* f = std::fopen("/sys/fs/cgroup/memory.max", "r")) {
    double limit = 0.0;
    if (std::fscanf(f, "%lf", &limit) == 1 && limit > 0.0) bytes = std::min(bytes, limit);
    std::fclose(f);
  }
  return 0.5 * bytes;
}

bool within_budget(double bytes, const std::string& subject, const std::string& what,
                   const std::string& how, Global& g) {
  const double budget = memory_budget(g);
  if (bytes <= budget) return true;
  char buf[256];
  std::snprintf(buf, sizeof buf, " would need about %.3g GiB (%s); %s or raise --max-memory",
                bytes / 1073741824.0, what.c_str(), how.c_str());
  std::string message = subject + buf;
  std::snprintf(buf, sizeof buf, " (budget %.3g GiB%s)", budget / 1073741824.0,
                g.max_memory > 0.0 ? "" : ": half the memory");
  g.exit_code = report(usage(message + buf));
  return false;
}

bool grid_fits(const voronoi::GridLayout& layout, bool uniform, const char* command,
               int asked_depth, Global& g) {
  const double roots = layout.root_cells();
  const double cells = uniform ? roots * std::ldexp(2.0, layout.max_depth) : roots;
  char what[64];
  std::snprintf(what, sizeof what, "%.3g %s cells", cells, uniform ? "uniform" : "root");
  if (!within_budget(cells * kBytesPerRootCell, "the grid", what,
                     uniform ? "lower --resolution or --max-depth" : "lower --resolution", g)) {
    return false;
  }
  if (layout.max_depth != asked_depth && !g.quiet) {
    std::fprintf(stderr,
                 "%s %s: --max-depth %d lowered to %d, the most the grid's lattice allows "
                 "at this --resolution\n",
                 program_name, command, asked_depth, layout.max_depth);
  }
  return true;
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
