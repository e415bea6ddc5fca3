#pragma once
// Every output vipro writes, described once: a table of its fields (name, type, unit, one-line
// meaning, when it is there). The writers derive their headers (and, for the sweep CSV and
// metrics.json, their rows) from these tables; the Python package reads its column types from
// them; `vipro plot` takes its axis units from them; docs/outputs-reference.md is generated from
// them, and a test fails when the two differ (tests/io/test_output_reference.cpp).

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vipro::io {

enum class FieldType {
  step,           // a whole number of steps; empty (CSV) or null (JSON) when there is none
  integer,        // a whole number (a count, an index)
  number,         // a double, 17 significant digits; empty or null when not finite
  coordinates,    // metrics.json: a number for 1-D states, an array [x, y] for 2-D; null when none
  boolean,        // true or false
  maybe_boolean,  // true, false, or empty when there is nothing to judge
  text,           // a word from a fixed list (a verdict, a mode) or a name
  varied,         // a sweep's varied key: its value as --vary gave it
  object,         // metrics.json: an object of the fields under it; null when it is absent
  array,          // metrics.json: an array (of numbers, or of objects with the fields under it)
};

std::string_view to_string(FieldType t);

struct FieldDoc {
  std::string_view name;  // a CSV column (`x{i}`: one per agent i), or a metrics.json key path
                          // (`physics.tracking_rms`; `network.links[].from` inside an array)
  FieldType type = FieldType::number;
  std::string_view unit;     // "" when it has none (a count, a fraction, a word)
  std::string_view meaning;  // one line
  std::string_view when;     // when it is written ("" always; the `when` names below)
  int agent_block = 0;       // rows with `{i}` of one block interleave agent by agent
};

struct OutputDoc {
  std::string_view file;   // "states.csv", "metrics.json", "sweep CSV"
  std::string_view about;  // one line: what a row (or the file) is
  std::vector<FieldDoc> fields;
};

// the per-step and per-run files of `vipro run` (states.csv, robots.csv, network.csv,
// messages.csv, graph.csv, metrics.json), in the order the reference lists them
const std::vector<OutputDoc>& run_outputs();
// one of them by its file name; std::logic_error for a name that is not one
const OutputDoc& run_output(std::string_view file);
// the field of that name (a column or a key path); nullptr when it has none
const FieldDoc* find_field(const OutputDoc& output, std::string_view name);

// the Markdown of the outputs' reference (docs/outputs-reference.md), from these tables
std::string reference_markdown(std::span<const OutputDoc> outputs);

// The conditions a field's `when` names, so that writers and tables spell them alike
namespace when {
inline constexpr std::string_view one_d = "1-D states";
inline constexpr std::string_view two_d = "2-D states";
inline constexpr std::string_view second_order_1d = "second-order law, 1-D";
inline constexpr std::string_view second_order_2d = "second-order law, 2-D";
inline constexpr std::string_view radio = "with a radio";
inline constexpr std::string_view physics = "with robots";
}  // namespace when

// whether a field is written under the conditions that hold (its `when` is "" or one of them)
bool present(const FieldDoc& field, std::span<const std::string_view> holding);
// a CSV header (newline included), the table's present rows in order, a row with `{i}` once per
// agent i (consecutive such rows interleaved agent by agent: x0,y0,x1,y1,...)
std::string csv_header(const OutputDoc& output, std::span<const std::string_view> holding = {}, int agents = 0);
// a column name with `{i}` for agent i ("x{i}", 3 -> "x3")
std::string agent_column(std::string_view pattern, int agent);

// a column's axis label: its name, and its unit in brackets when it has one
std::string axis_label(const FieldDoc& field);

}  // namespace vipro::io
