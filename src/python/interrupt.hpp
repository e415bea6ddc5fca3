#pragma once
// Internal: what a run from Python checks every so many steps, with the GIL taken for a moment:
// Ctrl-C (a pending KeyboardInterrupt stops the run by the exception the engine unwinds with, so
// outputs are left as `vipro run` leaves them), and the caller's progress callback. Every step,
// without the GIL, whether the interpreter is exiting (engine_calls.hpp).

#include <atomic>
#include <stdexcept>

#include "bindings.hpp"
#include "engine_calls.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::python {

// A flag another thread raises to stop runs (vipro.sweep on Ctrl-C): the runs check it every step
// without the GIL and stop by an exception, as an interrupted `vipro run` does.
class StopToken {
 public:
  void stop() { stopped_.store(true, std::memory_order_relaxed); }
  bool stopped() const { return stopped_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> stopped_{false};
};

struct Stopped : std::runtime_error {
  Stopped() : std::runtime_error("the run was stopped") {}
  explicit Stopped(const char* why) : std::runtime_error(why) {}
};

inline void stop_if_exiting() {
  if (engines_stopping()) throw Stopped("the run was stopped: the interpreter is exiting");
}

class StopCheck final : public sim::StepObserver {
 public:
  explicit StopCheck(const StopToken& token) : token_(token) {}
  void on_step(const sim::StepView&) override {
    if (token_.stopped()) throw Stopped();
    stop_if_exiting();
  }

 private:
  const StopToken& token_;
};

class PythonChecks final : public sim::StepObserver {
 public:
  // progress: None, or called as progress(k, steps)
  PythonChecks(py::object progress, std::int64_t steps) : progress_(std::move(progress)), steps_(steps) {}
  ~PythonChecks() override {
    py::gil_scoped_acquire gil;
    progress_ = py::object();
  }
  void on_step(const sim::StepView& view) override {
    stop_if_exiting();
    const std::int64_t k = view.consensus.step();
    if (k % 256 != 0 && k != steps_) return;  // a few hundred GIL round trips for a 10^5-step run
    // a Ctrl-C the call's own stop check took (while a frame waited for ffmpeg, call_stop.hpp)
    if (stop::requested()) throw Stopped();
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress_.is_none()) progress_(k, steps_);
  }

 private:
  py::object progress_;
  std::int64_t steps_;
};

}  // namespace vipro::python
