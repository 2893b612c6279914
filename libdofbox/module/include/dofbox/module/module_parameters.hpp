#pragma once
// Every physical number of one DOF BOX II module, in SI units unless the name says
// otherwise. Loaded from data/module.toml, where each value names its source (a
// handout section, or an assumption where the handout is silent).
#include <cstdint>
#include <filesystem>

namespace dofbox {

struct MotorParameters {            // Faulhaber 2224 012SR, handout 3.2.2
  double nominal_voltage_V{};       // U0
  double resistance_ohm{};          // R_mot
  double torque_constant_Nm_per_A{};  // k_M (also the back-EMF constant in V s/rad)
  double inductance_H{};            // L_mot
  double rotor_inertia_kg_m2{};     // J_mot
};

struct ReducerParameters {          // handout 3.2.3, 5.3.1, 6
  double ratio{};                   // r_red = omega_in / omega_out
  double mesh_efficiency{};         // load-proportional loss of the gear mesh
  double inertia_at_motor_kg_m2{};  // gear train inertia seen at the motor shaft
  double coulomb_friction_Nm{};     // dynamic dry friction, at the motor shaft
  double static_friction_Nm{};      // break-away (stiction), at the motor shaft, >= dynamic
  double viscous_friction_Nm_s_per_rad{};  // at the motor shaft
  double backlash_rad{};            // total dead zone, at the output shaft (its mean over a turn)
  /// Position dependence of the dead zone (an eccentric output gear, reducer.hpp):
  /// backlash(theta_out) = backlash_rad (1 + e cos(theta_out - phase)), 0 <= e < 1.
  /// Not keys of data/module.toml (the nominal module's gears are round: e = 0);
  /// draw_module_variation() draws e and the phase per module.
  double backlash_eccentricity{};
  double backlash_phase_rad{};
};

struct EncoderParameters {          // handout 5.3.3
  std::int64_t counts_per_motor_rev{};
};

struct PotentiometerParameters {    // on the output shaft; handout silent: assumptions
  std::int64_t adc_bits{};
  double electrical_travel_rad{};   // angle spanned by the full ADC range
  double noise_rms_counts{};
  /// Mounting offset of this module's pot [rad]: the pot reads output angle + offset.
  /// Not a key of data/module.toml (the nominal module has 0); draw_module_variation()
  /// draws it from variation.pot_offset_sd_rad.
  double pot_offset_rad{};
};

struct CurrentSenseParameters {     // handout silent: assumptions
  double resolution_A{};            // one LSB of the current register
  double noise_rms_A{};
};

struct BridgeParameters {           // H-bridge behind the PWM, handout 3.2.2 / 5.4.1.1
  double supply_voltage_V{};        // voltage at PWM = full scale
  std::int64_t pwm_min{};           // -128
  std::int64_t pwm_max{};           // 127
  std::int64_t pwm_full_scale{};    // 128: PWM value that would give the full supply
};

struct ControllerParameters {       // handout 5.4.2
  double tick_rate_Hz{};            // 264 Hz
};

struct MechanicalParameters {       // handout 3.2.1
  double mass_kg{};
  double male_connector_mass_kg{};
  double max_torque_Nm{};
  double torque_margin{};           // fraction of max_torque_Nm a gait must stay below it (ex08)
  double height_m{};
  double width_m{};
  double centre_of_gravity_height_m{};
  double connector_spacing_m{};
  double range_rad{};               // +/- range of the DOF
};

/// Relative (or absolute, where stated) spread of a module's parameters around the
/// nominal, so that six simulated modules differ as six real ones do.
struct VariationParameters {
  double friction_relative_sd{};
  double backlash_relative_sd{};
  double mesh_efficiency_sd{};      // absolute
  double pot_offset_sd_rad{};       // absolute
  /// Range of the backlash eccentricity e drawn uniformly per module (reducer.hpp,
  /// module_variation.hpp); 0 <= min <= max < 1.
  double backlash_eccentricity_min{};
  double backlash_eccentricity_max{};
};

struct ModuleParameters {
  MotorParameters motor;
  ReducerParameters reducer;
  EncoderParameters encoder;
  PotentiometerParameters potentiometer;
  CurrentSenseParameters current_sense;
  BridgeParameters bridge;
  ControllerParameters controller;
  MechanicalParameters mechanics;
  VariationParameters variation;

  /// Output angle of one encoder count [rad].
  double encoder_rad_per_count() const;
  /// Sampling period h of the controller [s].
  double tick_period_s() const { return 1.0 / controller.tick_rate_Hz; }
};

/// Loads and validates a module parameter file. Throws DataError (`file:line: ...`)
/// on a missing key, an unknown key, a wrong type or an out-of-range value.
ModuleParameters load_module_parameters(const std::filesystem::path& path);
/// The shipped nominal module, data/module.toml.
ModuleParameters nominal_module_parameters();

}  // namespace dofbox
