// Exercise 4 (handout 5.4.1.1): the transfer function of one module with its load,
// theta(s)/U(s) with di/dt = 0, then with the disturbance torque, then POS(s)/PWM(s)
// in register units; Bode data. Beyond the handout: the same plant identified from
// open-loop PWM steps on the bench (simulated or real) and compared with the theory.
// The derivation is in docs/ex04_transfer_function.md.
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "dofbox/bus_trace.hpp"
#include "dofbox/exercise.hpp"
#include "dofbox/module_linear_model.hpp"
#include "dofbox/plant_identification.hpp"
#include "dofbox/transfer_function.hpp"

using namespace dofbox;

namespace {

std::string poles_text(const TransferFunction& g) {
  std::string s;
  for (const auto& p : g.poles()) s += p.imag() == 0.0 ? fmt::format(" {:.5g}", p.real()) : fmt::format(" {:.5g}{:+.5g}j", p.real(), p.imag());
  return s;
}

void print_tf(const std::string& name, const TransferFunction& g, const std::string& unit) {
  fmt::print("  {} = {}   [{}]\n      poles [rad/s]:{}\n", name, g.to_string(), unit, poles_text(g));
}

}  // namespace

int main(int argc, char** argv) {
  ExerciseCli cli("ex04_transfer_function", "Exercise 4: transfer function of the module (handout 5.4.1.1)");
  double load_g_m2 = 5.52;
  double efficiency = 0.0;
  std::vector<int> pwms;
  bool no_identification = false;
  auto& app = cli.app();
  app.add_option("--load-g-m2", load_g_m2, "load inertia on the output [g m^2]")->capture_default_str();
  app.add_option("--efficiency", efficiency, "reducer efficiency (default: nominal mesh efficiency)")->check(CLI::Range(0.01, 1.0));
  app.add_option("--pwm", pwms, "PWM steps of the identification (default 30 60 90; --quick 40 90)");
  app.add_flag("--no-identification", no_identification, "theory only (no open-loop experiment)");

  return run_exercise(cli, argc, argv, [&](Exercise& ex) {
    const ModuleParameters nominal = nominal_module_parameters();
    const double eta = efficiency > 0.0 ? efficiency : nominal.reducer.mesh_efficiency;
    const ModuleLinearModel m = derive_linear_model(nominal, load_g_m2 * 1e-3, eta);
    const double h = nominal.tick_period_s();

    ex.step("linear model with di/dt = 0 (docs/ex04_transfer_function.md)");
    fmt::print("  J_mot + J_red = {:.4g} kg m^2; load {:.4g} + shaft -> {:.4g} kg m^2 at the output,\n"
               "  reflected J/(r^2 mu) = {:.4g} kg m^2 (r = {:g}, mu = {:.3f}); J_eq = {:.4g} kg m^2\n",
               m.motor_side_inertia_kg_m2, m.load_inertia_kg_m2, m.output_inertia_kg_m2, m.reflected_inertia_kg_m2,
               m.ratio, eta, m.total_inertia_kg_m2);
    fmt::print("  damping kM^2/R + b = {:.4g} N m s/rad; K_u = {:.4g} rad/(V s), tau = {:.4g} ms\n",
               m.damping_Nm_s_per_rad, m.motor_per_voltage.K, m.motor_per_voltage.tau_s * 1e3);
    print_tf("theta_mot/U_mot", m.motor_angle_per_voltage(), "rad/V");
    print_tf("theta_out/U_mot", m.output_angle_per_voltage(), "rad/V");
    print_tf("theta_mot/U_mot with L", m.motor_angle_per_voltage_with_inductance(), "rad/V");
    fmt::print("      electrical time constant L/R = {:.3g} us: di/dt = 0 is justified\n",
               m.electrical_time_constant_s() * 1e6);
    ex.step("with the disturbance torque M_pert on the output as a second input");
    fmt::print("  theta_out(s) = [{:.4g} U(s) - {:.4g} M_pert(s)] / (s ({:.4g} s + 1))\n", m.motor_per_voltage.K / m.ratio,
               m.disturbance_gain_rad_per_N_m_s / m.ratio, m.motor_per_voltage.tau_s);
    print_tf("theta_out/M_pert", m.output_angle_per_disturbance(), "rad/(N m)");
    fmt::print("      static stiffness needed from the loop: a constant M_pert needs U = M_pert R/(r mu kM) = {:.3g} V per N m\n",
               nominal.motor.resistance_ohm / (m.ratio * eta * nominal.motor.torque_constant_Nm_per_A));
    ex.step("POS(s)/PWM(s) in register units");
    fmt::print("  U = PWM x {:.4g} V ({:g} V bridge / {}), POS = theta_mot x {:.4g} counts/rad (= theta_out x {:.4g})\n",
               m.volts_per_pwm, nominal.bridge.supply_voltage_V, nominal.bridge.pwm_full_scale, m.counts_per_motor_rad,
               m.counts_per_output_rad);
    print_tf("POS/PWM", m.position_per_pwm_tf(), "counts/PWM");
    fmt::print("      K = {:.4g} counts/(PWM s) = {:.4g} deg/s per PWM at the output, tau = {:.4g} ms, pole {:.4g} rad/s ({:.3g} Hz)\n",
               m.position_per_pwm.K, m.position_per_pwm.K / m.counts_per_output_rad * 180.0 / std::numbers::pi,
               m.position_per_pwm.tau_s * 1e3, m.position_per_pwm.pole_rad_s(),
               -m.position_per_pwm.pole_rad_s() / (2.0 * std::numbers::pi));
    const double friction_pwm = nominal.reducer.coulomb_friction_Nm / nominal.motor.torque_constant_Nm_per_A *
                                nominal.motor.resistance_ohm / m.volts_per_pwm;
    fmt::print("      dry friction {:.3g} mN m at the motor = {:.2f} PWM of dead zone (stiction {:.2f} PWM)\n",
               nominal.reducer.coulomb_friction_Nm * 1e3, friction_pwm,
               friction_pwm * nominal.reducer.static_friction_Nm / nominal.reducer.coulomb_friction_Nm);

    // ---- identification ----
    PlantIdentification id;
    bool identified = false;
    std::vector<std::vector<double>> ramp_t, ramp_x, ramp_fit;
    if (!no_identification) {
      if (pwms.empty()) pwms = ex.quick() ? std::vector<int>{40, 90} : std::vector<int>{30, 60, 90};
      ex.step(fmt::format("open-loop identification: PWM steps {} from rest", fmt::join(pwms, ", ")));
      ex.bench_operator().attach_inertia(ex.module(), load_g_m2 * 1e-3);
      ModuleBus& bus = ex.bus();
      const std::uint8_t a = ex.module();
      bus.set_raw(a, "mode", 0);
      bus.set_raw(a, "encoder_zero", 1);
      bus.set_raw(a, "KI", 0);
      bus.set_raw(a, "KP", 2);  // a gentle position loop to park between runs
      bus.set_raw(a, "KpDivPos", 0);
      bus.set_raw(a, "KD", 16);
      bus.set_raw(a, "KdDivPos", 0);
      std::vector<RampFit> fits;
      for (int pwm : pwms) {
        if (pwm <= 0 || pwm > 127) throw RangeError(fmt::format("--pwm {}: must be in 1..127", pwm));
        bus.set_raw(a, "pwm_setpoint", 0);
        bus.set_raw(a, "mode", 3);
        bus.set_raw(a, "position_setpoint", -600);
        ex.wait(0.8);
        bus.set_raw(a, "mode", 0);
        ex.wait(0.1);
        // Run until about 500 counts are covered (theory speed), at most 0.6 s.
        const double duration = std::min(0.6, std::max(0.15, 500.0 / (m.position_per_pwm.K * pwm)));
        const CycleWrite w[] = {{a, &bus.map().at("pwm_setpoint"), pwm}, {a, &bus.map().at("mode"), 1}};
        const BusTrace trace = record_after_write(ex, w, duration);
        bus.set_raw(a, "mode", 0);
        const auto ticks = per_tick(trace);
        const std::int64_t t0 = first_reacting_tick(ticks, trace.samples.front().tick, 0.0, +1, 0.5 * pwm);
        std::vector<double> t, x;
        for (const auto& s : ticks) {
          if (s.tick < t0) continue;
          t.push_back(static_cast<double>(s.tick - t0) * h);
          x.push_back(s.position_counts);
        }
        const RampFit f = fit_ramp(t, x, pwm);
        fits.push_back(f);
        std::vector<double> xf;
        for (double ti : t) xf.push_back(f.offset_counts + f.speed_counts_per_s * (ti - f.tau_s * (1.0 - std::exp(-ti / f.tau_s))));
        ramp_t.push_back(t);
        ramp_x.push_back(x);
        ramp_fit.push_back(xf);
        fmt::print("  PWM {:3d}: speed {:7.1f} counts/s, tau {:6.2f} ms, rms residual {:.2f} counts ({} ticks)\n", pwm,
                   f.speed_counts_per_s, f.tau_s * 1e3, f.rms_residual_counts, t.size());
      }
      id = identify_plant(fits);
      identified = true;
      fmt::print("  identified POS/PWM = {}: K = {:.4g} counts/(PWM s) (theory {:.4g}, {:+.1f} %), tau = {:.4g} ms "
                 "(theory {:.4g}, {:+.1f} %), friction {:.2f} PWM (theory {:.2f})\n",
                 id.plant.transfer_function().to_string(), id.plant.K, m.position_per_pwm.K,
                 (id.plant.K / m.position_per_pwm.K - 1.0) * 100.0, id.plant.tau_s * 1e3, m.position_per_pwm.tau_s * 1e3,
                 (id.plant.tau_s / m.position_per_pwm.tau_s - 1.0) * 100.0, id.friction_pwm, friction_pwm);
    }

    // ---- results: Bode data ----
    auto& res = ex.open_results({{"frequency", "Hz"}, {"magnitude", "dB"}, {"phase", "deg"},
                                 {"identified_magnitude", "dB"}, {"identified_phase", "deg"}},
                                {{"load_inertia_kg_m2", load_g_m2 * 1e-3}, {"efficiency", eta}});
    const auto freqs = log_frequencies(0.1, 0.5 / h, 200);
    const auto theory = bode(m.position_per_pwm_tf(), freqs);
    const auto measured = identified ? bode(id.plant.transfer_function(), freqs) : std::vector<BodePoint>{};
    for (std::size_t i = 0; i < freqs.size(); ++i) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      res.append({freqs[i], theory[i].magnitude_dB, theory[i].phase_deg, identified ? measured[i].magnitude_dB : nan,
                  identified ? measured[i].phase_deg : nan});
    }
    for (std::size_t k = 0; k < ramp_t.size(); ++k) {
      res.mat().add_column(fmt::format("ramp{}_time_s", k + 1), ramp_t[k]);
      res.mat().add_column(fmt::format("ramp{}_position_counts", k + 1), ramp_x[k]);
      res.mat().add_column(fmt::format("ramp{}_fit_counts", k + 1), ramp_fit[k]);
    }
    const auto g = m.position_per_pwm_tf();
    res.set_result("motor_K_rad_per_V_s", m.motor_per_voltage.K, "rad_per_V_s");
    res.set_result("tau_s", m.position_per_pwm.tau_s, "s");
    res.set_result("disturbance_gain_rad_per_N_m_s", m.disturbance_gain_rad_per_N_m_s, "rad_per_N_m_s");
    res.set_result("total_inertia_kg_m2", m.total_inertia_kg_m2, "kg_m2");
    res.set_result("reflected_inertia_kg_m2", m.reflected_inertia_kg_m2, "kg_m2");
    res.set_result("plant_K", m.position_per_pwm.K, "counts_per_pwm_s");
    res.set_result("plant_numerator", g.numerator(), "counts_per_pwm");
    res.set_result("plant_denominator", g.denominator(), "");
    res.set_result("pole_rad_per_s", m.position_per_pwm.pole_rad_s(), "rad_per_s");
    res.set_result("friction_pwm", friction_pwm, "pwm");
    res.set_result("efficiency", eta, "");
    if (identified) {
      res.set_result("identified_K", id.plant.K, "counts_per_pwm_s");
      res.set_result("identified_tau_s", id.plant.tau_s, "s");
      res.set_result("identified_friction_pwm", id.friction_pwm, "pwm");
      std::vector<double> p, v, tt;
      for (const auto& f : id.fits) {
        p.push_back(f.pwm);
        v.push_back(f.speed_counts_per_s);
        tt.push_back(f.tau_s);
      }
      res.set_result("ramp_pwm", p, "pwm");
      res.set_result("ramp_speed_counts_per_s", v, "counts_per_s");
      res.set_result("ramp_tau_s", tt, "s");
    }
    res.finish(RunStatus::complete);
  });
}
