#include "dofbox/robot_bench.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "dofbox/errors.hpp"

namespace dofbox {

ModuleDrivenWorld make_module_driven_world(const RobotDescription& robot, const ModuleParameters& nominal,
                                           const RobotBenchOptions& options) {
  ModuleDrivenWorld out;
  out.world = std::make_unique<RobotWorld>(robot, nominal, robot_module_mjcf_options(options.drive, options.mjcf));
  for (std::size_t i = 0; i < out.world->joint_count(); ++i) {
    auto drive = std::make_unique<ModuleJointDrive>(nominal, options.seed + i, options.drive);
    out.modules.push_back(drive.get());
    out.world->set_drive(i, std::move(drive));
  }
  return out;
}

void configure_position_mode(ModuleJointDrive& module, const RobotModuleGains& gains) {
  Firmware& fw = module.firmware();
  fw.write("KP", gains.KP);
  fw.write("KpDivPos", gains.KpDivPos);
  fw.write("KD", gains.KD);
  fw.write("KdDivPos", gains.KdDivPos);
  fw.write("KI", gains.KI);
  fw.write("KiDivPos", gains.KiDivPos);
  fw.write("pwm_limit", gains.pwm_limit);
  fw.write("position_setpoint", std::clamp<std::int64_t>(fw.read("encoder_position"), -768, 768));
  fw.write("mode", static_cast<int>(ControlMode::position));
}

void set_position_setpoint_rad(ModuleJointDrive& module, double angle_rad) {
  const RegisterInfo& reg = *module.firmware().map().find("position_setpoint");
  module.firmware().write("position_setpoint", reg.from_si(angle_rad));
}

std::shared_ptr<GaitPlayback> play_gait_with_modules(ModuleDrivenWorld& robot, const Gait& gait,
                                                     GaitDirection direction, const RobotModuleGains& gains,
                                                     double blend_in_s) {
  for (ModuleJointDrive* m : robot.modules) configure_position_mode(*m, gains);
  auto playback = std::make_shared<GaitPlayback>();
  playback->direction = direction;
  const double tick_s = robot.modules.empty() ? 0.0 : robot.modules.front()->parameters().tick_period_s();
  robot.world->set_tick_callback(
      [playback, gait, tick_s, blend_in_s, modules = robot.modules](RobotWorld&) {
        if (!playback->running) return;
        const double t = playback->gait_time_s;
        const double scale = blend_in_s > 0.0 ? std::min(1.0, t / blend_in_s) : 1.0;
        const std::vector<double> a = gait.angles_rad(t, playback->direction);
        for (std::size_t j = 0; j < modules.size(); ++j) set_position_setpoint_rad(*modules[j], scale * a[j]);
        playback->gait_time_s += tick_s;
      });
  return playback;
}

RobotBench::RobotBench(const RobotDescription& robot, const ModuleParameters& nominal, const Clock& clock,
                       RobotBenchOptions options)
    : robot_(robot), clock_(clock), world_(make_module_driven_world(robot, nominal, options)) {
  for (std::size_t i = 0; i < robot_.modules.size(); ++i) {
    by_address_[static_cast<std::uint8_t>(robot_.modules[i].i2c_address)] = world_.modules[i];
  }
}

void RobotBench::catch_up_locked() {
  const double now = clock_.now_s();
  RobotWorld& w = *world_.world;
  const double dt = w.timestep_s();
  // Every step that starts at or before `now` runs (its tick included).
  const auto due = static_cast<std::int64_t>(std::floor(now / dt + 1e-9)) + 1;
  while (w.step_count() < due) w.step();
}

void RobotBench::catch_up() {
  std::lock_guard lock(mutex_);
  catch_up_locked();
}

ModuleJointDrive* RobotBench::find(std::uint8_t address) {
  const auto it = by_address_.find(address);
  return it == by_address_.end() ? nullptr : it->second;
}

I2cStatus RobotBench::write(std::uint8_t address, std::uint8_t reg, std::span<const std::uint8_t> data) {
  std::lock_guard lock(mutex_);
  ModuleJointDrive* m = find(address);
  if (m == nullptr) return I2cStatus::absent;
  catch_up_locked();
  return m->i2c_write(reg, data) ? I2cStatus::ack : I2cStatus::nack;
}

I2cStatus RobotBench::read(std::uint8_t address, std::uint8_t reg, std::span<std::uint8_t> data) {
  std::lock_guard lock(mutex_);
  ModuleJointDrive* m = find(address);
  if (m == nullptr) return I2cStatus::absent;
  catch_up_locked();
  return m->i2c_read(reg, data) ? I2cStatus::ack : I2cStatus::nack;
}

void RobotBench::reset_module(std::uint8_t address) {
  std::lock_guard lock(mutex_);
  if (ModuleJointDrive* m = find(address)) {
    catch_up_locked();
    m->power_cycle();
  }
}

void RobotBench::with_world(const std::function<void(RobotWorld&, std::vector<ModuleJointDrive*>&)>& action) {
  std::lock_guard lock(mutex_);
  catch_up_locked();
  action(*world_.world, world_.modules);
}

std::vector<std::uint8_t> RobotBench::addresses() const {
  std::vector<std::uint8_t> out;
  for (const auto& [a, m] : by_address_) out.push_back(a);
  return out;
}

void program_robot_gains(ModuleBus& bus, std::span<const std::uint8_t> addresses, const RobotModuleGains& gains) {
  for (std::uint8_t a : addresses) {
    for (auto [name, v] : {std::pair<const char*, int>{"KP", gains.KP}, {"KpDivPos", gains.KpDivPos}, {"KD", gains.KD},
                           {"KdDivPos", gains.KdDivPos}, {"KI", gains.KI}, {"KiDivPos", gains.KiDivPos}}) {
      bus.set_raw(a, name, v);
    }
    bus.set_raw(a, "position_setpoint", 0);
    bus.set_raw(a, "mode", static_cast<int>(ControlMode::position));
  }
}

}  // namespace dofbox
