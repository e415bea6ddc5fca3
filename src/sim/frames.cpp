#include "vipro/sim/frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "vipro/physics/world.hpp"
#include "vipro/sim/series_recorder.hpp"

namespace vipro::sim {

FrameSource::FrameSource(const scene::Model& m, std::string caption, Sink sink)
    : model_(m),
      map_(m.robots, m.consensus.agents()),
      sink_(std::move(sink)),
      envelope_(m.consensus.def().network.history_depth(m.consensus.delay())) {
  const core::Consensus& c = m.consensus;
  const std::int32_t n = c.agents();
  const physics::Arena arena = arena_of(m);
  snap_.min_x = arena.min_x, snap_.min_y = arena.min_y, snap_.max_x = arena.max_x, snap_.max_y = arena.max_y;
  snap_.steps = m.steps;
  snap_.threshold = threshold(m);
  snap_.delay = c.def().network.delay_label(c.delay());
  snap_.caption = std::move(caption);
  snap_.shape = {m.robots.shape == physics::Shape::disc, m.robots.length, m.robots.width, m.robots.radius,
                 m.robots.wheel_base};
  snap_.robots.resize(static_cast<std::size_t>(n));
  snap_.obstacles = obstacle_glyphs(m);
  collect_edges(c.graph());
  snap_.trail_length = 0;
  const core::RadioDef& radio = c.def().network.radio;
  if (radio.on && radio.range < 1e300 && m.render.range_circle >= 0 && m.render.range_circle < n)
    snap_.range_robot = m.render.range_circle, snap_.radio_range = radio.range;
  trail_ring_.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(std::max(1, m.render.trail)) * 2, 0.0f);
  snap_.plot_agents = std::min(n, SeriesRecorder::max_agents);
  snap_.plot_x_of_2d = c.dimensions() == 2;
  auto x0 = c.initial(0);
  snap_.plot_lo = *std::min_element(x0.begin(), x0.end());
  snap_.plot_hi = *std::max_element(x0.begin(), x0.end());
  if (!(snap_.plot_hi > snap_.plot_lo)) snap_.plot_lo -= 1, snap_.plot_hi += 1;
  message_spacing_ = std::max<std::int64_t>(1, (c.delay() + 2) / 3);
  // lost messages: watched where the frames draw values in flight and links lose some (the ring of
  // H + 1 steps is E bytes a step, so not for graphs too large to draw their links anyway)
  const core::NetworkDef& net = c.def().network;
  const auto e_count = static_cast<std::size_t>(c.graph().edge_count());
  const std::int64_t window = net.history_depth(c.delay()) + 1;
  snap_.lossy = (net.loss_model != core::LossModel::none || net.radio.on) && c.graph().topology() != core::Topology::disk;
  if (snap_.lossy && !c.def().protocol.event_triggered() && static_cast<double>(e_count) * static_cast<double>(window) <= 5e7) {
    loss_window_ = window;
    lost_ring_.assign(e_count * static_cast<std::size_t>(window), 0);
    lost_seen_.assign(e_count, 0);
  }
  scale_ = std::fmax(c.initial_disagreement(), snap_.threshold);
  for (std::int32_t d = 0; d < c.dimensions(); ++d) {
    double mean = 0.0;
    for (double v : c.initial(d)) mean += v / n;
    scale_ = std::fmax(scale_, std::fabs(mean));
  }
  believed_.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(c.dimensions()));
}

// the edges drawn: each pair of agents joined by a link either way, with its two links
void FrameSource::collect_edges(const core::Graph& g) {
  snap_.edges.clear();
  edge_links_.clear();
  // the CSR link on which `to` hears `from`, -1 if none
  auto link = [&](std::int32_t to, std::int32_t from) -> std::int64_t {
    const auto nb = g.neighbours(to);
    const auto it = std::find(nb.begin(), nb.end(), from);
    return it == nb.end() ? -1 : g.offsets()[static_cast<std::size_t>(to)] + (it - nb.begin());
  };
  for (std::int32_t i = 0; i < g.agents(); ++i)
    for (std::int32_t j : g.neighbours(i))
      if (j > i || (g.directed() && link(j, i) < 0)) {
        snap_.edges.emplace_back(i, j);
        edge_links_.push_back({link(j, i), link(i, j)});  // i -> j, j -> i
      }
}

