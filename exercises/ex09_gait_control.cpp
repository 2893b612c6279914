// Exercise 9 (handout 5.5.1.4): control the robot over the bus. Streams the gait's
// setpoints to every module at the rate the bus allows (dofbox/lab/gait_streaming.hpp:
// every setpoint write and position read of a cycle in one batch), forwards, backwards
// or stopped. Non-interactive: --plan forward:N,backward:M,stop:S (N, M periods; S
// seconds). Interactive (no --plan): type f (forwards), b (backwards), s (stop), q (quit)
// + Enter. Ctrl-C turns every motor off. Against hardware with --port; without, the
// simulated robot (RobotBench behind a pseudo-terminal, simulated time) - the same road.
#include <iostream>
#include <string>

#include "dofbox/base/errors.hpp"
#include "dofbox/lab/exercise.hpp"
#include "dofbox/lab/gait_streaming.hpp"
#include "dofbox/protocols/gait_control.hpp"

using namespace dofbox;

int main(int argc, char** argv) {
  ExerciseCli cli("ex09_gait_control", "Exercise 9: gait control over the bus (forwards / backwards / stop)",
                  ExerciseBench::robot);
  std::string plan;
  cli.app()
      .add_option("--plan,--run", plan,
                  "non-interactive plan, e.g. forward:2,backward:2,stop:1 (periods; stop in s); --run is its old name")
      ->check([](const std::string& text) {  // a bad plan is a usage error (exit 2)
        try {
          parse_gait_plan(text, 1.0);
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      });
  return run_exercise(cli, argc, argv, [&](Exercise& exercise) { run_gait_control(exercise, plan, std::cin); });
}
