#include "dofbox/module/module_parameters.hpp"

#include <numbers>

#include <fmt/format.h>

#include "dofbox/base/data_file.hpp"

namespace dofbox {

double ModuleParameters::encoder_rad_per_count() const {
  return 2.0 * std::numbers::pi /
         (static_cast<double>(encoder.counts_per_motor_rev) * reducer.ratio);
}

ModuleParameters load_module_parameters(const std::filesystem::path& path) {
  DataFile file(path);
  DataTable root = file.root();
  ModuleParameters p;

  // Ranges are physical plausibility bounds: they catch unit slips (mNm typed as Nm,
  // g cm^2 as kg m^2) without forbidding a different motor.
  DataTable motor = root.table("motor");
  p.motor.nominal_voltage_V = motor.number("nominal_voltage_V", 1.0, 48.0);
  p.motor.resistance_ohm = motor.number("resistance_ohm", 0.1, 1000.0);
  p.motor.torque_constant_Nm_per_A = motor.number("torque_constant_Nm_per_A", 1e-4, 1.0);
  p.motor.inductance_H = motor.number("inductance_H", 1e-7, 1e-1);
  p.motor.rotor_inertia_kg_m2 = motor.number("rotor_inertia_kg_m2", 1e-9, 1e-4);
  motor.finish();

  DataTable reducer = root.table("reducer");
  p.reducer.ratio = reducer.number("ratio", 1.0, 10000.0);
  p.reducer.mesh_efficiency = reducer.number("mesh_efficiency", 0.05, 1.0);
  p.reducer.inertia_at_motor_kg_m2 = reducer.number("inertia_at_motor_kg_m2", 0.0, 1e-4);
  p.reducer.coulomb_friction_Nm = reducer.number("coulomb_friction_Nm", 0.0, 0.1);
  p.reducer.static_friction_Nm = reducer.number("static_friction_Nm", 0.0, 0.1);
  if (p.reducer.static_friction_Nm < p.reducer.coulomb_friction_Nm) {
    throw DataError(fmt::format(
        "{}'reducer.static_friction_Nm' = {} must be >= reducer.coulomb_friction_Nm = {}",
        reducer.where("static_friction_Nm"), p.reducer.static_friction_Nm,
        p.reducer.coulomb_friction_Nm));
  }
  p.reducer.viscous_friction_Nm_s_per_rad = reducer.number("viscous_friction_Nm_s_per_rad", 0.0, 1e-2);
  p.reducer.backlash_rad = reducer.number("backlash_rad", 0.0, 0.2);
  reducer.finish();

  DataTable encoder = root.table("encoder");
  p.encoder.counts_per_motor_rev = encoder.integer("counts_per_motor_rev", 1, 100000);
  encoder.finish();

  DataTable pot = root.table("potentiometer");
  p.potentiometer.adc_bits = pot.integer("adc_bits", 6, 16);
  p.potentiometer.electrical_travel_rad = pot.number("electrical_travel_rad", 3.2, 6.3);
  p.potentiometer.noise_rms_counts = pot.number("noise_rms_counts", 0.0, 100.0);
  // potentiometer.pot_offset_rad is not a file key: it stays 0 for the nominal module
  // and is drawn per module by draw_module_variation().
  pot.finish();

  DataTable current = root.table("current_sense");
  p.current_sense.resolution_A = current.number("resolution_A", 1e-5, 0.1);
  p.current_sense.noise_rms_A = current.number("noise_rms_A", 0.0, 1.0);
  current.finish();

  DataTable bridge = root.table("bridge");
  p.bridge.supply_voltage_V = bridge.number("supply_voltage_V", 1.0, 48.0);
  p.bridge.pwm_min = bridge.integer("pwm_min", -32768, 0);
  p.bridge.pwm_max = bridge.integer("pwm_max", 1, 32767);
  p.bridge.pwm_full_scale = bridge.integer("pwm_full_scale", 1, 32768);
  if (p.bridge.pwm_max > p.bridge.pwm_full_scale || -p.bridge.pwm_min > p.bridge.pwm_full_scale) {
    throw DataError(fmt::format("{}'bridge.pwm_full_scale' = {} must be >= |pwm_min| and pwm_max",
                                bridge.where("pwm_full_scale"), p.bridge.pwm_full_scale));
  }
  bridge.finish();

  DataTable controller = root.table("controller");
  p.controller.tick_rate_Hz = controller.number("tick_rate_Hz", 10.0, 100000.0);
  controller.finish();

  DataTable mech = root.table("mechanics");
  p.mechanics.mass_kg = mech.number("mass_kg", 0.01, 10.0);
  p.mechanics.male_connector_mass_kg = mech.number("male_connector_mass_kg", 0.0, 1.0);
  p.mechanics.max_torque_Nm = mech.number("max_torque_Nm", 0.01, 100.0);
  p.mechanics.torque_margin = mech.number("torque_margin", 0.0, 0.9);
  p.mechanics.height_m = mech.number("height_m", 0.01, 1.0);
  p.mechanics.width_m = mech.number("width_m", 0.01, 1.0);
  p.mechanics.centre_of_gravity_height_m = mech.number("centre_of_gravity_height_m", 0.0, 1.0);
  p.mechanics.connector_spacing_m = mech.number("connector_spacing_m", 0.01, 1.0);
  p.mechanics.range_rad = mech.number("range_rad", 0.1, 3.1416);
  mech.finish();

  DataTable variation = root.table("variation");
  p.variation.friction_relative_sd = variation.number("friction_relative_sd", 0.0, 1.0);
  p.variation.backlash_relative_sd = variation.number("backlash_relative_sd", 0.0, 1.0);
  p.variation.mesh_efficiency_sd = variation.number("mesh_efficiency_sd", 0.0, 0.3);
  p.variation.pot_offset_sd_rad = variation.number("pot_offset_sd_rad", 0.0, 0.5);
  p.variation.backlash_eccentricity_min = variation.number("backlash_eccentricity_min", 0.0, 0.9);
  p.variation.backlash_eccentricity_max = variation.number("backlash_eccentricity_max", 0.0, 0.9);
  if (p.variation.backlash_eccentricity_max < p.variation.backlash_eccentricity_min) {
    throw DataError(fmt::format(
        "{}'variation.backlash_eccentricity_max' = {} must be >= variation.backlash_eccentricity_min = {}",
        variation.where("backlash_eccentricity_max"), p.variation.backlash_eccentricity_max,
        p.variation.backlash_eccentricity_min));
  }
  variation.finish();

  root.finish();
  return p;
}

ModuleParameters nominal_module_parameters() {
  return load_module_parameters(data_directory() / "module.toml");
}

}  // namespace dofbox
