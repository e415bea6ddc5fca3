#pragma once
// The observer that turns a run into what the renderer reads: a FrameSnapshot every `render.every`
// steps (the whole run's Series for the end-of-run figures is series_recorder.hpp's). It reads the
// simulation; the renderer only ever sees its plain output.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "vipro/physics/arena.hpp"
#include "vipro/physics/mapping.hpp"
#include "vipro/render/render_def.hpp"
#include "vipro/render/snapshot.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::sim {

class FrameSource final : public StepObserver {
 public:
  using Sink = std::function<void(const render::FrameSnapshot&)>;
  FrameSource(const scene::Model& model, std::string caption, Sink sink);
  void on_step(const StepView& view) override;
  std::int64_t frames() const { return frames_; }

 private:
  const scene::Model& model_;
  physics::TargetMap map_;
  Sink sink_;
  render::FrameSnapshot snap_;
  std::vector<float> trail_ring_;  // (robots x trail x 2), slot = frame mod trail
  std::int64_t frames_ = 0;
  std::int64_t message_spacing_ = 1;
  // what the others believe of each agent, coordinate-major (D x N)
  const std::vector<double>& believed(const core::ConsensusState& s);
  void place_messages(std::int64_t k);
  void append_trails(std::int32_t n);
  std::vector<double> believed_;
  std::vector<std::int64_t> oldest_sent_;
  void collect_edges(const core::Graph& g);
  void mark_working_edges(const core::ConsensusState& s);
  std::vector<std::array<std::int64_t, 2>> edge_links_;  // per drawn edge (i, j): the links i -> j, j -> i (-1: none)
  // which messages were lost at their send step, for the last H + 1 steps: slot (step mod (H + 1))
  // x link; kept on every step (a link's lost count grows at the step its message is dropped)
  void watch_losses(const core::ConsensusState& s);
  bool lost_at(std::int64_t sent, std::int64_t link) const;
  std::vector<std::uint8_t> lost_ring_;
  std::vector<std::int64_t> lost_seen_;  // each link's lost count at the last step seen   (E)
  std::int64_t loss_window_ = 0;         // H + 1; 0: losses not watched
  // the verdicts so far, as the heads-up line shows them: the trend of δ is the frames' own (a
  // trailing window), the rest is the run's (StepView::live)
  void show_robot_status(const metrics::ArrivalTracker& arrival);
  metrics::TrailingEnvelope envelope_;
  double scale_ = 0.0;  // the states' size, for the round-off floor of the envelope
};

// the arena's walls, as the run fits them round the robots' starts and the obstacles
physics::Arena arena_of(const scene::Model& model);
// the scene's obstacles as the frames and figures draw them (none without physics)
std::vector<render::ObstacleGlyph> obstacle_glyphs(const scene::Model& model);

}  // namespace vipro::sim
