#pragma once
// Helpers shared by the tests of the results pipeline (csv_log, mat_file,
// summary_json, result_folder, result_writer, plot scripts).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace dofbox::test {

/// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            fmt::format("dofbox-{}-{}-{}", tag, ::getpid(), counter.fetch_add(1));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline std::vector<std::string> read_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

/// Single-quotes `text` for /bin/sh.
inline std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

struct CommandResult {
  int exit_code{-1};
  std::string output{};  ///< stdout and stderr, interleaved
};

/// Runs `command` through /bin/sh, capturing stdout and stderr.
inline CommandResult run_command(const std::string& command) {
  CommandResult result;
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) {
    result.output.append(buffer.data(), n);
  }
  int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

inline std::filesystem::path source_dir() { return DOFBOX_SOURCE_DIR; }

/// The interpreter scripts/python_with_matplotlib.sh picks; "" (and the script's
/// message in `why`) when there is none.
inline std::string python_with_matplotlib(std::string* why = nullptr) {
  CommandResult r =
      run_command(shell_quote((source_dir() / "scripts/python_with_matplotlib.sh").string()) +
                  " 2>/dev/null");
  if (r.exit_code != 0) {
    if (why != nullptr) {
      *why = run_command(shell_quote((source_dir() / "scripts/python_with_matplotlib.sh").string()))
                 .output;
    }
    return "";
  }
  while (!r.output.empty() && (r.output.back() == '\n' || r.output.back() == '\r')) {
    r.output.pop_back();
  }
  return r.output;
}

/// Path of octave, or "" when it is not installed.
inline std::string octave_path() {
  CommandResult r = run_command("command -v octave");
  if (r.exit_code != 0) return "";
  while (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r.output;
}

/// True under CI=true, where everything scripts/install-deps.sh provides must be present:
/// a check of it may be skipped elsewhere, never there.
inline bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

inline constexpr const char* kOctaveMissing =
    "octave is not installed: the MAT files and .m plot scripts must be checked with it "
    "(scripts/install-deps.sh installs octave and octave-control)";

/// `octave --no-gui --quiet --eval <code>`, with the exit-time
/// "error: ignoring const execution_exception" line of Octave 7 removed from the output.
inline CommandResult run_octave(const std::string& code) {
  CommandResult r = run_command("octave --no-gui --quiet --norc --eval " +
                                shell_quote(code) + " </dev/null");
  std::string cleaned;
  for (const std::string& line : split(r.output, '\n')) {
    if (line.find("ignoring const execution_exception") != std::string::npos) continue;
    cleaned += line + "\n";
  }
  r.output = cleaned;
  return r;
}

/// Limits the size of files this process writes (RLIMIT_FSIZE, SIGXFSZ ignored so that
/// write(2) fails with EFBIG): a full disk midway through a write, even for root.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &previous_);
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = previous_;
    limit.rlim_cur = bytes;
    ok_ = ::setrlimit(RLIMIT_FSIZE, &limit) == 0;
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &previous_);
    std::signal(SIGXFSZ, previous_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  bool ok() const { return ok_; }

 private:
  rlimit previous_{};
  void (*previous_handler_)(int){};
  bool ok_{false};
};

/// Files in `directory` whose name starts with `prefix` (left-over temporaries).
inline std::vector<std::string> files_starting_with(const std::filesystem::path& directory,
                                                    const std::string& prefix) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0) names.push_back(name);
  }
  return names;
}

}  // namespace dofbox::test
