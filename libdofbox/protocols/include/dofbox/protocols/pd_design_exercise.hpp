#pragma once
// Exercise 5 (handout 5.4.2.1): size the PD of the position loop for the module with
// the 5.52 g m^2 load: closed-loop bandwidth >= 15 Hz, overshoot <= 15 %, no integral,
// sampled at 264 Hz; program it as KP, KpDivPos, KD, KdDivPos (docs/firmware.md).
// A design exercise at the desk: the chain of position_loop_design.hpp, printed step
// by step, then the quantised gains checked on the bit-exact firmware with the
// simulated nominal module (simulated_step_check.hpp): a small step that stays linear
// and a large one that saturates the PWM. Its summary.json is exercise 6's input.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

#include "dofbox/analysis/position_loop_design.hpp"
#include "dofbox/analysis/step_metrics.hpp"
#include "dofbox/lab/upstream_input.hpp"
#include "dofbox/results/csv_log.hpp"
#include "dofbox/results/parameter_set.hpp"
#include "dofbox/results/result_writer.hpp"
#include "dofbox/sim/simulated_step_check.hpp"

namespace dofbox {

struct PdDesignProtocol {
  PositionLoopDesignInputs design{};
  int small_step_counts{2};    ///< verification: a step that stays linear
  int large_step_counts{300};  ///< verification: a step that saturates the PWM
  double verify_s{0.4};        ///< recording of each verification step
  /// verification: the sine sweep that measures the spec's -3 dB bandwidth on the
  /// firmware (large against the 1-count encoder, small enough not to saturate)
  int sweep_amplitude_counts{5};
};

struct PdDesignRun {
  PdSpec spec{};                      ///< what was asked
  PositionLoopDesign design;
  std::string efficiency_source;
  FirmwareStepRun small, large;       ///< firmware + simulated nominal module
  StepMetrics small_metrics, large_metrics;
  SimulatedStep linear_unit_step;     ///< quantised gains, linear plant, one sample per tick
  FirmwareSweep sweep;                ///< the spec's -3 dB: the firmware on the module without dry friction and backlash
  FirmwareSweep sweep_full_module;    ///< the same sweep on the full nominal module (friction, backlash)
};

/// Designs (printing the handout's steps, numbered by `step`, on `out`) and verifies.
/// Throws SpecError ("the spec cannot be met: ...") when no PD meets the spec.
PdDesignRun run_pd_design(std::ostream& out, const std::function<void(const std::string&)>& step,
                          const PdDesignProtocol& protocol, const EfficiencyChoice& efficiency);

/// Columns of data.csv: time_s, predicted_unit_step, continuous_unit_step,
/// small_step_position_counts, small_step_pwm, large_step_position_counts, large_step_pwm.
std::vector<CsvColumn> pd_design_columns();
ParameterSet pd_design_parameters(const PdDesignProtocol& protocol, const EfficiencyChoice& efficiency);
/// The small verification step's first-order bandwidth (firmware + simulated module)
/// within this factor of the linear prediction: a second method for the design. A
/// 2-count step is resolved by a 1-count encoder and ends in the friction dead band
/// (nominal module: 5.8 Hz against 13.3 Hz), so no closer than a factor 3.
inline constexpr double kVerifyBandwidthFactor = 3.0;

/// The sine sweep's -3 dB bandwidth on the firmware (no dry friction, no backlash)
/// within this fraction of the linear prediction: the firmware's quantisation (1-count
/// encoder against a 5-count sine, integer PWM) moves it by a few per cent.
inline constexpr double kVerifySweepTolerance = 0.15;

/// The plausibility checks of exercise 5 (plausibility.hpp): efficiency in (0, 1], the
/// plant's K and tau positive; the predicted -3 dB bandwidth positive and at least the
/// spec, the predicted overshoot within [0, spec], a positive phase margin, every
/// closed-loop pole inside the unit circle; the dead band not negative; the small
/// verification step's bandwidth within kVerifyBandwidthFactor of the prediction; the
/// sine sweep's -3 dB bandwidth (the spec's own definition, measured on the bit-exact
/// firmware - its encoder, fixed-point and PWM quantisation - driving the nominal
/// module without dry friction and backlash, the plant the design is for) within
/// kVerifySweepTolerance of the predicted -3 dB, with the PWM never clamped. Whether
/// the sweep meets the spec is a result (verify_sweep_meets_spec), printed as a verdict.
void check_pd_design(Plausibility& plausibility, const PdDesignRun& run);

/// Writes the step traces, the closed-loop Bode data and the results, checks them
/// (check_pd_design) and finishes `writer`.
void write_pd_design_results(ResultWriter& writer, const PdDesignRun& run);

}  // namespace dofbox
