#pragma once
// Internal to sim: the robots of a run (the Box2D world, the state-to-target mapping, the
// formation slots) and the physical metrics gathered online, as the step loop (simulation.cpp)
// drives them; and the per-coordinate means of the states, which the slots are assigned round.

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "clearance.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/navigation/assignment.hpp"
#include "vipro/navigation/navigator.hpp"
#include "vipro/physics/mapping.hpp"
#include "vipro/physics/world.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::sim::detail {

// the mean of each coordinate of x(k) (of x(0) without a state)
std::vector<double> means(const core::Consensus& model, const core::ConsensusState* state);

// The robots of a run: the Box2D world, the mapping, and the physical metrics gathered online.
class Robots {
 public:
  Robots(const scene::Model& m, double consensus_threshold)
      : model_(m),
        map_(m.robots, m.consensus.agents()),
        positions_(static_cast<std::size_t>(m.consensus.agents()) * static_cast<std::size_t>(m.consensus.dimensions())),
        tracker_(consensus_threshold + 2.0 * m.robots.position_tolerance / m.robots.scale),
        arrival_(m.consensus.agents(), m.robots.at_target(), m.robots.stuck_time),
        tracking_(static_cast<std::size_t>(m.consensus.agents())),
        goal_(static_cast<std::size_t>(m.consensus.agents()), 0),
        arrived_since_(static_cast<std::size_t>(m.consensus.agents())) {
    const std::int32_t n = m.consensus.agents();
    const bool two_d = m.consensus.dimensions() == 2;
    std::vector<physics::Vec2> starts;
    for (std::int32_t i = 0; i < n; ++i)
      starts.push_back(map_.start(i, m.consensus.initial(0)[static_cast<std::size_t>(i)],
                                  two_d ? m.consensus.initial(1)[static_cast<std::size_t>(i)] : 0.0));
    std::vector<physics::Pose> poses;  // facing +x, or their [[robot]] heading
    for (std::int32_t i = 0; i < n; ++i) {
      const physics::Vec2 p = starts[static_cast<std::size_t>(i)];
      poses.push_back({p.x, p.y, m.robots.plan(i) ? m.robots.plan(i)->heading : 0.0});
    }
    const physics::Arena arena = physics::fit_arena(m.physics, m.robots, map_.arena_points(starts));
    world_ = std::make_unique<physics::World>(m.physics, m.robots, poses, arena, pick_controller(arena));
    // row 0 (robots.csv, frame 0, the arrival tracker) shows a robot with goals its first goal, the
    // target advance() gives it, not its start
    for (std::int32_t i = 0; i < n; ++i)
      if (m.robots.has_goals(i)) world_->set_target(i, m.robots.plans[static_cast<std::size_t>(i)].goals.front());
    clearance_.emplace(m.physics, m.robots, arena);
    if (m.robots.assignment == physics::Assignment::optimal) assign(means(m.consensus, nullptr));
  }

  const physics::TargetMap& targets() const { return map_; }
  const physics::World& world() const { return *world_; }
  physics::World& world() { return *world_; }
  // robot i driven to `target` instead of its state's target until released (nullopt)
  void hold_target(std::int32_t i, std::optional<physics::Vec2> target) {
    held_targets_.resize(static_cast<std::size_t>(model_.consensus.agents()));
    held_targets_.at(static_cast<std::size_t>(i)) = target;
  }
  std::span<const physics::RobotSample> samples() const { return world_->samples(); }

  // row k: the robots' spread in state units and their tracking error
  void observe(std::int64_t k) {
    measure(false);  // the metrics: where the robots really are
    const std::int32_t n = model_.consensus.agents();
    spread_ = core::disagreement(positions_, n, model_.consensus.dimensions());
    tracker_.observe(k, spread_);
    const double t = static_cast<double>(k) * model_.physics.period;
    for (std::int32_t i = 0; i < n; ++i) {
      const physics::RobotSample& r = world_->samples()[static_cast<std::size_t>(i)];
      // what its sensors say, when they can say something else than the truth ([sensing] position
      // noise or drift); without, the true distance alone decides
      const bool sensed = model_.physics.sensing.position_noise > 0.0 || model_.physics.sensing.odometry_drift > 0.0;
      arrival_.observe(i, t, r.pose.x, r.pose.y, r.target.x, r.target.y,
                       sensed ? std::hypot(r.measured.x - r.target.x, r.measured.y - r.target.y)
                              : std::numeric_limits<double>::quiet_NaN());
      tracking_[static_cast<std::size_t>(i)] = std::hypot(r.pose.x - r.target.x, r.pose.y - r.target.y);
      observe_goal(i, t, r.pose, tracking_[static_cast<std::size_t>(i)]);
    }
    clearance_->observe(world_->samples());
    if (k == 0) return;  // tracking_rms and tracking_max are over rows k >= 1
    for (double e : tracking_) {
      sum_sq_ += e * e;
      max_ = std::fmax(max_, e);
      ++samples_;
    }
  }

