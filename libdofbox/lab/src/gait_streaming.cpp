#include "dofbox/lab/gait_streaming.hpp"

#include "dofbox/base/strict_number.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/base/interrupt.hpp"

namespace dofbox {

std::string_view gait_command_name(GaitCommand command) {
  switch (command) {
    case GaitCommand::forwards: return "forward";
    case GaitCommand::backwards: return "backward";
    case GaitCommand::stop: return "stop";
  }
  return "stop";
}

std::vector<GaitSegment> parse_gait_plan(std::string_view plan, double period_s) {
  std::vector<GaitSegment> out;
  std::size_t begin = 0;
  while (begin <= plan.size()) {
    const std::size_t comma = std::min(plan.find(',', begin), plan.size());
    const std::string item(plan.substr(begin, comma - begin));
    begin = comma + 1;
    if (item.empty()) {
      if (comma == plan.size()) break;
      throw Error(fmt::format("gait plan '{}': empty item", plan));
    }
    const auto colon = item.find(':');
    if (colon == std::string::npos) {
      throw Error(fmt::format("gait plan item '{}': expected name:count (e.g. forward:2)", item));
    }
    const std::string what = item.substr(0, colon);
    const std::string count_text = item.substr(colon + 1);
    GaitSegment segment;
    if (what == "forward") segment.command = GaitCommand::forwards;
    else if (what == "backward") segment.command = GaitCommand::backwards;
    else if (what == "stop") segment.command = GaitCommand::stop;
    else throw Error(fmt::format("gait plan item '{}': unknown '{}' (forward, backward, stop)", item, what));
    const StrictNumber number = parse_strict_number(count_text);
    if (!number.ok()) {
      throw Error(fmt::format("gait plan item '{}': count '{}' is {} (a number >= 0)", item, count_text, number.problem));
    }
    const double count = number.value;
    if (count < 0.0) throw Error(fmt::format("gait plan item '{}': count '{}' is not a number >= 0", item, count_text));
    segment.duration_s = segment.command == GaitCommand::stop ? count : count * period_s;
    out.push_back(segment);
  }
  return out;
}

GaitStreamer::GaitStreamer(ModuleBus& bus, Clock& clock, std::vector<std::uint8_t> joints, const Gait& gait,
                           GaitStreamingOptions options)
    : bus_(bus), clock_(clock), joints_(std::move(joints)), gait_(gait), options_(options) {
  const std::size_t gait_joints = gait_.keyframes.empty() ? 0 : gait_.keyframes.front().angles_rad.size();
  if (gait_joints != joints_.size()) {
    throw RangeError(fmt::format("gait '{}' has {} joints, the robot {} modules", gait_.name, gait_joints,
                                 joints_.size()));
  }
  blend_in_s_ = options_.blend_in_s < 0.0 ? gait_.period_s : options_.blend_in_s;
  setpoint_reg_ = bus_.map().find("position_setpoint");
  position_reg_ = bus_.map().find("encoder_position");
  if (setpoint_reg_ == nullptr || position_reg_ == nullptr) {
    throw Error("register map lacks position_setpoint / encoder_position");
  }
  setpoints_.assign(joints_.size(), 0.0);
  positions_.assign(joints_.size(), 0.0);
  for (std::uint8_t a : joints_) reads_.push_back({a, position_reg_});
}

void GaitStreamer::program_joints() {
  enter_position_mode_all(bus_, joints_, options_.gains, options_.pwm_limit, 0.0);
  std::fill(setpoints_.begin(), setpoints_.end(), 0.0);
  restart();
}

void GaitStreamer::restart() { gait_time_s_ = 0.0; }

GaitSegmentReport GaitStreamer::run_segment(const GaitSegment& segment, std::size_t index,
                                            const GaitCycleCallback& on_cycle, bool& keep_going) {
  GaitSegmentReport report;
  if (command_observer_) command_observer_(gait_command_name(segment.command));
  report.segment = segment;
  report.start_s = clock_.now_s();
  const double t_end = report.start_s + segment.duration_s;
  const bool moving = segment.command != GaitCommand::stop;
  const GaitDirection direction =
      segment.command == GaitCommand::backwards ? GaitDirection::backwards : GaitDirection::forwards;
  double last = report.start_s;  // the gait does not advance while the program was away
  while (keep_going && clock_.now_s() < t_end) {
    check_interrupt();
    const double now = clock_.now_s();
    if (moving) gait_time_s_ += now - last;
    last = now;
    const double blend = blend_in_s_ > 0.0 ? std::min(1.0, gait_time_s_ / blend_in_s_) : 1.0;
    writes_.clear();
    if (moving) {
      const std::vector<double> angles = gait_.angles_rad(gait_time_s_, direction);
      for (std::size_t j = 0; j < joints_.size(); ++j) {
        const std::int64_t raw = setpoint_reg_->from_si(blend * angles[j]);
        setpoints_[j] = setpoint_reg_->to_si(raw);
        writes_.push_back({joints_[j], setpoint_reg_, raw});
      }
    }
    const std::vector<std::int64_t> raw = bus_.cycle(writes_, reads_);
    for (std::size_t j = 0; j < joints_.size() && j < raw.size(); ++j) positions_[j] = position_reg_->to_si(raw[j]);
    ++cycles_;
    ++report.cycles;
    if (pose_sink_ != nullptr) pose_sink_->offer_pose({clock_.now_s(), positions_, setpoints_});
    if (on_cycle) {
      GaitCycle cycle;
      cycle.index = cycles_ - 1;
      cycle.segment = index;
      cycle.command = segment.command;
      cycle.time_s = now;
      cycle.end_time_s = clock_.now_s();
      cycle.gait_time_s = gait_time_s_;
      cycle.blend = blend;
      cycle.setpoints_rad = setpoints_;
      cycle.positions_rad = positions_;
      if (!on_cycle(cycle)) {
        keep_going = false;
        report.ended_early = true;
      }
    }
    if (options_.min_cycle_period_s > 0.0) clock_.sleep_until(now + options_.min_cycle_period_s);
  }
  report.end_s = clock_.now_s();
  const double span = report.end_s - report.start_s;
  report.cycle_rate_Hz = span > 0.0 ? static_cast<double>(report.cycles) / span : 0.0;
  return report;
}

GaitSegmentReport GaitStreamer::run(const GaitSegment& segment, const GaitCycleCallback& on_cycle) {
  bool keep_going = true;
  return run_segment(segment, 0, on_cycle, keep_going);
}

std::vector<GaitSegmentReport> GaitStreamer::run(std::span<const GaitSegment> plan, const GaitCycleCallback& on_cycle,
                                                 const std::function<void(const GaitSegmentReport&)>& on_segment) {
  std::vector<GaitSegmentReport> out;
  bool keep_going = true;
  for (std::size_t i = 0; i < plan.size() && keep_going; ++i) {
    out.push_back(run_segment(plan[i], i, on_cycle, keep_going));
    if (on_segment) on_segment(out.back());
  }
  return out;
}

}  // namespace dofbox
