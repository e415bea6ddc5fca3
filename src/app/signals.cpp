#include "signals.hpp"

#include <csignal>

namespace vipro::app {

namespace {
// a signal is process-wide by nature; this flag is the only state the handler touches
volatile std::sig_atomic_t stop_requested = 0;
extern "C" void on_stop_signal(int) { stop_requested = 1; }
}  // namespace

void install_signal_handlers() { std::signal(SIGXFSZ, SIG_IGN); }

void catch_stop_signals() {
  stop_requested = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

bool interrupted() { return stop_requested != 0; }

}  // namespace vipro::app