const std::vector<double>& FrameSource::believed(const core::ConsensusState& s) {
  const core::Consensus& c = model_.consensus;
  const auto n = static_cast<std::size_t>(c.agents());
  const core::LinkState* links = s.links();
  if (!links) {
    for (std::int32_t d = 0; d < c.dimensions(); ++d) {
      auto row = s.delayed(d);
      std::copy(row.begin(), row.end(), believed_.begin() + static_cast<std::ptrdiff_t>(d * n));
    }
    return believed_;
  }
  // per sender, the link whose value is the oldest; an agent nobody hears keeps its own state
  std::vector<std::int64_t>& oldest = oldest_sent_;
  oldest.assign(n, s.step() + 1);
  for (std::int32_t d = 0; d < c.dimensions(); ++d) {
    auto row = s.x(d);
    std::copy(row.begin(), row.end(), believed_.begin() + static_cast<std::ptrdiff_t>(d * n));
  }
  const auto senders = links->graph().neighbours();
  for (std::size_t e = 0; e < links->links(); ++e) {
    const auto j = static_cast<std::size_t>(senders[e]);
    if (links->held_sent[e] >= oldest[j]) continue;
    oldest[j] = links->held_sent[e];
    for (std::int32_t d = 0; d < c.dimensions(); ++d) believed_[d * n + j] = links->held_values(d)[e];
  }
  return believed_;
}

// values in flight on each link: sent at steps s in (k - d_e, k], a few per link, spaced so they
// glide; d_e is the link's own base delay
void FrameSource::place_messages(std::int64_t k) {
  const core::Consensus& c = model_.consensus;
  snap_.messages.clear();
  snap_.lost.clear();
  const core::NetworkDef& net = c.def().network;
  auto delay_of = [&](std::int64_t e) -> std::int64_t {
    if (e < 0) return 0;  // no such link: nothing in flight
    return net.link_delay.empty() ? c.delay() : net.link_delay[static_cast<std::size_t>(e)];
  };
  for (std::size_t q = 0; q < snap_.edges.size(); ++q) {
    const auto [i, j] = snap_.edges[q];
    if (!snap_.edge_working.empty() && !snap_.edge_working[q]) continue;  // the radio carries nothing there
    const std::int64_t d_ij = delay_of(edge_links_[q][0]), d_ji = delay_of(edge_links_[q][1]);
    for (std::int64_t sent = k / message_spacing_ * message_spacing_; sent > k - std::max(d_ij, d_ji) && sent >= 0;
         sent -= message_spacing_) {
      // a value lost at its send step is drawn as a cross where it would be, not as a dot
      if (sent > k - d_ij)
        (lost_at(sent, edge_links_[q][0]) ? snap_.lost : snap_.messages)
            .push_back({i, j, static_cast<double>(k - sent) / static_cast<double>(d_ij)});
      if (sent > k - d_ji)
        (lost_at(sent, edge_links_[q][1]) ? snap_.lost : snap_.messages)
            .push_back({j, i, static_cast<double>(k - sent) / static_cast<double>(d_ji)});
    }
  }
}

// with a radio: which drawn edges carry this step's messages both ways
void FrameSource::mark_working_edges(const core::ConsensusState& s) {
  const core::LinkState* l = s.links();
  if (!model_.consensus.def().network.radio.on || l == nullptr) return;
  snap_.edge_working.resize(snap_.edges.size());
  auto works = [&](std::int64_t e) {
    return e < 0 || (l->carried[static_cast<std::size_t>(e)] && (l->up == nullptr || l->up[static_cast<std::size_t>(e)]));
  };
  for (std::size_t q = 0; q < snap_.edges.size(); ++q)
    snap_.edge_working[q] = works(edge_links_[q][0]) && works(edge_links_[q][1]) ? 1 : 0;
}

