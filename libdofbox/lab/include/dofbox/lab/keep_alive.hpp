#pragma once
// While the program waits on a person (a prompt, a blocking read of standard input) the
// motors it enabled hold their setpoints, and each module's watchdog (armed at a bench,
// bus/module_commands.hpp) would stop them: a KeepAlive refreshes the watchdogs from a
// thread of its own for as long as it lives. If the program dies (kill -9, a closed
// terminal) the refreshes stop with it and every motor goes off one watchdog time later.
//
// The tick uses the bus the program's own thread uses, so the owner must not touch that
// bus while a KeepAlive lives (it is blocked in the read); stop() joins the thread, after
// which the bus is the owner's again. SIGINT and SIGTERM are blocked in the thread, so
// Ctrl-C still interrupts the owner's read.
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace dofbox {

class KeepAlive {
 public:
  /// Calls `tick` every `period_s` from a new thread until stop(). A tick that throws
  /// ends the refreshes; stop() rethrows its exception.
  KeepAlive(std::function<void()> tick, double period_s);
  /// stop(), an error swallowed.
  ~KeepAlive();
  KeepAlive(const KeepAlive&) = delete;
  KeepAlive& operator=(const KeepAlive&) = delete;

  /// Ends the refreshes and joins the thread; rethrows the first error of a tick.
  /// Idempotent.
  void stop();
  /// Ticks done so far (tests).
  long ticks() const;

 private:
  void run();

  std::function<void()> tick_;
  double period_s_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_{false};
  long ticks_{0};
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace dofbox
