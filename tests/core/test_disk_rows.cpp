// Topology "disk": the rows change in place, from the pairs that came into or left reach. A gate
// whose pairs come and go at random (each pair in reach for spells of its own length, so a few
// change at every step) drives a disk and a complete graph the same gate decides link by link:
// the complete graph rebuilds nothing, so its held values are what a full rebuild of the disk's
// rows would hold. After every step the disk's rows must be the links it should keep, in
// (receiver, sender) order, and each link that counts must hold what the complete graph's holds.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/core/counter_rng.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

// pair (to, from) is in reach at step k for spells of 2..6 steps, each spell in or out by a draw;
// a message in reach is carried unless a draw of (pair, step) falls below 0.2
struct SpellGate final : LinkGate {
  std::int32_t agents = 0;
  std::uint64_t seed = 0;
  double in_share = 0.5;
  std::vector<std::int32_t> receiver;  // the complete graph's, for carry()
  const Graph* complete = nullptr;

  bool in_reach(std::int32_t to, std::int32_t from, std::int64_t k) const {
    const std::uint64_t pair = pair_link(to, from, agents), length = 2 + pair % 5;
    const auto spell = (static_cast<std::uint64_t>(k) + pair % length) / length;
    return counter_uniform(seed, pair, spell, Stream::radio) < in_share;
  }
  bool carried(std::int32_t to, std::int32_t from, std::int64_t k) const {
    return in_reach(to, from, k) && counter_uniform(seed + 1, pair_link(to, from, agents), static_cast<std::uint64_t>(k), Stream::radio) >= 0.2;
  }
  void carry(std::int64_t k, const History&, std::span<std::uint8_t> out) override {
    for (std::size_t e = 0; e < out.size(); ++e) out[e] = carried(receiver[e], complete->neighbours()[e], k) ? 1 : 0;
  }
  void reach(std::int64_t k, const History&, std::vector<Reach>& pairs) override {
    pairs.clear();
    for (std::int32_t to = 0; to < agents; ++to)
      for (std::int32_t from = 0; from < agents; ++from)
        if (from != to && in_reach(to, from, k)) pairs.push_back({to, from, carried(to, from, k)});
  }
};

ConsensusDef swarm(Graph g, std::int32_t delay, std::int32_t timeout, std::int32_t dims) {
  ConsensusDef def;
  const std::int32_t n = g.agents();
  def.graph = std::move(g);
  def.delay = delay;
  def.dimensions = dims;
  def.gain.mode = GainMode::constant, def.gain.value = 0.05;
  def.initial.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(dims));
  NumpyRandom(41).uniform(-5.0, 5.0, def.initial);
  def.network.radio.on = true;
  def.network.link_timeout = timeout;
  return def;
}

// the disk's link (to, from) -> its index
std::map<std::pair<std::int32_t, std::int32_t>, std::size_t> links_of(const LinkState& l) {
  std::map<std::pair<std::int32_t, std::int32_t>, std::size_t> at;
  const Graph& g = l.graph();
  for (std::int32_t i = 0; i < g.agents(); ++i)
    for (auto e = g.offsets()[static_cast<std::size_t>(i)]; e < g.offsets()[static_cast<std::size_t>(i) + 1]; ++e)
      at[{i, g.neighbours()[static_cast<std::size_t>(e)]}] = static_cast<std::size_t>(e);
  return at;
}

