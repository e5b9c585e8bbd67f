#include "sil/common/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace antsm::sil {

namespace {

// Lock-free, hence async-signal-safe to store from the handler (C++17 [support.signal]).
// NOLINTNEXTLINE(cppcoreguidelines-avoid-non-const-global-variables): a handler's only channel
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

void set_handler(int signal, void (*handler)(int)) {
  struct sigaction action {};
  action.sa_handler = handler;  // NOLINT(cppcoreguidelines-pro-type-union-access): POSIX API
  sigemptyset(&action.sa_mask);
  // SA_RESTART: the threads' blocking reads and writes go on; the loops poll the record.
  action.sa_flags = SA_RESTART;
  ::sigaction(signal, &action, nullptr);
}

extern "C" void on_interrupt(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal);
  // sigaction is async-signal-safe (POSIX); the next SIGINT or SIGTERM ends the process.
  set_handler(SIGINT, SIG_DFL);
  set_handler(SIGTERM, SIG_DFL);
}

}  // namespace

Interrupted::Interrupted(int signal, const std::string& what)
    : std::runtime_error(what), signal_(signal) {}

void install_interrupt_handlers() {
  set_handler(SIGINT, on_interrupt);
  set_handler(SIGTERM, on_interrupt);
}

int interrupt_signal() {
  return g_signal.load();
}

bool interrupt_requested() {
  return interrupt_signal() != 0;
}

void throw_if_interrupted() {
  if (const int s = interrupt_signal(); s != 0) {
    throw Interrupted(s, "interrupted by " + signal_name(s));
  }
}

void request_interrupt(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal);
}

void clear_interrupt() {
  g_signal.store(0);
}

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "signal " + std::to_string(signal);
  }
}

}  // namespace antsm::sil