  // what the last observe() measured (sim::LiveMetrics, but for the agreement, which is the run's)
  LiveMetrics live() const {
    return {.agreement = nullptr, .arrival = &arrival_, .positions = positions_,
            .physical_disagreement = spread_, .tracking = tracking_};
  }

  // drive towards x(k+1) for one period; in feedback coupling, x(k+1) becomes where they got to
  void advance(core::ConsensusState& state) {
    const std::int32_t n = model_.consensus.agents();
    const bool two_d = model_.consensus.dimensions() == 2;
    reassign_if_due(state);
    auto x = state.x(0);
    auto y = two_d ? state.x(1) : state.x(0);
    for (std::int32_t i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const bool held = !held_targets_.empty() && held_targets_[u];
      world_->set_target(i, held                          ? *held_targets_[u]
                            : model_.robots.has_goals(i) ? model_.robots.plans[u].goals[goal_[u]]
                                                         : map_.target(i, x[u], two_d ? y[u] : 0.0));
    }
    world_->advance();
    if (model_.physics.coupling == physics::Coupling::feedback) {
      measure(true);  // the protocol: what the robots' sensors say
      for (std::int32_t i = 0; i < n; ++i)  // a robot with goals is not coupled: its state runs on as it is
        if (model_.robots.has_goals(i)) {
          const auto u = static_cast<std::size_t>(i);
          positions_[u] = x[u];
          if (two_d) positions_[static_cast<std::size_t>(n) + u] = y[u];
        }
      core::overwrite_current(model_.consensus, state, positions_);
    }
  }

  // ended_early: the run stopped before its last step (diverged, or stopped from Python): its
  // robots never reached the consensus' targets, wherever they stand, so none counts as arrived
  metrics::PhysicalSummary summary(bool ended_early) const {
    metrics::PhysicalSummary p;
    const physics::WorldStats& st = world_->stats();
    p.threshold = tracker_.threshold();
    p.convergence_step = tracker_.first_hit();
    p.settling_step = tracker_.settled();
    p.final_disagreement = core::disagreement(positions_, model_.consensus.agents(), model_.consensus.dimensions());
    p.tracking_rms = samples_ > 0 ? std::sqrt(sum_sq_ / static_cast<double>(samples_)) : 0.0;
    p.tracking_max = max_;
    p.robot_contacts = st.robot_contacts;
    p.wall_contacts = st.wall_contacts;
    p.max_wheel_force = st.max_wheel_force;
    p.path_length = st.path_length;
    p.arrival_time = arrived_since_;
    p.min_robot_distance = clearance_->min_robot_distance();
    p.min_robot_clearance = clearance_->min_robot_clearance();
    p.min_wall_clearance = clearance_->min_wall_clearance();
    p.robot_time = world_->time();
    p.verdict = metrics::physical_verdict(arrival_);
    p.at_target = arrival_.at_target();
    p.stuck_time = arrival_.stuck_time();
    p.not_at_target = arrival_.not_at_target();
    p.stuck = arrival_.stuck();
    p.stuck_episodes = arrival_.stuck_episodes();
    if (ended_early) {
      p.not_at_target.clear();
      for (std::int32_t i = 0; i < model_.consensus.agents(); ++i) p.not_at_target.push_back(i);
      p.arrival_time.assign(p.arrival_time.size(), std::nullopt);
      if (p.verdict == metrics::PhysicalVerdict::settled) p.verdict = metrics::PhysicalVerdict::not_at_target;
    }
    p.final_distance.assign(arrival_.distance().begin(), arrival_.distance().end());
    if (model_.robots.controller == physics::ControllerKind::navigate) {
      const navigation::NavigationStats n = navigator_->stats();
      p.navigation = metrics::PhysicalSummary::Navigation{n.plans, n.failed_plans, n.avoiding};
    }
    return p;
  }

