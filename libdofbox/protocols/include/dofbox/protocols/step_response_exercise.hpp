#pragma once
// Exercise 6 (handout 5.4.2.2): program exercise 5's PD into the module carrying the
// 5.52 g m^2 load, apply position steps from small to large through the bus, record
// the encoder at the bus rate (bus_trace.hpp) and compare overshoot, rise time,
// first-order bandwidth and steady-state deviation with the predictions: ex05's linear
// ones, and the same plant with the firmware's integer PD and PWM limits (saturation).
//
// Per amplitude A: hold at -A/2 (0.5 s), then one bus cycle writes the setpoint A/2 and
// the trace is recorded for record_s; metrics are taken on the firmware's time base
// (t = 0 at the tick that first reacted), from where the module actually rested.
//
// data.csv: every bus sample of every step with both predictions; summary.json: the
// metrics per amplitude, measured, predicted (linear) and saturating.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dofbox/analysis/pd_design.hpp"
#include "dofbox/lab/protocol_context.hpp"
#include "dofbox/module/fixed_point_pid.hpp"
#include "dofbox/results/csv_log.hpp"
#include "dofbox/results/parameter_set.hpp"
#include "dofbox/results/plausibility.hpp"
#include "dofbox/results/result_writer.hpp"

namespace dofbox {

/// What exercise 6 takes from exercise 5's summary.json.
struct StepResponseDesign {
  PidGains gains{};
  IntegratorLag plant{};
  double tick_period_s{1.0 / 264.0};
  double predicted_bandwidth_Hz{};    ///< -3 dB, sampled loop
  double predicted_first_order_Hz{};  ///< 63 % time of the unit step
  double predicted_overshoot_pct{};
  double predicted_rise_time_s{};
  double predicted_steady_state_error{};
  std::string source;                 ///< the file, or what set the gains
};

/// Reads ex05's summary.json. Throws Error when the file is missing ("run
/// ex05_pd_design first") or lacks a result.
StepResponseDesign load_step_response_design(const std::filesystem::path& ex05_summary);

struct StepResponseProtocol {
  std::vector<int> amplitudes_counts{3, 10, 30, 100, 300};  ///< each in 1..1400
  double load_inertia_kg_m2{5.52e-3};
  double record_s{0.4};    ///< per step
  double hold_s{0.5};      ///< at the start position before each step

  /// 3, 10, 30, 100, 300 counts (quick: 3, 30, 300).
  static StepResponseProtocol handout(bool quick);
  /// Throws RangeError naming an amplitude outside 1..1400.
  void validate() const;
};

struct StepResponseMeasurement {
  int amplitude_counts{};
  double overshoot_pct{}, rise_time_s{}, bandwidth_Hz{}, bandwidth_clock_Hz{}, settling_time_s{};
  double steady_state_error_rad{};
  double saturated_fraction{};
  double saturating_overshoot_pct{}, saturating_rise_time_s{}, saturating_bandwidth_Hz{};
  double saturating_steady_state_error_rad{};
};

/// Columns of data.csv: amplitude_counts, time_s, tick_time_s, setpoint_counts,
/// position_counts, pwm_pwm, predicted_linear_counts, predicted_saturating_counts.
std::vector<CsvColumn> step_response_columns();
ParameterSet step_response_parameters(const StepResponseProtocol& protocol, const StepResponseDesign& design);

/// The smallest step's first-order bandwidth within this factor of ex05's prediction:
/// a 3-count step is resolved by a 1-count encoder, so no closer (tests/cli/ex06).
inline constexpr double kSmallStepBandwidthFactor = 2.0;
/// The plant may be this much faster than ex05's (the bound on the rise time).
inline constexpr double kRiseTimePlantFactor = 2.0;

/// The plausibility checks of exercise 6 (plausibility.hpp), per amplitude A: the
/// bandwidth positive and below Nyquist; the overshoot in [0, 100] %; the rise time
/// measured (10 -> 90 % of the response's own travel; a step that never moved towards
/// its setpoint is reported), below the recording and not faster than the full-PWM ramp
/// allows: 0.8 max(1, A - 2) / (kRiseTimePlantFactor K 127) with
/// ex05's K; the steady-state error within max(3 counts, 10 % of A). The smallest step's
/// bandwidth within kSmallStepBandwidthFactor of ex05's first-order prediction.
void check_step_response(Plausibility& plausibility, const std::vector<StepResponseMeasurement>& measured,
                         const StepResponseDesign& design, const StepResponseProtocol& protocol,
                         double rad_per_count);

/// The whole exercise on module `address`: the operator pins the load, the gains are
/// programmed and each step is measured, printed and appended to `writer`; the results
/// are written, checked (check_step_response) and `writer` finished (complete). Leaves
/// the module off.
std::vector<StepResponseMeasurement> run_step_response_exercise(const ProtocolContext& context, ResultWriter& writer,
                                                                std::uint8_t address, const StepResponseDesign& design,
                                                                const StepResponseProtocol& protocol);

}  // namespace dofbox
