// The tables of the per-step files of a run (states.csv, robots.csv, network.csv, messages.csv,
// graph.csv), metrics.json's (metrics_json.cpp, beside its values), and what is derived from
// them: the headers, the reference's Markdown, the axis labels.
#include "vipro/io/schema.hpp"

#include <algorithm>
#include <stdexcept>

#include "metrics_json.hpp"

namespace vipro::io {

std::string_view to_string(FieldType t) {
  switch (t) {
    case FieldType::step: return "step";
    case FieldType::integer: return "integer";
    case FieldType::number: return "number";
    case FieldType::coordinates: return "number or [x, y]";
    case FieldType::boolean: return "boolean";
    case FieldType::maybe_boolean: return "boolean or empty";
    case FieldType::text: return "text";
    case FieldType::varied: return "as varied";
    case FieldType::object: return "object";
    case FieldType::array: return "array";
  }
  return "?";
}

namespace {

using T = FieldType;

OutputDoc states_csv() {
  return {"states.csv",
          "One row per kept step k (every `output.every`-th and the last): the state x(k) and its disagreement",
          {
              {"step", T::step, "step", "k", ""},
              {"gain", T::number, "", "a(k), the gain of the update from k to k + 1", ""},
              {"disagreement", T::number, "state units",
               "δ(k) = max_i x_i(k) − min_i x_i(k), the largest over coordinates", ""},
              {"x{i}", T::number, "state units", "agent i's state x_i(k) (2-D: its first coordinate)", "", 1},
              {"y{i}", T::number, "state units", "agent i's second coordinate", when::two_d, 1},
              {"v{i}", T::number, "state units per step", "agent i's velocity v_i(k)", when::second_order_1d, 2},
              {"vx{i}", T::number, "state units per step", "agent i's velocity, first coordinate",
               when::second_order_2d, 2},
              {"vy{i}", T::number, "state units per step", "agent i's velocity, second coordinate",
               when::second_order_2d, 2},
          }};
}

OutputDoc robots_csv() {
  return {
      "robots.csv",
      "With robots: one row per robot per kept consensus step (the steps states.csv keeps)",
      {
          {"time", T::number, "s", "robot time t at step k", ""},
          {"step", T::step, "step", "k", ""},
          {"robot", T::integer, "", "the robot's number i, 0 to N − 1 (agent i's robot)", ""},
          {"x", T::number, "m", "the robot's position", ""},
          {"y", T::number, "m", "the robot's position", ""},
          {"theta", T::number, "rad", "heading", ""},
          {"v", T::number, "m/s", "forward speed of the axle centre", ""},
          {"omega", T::number, "rad/s", "turn rate", ""},
          {"target_x", T::number, "m", "the target x(k) maps to", ""},
          {"target_y", T::number, "m", "the target x(k) maps to", ""},
          {"measured_x", T::number, "m", "the position the sensors give (the true one without [sensing] noise)", ""},
          {"measured_y", T::number, "m", "the position the sensors give", ""},
          {"measured_theta", T::number, "rad", "the heading the sensors give", ""},
      }};
}

OutputDoc network_csv() {
  return {
      "network.csv",
      "With a radio or `network.link_timeout` (unless `output.network = false`): the communication graph per kept step",
      {
          {"step", T::step, "step", "k", ""},
          {"links", T::integer, "", "the working directed links at step k", ""},
          {"components", T::integer, "", "connected components of the graph of mutual working links", ""},
          {"lambda2", T::number, "",
           "λ₂ of that graph's Laplacian (unit weights); empty on the steps it is not computed or did not converge",
           ""},
      }};
}

OutputDoc messages_csv() {
  return {"messages.csv",
          "With `output.messages` on a per-link network: one row per message sent",
          {
              {"send_step", T::step, "step", "the step it was sent", ""},
              {"receive_step", T::step, "step", "the step it arrived; empty when it was lost", ""},
              {"from", T::integer, "", "the sender", ""},
              {"to", T::integer, "", "the receiver", ""},
              {"value", T::number, "state units", "the value sent (coordinate 0)", ""},
              {"age", T::step, "steps", "receive_step − send_step; empty when it was lost", ""},
              {"dropped", T::boolean, "", "lost on its link", ""},
              {"used", T::boolean, "", "false: it arrived after a fresher one and was discarded", ""},
              {"from_x", T::number, "m", "where the sender was at the send step", when::radio},
              {"from_y", T::number, "m", "where the sender was at the send step", when::radio},
              {"to_x", T::number, "m", "where the receiver was at the send step", when::radio},
              {"to_y", T::number, "m", "where the receiver was at the send step", when::radio},
          }};
}

OutputDoc graph_csv() {
  return {"graph.csv",
          "One row per link of the model's graph, receiver by receiver (a disk: the header only, its links come from "
          "the radio)",
          {
              {"from", T::integer, "", "the sender j", ""},
              {"to", T::integer, "", "the receiver i", ""},
              {"weight", T::number, "", "the link's weight in i's update", ""},
              {"delay", T::integer, "steps", "the link's base delay (jitter comes on top)", ""},
          }};
}

std::string cell(std::string_view text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

const std::vector<OutputDoc>& run_outputs() {
  static const std::vector<OutputDoc> outputs = {states_csv(),   robots_csv(), network_csv(),
                                                 messages_csv(), graph_csv(),  detail::metrics_doc()};
  return outputs;
}

const OutputDoc& run_output(std::string_view file) {
  for (const OutputDoc& o : run_outputs())
    if (o.file == file) return o;
  throw std::logic_error("no output named " + std::string(file));
}

const FieldDoc* find_field(const OutputDoc& output, std::string_view name) {
  const auto at =
      std::find_if(output.fields.begin(), output.fields.end(), [&](const FieldDoc& f) { return f.name == name; });
  return at == output.fields.end() ? nullptr : &*at;
}

bool present(const FieldDoc& field, std::span<const std::string_view> holding) {
  return field.when.empty() || std::find(holding.begin(), holding.end(), field.when) != holding.end();
}

std::string agent_column(std::string_view pattern, int agent) {
  std::string name(pattern);
  const auto at = name.find("{i}");
  if (at != std::string::npos) name.replace(at, 3, std::to_string(agent));
  return name;
}

std::string csv_header(const OutputDoc& output, std::span<const std::string_view> holding, int agents) {
  std::vector<const FieldDoc*> rows;
  for (const FieldDoc& f : output.fields)
    if (present(f, holding)) rows.push_back(&f);
  std::string h;
  auto add = [&](const std::string& name) { h += (h.empty() ? "" : ",") + name; };
  for (std::size_t r = 0; r < rows.size();) {
    if (rows[r]->name.find("{i}") == std::string_view::npos) {
      add(std::string(rows[r++]->name));
      continue;
    }
    std::size_t end = r;  // the block's rows, interleaved agent by agent
    while (end < rows.size() && rows[end]->agent_block == rows[r]->agent_block &&
           rows[end]->name.find("{i}") != std::string_view::npos)
      ++end;
    for (int i = 0; i < agents; ++i)
      for (std::size_t b = r; b < end; ++b) add(agent_column(rows[b]->name, i));
    r = end;
  }
  return h + "\n";
}

std::string axis_label(const FieldDoc& field) {
  std::string label(field.name);
  if (!field.unit.empty()) label += " (" + std::string(field.unit) + ")";
  return label;
}

std::string reference_markdown(std::span<const OutputDoc> outputs) {
  std::string md =
      "# Outputs: every file's fields\n\n"
      "Generated from the tables in code (`src/io/schema.cpp`, `src/io/metrics_json.cpp`,\n"
      "`src/app/sweep/record.cpp`, `src/app/sweep/summary.cpp`): the writers, the Python package's\n"
      "column types and `vipro plot`'s axis labels come from the same tables, and `test_io` fails\n"
      "when this page differs from them. Regenerate it with\n"
      "`VIPRO_UPDATE_DOCS=1 build/release/tests/test_io \"[docs]\"`. `{i}` in a column's name stands\n"
      "for each agent i, 0 to N − 1; a metrics.json key `a.b` is `b` inside the object `a`, and\n"
      "`a[].b` is `b` in each element of the array `a`. A `when` says when a field is written (always\n"
      "when empty). [outputs.md](outputs.md) says where the files go and what vipro refuses.\n";
  for (const OutputDoc& o : outputs) {
    md += "\n## " + std::string(o.file) + "\n\n" + cell(o.about) + ".\n\n";
    md += "| name | type | unit | meaning | when |\n| --- | --- | --- | --- | --- |\n";
    for (const FieldDoc& f : o.fields)
      md += "| `" + std::string(f.name) + "` | " + std::string(to_string(f.type)) + " | " + cell(f.unit) + " | " +
            cell(f.meaning) + " | " + cell(f.when) + " |\n";
  }
  return md;
}

}  // namespace vipro::io
