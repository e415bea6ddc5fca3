#include "vipro/physics/mapping.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace vipro::physics {

TargetMap::TargetMap(const RobotsDef& def, std::int32_t robots) : def_(def) {
  const auto n = static_cast<std::size_t>(robots);
  slots_.resize(n);
  slot_.resize(n);
  for (std::size_t i = 0; i < n; ++i) slot_[i] = static_cast<std::int32_t>(i);
  if (def.mapping == Mapping::lanes) {
    for (std::size_t i = 0; i < n; ++i)
      slots_[i] = {0.0, (static_cast<double>(i) - (static_cast<double>(n) - 1.0) / 2.0) * def.lane_spacing};
    return;
  }
  switch (def.formation) {
    case Formation::none: break;
    case Formation::circle: {
      // neighbours on the circle formation_spacing apart (chord), at least one spacing from the centre
      const double step = 2.0 * std::numbers::pi / static_cast<double>(n);
      const double r = n < 2 ? 0.0 : std::fmax(def.formation_spacing / (2.0 * std::sin(step / 2.0)), def.formation_spacing);
      for (std::size_t i = 0; i < n; ++i)
        slots_[i] = {r * std::cos(step * static_cast<double>(i)), r * std::sin(step * static_cast<double>(i))};
      break;
    }
    case Formation::grid: {
      const auto cols = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
      const std::size_t rows = (n + cols - 1) / cols;
      for (std::size_t i = 0; i < n; ++i)
        slots_[i] = {(static_cast<double>(i % cols) - (static_cast<double>(cols) - 1.0) / 2.0) * def.formation_spacing,
                      (static_cast<double>(i / cols) - (static_cast<double>(rows) - 1.0) / 2.0) * def.formation_spacing};
      break;
    }
    case Formation::custom:
      for (std::size_t i = 0; i < n && i < def.offsets.size(); ++i)
        slots_[i] = {def.offsets[i].first, def.offsets[i].second};
      break;
  }
}

void TargetMap::assign(std::vector<std::int32_t> slot_of) {
  std::vector<bool> taken(slots_.size(), false);
  bool permutation = slot_of.size() == slots_.size();
  for (std::int32_t s : slot_of) {
    permutation = permutation && s >= 0 && static_cast<std::size_t>(s) < slots_.size() && !taken[static_cast<std::size_t>(s)];
    if (permutation) taken[static_cast<std::size_t>(s)] = true;
  }
  if (!permutation) throw std::invalid_argument("TargetMap::assign: not a permutation of the slots");
  slot_ = std::move(slot_of);
}

std::vector<Vec2> TargetMap::arena_points(std::span<const Vec2> starts) const {
  std::vector<Vec2> points(starts.begin(), starts.end());
  for (const RobotPlan& p : def_.plans) points.insert(points.end(), p.goals.begin(), p.goals.end());
  if (def_.mapping != Mapping::plane || def_.assignment != Assignment::optimal || starts.empty()) return points;
  Vec2 mean;
  for (const Vec2& s : starts) mean.x += s.x, mean.y += s.y;
  mean.x /= static_cast<double>(starts.size()), mean.y /= static_cast<double>(starts.size());
  for (const Vec2& o : slots_) points.push_back({mean.x + o.x, mean.y + o.y});
  return points;
}

Vec2 TargetMap::start(std::int32_t i, double x, double y) const {
  if (const RobotPlan* p = def_.plan(i); p && p->start) return *p->start;
  if (def_.mapping == Mapping::plane && def_.assignment == Assignment::optimal) return point(x, y);
  return target(i, x, y);
}

Vec2 TargetMap::target(std::int32_t i, double x, double y) const {
  const Vec2 o = offset(i);
  if (def_.mapping == Mapping::lanes) return {def_.origin_x + def_.scale * x, def_.origin_y + o.y};
  return {def_.origin_x + def_.scale * x + o.x, def_.origin_y + def_.scale * y + o.y};
}

void TargetMap::to_state(std::int32_t i, const Pose& p, double& x, double& y) const {
  const Vec2 o = offset(i);
  if (def_.mapping == Mapping::lanes) {
    x = (p.x - def_.origin_x) / def_.scale;
    y = 0.0;
    return;
  }
  x = (p.x - o.x - def_.origin_x) / def_.scale;
  y = (p.y - o.y - def_.origin_y) / def_.scale;
}

}  // namespace vipro::physics
