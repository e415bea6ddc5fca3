#include "reference_watch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vipro::sim {

ReferenceWatch::ReferenceWatch(const core::Consensus& model, std::int64_t steps, double threshold)
    : protocol_(model.def().protocol), threshold_(threshold), tail_from_(steps - std::max<std::int64_t>(1, steps / 10) + 1) {
  summary_.agent = protocol_.leader;
  dimensions_ = model.dimensions();
}

double ReferenceWatch::observe(const core::ConsensusState& s) {
  const std::int64_t k = s.step();
  double e = 0.0;
  for (std::int32_t c = 0; c < dimensions_; ++c) {  // positions (a second-order law's velocity rows follow)
    const double r = protocol_.reference.at(k, c);
    for (double x : s.x(c)) {
      const double d = std::fabs(x - r);
      if (!(d <= e)) e = d;  // NaN wins
    }
  }
  if (k > 0) summary_.max_error = std::isnan(e) || e > summary_.max_error ? e : summary_.max_error;
  if (!summary_.first_within && k > 0 && e <= threshold_) summary_.first_within = k;
  if (k >= tail_from_) tail_sum_ += e, ++tail_steps_;
  if (k == 0) initial_ = e;
  last_ = e;
  return e;
}

metrics::LeaderSummary ReferenceWatch::summary() const {
  metrics::LeaderSummary l = summary_;
  l.final_mean_error = tail_steps_ > 0 ? tail_sum_ / static_cast<double>(tail_steps_) : std::numeric_limits<double>::quiet_NaN();
  return l;
}

}  // namespace vipro::sim
