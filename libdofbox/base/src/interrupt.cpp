#include "dofbox/base/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace dofbox {
namespace {

volatile std::sig_atomic_t signalled = 0;

volatile std::sig_atomic_t signal_number = 0;

extern "C" void on_signal(int number) {
  signal_number = number;
  signalled = 1;
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocked prompt returns with EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool interrupt_requested() { return signalled != 0; }

const char* interrupt_reason() {
  if (signalled == 0) return "";
  if (signal_number == SIGINT) return "Ctrl-C (SIGINT)";
  if (signal_number == SIGTERM) return "SIGTERM";
  return "interrupt requested";
}

void check_interrupt() {
  if (interrupt_requested()) throw Interrupted();
}

void clear_interrupt() {
  signalled = 0;
  signal_number = 0;
}

void request_interrupt() { signalled = 1; }

}  // namespace dofbox
