#pragma once
// One run of a scene: the consensus loop, the online metrics, and the observers that record it.
// (Physics and frames join this loop with their own issues; observers see plain state only.)

#include <cstdint>
#include <span>

#include "vipro/core/consensus.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::sim {

// Sees every row k = 0, 1, ..., K of a run, in order, before the update that leaves it.
// state.step() == k; state.gain() is a(k), the gain of the update k -> k+1; state.disagreement()
// is δ(k). A diverging run stops at the last finite row.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void on_step(const core::ConsensusState& state) = 0;
  virtual void on_finish(const metrics::Summary& /*summary*/) {}
};

// Runs model.steps consensus steps (fewer if the state diverges). Allocates the state once, then
// nothing inside the loop.
metrics::Summary run(const scene::Model& model, std::span<StepObserver* const> observers = {});

}  // namespace vipro::sim
