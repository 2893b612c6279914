#pragma once
// What exercises 7-11 (handout 5.5, the robot) share: the command line (--robot,
// --gait, --port, --out, --seed, --yes, --quick), the result folder and writer
// (docs/results.md), the Ctrl-C handling (interrupt.hpp), and geometry helpers on a
// RobotWorld (module box corners for the drawings).
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "dofbox/result_folder.hpp"
#include "dofbox/result_writer.hpp"
#include "dofbox/robot_world.hpp"

namespace dofbox {

struct RobotExerciseOptions {
  std::string port;                 // empty: the simulated robot
  std::filesystem::path out;        // results root; empty: <repo>/results
  std::uint64_t seed{1};
  bool yes{false};
  bool quick{false};
  std::filesystem::path robot;      // default: data/robots/inchworm.toml
  std::filesystem::path gait;       // default: data/gaits/inchworm_wave.toml
};

class RobotExerciseCli {
 public:
  RobotExerciseCli(std::string name, std::string title);
  CLI::App& app() { return app_; }
  RobotExerciseOptions& options() { return options_; }
  const std::string& name() const { return name_; }
  const std::string& title() const { return title_; }
  std::vector<std::string> command_line;
  std::optional<int> parse(int argc, char** argv);

 private:
  std::string name_;
  std::string title_;
  CLI::App app_;
  RobotExerciseOptions options_;
};

/// The result folder and writer of one run.
struct RobotResults {
  std::unique_ptr<ResultFolder> folder;
  std::unique_ptr<ResultWriter> writer;
  ResultWriter& operator*() { return *writer; }
  ResultWriter* operator->() { return writer.get(); }
};
RobotResults open_robot_results(const RobotExerciseCli& cli, bool simulated, std::vector<CsvColumn> columns,
                                ParameterSet parameters);

/// Parses, installs the Ctrl-C handlers and runs `body`. Exit codes: 0 done, 1 error,
/// 2 bad command line, 130 Ctrl-C. `on_stop` (if set) runs however it ends (motors off).
int run_robot_exercise(RobotExerciseCli& cli, int argc, char** argv, const std::function<void()>& body,
                       const std::function<void()>& on_stop = {});

/// Corners of module i's box in the world's present pose [m].
std::array<Eigen::Vector3d, 8> module_box_corners_m(const RobotWorld& world, std::size_t module);
/// World position of module i's hinge (joint anchor) in the present pose [m].
Eigen::Vector3d joint_anchor_m(const RobotWorld& world, std::size_t module);

}  // namespace dofbox
