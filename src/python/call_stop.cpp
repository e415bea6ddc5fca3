#include "call_stop.hpp"

#include "vipro/core/stop.hpp"

namespace vipro::python {

namespace {

// the call this thread makes from Python, and the token of the call it works for (its own, or a
// sweep's when it is one of the pool's threads)
thread_local CallStop* calling = nullptr;
thread_local const StopToken* working_for = nullptr;

constexpr auto poll_interval = std::chrono::milliseconds(20);

bool stop_requested() {
  if (engines_stopping()) return true;
  if (working_for && working_for->stopped()) return true;
  return calling != nullptr && calling->poll();
}

}  // namespace

CallStop::CallStop(StopToken& token) : token_(token), outer_(calling) {
  calling = this;
  working_for_outer_ = working_for;
  working_for = &token_;
}

CallStop::~CallStop() {
  calling = outer_;
  working_for = working_for_outer_;
}

bool CallStop::check_signals() {
  if (interrupt_) return true;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {  // Python's handler raised (KeyboardInterrupt); kept for the caller
    interrupt_.emplace();
    token_.stop();
  }
  return interrupt_.has_value();
}

bool CallStop::poll() {
  if (interrupt_) return true;
  const auto now = std::chrono::steady_clock::now();  // when to look, never what a run computes
  if (now - last_check_ < poll_interval) return false;
  last_check_ = now;
  return check_signals();
}

void CallStop::raise_if_interrupted() {
  if (interrupt_) throw *interrupt_;
}

WorkingFor::WorkingFor(const StopToken& token) : outer_(working_for) { working_for = &token; }
WorkingFor::~WorkingFor() { working_for = outer_; }

void install_stop_check() { stop::install(&stop_requested); }

}  // namespace vipro::python
