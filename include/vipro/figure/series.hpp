#pragma once
// What the end-of-run figures read: a run's series sampled at up to SeriesRecorder::max_points
// steps, and its verdicts. Filled by sim::SeriesRecorder during a run, or read back from a run's
// folder (vipro plot RUN_DIR).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vipro/render/snapshot.hpp"

namespace vipro::figure {

struct Series {
  std::vector<std::int64_t> steps;     // (points)
  std::vector<double> gain;            // a(k)                    (points)
  std::vector<double> disagreement;    // δ(k)                    (points)
  std::vector<float> states;           // agent-major             (agents x points), coordinate 0
  std::vector<float> states_y;         // 2-D states: coordinate 1, like `states`; empty for 1-D
  std::int32_t agents = 0;             // the agents plotted (the first 64 of a larger run)
  std::int32_t total_agents = 0;
  double threshold = 0.0;
  double consensus_value = 0.0;
  double consensus_value_y = 0.0;      // 2-D
  std::optional<std::int64_t> first_hit, settled;
  std::int64_t total_steps = 0;
  std::string title;
  // with a radio or link_timeout (connectivity.*): λ₂ where it was computed, and the steps at
  // which the graph of working links was split
  bool has_connectivity = false;
  std::vector<std::int64_t> lambda2_steps;
  std::vector<double> lambda2;
  std::vector<std::int64_t> split_steps;
  // with robots (paths.*, tracking.*, the physical disagreement beside δ), at `steps`
  std::int32_t robots = 0;                     // the robots plotted
  double period = 0.0;                         // s of robot time per step
  std::vector<float> robot_x, robot_y;         // robot-major, m              (robots x points)
  std::vector<float> tracking;                 // |position − target|, m      (robots x points)
  std::vector<double> physical_disagreement;   // δ of the robots' positions, state units (points)
  double physical_threshold = 0.0;
  std::optional<std::int64_t> physical_first_hit, physical_settled;
  std::vector<double> slot_x, slot_y;          // each robot's last target, m  (robots)
  std::vector<render::ObstacleGlyph> obstacles;
  double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;  // the arena, m (max_x > min_x: known)
};

}  // namespace vipro::figure
