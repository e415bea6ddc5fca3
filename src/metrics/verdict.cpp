#include "vipro/metrics/verdict.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace vipro::metrics {

namespace {

constexpr std::array<std::string_view, 6> verdict_names = {"settled",  "oscillating", "contracting",
                                                           "stalled",  "unstable",    "diverged"};

// relative change of the envelope across the two windows that counts as growth or decay: below it
// the two maxima are equal up to round-off
constexpr double envelope_change = 1e-6;
// δ below this fraction of the states' scale is round-off: its wobble is not growth
constexpr double round_off_floor = 1e-10;

}  // namespace

std::string_view to_string(Verdict v) { return verdict_names[static_cast<std::size_t>(v)]; }

std::optional<Verdict> parse_verdict(std::string_view text) {
  for (std::size_t i = 0; i < verdict_names.size(); ++i)
    if (verdict_names[i] == text) return static_cast<Verdict>(i);
  return std::nullopt;
}

Envelope::Envelope(std::int64_t last_step, std::int32_t history_depth) {
  const std::int64_t rows = last_step + 1;
  const std::int64_t span = 2 * (static_cast<std::int64_t>(history_depth) + 1);
  // a run shorter than two such windows is still in its delay's transient: no rate is measured
  window_ = rows < 2 * span ? 0 : std::max(span, rows / 4);  // two windows always fit: span, rows / 4 <= rows / 2
  late_start_ = rows - window_;
  early_start_ = rows - 2 * window_;
}

std::optional<double> Envelope::growth_rate() const {
  if (window_ < 1) return std::nullopt;
  if (early_ == 0.0) return late_ == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return std::pow(late_ / early_, 1.0 / static_cast<double>(window_));
}

std::optional<double> TrailingEnvelope::rate() const {
  if (complete_ < 2 || before_ == 0.0) return std::nullopt;
  return std::pow(last_ / before_, 1.0 / static_cast<double>(block_));
}

bool TrailingEnvelope::grows(double scale, bool irregular) const {
  return complete_ >= 2 && last_ > before_ * (irregular ? irregular_growth : 1.0 + envelope_change) && last_ > round_off_floor * scale;
}

Verdict classify(const VerdictInputs& in) {
  if (in.diverged) return Verdict::diverged;
  const bool above_round_off = in.late > round_off_floor * in.scale;
  const bool grows = in.measured && in.late > in.early * (in.irregular ? irregular_growth : 1.0 + envelope_change) && above_round_off;
  if (grows || in.final_disagreement > in.initial_disagreement) return Verdict::unstable;
  if (in.settled) return Verdict::settled;
  if (in.first_hit) return Verdict::oscillating;
  // without a measured envelope (a run shorter than 4(H + 1) steps): δ(K) against δ(0)
  const bool shrinks = in.measured ? in.late < in.early * (1.0 - envelope_change)
                                   : in.final_disagreement < in.initial_disagreement * (1.0 - envelope_change);
  if (shrinks) return Verdict::contracting;
  return Verdict::stalled;
}

ArrivalTracker::ArrivalTracker(std::int32_t robots, double at_target, double stuck_time)
    : at_target_(at_target),
      stuck_time_(stuck_time),
      distance_(static_cast<std::size_t>(robots), 0.0),
      mark_(static_cast<std::size_t>(robots)),
      was_stuck_(static_cast<std::size_t>(robots), 0),
      sensed_home_(static_cast<std::size_t>(robots), 0) {}

void ArrivalTracker::observe(std::int32_t i, double t, double x, double y, double tx, double ty, double sensed) {
  const auto u = static_cast<std::size_t>(i);
  now_ = t;
  const double dist = std::hypot(x - tx, y - ty);
  distance_[u] = dist;
  Mark& m = mark_[u];
  const bool target_moved = std::hypot(tx - m.tx, ty - m.ty) > at_target_ / 2.0;
  if (!m.set || target_moved || dist < m.distance - at_target_ / 2.0)
    m = {.time = t, .distance = dist, .tx = tx, .ty = ty, .set = true};
  if (!std::isnan(sensed)) m.sensed_sum += sensed, ++m.sensed_count;  // NaN (not given): the true distance decides
  sensed_home_[u] = m.sensed_count > 0 && m.sensed_sum / static_cast<double>(m.sensed_count) <= at_target_ ? 1 : 0;
  const bool stuck_now = !(dist <= at_target_) && !sensed_home_[u] && t - m.time >= stuck_time_;  // as stuck() reads it
  if (stuck_now && !was_stuck_[u]) ++episodes_;
  was_stuck_[u] = stuck_now ? 1 : 0;
}

std::vector<std::int32_t> ArrivalTracker::not_at_target() const {
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < distance_.size(); ++i)
    if (!(distance_[i] <= at_target_)) out.push_back(static_cast<std::int32_t>(i));
  return out;
}

std::vector<std::int32_t> ArrivalTracker::stuck() const {
  std::vector<std::int32_t> out;
  for (std::int32_t i : not_at_target())
    if (!sensed_home_[static_cast<std::size_t>(i)] && now_ - mark_[static_cast<std::size_t>(i)].time >= stuck_time_)
      out.push_back(i);
  return out;
}

std::string_view to_string(PhysicalVerdict v) {
  switch (v) {
    case PhysicalVerdict::settled: return "settled";
    case PhysicalVerdict::not_at_target: return "not at target";
    case PhysicalVerdict::stuck: return "stuck at the end";
  }
  return "?";
}

PhysicalVerdict physical_verdict(const ArrivalTracker& t) {
  if (!t.stuck().empty()) return PhysicalVerdict::stuck;
  if (!t.not_at_target().empty()) return PhysicalVerdict::not_at_target;
  return PhysicalVerdict::settled;
}

}  // namespace vipro::metrics
