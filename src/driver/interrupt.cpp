#include "src/driver/interrupt.hpp"

#include <csignal>

namespace ignis {
namespace {

volatile std::sig_atomic_t received = 0;

extern "C" void on_run_signal(int s) {
  received = s;
  struct sigaction fallback{};  // sigaction is async-signal-safe
  fallback.sa_handler = SIG_DFL;
  sigaction(SIGINT, &fallback, nullptr);
  sigaction(SIGTERM, &fallback, nullptr);
}

}  // namespace

void install_stop_handlers() {
  struct sigaction action{};
  action.sa_handler = on_run_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int stop_signal() { return received; }
void request_stop(int signal) { received = signal; }
void clear_stop() { received = 0; }

}  // namespace ignis
