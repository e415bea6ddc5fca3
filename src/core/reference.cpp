// The leader's reference r(k) (protocol_def.hpp).
#include <cmath>
#include <numbers>
#include <string_view>

#include "vipro/core/protocol_def.hpp"

namespace vipro::core {

double Reference::at(std::int64_t k, std::int32_t c) const {
  const auto u = static_cast<std::size_t>(c);
  const double t = static_cast<double>(k);
  switch (kind) {
    case ReferenceKind::constant: return value[u];
    case ReferenceKind::ramp: return start[u] + slope[u] * t;
    case ReferenceKind::sine: return offset[u] + amplitude[u] * std::sin(2.0 * std::numbers::pi * t / period);
    case ReferenceKind::waypoints: {
      std::size_t w = 0;  // the last waypoint at or before k (a handful: a scan is enough)
      while (w + 1 < waypoints.size() && waypoints[w + 1].step <= k) ++w;
      return waypoints[w].value[u];
    }
  }
  return 0.0;
}

double ProtocolDef::event_threshold(std::int64_t k) const {
  return threshold + threshold_decay_start * std::exp(-threshold_decay_rate * static_cast<double>(k));
}

std::string_view Reference::problem(std::int32_t dimensions) const {
  const auto d = static_cast<std::size_t>(dimensions);
  switch (kind) {
    case ReferenceKind::constant:
      if (value.size() != d) return "a constant reference needs one value per state coordinate";
      break;
    case ReferenceKind::ramp:
      if (start.size() != d || slope.size() != d) return "a ramp needs start and slope per state coordinate";
      break;
    case ReferenceKind::sine:
      if (offset.size() != d || amplitude.size() != d) return "a sine needs offset and amplitude per state coordinate";
      if (!(period > 0.0)) return "a sine's period must be above 0 steps";
      break;
    case ReferenceKind::waypoints:
      if (waypoints.empty() || waypoints[0].step != 0) return "waypoints start at step 0";
      for (std::size_t w = 0; w < waypoints.size(); ++w) {
        if (waypoints[w].value.size() != d) return "each waypoint needs one value per state coordinate";
        if (w > 0 && waypoints[w].step <= waypoints[w - 1].step) return "waypoint steps must increase";
      }
      break;
  }
  return {};
}

}  // namespace vipro::core
