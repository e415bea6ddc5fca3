// The signal windows of check and analyze (src/app/signals.cpp): a SIGINT caught as a flag before
// they switch to ending at once is not lost. Each case runs in a forked child (a signal and an
// _exit are process-wide), which reports by its exit status.
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <catch2/catch.hpp>

#include "signals.hpp"

namespace {

// the exit status of a child that runs body and then _exit(0)s
template <class Body>
int status_of_child(Body body) {
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  return WEXITSTATUS(status);
}

}  // namespace

TEST_CASE("signals: a SIGINT before check or analyze switch to exit at once ends them with 130") {
  CHECK(status_of_child([] {
          vipro::app::catch_stop_signals();  // main's
          std::raise(SIGINT);                // while the command line is parsed
          vipro::app::exit_on_stop_signals();  // the command's: must not forget it
        }) == 130);
}

TEST_CASE("signals: catching again keeps a signal that came before") {
  CHECK(status_of_child([] {
          vipro::app::catch_stop_signals();
          std::raise(SIGTERM);
          vipro::app::catch_stop_signals();  // analyze's map, check's figures
          ::_exit(vipro::app::interrupted() ? 7 : 0);
        }) == 7);
}

TEST_CASE("signals: without a signal exit_on_stop_signals returns, and a later one ends with 130") {
  CHECK(status_of_child([] {
          vipro::app::catch_stop_signals();
          vipro::app::exit_on_stop_signals();
        }) == 0);
  CHECK(status_of_child([] {
          vipro::app::catch_stop_signals();
          vipro::app::exit_on_stop_signals();
          std::raise(SIGINT);
          ::_exit(3);
        }) == 130);
}
