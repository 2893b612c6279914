#pragma once
// The model a dashboard step is drawn against: the plant POS/PWM = K / (s (tau s + 1))
// from the student's own results, chosen as the exercises choose their inputs
// (results/upstream_result.hpp: the newest run, bench or simulated):
//   1. ex05_pd_design's plant (plant_K, plant_tau_s: what ex06 compares its steps with);
//   2. else ex04_transfer_function's identified plant (identified_K, identified_tau_s),
//      or its model plant (plant_K, tau_s) when it did not identify one;
//   3. else the nominal module of data/module.toml with the handout's 5.52 g m^2 load.
// The prediction of a step is the firmware's integer PD with the module's PWM limit on
// that plant (pd_design.hpp, simulate_firmware_step), as ex06's saturating prediction.
#include <filesystem>
#include <string>
#include <vector>

#include "dofbox/analysis/module_linear_model.hpp"
#include "dofbox/analysis/step_metrics.hpp"
#include "dofbox/module/fixed_point_pid.hpp"

namespace dofbox {

struct StepModel {
  IntegratorLag plant{};              ///< [counts / (PWM s)], tau [s]
  double tick_period_s{1.0 / 264.0};
  double load_inertia_kg_m2{5.52e-3}; ///< the load the plant includes (pinned on the simulated bench)
  std::string source;                 ///< "ex05_pd_design: <summary> (bench ..., date, status ...)" or "nominal ..."
  bool from_results{false};
};

/// The model of the newest ex05 / ex04 run under `results_root` (order above). A run
/// whose summary lacks the plant is passed over with a note in `notes`.
StepModel choose_step_model(const std::filesystem::path& results_root, std::vector<std::string>& notes);

struct StepPrediction {
  std::vector<double> time_s;           ///< t = 0 at the tick that first sees the new setpoint
  std::vector<double> position_counts;  ///< from 0 towards travel_counts
  StepMetrics metrics{};
};

/// The model's step of `travel_counts` with the register gains and the PWM clamped to
/// +/-pwm_limit, for `duration_s`. Metrics with a settling band of one count.
StepPrediction predict_step(const StepModel& model, const PidGains& gains, double travel_counts, double pwm_limit,
                            double duration_s);

}  // namespace dofbox
