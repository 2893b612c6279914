#include "dofbox/dashboard/step_model.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "dofbox/analysis/pd_design.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/results/summary_json.hpp"
#include "dofbox/results/upstream_result.hpp"

namespace dofbox {

namespace {

/// results.<key>.value when it is a positive finite number.
std::optional<double> positive_result(const nlohmann::json& summary, const char* key) {
  const auto results = summary.find("results");
  if (results == summary.end() || !results->contains(key)) return std::nullopt;
  const auto& v = (*results)[key];
  if (!v.is_object() || !v.contains("value") || !v["value"].is_number()) return std::nullopt;
  const double x = v["value"].get<double>();
  if (!(x > 0.0) || !std::isfinite(x)) return std::nullopt;
  return x;
}

std::optional<StepModel> model_of(const UpstreamResult& run, const char* k_key, const char* tau_key,
                                  const std::string& what) {
  const auto K = positive_result(run.summary, k_key);
  const auto tau = positive_result(run.summary, tau_key);
  if (!K || !tau) return std::nullopt;
  StepModel m;
  m.plant = {*K, *tau};
  if (const auto h = positive_result(run.summary, "tick_period_s")) m.tick_period_s = *h;
  if (const auto load = positive_result(run.summary, "load_inertia_kg_m2")) m.load_inertia_kg_m2 = *load;
  m.source = fmt::format("{} of {}", what, describe(run));
  m.from_results = true;
  return m;
}

}  // namespace

StepModel choose_step_model(const std::filesystem::path& results_root, std::vector<std::string>& notes) {
  const auto lookup = [&](const char* exercise) -> std::optional<UpstreamResult> {
    try {
      return find_upstream_result(results_root, exercise, UpstreamChoice{});
    } catch (const std::exception& e) {
      notes.push_back(fmt::format("{}: {}", exercise, e.what()));
      return std::nullopt;
    }
  };
  if (const auto ex05 = lookup("ex05_pd_design")) {
    if (auto m = model_of(*ex05, "plant_K", "plant_tau_s", "ex05_pd_design's plant")) return *m;
    notes.push_back(fmt::format("{}: no plant_K / plant_tau_s in its results; passed over", describe(*ex05)));
  }
  if (const auto ex04 = lookup("ex04_transfer_function")) {
    if (auto m = model_of(*ex04, "identified_K", "identified_tau_s", "ex04_transfer_function's identified plant")) return *m;
    if (auto m = model_of(*ex04, "plant_K", "tau_s", "ex04_transfer_function's model plant")) return *m;
    notes.push_back(fmt::format("{}: no plant in its results; passed over", describe(*ex04)));
  }
  const ModuleParameters nominal = nominal_module_parameters();
  StepModel m;
  const ModuleLinearModel linear =
      derive_linear_model(nominal, m.load_inertia_kg_m2, nominal.reducer.mesh_efficiency);
  m.plant = linear.position_per_pwm;
  m.tick_period_s = nominal.tick_period_s();
  m.source = fmt::format("the nominal module (data/module.toml) with the {:.2f} g m^2 load: no run of ex05_pd_design "
                         "or ex04_transfer_function under {}", m.load_inertia_kg_m2 * 1e3, results_root.string());
  return m;
}

StepPrediction predict_step(const StepModel& model, const PidGains& gains, double travel_counts, double pwm_limit,
                            double duration_s) {
  PdSimulationOptions o;
  o.duration_s = duration_s;
  o.substeps = 1;
  o.clamp_pwm = true;
  o.pwm_max = std::min(127.0, pwm_limit);
  o.pwm_min = -std::min(128.0, pwm_limit);
  const SimulatedStep s = simulate_firmware_step(model.plant, gains, travel_counts, model.tick_period_s, o);
  StepPrediction p;
  p.time_s = s.time_s;
  p.position_counts = s.position_counts;
  StepMetricOptions m;
  m.absolute_band = 1.0;
  p.metrics = step_metrics(p.time_s, p.position_counts, 0.0, 0.0, travel_counts, m);
  return p;
}

}  // namespace dofbox
