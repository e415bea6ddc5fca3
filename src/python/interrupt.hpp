#pragma once
// Internal: what a run from Python checks every so many steps, with the GIL taken for a moment:
// Ctrl-C (a pending KeyboardInterrupt stops the run by the exception the engine unwinds with, so
// outputs are left as `vipro run` leaves them), and the caller's progress callback.

#include "bindings.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::python {

class PythonChecks final : public sim::StepObserver {
 public:
  // progress: None, or called as progress(k, steps)
  PythonChecks(py::object progress, std::int64_t steps) : progress_(std::move(progress)), steps_(steps) {}
  ~PythonChecks() override {
    py::gil_scoped_acquire gil;
    progress_ = py::object();
  }
  void on_step(const sim::StepView& view) override {
    const std::int64_t k = view.consensus.step();
    if (k % 256 != 0 && k != steps_) return;  // a few hundred GIL round trips for a 10^5-step run
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress_.is_none()) progress_(k, steps_);
  }

 private:
  py::object progress_;
  std::int64_t steps_;
};

}  // namespace vipro::python
