#pragma once
// [protocol] leader: the others' tracking error e(k) = max_i |x_i(k) - r(k)| (the largest
// coordinate difference in 2-D) at every step, and its summary for metrics.json.

#include <cstdint>

#include "vipro/core/consensus.hpp"
#include "vipro/metrics/metrics.hpp"

namespace vipro::sim {

class ReferenceWatch {
 public:
  // steps: the run's K; threshold: τ
  ReferenceWatch(const core::Consensus& model, std::int64_t steps, double threshold);
  // e(k) of the state's step (observed once per step, in order)
  double observe(const core::ConsensusState& state);
  double initial_error() const { return initial_; }  // e(0)
  double last_error() const { return last_; }        // e of the last step observed
  metrics::LeaderSummary summary() const;

 private:
  std::int32_t dimensions_ = 1;  // D
  const core::ProtocolDef& protocol_;
  double threshold_;
  std::int64_t tail_from_;  // the last 10 % of the steps
  metrics::LeaderSummary summary_;
  double initial_ = 0.0, last_ = 0.0;
  double tail_sum_ = 0.0;
  std::int64_t tail_steps_ = 0;
};

}  // namespace vipro::sim
