#pragma once
// The simulated robot: a RobotWorld whose every joint is a ModuleJointDrive (the full
// simulated module of exercises 1-6), reachable by the I2C address of the robot file
// through the emulated translator exactly like the real robot (an I2cTarget). Before
// every bus transaction and every ground-truth access, MuJoCo is stepped forward to
// the clock's present time (like SimulatedBench::catch_up), so the robot moves exactly
// as long as the bus and the program's waits say.
//
// Module i of the description is drawn with draw_module_variation(nominal, seed + i).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "dofbox/clock.hpp"
#include "dofbox/module_bus.hpp"
#include "dofbox/robot_description.hpp"
#include "dofbox/robot_gait.hpp"
#include "dofbox/robot_module_drive.hpp"
#include "dofbox/robot_world.hpp"
#include "dofbox/translator_device.hpp"

namespace dofbox {

struct RobotBenchOptions {
  std::uint64_t seed{1};
  ModuleDriveOptions drive{};
  MjcfOptions mjcf{};          // its armature is replaced by drive.joint_armature_kg_m2
};

/// The robot's modules installed as drives in a world: world.drive(i) is modules[i].
struct ModuleDrivenWorld {
  std::unique_ptr<RobotWorld> world;
  std::vector<ModuleJointDrive*> modules;
};
/// Builds the world of `robot` with a ModuleJointDrive (seed + i) on every joint.
ModuleDrivenWorld make_module_driven_world(const RobotDescription& robot, const ModuleParameters& nominal,
                                           const RobotBenchOptions& options = {});

/// Position-loop gains written to the firmware registers for walking.
struct RobotModuleGains {
  int KP{24};
  int KpDivPos{2};   // Kp = 6 PWM/count
  int KD{96};
  int KdDivPos{2};   // Kd/h = 24 PWM/count per tick
  int KI{0};
  int KiDivPos{0};
  int pwm_limit{128};
};

/// Over the bus (real or simulated robot): writes `gains` into each module's PID
/// registers, sets the position setpoint to 0 and enters position mode. Throws as
/// ModuleBus does.
void program_robot_gains(ModuleBus& bus, std::span<const std::uint8_t> addresses,
                         const RobotModuleGains& gains = {});

/// Writes the gains and enters position mode with the setpoint at the present angle,
/// directly into the module's firmware (in-process; a program at the bench does the
/// same over the bus).
void configure_position_mode(ModuleJointDrive& module, const RobotModuleGains& gains = {});
/// Sets the module's position setpoint to angle_rad (clamped to +/- 90 deg), rounded
/// to encoder counts as the bus would.
void set_position_setpoint_rad(ModuleJointDrive& module, double angle_rad);

/// Plays `gait` through the firmware of every module (in-process: the setpoint is
/// written at every tick, as an ideal bus would): configures position mode with
/// `gains`, blends the amplitude in over blend_in_s from the world's present time.
/// `direction` may be changed later through the returned handle's pointee.
struct GaitPlayback {
  GaitDirection direction{GaitDirection::forwards};
  bool running{true};      // false: hold the present setpoints
  double gait_time_s{};    // the gait's own clock (advances while running)
};
std::shared_ptr<GaitPlayback> play_gait_with_modules(ModuleDrivenWorld& robot, const Gait& gait,
                                                     GaitDirection direction, const RobotModuleGains& gains = {},
                                                     double blend_in_s = 1.0);

class RobotBench final : public I2cTarget {
 public:
  /// `clock` must outlive the bench. Throws as RobotWorld / ModuleJointDrive do.
  RobotBench(const RobotDescription& robot, const ModuleParameters& nominal, const Clock& clock,
             RobotBenchOptions options = {});

  I2cStatus write(std::uint8_t address, std::uint8_t reg, std::span<const std::uint8_t> data) override;
  I2cStatus read(std::uint8_t address, std::uint8_t reg, std::span<std::uint8_t> data) override;
  void reset_module(std::uint8_t address) override;

  /// Steps the world to the clock's present time.
  void catch_up();
  /// Runs `action` on the world after catching up, under the bench's lock (ground truth:
  /// positions, contact forces, fixture actions).
  void with_world(const std::function<void(RobotWorld&, std::vector<ModuleJointDrive*>&)>& action);

  std::vector<std::uint8_t> addresses() const;
  const RobotDescription& robot() const { return robot_; }
  const Clock& clock() const { return clock_; }

 private:
  void catch_up_locked();
  ModuleJointDrive* find(std::uint8_t address);

  RobotDescription robot_;
  const Clock& clock_;
  std::mutex mutex_;
  ModuleDrivenWorld world_;
  std::map<std::uint8_t, ModuleJointDrive*> by_address_;
};

}  // namespace dofbox
