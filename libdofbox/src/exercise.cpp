#include "dofbox/exercise.hpp"

#include <unistd.h>

#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "dofbox/errors.hpp"
#include "dofbox/interrupt.hpp"

namespace dofbox {

ExerciseCli::ExerciseCli(std::string name, std::string title)
    : name_(std::move(name)), title_(std::move(title)), app_(title_, name_) {
  app_.add_option("--port", options_.port,
                  "serial port of the I2C-RS232 translator (/dev/ttyUSB0, COM3); none = the simulated bench");
  app_.add_option("--out", options_.out, "results folder (default: <repo>/results)");
  app_.add_option("--seed", options_.seed, "seed of the simulated bench (one per kit)");
  app_.add_flag("--yes,-y", options_.yes, "do not wait for Enter after each instruction");
  app_.add_flag("--quick", options_.quick, "fewer measurement points (CI)");
  app_.add_option("--address", options_.address, "I2C address of the module under test (default: the first found)");
  app_.add_option("--dialect", options_.dialect, "translator dialect: checked (default) or devantech")
      ->check(CLI::IsMember({"checked", "devantech"}));
}

std::optional<int> ExerciseCli::parse(int argc, char** argv) {
  command_line.assign(argv, argv + argc);
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app_.exit(e);
  }
  return std::nullopt;
}

namespace {

std::uint8_t parse_address(const std::string& text) {
  try {
    std::size_t used = 0;
    const unsigned long value = std::stoul(text, &used, 0);
    if (used == text.size() && value >= 0x08 && value <= 0x77) return static_cast<std::uint8_t>(value);
  } catch (const std::exception&) {
  }
  throw RangeError(fmt::format("--address '{}' is not an I2C address in 0x08..0x77", text));
}

}  // namespace

Exercise::Exercise(const ExerciseCli& cli, std::ostream& out, std::istream& in)
    : name_(cli.name()),
      title_(cli.title()),
      options_(const_cast<ExerciseCli&>(cli).options()),
      command_line_(cli.command_line),
      out_(out),
      tty_(::isatty(STDOUT_FILENO) != 0) {
  BenchOptions bench_options;
  bench_options.port = options_.port;
  bench_options.seed = options_.seed;
  bench_options.dialect = options_.dialect;
  bench_ = std::make_unique<BenchConnection>(bench_options);
  if (bench_->simulated()) {
    operator_ = std::make_unique<SimulatedOperator>(*bench_->simulated_bench(), &out_, options_.seed + 1000);
  } else {
    operator_ = std::make_unique<PersonOperator>(in, out_, options_.yes);
  }
  fmt::print(out_, "{}\n", title_);
  fmt::print(out_, "bench: {} (port {})\n", bench_->bench_name(), bench_->port());
  modules_ = bus().scan();
  if (modules_.empty()) {
    throw Error(fmt::format("{}: no DOF BOX module answered; check power, the I2C cable and the translator",
                            bench_->port()));
  }
  if (options_.address.empty()) {
    module_ = modules_.front();
  } else {
    module_ = parse_address(options_.address);
    if (std::find(modules_.begin(), modules_.end(), module_) == modules_.end()) {
      throw Error(fmt::format("--address 0x{:02X}: no module answers there (found {})", module_,
                              fmt::join(modules_, ", ")));
    }
  }
  fmt::print(out_, "modules found: {}; under test: 0x{:02X}\n", modules_.size(), module_);
}

Exercise::~Exercise() { stop_motors(); }

void Exercise::step(const std::string& text) {
  ++step_;
  fmt::print(out_, "\nStep {}: {}\n", step_, text);
  out_.flush();
}

void Exercise::progress(std::size_t done, std::size_t total, const std::string& label) {
  if (!tty_ || total == 0) return;
  const int width = 30;
  const int filled = static_cast<int>(std::lround(width * static_cast<double>(done) / static_cast<double>(total)));
  fmt::print(out_, "\r  [{}{}] {}/{} {}", std::string(static_cast<std::size_t>(filled), '#'),
             std::string(static_cast<std::size_t>(width - filled), ' '), done, total, label);
  if (done == total) fmt::print(out_, "\n");
  out_.flush();
}

ResultWriter& Exercise::open_results(std::vector<CsvColumn> columns, ParameterSet parameters) {
  if (writer_) throw Error("open_results called twice");
  const std::filesystem::path root = options_.out.empty() ? ResultFolder::default_root() : options_.out;
  folder_ = std::make_unique<ResultFolder>(root, name_, bench_->simulated());
  Provenance provenance;
  provenance.bench = bench_->bench_name();
  if (bench_->simulated()) provenance.seed = options_.seed;
  provenance.command_line = command_line_;
  parameters.emplace("module_address", static_cast<double>(module_));
  writer_ = std::make_unique<ResultWriter>(*folder_, std::move(columns), std::move(parameters), provenance);
  fmt::print(out_, "results: {}\n", folder_->directory().string());
  return *writer_;
}

ResultWriter& Exercise::results() {
  if (!writer_) throw Error("results() before open_results()");
  return *writer_;
}

void Exercise::wait(double duration_s) {
  // A long wait is cut into slices with a bus read between them: it keeps the module
  // watchdog fed (armed so that a crashed program stops the motor) and lets Ctrl-C
  // be seen promptly. Short waits (sampling periods) cost no transaction.
  constexpr double keep_alive_period_s = 0.05;
  double left = duration_s;
  while (left > 0.0) {
    check_interrupt();
    const double slice = std::min(left, keep_alive_period_s);
    clock().sleep_for(slice);
    left -= slice;
    if (left > 0.0) bus().get_raw(module_, "status");
  }
  check_interrupt();
}

void Exercise::stop_motors() noexcept {
  if (!bench_) return;
  const std::size_t failed = bus().stop_all(modules_);
  if (failed > 0) {
    std::cerr << fmt::format("WARNING: {} module(s) did not confirm motor off: switch the power off\n", failed);
  }
}

int run_exercise(ExerciseCli& cli, int argc, char** argv, const std::function<void(Exercise&)>& body) {
  if (auto code = cli.parse(argc, argv)) return *code;
  install_interrupt_handlers();
  std::unique_ptr<Exercise> exercise;
  try {
    exercise = std::make_unique<Exercise>(cli, std::cout, std::cin);
    body(*exercise);
    exercise->stop_motors();
    if (exercise->folder().directory().empty()) return 0;
    fmt::print("\ndone: results in {}\n", exercise->folder().directory().string());
    return 0;
  } catch (const Interrupted& e) {
    if (exercise) exercise->stop_motors();
    std::cerr << "\n" << e.what() << "\n";
    return 130;
  } catch (const std::exception& e) {
    if (exercise) exercise->stop_motors();
    std::cerr << "\n" << cli.name() << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace dofbox