void check_against_complete(std::int32_t agents, std::int32_t delay, std::int32_t timeout, double in_share,
                            std::uint64_t seed, std::int32_t steps, std::int64_t least_changes, const NetworkDef* network = nullptr,
                            std::int32_t dims = 1) {
  ConsensusDef disk_def = swarm(Graph::disk(agents), delay, timeout, dims);
  ConsensusDef complete_def = swarm(Graph::complete(agents), delay, timeout, dims);
  if (network) {
    for (ConsensusDef* d : {&disk_def, &complete_def}) {
      d->network.jitter = network->jitter, d->network.jitter_max = network->jitter_max;
      d->network.delivery = network->delivery, d->network.loss = network->loss;
    }
  }
  const Consensus disk_model(disk_def), complete_model(complete_def);
  SpellGate disk_gate, complete_gate;
  for (SpellGate* g : {&disk_gate, &complete_gate}) g->agents = agents, g->seed = seed, g->in_share = in_share;
  complete_gate.complete = &complete_model.graph();
  for (std::int32_t i = 0; i < agents; ++i)
    for (std::int32_t j = 0; j + 1 < agents; ++j) complete_gate.receiver.push_back(i);
  ConsensusState disk(disk_model, {.gate = &disk_gate}), complete(complete_model, {.gate = &complete_gate});
  const std::int64_t history = disk_def.network.history_depth(delay);
  std::int64_t changed_steps = 0, version = disk.links()->rows_version;
  std::map<std::pair<std::int32_t, std::int32_t>, std::int64_t> last_in_reach;
  for (std::int32_t k = 1; k <= steps; ++k) {  // a state holds the links of the step it is at
    step(disk_model, disk);
    step(complete_model, complete);
    INFO("step " << k);
    for (std::int32_t d = 0; d < dims; ++d)
      REQUIRE(std::memcmp(disk.x(d).data(), complete.x(d).data(), sizeof(double) * static_cast<std::size_t>(agents)) == 0);
    const LinkState& l = *disk.links();
    const LinkState& c = *complete.links();
    changed_steps += l.rows_version != version ? 1 : 0, version = l.rows_version;
    // the rows: ascending senders in every row, every pair in reach among them, and every other
    // link one heard lately or with a message in flight (sent within H steps)
    const auto at = links_of(l);
    REQUIRE(at.size() == l.links());
    for (std::int32_t i = 0; i < agents; ++i) REQUIRE(std::is_sorted(l.graph().neighbours(i).begin(), l.graph().neighbours(i).end()));
    for (const Reach& r : l.reach) {
      REQUIRE(at.count({r.to, r.from}) == 1);
      last_in_reach[{r.to, r.from}] = k;
    }
    for (const auto& [pair, e] : at) {
      REQUIRE(l.receiver[e] == pair.first);
      const bool reached = disk_gate.in_reach(pair.first, pair.second, k);
      if (!reached && !network) REQUIRE((k - l.last_heard[e] <= timeout + history || k - last_in_reach.at(pair) <= history));
      // a link that counts holds what the complete graph's link of the same pair holds
      const std::size_t ce = static_cast<std::size_t>(pair.first) * static_cast<std::size_t>(agents - 1) +
                             static_cast<std::size_t>(pair.second - (pair.second > pair.first ? 1 : 0));
      REQUIRE(l.alive[e] == c.alive[ce]);
      if (l.alive[e]) {
        REQUIRE(l.held_sent[e] == c.held_sent[ce]);
        REQUIRE(l.last_heard[e] == c.last_heard[ce]);
        for (std::size_t d = 0; d < static_cast<std::size_t>(dims); ++d)  // each coordinate's block of links
          REQUIRE(std::memcmp(&l.held[d * l.links() + e], &c.held[d * c.links() + ce], sizeof(double)) == 0);
      }
    }
  }
  CHECK(changed_steps >= least_changes);  // the pairs came and went: the rows did change
}

}  // namespace

TEST_CASE("topology disk: rows changed in place from the pairs that came and went hold what a full rebuild holds",
          "[core][network][disk]") {
  // few agents, few steps: every pair's spells begin and end many times over
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    check_against_complete(9, 2, 3, 0.5, seed, 60, 30);  // no jitter: messages in flight as words
    check_against_complete(7, 0, 0, 0.3, seed, 40, 20);  // delay 0, links dropped at once
    check_against_complete(8, 5, 12, 0.8, seed, 60, 3);  // links kept long after they leave reach: few changes
  }
}

TEST_CASE("topology disk: with jitter the messages in flight follow their links through the changes", "[core][network][disk]") {
  NetworkDef net;
  net.jitter = Jitter::uniform, net.jitter_max = 3, net.loss = 0.1;
  for (const Delivery delivery : {Delivery::latest, Delivery::fifo}) {
    net.delivery = delivery;
    check_against_complete(8, 2, 2, 0.5, 5, 60, 30, &net);
  }
}

TEST_CASE("topology disk: in two dimensions each coordinate's block of links moves with the rows", "[core][network][disk]") {
  // the held values are one block of links per coordinate: a change of the link count moves the
  // second block's start, so links grow and shrink here (in reach half the time, then less)
  for (const std::uint64_t seed : {4u, 5u}) {
    INFO("seed " << seed);
    check_against_complete(9, 2, 3, 0.5, seed, 60, 30, nullptr, 2);
    check_against_complete(7, 0, 0, 0.3, seed, 40, 20, nullptr, 2);
  }
  NetworkDef net;
  net.jitter = Jitter::uniform, net.jitter_max = 3, net.loss = 0.1;
  check_against_complete(8, 2, 2, 0.5, 6, 60, 30, &net, 2);
}
