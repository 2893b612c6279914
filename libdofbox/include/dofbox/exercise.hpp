#pragma once
// What every exercise program shares: its command line (--port, --out, --seed,
// --yes, --quick, --address), opening the bench (real or simulated), the operator
// (a person or the simulated one), numbered instructions, a progress bar, the result
// folder, and the safe ending: on Ctrl-C or an error every motor is turned off and
// what was measured is kept (status "interrupted").
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dofbox/bench_connection.hpp"
#include "dofbox/bench_operator.hpp"
#include "dofbox/result_folder.hpp"
#include "dofbox/result_writer.hpp"

namespace dofbox {

struct ExerciseOptions {
  std::string port;                 // empty: the simulated bench
  std::filesystem::path out;        // results root; empty: <repo>/results
  std::uint64_t seed{1};
  bool yes{false};                  // no "press Enter" prompts
  bool quick{false};                // fewer points (CI)
  std::string address;              // module under test ("0x10"); empty: the first found
  std::string dialect{"checked"};
};

/// The command line of an exercise; add the exercise's own options to app().
class ExerciseCli {
 public:
  ExerciseCli(std::string name, std::string title);
  CLI::App& app() { return app_; }
  ExerciseOptions& options() { return options_; }
  const std::string& name() const { return name_; }
  const std::string& title() const { return title_; }
  std::vector<std::string> command_line;  // filled by parse()
  /// Parses argv; returns an exit code to return now (help, bad option) or nullopt.
  std::optional<int> parse(int argc, char** argv);

 private:
  std::string name_;
  std::string title_;
  CLI::App app_;
  ExerciseOptions options_;
};

class Exercise {
 public:
  /// Opens the bench and finds the module under test. Throws on failure.
  Exercise(const ExerciseCli& cli, std::ostream& out, std::istream& in);
  ~Exercise();

  BenchConnection& bench() { return *bench_; }
  ModuleBus& bus() { return bench_->bus(); }
  Clock& clock() { return bench_->clock(); }
  BenchOperator& bench_operator() { return *operator_; }
  /// I2C address of the module under test.
  std::uint8_t module() const { return module_; }
  const ExerciseOptions& options() const { return options_; }
  bool quick() const { return options_.quick; }
  std::ostream& out() { return out_; }

  /// Prints "Step n: text" (the handout's protocol, numbered).
  void step(const std::string& text);
  /// Draws a progress bar on a terminal (nothing when output is not a terminal).
  void progress(std::size_t done, std::size_t total, const std::string& label);

  /// Opens the result folder and data.csv. Call once.
  ResultWriter& open_results(std::vector<CsvColumn> columns, ParameterSet parameters);
  ResultWriter& results();
  const ResultFolder& folder() const { return *folder_; }

  /// Waits `duration_s` on the bench's clock (simulated time on the simulated bench),
  /// checking for Ctrl-C; reads the module under test every 50 ms meanwhile so that
  /// its watchdog does not stop the motor during a long wait.
  void wait(double duration_s);
  /// The simulated bench, or nullptr at a real bench.
  SimulatedBench* simulated() { return bench_->simulated_bench(); }

  /// Turns every motor of the kit off (best effort).
  void stop_motors() noexcept;

 private:
  std::string name_;
  std::string title_;
  ExerciseOptions options_;
  std::vector<std::string> command_line_;
  std::ostream& out_;
  std::unique_ptr<BenchConnection> bench_;
  std::unique_ptr<BenchOperator> operator_;
  std::vector<std::uint8_t> modules_;
  std::uint8_t module_{};
  int step_{0};
  std::unique_ptr<ResultFolder> folder_;
  std::unique_ptr<ResultWriter> writer_;
  bool tty_{false};
};

/// Parses, opens the exercise and runs `body`; turns the motors off however it ends.
/// Exit codes: 0 done, 1 error (message on stderr), 2 bad command line, 130 Ctrl-C.
int run_exercise(ExerciseCli& cli, int argc, char** argv, const std::function<void(Exercise&)>& body);

}  // namespace dofbox
