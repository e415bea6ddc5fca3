#include "vipro/io/writers.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "vipro/io/schema.hpp"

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
  // the columns of the table (schema.cpp) this run writes: x0,... or x0,y0,...; a second-order
  // law's velocities after them, v0,... or vx0,vy0,...
  std::vector<std::string_view> holding = {dimensions_ == 1 ? when::one_d : when::two_d};
  if (velocities_) holding.push_back(dimensions_ == 1 ? when::second_order_1d : when::second_order_2d);
  line_ = csv_header(run_output("states.csv"), holding, n);
  line_.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(model.consensus.state_rows()) * 25 + 64);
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

void StatesWriter::write_row(std::int64_t k, double gain, double disagreement, std::span<const double> x,
                             std::span<const double> y) {
  line_.clear();
  append_integer(line_, k);
  line_ += ',';
  append_number(line_, gain);
  line_ += ',';
  append_number(line_, disagreement);
  write_values(x, y);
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
  std::string out = csv_header(run_output("graph.csv"));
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
  const core::Graph& g = model.consensus.graph();
  return graph_file_wanted(model.output.graph, g.topology() == core::Topology::custom,
                           model.consensus.def().network.radio.on, g.edge_count());
}

void StatesWriter::on_step(const sim::StepView& v) {
  const std::int64_t k = v.consensus.step();
  if (keeps(k)) write_row(v.consensus);
}

void StatesWriter::on_finish(const metrics::Summary&) { file_.commit(); }

RobotsWriter::RobotsWriter(const std::filesystem::path& file, const scene::Model& model)
    : file_(file), every_(model.output.every), steps_(model.steps) {
  line_.reserve(4096);
  file_.write(csv_header(run_output("robots.csv")));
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
  file_.write(csv_header(run_output("network.csv")));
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
  const std::array<std::string_view, 1> radio = {when::radio};
  file_.write(csv_header(run_output("messages.csv"),
                         placed ? std::span<const std::string_view>(radio) : std::span<const std::string_view>{}));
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

void write_file(const std::filesystem::path& file, const std::string& text) {
  AtomicFile f(file);
  f.write(text);
  f.commit();
}

}  // namespace vipro::io
