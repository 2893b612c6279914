#pragma once
// Who performs the fixture actions of an exercise and types what was measured by
// hand. At a real bench a person does, following the printed instructions and
// answering at a prompt (PersonOperator). On the simulated bench the simulated
// operator does, acting on the simulated modules and measuring with a ruler's
// resolution (SimulatedOperator). Exercises call the same methods either way.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

#include "dofbox/module/module_load.hpp"

namespace dofbox {

/// Reading a ruler (or the bar's graduation, to place the mass of exercise 1), the
/// same model at the bench and on the simulated bench:
///  * quantisation: 1 mm graduations read to the half: the reading is the nearest
///    multiple of the resolution (0.5 mm), a uniform error of +/- resolution/2,
///    sd resolution / sqrt(12) = 0.144 mm;
///  * parallax: the eye is not straight above the scale. Assumption: the rod end (or
///    the mass's index) sits ~3 mm above the graduated face and the line of sight
///    leans by N(0, 5.7 deg) (the head moving ~35 mm at 350 mm): 3 mm tan(5.7 deg) =
///    0.3 mm sd, independent from one reading to the next.
/// One reading's standard uncertainty: sqrt(resolution^2 / 12 + parallax_sd^2), 0.33 mm.
inline constexpr double kRulerParallaxSd_m = 0.3e-3;
/// The standard uncertainty of one reading [m] of a ruler of `resolution_m`.
double ruler_reading_sd_m(double resolution_m, double parallax_sd_m = kRulerParallaxSd_m);

class BenchOperator {
 public:
  virtual ~BenchOperator() = default;

  /// Prints one step of the handout's protocol.
  virtual void instruct(const std::string& text) = 0;
  /// Waits until the operator says the step is done (Enter), unless told not to ask.
  virtual void wait_for_operator(const std::string& what) = 0;

  // Fixture actions on the module at `address`.
  /// Mount the balanced bar with its mass where it gives `amplitude_Nm` (handout 5.3.1):
  /// the mass is slid to the mark, as well as a ruler is read (ruler_reading_sd_m(), at
  /// the arm A / (m g); 0 N m: no mass).
  virtual void set_bar_load(std::uint8_t address, double amplitude_Nm) = 0;
  /// Pin an inertia on the output (handout 5.4.2: 5.52 g m^2).
  virtual void attach_inertia(std::uint8_t address, double inertia_kg_m2) = 0;
  /// Place the obstacle under the bar near `angle_rad` (handout 5.3.3). The true
  /// angle is unknown to the program, as at the bench.
  virtual void place_obstacle(std::uint8_t address, double angle_rad) = 0;
  virtual void remove_obstacle(std::uint8_t address) = 0;
  /// Push the rod end with about `force_N` (positive towards +theta), or release (0).
  virtual void push_rod_end(std::uint8_t address, double force_N) = 0;
  /// Position of the rod end along its arc, read on a ruler [m] (handout 5.3.2).
  virtual double measure_rod_end_m(std::uint8_t address) = 0;
  /// Resolution of the ruler measure_rod_end_m() reads [m]: what a reading's
  /// quantisation contributes to a result's uncertainty.
  virtual double ruler_resolution_m() const = 0;
  /// Standard uncertainty of one ruler reading [m] (quantisation and parallax, see
  /// ruler_reading_sd_m()); also how well the mass of exercise 1 is placed on its mark.
  double ruler_reading_sd_m() const { return dofbox::ruler_reading_sd_m(ruler_resolution_m()); }
  /// A number the operator measured by other means (tape, stopwatch) in `unit`.
  virtual double ask_number(const std::string& question, const std::string& unit) = 0;
};

/// A person at the bench: instructions on `out`, answers typed on `in`.
class PersonOperator final : public BenchOperator {
 public:
  /// `assume_yes`: do not wait for Enter after instructions (answers are still read).
  PersonOperator(std::istream& in, std::ostream& out, bool assume_yes);

  void instruct(const std::string& text) override;
  void wait_for_operator(const std::string& what) override;
  void set_bar_load(std::uint8_t address, double amplitude_Nm) override;
  void attach_inertia(std::uint8_t address, double inertia_kg_m2) override;
  void place_obstacle(std::uint8_t address, double angle_rad) override;
  void remove_obstacle(std::uint8_t address) override;
  void push_rod_end(std::uint8_t address, double force_N) override;
  double measure_rod_end_m(std::uint8_t address) override;
  double ruler_resolution_m() const override { return ruler_resolution_m_; }
  /// The ruler at the bench: 1 mm graduations read to the half (0.5 mm), unless the
  /// program was told otherwise.
  void set_ruler_resolution_m(double resolution_m) { ruler_resolution_m_ = resolution_m; }
  /// Re-asks on unparsable input; throws Error at end of input ("end of input while
  /// asking for ...": the data so far is kept by the caller's result writer).
  double ask_number(const std::string& question, const std::string& unit) override;

  /// While a prompt waits for the person, `tick` runs every `period_s` on a thread of
  /// its own (lab/keep_alive.hpp: it refreshes the module watchdogs of enabled motors).
  /// An error of a tick is thrown when the prompt returns.
  void set_keep_alive(std::function<void()> tick, double period_s);

 private:
  /// One line of input, the keep-alive running meanwhile; false at end of input.
  bool read_line(std::string& line);

  std::function<void()> keep_alive_;
  double keep_alive_period_s_{0.1};
  std::istream& in_;
  std::ostream& out_;
  bool assume_yes_;
  double ruler_resolution_m_{0.5e-3};
};

}  // namespace dofbox
