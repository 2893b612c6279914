#pragma once
// The bus side of the dashboard: everything the page asks of the modules, carried out on
// one thread (the bus is not shared between threads). It samples every module found by
// the scan (position, setpoint, current, PWM: one batched ModuleBus::cycle per sample),
// publishes the samples in batches, writes registers with the command line's refusals
// (register map, then the module's own limits: position_min/max, pwm_limit), runs step
// experiments and stops every motor.
//
// Timing: samples follow the bench's clock. On the simulated bench that clock is
// simulated time; the dashboard holds it to the wall clock (it advances the simulated
// clock to each sample time and waits for the wall clock to get there), so the page
// sees the module move in real time and the bus reaches no more samples than the wire
// time of a cycle allows.
//
// Safety: a write that enables a motor (mode other than off, a step) arms the module's
// watchdog first, and every sample is a bus transaction that feeds it: when the program
// stops talking (killed, the line cut), each module stops within the watchdog time.
// Entering a mode never jumps: position mode holds where the output stands, PWM and
// speed mode start from a zero setpoint.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dofbox/bus/module_bus.hpp"
#include "dofbox/dashboard/dashboard_messages.hpp"
#include "dofbox/dashboard/step_model.hpp"

namespace dofbox {

class BenchConnection;
class WallClock;

struct DashboardBenchOptions {
  double sample_rate_hz{100.0};     ///< per module, at most (the bus may allow fewer)
  double publish_period_s{0.05};    ///< samples go to the page in batches this often
  double watchdog_ms{500.0};        ///< armed before a motor is enabled
};

struct DashboardBenchHooks {
  /// A message for every page (samples, registers, step results). Called on the bus thread.
  std::function<void(const std::string&)> publish;
  /// Polled during a step: true stops the step (a stop-all from the page).
  std::function<bool()> stop_requested;
};

/// A step's figures, measured and predicted (also sent to the page as "step_result").
struct DashboardStep {
  std::uint8_t address{};
  std::int64_t size_counts{};
  StepMetrics measured{};
  StepMetrics predicted{};
  std::string status;                ///< "ok" or "suspect"
  std::vector<std::string> reasons;  ///< why suspect
};

class DashboardBench {
 public:
  /// Scans the bus (throws Error when no module answers). On the simulated bench the
  /// model's load is pinned on every module (a person pins it at a real bench).
  DashboardBench(BenchConnection& bench, StepModel model, DashboardBenchOptions options, DashboardBenchHooks hooks);
  ~DashboardBench();
  DashboardBench(const DashboardBench&) = delete;
  DashboardBench& operator=(const DashboardBench&) = delete;

  const std::vector<std::uint8_t>& modules() const { return modules_; }
  const StepModel& model() const { return model_; }

  /// {"type":"hello", bench, simulated, modules, sample_rate_hz, model, load...}.
  std::string hello_message() const;

  /// Waits for the next sample time, samples every module once and publishes the batch
  /// when publish_period_s has passed.
  void sample();

  /// Carries out a checked request; returns the reply for the page that asked (the
  /// registers and step results are published too; a refresh's reply is the
  /// "registers" message itself, with the request's id). Throws RefusedRequest when the
  /// module's own limits refuse it (nothing was sent), BusError when the bus fails.
  std::string execute(const DashboardRequest& request);

  /// The step experiment of execute(), with its figures.
  DashboardStep run_step(const StepRequest& step);

  /// Mode off on every module found and on the kit's six; returns the summary line.
  std::string stop_all(const std::string& why) noexcept;

  /// {"type":"registers","modules":{"0x10":{"mode":..,"KP":..,..}}} of one module, or all.
  std::string registers_message(std::optional<std::uint8_t> address = std::nullopt);

  /// Samples taken since the start (each covers every module).
  std::size_t samples_taken() const { return samples_taken_; }

 private:
  void publish_samples();
  void arm_watchdog(std::uint8_t address);
  void check_module_limits(std::uint8_t address, const RegisterInfo& reg, std::int64_t raw,
                           std::optional<std::int64_t> id);
  std::string set_register(const SetRegisterRequest& set);
  std::string step_reply(const DashboardStep& s, std::optional<std::int64_t> id);
  /// Simulated bench: the wall clock catches up with the bench's clock.
  void keep_real_time();
  void feed_watchdogs_except(std::uint8_t address);

  BenchConnection& bench_;
  StepModel model_;
  DashboardBenchOptions options_;
  DashboardBenchHooks hooks_;
  std::vector<std::uint8_t> modules_;
  std::vector<CycleRead> sample_reads_;
  std::vector<std::int64_t> modes_;  // per module, as last written or read
  std::unique_ptr<WallClock> wall_;
  double wall_offset_s_{};           // bench clock - wall clock at the start
  double next_sample_s_{};
  double last_publish_s_{};
  SampleBatch batch_;
  std::size_t samples_taken_{};
};

}  // namespace dofbox