// trails: the last `trail` frames' positions, oldest first
void FrameSource::append_trails(std::int32_t n) {
  const std::int32_t trail = model_.render.trail;
  if (trail > 0) {
    const auto slot = static_cast<std::size_t>(frames_ % trail);
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      trail_ring_[(i * static_cast<std::size_t>(trail) + slot) * 2] = static_cast<float>(snap_.robots[i].x);
      trail_ring_[(i * static_cast<std::size_t>(trail) + slot) * 2 + 1] = static_cast<float>(snap_.robots[i].y);
    }
    const auto have = static_cast<std::int32_t>(std::min<std::int64_t>(frames_ + 1, trail));
    snap_.trail_length = have;
    snap_.trail.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(have) * 2);
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i)
      for (std::int32_t q = 0; q < have; ++q) {
        const auto src = static_cast<std::size_t>((frames_ - have + 1 + q) % trail);
        for (int e = 0; e < 2; ++e)
          snap_.trail[(i * static_cast<std::size_t>(have) + static_cast<std::size_t>(q)) * 2 + static_cast<std::size_t>(e)] =
              trail_ring_[(i * static_cast<std::size_t>(trail) + src) * 2 + static_cast<std::size_t>(e)];
      }
  }
}

namespace {

std::string numbered(std::string_view what, const std::vector<std::int32_t>& robots) {
  std::string out = std::to_string(robots.size()) + (robots.size() == 1 ? " robot " : " robots ") + std::string(what) + ":";
  for (std::size_t q = 0; q < robots.size() && q < 6; ++q) out += (q ? ", " : " ") + std::to_string(robots[q]);
  if (robots.size() > 6) out += ", ...";  // the frames' font atlas has no "…"
  return out;
}

}  // namespace

// the robots' line of the heads-up display, from the run's arrival tracker
void FrameSource::show_robot_status(const metrics::ArrivalTracker& arrival) {
  const auto stuck = arrival.stuck();
  const auto away = arrival.not_at_target();
  for (render::RobotGlyph& r : snap_.robots) r.stuck = false;
  for (std::int32_t i : stuck) snap_.robots[static_cast<std::size_t>(i)].stuck = true;
  snap_.robots_tone = !stuck.empty() ? 2 : !away.empty() ? 1 : 0;
  snap_.robots_status = !stuck.empty() ? numbered("stuck", stuck)
                        : !away.empty() ? numbered("not at target", away)
                                        : std::string("robots at their targets");
}

void FrameSource::watch_losses(const core::ConsensusState& s) {
  const core::LinkState* l = s.links();
  if (loss_window_ == 0 || l == nullptr || l->dynamic) return;
  const std::size_t e_count = l->links(), slot = static_cast<std::size_t>(s.step() % loss_window_) * e_count;
  for (std::size_t e = 0; e < e_count; ++e) {
    lost_ring_[slot + e] = l->lost[e] != lost_seen_[e] ? 1 : 0;
    lost_seen_[e] = l->lost[e];
  }
}

bool FrameSource::lost_at(std::int64_t sent, std::int64_t link) const {
  if (loss_window_ == 0 || link < 0 || sent < 0) return false;
  const auto e_count = lost_seen_.size();
  return lost_ring_[static_cast<std::size_t>(sent % loss_window_) * e_count + static_cast<std::size_t>(link)] != 0;
}

