#include "dofbox/robot_exercise.hpp"

#include <iostream>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/errors.hpp"
#include "dofbox/interrupt.hpp"
#include "dofbox/robot_gait.hpp"

namespace dofbox {

RobotExerciseCli::RobotExerciseCli(std::string name, std::string title)
    : name_(std::move(name)), title_(std::move(title)), app_(title_, name_) {
  options_.robot = robot_file("inchworm");
  options_.gait = gait_file("inchworm_wave");
  app_.add_option("--robot", options_.robot, "robot design file (data/robots/*.toml)");
  app_.add_option("--gait", options_.gait, "gait file (data/gaits/*.toml)");
  app_.add_option("--port", options_.port,
                  "serial port of the I2C-RS232 translator; none = the simulated robot");
  app_.add_option("--out", options_.out, "results folder (default: <repo>/results)");
  app_.add_option("--seed", options_.seed, "seed of the simulated robot (module i drawn with seed + i)");
  app_.add_flag("--yes,-y", options_.yes, "do not wait for Enter after each instruction");
  app_.add_flag("--quick", options_.quick, "shorter runs (CI)");
}

std::optional<int> RobotExerciseCli::parse(int argc, char** argv) {
  command_line.assign(argv, argv + argc);
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app_.exit(e);
  }
  return std::nullopt;
}

RobotResults open_robot_results(const RobotExerciseCli& cli, bool simulated, std::vector<CsvColumn> columns,
                                ParameterSet parameters) {
  const RobotExerciseOptions& o = const_cast<RobotExerciseCli&>(cli).options();
  const std::filesystem::path root = o.out.empty() ? ResultFolder::default_root() : o.out;
  RobotResults r;
  r.folder = std::make_unique<ResultFolder>(root, cli.name(), simulated);
  Provenance provenance;
  provenance.bench = simulated ? "simulated" : o.port;
  if (simulated) provenance.seed = o.seed;
  provenance.command_line = cli.command_line;
  parameters.emplace("robot", o.robot.string());
  r.writer = std::make_unique<ResultWriter>(*r.folder, std::move(columns), std::move(parameters), provenance);
  std::cout << "results: " << r.folder->directory().string() << "\n";
  return r;
}

int run_robot_exercise(RobotExerciseCli& cli, int argc, char** argv, const std::function<void()>& body,
                       const std::function<void()>& on_stop) {
  if (auto code = cli.parse(argc, argv)) return *code;
  install_interrupt_handlers();
  auto stop = [&]() noexcept {
    try {
      if (on_stop) on_stop();
    } catch (const std::exception& e) {
      std::cerr << "WARNING: stopping the motors failed (" << e.what() << "): switch the power off\n";
    }
  };
  try {
    std::cout << cli.title() << "\n";
    body();
    stop();
    return 0;
  } catch (const Interrupted& e) {
    stop();
    std::cerr << "\n" << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {
    stop();
    std::cerr << "\n" << cli.name() << ": error: " << e.what() << "\n";
    return 1;
  }
}

std::array<Eigen::Vector3d, 8> module_box_corners_m(const RobotWorld& world, std::size_t module) {
  const mjModel& m = world.model();
  const mjData& d = world.data();
  const std::string name = world.robot().modules.at(module).name + "_box";
  const int g = mj_name2id(&m, mjOBJ_GEOM, name.c_str());
  if (g < 0) throw Error(fmt::format("no geom {} in the model", name));
  const Eigen::Vector3d centre(d.geom_xpos[3 * g], d.geom_xpos[3 * g + 1], d.geom_xpos[3 * g + 2]);
  Eigen::Matrix3d rot;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rot(r, c) = d.geom_xmat[9 * g + 3 * r + c];
  const Eigen::Vector3d half(m.geom_size[3 * g], m.geom_size[3 * g + 1], m.geom_size[3 * g + 2]);
  std::array<Eigen::Vector3d, 8> out;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d s((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    out[static_cast<std::size_t>(k)] = centre + rot * s.cwiseProduct(half);
  }
  return out;
}

Eigen::Vector3d joint_anchor_m(const RobotWorld& world, std::size_t module) {
  const mjModel& m = world.model();
  const mjData& d = world.data();
  const int j = mj_name2id(&m, mjOBJ_JOINT, world.robot().modules.at(module).name.c_str());
  if (j < 0) throw Error("no joint for module");
  return {d.xanchor[3 * j], d.xanchor[3 * j + 1], d.xanchor[3 * j + 2]};
}

}  // namespace dofbox
