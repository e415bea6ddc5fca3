#pragma once
// Internal: event-triggered sending under the uniform delay (protocol_def.hpp). A second delay
// history holds x̂(k), what each agent last broadcast as of step k, so the law reads x̂(k - d)
// where it read x(k - d); the counters feed metrics.json's "trigger".

#include <cstdint>
#include <vector>

#include "vipro/core/history.hpp"
#include "vipro/core/protocol_def.hpp"

namespace vipro::core::detail {

class Broadcasts {
 public:
  // x0: coordinate-major (rows x N), every agent broadcasts it at step 0; the first `positions`
  // rows decide when to broadcast again (a second-order law's velocity rows go along with them).
  // out_links: the links each agent sends on (its broadcast is a message on each)
  Broadcasts(std::int32_t agents, std::int32_t positions, std::int32_t rows, std::int32_t depth,
             std::span<const double> x0, std::vector<std::int64_t> out_links);
  // step k's row of the states is complete: who broadcasts, and x̂(k) into the history
  void decide(const ProtocolDef& p, const History& states, std::int64_t k);
  const History& sent() const { return sent_; }
  std::int64_t broadcasts() const { return broadcasts_; }
  std::int64_t messages() const { return messages_; }
  std::int64_t intervals() const { return intervals_; }
  std::int64_t interval_sum() const { return interval_sum_; }
  std::int64_t interval_max() const { return interval_max_; }
  const std::vector<std::uint8_t>& now() const { return now_; }  // who broadcast at the last step decided

 private:
  History sent_;
  std::int32_t positions_ = 1;            // D
  std::vector<double> last_;              // x̂, coordinate-major                        (rows x N)
  std::vector<std::int64_t> last_step_;   // each agent's latest broadcast step          (N)
  std::vector<std::uint8_t> now_;         // (N)
  std::vector<std::int64_t> out_links_;   // (N)
  std::int64_t messages_ = 0;
  std::int64_t decided_ = -1;             // the last step decided (step 0 is prepared twice with local gains)
  std::int64_t broadcasts_ = 0, intervals_ = 0, interval_sum_ = 0, interval_max_ = 0;
};

}  // namespace vipro::core::detail
