#include "broadcasts.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace vipro::core::detail {

Broadcasts::Broadcasts(std::int32_t agents, std::int32_t positions, std::int32_t rows, std::int32_t depth,
                       std::span<const double> x0, std::vector<std::int64_t> out_links)
    : sent_(agents, rows, depth, false, x0),
      positions_(positions),
      last_(x0.begin(), x0.end()),
      last_step_(static_cast<std::size_t>(agents), 0),
      now_(static_cast<std::size_t>(agents), 1),
      out_links_(std::move(out_links)) {}

void Broadcasts::decide(const ProtocolDef& p, const History& states, std::int64_t k) {
  if (k == decided_) return;
  decided_ = k;
  const std::int32_t n = states.agents(), dims = states.dimensions();
  if (k == 0) {  // everyone broadcasts x(0), which the history already holds
    broadcasts_ += n;
    for (std::int64_t l : out_links_) messages_ += l;
    return;
  }
  const double* x = states.row(k);
  const double limit = p.event_threshold(k);
  for (std::int32_t i = 0; i < n; ++i) {
    double moved = 0.0;
    for (std::int32_t c = 0; c < positions_; ++c)
      moved = std::max(moved, std::fabs(x[c * states.stride() + i] - last_[static_cast<std::size_t>(c) * n + i]));
    const auto u = static_cast<std::size_t>(i);
    now_[u] = moved > limit ? 1 : 0;
    if (!now_[u]) continue;
    for (std::int32_t c = 0; c < dims; ++c) last_[static_cast<std::size_t>(c) * n + i] = x[c * states.stride() + i];
    const std::int64_t gap = k - last_step_[u];
    ++broadcasts_, ++intervals_, interval_sum_ += gap, interval_max_ = std::max(interval_max_, gap);
    messages_ += out_links_[u];
    last_step_[u] = k;
  }
  double* row = sent_.next();  // x̂(k) over the slot of x̂(k - H - 1), which nothing reads any more
  for (std::int32_t c = 0; c < dims; ++c)
    std::copy(last_.begin() + static_cast<std::ptrdiff_t>(c) * n, last_.begin() + static_cast<std::ptrdiff_t>(c + 1) * n,
              row + c * sent_.stride());
  sent_.advance();
}

}  // namespace vipro::core::detail
