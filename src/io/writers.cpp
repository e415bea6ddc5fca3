#include "vipro/io/writers.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

namespace vipro::io {

void append_number(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

namespace {

void append_integer(std::string& out, std::int64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

StatesWriter::StatesWriter(const std::filesystem::path& file, const scene::Model& model)
    : file_(file),
      every_(model.output.every),
      steps_(model.steps),
      dimensions_(model.consensus.dimensions()),
      velocities_(model.consensus.order() == 2) {
  const std::int32_t n = model.consensus.agents();
  line_.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(model.consensus.state_rows()) * 25 + 64);
  line_ = "step,gain,disagreement";
  // x0,... or x0,y0,...; a second-order law's velocities after them: v0,... or vx0,vy0,...
  auto columns = [&](std::string_view one_d, std::string_view x, std::string_view y) {
    for (std::int32_t i = 0; i < n; ++i) {
      line_ += ',';
      line_ += dimensions_ == 1 ? one_d : x;
      append_integer(line_, i);
      if (dimensions_ == 1) continue;
      line_ += ',';
      line_ += y;
      append_integer(line_, i);
    }
  };
  columns("x", "x", "y");
  if (velocities_) columns("v", "vx", "vy");
  line_ += '\n';
  file_.write(line_);
}

void StatesWriter::write_values(std::span<const double> first, std::span<const double> second) {
  for (std::size_t i = 0; i < first.size(); ++i) {
    line_ += ',';
    append_number(line_, first[i]);
    if (second.empty()) continue;
    line_ += ',';
    append_number(line_, second[i]);
  }
}

void StatesWriter::write_row(const core::ConsensusState& s) {
  line_.clear();
  append_integer(line_, s.step());
  line_ += ',';
  append_number(line_, s.gain());
  line_ += ',';
  append_number(line_, s.disagreement());
  const bool two_d = dimensions_ == 2;
  write_values(s.x(0), two_d ? s.x(1) : std::span<const double>{});
  if (velocities_) write_values(s.velocity(0), two_d ? s.velocity(1) : std::span<const double>{});
  line_ += '\n';
  file_.write(line_);
}

std::vector<GraphLink> graph_links(const scene::Model& model) {
  const core::Graph& g = model.consensus.graph();
  const core::NetworkDef& net = model.consensus.def().network;
  std::vector<GraphLink> links;
  links.reserve(static_cast<std::size_t>(g.edge_count()));
  for (std::int32_t i = 0; i < g.agents(); ++i) {
    const auto from = g.neighbours(i);
    const auto weight = g.weights(i);
    for (std::size_t k = 0; k < from.size(); ++k) {
      const auto e = static_cast<std::size_t>(g.offsets()[static_cast<std::size_t>(i)]) + k;
      links.push_back({from[k], i, weight[k], net.link_delay.empty() ? model.consensus.delay() : net.link_delay[e]});
    }
  }
  return links;
}

std::string graph_csv(const scene::Model& model) {
  std::string out = "from,to,weight,delay\n";
  for (const GraphLink& l : graph_links(model)) {
    append_integer(out, l.from);
    out += ',';
    append_integer(out, l.to);
    out += ',';
    append_number(out, l.weight);
    out += ',';
    append_integer(out, l.delay);
    out += '\n';
  }
  return out;
}

bool graph_csv_wanted(const scene::Model& model) {
  if (model.output.graph != GraphOutput::automatic) return model.output.graph == GraphOutput::always;
  const core::Graph& g = model.consensus.graph();
  if (g.topology() == core::Topology::custom) return true;
  return !model.consensus.def().network.radio.on && g.edge_count() <= graph_csv_auto_links;
}

void StatesWriter::on_step(const sim::StepView& v) {
  const std::int64_t k = v.consensus.step();
  if (k % every_ == 0 || k == steps_) write_row(v.consensus);
}

void StatesWriter::on_finish(const metrics::Summary&) { file_.commit(); }

RobotsWriter::RobotsWriter(const std::filesystem::path& file, const scene::Model& model)
    : file_(file), every_(model.output.every), steps_(model.steps) {
  line_.reserve(4096);
  file_.write("time,step,robot,x,y,theta,v,omega,target_x,target_y,measured_x,measured_y,measured_theta\n");
}

void RobotsWriter::on_step(const sim::StepView& v) {
  const std::int64_t k = v.consensus.step();
  if (k % every_ != 0 && k != steps_) return;
  for (std::size_t i = 0; i < v.robots.size(); ++i) {
    const physics::RobotSample& r = v.robots[i];
    line_.clear();
    append_number(line_, v.time);
    line_ += ',';
    append_integer(line_, k);
    line_ += ',';
    append_integer(line_, static_cast<std::int64_t>(i));
    for (double x : {r.pose.x, r.pose.y, r.pose.theta, r.v, r.omega, r.target.x, r.target.y, r.measured.x, r.measured.y,
                     r.measured.theta}) {
      line_ += ',';
      append_number(line_, x);
    }
    line_ += '\n';
    file_.write(line_);
  }
}

void RobotsWriter::on_finish(const metrics::Summary&) { file_.commit(); }

NetworkWriter::NetworkWriter(const std::filesystem::path& file, const scene::Model& model)
    : file_(file), every_(model.output.every), steps_(model.steps) {
  file_.write("step,links,components,lambda2\n");
}

void NetworkWriter::on_step(const sim::StepView& v) {
  const std::int64_t k = v.consensus.step();
  if (!v.connectivity || (k % every_ != 0 && k != steps_)) return;
  line_.clear();
  append_integer(line_, k);
  line_ += ',';
  append_integer(line_, v.connectivity->links);
  line_ += ',';
  append_integer(line_, v.connectivity->components);
  line_ += ',';
  if (!std::isnan(v.connectivity->lambda2)) append_number(line_, v.connectivity->lambda2);
  line_ += '\n';
  file_.write(line_);
}

void NetworkWriter::on_finish(const metrics::Summary&) { file_.commit(); }

MessagesWriter::MessagesWriter(const std::filesystem::path& file, bool placed) : file_(file), placed_(placed) {
  line_.reserve(256);
  file_.write(placed ? "send_step,receive_step,from,to,value,age,dropped,used,from_x,from_y,to_x,to_y\n"
                     : "send_step,receive_step,from,to,value,age,dropped,used\n");
}

void MessagesWriter::on_message(const core::MessageEvent& m) {
  {
    line_.clear();
    append_integer(line_, m.sent);
    line_ += ',';
    if (m.arrival >= 0) append_integer(line_, m.arrival);
    line_ += ',';
    append_integer(line_, m.from);
    line_ += ',';
    append_integer(line_, m.to);
    line_ += ',';
    append_number(line_, m.value);
    line_ += ',';
    if (m.arrival >= 0) append_integer(line_, m.arrival - m.sent);
    line_ += m.arrival < 0 ? ",true," : ",false,";
    line_ += m.used ? "true" : "false";
    if (placed_)
      for (double v : {m.from_x, m.from_y, m.to_x, m.to_y}) {
        line_ += ',';
        append_number(line_, v);
      }
    line_ += '\n';
    file_.write(line_);
  }
}

void MessagesWriter::on_finish(const metrics::Summary&) { file_.commit(); }

namespace {

using json = nlohmann::ordered_json;

json step_or_null(const std::optional<std::int64_t>& s) { return s ? json(*s) : json(nullptr); }

json per_coordinate(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  if (v.size() == 1) return v[0];
  return v;
}

}  // namespace

std::string metrics_json(const scene::Model& m, const metrics::Summary& s,
                         const std::vector<metrics::Check>& checks) {
  const core::ConsensusDef& def = m.consensus.def();
  json gain;
  gain["mode"] = std::string(core::to_string(def.gain.mode));
  if (def.gain.mode == core::GainMode::constant) {
    gain["value"] = def.gain.value;
  } else {
    gain["min"] = def.gain.min;
    gain["max"] = def.gain.max;
  }
  json j;
  j["scene"] = s.scene;
  j["source"] = m.source;
  j["agents"] = s.agents;
  j["dimensions"] = s.dimensions;
  j["topology"] = m.topology_label;
  j["model"] = def.rule == core::UpdateRule::neighbor ? "neighbor" : "full";
  j["delay"] = s.delay;
  j["gain"] = gain;
  j["seed"] = m.seed;
  j["steps"] = s.steps;
  j["steps_run"] = s.steps_run;
  j["tolerance"] = s.tolerance;
  j["reference"] = std::string(metrics::to_string(s.reference));
  j["threshold"] = s.threshold;
  j["initial_disagreement"] = s.initial_disagreement;
  j["initial_mean"] = per_coordinate(s.initial_mean);
  j["consensus_value"] = per_coordinate(s.consensus_value);
  j["drift"] = s.diverged ? json(nullptr) : per_coordinate(s.coordinate_drift);
  j["final_disagreement"] = s.diverged ? json(nullptr) : json(s.final_disagreement);
  j["converged"] = s.converged();
  j["convergence_step"] = step_or_null(s.convergence_step);
  j["settled"] = s.settled();
  j["settling_step"] = step_or_null(s.settling_step);
  j["diverged"] = s.diverged;
  j["divergence_step"] = step_or_null(s.divergence_step);
  // only for a run that did not run every step: why it ended ("diverged", "stopped")
  if (s.end != metrics::RunEnd::completed) j["ended"] = std::string(metrics::to_string(s.end));
  j["verdict"] = std::string(metrics::to_string(s.verdict));
  j["growth_rate"] = s.growth_rate && std::isfinite(*s.growth_rate) ? json(*s.growth_rate) : json(nullptr);
  j["growth_window"] = s.growth_window;
  if (s.physics) {
    const metrics::PhysicalSummary& p = *s.physics;
    j["physics"] = {{"coupling", m.physics.coupling == physics::Coupling::reference ? "reference" : "feedback"},
                    {"robot_time", p.robot_time},
                    {"threshold", p.threshold},
                    {"converged", p.convergence_step.has_value()},
                    {"convergence_step", step_or_null(p.convergence_step)},
                    {"settled", p.settling_step.has_value()},
                    {"settling_step", step_or_null(p.settling_step)},
                    {"final_disagreement", p.final_disagreement},
                    {"tracking_rms", p.tracking_rms},
                    {"tracking_max", p.tracking_max},
                    {"robot_collisions", p.robot_contacts},
                    {"wall_collisions", p.wall_contacts},
                    {"max_wheel_force", p.max_wheel_force},
                    {"path_length", p.path_length},
                    {"verdict", std::string(metrics::to_string(p.verdict))},
                    {"at_target", p.at_target},
                    {"stuck_time", p.stuck_time},
                    {"not_at_target", p.not_at_target},
                    {"stuck", p.stuck},
                    {"stuck_episodes", p.stuck_episodes},
                    {"final_distance", p.final_distance}};
    if (p.navigation)
      j["physics"]["navigation"] = {{"plans", p.navigation->plans},
                                    {"failed_plans", p.navigation->failed_plans},
                                    {"avoiding_periods", p.navigation->avoiding}};
    if (!m.physics.obstacles.empty()) j["physics"]["obstacles"] = m.physics.obstacles.size();
    if (m.physics.map)
      j["physics"]["map"] = {{"image", m.physics.map->image}, {"width", m.physics.map->width},
                             {"height", m.physics.map->height}, {"occupied_cells", m.physics.map->occupied_cells},
                             {"boxes", m.physics.map->boxes}};
  } else {
    j["physics"] = nullptr;
  }
  if (s.leader) {
    const metrics::LeaderSummary& l = *s.leader;
    j["leader"] = {{"agent", l.agent},
                   {"first_within", l.first_within ? json(*l.first_within) : json(nullptr)},
                   {"final_mean_error", std::isfinite(l.final_mean_error) ? json(l.final_mean_error) : json(nullptr)},
                   {"max_error", std::isfinite(l.max_error) ? json(l.max_error) : json(nullptr)}};
  }
  if (s.trigger) {
    const metrics::TriggerSummary& t = *s.trigger;
    j["trigger"] = {{"saved_until_settled", t.saved_until_settled ? json(*t.saved_until_settled) : json(nullptr)},
                    {"messages_until_settled", t.messages_until_settled ? json(*t.messages_until_settled) : json(nullptr)},
                    {"broadcasts", t.broadcasts},           {"messages", t.messages},
                    {"periodic_messages", t.periodic_messages}, {"saved_fraction", t.saved_fraction},
                    {"mean_interval", t.mean_interval},       {"max_interval", t.max_interval}};
  }
  if (s.velocities) {
    const metrics::VelocitySummary& v = *s.velocities;
    const bool finite = std::isfinite(v.final_spread);
    j["velocities"] = {{"final_spread", finite ? json(v.final_spread) : json(nullptr)},
                       {"final_mean", finite ? json(v.final_mean) : json(nullptr)}};
  }
  if (s.network) {
    const metrics::NetworkSummary& n = *s.network;
    j["network"] = {{"messages", n.messages}, {"lost", n.lost}, {"loss_rate", n.loss_rate},
                    {"mean_age", n.mean_age}, {"max_age", n.max_age}};
    json links = json::array();
    for (const metrics::NetworkSummary::Link& l : n.links)
      links.push_back({{"from", l.from}, {"to", l.to}, {"mean_age", l.mean_age}, {"max_age", l.max_age},
                       {"loss_rate", l.loss_rate}});
    j["network"]["links"] = n.links.empty() ? json(nullptr) : links;
    if (n.radio_blocked) j["network"]["radio_blocked"] = *n.radio_blocked;
    if (n.connectivity) {
      const auto& c = *n.connectivity;
      j["network"]["connectivity"] = {
          {"min_lambda2", c.min_lambda2 ? json(*c.min_lambda2) : json(nullptr)},
          {"lambda2_unresolved", c.lambda2_unresolved},
          {"connected_fraction", c.connected_fraction},
          {"first_disconnection", c.first_disconnection ? json(*c.first_disconnection) : json(nullptr)},
          {"max_components", c.max_components}};
    }
  }
  json expect = json::array();
  bool pass = true;
  for (const metrics::Check& c : checks) {
    expect.push_back({{"key", c.key}, {"expected", c.expected}, {"actual", c.actual}, {"pass", c.pass}});
    pass = pass && c.pass;
  }
  j["expectations"] = expect;
  j["expectations_met"] = pass;
  return j.dump(2) + "\n";
}

void write_file(const std::filesystem::path& file, const std::string& text) {
  AtomicFile f(file);
  f.write(text);
  f.commit();
}

}  // namespace vipro::io
