// Exercise 9 (handout 5.5.1.4): control the robot over the bus. Streams the gait's
// setpoints to every module at the rate the bus allows (ModuleBus::cycle: every
// setpoint write and position read of a cycle in one batch), forwards, backwards or
// stopped. Non-interactive: --run forward:N,backward:M,stop:S (N, M periods; S seconds).
// Interactive (no --run): type f (forwards), b (backwards), s (stop), q (quit) + Enter
// between sequences of one period. Ctrl-C turns every motor off (interrupt.hpp,
// ModuleBus::stop_all). Against hardware with --port; without, the simulated robot
// (RobotBench behind a pseudo-terminal, simulated time).
#include <cmath>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "dofbox/bench_connection.hpp"
#include "dofbox/interrupt.hpp"
#include "dofbox/robot_bench.hpp"
#include "dofbox/robot_exercise.hpp"
#include "dofbox/robot_gait.hpp"

using namespace dofbox;

int main(int argc, char** argv) {
  RobotExerciseCli cli("ex09_gait_control", "Exercise 9: gait control over the bus (forwards / backwards / stop)");
  std::string run_plan;
  cli.app().add_option("--run", run_plan, "non-interactive plan, e.g. forward:2,backward:2,stop:1 (periods; stop in s)");
  std::unique_ptr<BenchConnection> bench;
  std::vector<std::uint8_t> addresses;
  return run_robot_exercise(
      cli, argc, argv,
      [&] {
        const RobotExerciseOptions& o = cli.options();
        const RobotDescription robot = load_robot_description(o.robot);
        const Gait gait = load_gait(o.gait, robot);
        BenchOptions bo;
        bo.port = o.port;
        bo.seed = o.seed;
        bo.robot = o.port.empty() ? o.robot.string() : std::string();
        bench = std::make_unique<BenchConnection>(bo);
        ModuleBus& bus = bench->bus();
        Clock& clock = bench->clock();
        for (const RobotModule& m : robot.modules) addresses.push_back(static_cast<std::uint8_t>(m.i2c_address));
        std::cout << fmt::format("bench: {} (port {}), robot {} ({} modules)\n", bench->bench_name(), bench->port(),
                                 robot.name, addresses.size());
        program_robot_gains(bus, addresses);
        // The plan. With --yes and no plan (the lab's regeneration) a default
        // demonstration runs instead of the keyboard.
        if (run_plan.empty() && o.yes) {
          run_plan = "forward:3,stop:0.5,backward:3";
          std::cout << "no --run plan with --yes: running " << run_plan << "\n";
        }
        std::vector<std::pair<std::string, double>> plan;
        std::stringstream ss(run_plan);
        for (std::string item; std::getline(ss, item, ',');) {
          const auto colon = item.find(':');
          if (colon == std::string::npos) throw Error(fmt::format("--run item '{}': expected name:count", item));
          const std::string what = item.substr(0, colon);
          if (what != "forward" && what != "backward" && what != "stop") throw Error(fmt::format("--run: unknown '{}'", what));
          plan.emplace_back(what, std::stod(item.substr(colon + 1)));
        }
        RobotResults results = open_robot_results(
            cli, bench->simulated(), {{"time", "s"}, {"command", ""}, {"cycle_rate", "Hz"}, {"true_x", "m"}},
            ParameterSet{{"gait", gait.name}, {"plan", run_plan}});
        const RegisterInfo* sp = bus.map().find("position_setpoint");
        const RegisterInfo* pos = bus.map().find("encoder_position");
        double gait_t = 0.0;
        double last = clock.now_s();
        std::size_t cycles = 0;
        auto true_x = [&] {
          double x = NAN;
          if (RobotBench* rb = bench->robot_bench())
            rb->with_world([&](RobotWorld& w, std::vector<ModuleJointDrive*>&) { x = w.centre_of_mass_m().x(); });
          return x;
        };
        const double x_start = true_x();
        auto run = [&](const std::string& what, double amount) {
          const double duration = what == "stop" ? amount : amount * gait.period_s;
          const GaitDirection dir = what == "backward" ? GaitDirection::backwards : GaitDirection::forwards;
          const double t_end = clock.now_s() + duration;
          const double t0 = clock.now_s();
          std::size_t n0 = cycles;
          while (clock.now_s() < t_end) {
            check_interrupt();
            const double now = clock.now_s();
            if (what != "stop") gait_t += now - last;
            last = now;
            const double blend = std::min(1.0, gait_t / gait.period_s);
            const auto a = gait.angles_rad(gait_t, dir);
            std::vector<CycleWrite> writes;
            std::vector<CycleRead> reads;
            for (std::size_t j = 0; j < addresses.size(); ++j) {
              writes.push_back({addresses[j], sp, sp->from_si(what == "stop" ? 0.0 : blend * a[j])});
              reads.push_back({addresses[j], pos});
            }
            if (what == "stop") writes.clear();
            bus.cycle(writes, reads);
            ++cycles;
          }
          const double rate = static_cast<double>(cycles - n0) / std::max(1e-9, clock.now_s() - t0);
          const double x = true_x();
          std::cout << fmt::format("{} {}: {:.0f} bus cycles/s{}\n", what, amount, rate,
                                   std::isnan(x) ? "" : fmt::format(", true x {:+.1f} mm", (x - x_start) * 1e3));
          results->append({clock.now_s(), what == "forward" ? 1.0 : what == "backward" ? -1.0 : 0.0, rate, x});
        };
        if (!plan.empty()) {
          for (const auto& [what, amount] : plan) run(what, amount);
        } else {
          std::cout << "f = forwards, b = backwards, s = stop, q = quit (then Enter)\n";
          for (std::string line; std::getline(std::cin, line);) {
            if (line == "q") break;
            if (line == "f") run("forward", 1.0);
            else if (line == "b") run("backward", 1.0);
            else if (line == "s") run("stop", 0.5);
          }
        }
        results->set_result("displacement", true_x() - x_start, "m");
        results->set_result("bus_cycles", static_cast<double>(cycles), "");
        results->finish(RunStatus::complete);
      },
      [&] {
        if (bench && !addresses.empty()) {
          const std::size_t failed = bench->bus().stop_all(addresses);
          if (failed > 0) std::cerr << fmt::format("WARNING: {} module(s) did not confirm motor off\n", failed);
        }
      });
}