void FrameSource::on_step(const StepView& v) {
  const core::ConsensusState& s = v.consensus;
  const std::int64_t k = s.step();
  envelope_.observe(k, s.disagreement());  // the trend is watched on every step, not only on frames
  watch_losses(s);
  if (k % model_.render.every != 0 && k != model_.steps) return;
  const core::Consensus& c = model_.consensus;
  const std::int32_t n = c.agents();
  const bool two_d = c.dimensions() == 2;
  snap_.step = k;
  snap_.time = static_cast<double>(k) * model_.physics.period;
  snap_.gain = s.gain();
  snap_.disagreement = s.disagreement();
  snap_.below = s.disagreement() <= snap_.threshold;
  snap_.first_hit = v.live.agreement->first_hit();
  snap_.below_since = v.live.agreement->settled();
  snap_.trend.clear();
  if (envelope_.grows(scale_, irregular(model_))) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "δ grows ×%.5g per step", *envelope_.rate());
    snap_.trend = buf;
  }
  if (v.live.arrival) show_robot_status(*v.live.arrival);
  auto x = s.x(0), y = two_d ? s.x(1) : s.x(0);
  // where the others believe each robot is: x(k - d) under the uniform delay; under a per-link
  // network the stalest value any neighbour really holds of it
  const std::vector<double>& seen = believed(s);
  double mean = 0.0;
  for (std::int32_t i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    render::RobotGlyph& r = snap_.robots[u];
    const physics::TargetMap& map = v.targets ? *v.targets : map_;  // the run's slots as assigned now
    // the ring is where the robot drives: its [[robot]] goal when it has goals, its state's point if not
    const physics::Vec2 t = !v.robots.empty() && model_.robots.has_goals(i) ? v.robots[u].target
                                                                             : map.target(i, x[u], two_d ? y[u] : 0.0);
    // a robot with goals follows no state: no belief of it to show apart from its ring
    const physics::Vec2 ghost = !v.robots.empty() && model_.robots.has_goals(i)
                                    ? t
                                    : map.target(i, seen[u], two_d ? seen[u + static_cast<std::size_t>(n)] : 0.0);
    r.target_x = t.x, r.target_y = t.y, r.ghost_x = ghost.x, r.ghost_y = ghost.y;
    if (!v.robots.empty()) {  // the robots' real poses; without physics they stand on their targets
      r.x = v.robots[u].pose.x, r.y = v.robots[u].pose.y, r.theta = v.robots[u].pose.theta;
      r.route.clear();
      for (const physics::Vec2& w : v.world ? v.world->controller().route(static_cast<std::size_t>(i)) : std::span<const physics::Vec2>{})
        r.route.push_back(w.x), r.route.push_back(w.y);
    } else {
      r.x = t.x, r.y = t.y, r.theta = 0.0;
    }
    mean += x[u];
  }
  snap_.consensus_estimate = mean / n;
  if (s.links() && s.links()->dynamic) collect_edges(s.links()->graph());  // a disk: the links held now
  mark_working_edges(s);
  const auto sent = s.broadcast_now();  // event-triggered sending: who broadcast now
  snap_.event_triggered = !sent.empty();
  for (std::int32_t i = 0; i < n; ++i) snap_.robots[static_cast<std::size_t>(i)].broadcast = !sent.empty() && sent[static_cast<std::size_t>(i)];
  if (sent.empty()) place_messages(k);  // the dots assume a message every step on every link
  else snap_.messages.clear();
  append_trails(n);
  // inset plot: append this frame's states (agent-major: rebuild the layout with one more column)
  const std::size_t before = snap_.plot_steps.size();
  snap_.plot_steps.push_back(k);
  std::vector<float> grown((before + 1) * static_cast<std::size_t>(snap_.plot_agents));
  for (std::int32_t i = 0; i < snap_.plot_agents; ++i) {
    const auto u = static_cast<std::size_t>(i);
    std::copy_n(snap_.plot_states.begin() + static_cast<std::ptrdiff_t>(u * before), before,
                grown.begin() + static_cast<std::ptrdiff_t>(u * (before + 1)));
    grown[u * (before + 1) + before] = static_cast<float>(x[u]);
  }
  snap_.plot_states.swap(grown);
  ++frames_;
  sink_(snap_);
}

physics::Arena arena_of(const scene::Model& m) {
  const core::Consensus& c = m.consensus;
  const physics::TargetMap map(m.robots, c.agents());
  const bool two_d = c.dimensions() == 2;
  std::vector<physics::Vec2> starts;
  for (std::int32_t i = 0; i < c.agents(); ++i)
    starts.push_back(map.start(i, c.initial(0)[static_cast<std::size_t>(i)], two_d ? c.initial(1)[static_cast<std::size_t>(i)] : 0.0));
  return physics::fit_arena(m.physics, m.robots, map.arena_points(starts));
}

std::vector<render::ObstacleGlyph> obstacle_glyphs(const scene::Model& m) {
  std::vector<render::ObstacleGlyph> out;
  if (!m.physics.enabled) return out;
  for (const physics::Obstacle& o : m.physics.obstacles) {
    render::ObstacleGlyph g;
    if (o.shape == physics::ObstacleShape::circle) {
      g.kind = render::ObstacleGlyph::Kind::disc, g.cx = o.center.x, g.cy = o.center.y, g.radius = o.radius;
    } else {
      g.kind = o.shape == physics::ObstacleShape::polyline ? render::ObstacleGlyph::Kind::polyline
                                                           : render::ObstacleGlyph::Kind::polygon;
      for (const physics::Vec2& p : o.points) g.xy.push_back(p.x), g.xy.push_back(p.y);
    }
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace vipro::sim
