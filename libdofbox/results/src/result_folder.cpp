#include "dofbox/results/result_folder.hpp"

#include "dofbox/base/install_paths.hpp"

#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <regex>
#include <system_error>

#include <fmt/format.h>

#include "dofbox/results/summary_json.hpp"

namespace dofbox {
namespace fs = std::filesystem;
namespace {

std::string timestamp(std::chrono::system_clock::time_point when) {
  std::time_t t = std::chrono::system_clock::to_time_t(when);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%dT%H%M%SZ", &utc);
  return text;
}

void make_directories(const fs::path& directory) {
  std::error_code error;
  fs::create_directories(directory, error);
  if (error || !fs::is_directory(directory)) {
    throw Error(fmt::format("cannot create results folder '{}': {}", directory.string(),
                            error ? error.message() : "a file of that name exists"));
  }
}

void remove_previous(const fs::path& path) {
  std::error_code error;
  fs::remove_all(path, error);
  if (error) {
    throw Error(fmt::format("cannot remove the previous simulated result '{}': {}",
                            path.string(), error.message()));
  }
}

/// Refuses to overwrite a top-level result whose summary names a bench.
void refuse_bench_data(const fs::path& directory) {
  fs::path summary = directory / "summary.json";
  if (!fs::exists(summary)) return;
  std::string bench;
  try {
    nlohmann::json json = read_summary_json(summary);
    bench = json.at("provenance").at("bench").get<std::string>();
  } catch (const std::exception&) {
    return;  // unreadable: not a summary this toolkit wrote for a bench run
  }
  if (bench != "simulated") {
    throw Error(fmt::format(
        "'{}' holds a bench measurement (bench '{}'), not a simulated run: move it away "
        "(bench runs belong in runs/) before regenerating the simulated results",
        directory.string(), bench));
  }
}

}  // namespace

bool is_valid_exercise_name(std::string_view name) {
  static const std::regex pattern("ex[0-9]{2}_[a-z0-9_]+");
  return std::regex_match(name.begin(), name.end(), pattern);
}

fs::path ResultFolder::default_root() {
  return default_results_root();
}

namespace {

void check_exercise_name(const std::string& exercise) {
  if (!is_valid_exercise_name(exercise)) {
    throw Error(fmt::format("exercise name '{}' does not match exNN_name (e.g. "
                            "'ex01_reducer_efficiency')",
                            exercise));
  }
}

}  // namespace

ResultFolder::ResultFolder(const fs::path& results_root, std::string exercise, bool simulated,
                           std::optional<std::chrono::system_clock::time_point> now)
    : exercise_(std::move(exercise)), simulated_(simulated) {
  check_exercise_name(exercise_);
  exercise_directory_ = results_root / exercise_;
  open(now);
}

ResultFolder::ResultFolder(const fs::path& results_root, std::string exercise, std::string program, bool simulated,
                           std::optional<std::chrono::system_clock::time_point> now)
    : exercise_(std::move(exercise)), program_(std::move(program)), simulated_(simulated) {
  check_exercise_name(exercise_);
  static const std::regex pattern("[A-Za-z0-9_][A-Za-z0-9_.-]*");
  if (!std::regex_match(program_, pattern) || program_ == "." || program_ == "..") {
    throw Error(fmt::format("program name '{}' is not a folder name (letters, digits, '_', '-', '.')", program_));
  }
  exercise_directory_ = results_root / exercise_ / "programs" / program_;
  open(now);
}

void ResultFolder::open(std::optional<std::chrono::system_clock::time_point> now) {
  make_directories(exercise_directory_);
  if (simulated_) {
    refuse_bench_data(exercise_directory_);
    directory_ = exercise_directory_;
    for (const char* name : {"data.csv", "data.mat", "summary.json", "figures", "video.mp4"}) {
      remove_previous(directory_ / name);
    }
  } else {
    fs::path runs = exercise_directory_ / "runs";
    make_directories(runs);
    std::string stamp = timestamp(now.value_or(std::chrono::system_clock::now()));
    for (int k = 1;; ++k) {
      fs::path candidate = runs / (k == 1 ? stamp : fmt::format("{}-{}", stamp, k));
      std::error_code error;
      // create_directory is atomic: false when the folder already exists.
      if (fs::create_directory(candidate, error)) {
        directory_ = candidate;
        break;
      }
      if (error) {
        throw Error(fmt::format("cannot create bench run folder '{}': {}", candidate.string(),
                                error.message()));
      }
      if (k > 1000) {
        throw Error(fmt::format("too many bench runs named '{}' in '{}'", stamp, runs.string()));
      }
    }
    // Re-point `latest` atomically: a new relative symlink renamed over the old one.
    fs::path latest = exercise_directory_ / "latest";
    fs::path temporary = exercise_directory_ / fmt::format(".latest.tmp-{}", ::getpid());
    std::error_code error;
    fs::remove(temporary, error);
    fs::create_directory_symlink(fs::path("runs") / directory_.filename(), temporary, error);
    if (!error) fs::rename(temporary, latest, error);
    if (error) {
      fs::remove(temporary);
      throw Error(fmt::format("cannot point '{}' at '{}': {}", latest.string(),
                              directory_.string(), error.message()));
    }
  }
  make_directories(figures_directory());
}

}  // namespace dofbox
