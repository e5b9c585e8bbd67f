// Stopping cleanly on SIGINT and SIGTERM (README, "The antsm tool"). The tool's main() installs
// the handlers; the handler only records the signal (an async-signal-safe atomic store) and
// restores the default handlers, so a second signal ends the process at once. The long
// loops poll the record: the simulation's progress callback and the batch runner between
// runs throw or stop, the plotter's wait kills the plotting process. Without the handlers
// (the Python module, the tests) nothing is ever recorded and every poll is a no-op.
#pragma once

#include <stdexcept>
#include <string>

namespace antsm::sil {

// Thrown where work stops for a signal; what() says what was kept.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& what);
  int signal_number() const { return signal_; }
  int exit_code() const { return 128 + signal_; }  // 130 for SIGINT, 143 for SIGTERM

 private:
  int signal_;
};

// SIGINT and SIGTERM record themselves (first signal only) and restore the default handlers.
void install_interrupt_handlers();
// The signal recorded, 0 when none.
int interrupt_signal();
bool interrupt_requested();
// Throws Interrupted ("interrupted by SIGINT") when a signal was recorded.
void throw_if_interrupted();
// What the handler records, for tests: as if signal had arrived (clear_interrupt() undoes it).
void request_interrupt(int signal);
void clear_interrupt();

// "SIGINT", "SIGTERM", else "signal N".
std::string signal_name(int signal);

}  // namespace antsm::sil
