#include "robots.hpp"

namespace vipro::sim::detail {

std::vector<double> means(const core::Consensus& model, const core::ConsensusState* state) {
  std::vector<double> out;
  for (std::int32_t c = 0; c < model.dimensions(); ++c) {
    auto x = state ? state->x(c) : model.initial(c);
    double s = 0.0;
    for (double v : x) s += v;
    out.push_back(s / static_cast<double>(x.size()));
  }
  return out;
}

}  // namespace vipro::sim::detail
