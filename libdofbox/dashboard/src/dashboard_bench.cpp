#include "dofbox/dashboard/dashboard_bench.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <type_traits>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dofbox/analysis/pd_design.hpp"
#include "dofbox/base/clock.hpp"
#include "dofbox/bus/module_commands.hpp"
#include "dofbox/lab/bench_connection.hpp"
#include "dofbox/lab/bus_trace.hpp"
#include "dofbox/lab/module_limits.hpp"
#include "dofbox/lab/register_values.hpp"
#include "dofbox/protocols/step_response_exercise.hpp"
#include "dofbox/sim/simulated_bench.hpp"

namespace dofbox {

namespace {

using nlohmann::json;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr const char* kModeNames[] = {"off", "pwm", "speed", "position"};

const char* mode_name(std::int64_t raw) { return raw >= 0 && raw <= 3 ? kModeNames[raw] : "unknown"; }

/// A number for JSON: NaN (a figure not reached) becomes null.
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json metrics_json(const StepMetrics& m, double deg_per_count) {
  return {{"rise_time_s", number(m.rise_time_s)},
          {"overshoot_pct", number(m.overshoot_pct)},
          {"bandwidth_hz", number(m.bandwidth_Hz)},
          {"settling_time_s", number(m.settling_time_s)},
          {"steady_state_error_deg", number(m.steady_state_error * deg_per_count)}};
}

std::string ms_text(double s) { return std::isfinite(s) ? fmt::format("{:.1f} ms", s * 1e3) : "not reached"; }

}  // namespace

DashboardBench::DashboardBench(BenchConnection& bench, StepModel model, DashboardBenchOptions options,
                               DashboardBenchHooks hooks)
    : bench_(bench), model_(std::move(model)), options_(options), hooks_(std::move(hooks)),
      wall_(std::make_unique<WallClock>()) {
  ModuleBus& bus = bench_.bus();
  modules_ = bus.scan();
  if (modules_.empty()) {
    throw Error(fmt::format("no module answered on {} (power? cable? I2C address?)", bench_.port()));
  }
  if (SimulatedBench* sim = bench_.simulated_bench()) {
    for (auto a : modules_) {
      sim->with_module(a, [&](SimulatedModule& m) {
        m.plant().remove_bar();
        m.plant().set_load_inertia_kg_m2(model_.load_inertia_kg_m2);
      });
    }
  }
  const RegisterMap& map = bus.map();
  for (auto a : modules_) {
    for (const char* name : {"encoder_position", "position_setpoint", "motor_current", "applied_pwm"}) {
      sample_reads_.push_back({a, &map.at(name)});
    }
    modes_.push_back(bus.get_raw(a, "mode"));
  }
  batch_.modules = modules_;
  wall_offset_s_ = bench_.clock().now_s() - wall_->now_s();
  next_sample_s_ = bench_.clock().now_s();
  last_publish_s_ = next_sample_s_;
}

DashboardBench::~DashboardBench() = default;

std::string DashboardBench::hello_message() const {
  json modules = json::array();
  for (auto a : modules_) modules.push_back(module_key(a));
  return json{{"type", "hello"},
              {"bench", bench_.simulated() ? fmt::format("the simulated bench ({})", bench_.port()) : bench_.port()},
              {"simulated", bench_.simulated()},
              {"modules", modules},
              {"sample_rate_hz", options_.sample_rate_hz},
              {"watchdog_ms", options_.watchdog_ms},
              {"model", {{"source", model_.source},
                         {"K_counts_per_pwm_s", model_.plant.K},
                         {"tau_s", model_.plant.tau_s},
                         {"load_g_m2", model_.load_inertia_kg_m2 * 1e3},
                         {"from_results", model_.from_results}}},
              {"load_pinned", bench_.simulated()}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

void DashboardBench::keep_real_time() {
  if (bench_.simulated()) wall_->sleep_until(bench_.clock().now_s() - wall_offset_s_);
}

void DashboardBench::sample() {
  Clock& clock = bench_.clock();
  const double period = 1.0 / options_.sample_rate_hz;
  // Late (a step, a slow bus): start afresh from now instead of racing to catch up.
  if (clock.now_s() > next_sample_s_ + 5 * period) next_sample_s_ = clock.now_s();
  if (bench_.simulated()) {
    clock.sleep_until(next_sample_s_);
    keep_real_time();
  } else {
    clock.sleep_until(next_sample_s_);
  }
  next_sample_s_ += period;
  const auto values = bench_.bus().cycle({}, sample_reads_);
  const double t = clock.now_s();
  std::vector<ModuleSample> row;
  for (std::size_t m = 0; m < modules_.size(); ++m) {
    const std::int64_t* v = &values[4 * m];
    ModuleSample s;
    s.position_deg = sample_reads_[4 * m].reg->to_si(v[0]) * kDegPerRad;
    s.setpoint_deg = sample_reads_[4 * m + 1].reg->to_si(v[1]) * kDegPerRad;
    s.current_A = sample_reads_[4 * m + 2].reg->to_si(v[2]);
    s.pwm = static_cast<double>(v[3]);
    row.push_back(s);
  }
  batch_.time_s.push_back(t);
  batch_.values.push_back(std::move(row));
  ++samples_taken_;
  if (t - last_publish_s_ >= options_.publish_period_s) publish_samples();
}

void DashboardBench::publish_samples() {
  if (!batch_.time_s.empty() && hooks_.publish) hooks_.publish(samples_message(batch_));
  batch_.time_s.clear();
  batch_.values.clear();
  last_publish_s_ = bench_.clock().now_s();
}

void DashboardBench::arm_watchdog(std::uint8_t a) {
  const RegisterInfo& w = bench_.bus().map().at("watchdog_timeout");
  bench_.bus().set_raw(a, "watchdog_timeout", w.from_si(options_.watchdog_ms / 1000.0));
}

void DashboardBench::check_module_limits(std::uint8_t a, const RegisterInfo& r, std::int64_t raw,
                                         std::optional<std::int64_t> id) {
  // The module's own limits, tighter than the register's (as `dofbox set`).
  const auto refusal = module_limit_refusal(bench_.bus(), a, r, raw, fmt::format("module {}", module_key(a)));
  if (refusal) throw RefusedRequest(id, *refusal);
}

std::string DashboardBench::set_register(const SetRegisterRequest& set) {
  ModuleBus& bus = bench_.bus();
  const std::uint8_t a = set.address;
  const RegisterInfo& r = *set.reg;
  const auto index = static_cast<std::size_t>(std::find(modules_.begin(), modules_.end(), a) - modules_.begin());
  std::string line;
  if (r.name == "mode") {
    const auto mode = static_cast<ControlMode>(set.raw);
    if (mode != ControlMode::off) arm_watchdog(a);
    if (mode == ControlMode::position) {
      const PidGains held{static_cast<std::uint16_t>(bus.get_raw(a, "KP")),
                          static_cast<std::uint8_t>(bus.get_raw(a, "KpDivPos")),
                          static_cast<std::uint16_t>(bus.get_raw(a, "KD")),
                          static_cast<std::uint8_t>(bus.get_raw(a, "KdDivPos")),
                          static_cast<std::uint16_t>(bus.get_raw(a, "KI")),
                          static_cast<std::uint8_t>(bus.get_raw(a, "KiDivPos"))};
      const double at = enter_position_mode(bus, a, held, bus.get_raw(a, "pwm_limit"));
      line = fmt::format("module {} mode <- position (3), holding where it stands ({:.2f} deg) with the gains it has",
                         module_key(a), at * kDegPerRad);
    } else {
      if (mode == ControlMode::pwm) bus.set_raw(a, "pwm_setpoint", 0);
      if (mode == ControlMode::speed) bus.set_raw(a, "speed_setpoint", 0);
      set_mode(bus, a, mode);
      line = fmt::format("module {} mode <- {} ({}){}", module_key(a), mode_name(set.raw), set.raw,
                         mode == ControlMode::pwm || mode == ControlMode::speed ? ", from a zero setpoint" : "");
    }
    modes_[index] = bus.get_raw(a, "mode");
    return line + fmt::format("; read back {} ({})", mode_name(modes_[index]), modes_[index]);
  }
  bus.set_raw(a, r.name, set.raw);
  line = fmt::format("module {} {} <- {}", module_key(a), r.name, value_text(r, set.raw));
  if (r.readable()) line += fmt::format("; read back {}", value_text(r, bus.get_raw(a, r.name)));
  return line;
}

std::string DashboardBench::execute(const DashboardRequest& request) {
  return std::visit(
      [&](const auto& what) -> std::string {
        using T = std::decay_t<decltype(what)>;
        if constexpr (std::is_same_v<T, SetRegisterRequest>) {
          check_module_limits(what.address, *what.reg, what.raw, request.id);
          const std::string text = set_register(what);
          if (hooks_.publish) hooks_.publish(registers_message(what.address));
          return reply_message(request.id, text);
        } else if constexpr (std::is_same_v<T, StepRequest>) {
          DashboardStep s;
          try {
            s = run_step(what);
          } catch (const RangeError& e) {
            throw RefusedRequest(request.id, e.what());
          }
          if (hooks_.publish) hooks_.publish(registers_message(what.address));
          return step_reply(s, request.id);
        } else if constexpr (std::is_same_v<T, StopAllRequest>) {
          const std::string text = stop_all("stop-all from the page");
          if (hooks_.publish) hooks_.publish(registers_message());
          return reply_message(request.id, text);
        } else {
          // The registers themselves are the reply (with the request's id).
          auto j = json::parse(registers_message());
          j["id"] = request.id ? json(*request.id) : json(nullptr);
          return j.dump();
        }
      },
      request.what);
}

std::string DashboardBench::registers_message(std::optional<std::uint8_t> only) {
  ModuleBus& bus = bench_.bus();
  json modules = json::object();
  for (std::size_t i = 0; i < modules_.size(); ++i) {
    const std::uint8_t a = modules_[i];
    if (only && *only != a) continue;
    json m = json::object();
    for (const char* name : {"mode", "pwm_setpoint", "KP", "KpDivPos", "KD", "KdDivPos", "KI", "KiDivPos", "pwm_limit",
                             "status"}) {
      m[name] = bus.get_raw(a, name);
    }
    const RegisterInfo& sp = bus.map().at("position_setpoint");
    m["position_setpoint_deg"] = sp.to_si(bus.get_raw(a, "position_setpoint")) * kDegPerRad;
    m["speed_setpoint_deg_per_s"] = bus.map().at("speed_setpoint").to_si(bus.get_raw(a, "speed_setpoint")) * kDegPerRad;
    m["watchdog_ms"] = bus.get_raw(a, "watchdog_timeout");
    m["mode_name"] = mode_name(m["mode"].get<std::int64_t>());
    modes_[i] = m["mode"].get<std::int64_t>();
    modules[module_key(a)] = m;
  }
  return json{{"type", "registers"}, {"modules", modules}}.dump();
}

void DashboardBench::feed_watchdogs_except(std::uint8_t a) {
  // During a step only the stepped module is read; a module left running elsewhere
  // gets one read now and then, so that its watchdog does not stop it.
  std::vector<CycleRead> reads;
  for (std::size_t i = 0; i < modules_.size(); ++i) {
    if (modules_[i] != a && modes_[i] != 0) reads.push_back({modules_[i], &bench_.bus().map().at("mode")});
  }
  if (!reads.empty()) (void)bench_.bus().cycle({}, reads);
}

DashboardStep DashboardBench::run_step(const StepRequest& step) {
  ModuleBus& bus = bench_.bus();
  Clock& clock = bench_.clock();
  const RegisterMap& map = bus.map();
  const RegisterInfo& setpoint = map.at("position_setpoint");
  const std::uint8_t a = step.address;
  const auto index = static_cast<std::size_t>(std::find(modules_.begin(), modules_.end(), a) - modules_.begin());
  const double deg_per_count = setpoint.scale * kDegPerRad;
  const auto counts_deg = [&](std::int64_t counts) { return static_cast<double>(counts) * deg_per_count; };

  // Where the step starts: the setpoint held in position mode, else where the output stands.
  const bool holding = bus.get_raw(a, "mode") == static_cast<std::int64_t>(ControlMode::position);
  const std::int64_t from = holding ? bus.get_raw(a, "position_setpoint") : bus.get_raw(a, "encoder_position");
  const std::int64_t target = from + step.size_counts;
  const auto lo = bus.get_raw(a, "position_min");
  const auto hi = bus.get_raw(a, "position_max");
  if (target < lo || target > hi) {
    throw RangeError(fmt::format("step of {:.4g} deg from {:.4g} deg: the target {:.4g} deg is outside module {}'s "
                                 "position_min/max [{:.4g}, {:.4g}] deg; nothing sent",
                                 counts_deg(step.size_counts), counts_deg(from), counts_deg(target), module_key(a),
                                 counts_deg(lo), counts_deg(hi)));
  }
  const PidGains gains{static_cast<std::uint16_t>(bus.get_raw(a, "KP")),
                       static_cast<std::uint8_t>(bus.get_raw(a, "KpDivPos")),
                       static_cast<std::uint16_t>(bus.get_raw(a, "KD")),
                       static_cast<std::uint8_t>(bus.get_raw(a, "KdDivPos")),
                       static_cast<std::uint16_t>(bus.get_raw(a, "KI")),
                       static_cast<std::uint8_t>(bus.get_raw(a, "KiDivPos"))};
  const std::int64_t pwm_limit = bus.get_raw(a, "pwm_limit");
  if (!holding) {
    arm_watchdog(a);
    enter_position_mode(bus, a, gains, pwm_limit, setpoint.to_si(from));
    modes_[index] = static_cast<std::int64_t>(ControlMode::position);
    const double settle_until = clock.now_s() + 0.3;
    while (clock.now_s() < settle_until) {
      clock.sleep_for(0.01);
      (void)bus.get_raw(a, "encoder_position");
      keep_real_time();
    }
  }
  publish_samples();

  // The capture: the write in the first cycle, then encoder, tick and PWM as fast as the
  // bus goes (bus_trace.hpp's reads), with the bench's clock as timestamp.
  const double start_position = static_cast<double>(bus.get_raw(a, "encoder_position"));
  const double pwm_before = static_cast<double>(bus.get_raw(a, "applied_pwm"));
  const std::vector<CycleRead> reads{{a, &map.at("encoder_position")}, {a, &map.at("tick_counter")},
                                     {a, &map.at("applied_pwm")}};
  const CycleWrite write{a, &setpoint, target};
  BusTrace trace;
  trace.write_time_s = clock.now_s();
  std::int64_t last_raw = -1, unwrapped = 0;
  double last_feed = trace.write_time_s;
  bool first = true;
  bool stopped = false;
  while (first || clock.now_s() - trace.write_time_s < step.duration_s) {
    if (hooks_.stop_requested && hooks_.stop_requested()) {
      stopped = true;
      break;
    }
    const auto values = bus.cycle(first ? std::span<const CycleWrite>(&write, 1) : std::span<const CycleWrite>{}, reads);
    first = false;
    unwrapped = last_raw < 0 ? values[1] : unwrapped + (values[1] - last_raw + 65536) % 65536;
    last_raw = values[1];
    trace.samples.push_back({clock.now_s(), unwrapped, static_cast<double>(values[0]), static_cast<double>(values[2])});
    if (clock.now_s() - last_feed > 0.1) {
      feed_watchdogs_except(a);
      last_feed = clock.now_s();
    }
    keep_real_time();
  }
  next_sample_s_ = clock.now_s();
  if (stopped) throw RangeError(fmt::format("step on module {} stopped by a stop-all", module_key(a)));

  // Measured on the firmware's time base (t = 0 at the tick that first reacted), from
  // where the module rested, as ex06 does.
  const auto ticks = per_tick(trace);
  const double h = model_.tick_period_s;
  const PdParameters pd = pd_from_gains(gains, h);
  const double kd_tick = pd.Kp * pd.Td_s / h;
  const double travel = static_cast<double>(target) - start_position;
  const double expected_kick = std::min(127.0, (pd.Kp + kd_tick) * std::abs(travel));
  const int direction = travel >= 0 ? 1 : -1;
  const std::int64_t t0 =
      first_reacting_tick(ticks, trace.samples.front().tick, pwm_before, direction, 0.5 * expected_kick);
  std::vector<double> t, y;
  for (const auto& s : ticks) {
    t.push_back(static_cast<double>(s.tick - t0) * h);
    y.push_back(s.position_counts);
  }
  DashboardStep result;
  result.address = a;
  result.size_counts = step.size_counts;
  StepMetricOptions o;
  o.absolute_band = 1.0;
  if (travel == 0.0 || t.size() < 2) {
    throw RangeError(fmt::format("step on module {}: the output already stood at the target; nothing to measure",
                                 module_key(a)));
  }
  result.measured = step_metrics(t, y, 0.0, start_position, static_cast<double>(target), o);
  const StepPrediction predicted = predict_step(model_, gains, travel, static_cast<double>(pwm_limit), step.duration_s);
  result.predicted = predicted.metrics;

  // Checked against the model as ex06 checks its steps: not faster than full PWM on a
  // plant kRiseTimePlantFactor x the model's allows, within the recording, and the
  // first-order bandwidth within kSmallStepBandwidthFactor of the model's.
  const double amplitude = std::abs(travel);
  const double fastest_s = 0.8 * std::max(1.0, amplitude - 2.0) / (kRiseTimePlantFactor * model_.plant.K * 127.0);
  const StepMetrics& m = result.measured;
  if (!std::isfinite(m.rise_time_s)) {
    result.reasons.push_back("the output never rose towards the target within the recording");
  } else if (m.rise_time_s < fastest_s || m.rise_time_s > step.duration_s) {
    result.reasons.push_back(fmt::format("rise time {} outside [{}, {}] (full PWM on a plant {:g} x the model's; "
                                         "the recording)", ms_text(m.rise_time_s), ms_text(fastest_s),
                                         ms_text(step.duration_s), kRiseTimePlantFactor));
  }
  const double f = kSmallStepBandwidthFactor;
  if (!(m.bandwidth_Hz >= result.predicted.bandwidth_Hz / f && m.bandwidth_Hz <= result.predicted.bandwidth_Hz * f)) {
    result.reasons.push_back(fmt::format("first-order bandwidth {:.3g} Hz not within a factor {:g} of the model's "
                                         "{:.3g} Hz", m.bandwidth_Hz, f, result.predicted.bandwidth_Hz));
  }
  result.status = result.reasons.empty() ? "ok" : "suspect";

  json measured_t = json::array(), measured_y = json::array(), predicted_y = json::array(), pwm = json::array();
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    measured_t.push_back(t[i]);
    measured_y.push_back(y[i] * deg_per_count);
    pwm.push_back(ticks[i].pwm);
    const std::int64_t k = ticks[i].tick - t0;
    const double p = k < 0 ? start_position
                           : start_position + predicted.position_counts[static_cast<std::size_t>(
                                 std::min<std::int64_t>(k, static_cast<std::int64_t>(predicted.position_counts.size()) - 1))];
    predicted_y.push_back(p * deg_per_count);
  }
  json reasons = result.reasons;
  const json message{{"type", "step_result"},
                     {"module", module_key(a)},
                     {"size_deg", counts_deg(step.size_counts)},
                     {"start_deg", start_position * deg_per_count},
                     {"target_deg", counts_deg(target)},
                     {"duration_s", step.duration_s},
                     {"time_s", measured_t},
                     {"position_deg", measured_y},
                     {"pwm", pwm},
                     {"predicted_deg", predicted_y},
                     {"measured", metrics_json(result.measured, deg_per_count)},
                     {"predicted", metrics_json(result.predicted, deg_per_count)},
                     {"gains", {{"KP", gains.KP}, {"KpDivPos", gains.KpDivPos}, {"KD", gains.KD},
                                {"KdDivPos", gains.KdDivPos}, {"KI", gains.KI}, {"KiDivPos", gains.KiDivPos},
                                {"pwm_limit", pwm_limit}}},
                     {"model", model_.source},
                     {"status", result.status},
                     {"reasons", reasons}};
  if (hooks_.publish) hooks_.publish(message.dump(-1, ' ', false, json::error_handler_t::replace));
  return result;
}

std::string DashboardBench::step_reply(const DashboardStep& s, std::optional<std::int64_t> id) {
  const double deg_per_count = bench_.bus().map().at("position_setpoint").scale * kDegPerRad;
  return reply_message(
      id, fmt::format("step of {:.3g} deg on module {}: rise time {} (model {}), overshoot {:.1f} % (model {:.1f} %), "
                      "first-order bandwidth {:.2f} Hz (model {:.2f} Hz){}",
                      static_cast<double>(s.size_counts) * deg_per_count, module_key(s.address), ms_text(s.measured.rise_time_s),
                      ms_text(s.predicted.rise_time_s), s.measured.overshoot_pct, s.predicted.overshoot_pct,
                      s.measured.bandwidth_Hz, s.predicted.bandwidth_Hz, s.status == "ok" ? "" : "; SUSPECT"));
}

std::string DashboardBench::stop_all(const std::string& why) noexcept {
  try {
    std::set<std::uint8_t> all(modules_.begin(), modules_.end());
    for (int i = 0; i < kKitModules; ++i) all.insert(static_cast<std::uint8_t>(kFirstModuleAddress + i));
    const std::vector<std::uint8_t> list(all.begin(), all.end());
    ModuleBus& bus = bench_.bus();
    bus.abandon_cycles();
    // Only the modules found answer; the kit's others are absent here (not a failure).
    std::size_t unconfirmed = bus.stop_all(modules_);
    std::vector<std::uint8_t> others;
    for (auto a : list) {
      if (std::find(modules_.begin(), modules_.end(), a) == modules_.end()) others.push_back(a);
    }
    if (!others.empty()) (void)bus.stop_all(others);
    std::fill(modes_.begin(), modes_.end(), 0);
    next_sample_s_ = bench_.clock().now_s();
    if (unconfirmed == 0) return fmt::format("{}: every motor off ({} modules)", why, modules_.size());
    return fmt::format("{}: motor off sent to {} modules, {} did not confirm", why, modules_.size(), unconfirmed);
  } catch (...) {
    return fmt::format("{}: motor off could not be sent", why);
  }
}

}  // namespace dofbox
