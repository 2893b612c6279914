#pragma once
// Where one run of an exercise writes its results (docs/results.md):
//
//   <root>/exNN_name/                 simulated runs: written here, replacing the
//       data.csv data.mat               previous simulated run
//       summary.json figures/*.png
//       runs/<UTC timestamp>[-k]/     bench runs: a new folder every time, never
//           data.csv ... figures/       overwritten; same files as above
//       latest -> runs/<newest>       symlink to the newest bench run
//       programs/<program>/           a program of one's own doing the exercise (a
//           data.csv ... runs/ latest   student's ex09): the same two rules, its own place
//
// A bench measurement is never destroyed by a re-run, simulated or not.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "dofbox/base/errors.hpp"

namespace dofbox {

class ResultFolder {
 public:
  /// Prepares the run folder of `exercise` (must match `exNN_name`, lower case) under
  /// `results_root` (created if needed).
  /// - simulated: `<root>/<exercise>/`; the previous simulated run's data.csv, data.mat,
  ///   summary.json and figures/ are removed (runs/ and latest are never touched).
  ///   Throws Error if the top-level summary.json says it came from a bench.
  /// - bench: a new `<root>/<exercise>/runs/<YYYYmmddTHHMMSSZ>` (suffix -2, -3, ... if
  ///   taken) and `latest` atomically re-pointed at it.
  /// `now` replaces the clock (tests). Throws Error naming the path on failure.
  ResultFolder(const std::filesystem::path& results_root, std::string exercise, bool simulated,
               std::optional<std::chrono::system_clock::time_point> now = std::nullopt);

  /// A program of one's own (`program`: letters, digits, '_', '-', '.') doing
  /// `exercise`: the same rules under `<root>/<exercise>/programs/<program>/`, so its
  /// runs neither replace the toolkit's nor are replaced by them.
  ResultFolder(const std::filesystem::path& results_root, std::string exercise, std::string program, bool simulated,
               std::optional<std::chrono::system_clock::time_point> now = std::nullopt);

  /// default_results_root() (dofbox/base/install_paths.hpp).
  static std::filesystem::path default_root();

  const std::string& exercise() const { return exercise_; }
  bool simulated() const { return simulated_; }
  /// `<root>/<exercise>` (a program of one's own: `<root>/<exercise>/programs/<program>`).
  const std::filesystem::path& exercise_directory() const { return exercise_directory_; }
  /// The program of one's own, or "" (the toolkit's exercise).
  const std::string& program() const { return program_; }
  /// The folder this run writes to.
  const std::filesystem::path& directory() const { return directory_; }

  std::filesystem::path csv_path() const { return directory_ / "data.csv"; }
  std::filesystem::path mat_path() const { return directory_ / "data.mat"; }
  std::filesystem::path summary_path() const { return directory_ / "summary.json"; }
  /// `figures/` of this run (created by the constructor).
  std::filesystem::path figures_directory() const { return directory_ / "figures"; }

 private:
  void open(std::optional<std::chrono::system_clock::time_point> now);

  std::string exercise_;
  std::string program_;
  bool simulated_{true};
  std::filesystem::path exercise_directory_;
  std::filesystem::path directory_;
};

/// Whether `name` matches `exNN_name` (ex + two digits + '_' + [a-z0-9_]+).
bool is_valid_exercise_name(std::string_view name);

}  // namespace dofbox
