#pragma once
// The observer that records a run's Series for the end-of-run figures: its rows sampled at up to
// max_points steps, the first max_agents agents and robots, and the verdicts at the end. It reads
// what the run measured (StepView::live) instead of measuring again.

#include <cstdint>
#include <string>
#include <vector>

#include "vipro/figure/series.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::sim {

class SeriesRecorder final : public StepObserver {
 public:
  static constexpr std::int64_t max_points = 20000;
  static constexpr std::int32_t max_agents = 64;
  SeriesRecorder(const scene::Model& model, std::string title);
  void on_step(const StepView& view) override;
  void on_finish(const metrics::Summary& summary) override;
  const figure::Series& series() const { return series_; }

 private:
  void record_robots(const StepView& v);
  figure::Series series_;
  std::int64_t stride_;
  std::vector<std::vector<float>> by_agent_, by_agent_y_;  // coordinate 0, and 1 for 2-D states
  std::vector<std::vector<float>> robot_x_, robot_y_, tracking_;  // per robot
};

}  // namespace vipro::sim
