// NetworkDef::link_keys: the split run's blocks (src/distributed) key a message by its link in
// the whole graph, in runs of links consecutive in both (one run for an index block, about one per
// row for a block of a reordered graph). The windowed loop adds each run's shift to its lanes' link
// multiples, the general one walks the runs link by link: both must draw the same, the keys must
// count, and where a run is cut must not.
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

namespace {

ConsensusDef lossy_ring(LossModel loss) {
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
  return def;
}

}  // namespace

TEST_CASE("link keys move every draw, and both exchanges draw the same with them", "[network]") {
  const std::vector<std::vector<LinkKeyRun>> keyings = {
      {{0, 37}},                                          // an index block's one run
      {{0, (std::uint64_t{1} << 40) + 3}},
      {{0, 60}, {5, 0}, {6, 900}, {30, 90}, {63, 35}, {101, 7}}};  // runs of 5, 1, 24, 33, 38 and 1 links
  for (LossModel loss : {LossModel::bernoulli, LossModel::gilbert_elliott})
    for (const auto& keys : keyings) {
      ConsensusDef def = lossy_ring(loss);
      const Run unkeyed = run(def, std::nullopt);
      def.network.link_keys = keys;
      const Run windowed = run(def, std::nullopt), general = run(def, ExchangeKind::general);
      INFO("loss model " << int(loss) << ", first key " << keys[0].key << ", runs " << keys.size());
      CHECK(windowed.windowed);
      CHECK_FALSE(general.windowed);
      CHECK(windowed == general);
      CHECK(windowed.messages_lost > 0);
      CHECK(windowed.lost != unkeyed.lost);  // the keys are not ignored
    }
}

TEST_CASE("cutting the links' keys into runs changes no draw", "[network]") {
  // the identity keying cut at lane boundaries and inside blocks: the unkeyed run's bits
  for (LossModel loss : {LossModel::bernoulli, LossModel::gilbert_elliott}) {
    ConsensusDef def = lossy_ring(loss);
    const Run unkeyed = run(def, std::nullopt);
    def.network.link_keys = {{0, 0}, {3, 3}, {8, 8}, {9, 9}, {50, 50}, {97, 97}};
    CHECK(run(def, std::nullopt) == unkeyed);
    CHECK(run(def, ExchangeKind::general) == unkeyed);
  }
}
