#pragma once
// metrics.json's rows (metrics_json.cpp): a field's documentation and the value it takes in a run.
// The table is written in more than one file (metrics_network_rows.cpp: the per-link network's
// fields); the writer walks the rows in the order rows() lists them.

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "vipro/io/schema.hpp"
#include "vipro/io/writers.hpp"

namespace vipro::io::detail::metrics_rows {

using json = nlohmann::ordered_json;
using T = FieldType;

struct Run {
  const scene::Model& m;
  const metrics::Summary& s;
  const std::vector<metrics::Check>& checks;
  std::size_t item = 0;  // for a field inside an array: the element's index
};

// the value of a field in a run; absent() leaves it out
using Value = json (*)(const Run&);

struct Row {
  FieldDoc doc;
  Value value;
};

inline json absent() { return json(json::value_t::discarded); }
inline json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
template <class V>
json value_or_null(const std::optional<V>& v) {
  return v ? json(*v) : json(nullptr);
}
// `size` empty objects, each filled by the rows under the array's name
inline json objects(std::size_t size) {
  json a = json::array();
  for (std::size_t i = 0; i < size; ++i) a.push_back(json::object());
  return a;
}

// the network object's rows: the per-link network's settings, then what it did
const std::vector<Row>& network_rows();

}  // namespace vipro::io::detail::metrics_rows
