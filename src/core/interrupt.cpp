#include "core/interrupt.h"

#include <csignal>
#include <cstdlib>

namespace speechface {

namespace {
volatile std::sig_atomic_t g_requested = 0;

extern "C" void on_signal(int sig) {
  if (g_requested) std::_Exit(128 + sig);  // asked twice: the user means it
  g_requested = sig;
}
}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupt_requested() { return g_requested != 0; }

int interrupt_signal() { return static_cast<int>(g_requested); }

}  // namespace speechface
