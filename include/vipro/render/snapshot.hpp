#pragma once
// What one frame shows, as plain numbers (MuJoCo's mjvScene): the simulation fills it, the renderer
// only reads it. Positions are metres in the arena frame.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vipro::render {

struct RobotGlyph {
  double x = 0.0, y = 0.0, theta = 0.0;  // chassis pose
  double target_x = 0.0, target_y = 0.0; // its target, from x(k)
  double ghost_x = 0.0, ghost_y = 0.0;   // where the others believe it is: the target of x(k - d)
  bool stuck = false;                    // far from its target and not coming closer (metrics/verdict.hpp)
  std::vector<double> route;             // "navigate": the waypoints ahead, target last (x, y interleaved)
  bool broadcast = false;                // event-triggered sending: it broadcast at this step
};

// a value on its way from `from` to `to`, `progress` of the delay done (0: just sent, 1: arriving)
struct Message {
  std::int32_t from = 0, to = 0;
  double progress = 0.0;
};

// a static obstacle, in metres: a disc, a filled convex polygon, or a wall along a polyline
struct ObstacleGlyph {
  enum class Kind { disc, polygon, polyline } kind = Kind::polygon;
  double cx = 0.0, cy = 0.0, radius = 0.0;  // disc
  std::vector<double> xy;                   // polygon, polyline: x, y interleaved
};

struct RobotShape {
  bool disc = false;
  double length = 0.2, width = 0.15, radius = 0.1, wheel_base = 0.14;  // m
};

struct FrameSnapshot {
  // heads-up line
  std::int64_t step = 0;
  std::int64_t steps = 0;
  double time = 0.0;                  // s of robot time
  double gain = 0.0;                  // a(k)
  double disagreement = 0.0;          // δ(k)
  double threshold = 0.0;             // τ
  std::optional<std::int64_t> first_hit;  // so far
  bool below = false;                 // δ(k) <= τ now
  std::optional<std::int64_t> below_since;  // the step from which δ has stayed <= τ (settled so far)
  std::string trend;                  // "δ grows ×1.0012 per step" when δ's envelope grows, else ""
  std::string robots_status;          // "" without robots; "robots at their targets", "2 stuck: 3, 7", ...
  std::int32_t robots_tone = 0;       // 0 every robot at its target, 1 some not at theirs, 2 some stuck
  std::string delay;                  // "50", or per link "15..24+j5" (core::NetworkDef::delay_label)
  // values that were lost on their link (loss, or the radio): where they would be now, drawn as a
  // cross instead of a dot; `lossy` says the legend should explain them
  std::vector<Message> lost;
  bool lossy = false;
  std::string caption;                // "ring of 6 agents · delay 50 · adaptive gain [0.02, 0.12]"
  // the arena
  double min_x = 0.0, min_y = 0.0, max_x = 1.0, max_y = 1.0;  // m
  RobotShape shape;
  std::vector<ObstacleGlyph> obstacles;
  std::vector<RobotGlyph> robots;                 // (robots)
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;  // undirected communication links
  // with a radio: per edge, 1 when it carries this step's messages both ways, 0 when it does not
  // (drawn faint and dashed); empty: every edge drawn alike
  std::vector<std::uint8_t> edge_working;
  std::int32_t range_robot = -1;  // render.range_circle: this robot gets a circle of radio_range m
  double radio_range = 0.0;
  std::vector<Message> messages;                  // in flight
  bool event_triggered = false;                   // agents send on events: broadcasts ringed, no dots in flight
  std::int32_t trail_length = 0;                  // positions per robot in `trail`
  std::vector<float> trail;                       // robot-major (x, y), oldest first  (robots x trail_length x 2)
  // inset plot: agent states against the step, so far
  std::vector<std::int64_t> plot_steps;           // (points)
  std::vector<float> plot_states;                 // agent-major                      (plot_agents x points)
  std::int32_t plot_agents = 0;
  bool plot_x_of_2d = false;                      // the states are 2-D: the inset plots their x
  double plot_lo = 0.0, plot_hi = 1.0;            // y range (the initial states')
  double consensus_estimate = 0.0;                // centre of the threshold band: the current mean
};

}  // namespace vipro::render
