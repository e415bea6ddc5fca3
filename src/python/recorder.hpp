#pragma once
// Internal: what vipro.run hands back as numpy arrays, recorded as the run goes (the rows
// states.csv keeps: every output.every-th step and the last), into buffers sized once, so the
// engine runs with the GIL released and nothing Python is touched per step.

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "bindings.hpp"
#include "vipro/core/link_network.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::python {

// one message's fate (messages.csv's row), as a numpy structured array's element
struct MessageRow {
  std::int64_t sent, arrival;
  std::int32_t from, to;
  double value;
  bool used;
};

// Rows of doubles in one block taken once and never cleared (each element is written before numpy
// sees it), on 2 MiB pages where the kernel allows: a first touch of a 4 KiB page costs a fault, and
// faults were most of vipro.run's time on the ring of 10^5 (tools/bench/bench_python.py).
class Rows {
 public:
  Rows() = default;
  Rows(std::size_t rows, std::size_t row_size);
  double* row(std::size_t r) { return data_.get() + r * row_size_; }
  // hands the block to numpy (freed with the array), shaped (used rows, ...shape_rest)
  py::array_t<double> release(std::size_t used, std::vector<py::ssize_t> shape_rest);

 private:
  struct Free {
    void operator()(double* p) const { std::free(p); }
  };
  std::unique_ptr<double[], Free> data_;
  std::size_t row_size_ = 0;
};

class Recorder final : public sim::StepObserver, public core::MessageObserver {
 public:
  // record: every row states.csv keeps, or only the last step's (none when the run diverged): the
  // state history is then not copied
  Recorder(const scene::Model& model, bool trace, bool record);
  void on_step(const sim::StepView& view) override;
  core::MessageObserver* messages() override { return trace_ ? this : nullptr; }
  void on_message(const core::MessageEvent& e) override;

  std::int64_t rows() const { return rows_; }
  std::vector<std::int64_t> steps;
  std::vector<double> gain, disagreement;  // (rows,)
  Rows states, velocities;                 // (rows, N[, D])
  // the robots, one (rows, N) block per field: x, y, theta, v, omega, target_x, target_y
  static constexpr int robot_fields = 7;
  Rows robots[robot_fields];
  std::vector<MessageRow> messages_seen;

 private:
  std::int64_t every_, steps_;
  std::int32_t agents_, dims_;
  bool second_, physics_, trace_, record_;
  std::int64_t rows_ = 0;
};

}  // namespace vipro::python