 private:
  // a robot with goals moves on to the next once at its current one; a robot's arrival is the first
  // row of the last stretch it spent at its (last) target, none while it is away
  // (a goal is judged by itself: before the first advance() the world's target is the start)
  void observe_goal(std::int32_t i, double t, const physics::Pose& pose, double distance) {
    const auto u = static_cast<std::size_t>(i);
    if (model_.robots.has_goals(i) && (held_targets_.empty() || !held_targets_[u])) {
      const physics::Vec2 g = model_.robots.plans[u].goals[goal_[u]];
      distance = std::hypot(pose.x - g.x, pose.y - g.y);
    }
    const bool at = distance <= model_.robots.at_target();
    if (model_.robots.has_goals(i) && goal_[u] + 1 < model_.robots.plans[u].goals.size()) {
      if (at) ++goal_[u];  // driven to the next from the next advance()
      arrived_since_[u].reset();
      return;
    }
    if (!at) arrived_since_[u].reset();
    else if (!arrived_since_[u]) arrived_since_[u] = t;
  }

  // the scene's controller: the go-to law alone, or the navigator (kept in navigator_ for its stats)
  std::unique_ptr<physics::Controller> pick_controller(const physics::Arena& arena) {
    if (model_.robots.controller == physics::ControllerKind::direct) return std::make_unique<physics::DirectController>(model_.robots);
    auto navigator = std::make_unique<navigation::Navigator>(model_.physics, model_.robots, arena,
                                                             static_cast<std::size_t>(model_.consensus.agents()));
    navigator_ = navigator.get();
    return navigator;
  }

  // Formation slots (assignment = "optimal"): the least total squared distance from where the robots
  // are to the formation around the mean state, the consensus point when the protocol keeps the
  // average
  void assign(std::span<const double> mean) {
    const std::int32_t n = model_.consensus.agents();
    std::vector<physics::Vec2> from, to;
    const physics::Vec2 centre = map_.point(mean[0], mean.size() > 1 ? mean[1] : 0.0);
    for (std::int32_t i = 0; i < n; ++i) {
      const physics::Pose& p = world_->samples()[static_cast<std::size_t>(i)].pose;
      from.push_back({p.x, p.y});
      const physics::Vec2 o = map_.slots()[static_cast<std::size_t>(i)];
      to.push_back({centre.x + o.x, centre.y + o.y});
    }
    map_.assign(navigation::assign_nearest(from, to));
  }

  // every assignment_interval seconds of robot time (when set), from where the robots are then
  void reassign_if_due(const core::ConsensusState& state) {
    const double every = model_.robots.assignment_interval;
    if (model_.robots.assignment != physics::Assignment::optimal || every <= 0.0) return;
    const double t = world_->time(), next = world_->time() + model_.physics.period;
    if (std::floor(next / every + 1e-9) == std::floor(t / every + 1e-9)) return;
    assign(means(model_.consensus, &state));
  }

  // robot positions in state units, coordinate-major (D x N): measured by their sensors, or true
  void measure(bool sensed) {
    const std::int32_t n = model_.consensus.agents();
    const bool two_d = model_.consensus.dimensions() == 2;
    auto s = world_->samples();
    for (std::int32_t i = 0; i < n; ++i) {
      double x = 0.0, y = 0.0;
      const physics::RobotSample& r = s[static_cast<std::size_t>(i)];
      map_.to_state(i, sensed ? r.measured : r.pose, x, y);
      positions_[static_cast<std::size_t>(i)] = x;
      if (two_d) positions_[static_cast<std::size_t>(n + i)] = y;
    }
  }

  const scene::Model& model_;
  physics::TargetMap map_;
  std::vector<std::optional<physics::Vec2>> held_targets_;  // Stepper::hold_target; empty: none
  const navigation::Navigator* navigator_ = nullptr;  // controller = "navigate": owned by world_
  std::unique_ptr<physics::World> world_;
  std::vector<double> positions_;  // the last measure(): true or sensed, in state units (D x N)
  metrics::Tracker tracker_;
  metrics::ArrivalTracker arrival_;
  double sum_sq_ = 0.0, max_ = 0.0;
  std::int64_t samples_ = 0;
  double spread_ = 0.0;            // the last observe(): the disagreement of the true positions
  std::vector<double> tracking_;   // the last observe(): |pose - target| of each robot, m (N)
  std::vector<std::size_t> goal_;  // robot i's current [[robot]] goal (N)
  std::vector<std::optional<double>> arrived_since_;  // s: since when robot i has been at its target (N)
  std::optional<ClearanceWatch> clearance_;
};

}  // namespace vipro::sim::detail
