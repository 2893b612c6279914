// Exercise 7 (handout 5.5.1.1): design a robot that moves forwards and backwards and
// can push an object with 1 N. Validates a design file (data/robots/*.toml) and reports
// its mass, centre of gravity, joint count, footprint, support polygon and the static
// torque each joint needs in a few poses against the module's ~1 N m
// (dofbox/protocols/robot_design_report.hpp). Writes the module box corners of every
// pose (data.csv, scripts/plot_ex07.py) and the MJCF of the design (robot.xml).
#include "dofbox/lab/exercise.hpp"
#include "dofbox/protocols/robot_design_report.hpp"

using namespace dofbox;

int main(int argc, char** argv) {
  ExerciseCli cli("ex07_robot_design", "Exercise 7: robot design (mass, centre of gravity, footprint, static torques)",
                  ExerciseBench::robot_model);
  cli.unlist("--no-video");  // photos, no video: accepted (scripts pass it to every robot program), not listed
  return run_exercise(cli, argc, argv, [](Exercise& exercise) { run_robot_design_report(exercise); });
}
