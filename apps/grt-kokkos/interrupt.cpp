#include "apps/grt-kokkos/interrupt.hpp"

#include <csignal>

namespace grt {
namespace {

volatile std::sig_atomic_t pending_signal = 0;

extern "C" void on_interrupt(int signal) {
  if (pending_signal != 0) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  pending_signal = signal;
}

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

bool interrupt_requested() {
  return pending_signal != 0;
}
int interrupt_signal() {
  return pending_signal;
}

}  // namespace grt
