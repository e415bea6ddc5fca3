#pragma once
// What became of a run, in one word (docs/model.md, "Verdicts").
//
// First-hit and settled (metrics.hpp) say when δ was below τ; they cannot say that δ, having dipped
// below τ once, is now growing without bound. The verdict reads δ's envelope at the end of the run:
//
//   diverged     the state stopped being finite
//   unstable     the envelope grows (its measured rate exceeds 1 above the round-off floor), or
//                δ ends above δ(0)
//   settled      δ <= τ from some step to the end
//   oscillating  δ hit τ but is above it at the end
//   contracting  δ never hit τ, its envelope is still shrinking
//   stalled      δ never hit τ and its envelope neither grows nor shrinks (a disconnected graph)
//
// in this order of precedence: a run below τ whose envelope grows is unstable, not settled.
// The envelope is measured as the maxima of δ over two back-to-back windows that end at the last
// step, each at least 2(H + 1) steps long (H: the longest delay, so a window spans a delayed
// oscillation) and at least a quarter of the run; growth_rate = (late / early)^(1 / window). A run
// shorter than 4(H + 1) steps is still in its delay's transient and gets no rate: then only
// δ(K) against δ(0) decides between unstable, contracting and stalled.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace vipro::metrics {

enum class Verdict { settled, oscillating, contracting, stalled, unstable, diverged };

std::string_view to_string(Verdict v);
std::optional<Verdict> parse_verdict(std::string_view text);
// a verdict that fails a run unless the scene expects it
inline bool is_failure(Verdict v) { return v == Verdict::unstable || v == Verdict::diverged; }

// The envelope of δ over the end of a run: feed δ(k) for every k = 0 .. last_step in order.
class Envelope {
 public:
  // history_depth: H, the longest delay a value can have (uniform d, or the longest link delay
  // plus jitter); window() is 0 for a run of fewer than 4(H + 1) rows
  Envelope(std::int64_t last_step, std::int32_t history_depth);

  void observe(std::int64_t k, double disagreement) {
    if (k >= late_start_) late_ = disagreement > late_ ? disagreement : late_;
    else if (k >= early_start_) early_ = disagreement > early_ ? disagreement : early_;
  }

  std::int64_t window() const { return window_; }
  double early() const { return early_; }
  double late() const { return late_; }
  // (late / early)^(1 / window); nullopt for a run of one step; +inf when early is 0 and late is not
  std::optional<double> growth_rate() const;

 private:
  std::int64_t window_ = 0, early_start_ = 0, late_start_ = 0;
  double early_ = 0.0, late_ = 0.0;
};

// The envelope of δ so far, for a live display: maxima over blocks of 2(H + 1) steps; it grows when
// the last complete block's maximum exceeds the one before it (above the round-off floor).
class TrailingEnvelope {
 public:
  explicit TrailingEnvelope(std::int32_t history_depth) : block_(2 * (static_cast<std::int64_t>(history_depth) + 1)) {}

  void observe(std::int64_t k, double disagreement) {
    if (k > 0 && k % block_ == 0) before_ = last_, last_ = current_, current_ = 0.0, complete_ += 1;
    current_ = disagreement > current_ ? disagreement : current_;
  }
  // the per-step rate between the last two complete blocks; nullopt before there are two
  std::optional<double> rate() const;
  bool grows(double scale, bool irregular = false) const;

 private:
  std::int64_t block_;
  std::int64_t complete_ = 0;
  double current_ = 0.0, last_ = 0.0, before_ = 0.0;
};

// The facts a verdict is drawn from.
struct VerdictInputs {
  bool diverged = false;
  bool first_hit = false;
  bool settled = false;
  double initial_disagreement = 0.0;  // δ(0)
  double final_disagreement = 0.0;    // δ(K)
  double scale = 0.0;                 // the size of the states (δ(0), |mean x(0)|, τ: the largest)
  double early = 0.0, late = 0.0;     // the envelope's two window maxima
  bool measured = true;               // false: the run was too short for the windows
  // δ wanders without growing: noise enters the states (feedback coupling with [sensing] noise),
  // or the links come and go (a radio, link_timeout, a schedule), which moves δ by steps as a
  // neighbour drops out or comes back (a split radio ring measured 1.00000003 per step), or a
  // leader's reference drives the run (its tracking error rises to a moving reference's lag).
  // Growth then counts only beyond irregular_growth times the earlier window
  bool irregular = false;
};

// how much an irregular run's late window must exceed its early one to count as growth: a
// stationary noise floor's maxima, or a switching network's, over two windows of at least 2(H + 1)
// steps differ by far less, while a growing mode doubles
inline constexpr double irregular_growth = 2.0;

Verdict classify(const VerdictInputs& in);

// Which robots reached their targets (physics.verdict): a robot is at its target within
// `at_target` m; it is stuck when it is not and has not come `at_target` / 2 closer to its target
// for `stuck_time` s while the target stayed put (a target that moves restarts the clock: a robot
// that chases a moving target is not stuck).
class ArrivalTracker {
 public:
  ArrivalTracker(std::int32_t robots, double at_target, double stuck_time);

  // robot i at time t (s) at (x, y), its target at (tx, ty); `sensed` its distance to the target
  // by its own sensors (the true one without [sensing] noise). A robot whose sensors put it at its
  // target, on average since it last came closer, has nothing left to drive: it may be off the
  // target by its sensing error, never stuck (the average, not the last sample: a robot jammed
  // at the edge of the band is not "home" because one noisy reading put it inside).
  void observe(std::int32_t i, double t, double x, double y, double tx, double ty,
               double sensed = std::numeric_limits<double>::quiet_NaN());

  double at_target() const { return at_target_; }
  double stuck_time() const { return stuck_time_; }
  // at the latest observation
  std::vector<std::int32_t> not_at_target() const;
  std::vector<std::int32_t> stuck() const;  // a subset of not_at_target
  std::span<const double> distance() const { return distance_; }
  // times a robot went from not stuck to stuck, over every observation: a robot stuck for a while
  // that then arrives counts here and not in stuck()
  std::int64_t stuck_episodes() const { return episodes_; }

 private:
  struct Mark {  // the last approach: when, how far, where the target was; the sensed distances since
    double time = 0.0, distance = 0.0, tx = 0.0, ty = 0.0;
    double sensed_sum = 0.0;
    std::int64_t sensed_count = 0;
    bool set = false;
  };
  double at_target_, stuck_time_;
  double now_ = 0.0;
  std::vector<double> distance_;  // (robots)
  std::vector<Mark> mark_;        // (robots)
  std::vector<std::uint8_t> was_stuck_;  // at its previous observation   (robots)
  std::vector<std::uint8_t> sensed_home_;  // its sensors put it at its target, on average (robots)
  std::int64_t episodes_ = 0;
};

// stuck: stuck at the end of the run ("stuck at the end"; a robot may get going again in a longer run)
enum class PhysicalVerdict { settled, not_at_target, stuck };
std::string_view to_string(PhysicalVerdict v);
PhysicalVerdict physical_verdict(const ArrivalTracker& t);

}  // namespace vipro::metrics
