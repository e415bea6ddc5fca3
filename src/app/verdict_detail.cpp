// Why `vipro run` gave its verdict (verdict_detail.hpp).
#include "verdict_detail.hpp"

#include <cmath>
#include <cstdio>

#include "vipro/core/factor_text.hpp"

namespace vipro::app {

std::string verdict_detail(const metrics::Summary& s) {
  if (!s.growth_rate) return "";
  char buf[200];
  const char* judged = s.leader ? "the tracking error's" : "δ's";  // what the verdict judged
  if (!std::isfinite(*s.growth_rate))
    std::snprintf(buf, sizeof buf, " (%s envelope grew from 0 over the last %lld steps)", judged,
                  static_cast<long long>(s.growth_window));
  else if (*s.growth_rate == 1.0)
    std::snprintf(buf, sizeof buf, " (%s envelope is flat over the last %lld steps)", judged,
                  static_cast<long long>(2 * s.growth_window));
  else
    std::snprintf(buf, sizeof buf, " (%s envelope changes by a factor %s per step over the last %lld steps)", judged,
                  core::factor_text(*s.growth_rate).c_str(), static_cast<long long>(2 * s.growth_window));
  // unstable for ending above where it began, not for growing (a swarm blown apart, then still)
  if (s.verdict == metrics::Verdict::unstable && !s.leader && s.final_disagreement > s.initial_disagreement &&
      !(*s.growth_rate > 1.0)) {
    char why[120];
    std::snprintf(why, sizeof why, " (δ ended at %.6g, above δ(0) = %.6g; ", s.final_disagreement, s.initial_disagreement);
    return why + std::string(buf + 2);  // "(δ's envelope ..." joined after the reason
  }
  return buf;
}

}  // namespace vipro::app
