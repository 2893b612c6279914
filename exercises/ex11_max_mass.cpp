// Exercise 11 (handout 5.5.3.1): the heaviest load the robot can push. A payload rests
// in front of the robot's head; the robot walks forwards (the gait streamed over the
// bus) for a few gait periods; the mass is increased until the payload is no longer
// pushed steadily (mean speed over whole periods below --min-speed), then bisected.
// The result is set beside two bounds predicted from the robot's data (traction, and the
// module's torque rating at the pushing lever) and the binding one is named; at a bench
// (--port) the student places each mass and types how far it was pushed
// (dofbox/protocols/max_mass_sweep.hpp).
#include "dofbox/lab/cli_checks.hpp"
#include "dofbox/lab/exercise.hpp"
#include "dofbox/protocols/max_mass_sweep.hpp"

using namespace dofbox;

int main(int argc, char** argv) {
  ExerciseCli cli("ex11_max_mass", "Exercise 11: maximum mass the robot can push", ExerciseBench::robot);
  MaxMassProtocol protocol;
  cli.app().add_option("--min-speed", protocol.min_speed_m_s,
                       "mean payload speed over whole gait periods that counts as moved [m/s]")
      ->check(in_range(0.001, 0.05, "m/s"));
  cli.app()
      .add_option("--payload-friction", protocol.payload_friction, "sliding friction of the payload (simulation)")
      ->check(in_range(0.05, 2.0));
  return run_exercise(cli, argc, argv, [&](Exercise& exercise) {
    MaxMassProtocol p = MaxMassProtocol::handout(exercise.quick(), exercise.gait().period_s);
    p.min_speed_m_s = protocol.min_speed_m_s;
    p.payload_friction = protocol.payload_friction;
    run_max_mass_sweep(exercise, p);
  });
}
