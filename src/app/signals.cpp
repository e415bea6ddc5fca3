#include "signals.hpp"

#include <unistd.h>

#include <csignal>

#include "vipro/core/stop.hpp"

namespace vipro::app {

namespace {
// a signal is process-wide by nature; this flag is the only state the handler touches
volatile std::sig_atomic_t stop_requested = 0;
extern "C" void on_stop_signal(int) { stop_requested = 1; }
extern "C" void exit_at_once(int) {
  static const char message[] = "interrupted\n";
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, message, sizeof message - 1);  // async-signal-safe
  ::_exit(130);
}
}  // namespace

void install_signal_handlers() { std::signal(SIGXFSZ, SIG_IGN); }

// the flag is never cleared: a signal that came while check or analyze ended at once on one is
// impossible (they would have exited), and one before main's own call must not be forgotten
void catch_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  stop::install(&interrupted);  // the libraries' long work (a random graph, the ffmpeg pipe) asks it too
}

bool interrupted() { return stop_requested != 0; }

void exit_on_stop_signals() {
  std::signal(SIGINT, exit_at_once);
  std::signal(SIGTERM, exit_at_once);
  // a signal caught as a flag before the handlers changed (while the command line was parsed) ends
  // the command now, as one a moment later would; asked after both are in place, so none is lost
  if (stop_requested != 0) exit_at_once(SIGINT);
}

}  // namespace vipro::app
