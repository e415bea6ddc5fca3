#include "recorder.hpp"

#include <new>
#include <stdexcept>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vipro::python {

Rows::Rows(std::size_t rows, std::size_t row_size) : row_size_(row_size) {
  constexpr std::size_t huge = std::size_t{2} << 20;
  const std::size_t bytes = std::max<std::size_t>(1, rows * row_size) * sizeof(double);
  const bool large = bytes >= 2 * huge;
  const std::size_t align = large ? huge : 64;
  data_.reset(static_cast<double*>(std::aligned_alloc(align, (bytes + align - 1) / align * align)));
  if (!data_) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (large) ::madvise(data_.get(), (bytes + align - 1) / align * align, MADV_HUGEPAGE);  // a hint
#endif
}

py::array_t<double> Rows::release(std::size_t used, std::vector<py::ssize_t> shape_rest) {
  double* p = data_.release();
  py::capsule free_it(p, [](void* q) { std::free(q); });
  shape_rest.insert(shape_rest.begin(), static_cast<py::ssize_t>(used));
  return py::array_t<double>(shape_rest, p, free_it);
}

Recorder::Recorder(const scene::Model& model, bool trace, bool record)
    : every_(model.output.every), steps_(model.steps), agents_(model.consensus.agents()),
      dims_(model.consensus.dimensions()), second_(model.consensus.order() == 2), physics_(model.physics.enabled),
      trace_(trace), record_(record) {
  const std::int64_t kept = record ? model.steps / every_ + 2 : 1;  // 0, every, 2 every, ..., and the last
  const auto n = static_cast<std::size_t>(agents_), d = static_cast<std::size_t>(dims_);
  const double per_row = static_cast<double>(n) * static_cast<double>(d) * (second_ ? 2 : 1) + (physics_ ? 7.0 * n : 0.0);
  const double gib_rows = static_cast<double>(kept) * per_row * sizeof(double) / static_cast<double>(1ull << 30);
  // the trace: at most one message per link and step (fewer when lost before sending or event-triggered)
  const double links = static_cast<double>(model.consensus.graph().edge_count());
  const double gib_trace =
      trace ? static_cast<double>(model.steps) * links * sizeof(MessageRow) / static_cast<double>(1ull << 30) : 0.0;
  if (gib_rows + gib_trace > model.memory_limit_gib)
    throw std::invalid_argument("the arrays of this run would take " + std::to_string(gib_rows + gib_trace) + " GiB (" +
                                std::to_string(gib_trace) + " of it the trace), above memory_limit_gib = " +
                                std::to_string(model.memory_limit_gib) + ": raise memory_limit_gib, keep fewer rows "
                                "(output.every) or only the last (record=False), or trace fewer steps");
  const auto rows = static_cast<std::size_t>(kept);
  steps.reserve(rows);
  gain.reserve(rows);
  disagreement.reserve(rows);
  states = Rows(rows, n * d);
  if (second_) velocities = Rows(rows, n * d);
  if (physics_)
    for (auto& field : robots) field = Rows(rows, n);
}

void Recorder::on_step(const sim::StepView& view) {
  const core::ConsensusState& s = view.consensus;
  const std::int64_t k = s.step();
  if (k != steps_ && (!record_ || k % every_ != 0)) return;  // not recording: the last row only
  const auto r = static_cast<std::size_t>(rows_);
  steps.push_back(k), gain.push_back(s.gain()), disagreement.push_back(s.disagreement());
  double* x = states.row(r);
  for (std::int32_t c = 0; c < dims_; ++c) {  // agent-major: row (N, D), as numpy's (K + 1, N, D)
    const auto xc = s.x(c);
    for (std::int32_t i = 0; i < agents_; ++i) x[i * dims_ + c] = xc[static_cast<std::size_t>(i)];
  }
  if (second_) {
    double* v = velocities.row(r);
    for (std::int32_t c = 0; c < dims_; ++c) {
      const auto vc = s.velocity(c);
      for (std::int32_t i = 0; i < agents_; ++i) v[i * dims_ + c] = vc[static_cast<std::size_t>(i)];
    }
  }
  if (physics_)
    for (std::size_t i = 0; i < view.robots.size(); ++i) {
      const physics::RobotSample& rs = view.robots[i];
      const double fields[robot_fields] = {rs.pose.x, rs.pose.y, rs.pose.theta, rs.v, rs.omega, rs.target.x, rs.target.y};
      for (int f = 0; f < robot_fields; ++f) robots[f].row(r)[i] = fields[f];
    }
  ++rows_;
}

void Recorder::on_message(const core::MessageEvent& e) {
  messages_seen.push_back({e.sent, e.arrival, e.from, e.to, e.value, e.used});
}

}  // namespace vipro::python
