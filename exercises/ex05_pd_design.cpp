// Exercise 5 (handout 5.4.2.1): size the PD of the position loop for the module with
// the 5.52 g m^2 load: closed-loop bandwidth >= 15 Hz, overshoot <= 15 %, no integral,
// sampled at 264 Hz; program it as KP, KpDivPos, KD, KdDivPos (docs/firmware.md).
// A design exercise at the desk (no bench): it computes, then checks the quantised
// gains on the bit-exact firmware + simulated plant. Writes summary.json for exercise 6.
// The protocol is dofbox/protocols/pd_design_exercise.hpp.
#include <string>

#include "dofbox/lab/cli_checks.hpp"
#include "dofbox/lab/exercise.hpp"
#include "dofbox/lab/upstream_input.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/protocols/pd_design_exercise.hpp"

int main(int argc, char** argv) {
  using namespace dofbox;
  ExerciseCli cli("ex05_pd_design", "Exercise 5: PD design of the position loop (handout 5.4.2.1)", ExerciseBench::desk);
  PdDesignProtocol protocol;
  PdSpec& spec = protocol.design.spec;
  double load_g_m2 = 5.52;
  double efficiency_option = 0.0;
  std::string ex01_summary;
  std::string from;
  auto& app = cli.app();
  app.add_option("--bandwidth-hz", spec.bandwidth_Hz, "closed-loop cut-off frequency, at least [Hz]")
      ->check(in_range(0.1, 132.0, "Hz"))  // up to half the 264 Hz sampling rate
      ->capture_default_str();
  app.add_option("--overshoot-pct", spec.max_overshoot_pct, "overshoot on a step, at most [%]")
      ->check(in_range(0.0, 100.0, "%"))
      ->capture_default_str();
  app.add_option("--load-g-m2", load_g_m2, "load inertia on the output [g m^2]")
      ->check(in_range(0.0, 50.0, "g m^2"))
      ->capture_default_str();
  app.add_option("--efficiency", efficiency_option, "reducer efficiency (default: ex01's newest run, else nominal)")
      ->check(in_range(0.01, 1.0));
  add_from_option(app, from, "ex01_reducer_efficiency");
  app.add_option("--ex01-summary", ex01_summary, "ex01's summary.json (the same as --from PATH)")
      ->check(existing_file());
  app.add_option("--margin", protocol.design.bandwidth_margin, "design for (1 + margin) x the bandwidth (quantisation reserve)")
      ->check(in_range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--small-step-counts", protocol.small_step_counts, "verification: a step that stays linear [counts]")
      ->check(integer_in_range(1, 1400, "counts"))
      ->capture_default_str();
  app.add_option("--sweep-amplitude-counts", protocol.sweep_amplitude_counts,
                 "verification: amplitude of the sine sweep that measures the -3 dB bandwidth [counts]")
      ->check(integer_in_range(1, 768, "counts"))
      ->capture_default_str();
  app.add_option("--large-step-counts", protocol.large_step_counts, "verification: a step that saturates the PWM [counts]")
      ->check(integer_in_range(1, 1400, "counts"))
      ->capture_default_str();

  return run_exercise(cli, argc, argv, [&](Exercise& ex) {
    protocol.design.load_inertia_kg_m2 = load_g_m2 * 1e-3;
    if (!ex01_summary.empty()) from = ex01_summary;
    const EfficiencyChoice eta =
        efficiency_input(ex, efficiency_option, from, nominal_module_parameters().reducer.mesh_efficiency);
    const PdDesignRun run = run_pd_design(ex.out(), [&](const std::string& text) { ex.step(text); }, protocol, eta);
    write_pd_design_results(ex.open_results(pd_design_columns(), pd_design_parameters(protocol, eta)), run);
  });
}
