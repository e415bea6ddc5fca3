#pragma once
// states.csv and metrics.json (docs/outputs.md).

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "vipro/io/files.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::io {

// states.csv: its columns are the table io::run_output("states.csv") (src/io/schema.cpp): step,
// gain, disagreement, x0,... (2-D states: x0,y0,x1,y1,...), then for a second-order law the
// velocities v0,... (vx0,vy0,...); one row per kept step k, numbers with 17 significant digits so
// that they read back exactly.
// Every `every`-th row is kept, and the last row always.
class StatesWriter final : public sim::StepObserver {
 public:
  StatesWriter(const std::filesystem::path& file, const scene::Model& model);
  void on_step(const sim::StepView& view) override;
  void on_finish(const metrics::Summary& summary) override;  // writes a pending last row, commits
  // whether row k is one this file keeps
  bool keeps(std::int64_t k) const { return k % every_ == 0 || k == steps_; }
  // row k from its parts (a run split over processes gathers them: src/distributed), coordinate
  // rows x and, for 2-D states, y; first order only
  void write_row(std::int64_t k, double gain, double disagreement, std::span<const double> x, std::span<const double> y);

 private:
  void write_row(const core::ConsensusState& state);
  // ",a0" or ",a0,b0" per agent (second empty for 1-D states)
  void write_values(std::span<const double> first, std::span<const double> second);

  AtomicFile file_;
  std::int64_t every_;
  std::int64_t steps_;
  std::int32_t dimensions_;
  bool velocities_;  // a second-order law: v columns after the x columns
  std::string line_;  // reused for every row: no allocation per step once it has grown
};

// robots.csv (columns: its table in src/io/schema.cpp), one row per robot per kept consensus step
// (the same rows as states.csv keeps).
class RobotsWriter final : public sim::StepObserver {
 public:
  RobotsWriter(const std::filesystem::path& file, const scene::Model& model);
  void on_step(const sim::StepView& view) override;
  void on_finish(const metrics::Summary& summary) override;

 private:
  AtomicFile file_;
  std::int64_t every_;
  std::int64_t steps_;
  std::string line_;
};

// network.csv (with a radio or link_timeout, unless output.network = false): the communication
// graph per kept step (columns: its table in src/io/schema.cpp; core/connectivity.hpp)
class NetworkWriter final : public sim::StepObserver {
 public:
  NetworkWriter(const std::filesystem::path& file, const scene::Model& model);
  void on_step(const sim::StepView& view) override;
  void on_finish(const metrics::Summary& summary) override;

 private:
  AtomicFile file_;
  std::int64_t every_;
  std::int64_t steps_;
  std::string line_;
};

// messages.csv (output.messages with a per-link network): one row per message (columns: its table
// in src/io/schema.cpp, the last four with a radio only)
class MessagesWriter final : public sim::StepObserver, public core::MessageObserver {
 public:
  // placed: a radio is on, and each row ends with the sender's and receiver's positions
  MessagesWriter(const std::filesystem::path& file, bool placed);
  void on_step(const sim::StepView&) override {}
  void on_finish(const metrics::Summary& summary) override;
  core::MessageObserver* messages() override { return this; }
  void on_message(const core::MessageEvent& event) override;

 private:
  AtomicFile file_;
  bool placed_;
  std::string line_;
};

// graph.csv (columns: its table in src/io/schema.cpp), one row per link of the model's graph in the engine's order
// (receiver by receiver), the base delay of each (jitter comes on top); a disk's header only, as
// its links come from the radio step by step
std::string graph_csv(const scene::Model& model);
// whether a run writes graph.csv (output.graph; "auto": a custom graph, or a generated one without
// a radio and with at most graph_csv_auto_links links: at 10⁶ agents formatting 2·10⁶ rows took a
// fifth of a one-step run, for a file the scene already says)
bool graph_csv_wanted(const scene::Model& model);
// the same links as GraphML, graph.graphml (output.graph_format = "graphml"; graphml_writer.cpp):
// undirected, a pair once, when the graph is and each pair's two links share their delay; else
// every link, directed, in graph.csv's order
std::string graph_graphml(const scene::Model& model);
// the same links as values (the Python package's Result.graph)
struct GraphLink {
  std::int32_t from = 0, to = 0;
  double weight = 1.0;
  std::int32_t delay = 0;
};
std::vector<GraphLink> graph_links(const scene::Model& model);

// the JSON text of metrics.json for one run and its checked expectations, field by field from the
// table in src/io/metrics_json.cpp
std::string metrics_json(const scene::Model& model, const metrics::Summary& summary,
                         const std::vector<metrics::Check>& checks);

void write_file(const std::filesystem::path& file, const std::string& text);  // atomically

// A double with 17 significant digits (reads back exactly); appended to out.
void append_number(std::string& out, double v);

}  // namespace vipro::io
