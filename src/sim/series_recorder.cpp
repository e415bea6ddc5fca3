#include "vipro/sim/series_recorder.hpp"

#include <algorithm>
#include <cmath>

#include "vipro/physics/world.hpp"
#include "vipro/sim/frames.hpp"

namespace vipro::sim {

SeriesRecorder::SeriesRecorder(const scene::Model& m, std::string title)
    : stride_(std::max<std::int64_t>(1, (m.steps + max_points - 1) / max_points)) {
  series_.agents = std::min(m.consensus.agents(), max_agents);
  series_.total_agents = m.consensus.agents();
  series_.total_steps = m.steps;
  series_.title = std::move(title);
  by_agent_.resize(static_cast<std::size_t>(series_.agents));
  if (m.consensus.dimensions() == 2) by_agent_y_.resize(static_cast<std::size_t>(series_.agents));
  if (m.physics.enabled) {
    series_.robots = series_.agents;
    series_.period = m.physics.period;
    series_.obstacles = obstacle_glyphs(m);
    robot_x_.resize(static_cast<std::size_t>(series_.robots));
    robot_y_.resize(robot_x_.size());
    tracking_.resize(robot_x_.size());
  }
}

// the robots' positions and tracking errors, and their disagreement in state units (as the
// physical verdict measures it)
void SeriesRecorder::record_robots(const StepView& v) {
  for (std::int32_t i = 0; i < series_.robots; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const physics::RobotSample& r = v.robots[u];
    robot_x_[u].push_back(static_cast<float>(r.pose.x));
    robot_y_[u].push_back(static_cast<float>(r.pose.y));
    tracking_[u].push_back(static_cast<float>(v.live.tracking[u]));
  }
  series_.physical_disagreement.push_back(v.live.physical_disagreement);
  if (v.world) {
    const physics::Arena& a = v.world->arena();
    series_.min_x = a.min_x, series_.min_y = a.min_y, series_.max_x = a.max_x, series_.max_y = a.max_y;
  }
  series_.slot_x.resize(static_cast<std::size_t>(series_.robots));
  series_.slot_y.resize(static_cast<std::size_t>(series_.robots));
  for (std::int32_t i = 0; i < series_.robots; ++i)
    series_.slot_x[static_cast<std::size_t>(i)] = v.robots[static_cast<std::size_t>(i)].target.x,
    series_.slot_y[static_cast<std::size_t>(i)] = v.robots[static_cast<std::size_t>(i)].target.y;
}

void SeriesRecorder::on_step(const StepView& v) {
  const std::int64_t k = v.consensus.step();
  if (v.connectivity) {  // every step: the λ₂ samples are sparse, the splits may be brief
    series_.has_connectivity = true;
    if (!std::isnan(v.connectivity->lambda2)) series_.lambda2_steps.push_back(k), series_.lambda2.push_back(v.connectivity->lambda2);
    if (v.connectivity->components > 1 && series_.split_steps.size() < static_cast<std::size_t>(max_points))
      series_.split_steps.push_back(k);
  }
  if (k % stride_ != 0 && k != series_.total_steps) return;
  series_.steps.push_back(k);
  series_.gain.push_back(v.consensus.gain());
  series_.disagreement.push_back(v.consensus.disagreement());
  auto x = v.consensus.x(0);
  for (std::size_t i = 0; i < by_agent_.size(); ++i) by_agent_[i].push_back(static_cast<float>(x[i]));
  if (!by_agent_y_.empty()) {
    auto y = v.consensus.x(1);
    for (std::size_t i = 0; i < by_agent_y_.size(); ++i) by_agent_y_[i].push_back(static_cast<float>(y[i]));
  }
  if (series_.robots > 0 && !v.live.tracking.empty()) record_robots(v);
}

void SeriesRecorder::on_finish(const metrics::Summary& s) {
  series_.threshold = s.threshold;
  series_.consensus_value = s.consensus_value.empty() ? s.initial_mean[0] : s.consensus_value[0];
  series_.first_hit = s.convergence_step;
  series_.settled = s.settling_step;
  series_.states.clear();
  for (const auto& a : by_agent_) series_.states.insert(series_.states.end(), a.begin(), a.end());
  series_.states_y.clear();
  for (const auto& a : by_agent_y_) series_.states_y.insert(series_.states_y.end(), a.begin(), a.end());
  if (!by_agent_y_.empty())
    series_.consensus_value_y = s.consensus_value.size() > 1 ? s.consensus_value[1] : s.initial_mean.at(1);
  auto join = [](const std::vector<std::vector<float>>& per, std::vector<float>& out) {
    out.clear();
    for (const auto& a : per) out.insert(out.end(), a.begin(), a.end());
  };
  join(robot_x_, series_.robot_x);
  join(robot_y_, series_.robot_y);
  join(tracking_, series_.tracking);
  if (s.physics) {
    series_.physical_threshold = s.physics->threshold;
    series_.physical_first_hit = s.physics->convergence_step;
    series_.physical_settled = s.physics->settling_step;
  }
}

}  // namespace vipro::sim
