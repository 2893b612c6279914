#pragma once
// Ctrl-C and SIGTERM during a measurement: the handler only raises a flag; the
// program's loop sees it at its next check, turns every motor off and keeps what it
// measured (the result writer marks the run "interrupted").
#include "dofbox/base/errors.hpp"

namespace dofbox {

/// Thrown by check_interrupt() once SIGINT or SIGTERM arrived.
class Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted (Ctrl-C / SIGTERM): motors stopped, data kept") {}
};

/// Installs the SIGINT / SIGTERM handlers (idempotent). Blocking reads (a prompt)
/// return early with EINTR instead of being restarted.
void install_interrupt_handlers();
/// Whether a signal arrived.
bool interrupt_requested();
/// What arrived, for a result's status reason: "Ctrl-C (SIGINT)", "SIGTERM", or
/// "interrupt requested" (request_interrupt()); "" when nothing did.
const char* interrupt_reason();
/// Throws Interrupted when a signal arrived.
void check_interrupt();
/// Clears the flag (tests).
void clear_interrupt();
/// Raises the flag as a signal would (tests, fatal paths).
void request_interrupt();

}  // namespace dofbox
