// NetworkDef::link_key_base: the split run's blocks (src/distributed) key a message by its link in
// the whole graph, link_key_base + e. The windowed loop adds the base to its lanes' link
// multiples, the general one to each link: both must draw the same, and the base must count.
#include <catch2/catch.hpp>

#include <cstring>
#include <optional>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

// what a run leaves: every row's bits and the per-link counters
struct Run {
  std::vector<double> x;
  std::vector<std::int64_t> lost, age_sum;
  std::int64_t messages_lost = 0;
  bool windowed = false;
  bool operator==(const Run& o) const {
    return x.size() == o.x.size() && std::memcmp(x.data(), o.x.data(), x.size() * sizeof(double)) == 0 && lost == o.lost &&
           age_sum == o.age_sum && messages_lost == o.messages_lost;
  }
};

Run run(const ConsensusDef& def, std::optional<ExchangeKind> kind) {
  const Consensus m(def);
  ConsensusState s(m, {.exchange = kind});
  Run r;
  for (int k = 0; k < 200; ++k) {
    step(m, s);
    r.x.insert(r.x.end(), s.x(0).begin(), s.x(0).end());
  }
  r.lost = s.links()->lost;
  r.age_sum = s.links()->age_sum;
  r.messages_lost = s.links()->messages_lost;
  r.windowed = s.exchange_kind() == ExchangeKind::windowed;
  return r;
}

}  // namespace

TEST_CASE("link_key_base moves every draw, and both exchanges draw the same with it", "[network]") {
  for (LossModel loss : {LossModel::bernoulli, LossModel::gilbert_elliott})
    for (std::uint64_t key_base : {std::uint64_t{37}, (std::uint64_t{1} << 40) + 3}) {
      ConsensusDef def;
      def.graph = Graph::ring(51);  // 102 links: SIMD blocks and a scalar tail
      def.delay = 4;
      def.gain = GainDef{GainMode::adaptive, 0.1, 0.02, 0.12};
      def.initial.resize(51);
      NumpyRandom(302).uniform(-5.0, 5.0, def.initial);
      def.network.seed = 5;
      def.network.link_delay.assign(102, 4);
      def.network.link_delay[9] = 0;
      def.network.link_delay[100] = 7;
      def.network.loss_model = loss;
      def.network.loss = 0.3;
      def.network.ge_good_to_bad = 0.1;
      def.network.ge_loss_bad = 0.7;
      const Run unkeyed = run(def, std::nullopt);
      def.network.link_key_base = key_base;
      const Run windowed = run(def, std::nullopt), general = run(def, ExchangeKind::general);
      INFO("loss model " << int(loss) << ", base " << key_base);
      CHECK(windowed.windowed);
      CHECK_FALSE(general.windowed);
      CHECK(windowed == general);
      CHECK(windowed.messages_lost > 0);
      CHECK(windowed.lost != unkeyed.lost);  // the base is not ignored
    }
}
